//! The floor → edge transfer on the floating base (issue 16, `sb_sim::floating::transfer`,
//! `sb_control::transfer`): standing on the idler on the residential stair's lower floor with
//! the run against the edge (α = 164°, the touch of a robot perched on the floor at 165°), the
//! chassis swings over the edge in 3 s, u₁ ramps over 1 s (and on, until the tread-shaft
//! encoder sees the belt move: the idler has lifted), and the edge controller holds the edge
//! perch. The paper's gripping edge (μ_edge = 10⁶), μ = 0.8 on the floor, the treads' friction
//! from the edge's own normal force (`TreadFriction::EdgeNormal`: the paper's m g / sin α puts
//! 3.6 m g on the belt at 164°, where the edge presses it with ~10 N, and the σ_S = 8 robot
//! then cannot drive its belt to lift the idler: the unloading times out).
//! - The σ_S = 8 robot, ideal sensors: ends balanced on the edge within 0.01 rad of the perch
//!   where the transfer leaves it, the idler lifted, the edge pressed, the energy balance closed.
//! - The Table I robot: holds the perch lifted 2 cm up the edge (ideal sensors and seeds 1–10),
//!   not the one where the transfer leaves it (the idler just touching).
//! - A swing too fast for the chassis motor gives up in the safe state, with the reason.
//! - With the modelled sensors (the Kalman filter, seeds 1–10) the σ_S = 8 robot transfers,
//!   lifts the perch 2 cm up the edge and holds it.
//! - From the floor up the edge: the transfer, then a path from the edge perch to the main
//!   job's climb at α* = 150° and up it (ideal sensors, 8 s).
//! - The same with the modelled sensors, from the lifted perch, at a slow pace: up the tread in
//!   50 s, seeds 1–10 all reach its end (47/50 over seeds 1–50). Fast it does not hold (12 s:
//!   3/10; the failures saturate both motors and bounce on the edge); from rest at the lifted
//!   perch with a fresh controller and filter, 12 s, 2/10 (10/10 with the paper's m g / sin α).

use sb_control::transfer::{Abort, Phase};
use sb_model::{Params, Stair};
use sb_sim::closed_loop::Sensing;
use sb_sim::floating::FloatingPlant;
use sb_sim::floating::floor_perch::IDLER;
use sb_sim::floating::plant::EDGE;
use sb_sim::floating::transfer::{AfterHandover, Recording, TransferPose, fly_transfer, transfer_settings, transfer_table};

fn setup(sigma_s: Option<f64>) -> (FloatingPlant, TransferPose) {
    let mut b = Params::<f64>::builder();
    if let Some(s) = sigma_s {
        b.sigma_s = s;
    }
    let p = b.build().unwrap();
    let stair = Stair::<f64>::residential();
    let plant = sb_sim::transfer_scenario::transfer_plant(p, &stair, 1e6);
    let pose = TransferPose::new(&p, &stair, 164f64.to_radians()).unwrap();
    (plant, pose)
}

#[test]
fn the_sigma_s_8_robot_transfers_from_the_floor_to_the_edge() {
    let (plant, pose) = setup(Some(8.0));
    let table = transfer_table::<16>(&plant, &pose).unwrap();
    let p = *plant.params();
    let (run, phase) = fly_transfer(&plant, &pose, transfer_settings(&p, 3.0, 1.0, 10.0), AfterHandover::HOLD, 10.0, Sensing::Ideal, Recording::memory()).unwrap();
    let rec = run.stair.unwrap();
    let last = run.trace.q.last().unwrap();
    let err = (last[2] - pose.alpha).abs().max((last[3] - pose.edge.theta).abs());
    println!(
        "sigma_S 8: theta {:.2} -> {:.2} deg, u1 {:.3} -> {:.3} -> {:.3}; {}; {phase:?}; end w {:.4} alpha {:.2} theta {:.2} deg (error {err:.2e} rad); idler: {} changes, min normal {:.2} N, max ratio {:.3}; edge: min normal {:.2} N, max ratio {:.2}; peak u {:?}; energy residual {:.2e} J",
        pose.theta_floor.to_degrees(), pose.edge.theta.to_degrees(), table.u1[0], table.u1[15], table.unload_u1, run.end, last[0], last[2].to_degrees(), last[3].to_degrees(),
        rec.changes, rec.loads[IDLER].min_normal_force, rec.loads[IDLER].max_friction_ratio, rec.loads[EDGE].min_normal_force, rec.loads[EDGE].max_friction_ratio, run.trace.peak_u(), run.trace.energy_residual()
    );
    assert!(run.end.completed(), "{}", run.end);
    assert_eq!(phase, Phase::Balance);
    assert!(err < 0.01, "end error {err}");
    assert!(rec.changes >= 1, "the idler never lifted");
    assert!(rec.loads[EDGE].min_normal_force > 1.0, "the edge let go");
    assert!(rec.loads[IDLER].max_friction_ratio < plant.model.mu_floor, "the idler slid");
    assert!(run.trace.energy_residual().abs() < 1e-6);
}

