//! The hybrid plant: the energy balance closes over a 10 s run through every mode, a robot at
//! rest on the equilibrium manifold stays put in TC, and stick events are located precisely.

use nalgebra::SMatrix;
use sb_control::{Controller, ControllerSettings, FrictionCompensator, GainSchedule, Reference};
use sb_model::{Coords, Mode, Params, horizontal_equilibrium};
use sb_sim::closed_loop::{LoopSettings, Sensing, run};
use sb_sim::integrator::{Integrator, Outcome, Tolerances};
use sb_sim::plant::{Contacts, Plant, Segment, join, split};
use sb_sim::scenario::{Kind, Scenario, simulate};

#[test]
fn energy_balance_closes_over_a_hybrid_balance_run() {
    for ideal in [true, false] {
        let mut s = Scenario::preset(Kind::Balance);
        s.ideal_sensors = ideal;
        let o = simulate(&s).unwrap();
        let tr = &o.run.trace;
        assert!(o.run.end.completed(), "{}", o.run.end);
        // The default start visits all four modes.
        for (i, t) in tr.mode_time.iter().enumerate() {
            assert!(*t > 0.05, "mode {i} visited only {t} s (ideal = {ideal})");
        }
        assert!(tr.switches() >= 10, "{} switches", tr.switches());
        let residual = tr.energy_residual();
        println!(
            "ideal={ideal}: dE = {:.6} J, W_in = {:.6}, W_fric = {:.6}, W_emf = {:.6}, W_impact = {:.2e}, residual {residual:.2e} J, {} switches",
            tr.energy_end - tr.energy0,
            tr.work[0],
            tr.work[1],
            tr.work[2],
            tr.impact_loss,
            tr.switches()
        );
        assert!(residual.abs() < 1e-6, "energy residual {residual:e} J");
        // The balance is not trivially zero: work and losses are of order 1 J.
        assert!(tr.work[1] > 0.1 && tr.work[0] > 0.1);
    }
}

#[test]
fn at_rest_on_the_manifold_with_feedforward_the_robot_stays_in_tc() {
    let p = Params::<f64>::switchblade();
    let plant = Plant::new(p);
    for (w, alpha_deg) in [(0.0, 150.0), (0.1213, 90.0), (0.06, 100.0)] {
        let e = sb_model::equilibrium::equilibrium_at_w(&p, w, f64::to_radians(alpha_deg)).unwrap();
        // K = 0 and no compensation: u = u* exactly.
        let settings = ControllerSettings { friction: FrictionCompensator::off(), ..ControllerSettings::default() };
        let mut c = Controller::new(GainSchedule::<f64, 2>::constant(SMatrix::zeros()), settings);
        let r = Reference::from(e);
        let mut reference = move |_t: f64| Ok(r);
        let ls = LoopSettings { duration: 5.0, sensing: Sensing::Ideal, ..LoopSettings::default() };
        let q0 = e.coords();
        let out = run(&plant, &q0, &Coords::zeros(), Contacts::stuck(), &mut c, &mut reference, &ls).unwrap();
        assert!(out.end.completed());
        assert!(out.trace.events.is_empty(), "events at rest: {:?}", out.trace.events);
        assert!(out.trace.mode.iter().all(|m| *m == Mode::TreadChassis));
        let drift = out.trace.q.iter().map(|q| (Coords::from(*q) - q0).amax()).fold(0.0, f64::max);
        // Rolling on the edge in TC is open-loop unstable (an inverted pendulum on the edge
        // circle), so roundoff-level accelerations (~1e-15) grow like e^{λt}; after 5 s that is
        // still below 1e-6 rad. A wrong u* or a wrong stiction test would drift by O(1) or leave TC.
        assert!(drift < 1e-6, "drift {drift:e} at w = {w}, alpha = {alpha_deg}");
    }
}

