//! The climb of the edge joined to the step onto the top face (issue 16), on the floating
//! plant: the planned climb ends where the robot balances with the edge at the run's end
//! (`PlanSettings::end_alpha_min`), the edge leaves the run for the idler's arc, and the arc
//! move rolls the idler over the cylinder onto the face. One law for the whole maneuver:
//! `HandOver(edge, HandOver(arc, top))` (`sb_control::handover`; the arc and top laws of
//! `sb_sim::floating::step::ArcMove`), each hand-over on the estimate's φ, bumpless, watched as three phases
//! (`sb_control::sequence`: a deadline for each, a tracking limit, the safe state with its
//! reason).
//!
//! The treads' friction is eq (2) with the static normal force (as the arc tests), and the climb
//! law's compensator has no sprocket term (a_S = 0: eq 20's a_S / sin α is the paper's normal
//! force m g / sin α; with the static one it over-compensates, and the climb with the modelled
//! sensors tips 10–14 s in, where with a_S = 0 it reaches the arc).
//!
//! With the modelled sensors (the edge model's filters along the climb and the arc perches'
//! past the run's end, one schedule in φ*) 18 of 20 seeds complete; drawn plants 7 of 20. Not
//! yet: drawn plants with the sensors, the floor and the transfer before the climb, the
//! sequencer's phases.

mod step;

use sb_control::handover::{Direction, HandOver};
use sb_control::sequence::{Progress, Sequence, Watch};
use sb_control::planner::{PlanSettings, plan};
use sb_control::{Controller, ControllerSettings, DesignSettings, FrictionCompensator, NormRule, Reference, schedule};
use sb_model::{Coords, Params, Stair};
use sb_sim::closed_loop::{FallLimits, LoopSettings, Run, Sensing, run_flown};
use sb_sim::floating::FloatingHybrid;
use sb_sim::plant::Contacts;
use sb_sim::floating::step::{ArcMove, HYSTERESIS};
use step::step_plant;

/// The climb's end \[deg\]: on the arc the step starts from (`arc_perch.rs`: 4.6° above the
/// lowest α with a balance at the run's end).
const END_ALPHA_DEG: f64 = 146.0;
/// The climb's move \[s\], the hold at the run's end, the arc's move, the hold on the face.
const CLIMB: f64 = 20.0;
const AT_THE_END: f64 = 2.0;
const ARC: f64 = 30.0;
const ON_THE_FACE: f64 = 5.0;

/// The robot: Table I with σ_S = 8 (the robot until the design study names one; the
/// Table I robot has no positive torque margin on this climb), eq (2)'s static normal force.
fn robot() -> Params<f64> {
    builder().build().unwrap()
}

/// [`robot`]'s parameters.
fn builder() -> sb_model::ParamsBuilder {
    let mut b = step::static_builder();
    b.sigma_s = 8.0;
    b
}

struct Flight {
    run: Run,
    hand_overs: (u32, u32),
    plan_end: (f64, f64),
    worst_margin: f64,
    /// The face perch the maneuver ends at.
    face: sb_model::Equilibrium<f64>,
    /// The sequence's phase (or why it stopped) at the end, and when each phase began \[s\].
    progress: Progress,
    entered: [Option<f64>; 3],
}