/// The Table I robot: held where the transfer leaves it (w_S, the idler just touching) it tips
/// even with ideal sensors (5.2 s); lifted 2 cm up the edge it holds, with ideal sensors and
/// with the modelled ones (Kalman filter, seeds 1–10; the idler touches again and recovers in 3
/// of them), though the perch at 164° needs u₁* = 0.84 of its sprocket motor. Over seeds 1–30
/// (`switchblade transfer --seed N`, 2026-12-15): 30 of 30 held, 26 with the idler lifting once.
#[test]
fn the_table_one_robot_holds_the_lifted_perch_not_the_touching_one() {
    let (plant, pose) = setup(None);
    let p = *plant.params();
    println!("Table I at 164 deg: u1* = {:.3}", pose.edge.u[0]);
    assert!(pose.edge.u[0] > 0.8);
    let settings = transfer_settings(&p, 3.0, 1.0, 10.0);
    let (touching, phase) = fly_transfer(&plant, &pose, settings, AfterHandover::HOLD, 10.0, Sensing::Ideal, Recording::memory()).unwrap();
    println!("held at w_S: {}; {phase:?}; peak u {:?}", touching.end, touching.trace.peak_u());
    assert_eq!(phase, Phase::Balance, "the swing and the unloading complete");
    assert!(!touching.end.completed(), "{}", touching.end);
    let (mut held, mut once) = (0, 0);
    for seed in 0..=10 {
        let sensing = if seed == 0 { Sensing::Ideal } else { Sensing::Models(sb_sim::sensors::SensorSettings { seed, ..Default::default() }) };
        let (run, phase) = fly_transfer(&plant, &pose, settings, AfterHandover::LIFTED, 14.0, sensing, Recording::memory()).unwrap();
        let rec = run.stair.unwrap();
        println!("lifted, seed {seed} (0: ideal): {}; {phase:?}; changes {}; peak u {:?}", run.end, rec.changes, run.trace.peak_u());
        held += usize::from(run.end.completed() && phase == Phase::Balance);
        once += usize::from(rec.changes == 1);
    }
    println!("Table I, lifted perch: held {held} of 11, the idler lifting once in {once}");
    assert_eq!(held, 11, "held the lifted perch in {held} of 11 runs");
}

#[test]
fn a_swing_too_fast_gives_up_in_the_safe_state() {
    let (plant, pose) = setup(Some(8.0));
    let p = *plant.params();
    let (run, phase) = fly_transfer(&plant, &pose, transfer_settings(&p, 0.3, 1.0, 10.0), AfterHandover::HOLD, 3.0, Sensing::Ideal, Recording::memory()).unwrap();
    println!("0.3 s swing: {}; {phase:?}", run.end);
    assert!(matches!(phase, Phase::Safe(Abort::Tracking { phase: 0, .. })), "{phase:?}");
    let safe_from = run.trace.u.iter().position(|u| u[0] == 0.0 && u[1] == 0.0).unwrap();
    assert!(run.trace.u[safe_from..].iter().all(|u| u[0] == 0.0 && u[1] == 0.0), "motors off from the abort on");
}