#[test]
fn stick_events_are_located_to_a_nanosecond() {
    // Treads sliding forward with no drive: friction stops them, then they stick.
    let p = Params::<f64>::switchblade();
    let plant = Plant::new(p);
    let e = horizontal_equilibrium(&p).unwrap();
    let q = e.coords();
    let s = sb_model::constraints::basis_columns(&p, Mode::Chassis, false);
    let qd = s.fixed_columns::<2>(0) * nalgebra::Vector2::new(0.8, 0.0); // spin the sprocket only
    let contacts = Contacts { mode: Mode::Chassis, tread_slip: 1.0, chassis_slip: 0.0, impact_loss: 0.0 };
    let u = e.u;
    let hit_time = |rtol: f64| {
        let tol = Tolerances { rtol, atol: rtol * 1e-3, ..Tolerances::default() };
        let mut integ = Integrator::new(tol).unwrap();
        let cache = sb_sim::plant::EvalCache::default();
        let mut sys = Segment::new(&plant, contacts, u, &cache);
        let mut ev = sys;
        match integ.integrate_until(&mut sys, 0.0, &join(&q, &qd), 2.0, &mut ev).unwrap() {
            Outcome::Event(hit) => (hit.t, hit.index, hit.y),
            other => panic!("no stick event: {other:?}"),
        }
    };
    let (t_a, index, y) = hit_time(1e-9);
    let (t_b, _, _) = hit_time(1e-12);
    assert_eq!(index, 0, "the tread event");
    assert!((t_a - t_b).abs() < 1e-9, "{t_a} vs {t_b}: {:e}", (t_a - t_b).abs());
    let (_, qd_hit) = split(&y);
    assert!((qd_hit[1] - qd_hit[2]).abs() < 1e-9, "relative rate at the event {:e}", qd_hit[1] - qd_hit[2]);
    // The transition sticks (the drive cannot break the treads loose) with a tiny impact.
    let (after, y_after) = plant.transition(&contacts, 0, &y, &u);
    assert_eq!(after.mode, Mode::TreadChassis);
    let (_, qd_after) = split(&y_after);
    assert!((qd_after[1] - qd_after[2]).abs() < 1e-15 && (qd_after[2] - qd_after[3]).abs() < 1e-15);
    assert!(after.impact_loss < 1e-12, "impact loss {}", after.impact_loss);
}

#[test]
fn the_evaluation_cache_returns_exactly_a_fresh_evaluation() {
    // Each input the evaluation depends on, changed alone after a cached call, must give the
    // fresh result, not the stored one; and a repeated call must give the stored one bit for bit.
    let plant = Plant::new(Params::<f64>::switchblade());
    let e = horizontal_equilibrium(&Params::<f64>::switchblade()).unwrap();
    let cache = sb_sim::plant::EvalCache::default();
    let q = e.coords();
    let qd = Coords::new(0.01, 0.4, -0.2, 0.3);
    let base = Contacts { mode: Mode::Tread, tread_slip: 0.0, chassis_slip: 1.0, impact_loss: 0.0 };
    let bits = |x: Option<sb_sim::plant::Evaluation>| {
        let x = x.unwrap();
        let mut v: Vec<u64> = x.qdd.iter().map(|a| a.to_bits()).collect();
        v.extend([x.tread_force, x.chassis_force, x.input_power, x.friction_loss, x.emf_loss].map(f64::to_bits));
        v
    };
    let u = e.u;
    let first = plant.evaluate_cached(&cache, &base, &q, &qd, &u);
    assert_eq!(bits(first), bits(plant.evaluate(&base, &q, &qd, &u)));
    assert_eq!(bits(plant.evaluate_cached(&cache, &base, &q, &qd, &u)), bits(first));
    let mut q2 = q;
    q2[3] += 1e-12;
    let mut qd2 = qd;
    qd2[1] = -0.4;
    let u2 = sb_model::Input::new(u[0] + 0.01, u[1]);
    let other_mode = Contacts { mode: Mode::NoSlip, tread_slip: 1.0, ..base };
    let other_slip = Contacts { chassis_slip: -1.0, ..base };
    for (c, q, qd, u) in [
        (base, q2, qd, u),
        (base, q, qd2, u),
        (base, q, qd, u2),
        (other_mode, q, qd, u),
        (other_slip, q, qd, u),
    ] {
        // Prime the cache at the base point, then ask for the changed one.
        let _ = plant.evaluate_cached(&cache, &base, &e.coords(), &Coords::new(0.01, 0.4, -0.2, 0.3), &e.u);
        let cached = plant.evaluate_cached(&cache, &c, &q, &qd, &u);
        assert_eq!(bits(cached), bits(plant.evaluate(&c, &q, &qd, &u)), "{c:?} {q:?} {qd:?} {u:?}");
        assert_ne!(bits(cached), bits(first), "the change made no difference: a useless case");
    }
    // The event functions through the cache are the uncached ones.
    let g = plant.contact_events_cached(&cache, &base, &q, &qd, &u);
    assert_eq!(g.map(f64::to_bits), plant.contact_events(&base, &q, &qd, &u).map(f64::to_bits));
}

