//! Perched on the idler's arc over the edge (`FloorPerch::on_edge_arc`, issue 16): the balance
//! of the step from the edge onto the top face, the idler rolling over the edge cylinder.
//! - At the run's end (ψ = α − 90°) it is the edge model's balance at w = ℓ (eq 17's θ* and
//!   u*, `sb_model::equilibrium_at_w`): the two models' statics agree to 1e-9.
//! - At ψ = 0 it is the perch on the top face (`FloorPerch::new` on a floor at the cylinder's
//!   top).
//! - At rest the stair's force is m g, vertical, its friction tan ψ times its normal part: the
//!   friction the step onto the top face needs (the table printed).
//! - The paper's design path at it is stable along the arc, and on the floating plant (ideal
//!   sensors) it holds the perch at ψ = 25°, α* = 150° from the chassis pitched 0.05 rad for
//!   10 s, the idler neither slipping nor lifting (friction ≤ 0.61 × normal, tan ψ* = 0.47;
//!   normal ≥ 44.6 N), but in the chassis joint's stick–slip limit cycle (±0.034 rad in θ,
//!   period ~5 s; α within 0.006 rad), as the floor perch with the paper's tread law: the
//!   friction compensation of a perch is not yet designed (issue 16's open work).
//! - The step onto the top face, flown (ideal sensors): 4 of 4 move times for the Table I robot,
//!   20 of 20 drawn plants (±10 %) with the law designed for the robot its two-perch calibration
//!   measures (4 of 20 with the nominal model's: the arc perch's design does not tolerate a
//!   wrong chassis moment, shown without flying by the drawn linearizations); with the modelled
//!   sensors 27 of 30 seeds (the arc's filters with a tenth of the default process noise).

mod step;

use sb_control::{Controller, ControllerSettings, DesignSettings, FrictionCompensator, GainSchedule, Reference};
use sb_sim::floating::step::ArcMove;
use step::{params, step_plant};
use sb_model::State;
use sb_model::Params;
use sb_model::edge_contact::BeltPart;
use sb_sim::floating::floor_perch::FloorPerch;
use sb_sim::floating::plant::EDGE;
use sb_sim::floating::FloatingPlant;
use sb_sim::plant::Contacts;

fn edge_plant(p: Params<f64>) -> FloatingPlant {
    let mut plant = FloatingPlant::new(p);
    plant.model.mu_edge = 1e6;
    plant
}

/// The stair's force on the robot at rest at the perch: its normal and friction parts and its
/// (x, y) components \[N\].
fn stair_force(f: &FloorPerch) -> (f64, f64, (f64, f64)) {
    let e = f.equilibrium;
    let (z, zd) = f.state_of(&e.state()).unwrap();
    let mut joints = Contacts::stuck();
    joints.mode = sb_model::Mode::NoSlip;
    let ev = f.plant.evaluate(&f.contacts(joints), &z, &zd, &e.u).unwrap();
    let (n, t) = ev.points[f.support_point()];
    // The normal row's force direction is ∇g (away from the edge), the tangent's J_t's x, y.
    let pt = sb_model::edge_contact::belt_contact(f.plant.params(), f.plant.terrain.edge.unwrap(), BeltPart::Idler, &z, &zd);
    let force = (n * pt.normal[0] + t * pt.tangent[0], n * pt.normal[1] + t * pt.tangent[1]);
    (n, t, force)
}