/// The robot's own sensors (the Kalman filter, seeds 1–10): the transfer hands over when the
/// tread-shaft encoder sees the belt move (`floating::transfer::LIFT_OFF`), anchors the filter to
/// the pose the two contacts held, and the edge controller lifts the perch 2 cm up the edge in
/// 2 s and holds it: all ten end balanced there (within 3.3 mm and 1.6° of it after 14 s), the
/// idler lifted once and never touching again, its friction within 0.76 of the floor's 0.8.
/// Over seeds 1–30 (`switchblade transfer --param sigma_S=8 --seed N`, 2026-12-15): 29 of 30
/// (seed 19 tips).
///
/// What did not hold (2026-12-15, seeds 1–10): holding the perch where the transfer leaves it
/// (w_S, where the idler just touches the floor): the edge balance at 164° wanders ±2.5 mm in w
/// with the modelled sensors (as on the edge model alone), the idler touches again and the edge
/// controller, on two contacts, tips the robot; a timer hand-over with the lift held 5/10;
/// without the anchor the Kalman filter's α̂ is 0.33–0.41° off at the hand-over.
#[test]
fn with_the_modelled_sensors_the_robot_transfers_and_holds_a_lifted_perch() {
    let (plant, pose) = setup(Some(8.0));
    let p = *plant.params();
    let lifted = sb_model::equilibrium::equilibrium_at_w(&p, pose.w + AfterHandover::LIFTED.lift, pose.alpha).unwrap();
    let mut held = 0;
    for seed in 1..=10 {
        let sensing = Sensing::Models(sb_sim::sensors::SensorSettings { seed, ..Default::default() });
        let (run, phase) = fly_transfer(&plant, &pose, transfer_settings(&p, 3.0, 1.0, 10.0), AfterHandover::LIFTED, 14.0, sensing, Recording::memory()).unwrap();
        let last = run.trace.q.last().unwrap();
        let rec = run.stair.unwrap();
        println!(
            "seed {seed}: {}; {phase:?}; end w {:.4} (perch {:.4}) alpha {:.2} theta {:.2} deg; idler changes {}; idler friction <= {:.3}; peak u {:?}",
            run.end, last[0], lifted.w, last[2].to_degrees(), last[3].to_degrees(), rec.changes, rec.loads[IDLER].max_friction_ratio, run.trace.peak_u()
        );
        assert_eq!(phase, Phase::Balance, "seed {seed}");
        if run.end.completed() && rec.changes == 1 && (last[0] - lifted.w).abs() < 0.005 && (last[2] - pose.alpha).abs() < 2f64.to_radians() {
            held += 1;
        }
    }
    assert_eq!(held, 10, "held the lifted perch in {held} of 10 seeds");
}

/// From the lower floor to the top of the edge's climb (ideal sensors, the σ_S = 8 robot, the
/// paper's gripping edge): the transfer at α = 164°, then the edge controller along a path from
/// the edge perch to the README main job's climb at α* = 150° and up it to its end.
#[test]
fn from_the_floor_up_the_edge() {
    use sb_sim::scenario::{Kind, Scenario};
    let (plant, pose) = setup(Some(8.0));
    let p = *plant.params();
    let mut main = Scenario::preset(Kind::Climb);
    main.params.sigma_s = 8.0;
    let main_path = main.manifold_path(&p).unwrap();
    let (w0, w1) = main_path.w_range();
    let alpha = main.alpha;
    println!("main climb: alpha {:.1} deg, w {w0:.4} -> {w1:.4}", alpha.to_degrees());
    let path = sb_control::Path::new(&p, &[(pose.w, pose.alpha), (pose.w + 0.02, alpha), (w1, alpha)], 8).unwrap();
    let after = AfterHandover { path: Some(path), move_time: 8.0, ..AfterHandover::HOLD };
    let (run, phase) = fly_transfer(&plant, &pose, transfer_settings(&p, 3.0, 1.0, 10.0), after, 16.0, Sensing::Ideal, Recording::memory()).unwrap();
    let last = run.trace.q.last().unwrap();
    let rec = run.stair.unwrap();
    println!(
        "{}; {phase:?}; idler changes {}; end w {:.4} alpha {:.2} theta {:.2}; peak u {:?}; edge min normal {:.2} max ratio {:.2}; energy residual {:.2e} J",
        run.end, rec.changes, last[0], last[2].to_degrees(), last[3].to_degrees(), run.trace.peak_u(), rec.loads[EDGE].min_normal_force, rec.loads[EDGE].max_friction_ratio, run.trace.energy_residual()
    );
    assert!(run.end.completed(), "{}", run.end);
    assert!((last[0] - w1).abs() < 0.01 && (last[2] - alpha).abs() < 0.01, "end w {} alpha {}", last[0], last[2]);
    assert_eq!(rec.changes, 1, "the idler lifted once and never touched again");
    assert!(rec.loads[EDGE].min_normal_force > 1.0);
    assert!(run.trace.energy_residual().abs() < 1e-7);
}

