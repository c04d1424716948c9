//! Issue 12 in the hybrid loop: the stiction detector against the plant's true mode, the Kalman
//! filter completing the climb the paper's chain cannot, a dead encoder caught by the watchdog
//! with the safe command sent, and plant parameters that differ from the design's.

use sb_model::Mode;
use sb_sim::scenario::{Kind, Scenario, simulate};
use sb_sim::sensors::StateEstimator;
use sb_sim::study::preset;

/// Per-step agreement of the detector with the plant's mode for one contact.
struct Confusion {
    stuck_steps: usize,
    detected_of_stuck: usize,
    sliding_steps: usize,
    false_alarms: usize,
}

fn confusion(s: &Scenario, tread: bool) -> Confusion {
    let o = simulate(s).unwrap();
    let tr = &o.run.trace;
    assert_eq!(tr.stuck.len(), tr.mode.len());
    let truth = |m: Mode| if tread { m.tread_stiction() } else { m.chassis_stiction() };
    let mut c = Confusion { stuck_steps: 0, detected_of_stuck: 0, sliding_steps: 0, false_alarms: 0 };
    // The detector needs its window (2 steps) of silence: a step counts as stuck when the plant
    // was stuck at it and at the two instants before and the relative angle did not move in
    // between (a slip and re-stick inside a period is motion, and gives edges). A sliding step counts as a false alarm only
    // when the joint moves faster than twice the slowest speed the window can see, one encoder
    // quantum per two periods (sb-estim stiction.rs): slower sliding *is* "stopped" to it.
    let quantum = if tread { std::f64::consts::TAU / 20_000.0 } else { std::f64::consts::TAU / (1440.0 * 30.0) };
    let v_min = quantum / 0.02;
    // From 0.5 s on: the sensor chain zeroes each encoder at power-up with its disc exactly on a
    // count boundary, and the 1e-16 rounding of the relative angle at rest dithers it across,
    // giving a few spurious edges a step until the robot first moves (sensors.rs; left alone so
    // that the paper's chain's recorded numbers stay what they are).
    for i in 50..tr.mode.len() {
        let detected = tr.stuck[i][usize::from(!tread)];
        let (qd, k) = (tr.qd[i], usize::from(!tread));
        let rate = (qd[1 + k] - qd[2 + k]).abs();
        let rel = |j: usize| tr.q[j][1 + k] - tr.q[j][2 + k];
        if (i - 2..=i).all(|j| truth(tr.mode[j])) && (rel(i) - rel(i - 2)).abs() < 1e-9 {
            c.stuck_steps += 1;
            c.detected_of_stuck += usize::from(detected);
        } else if !truth(tr.mode[i]) && rate > 2.0 * v_min {
            c.sliding_steps += 1;
            c.false_alarms += usize::from(detected);
        }
    }
    c
}

#[test]
fn stiction_detector_finds_the_stuck_intervals_with_few_false_alarms() {
    // The Table II balance: both contacts stick ~40 % of the time.
    for (tread, name) in [(true, "tread"), (false, "chassis")] {
        for encoder_errors in [false, true] {
            let mut s = Scenario::preset(Kind::Balance);
            s.encoder_errors = encoder_errors;
            let c = confusion(&s, tread);
            let hit = c.detected_of_stuck as f64 / c.stuck_steps as f64;
            let fa = c.false_alarms as f64 / c.sliding_steps as f64;
            println!(
                "{name}, encoder errors {encoder_errors}: {} stuck steps, {:.1} % detected; {} sliding steps, {:.1} % false alarms",
                c.stuck_steps,
                100.0 * hit,
                c.sliding_steps,
                100.0 * fa
            );
            assert!(c.stuck_steps > 100 && c.sliding_steps > 50);
            assert!(hit > 0.98, "{name}: detected {hit}");
            assert!(fa < 0.02 || c.false_alarms < 5, "{name}: false alarms {fa}");
            assert!(fa < 0.10, "{name}: false alarms {fa}");
        }
    }
}

#[test]
fn the_kalman_filter_climbs_where_the_papers_chain_falls() {
    for seed in [3, 4] {
        let mut s = preset(Kind::Climb);
        s.seed = seed;
        s.encoder_errors = seed == 4;
        let o = simulate(&s).unwrap();
        assert!(o.run.end.completed(), "seed {seed}: {}", o.run.end);
        assert!(o.observer_radius.iter().all(|(_, e, c)| *e < 1.0 && *c < 1.0), "{:?}", o.observer_radius);
        s.state_estimator = StateEstimator::Paper;
        let o = simulate(&s).unwrap();
        assert!(!o.run.end.completed(), "seed {seed}: the paper's chain completed the climb");
    }
}