#[test]
fn at_the_runs_end_it_is_the_edge_models_balance() {
    let p = Params::<f64>::switchblade();
    let l = p.tread_length();
    for alpha_deg in [141.7, 143.0, 146.0] {
        let alpha = f64::to_radians(alpha_deg);
        let psi = alpha - core::f64::consts::FRAC_PI_2;
        let f = FloorPerch::on_edge_arc(edge_plant(p), alpha, psi).unwrap();
        let edge = sb_model::equilibrium::equilibrium_at_w(&p, l, alpha).unwrap();
        let e = f.equilibrium;
        let (n, t, force) = stair_force(&f);
        println!(
            "alpha {alpha_deg}: psi {:.2} deg, theta* {:.4} deg (edge model {:.4}), u* ({:.5}, {:.5}) (edge model ({:.5}, {:.5})), residual {:.1e}, friction/normal {:.4} (tan psi {:.4})",
            psi.to_degrees(), e.theta.to_degrees(), edge.theta.to_degrees(), e.u[0], e.u[1], edge.u[0], edge.u[1], f.residual(), t.abs() / n, psi.tan()
        );
        assert!(f.residual() < 1e-9, "z'' at the balance {:e}", f.residual());
        assert!((e.theta - edge.theta).abs() < 1e-9, "theta* {} vs {}", e.theta, edge.theta);
        assert!((e.u - edge.u).amax() < 1e-9, "u* {:?} vs {:?}", e.u, edge.u);
        assert!(((t.abs() / n) - psi.tan()).abs() < 1e-9);
        assert!(force.0.abs() < 1e-9 * p.m() * p.g() && (force.1 - p.m() * p.g()).abs() < 1e-9 * p.m() * p.g(), "{force:?}");
    }
    // No balance where the arcsine's argument passes 1 (141.0°: 1.016); no arc perch where the
    // edge would touch the run (ψ > α − 90°) or, with a top face, the idler the face (ψ < 0).
    assert!(FloorPerch::on_edge_arc(edge_plant(p), 141f64.to_radians(), 51f64.to_radians()).is_err());
    assert!(FloorPerch::on_edge_arc(edge_plant(p), 150f64.to_radians(), 61f64.to_radians()).is_err());
    let mut with_face = edge_plant(p);
    with_face.terrain.top_face = true;
    assert!(FloorPerch::on_edge_arc(with_face, 164f64.to_radians(), -0.05).is_err());
    assert!(FloorPerch::on_edge_arc(with_face, 164f64.to_radians(), 0.0).is_ok());
}

#[test]
fn at_the_cylinders_top_it_is_the_top_face_perch() {
    let p = Params::<f64>::switchblade();
    let alpha = 164f64.to_radians();
    let mut plant = edge_plant(p);
    plant.terrain.top_face = true;
    let arc = FloorPerch::on_edge_arc(plant, alpha, 0.0).unwrap();
    let face = FloorPerch::new(FloatingPlant::on_floor(p, p.rho()), alpha).unwrap();
    let (a, b) = (arc.equilibrium, face.equilibrium);
    println!("psi 0: theta* {:.6} vs {:.6} deg, u* {:?} vs {:?}", a.theta.to_degrees(), b.theta.to_degrees(), a.u, b.u);
    assert!((a.theta - b.theta).abs() < 1e-12 && (a.u - b.u).amax() < 1e-9);
    let (za, _) = arc.state_of(&a.state()).unwrap();
    let (zb, _) = face.state_of(&b.state()).unwrap();
    // The same pose: the idler's centre over the edge's, on the face.
    assert!((za[1] - zb[1]).abs() < 1e-15 && (za[0] + p.tread_length() * alpha.sin()).abs() < 1e-15);
    let (n, t, _) = stair_force(&arc);
    assert!(t.abs() < 1e-9 * n && (n - p.m() * p.g()).abs() < 1e-9 * p.m() * p.g());
}