/// Flies the whole maneuver with `sensing` on a plant with parameters `flown`, the plan, the
/// law and its references made for the robot `model`.
fn fly(model: Params<f64>, flown: Params<f64>, sensing: Sensing) -> Flight {
    let p = model;
    let stair = Stair::residential();
    let settings = PlanSettings { end_clearance: 0.0, end_alpha_min: END_ALPHA_DEG.to_radians(), ..PlanSettings::default() };
    let planned = plan(&p, &stair, &settings).unwrap();
    let path = planned.path;
    let design = DesignSettings::default();
    let (table, designs) = schedule::<f64, 5>(&p, &path, &design, NormRule::None).unwrap();
    // The climb scenario's law: the planned path's schedule, eq (20) with the climb's
    // compensator.
    let edge = Controller::new(table, ControllerSettings { friction: FrictionCompensator::new(0.0, 0.04, 0.05, 0.04).unwrap(), ..ControllerSettings::default() });
    let end = path.at(&p, 1.0).unwrap();
    // The far end starts off the floor: no transfer here.
    let no_floor = |p: Params<f64>| {
        let mut plant = step_plant(p);
        plant.terrain.floor = None;
        plant
    };
    let (plant, flown_plant) = (no_floor(p), no_floor(flown));
    let arc = ArcMove { plant, psi0: end.alpha - core::f64::consts::FRAC_PI_2, alpha0: end.alpha, phi0: end.phi };
    let arc_start = CLIMB + AT_THE_END;
    // The maneuver watched (`sb_control::sequence`): the climb left (the arc entered) by half
    // the arc's move, the arc (the top law entered) by its end, |α̂ − α*|, |θ̂ − θ*| ≤ 0.6 rad
    // (the fall limits' 1 rad less a margin to stop in).
    let chain = HandOver::new(edge, arc.law().unwrap(), end.phi, HYSTERESIS, Direction::Decreasing).unwrap();
    let end_time = arc_start + ARC + ON_THE_FACE;
    let watch = Watch { h: 0.01, deadlines: [arc_start + ARC / 2.0, arc_start + ARC, end_time], max_error: 0.6 };
    let mut law = Sequence::new(chain, watch).unwrap();
    let mut reference = |t: f64| -> Result<Reference<f64>, String> {
        if t < arc_start {
            path.reference(&p, t.min(CLIMB), CLIMB).map_err(|e| e.to_string())
        } else {
            arc.reference(t, arc_start, ARC)
        }
    };
    // At rest at the path's start: the flown robot's own balance there (eq 17 with its
    // parameters), as the climb scenario starts a drawn plant.
    let start = path.at(&p, 0.0).unwrap();
    let q0: Coords<f64> = sb_model::equilibrium::equilibrium_at_w(&flown, start.w, start.alpha).map_or(start.coords(), |e| e.coords());
    // The contact leaves the run by design: no "left the tread".
    let limits = FallLimits { tread_margin: f64::INFINITY, ..Default::default() };
    let loop_settings = LoopSettings { duration: end_time, sensing, limits, ..Default::default() };
    let h = FloatingHybrid::new(&flown_plant, &q0, &Coords::zeros(), Contacts::stuck(), loop_settings.tolerances).unwrap();
    // With the modelled sensors: the edge model's filters at the climb's design points and the
    // arc perches' past the run's end (`ArcMove::observer_designs`), one schedule in φ* (the
    // run's end is the climb's last point; the arc's own there is the same pose and is left
    // out); the top law runs on it too.
    let mut filters = match sensing {
        Sensing::Ideal => None,
        _ => {
            let h = loop_settings.h;
            let mut all: Vec<_> = designs.iter().map(|d| sb_control::observer_design(&p, &d.equilibrium, h, &sb_control::ObserverSettings::default()).unwrap()).collect();
            all.extend(arc.observer_designs(h).unwrap().into_iter().filter(|d| d.equilibrium.phi < end.phi - 1e-9));
            Some(sb_control::Observer::new(sb_control::ObserverSchedule::from_designs(&<[_; 9]>::try_from(all).unwrap(), p.g())))
        }
    };
    let estimator = filters.as_mut().map(|f| f as &mut dyn sb_control::Estimator<f64>);
    let run = run_flown(h, &mut law, estimator, &mut reference, &loop_settings, &mut |_| {}, None).unwrap();
    let (w, a) = (path.w(), path.alpha());
    Flight {
        run,
        hand_overs: (law.law.hand_overs(), law.law.after.hand_overs()),
        progress: law.progress(),
        entered: law.entered(),
        plan_end: (*w.last().unwrap(), a.last().unwrap().to_degrees()),
        worst_margin: planned.worst_margin,
        face: arc.face_perch().unwrap().equilibrium,
    }
}