/// From the floor up the edge with the robot's own sensors (the Kalman filter): the transfer,
/// the lift of 2 cm, 1 s at the lifted perch, then the path to the main job's α* = 150° and up
/// it to the tread's end in 50 s. Seeds 1–10 all reach the end within 1 cm and 1.2°.
///
/// The pace is what holds it (2026-12-15, seeds 1–10, the balance compensator): a 12 s climb
/// completes 3 of 10, 20 s 5, 30 s 8, 45 s 10; over seeds 1–50 (`cargo run --release --example
/// floor_climb_rates -- 50 50`, the first number the climb's seconds), 45 s 40/50, 50 s 47/50 (seed 19 tips in the transfer, as in
/// the lifted-perch test's 30 seeds; seed 39 runs past the tread's end at 35 s; seed 35 ends
/// 1.3° off α*), 60 s 46/50. The failures mid-climb saturate both motors and bounce on the edge
/// (w jumps by 2 cm between instants). The compensator's a_S is sharp: at 45 s, a_S = 0.05 or
/// 0.06 complete 25/30 (seeds 1–30), 0.04 13/30, 0.07 15/30, 0.08 1/30; the path's shape (the
/// 150° reached 0.5–2 cm up from the perch, or later) 16–25/30.
#[test]
fn with_the_modelled_sensors_from_the_floor_up_the_edge_at_a_slow_pace() {
    use sb_sim::scenario::{Kind, Scenario};
    use sb_sim::transfer_scenario::{CLIMB_SETTLE, TransferScenario, climb_path};
    let (plant, pose) = setup(Some(8.0));
    let p = *plant.params();
    let robot = sb_model::ParamsBuilder { sigma_s: 8.0, ..Default::default() };
    let main = Scenario { params: robot, ..Scenario::preset(Kind::Climb) };
    let (_, w1) = main.manifold_path(&p).unwrap().w_range();
    let alpha = main.alpha;
    // The path `switchblade transfer --climb` flies.
    let s = TransferScenario { params: robot, climb: Some(50.0), ..TransferScenario::default() };
    let path = climb_path(&s, &p, &pose).unwrap();
    let after = AfterHandover { path: Some(path), settle: CLIMB_SETTLE, move_time: 50.0, ..AfterHandover::LIFTED };
    let mut reached = 0;
    for seed in 1..=10 {
        let sensing = Sensing::Models(sb_sim::sensors::SensorSettings { seed, ..Default::default() });
        let (run, phase) = fly_transfer(&plant, &pose, transfer_settings(&p, 3.0, 1.0, 10.0), after, 60.0, sensing, Recording::memory()).unwrap();
        let last = run.trace.q.last().unwrap();
        println!(
            "seed {seed}: {}; {phase:?}; end w {:.4} of {w1:.4}, alpha {:.2} deg; peak u {:?}",
            run.end, last[0], last[2].to_degrees(), run.trace.peak_u()
        );
        assert_eq!(phase, Phase::Balance, "seed {seed}");
        if run.end.completed() && (last[0] - w1).abs() < 0.01 && (last[2] - alpha).abs() < 0.02 {
            reached += 1;
        }
    }
    assert_eq!(reached, 10, "reached the tread's end in {reached} of 10 seeds");
}

