//! The floating base held on the edge (`sb_sim::floating`, issue 16) against the edge model it
//! must reproduce, and against physics:
//! - point by point, in every contact mode: the floating plant's q̈ (from z̈ and the contact's
//!   ẅ), its stiction torques λ₂, λ₃ and the chassis's acceleration (the IMU's) are the edge
//!   model's, over random states;
//! - at rest at a balance point with the balance torques, the edge's contact force (normal plus
//!   rolling friction) carries the robot's weight, and nothing accelerates;
//! - over the 10 s closed-loop balance run of Table II with ideal sensors, the two plants'
//!   trajectories agree to 1e-6 rad with the same contact-mode changes at the same times, the
//!   floating run's energy balance closes to 1e-8 J, and the edge pushes (normal force > 0)
//!   throughout;
//! - with the modelled sensors and the Kalman filter, over seeds 1–10, both plants hold the
//!   balance in every run with the same RMS tread error (why not the same trajectory: below).

use nalgebra::Vector3;
use proptest::prelude::*;
use sb_model::constraints::basis_columns;
use sb_model::{Coords, Input, Mode, Params, horizontal_equilibrium};
use sb_sim::floating::{FbContacts, FloatingHybrid, FloatingPlant};
use sb_sim::hybrid::Flown;
use sb_sim::integrator::Tolerances;
use sb_sim::plant::{Contacts, Plant};
use sb_sim::scenario::{Kind, Scenario, simulate};

const MODES: [Mode; 4] = [Mode::NoSlip, Mode::Tread, Mode::Chassis, Mode::TreadChassis];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// On the run (0 ≤ w < ℓ = 0.252 m; past its ends the floating base's belt is an arc, where
    /// eq 12's infinite run is not the robot's: `FloatingHybrid::new` latches the arc there).
    #[test]
    fn each_mode_is_the_edge_models_eq_12(
        w in 0.0..0.25f64, phi in -20.0..20.0f64, alpha in 0.3..2.8f64, theta in -0.5..3.5f64,
        v in prop::array::uniform3(-3.0..3.0f64), u in prop::array::uniform2(-1.0..1.0f64),
        mode in 0..4usize, slips in prop::array::uniform2(prop::bool::ANY),
    ) {
        let p = Params::<f64>::switchblade();
        let mode = MODES[mode];
        let k = match mode { Mode::NoSlip => 3, Mode::Tread | Mode::Chassis => 2, Mode::TreadChassis => 1 };
        let s = basis_columns(&p, mode, false);
        let mut vk = Vector3::from(v);
        for i in k..3 { vk[i] = 0.0; }
        let q = Coords::new(w, phi, alpha, theta);
        let qd: Coords<f64> = s * vk;
        let sign = |b: bool| if b { 1.0 } else { -1.0 };
        let c = Contacts {
            mode,
            tread_slip: if mode.tread_stiction() { 0.0 } else { sign(slips[0]) },
            chassis_slip: if mode.chassis_stiction() { 0.0 } else { sign(slips[1]) },
            impact_loss: 0.0,
        };
        let u = Input::new(u[0], u[1]);
        let edge = Plant::new(p).evaluate(&c, &q, &qd, &u).unwrap();
        let floating_plant = FloatingPlant::new(p);
        let floating = FloatingHybrid::new(&floating_plant, &q, &qd, c, Tolerances::default()).unwrap();
        let qdd = floating.acceleration(&u).unwrap();
        let scale = edge.qdd.amax().max(1.0);
        prop_assert!((qdd - edge.qdd).amax() <= 1e-9 * scale, "q̈ {:?} vs {:?}", qdd, edge.qdd);
        let (z, zd) = floating.floating_state();
        let e = floating_plant.evaluate(&FbContacts::on_edge(c), &z, &zd, &u).unwrap();
        let fscale = edge.tread_force.abs().max(edge.chassis_force.abs()).max(1.0);
        prop_assert!((e.tread_force - edge.tread_force).abs() <= 1e-9 * fscale);
        prop_assert!((e.chassis_force - edge.chassis_force).abs() <= 1e-9 * fscale);
        // The IMU's acceleration, from z̈ on the floating plant, is the edge model's kinematics.
        let a_edge = sb_model::kinematics::chassis_acceleration(&p, &q, &qd, &edge.qdd);
        let a_float = floating.chassis_acceleration(&u);
        prop_assert!((a_float - a_edge).amax() <= 1e-9 * a_edge.amax().max(1.0), "{:?} vs {:?}", a_float, a_edge);
        // The recovered edge state is the one embedded.
        let (q_back, qd_back) = floating.state();
        prop_assert!((q_back - q).amax() < 1e-12 && (qd_back - qd).amax() < 1e-11);
    }
}