/// Along the arc from the run's end (α 141.7°, ψ 51.7°) to the top face (α 164°, ψ 0): the
/// balance and the friction it needs, and the design's stability.
#[test]
fn along_the_arc_the_designs_are_stable() {
    let p = Params::<f64>::switchblade();
    println!("| psi (deg) | alpha* (deg) | theta* (deg) | u* | friction/normal | spectral radius |");
    for k in 0..=4 {
        let s = f64::from(k) / 4.0;
        let alpha = f64::to_radians(141.7 + (164.0 - 141.7) * s);
        let psi = f64::to_radians(51.7 * (1.0 - s));
        let f = FloorPerch::on_edge_arc(edge_plant(p), alpha, psi).unwrap();
        let d = f.design(&DesignSettings::default()).unwrap();
        let (n, t, _) = stair_force(&f);
        let e = f.equilibrium;
        println!(
            "| {:.1} | {:.1} | {:.2} | ({:.3}, {:.3}) | {:.3} | {:.5} |",
            psi.to_degrees(), alpha.to_degrees(), e.theta.to_degrees(), e.u[0], e.u[1], t.abs() / n, d.spectral_radius
        );
        assert!(d.spectral_radius < 1.0 && f.residual() < 1e-9);
    }
}

/// Flies perch `f`'s balance for 10 s with ideal sensors on `flown` (`f`'s plant or a drawn
/// one) from reduced state `x0`: the constant gain `k`, the perch tests' friction compensator,
/// the reference the perch. No "left the tread": an arc perch is past the run's end by design
/// (w beyond ℓ + 2 cm is the edge model's fall), and the floor has no edge.
fn fly_perch(f: &FloorPerch, k: nalgebra::SMatrix<f64, 2, 8>, flown: &FloatingPlant, x0: &State<f64>) -> sb_sim::closed_loop::Run {
    let friction = FrictionCompensator::new(0.06, 0.04, 0.0, 0.04).unwrap();
    let mut controller = Controller::new(GainSchedule::<f64, 1>::constant(k), ControllerSettings { friction, ..ControllerSettings::default() });
    let r = Reference::from(f.equilibrium);
    let (z0, zd0) = f.state_of(x0).unwrap();
    let limits = sb_sim::closed_loop::FallLimits { tread_margin: f64::INFINITY, ..Default::default() };
    let settings = sb_sim::closed_loop::LoopSettings { duration: 10.0, sensing: sb_sim::closed_loop::Sensing::Ideal, limits, ..Default::default() };
    let h = sb_sim::floating::FloatingHybrid::from_state(flown, &z0, &zd0, f.contacts(Contacts::stuck()), settings.tolerances).unwrap();
    sb_sim::closed_loop::run_flown(h, &mut controller, None, &mut |_| Ok(r), &settings, &mut |_| {}, None).unwrap()
}

#[test]
fn the_robot_holds_the_arc_perch_in_closed_loop() {
    let p = params();
    let f = FloorPerch::on_edge_arc(edge_plant(p), 150f64.to_radians(), 25f64.to_radians()).unwrap();
    let k = f.design(&DesignSettings::default()).unwrap().k_paper();
    let mut x0 = f.equilibrium.state();
    x0[2] += 0.05;
    let run = fly_perch(&f, k, &f.plant, &x0);
    let e = f.equilibrium;
    let (mut alpha_err, mut theta_err) = (0.0f64, 0.0f64);
    for (_, q) in run.trace.t.iter().zip(&run.trace.q).filter(|(t, _)| **t >= 5.0) {
        alpha_err = alpha_err.max((q[2] - e.alpha).abs());
        theta_err = theta_err.max((q[3] - e.theta).abs());
    }
    let stair = run.stair.unwrap();
    let load = stair.loads[EDGE];
    println!(
        "{}; over 5-10 s |alpha - alpha*| <= {alpha_err:.4}, |theta - theta*| <= {theta_err:.4} rad; edge normal >= {:.2} N, friction <= {:.3} x normal (tan psi* {:.3}); {} stair contact changes, {} joint mode changes; peak u {:?}",
        run.end, load.min_normal_force, load.max_friction_ratio, 25f64.to_radians().tan(), stair.changes, run.trace.events.len(), run.trace.peak_u()
    );
    assert!(run.end.completed(), "{}", run.end);
    assert!(alpha_err < 0.01 && theta_err < 0.05, "alpha {alpha_err}, theta {theta_err}");
    assert_eq!(stair.changes, 0, "the idler lifted or slipped");
    assert_eq!(run.stair.map(|s| s.first_touchdown), Some([None; 4]));
    assert!(load.min_normal_force > 0.4 * p.m() * p.g() && load.max_friction_ratio < 0.7);
}

