//! The perch calibration (`sb_sim::calibration`): eq (17) solved for the chassis moment gives back
//! a drawn robot's m_C L_C from its own balance; the IMU measurement at rest is within its
//! stated spread; the model's robot is designed as without calibration; a drawn robot is
//! designed for a robot that balances where it does.
use sb_estim::sensor_model::ImuModelConfig;
use sb_model::equilibrium::equilibrium_at_w;
use sb_sim::calibration::{RESOLUTION, calibrated, chassis_moment, measured_theta};
use sb_sim::scenario::{Kind, simulate};
use sb_sim::study::{drawn_plant, preset};

#[test]
fn the_balance_gives_back_the_chassis_moment() {
    let nominal = preset(Kind::Climb);
    let p = nominal.build_params().unwrap();
    let alpha = 150f64.to_radians();
    for k in 0..50 {
        let mut b = nominal.params;
        b.l_c *= 0.97 + 0.06 * f64::from(k) / 49.0;
        b.m_c *= 1.05 - 0.1 * f64::from(k) / 49.0;
        let q = b.build().unwrap();
        for w in [0.02, 0.1, 0.2] {
            let Ok(own) = equilibrium_at_w(&q, w, alpha) else { continue };
            // Only m_C L_C enters eq (17) beside the model's other values (m counts m_C: use
            // the drawn robot's total mass, as the robot's own scale would).
            let mut with_mass = nominal.params;
            with_mass.m_c = q.m_c();
            let pm = with_mass.build().unwrap();
            let moment = chassis_moment(&pm, w, alpha, own.theta).unwrap();
            assert!((moment / (q.m_c() * q.l_c()) - 1.0).abs() < 1e-12, "{moment} vs {}", q.m_c() * q.l_c());
        }
    }
    assert!(chassis_moment(&p, 0.1, alpha, 0.0).is_none(), "sin theta = 0 gives no moment");
}

#[test]
fn the_measurement_at_rest_is_within_its_spread() {
    let theta = -1.2;
    assert_eq!(measured_theta(theta, true, ImuModelConfig::default(), 1), theta);
    let errors: Vec<f64> = (0..200).map(|seed| measured_theta(theta, false, ImuModelConfig::default(), seed) - theta).collect();
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    // 50 samples of ~7.6e-3 m/s² noise on g: ~1.1e-4 rad (the module's figure), not zero.
    assert!(rms > 3e-5 && rms < 3e-4, "rms {rms}");
    assert!(errors.iter().sum::<f64>().abs() / 200.0 < 5e-5, "unbiased");
}

#[test]
fn the_models_robot_is_not_recalibrated_and_a_drawn_one_is() {
    let nominal = preset(Kind::Climb);
    let p = nominal.build_params().unwrap();
    let start = equilibrium_at_w(&p, 0.0, 150f64.to_radians()).unwrap();
    // At its own balance the model's robot measures its own moment: no correction.
    assert!(calibrated(&nominal.params, &p, &start, start.theta).is_none());
    assert!(calibrated(&nominal.params, &p, &start, start.theta + 0.1 * RESOLUTION).is_none());
    // Runs: the model's robot designs exactly as without calibration, modelled sensors too.
    let mut short = nominal;
    short.duration = 4.0;
    short.move_time = 3.0;
    let mut off = short;
    off.calibrate_chassis = false;
    let (a, b) = (simulate(&short).unwrap(), simulate(&off).unwrap());
    assert_eq!(a.schedule, b.schedule);
    assert_eq!(a.run.trace.u, b.run.trace.u);
    // A drawn robot that balances at the start: the calibrated design is another one, and its
    // manifold's first point has the drawn robot's own theta (to the measurement's spread).
    let drawn = (0..40)
        .map(|seed| drawn_plant(&short, seed, 0.1))
        .find(|d| {
            let q = d.build_plant_params().unwrap();
            equilibrium_at_w(&q, 0.0, 150f64.to_radians()).is_ok_and(|e| (e.theta - start.theta).abs() > 0.05)
        })
        .expect("a drawn robot that balances at the start, off the model's theta");
    let q = drawn.build_plant_params().unwrap();
    let own = equilibrium_at_w(&q, 0.0, 150f64.to_radians()).unwrap();
    let mut uncal = drawn;
    uncal.calibrate_chassis = false;
    let (c, u) = (simulate(&drawn).unwrap(), simulate(&uncal).unwrap());
    assert_ne!(c.schedule, u.schedule, "the calibrated design differs");
    let x_ref0 = c.run.trace.x_ref[0];
    assert!((x_ref0[2] - own.theta).abs() < 2e-3, "reference theta {} vs the robot's own {}", x_ref0[2], own.theta);
    assert!((u.run.trace.x_ref[0][2] - start.theta).abs() < 1e-12, "uncalibrated: the model's theta");
}