/// The Table I robot with σ_S = 8, ideal sensors: the planned climb ends at the run's end
/// (w = ℓ = 0.252 m, α* = 146°; worst torque margin 0.531), the edge leaves the run for the
/// idler's arc (one part change, no impact), the law hands over once to the arc law and once to
/// the top law, and the idler ends on the top face 3 cm past the cylinder's top, within 0.002
/// rad (α) and 0.005 rad (θ) of the face perch 5 s after, the edge's friction ≤ 1.513 × normal
/// (the arc's start at ψ = 56° needs tan 56° = 1.483 at rest), |u| ≤ 0.44.
#[test]
fn the_climb_goes_on_over_the_arc_onto_the_top_face() {
    let f = fly(robot(), robot(), Sensing::Ideal);
    let run = &f.run;
    let stair = run.stair.unwrap();
    let last = run.trace.q.last().unwrap();
    let edge = stair.loads[sb_sim::floating::plant::EDGE];
    println!(
        "plan ends at w {:.4} m, alpha {:.1} deg (worst margin {:.3}); {}; hand-overs edge->arc {}, arc->top {}; stair changes {}, edge part at the end {:?} after {} changes; idler on the face at {:?} s; edge friction <= {:.3} x normal, normal >= {:.2} N; end (phi, alpha, theta) ({:.4}, {:.4}, {:.4}); peak u {:?}",
        f.plan_end.0, f.plan_end.1, f.worst_margin, run.end, f.hand_overs.0, f.hand_overs.1, stair.changes, stair.edge_part.0, stair.edge_part.1, stair.first_touchdown[2], edge.max_friction_ratio, edge.min_normal_force, last[1], last[2], last[3], run.trace.peak_u()
    );
    assert!(run.end.completed(), "{}", run.end);
    let p = robot();
    assert!((f.plan_end.0 - p.tread_length()).abs() < 1e-12 && (f.plan_end.1 - END_ALPHA_DEG).abs() < 1e-9, "{:?}", f.plan_end);
    assert_eq!(f.hand_overs, (1, 1));
    // Off the run onto the idler's arc once, and off the arc onto the face (the edge open).
    assert_eq!(stair.edge_part, (None, 1));
    assert!(stair.first_touchdown[2].is_some(), "the idler never reached the top face");
    let face = f.face;
    assert!((last[2] - face.alpha).abs() < 0.003 && (last[3] - face.theta).abs() < 0.006, "end {last:?}, face perch {face:?}");
    assert!(edge.max_friction_ratio < 1.52 && run.trace.peak_u().iter().all(|u| u.abs() < 0.45), "{edge:?}, {:?}", run.trace.peak_u());
    assert!(f.worst_margin > 0.5, "{}", f.worst_margin);
    // The sequence ran its three phases in order and is holding the last.
    assert_eq!(f.progress, Progress::Running { phase: 2 });
    let [Some(e0), Some(e1), Some(e2)] = f.entered else { panic!("{:?}", f.entered) };
    assert!(e0 == 0.0 && e0 < e1 && e1 < e2, "{:?}", f.entered);
}

/// Draw `draw` of the design study's `DRAWN` parameters ±10 % (`step::drawn`) of [`robot`].
fn drawn(draw: u64) -> Params<f64> {
    step::drawn(builder(), draw)
}

/// `flown` as its two-perch calibration on the edge measures it (`step::calibrated`).
fn calibrated(flown: Params<f64>) -> Params<f64> {
    step::calibrated(builder(), flown)
}