/// The approach in the same run (ideal sensors, the σ_S = 8 robot): perched on the idler at the
/// transfer's α, 2 cm short of the touch, the floor perch's design drives toward the step at
/// 1 cm/s; the run touches the edge (2.47 s), the sprocket's rate stops against the commanded
/// one, the approach hands over 50 ms later and the transfer lifts the perch and holds it (end
/// 2.5 mm short of it, 0.13° off α).
///
/// With the modelled sensors (the floor perch's filter, then the edge model's) 22 of seeds 1–50
/// hold from 2 cm back, 29 from 3 cm (`examples/approach_rates.rs`): the failures tip in the
/// transfer after a touch that turned the assembly by 0.5–4° before the hand-over. The floor law runs without eq (20)'s sprocket term: at 164° its a_S / sin α makes
/// the sprocket loop chatter at half the control rate.
#[test]
fn the_approach_touches_the_edge_and_hands_over_to_the_transfer() {
    use sb_control::approach::ApproachPhase;
    use sb_sim::floating::transfer::{ApproachStart, fly_approach};
    let (plant, pose) = setup(Some(8.0));
    let p = *plant.params();
    let lifted = sb_model::equilibrium::equilibrium_at_w(&p, pose.w + AfterHandover::LIFTED.lift, pose.alpha).unwrap();
    let (run, approach, phase, handed) =
        fly_approach(&plant, &pose, ApproachStart::DEFAULT, transfer_settings(&p, 3.0, 1.0, 10.0), AfterHandover::LIFTED, 18.0, Sensing::Ideal, Recording::memory()).unwrap();
    let rec = run.stair.unwrap();
    let last = run.trace.q.last().unwrap();
    // The plant's own touch: the edge contact closing.
    let touch = rec.first_touchdown[EDGE];
    println!(
        "{}; approach {approach:?} handed at {handed:?} s (the edge touched at {touch:?} s); transfer {phase:?}; end w {:.4} (perch {:.4}) alpha {:.2} theta {:.2} deg; stair changes {}; edge min normal {:.2} N; peak u {:?}",
        run.end, last[0], lifted.w, last[2].to_degrees(), last[3].to_degrees(), rec.changes, rec.loads[EDGE].min_normal_force, run.trace.peak_u()
    );
    assert_eq!(approach, ApproachPhase::Handed);
    assert_eq!(phase, Phase::Balance);
    assert!(run.end.completed(), "{}", run.end);
    let (handed, touch) = (handed.unwrap(), touch.unwrap());
    assert!(handed >= touch - 0.05 && handed <= touch + 0.1, "handed over at {handed} s, touched at {touch} s");
    assert!((last[0] - lifted.w).abs() < 0.005 && (last[2] - pose.alpha).abs() < 0.01, "end w {} alpha {}", last[0], last[2]);
}


/// The approach with the robot's own sensors (the σ_S = 8 robot): the floor perch's Kalman
/// filter while driving, the touch from the estimated sprocket rate, the transfer family picked
/// by the floor filter's α̂, the edge model's filter from the hand-over on. From 3 cm back, seeds
/// 1–10: at least 7 end on the lifted perch (measured 8: seeds 2 and 8 tip in the transfer after
/// the touch; 29 of seeds 1–50, `cargo run --release --example approach_rates -- 50 0.03`), and
/// every run hands over after the edge touched, never before.
#[test]
fn with_the_modelled_sensors_the_approach_reaches_the_lifted_perch_in_most_seeds() {
    use sb_control::approach::ApproachPhase;
    use sb_sim::floating::transfer::{ApproachStart, fly_approach};
    let (plant, pose) = setup(Some(8.0));
    let p = *plant.params();
    let lifted = sb_model::equilibrium::equilibrium_at_w(&p, pose.w + AfterHandover::LIFTED.lift, pose.alpha).unwrap();
    let start = ApproachStart { back: 0.03, ..ApproachStart::DEFAULT };
    let mut held = 0;
    for seed in 1..=10 {
        let sensing = Sensing::Models(sb_sim::sensors::SensorSettings { seed, ..Default::default() });
        let (run, approach, phase, handed) =
            fly_approach(&plant, &pose, start, transfer_settings(&p, 3.0, 1.0, 10.0), AfterHandover::LIFTED, 20.0, sensing, Recording::memory()).unwrap();
        let last = run.trace.q.last().unwrap();
        let touch = run.stair.unwrap().first_touchdown[EDGE];
        let ok = run.end.completed() && phase == Phase::Balance && (last[0] - lifted.w).abs() < 0.005 && (last[2] - pose.alpha).abs() < 0.02;
        println!("seed {seed}: {} ({}; approach {approach:?}, touch {touch:.2?} s, handed {handed:.2?} s)", if ok { "held" } else { "FAILED" }, run.end);
        if let (Some(h), Some(t)) = (handed, touch) {
            assert!(h > t, "seed {seed}: handed over at {h} s, before the edge touched at {t} s");
        }
        assert_ne!(approach, ApproachPhase::Driving, "seed {seed}: still driving at the end");
        held += usize::from(ok);
    }
    assert!(held >= 7, "{held} of 10 held");
}
