//! Successive steps in one run (issue 16, `sb_sim::floating::steps`): the stair repeating in
//! the plant, each step's maneuver the next one's start.

mod step;

use sb_model::{Params, Stair};
use sb_sim::closed_loop::Sensing;
use sb_sim::floating::staircase::{StepTimes, fly_step};
use sb_sim::floating::steps::{fly_stairs, next_back};
use sb_sim::floating::transfer::Recording;

/// Table I with σ_S = 8, eq (2)'s static normal force (the staircase's robot).
fn robot() -> Params<f64> {
    let mut b = step::static_builder();
    b.sigma_s = 8.0;
    b.build().unwrap()
}

/// The plant's period shift changes nothing the robot or its law can tell: flown for two steps
/// with ideal sensors, the first step is the one-step flight's bit for bit to its end (64 s:
/// the robot is moved one period, x + run, y − rise, only once the second step's drive has
/// taken every round part 5 cm past the face's end); the sprocket axis in the first step's
/// frame moves less than 1 mm a control period from the switch to the second touch (the drive
/// moves it 0.15 mm; the shift, 0.36 m, would show), T + V changes by 2e-7 J over the shift's
/// period (m g rise is 9.7 J), the energy balance of the whole run closes to 1e-6 J, and q's w —
/// the edge model's coordinate, measured on the next edge's run line after the shift — is the
/// only thing that jumps, once. The second step's law takes over at
/// 64 s and drives the robot over the top face (the next step's floor) to the next edge, whose
/// touch it detects with the run on that edge at the transfer's two-contact pose (w within
/// 1 mm of the first touch's, the sprocket axis a rise higher and a run further than there),
/// and, φ re-homed at that touch, climbs it onto its top face: both steps done.
#[test]
fn the_period_shift_is_invisible_and_the_next_approach_reaches_the_next_edge() {
    let p = robot();
    let stair: Stair<f64> = Stair::residential();
    let one = fly_step(&p, &p, &stair, 0.02, StepTimes::default(), Sensing::Ideal, Recording::memory()).unwrap();
    let two = fly_stairs(&p, &p, &stair, 2, 0.02, StepTimes::default(), Sensing::Ideal, Recording::memory()).unwrap();
    let (a, b) = (&one.run.trace, &two.run.trace);
    let n = a.t.len() - 1;
    assert!(b.t.len() > n + 1000, "the second step flew on: {} instants", b.t.len());
    for i in 0..n {
        assert_eq!((a.t[i], a.q[i], a.qd[i], a.u[i], a.energy[i], a.sprocket[i]), (b.t[i], b.q[i], b.qd[i], b.u[i], b.energy[i], b.sprocket[i]), "the first step, t = {}", a.t[i]);
    }
    let jumps: Vec<usize> = (1..b.t.len()).filter(|&i| (b.q[i][0] - b.q[i - 1][0]).abs() > 0.1).collect();
    assert_eq!(jumps.len(), 1, "q's w jumps once: {jumps:?}");
    let shift = jumps[0];
    let touch_i = b.t.iter().position(|&s| s >= two.steps[1].entered[1].unwrap_or(f64::INFINITY) - 1e-9).unwrap_or(b.t.len() - 1);
    let mut dp: f64 = 0.0;
    for i in n..touch_i {
        dp = dp.max((b.sprocket[i][0] - b.sprocket[i - 1][0]).hypot(b.sprocket[i][1] - b.sprocket[i - 1][1]));
    }
    let de = b.energy[shift] - b.energy[shift - 1];
    let (ra, rb) = (a.energy_residual(), b.energy_residual());
    println!("the shift at {:.2} s; from 64 s to the second touch |dp_S| <= {dp:.2e} m a period; T + V {de:+.2e} J over the shift's period; energy balance residual {ra:.2e} J (one step), {rb:.2e} J (two)", b.t[shift]);
    assert!(shift > n && shift < touch_i && dp < 1e-3, "{shift} {dp}");
    assert!(de.abs() < 1e-2 && rb.abs() < 1e-6, "{de} {rb}");
    assert!(two.steps[0].on_the_face && two.steps[0].entered == one.entered, "{:?}", two.steps[0]);
    let second = two.steps[1];
    println!("second step {second:?}; {}", two.run.end);
    assert!((second.start - 64.0).abs() < 1e-9 && second.entered[0] == Some(second.start));
    let touch = second.entered[1].expect("the second touch detected");
    let back = next_back(&p, &stair, 162f64.to_radians()).unwrap();
    println!("the second touch {touch:.2} s, {:.1} s after the switch; the next approach {back:.4} m", touch - second.start);
    let at = |f: &sb_sim::trace::Trace, t: f64| f.t.iter().position(|&s| s >= t - 1e-9).unwrap();
    let (i1, i2) = (at(a, one.entered[1].unwrap()), at(b, touch));
    assert!((b.q[i2][0] - a.q[i1][0]).abs() < 1e-3, "w at the touches {} and {}", a.q[i1][0], b.q[i2][0]);
    let (dx, dy) = (b.sprocket[i2][0] - a.sprocket[i1][0], b.sprocket[i2][1] - a.sprocket[i1][1]);
    assert!((dx + stair.run).abs() < 2e-3 && (dy - stair.rise).abs() < 1e-3, "the second touch one period on: ({dx:.4}, {dy:.4}) m");
    assert!(second.on_the_face && two.completed == 2, "{second:?}");
}

/// Three steps with the robot's own sensors (issue 16): seed 3 climbs all three, each step from
/// where the last left it, φ re-homed at each touch, the climb's command eased in at each
/// hand-over (`staircase::HANDOVER_BLEND`), its reference eased from the touch's two-contact pose
/// onto the plan (`staircase::START_EASE`): 64.0 s for the first step and 79.5 s for each after,
/// every phase of every step entered in order. Seeds 1–10 complete step 1 in 8, step 2 in 3,
/// step 3 in 1; seeds 1–100 all three in 18 (`switchblade stairs --param sigma_S=8 --steps 3
/// --seeds 1-100`).
#[test]
fn seed_3_climbs_three_steps_with_the_modelled_sensors() {
    let p = robot();
    let sensing = Sensing::Models(sb_sim::sensors::SensorSettings { seed: 3, ..Default::default() });
    let f = fly_stairs(&p, &p, &Stair::residential(), 3, 0.02, StepTimes::default(), sensing, Recording::memory()).unwrap();
    let starts: Vec<f64> = f.steps.iter().map(|s| s.start).collect();
    println!("{}; completed {}; starts {starts:?}; peak u {:?}", f.run.end, f.completed, f.run.trace.peak_u());
    assert!(f.run.end.completed() && f.completed == 3, "{} {:?}", f.run.end, f.steps);
    assert!((starts[1] - 64.0).abs() < 0.1 && (starts[2] - starts[1] - 79.5).abs() < 0.1, "{starts:?}");
    for s in &f.steps {
        let entered: Vec<f64> = s.entered.iter().map(|e| e.expect("every phase entered")).collect();
        assert!(s.on_the_face && entered.windows(2).all(|w| w[0] < w[1]), "{s:?}");
    }
    assert!(f.run.trace.peak_u().iter().all(|u| *u <= 1.0));
}