// The step from the edge onto the top face, flown: the Table I robot (eq 2's static normal
// force) balanced on its idler's arc near the run's end (ψ = 50°, α* = 146°: 4.3° above the
// lowest α with a balance there, 141.7°, so that drawn robots have one too) rolls the idler
// over the edge cylinder onto the step's top face along the arc perches and goes on 3 cm onto
// the face, on the floating plant with the top face, ideal sensors, the move taking 20, 30, 40
// or 60 s: all four complete, the idler on the face, one law hand-over each, ending within
// 0.010 rad (α) and 0.033 rad (θ) of the face perch 5 s after the move, the edge's friction
// ≤ 1.221 × normal (μ_edge = 2), |u| ≤ 0.79. The law (`ArcMove::law`, a
// `sb_control::handover::HandOver`): the paper's design at five arc perches, gain-scheduled
// in φ*, until the estimate's φ passes ψ = 10°, then the top law
// (`ArcMove::top_controller`, [`the_top_law_holds_both_supports`]) over the cylinder's top
// and on the face; the hand-over bumpless (the incoming law's integral state set so that its
// command continues the outgoing one's). Found on the way, on these moves:
// - the arc's gains at ψ = 0 kept on the face tip the robot forward within 0.5 s (4 of 4): the
//   idler then rolls on a flat, not on the cylinder's curvature, other dynamics at the same
//   balance;
// - the face perch's own design switched in at the top (the last session's law) works too
//   (4 of 4, 3 hand-overs: onto the face, back, onto it again; within 0.018 and 0.067 rad),
//   but the idler rocks over the top with the modelled sensors, each crossing a law change
//   (10 of 30 seeds complete against 15 with the top law);
// - gains interpolated in the reference's φ* from the top to 0.02 rad past it (not switched on
//   the estimate) change while the idler is still on the arc: the command jumps (u₂ −0.19 →
//   −0.01) and the idler rolls back over the top: 1 of 3 held;
// - with the face perch's law switched in at the top and a hand-over that is not bumpless: all
//   four hold, but the idler rolls back and forth over the top, 7 to 29 law hand-overs;
// - the sprocket's friction compensation of the perch tests (a_S = 0.06) drives a tread
//   stick–slip at the control rate near the top and tips the robot after the hand-over: none.

const PSI0_DEG: f64 = 50.0;
const ALPHA0_DEG: f64 = 146.0;
const START: f64 = 2.0;
const HOLD: f64 = 5.0;

/// The step's arc move from the start (ψ 50°, α* 146°, φ = 0) on `p`'s model.
fn arc_move(p: Params<f64>) -> ArcMove {
    ArcMove { plant: step_plant(p), psi0: PSI0_DEG.to_radians(), alpha0: ALPHA0_DEG.to_radians(), phi0: 0.0 }
}

/// α* along the arc: linear in ψ from the start's (`ALPHA0_DEG`) to the top face's.
fn alpha_at(psi: f64) -> f64 {
    arc_move(params()).alpha_at(psi)
}