#[test]
fn a_dead_tread_encoder_trips_the_watchdog_and_the_motors_go_safe() {
    let mut s = Scenario::preset(Kind::Balance);
    s.tread_encoder_fails_at = Some(2.0);
    assert_eq!(s.watchdog_steps, 20, "the default window, 0.2 s");
    let o = simulate(&s).unwrap();
    let tr = &o.run.trace;
    let peak = tr.u_feedback.iter().skip(200).map(|u| u[0].abs()).fold(0.0, f64::max);
    println!("run: {}; peak |u~1| after 2 s: {peak}", o.run.end);
    let trip = tr.watchdog.iter().position(|w| *w).expect("the watchdog tripped");
    let t_trip = tr.t[trip];
    println!("encoder dead at 2.0 s; watchdog at {t_trip} s; run: {}", o.run.end);
    assert!(t_trip > 2.0 && t_trip < 2.65, "{t_trip}");
    for i in trip..tr.t.len() {
        assert!(tr.fault[i] && tr.u[i] == [0.0, 0.0], "t = {}: u = {:?}", tr.t[i], tr.u[i]);
    }
    assert!(tr.x_hat.iter().all(|x| x.iter().all(|v| v.is_finite())), "the estimate stayed finite");
    // Without the fault the same run never trips.
    let o = simulate(&Scenario::preset(Kind::Balance)).unwrap();
    assert!(o.run.end.completed() && o.run.trace.watchdog.iter().all(|w| !w));
}

#[test]
fn the_plant_can_differ_from_the_design() {
    let base = Scenario::preset(Kind::Balance);
    let mut heavy = base;
    let mut plant = base.params;
    plant.m_c *= 1.1;
    heavy.plant_params = Some(plant);
    let (a, b) = (simulate(&base).unwrap(), simulate(&heavy).unwrap());
    // Same design (gains) ...
    assert_eq!(a.schedule, b.schedule);
    // ... but another plant: a different trajectory, still balanced by the integral action.
    let d = a.run.trace.q.iter().zip(&b.run.trace.q).map(|(x, y)| (x[3] - y[3]).abs()).fold(0.0, f64::max);
    assert!(d > 1e-3, "chassis angle differs by {d}");
    assert!(b.run.end.completed(), "{}", b.run.end);
    assert!(b.metadata().contains_key("plant_param.m_C"));
    // Invalid plant parameters are refused before the run.
    let mut bad = base;
    let mut p = base.params;
    p.m_c = -1.0;
    bad.plant_params = Some(p);
    assert!(simulate(&bad).unwrap_err().contains("plant parameters"));
}

#[test]
fn plant_draws_stay_within_the_spread_and_repeat() {
    let base = preset(Kind::Climb);
    let a = sb_sim::study::drawn_plant(&base, 7, 0.1);
    let b = sb_sim::study::drawn_plant(&base, 7, 0.1);
    assert_eq!(a.plant_params, b.plant_params, "seeded");
    let plant = a.plant_params.unwrap();
    let mut moved = 0;
    for name in sb_sim::study::DRAWN {
        let (v, v0) = (plant.get(name).unwrap(), base.params.get(name).unwrap());
        assert!((v / v0 - 1.0).abs() <= 0.1 + 1e-12, "{name}: {v} vs {v0}");
        moved += usize::from((v / v0 - 1.0).abs() > 1e-3);
    }
    assert!(moved >= 10, "only {moved} parameters moved");
    assert_eq!(a.params, base.params, "the design keeps the nominal robot");
    assert_ne!(sb_sim::study::drawn_plant(&base, 8, 0.1).plant_params, a.plant_params);
}