/// The same maneuver on drawn plants 1–20 (the design study's `DRAWN` ±10 %), the plan, the
/// law and its references made for the robot each one's two-perch calibration measures: **20
/// of 20** end on the face (ideal sensors), each with one hand-over into the top law, 17 with
/// one edge → arc hand-over and 3 with three (the idler rolling back onto the run once).
#[test]
fn over_drawn_plants() {
    let mut done = Vec::new();
    let mut failed = Vec::new();
    for draw in 1..=20u64 {
        let flown = drawn(draw);
        let model = calibrated(flown);
        let f = fly(model, flown, Sensing::Ideal);
        let on_face = f.run.stair.is_some_and(|s| s.first_touchdown[2].is_some());
        println!("draw {draw}: {}; on the face {on_face}; hand-overs {:?}; peak u {:?}", f.run.end, f.hand_overs, f.run.trace.peak_u());
        if f.run.end.completed() && on_face { done.push(draw) } else { failed.push(draw) }
        assert!(f.hand_overs.1 == 1 && matches!(f.hand_overs.0, 1 | 3), "draw {draw}: hand-overs {:?}", f.hand_overs);
    }
    println!("{} of 20: failed {failed:?}", done.len());
    assert!(done.len() >= 19, "{} of 20: failed {failed:?}", done.len());
}

/// The maneuver with the robot's own sensors (seeds 1–20, the default sensor settings): **18 of
/// 20 complete**, each ending in the sequence's last phase; the two others (17, 20) roll back
/// onto the run from the face after the climb's deadline and the sequence stops them (safe
/// state, `Timeout` of phase 0 at 41.7 and 43.2 s) before they tip. The
/// filters: the edge model's along the climb (the defaults), the arc perches' with a tenth of
/// the process noise (`ArcMove::filter_settings`: with the defaults 0 of 20, every seed tipping
/// on the arc 13–14 s into its move).
#[test]
fn with_the_modelled_sensors() {
    let mut done = Vec::new();
    let mut failed = Vec::new();
    for seed in 1..=20u64 {
        let f = fly(robot(), robot(), Sensing::Models(sb_sim::sensors::SensorSettings { seed, ..Default::default() }));
        let on_face = f.run.stair.is_some_and(|s| s.first_touchdown[2].is_some());
        println!("seed {seed}: {}; on the face {on_face}; hand-overs {:?}; {:?}, phases from {:?}", f.run.end, f.hand_overs, f.progress, f.entered);
        if f.run.end.completed() && on_face {
            done.push(seed);
            assert_eq!(f.progress, Progress::Running { phase: 2 }, "seed {seed}");
        } else {
            failed.push(seed);
            // The sequence stopped it, with the reason, before the fall.
            assert!(matches!(f.progress, Progress::Safe(_)), "seed {seed}: {:?}", f.progress);
        }
    }
    println!("{} of 20 complete: {done:?}; failed {failed:?}", done.len());
    assert!(done.len() >= 16, "{} of 20 complete; failed {failed:?}", done.len());
}

/// Drawn plants (1–20, ±10 %) with the modelled sensors (seed 100 + draw), the plan and the law
/// made for each one's calibration (its moments exact: the IMU's measurement at rest is not
/// modelled here): **7 of 20** complete. Four tip in the climb 12–15 s in (draws 2, 7, 13, 17),
/// nine near or on the face (37–47 s); the sequence stops 11 of the 13 first (tracking beyond
/// 0.6 rad, or the climb's phase re-entered past its deadline). Not robust yet (issue 16): this
/// test guards the rate.
#[test]
fn over_drawn_plants_with_the_modelled_sensors() {
    let mut done = 0;
    for draw in 1..=20u64 {
        let flown = drawn(draw);
        let f = fly(calibrated(flown), flown, Sensing::Models(sb_sim::sensors::SensorSettings { seed: draw + 100, ..Default::default() }));
        let on_face = f.run.stair.is_some_and(|s| s.first_touchdown[2].is_some());
        println!("draw {draw}: {}; on the face {on_face}; hand-overs {:?}; {:?}", f.run.end, f.hand_overs, f.progress);
        done += usize::from(f.run.end.completed() && on_face);
    }
    println!("{done} of 20 drawn plants complete with the modelled sensors");
    assert!(done >= 5, "{done} of 20");
}