/// Flies the step with the move along the arc taking `move_time` \[s\] on a plant with
/// parameters `flown`, the law and its references designed for the robot `model`.
fn fly_step(move_time: f64, model: Params<f64>, flown: Params<f64>, sensing: sb_sim::closed_loop::Sensing) -> (sb_sim::closed_loop::Run, usize, sb_model::Equilibrium<f64>) {
    let arc = arc_move(model);
    let flown_plant = step_plant(flown);
    // The arc law, then the top law from ψ 10° (`ArcMove::law`, `sb_control::handover`).
    let mut law = arc.law().unwrap();
    let mut reference = |t: f64| -> Result<Reference<f64>, String> { arc.reference(t, START, move_time) };
    // The nominal balance's angles, on the flown robot's own geometry (its r, ρ, ℓ put the
    // idler's centre at its own r + ρ from the edge).
    let start = arc.perch_at(0.0).unwrap();
    let (z0, zd0) = sb_sim::floating::floor_perch::arc_state(&flown, arc.plant.terrain.edge.unwrap(), arc.psi0, &start.equilibrium.state());
    // On the arc the contact is past the run's end by design: no "left the tread".
    let limits = sb_sim::closed_loop::FallLimits { tread_margin: f64::INFINITY, ..Default::default() };
    let settings = sb_sim::closed_loop::LoopSettings { duration: START + move_time + HOLD, sensing, limits, ..Default::default() };
    let h = sb_sim::floating::FloatingHybrid::from_state(&flown_plant, &z0, &zd0, start.contacts(Contacts::stuck()), settings.tolerances).unwrap();
    // With the modelled sensors, the arc perches' Kalman filters (`ArcMove::filter`; the top
    // law runs on them too).
    let mut filters = match sensing {
        sb_sim::closed_loop::Sensing::Ideal => None,
        _ => Some(arc.filter(settings.h).unwrap()),
    };
    let estimator = filters.as_mut().map(|f| f as &mut dyn sb_control::Estimator<f64>);
    let run = sb_sim::closed_loop::run_flown(h, &mut law, estimator, &mut reference, &settings, &mut |_| {}, None).unwrap();
    (run, law.hand_overs() as usize, arc.face_perch().unwrap().equilibrium)
}

#[test]
fn the_idler_rolls_over_the_edge_onto_the_top_face_balanced() {
    for move_time in [20.0, 30.0, 40.0, 60.0] {
        let (run, hand_overs, face) = fly_step(move_time, params(), params(), sb_sim::closed_loop::Sensing::Ideal);
        let stair = run.stair.unwrap();
        let last = run.trace.q.last().unwrap();
        println!(
            "move {move_time} s: {}; end alpha {:.4} theta {:.4} (face perch {:.4}, {:.4}); idler on the face at {:?} s; edge friction <= {:.3} x normal, normal >= {:.2} N; {} stair contact changes, {hand_overs} law hand-overs; peak u {:?}",
            run.end, last[2], last[3], face.alpha, face.theta, stair.first_touchdown[2], stair.loads[EDGE].max_friction_ratio, stair.loads[EDGE].min_normal_force, stair.changes, run.trace.peak_u()
        );
        assert!(run.end.completed(), "move {move_time} s: {}", run.end);
        assert!(stair.first_touchdown[2].is_some(), "the idler never reached the top face");
        // Ends on the face: the sprocket's angle 3 cm of belt past the cylinder's top, give or
        // take 1 cm, and near the face perch.
        let p = params();
        let phi_top = -(p.r_rho() / p.r()) * PSI0_DEG.to_radians();
        assert!((last[1] - (phi_top - 0.03 / p.r())).abs() < 0.01 / p.r(), "phi {} (the top at {phi_top})", last[1]);
        assert!((last[2] - face.alpha).abs() < 0.012 && (last[3] - face.theta).abs() < 0.035, "end {last:?}");
        assert!(stair.loads[EDGE].max_friction_ratio < 1.23, "edge friction {}", stair.loads[EDGE].max_friction_ratio);
        assert!(run.trace.peak_u().iter().all(|u| u.abs() < 0.8), "peak u {:?}", run.trace.peak_u());
        assert_eq!(hand_overs, 1, "the idler rocked about the hand-over");
    }
}