/// A drawn robot starts at rest at its own balance (same w*, α* as the path's start, its own θ
/// from eq 17), not at the model's pose, which would release it off balance; the nominal robot
/// starts where it always did; a robot with no balance there (a chassis moment m_C L_C a few per
/// cent short at the whole-tread climb's w* = 0, α* = 150°) perches further up the tread.
#[test]
fn a_drawn_robot_starts_at_its_own_balance() {
    let mut nominal = preset(Kind::Climb);
    nominal.duration = 0.02;
    nominal.move_time = 0.02;
    let first_with = |l_c_factor: f64, calibrate: bool| {
        let mut drawn = nominal;
        drawn.calibrate_chassis = calibrate;
        let mut plant = nominal.params;
        plant.l_c *= l_c_factor;
        drawn.plant_params = Some(plant);
        let o = simulate(&drawn).unwrap();
        (o.run.trace.q[0], o.run.trace.qd[0], drawn.build_plant_params().unwrap())
    };
    let first = |l_c_factor: f64| first_with(l_c_factor, true);
    let qa = simulate(&nominal).unwrap().run.trace.q[0];
    let p_nominal = nominal.build_params().unwrap();
    let start = sb_model::equilibrium::equilibrium_at_w(&p_nominal, qa[0], qa[2]).unwrap();
    assert!((qa[3] - (start.theta + nominal.pitch0)).abs() < 1e-12, "nominal starts at the model's pose");

    let (qb, qdb, p_long) = first(1.05);
    let own = sb_model::equilibrium::equilibrium_at_w(&p_long, qa[0], qa[2]).unwrap();
    assert_eq!((qb[0], qb[2]), (qa[0], qa[2]), "same w*, alpha*");
    assert!((qb[3] - (own.theta + nominal.pitch0)).abs() < 1e-12, "theta {} vs own balance {}", qb[3], own.theta);
    assert!((own.theta - start.theta).abs() > 1e-3, "the drawn robot's balance differs: {} vs {}", own.theta, start.theta);
    assert!(qdb.iter().all(|v| *v == 0.0), "at rest");
    // L_C 8 % short: eq (17) has no solution at w* = 0. With the perch calibration (the default)
    // it perches, and climbs from, the first point of the tread where it keeps the chassis
    // reserve itself, at its own balance and at rest; without, it starts at the model's pose.
    let (qc, qdc, p_short) = first(0.92);
    assert!(sb_model::equilibrium::equilibrium_at_w(&p_short, qa[0], qa[2]).is_err());
    let own = sb_model::equilibrium::equilibrium_at_w(&p_short, qc[0], qc[2]).unwrap();
    assert!(qc[0] > 0.005 && qc[0] < 0.03 && qc[2] == qa[2], "perched at w = {}", qc[0]);
    assert!((qc[3] - (own.theta + nominal.pitch0)).abs() < 1e-12 && qdc.iter().all(|v| *v == 0.0));
    let reserve = 1.0 - sb_sim::scenario::CHASSIS_RESERVE;
    assert!(own.theta.sin().abs() <= reserve + 1e-3, "|sin theta| = {}", own.theta.sin().abs());
    let (qd, _, _) = first_with(0.92, false);
    assert_eq!(qd, qa, "without calibration: the model's pose at the model's start");
}

/// "Completed" is not "held": the Table I robot cannot hold a point of the descent's path
/// (α* = 150°) for 10 s, ideal sensors or not, where σ_S = 8 can; so the Table I descent, whose
/// hold after the move is 2 s, completes while it tips (not held), and falls when the hold is
/// longer. The σ_S = 8 descent is held, and stays held over a longer hold.
#[test]
fn the_table_i_descent_completes_without_being_held() {
    use sb_sim::study::held;
    let hold = |sigma_s: f64, w: f64| {
        let mut s = preset(Kind::Traverse);
        s.params.sigma_s = sigma_s;
        s.alpha = 150f64.to_radians();
        (s.w_start, s.w_end, s.move_time, s.duration) = (w + 0.001, w, 2.0, 12.0);
        s.ideal_sensors = true;
        simulate(&s).unwrap()
    };
    for w in [0.0, 0.1] {
        let weak = hold(sb_model::Params::<f64>::switchblade().sigma_s(), w);
        assert!(!weak.run.end.completed() && weak.run.end.to_string().contains("domain"), "Table I at w = {w}: {}", weak.run.end);
        let strong = hold(8.0, w);
        assert!(held(&strong), "sigma_S = 8 at w = {w}: {}", strong.run.end);
    }
    let mut descent = preset(Kind::Descend);
    let o = simulate(&descent).unwrap();
    assert!(o.run.end.completed() && !held(&o), "Table I descent: {}", o.run.end);
    descent.duration = 30.0;
    assert!(simulate(&descent).unwrap().run.end.to_string().contains("domain"));
    let mut strong = preset(Kind::Descend);
    strong.params.sigma_s = 8.0;
    assert!(held(&simulate(&strong).unwrap()));
    strong.duration = 30.0;
    assert!(held(&simulate(&strong).unwrap()));
}