/// The inner stages' evaluation with sin/cos from a nearby anchor (`Plant::evaluate_near`,
/// `sb_model::trig::sin_cos_near`) is the full evaluation's to rounding in every mode: q̈ and
/// the constraint forces within 1e-12 relative over random states with the anchor up to
/// `NEAR` away; an anchor farther away (or none) gives the full evaluation bit for bit.
#[test]
fn the_stages_sin_cos_from_the_step_start_agree_with_a_full_evaluation() {
    use sb_model::trig::{NEAR, sin_cos_near};
    use sb_sim::plant::TrigAnchor;
    let p = Params::<f64>::switchblade();
    let plant = Plant::new(p);
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut worst, mut differing) = (0.0f64, 0);
    for mode in [Mode::NoSlip, Mode::Tread, Mode::Chassis, Mode::TreadChassis] {
        let contacts = Contacts { mode, tread_slip: 1.0, chassis_slip: -1.0, impact_loss: 0.0 };
        for _ in 0..2000 {
            let q = Coords::new(0.25 * uniform(), 10.0 * uniform() - 5.0, 1.5 + 1.5 * uniform(), 2.0 * uniform() - 1.0);
            let qd = Coords::from_fn(|_, _| 4.0 * uniform() - 2.0);
            let u = sb_model::Input::new(2.0 * uniform() - 1.0, 2.0 * uniform() - 1.0);
            let (a0, t0) = (q[2] + NEAR * (2.0 * uniform() - 1.0) * 0.999, q[3] + NEAR * (2.0 * uniform() - 1.0) * 0.999);
            let anchor = TrigAnchor::at(a0, t0);
            let ((sa, ca), (st, ct)) = (a0.sin_cos(), t0.sin_cos());
            assert!(sin_cos_near(q[2], a0, sa, ca).is_some() && sin_cos_near(q[3], t0, st, ct).is_some());
            let near = plant.evaluate_near(&contacts, &q, &qd, &u, true, &anchor).unwrap();
            let full = plant.evaluate_with(&contacts, &q, &qd, &u, true).unwrap();
            differing += usize::from(near.trig != full.trig);
            let scale = full.qdd.amax().max(1.0);
            worst = worst.max((near.qdd - full.qdd).amax() / scale);
            worst = worst.max((near.tread_force - full.tread_force).abs() / full.tread_force.abs().max(1.0));
            worst = worst.max((near.chassis_force - full.chassis_force).abs() / full.chassis_force.abs().max(1.0));
            let far = TrigAnchor::at(q[2] + 2.0 * NEAR, q[3] - 2.0 * NEAR);
            assert_eq!(plant.evaluate_near(&contacts, &q, &qd, &u, true, &far), Some(full));
            assert_eq!(plant.evaluate_near(&contacts, &q, &qd, &u, true, &TrigAnchor::NONE), Some(full));
        }
    }
    println!("worst relative difference {worst:.2e}; sin/cos differ from the full ones in {differing} of 8000");
    assert!(worst < 1e-12, "worst relative difference {worst:e}");
    // The anchored path was taken, not a copy of the full one.
    assert!(differing > 1000, "{differing}");
}