/// Draw `draw` of the design study's `DRAWN` parameters ±10 % (`step::drawn`) of [`params`].
fn drawn(draw: u64) -> Params<f64> {
    step::drawn(step::static_builder(), draw)
}

/// The robot `flown` as its two-perch calibration on the edge sees it (`step::calibrated`).
fn calibrated(flown: Params<f64>) -> Params<f64> {
    step::calibrated(step::static_builder(), flown)
}

/// The same step (30 s) on drawn plants 1–20 (±10 %), the law and its references designed for
/// the robot as its perch calibration measures it ([`calibrated`]): **20 of 20** step onto the
/// top face (ideal sensors). With the nominal model's law instead, 4 of 20 (measured, not kept:
/// the 16 others tip 0.5–2.3 s after the start, before the move; the last session's 4 of 20 from
/// α* 142.4°, where 7 of the 20 robots have no balance at all);
/// [`the_perch_calibration_makes_the_arc_designs_robust`] says why. A draw whose calibrated
/// model had no balance somewhere along the arc would be refused (none is, from α* 146°; from
/// 142.4° 7 are). The floor perch at 165° with its own design holds the same draws for 10 s
/// (20 of 20, checked here too).
#[test]
fn the_step_onto_the_top_face_over_drawn_plants() {
    let mut done = 0;
    let mut failed = Vec::new();
    let mut floor_held = 0;
    let f = FloorPerch::new(FloatingPlant::on_floor(params(), 0.0), 165f64.to_radians()).unwrap();
    let floor_k = f.design(&DesignSettings::default()).unwrap().k_paper();
    for draw in 1..=20u64 {
        let model = calibrated(drawn(draw));
        let start_ok = (0..=20).all(|k| {
            let psi = PSI0_DEG.to_radians() * f64::from(k) / 20.0;
            FloorPerch::on_edge_arc(step_plant(model), alpha_at(psi), psi).is_ok()
        });
        // The floor perch on the same draw.
        let floor = fly_perch(&f, floor_k, &FloatingPlant::on_floor(drawn(draw), 0.0), &f.equilibrium.state());
        floor_held += usize::from(floor.end.completed());
        if !start_ok {
            println!("draw {draw}: refused, no balance along the arc for the calibrated model");
            failed.push((draw, "refused".to_string()));
            continue;
        }
        let (run, hand_overs, _) = fly_step(30.0, model, drawn(draw), sb_sim::closed_loop::Sensing::Ideal);
        let on_face = run.stair.is_some_and(|s| s.first_touchdown[2].is_some());
        println!("draw {draw}: {}; on the face {on_face}; {hand_overs} hand-overs; peak u {:?}", run.end, run.trace.peak_u());
        if run.end.completed() && on_face {
            done += 1;
        } else {
            failed.push((draw, run.end.to_string()));
        }
    }
    println!("{done} of 20 drawn plants step onto the top face (the floor perch: {floor_held} of 20 hold); failed: {failed:?}");
    assert!(done >= 19 && floor_held >= 19, "{done} of 20 step, {floor_held} of 20 hold on the floor");
}