/// Two perches give back both moments of eq (17), m_C L_C and m_T L_T (per unit of total mass:
/// statics sees no common scale), exactly from the robot's own balance, at one α or two; the
/// model's robot at its own balance is not recalibrated; and the two-perch design balances where
/// the robot does all along the path, where one perch matches only at the perch.
#[test]
fn two_perches_give_back_both_moments() {
    use sb_sim::calibration::{Perch, calibrated_two, moments};
    let nominal = preset(Kind::Climb);
    let p = nominal.build_params().unwrap();
    let perch = |q: &sb_model::Params<f64>, w: f64, alpha_deg: f64| {
        let e = equilibrium_at_w(q, w, alpha_deg.to_radians()).unwrap();
        Perch { w, alpha: e.alpha, theta: e.theta }
    };
    for k in 0..30 {
        let f = f64::from(k) / 29.0;
        let mut b = nominal.params;
        b.m_t *= 0.92 + 0.16 * f;
        b.l_t *= 1.05 - 0.1 * f;
        b.l_c *= 0.97 + 0.06 * (1.0 - f);
        b.m_s *= 0.95 + 0.1 * f;
        let q = b.build().unwrap();
        for (a1, a2) in [(150.0, 150.0), (150.0, 140.0)] {
            let (x, y) = moments(&p, perch(&q, 0.05, a1), perch(&q, 0.15, a2)).unwrap();
            let scale = p.m() / q.m();
            assert!((x / (q.m_c() * q.l_c() * scale) - 1.0).abs() < 1e-10, "chassis moment, k = {k}");
            assert!((y / (q.m_t() * q.l_t() * scale) - 1.0).abs() < 1e-10, "tread moment, k = {k}");
        }
    }
    let (a, b) = (perch(&p, 0.0, 150.0), perch(&p, 0.1, 150.0));
    assert!(calibrated_two(&nominal.params, &p, a, b).is_none(), "the model's robot");
    assert!(moments(&p, a, a).is_none(), "one perch twice is no second equation");
    // A heavier tread assembly: one perch puts its moment into L_C; two find it.
    let mut heavy = nominal.params;
    heavy.m_t *= 1.08;
    let q = heavy.build().unwrap();
    let (a, b) = (perch(&q, 0.02, 150.0), perch(&q, 0.12, 150.0));
    let two = calibrated_two(&nominal.params, &p, a, b).unwrap();
    let start = equilibrium_at_w(&p, a.w, a.alpha).unwrap();
    let one = calibrated(&nominal.params, &p, &start, a.theta).unwrap();
    let gap = |d: &sb_model::Params<f64>, w: f64| {
        let own = equilibrium_at_w(&q, w, a.alpha).unwrap().theta.sin();
        (equilibrium_at_w(d, w, a.alpha).unwrap().theta.sin() - own).abs()
    };
    // The robot's own total mass differs (m_T is part of it): the model's m scales both sides
    // of eq (17) alike, so sin theta* matches exactly.
    for w in [0.02, 0.08, 0.15, 0.22] {
        assert!(gap(&two, w) < 1e-9, "two perches at w = {w}: {}", gap(&two, w));
    }
    assert!(gap(&one, 0.02) < 1e-9 && gap(&one, 0.22) > 1e-2, "one perch: {} at the end", gap(&one, 0.22));
}

/// A plan made for the model can ask a drawn robot for a balance it does not have (the planned
/// climb's end, w* ≈ 0.22 m, α* ≈ 138°, for a robot a few per cent short of chassis moment):
/// flown as given, the design falls back to the model's and the robot falls; with its stair
/// known (`replan`), the plan is made again for the measured robot and the climb is held.
#[test]
fn a_plan_is_made_again_for_the_measured_robot() {
    let planned = sb_sim::study::planned_climb().unwrap();
    assert!(planned.replan.is_some());
    // The first draws that fall with the model's plan as given: each has a point of it where
    // it cannot balance, and is held with the plan made again for it.
    let path = planned.plan.unwrap();
    let p = planned.build_params().unwrap();
    let falls: Vec<_> = (1..=40)
        .map(|seed| drawn_plant(&planned, seed, 0.1))
        .filter(|d| !simulate(&sb_sim::scenario::Scenario { replan: None, ..*d }).unwrap().run.end.completed())
        .take(2)
        .collect();
    assert_eq!(falls.len(), 2, "two drawn robots that fall with the model's plan");
    for d in falls {
        let q = d.build_plant_params().unwrap();
        let unreachable = (0..=96).any(|k| {
            let e = path.at(&p, f64::from(k) / 96.0).unwrap();
            equilibrium_at_w(&q, e.w, e.alpha).is_err()
        });
        assert!(unreachable, "a point of the model's plan has no balance for the robot");
        let o = simulate(&d).unwrap();
        assert!(sb_sim::study::held(&o), "re-planned: {}", o.run.end);
        assert_ne!(o.scenario.plan, planned.plan, "another plan");
    }
    // The model's robot keeps the model's plan.
    let mut short = planned;
    short.duration = 2.0;
    short.move_time = 1.5;
    assert_eq!(simulate(&short).unwrap().scenario.plan, planned.plan);
}