#[test]
fn at_a_balance_point_the_edge_carries_the_weight() {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    let plant = FloatingPlant::new(p);
    let (z, zd) = plant.floating_state(&e.coords(), &Coords::zeros());
    let ev = plant.evaluate(&FbContacts::on_edge(Contacts::stuck()), &z, &zd, &e.u).unwrap();
    // At rest, up to the regularization of the held rows (they give way by δ D λ ≈ 1e-11 m/s²).
    assert!(ev.zdd.amax() < 1e-10, "z̈ at rest on balance: {:?}", ev.zdd);
    let c = plant.contact(&z, &zd);
    let force = c.normal * ev.normal_force + c.tangent * ev.edge_friction;
    let weight = p.m() * p.g();
    assert!(force[0].abs() < 1e-10 * weight, "horizontal {}", force[0]);
    assert!((force[1] - weight).abs() < 1e-10 * weight, "vertical {} vs m g = {weight}", force[1]);
    assert!(ev.normal_force > 0.0);
}

/// Largest differences between the two plants' runs of `s`: (angles [rad], w [m]), after
/// checking that both complete with the same mode changes at the same times.
fn compare(s: &Scenario) -> (f64, f64, sb_sim::scenario::Outcome) {
    let edge = simulate(s).unwrap();
    let floating = simulate(&Scenario { floating_base: true, ..*s }).unwrap();
    assert!(edge.run.end.completed() && floating.run.end.completed(), "{} / {}", edge.run.end, floating.run.end);
    let (a, b) = (&edge.run.trace, &floating.run.trace);
    assert_eq!(a.t.len(), b.t.len());
    assert!(!a.events.is_empty());
    assert_eq!(a.events.len(), b.events.len(), "mode changes: edge {} vs floating {}", a.events.len(), b.events.len());
    for (x, y) in a.events.iter().zip(&b.events) {
        assert_eq!((x.kind, x.mode), (y.kind, y.mode), "at t = {}", x.t);
        assert!((x.t - y.t).abs() < 1e-6, "event at {} vs {}", x.t, y.t);
    }
    let (mut angles, mut w) = (0.0f64, 0.0f64);
    for (qa, qb) in a.q.iter().zip(&b.q) {
        w = w.max((qa[0] - qb[0]).abs());
        for i in 1..4 {
            angles = angles.max((qa[i] - qb[i]).abs());
        }
    }
    (angles, w, floating)
}

fn energy_residual(o: &sb_sim::scenario::Outcome) -> f64 {
    o.run.trace.energy_residual()
}

#[test]
fn the_balance_run_is_the_edge_models_with_ideal_sensors() {
    let s = Scenario { ideal_sensors: true, ..Scenario::preset(Kind::Balance) };
    let (angles, w, floating) = compare(&s);
    println!("ideal sensors: max |Δ angle| = {angles:.2e} rad, |Δw| = {w:.2e} m, {} mode changes", floating.run.trace.events.len());
    assert!(angles < 1e-6 && w < 1e-6);
    let residual = energy_residual(&floating);
    println!("floating energy balance residual {residual:.2e} J");
    assert!(residual.abs() < 1e-8, "energy balance {residual:e} J");
    let load = floating.run.edge_load.expect("the floating plant reports its edge load");
    println!("edge load: min normal force {:.3} N, max |friction| / normal {:.4}", load.min_normal_force, load.max_friction_ratio);
    assert!(load.min_normal_force > 0.0, "the edge pulled: {load:?}");
    assert!(simulate(&s).unwrap().run.edge_load.is_none(), "the edge model has no normal force to report");
}

/// With the modelled sensors the two runs part early, not because the plants differ: the
/// encoders stamp each edge with the next tick of their clock, so a crossing that the two plants
/// place 1e-12 s apart lands on different ticks once in a while, and the loop carries the
/// difference on. Here it happens in the first period: the encoder model starts each shaft
/// exactly on an edge boundary (angle 0, A↑), and with the treads stuck the shaft angle is 0 up
/// to rounding, so the two plants' rounding (1e-16 rad) makes different spurious edges (the edge
/// model's first reading carries the estimator's REPEATED_TIMESTAMP and INVALID_TRANSITION
/// faults). Started mid-cell instead, the runs part at 0.69 s, on one tick of a like-edge
/// timing. What must agree is the outcome, over seeds.
#[test]
fn the_balance_runs_hold_alike_with_the_modelled_sensors() {
    let (mut held, mut rms) = ([0usize; 2], [0.0f64; 2]);
    let seeds = 1..=10u64;
    for seed in seeds.clone() {
        let s = Scenario { seed, ..Scenario::preset(Kind::Balance) };
        for (i, floating_base) in [false, true].into_iter().enumerate() {
            let o = simulate(&Scenario { floating_base, ..s }).unwrap();
            held[i] += usize::from(sb_sim::study::held(&o));
            rms[i] += o.run.trace.table_two().rms_tread_error / 10.0;
            if let Some(load) = o.run.edge_load {
                assert!(load.min_normal_force > 0.0, "seed {seed}: the edge pulled: {load:?}");
            }
        }
    }
    println!("modelled sensors, seeds 1-10: held edge {}/10, floating {}/10; mean RMS tread error {:.4} vs {:.4} rad", held[0], held[1], rms[0], rms[1]);
    assert_eq!(held, [10, 10]);
    assert!((rms[1] - rms[0]).abs() < 0.1 * rms[0], "RMS tread error {rms:?}");
}