/// Why the step needs the perch calibration, without flying: each drawn plant (1–20) linearized
/// and discretized at its own balance on the arc (the same α*, ψ*; its own θ*), closed with the
/// gain designed for the nominal model or for the calibrated one ([`calibrated`]), at three
/// points of the step's path. Measured (discrete spectral radius < 1):
///
/// | ψ* | α* | drawn plants with a balance | nominal K stable | calibrated K stable (worst radius) |
/// |---|---|---|---|---|
/// | 50° | 146.0° | 20 | 11 | 20 (0.99903) |
/// | 25° | 155.0° | 20 | 11 | 20 (0.99901) |
/// | 0° | 164.0° | 20 | 11 | 20 (0.99901) |
///
/// The nominal gain fails on the plants whose chassis moment differs: L_C alone ±10 % makes it
/// unstable (at ψ 25°, α* 153.2°: radius 1.077 at 0.9, 1.014 at 1.1, the robot balancing 12° and
/// 7° from the model's θ*), while the inertias, motor and friction constants ±10 % leave it at
/// 0.9990 (measured while diagnosing, not kept). The
/// floor perch's design holds all twenty (its dynamics change less with θ*). Calibrated from
/// two perches on the edge (the library's `calibration::calibrated_two`, what a climb's perch
/// procedure does), the model balances where the robot does and every drawn plant is stable.
#[test]
fn the_perch_calibration_makes_the_arc_designs_robust() {
    let settings = DesignSettings::default();
    let nominal = params();
    for psi_deg in [50.0f64, 25.0, 0.0] {
        let psi = psi_deg.to_radians();
        let alpha = alpha_at(psi);
        let k_nominal = FloorPerch::on_edge_arc(step_plant(nominal), alpha, psi).unwrap().design(&settings).unwrap().k_paper();
        let (mut with_balance, mut nominal_stable, mut calibrated_stable, mut worst) = (0, 0, 0, 0.0f64);
        for draw in 1..=20 {
            let flown = drawn(draw);
            let Ok(own) = FloorPerch::on_edge_arc(step_plant(flown), alpha, psi) else { continue };
            with_balance += 1;
            let d = own.design(&settings).unwrap();
            nominal_stable += usize::from(closed_loop_radius(&d, &k_nominal) < 1.0);
            let k_calibrated = FloorPerch::on_edge_arc(step_plant(calibrated(flown)), alpha, psi).unwrap().design(&settings).unwrap().k_paper();
            let r = closed_loop_radius(&d, &k_calibrated);
            worst = worst.max(r);
            calibrated_stable += usize::from(r < 1.0);
        }
        println!("| {psi_deg:.0} | {:.1} | {with_balance} | {nominal_stable} | {calibrated_stable} ({worst:.5}) |", alpha.to_degrees());
        assert_eq!(calibrated_stable, with_balance, "psi {psi_deg}: calibrated designs unstable on drawn plants");
        assert!(with_balance >= 19 && nominal_stable + 5 <= calibrated_stable, "psi {psi_deg}: {nominal_stable} of {with_balance} stable with the nominal gain");
    }
}

/// The top law ([`ArcMove::top_controller`]: the LQR of 0.8 × the arc perch at the top + 0.2 ×
/// the face perch, whose linearizations differ only in A's φ column) is stable on both
/// supports, where each support's own design is unstable on the other (discrete spectral
/// radius; measured: the face's gain on the arc at ψ 0° 1.0515, the arc's on the face 1.0339;
/// the top law on the face 0.99949, on the arc at ψ 0–10° 0.99917–0.99918).
/// The discrete spectral radius of design `d`'s plant closed with the gain `k` (the paper's
/// sign, ũ = K x̄).
fn closed_loop_radius(d: &sb_control::Design<f64>, k: &nalgebra::SMatrix<f64, 2, 8>) -> f64 {
    sb_control::riccati::spectral_radius(&(d.discrete.f + d.discrete.g * k)).unwrap()
}