/// The energy logged at a control instant takes its sin/cos from the cached evaluation of that
/// point (`Plant::energy_cached`), stored there by an anchored evaluation: equal to the full
/// `Plant::energy` to 1e-14 relative there, and exactly the full one when the cache is empty or
/// holds another point.
#[test]
fn the_cached_energy_is_the_full_one() {
    let p = Params::<f64>::switchblade();
    let plant = Plant::new(p);
    let e = horizontal_equilibrium(&p).unwrap();
    let cache = sb_sim::plant::EvalCache::default();
    let contacts = Contacts { mode: Mode::Chassis, tread_slip: 1.0, chassis_slip: 0.0, impact_loss: 0.0 };
    let (q, qd) = (e.coords() + Coords::new(0.01, 0.2, 0.05, -0.1), Coords::new(0.02, 0.4, -0.3, 0.5));
    let full = plant.energy(&q, &qd);
    assert_eq!(plant.energy_cached(&cache, &q, &qd).to_bits(), full.to_bits(), "an empty cache");
    // Stored by an anchored evaluation (as the integrator's nodes make them).
    let anchor = sb_sim::plant::TrigAnchor::at(q[2] - 0.01, q[3] + 0.01);
    let stored = plant.evaluate_cached_near(&cache, &contacts, &q, &qd, &e.u, &anchor).unwrap();
    assert_ne!(stored.trig, plant.evaluate(&contacts, &q, &qd, &e.u).unwrap().trig, "a useless case: the same sin/cos");
    let cached = plant.energy_cached(&cache, &q, &qd);
    assert!((cached - full).abs() <= 1e-14 * full.abs().max(1.0), "{cached} against {full}");
    let other = q + Coords::new(0.0, 0.0, 1e-3, 0.0);
    assert_eq!(plant.energy_cached(&cache, &other, &qd).to_bits(), plant.energy(&other, &qd).to_bits());
}

/// What the IMU model reads of the edge model's chassis (`Flown::chassis_motion`) comes from the
/// evaluation the integrator left at the instant, its q̈ and its sin/cos: the same acceleration
/// and sin/cos θ as the kinematics' own from the library's trigonometry, to rounding, after a
/// stretch of integration in a sliding mode (the evaluation's sin/cos then come from the anchor
/// chain, so they are not the library's bits).
#[test]
fn the_chassis_motion_from_the_evaluation_is_the_kinematics() {
    use sb_sim::hybrid::{Flown, Hybrid};
    use sb_sim::sensors::ChassisMotion;
    let p = Params::<f64>::switchblade();
    let plant = Plant::new(p);
    let e = horizontal_equilibrium(&p).unwrap();
    let contacts = Contacts { mode: Mode::NoSlip, tread_slip: 1.0, chassis_slip: 1.0, impact_loss: 0.0 };
    let (q0, qd0) = (e.coords() + Coords::new(0.01, 0.2, 0.05, -0.1), Coords::new(0.02, 0.4, -0.3, 0.5));
    let mut h = Hybrid::new(&plant, &q0, &qd0, contacts, Tolerances { rtol: 1e-8, atol: 1e-11, ..Tolerances::default() }).unwrap();
    let u = e.u + sb_model::Input::new(0.2, -0.1);
    let mut differed = 0;
    for k in 1..=20 {
        h.advance_sampled(&u, 0.01 * f64::from(k), 100, None).unwrap();
        let (q, qd) = Flown::state(&h);
        let qdd = Flown::acceleration(&h, &u).unwrap();
        let a = sb_model::kinematics::chassis_acceleration(&p, &q, &qd, &qdd);
        let want = ChassisMotion::at(q[3], (a.x, a.y));
        let got = h.chassis_motion(&u);
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-14 * y.abs().max(1.0);
        assert!(close(got.accel.0, want.accel.0) && close(got.accel.1, want.accel.1), "t = {}: {:?} against {:?}", 0.01 * f64::from(k), got, want);
        assert!(close(got.sin_theta, want.sin_theta) && close(got.cos_theta, want.cos_theta), "{got:?} against {want:?}");
        differed += usize::from(got != want);
    }
    assert!(differed > 0, "a useless case: every instant's sin/cos were the library's bits");
}
