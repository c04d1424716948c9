//! One step of the staircase, the whole maneuver (issue 16, `sb_sim::floating::staircase`):
//! perched on the floor 2 cm short of the touch, the approach, the transfer, the planned climb,
//! the arc onto the top face, the face perch, one law watched as six phases.

mod step;

use sb_control::sequence::Progress;
use sb_model::{Params, Stair};
use sb_sim::closed_loop::Sensing;
use sb_sim::floating::staircase::{PHASES, StepFlight, StepTimes, TOUCH_ALPHA_DEG, fly_step, maneuver};
use sb_sim::floating::transfer::Recording;

/// Table I with σ_S = 8, eq (2)'s static normal force (the arc's and the joined climb's robot).
fn robot() -> Params<f64> {
    let mut b = step::static_builder();
    b.sigma_s = 8.0;
    b.build().unwrap()
}

fn fly(sensing: Sensing) -> StepFlight {
    let p = robot();
    fly_step(&p, &p, &Stair::residential(), 0.02, StepTimes::default(), sensing, Recording::memory()).unwrap()
}

/// The maneuver's plan starts where the transfer hands over: the planner's start row is the
/// touch's α (162°) and its first knot the two-contact pose's w_S(α) (0.1208 m), and it ends at
/// the run's end (w = ℓ) at α* 151°, the arc's start (ψ₀ 61°).
#[test]
fn the_plan_starts_at_the_touch() {
    let p = robot();
    let m = maneuver(&p, &Stair::residential(), 0.02, StepTimes::default(), Sensing::Ideal).unwrap();
    let (w, a) = (m.plan.path.w(), m.plan.path.alpha());
    println!("plan w {:.4} -> {:.4} m, alpha {:.2} -> {:.2} deg, worst margin {:.3}; pose w {:.4} m", w[0], w.last().unwrap(), a[0].to_degrees(), a.last().unwrap().to_degrees(), m.plan.worst_margin, m.pose.w);
    assert!((a[0].to_degrees() - TOUCH_ALPHA_DEG).abs() < 1e-9 && (w[0] - m.pose.w).abs() < 1e-12, "{} {} {}", a[0].to_degrees(), w[0], m.pose.w);
    assert!((w.last().unwrap() - p.tread_length()).abs() < 1e-12 && a.last().unwrap().to_degrees() >= 146.0 - 1e-9);
    assert!((m.arc.alpha0 - a.last().unwrap()).abs() < 1e-12 && m.plan.worst_margin > 0.4);
}

/// With ideal sensors the whole step completes: the touch is seen 2.5 s in (2 cm at 1 cm/s
/// after a 1 s ease-in), the swing and the unloading take their 3 s and 1 s, the idler lifts
/// 6.65 s in and the climb runs its 20 s and the 2 s hold, the arc law takes over 31.2 s in and
/// the top law 45.4 s in, once each; the run ends at the face perch (α within 2e-4 rad, θ within
/// 1e-3 rad), the sequence holding its last phase, |u| ≤ 1.
#[test]
fn one_step_with_ideal_sensors() {
    let f = fly(Sensing::Ideal);
    let last = f.run.trace.q.last().unwrap();
    println!("{}; {:?}; hand-overs {:?}; entered {:?}; transfer {:?}; end (alpha, theta) ({:.5}, {:.5}), face ({:.5}, {:.5}); peak u {:?}", f.run.end, f.progress, f.hand_overs, f.entered, f.transfer, last[2], last[3], f.face.alpha, f.face.theta, f.run.trace.peak_u());
    assert!(f.on_the_face, "{}", f.run.end);
    assert_eq!(f.progress, Progress::Running { phase: (PHASES - 1) as u8 });
    assert_eq!(f.hand_overs, (1, 1));
    let entered: Vec<f64> = f.entered.iter().map(|e| e.expect("every phase entered")).collect();
    assert!(entered.windows(2).all(|w| w[0] < w[1]), "{entered:?}");
    assert!((2.0..3.5).contains(&entered[1]), "the touch at {}", entered[1]);
    assert!((entered[2] - entered[1] - 3.0).abs() < 0.05 && (6.0..8.0).contains(&entered[3]), "{entered:?}");
    assert!((last[2] - f.face.alpha).abs() < 2e-4 && (last[3] - f.face.theta).abs() < 1e-3);
}