#[test]
fn the_top_law_holds_both_supports() {
    let arc = arc_move(params());
    let settings = DesignSettings::default();
    let face = arc.face_perch().unwrap().design(&settings).unwrap();
    let k_top = arc.top_controller().unwrap().law.gain_at(0.0);
    let radius = closed_loop_radius;
    let on_face = radius(&face, &k_top);
    println!("top law on the face {on_face:.5}");
    assert!(on_face < 1.0);
    // The two supports' linearizations at the top: the same B, A the same but for its φ column.
    let top = FloorPerch::on_edge_arc(arc.plant, arc.alpha_at(0.0), 0.0).unwrap().linearize().unwrap();
    let flat = arc.face_perch().unwrap().linearize().unwrap();
    let db = (top.b - flat.b).amax() / flat.b.amax();
    let da = (top.a.columns(1, 5) - flat.a.columns(1, 5)).amax() / flat.a.amax();
    let dphi = (top.a.column(0) - flat.a.column(0)).amax();
    println!("at the top: |dB|/|B| {db:.1e}, A's other columns {da:.1e}, A's phi column differs by {dphi:.1}");
    assert!(db < 1e-6 && da < 1e-6 && dphi > 100.0);
    for psi_deg in [0.0f64, 2.0, 5.0, 10.0] {
        let psi = psi_deg.to_radians();
        let d = FloorPerch::on_edge_arc(arc.plant, arc.alpha_at(psi), psi).unwrap().design(&settings).unwrap();
        let (top, face_on_arc, arc_on_face) = (radius(&d, &k_top), radius(&d, &face.k_paper()), radius(&face, &d.k_paper()));
        println!("psi {psi_deg}: top law {top:.5}, the face's gain {face_on_arc:.5}, the arc's gain on the face {arc_on_face:.5}");
        assert!(top < 1.0 && face_on_arc > 1.01 && arc_on_face > 1.01);
    }
}

/// The step (30 s move) of the Table I robot with the modelled sensors (seeds 1–30, the default
/// sensor settings, the arc perches' own Kalman filters scheduled in φ* with a tenth of the
/// default process noise, `ArcMove::filter_settings`): **27 of 30 complete** (seeds 31–60 and
/// 61–90: 30 and 29 of 30); the three failures (4, 25, 29) tip on the face after reaching it.
/// What found it: with the default filter settings 15 of 30 (19 of 30 on seeds 31–60), the
/// treads stuck in stiction most of the move and θ drifting 0.3 rad below θ* over 3 s while the
/// estimate stays within 2 mrad of the state; not the joints' friction (all four Coulomb
/// constants × 0.3: 10 of 30, × 0.01: 9 of 30), not the encoders (sampled every 0.1 ms instead
/// of 0.5: 12 of 30), and the filter-plus-law loop is linearly stable at every arc point
/// (output-feedback radius 0.99899; the top law's 0.99917–0.99918 for ψ ≤ 30°), but the IMU's
/// noise: noiseless 30 of 30, a tenth of it 23, the gyro quiet 24, the accelerometer quiet 18.
/// Less process noise makes the filter lean on its model and average the IMU: accel_noise ×
/// 0.1 alone 21 of 30, friction_noise × 0.1 alone 22, both 27 (× 0.03 both: 19; accel_noise ×
/// 10: 1). Measured on the way, default filters (30 seeds unless said): the face perch's own
/// law switched in at the top 10 of 30; the top law from ψ 5°, 15°, 25°, 49° 4, 5, 3, 3 of 10;
/// eq (20)'s a_S on the arc law 0.02, 0.03, 0.045: 13, 19, 13; the move in 15, 20, 40 s: 10,
/// 18, 19; hysteresis 20–100 mrad instead of 5: no better.
#[test]
fn the_step_with_the_modelled_sensors() {
    let mut done = Vec::new();
    let mut failed = Vec::new();
    for seed in 1..=30u64 {
        let sensing = sb_sim::closed_loop::Sensing::Models(sb_sim::sensors::SensorSettings { seed, ..Default::default() });
        let (run, hand_overs, _) = fly_step(30.0, params(), params(), sensing);
        let on_face = run.stair.is_some_and(|s| s.first_touchdown[2].is_some());
        println!("seed {seed}: {}; on the face {on_face} at {:?}; {hand_overs} hand-overs", run.end, run.stair.map(|s| s.first_touchdown[2]));
        if run.end.completed() && on_face { done.push(seed) } else { failed.push(seed) }
    }
    println!("{} of 30 complete: {done:?}; failed {failed:?}", done.len());
    assert!(done.len() >= 25, "{} of 30 complete", done.len());
}