/// With the robot's own sensors (seeds 1–10, the default sensor settings) the step seldom
/// completes in **8 of 10** (seeds 1, 3–9; 51 of seeds 1–100), 5 of 10 without the climb's
/// command eased in at the hand-over (`staircase::HANDOVER_BLEND`); none falls under the
/// law (6 of 10 before the re-land guard: the
/// idler landing on the floor again 0.5–1.5 s after the hand-over, where the edge controller,
/// whose model is the edge's, threw the chassis back). With the guard those landings return to
/// the unloading and, when the lift-offs keep landing, end in the sequence's safe state (module
/// docs of `sb_sim::floating::staircase`). Guarded here, not robust (issue 16).
#[test]
fn one_step_with_the_modelled_sensors() {
    let (mut done, mut fell, mut relanded) = (Vec::new(), Vec::new(), Vec::new());
    for seed in 1..=10u64 {
        let f = fly(Sensing::Models(sb_sim::sensors::SensorSettings { seed, ..Default::default() }));
        let last = f.run.trace.q.last().unwrap();
        println!("seed {seed}: {}; {:?}; hand-overs {:?}; re-landed {}; entered {:?}; end (alpha, theta) errors ({:+.4}, {:+.4})", f.run.end, f.progress, f.hand_overs, f.relands, f.entered, last[2] - f.face.alpha, last[3] - f.face.theta);
        if f.on_the_face {
            done.push(seed);
        }
        // Fell (or left the model) while the law still ran, not after the sequence stopped in
        // the safe state.
        if !f.run.end.completed() && matches!(f.progress, Progress::Running { .. }) {
            fell.push(seed);
        }
        if f.relands > 0 {
            relanded.push(seed);
        }
    }
    println!("{} of 10 complete: {done:?}; fell under the law {fell:?}; the idler landed again in {relanded:?}", done.len());
    assert!(done.len() >= 6, "{} of 10", done.len());
    // Without the re-land guard 6 of these 10 fell under the law (the edge controller throwing
    // the chassis back on two contacts); with it the landings end in the unloading's law and,
    // after its retries, the sequence's safe state.
    assert!(fell.len() <= 3 && relanded.len() >= 4, "fell {fell:?}, re-landed {relanded:?}");
}

/// Where the robot is, from the floating base's own coordinates (the trace's p_S, what the
/// pictures draw): at the start the idler's axis is r above the lower floor (y = ρ − rise + r)
/// and the drive brings the sprocket 2 cm toward the riser (−x) before the touch; on the climb
/// (contact on the run) p_S is the edge model's p_S of q to 1e-9 m (4e-12 measured); at the end the idler's axis
/// is r above the top face (y = ρ + r) over it (x < 0): the robot stands on the next tread.
#[test]
fn from_the_floor_onto_the_top_face_in_the_floating_coordinates() {
    let p = robot();
    let stair: Stair<f64> = Stair::residential();
    let f = fly(Sensing::Ideal);
    let tr = &f.run.trace;
    assert_eq!(tr.sprocket.len(), tr.q.len());
    let idler = |i: usize| {
        let (_, d) = sb_model::kinematics::tread_frame(tr.q[i][2]);
        [tr.sprocket[i][0] + d.x * p.tread_length(), tr.sprocket[i][1] + d.y * p.tread_length()]
    };
    let at = |t: f64| tr.t.iter().position(|&s| s >= t - 1e-9).unwrap();
    let touch = at(f.entered[1].unwrap());
    let (start, end) = (idler(0), idler(tr.q.len() - 1));
    let drive = tr.sprocket[touch][0] - tr.sprocket[0][0];
    println!("idler at the start ({:.5}, {:.5}), at the end ({:.5}, {:.5}); the drive moved p_S {drive:+.4} m in x", start[0], start[1], end[0], end[1]);
    assert!((start[1] - (p.rho() - stair.rise + p.r())).abs() < 1e-6, "{start:?}");
    assert!((drive + 0.02).abs() < 3e-3, "{drive}");
    let mut worst: f64 = 0.0;
    // To half a second before the arc law: the edge leaves the run for the idler's arc a
    // little before the filter's φ̂ says so (31.07 s against 31.25 s).
    for i in at(f.entered[3].unwrap() + 1.0)..at(f.entered[4].unwrap() - 0.5) {
        let on_edge = sb_model::pose(&p, &sb_model::Coords::from(tr.q[i])).sprocket;
        let e = (on_edge.x - tr.sprocket[i][0]).abs().max((on_edge.y - tr.sprocket[i][1]).abs());
        worst = worst.max(e);
    }
    println!("on the climb |p_S - pose(q).p_S| <= {worst:.2e} m");
    assert!(worst < 1e-9, "{worst}");
    assert!((end[1] - (p.rho() + p.r())).abs() < 1e-4 && end[0] < 0.0, "{end:?}");
}
