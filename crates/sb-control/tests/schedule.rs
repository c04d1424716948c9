//! Trajectories on the manifold and the gain schedule (§III-F), and the friction compensator
//! (eq 20).

use sb_control::schedule::PAPER_POINTS;
use sb_control::trajectory::feasible_w_range;
use sb_control::{Climb, DesignError, DesignSettings, FrictionCompensator, NormRule, schedule};
use sb_model::equilibrium::sin_theta_star;
use sb_model::{Input, Params};

#[test]
fn every_scheduled_point_is_stable_with_a_tiny_dare_residual() {
    let p = Params::<f64>::switchblade();
    let climb = Climb::new(&p, 150f64.to_radians(), 50).unwrap();
    for rule in [NormRule::None, NormRule::ConstantFrobenius { target: None }] {
        let (table, designs) = schedule::<f64, PAPER_POINTS>(&p, &climb, &DesignSettings::default(), rule).unwrap();
        for d in &designs {
            assert!(d.dare_residual < 1e-10, "residual {:e}", d.dare_residual);
            assert!(d.spectral_radius < 1.0, "radius {}", d.spectral_radius);
        }
        // The table is sorted by φ*, spans [φ_F, φ_S], and reproduces each design at its node.
        let (phi_s, phi_f) = climb.phi_range(&p);
        assert!(table.phi.windows(2).all(|w| w[0] < w[1]));
        assert!((table.phi[0] - phi_f.min(phi_s)).abs() < 1e-12);
        assert!((table.phi[PAPER_POINTS - 1] - phi_f.max(phi_s)).abs() < 1e-12);
        for d in &designs {
            assert!((table.gain_at(d.equilibrium.phi) - d.k_paper()).amax() < 1e-12);
        }
        if let NormRule::ConstantFrobenius { .. } = rule {
            let norms: Vec<f64> = designs.iter().map(|d| d.k_paper().norm()).collect();
            for n in &norms {
                assert!((n / norms[2] - 1.0).abs() < 1e-6, "{norms:?}");
            }
        }
        // Linear between nodes, held beyond the ends.
        let mid = 0.5 * (table.phi[1] + table.phi[2]);
        let expect = (table.k[1] + table.k[2]) * 0.5;
        assert!((table.gain_at(mid) - expect).amax() < 1e-12);
        assert_eq!(table.gain_at(table.phi[0] - 10.0), table.k[0]);
        assert_eq!(table.gain_at(f64::INFINITY), table.k[PAPER_POINTS - 1]);
        assert_eq!(table.gain_at(f64::NAN), table.k[0]);
    }
}

#[test]
fn descent_is_the_reversed_climb_with_the_same_table() {
    let p = Params::<f64>::switchblade();
    let up = Climb::new(&p, 150f64.to_radians(), 20).unwrap();
    let down = up.reversed();
    let s = DesignSettings::default();
    let (t_up, _) = schedule::<f64, PAPER_POINTS>(&p, &up, &s, NormRule::None).unwrap();
    let (t_down, _) = schedule::<f64, PAPER_POINTS>(&p, &down, &s, NormRule::None).unwrap();
    assert_eq!(t_up, t_down);
    let a = up.reference(&p, 3.0, 10.0).unwrap();
    let b = down.reference(&p, 7.0, 10.0).unwrap();
    // Same pose, opposite rates.
    assert!((a.x.fixed_rows::<3>(0) - b.x.fixed_rows::<3>(0)).amax() < 1e-12);
    assert!((a.x.fixed_rows::<3>(3) + b.x.fixed_rows::<3>(3)).amax() < 1e-12);
}

#[test]
fn reference_rates_are_the_time_derivative_of_the_pose() {
    let p = Params::<f64>::switchblade();
    let climb = Climb::new(&p, 150f64.to_radians(), 20).unwrap();
    let (t, dt, dur) = (4.0, 1e-5, 10.0);
    let r = climb.reference(&p, t, dur).unwrap();
    let ahead = climb.reference(&p, t + dt, dur).unwrap();
    let behind = climb.reference(&p, t - dt, dur).unwrap();
    let numeric = (ahead.x.fixed_rows::<3>(0) - behind.x.fixed_rows::<3>(0)) / (2.0 * dt);
    assert!((numeric - r.x.fixed_rows::<3>(3)).amax() < 1e-6, "{numeric} vs {}", r.x.fixed_rows::<3>(3));
    // At rest at both ends.
    assert_eq!(climb.reference(&p, 0.0, dur).unwrap().x.fixed_rows::<3>(3).amax(), 0.0);
    assert_eq!(climb.reference(&p, dur, dur).unwrap().x.fixed_rows::<3>(3).amax(), 0.0);
}

#[test]
fn infeasible_climbs_are_reported_with_the_point() {
    let p = Params::<f64>::switchblade();
    let alpha = 100f64.to_radians();
    let err = Climb::new(&p, alpha, 11).unwrap_err();
    assert!(err.w > 0.0 && err.w <= 0.252);
    assert!(format!("{err}").contains("infeasible"));
    let (lo, hi) = feasible_w_range(&p, alpha, 100).unwrap();
    assert_eq!(lo, 0.0);
    assert!((sin_theta_star(&p, hi, alpha) - 1.0).abs() < 1e-8, "edge at w = {hi}");
    assert!(hi > 0.05 && hi < 0.2, "reachable up to w = {hi}");
    assert!(Climb::between(&p, alpha, 0.0, hi - 1e-6, 20).is_ok());
    let too_far = Climb::between(&p, alpha, 0.0, hi + 0.01, 20);
    assert!(matches!(
        too_far.map(|c| schedule::<f64, 5>(&p, &c, &DesignSettings::default(), NormRule::None)),
        Err(_)
    ));
}

#[test]
fn unreachable_norm_target_is_an_error() {
    let p = Params::<f64>::switchblade();
    let climb = Climb::new(&p, 150f64.to_radians(), 20).unwrap();
    let r = schedule::<f64, 5>(&p, &climb, &DesignSettings::default(), NormRule::ConstantFrobenius { target: Some(1e6) });
    assert!(matches!(r, Err(DesignError::GainNormUnreachable { point: 0, .. })), "{r:?}");
}

#[test]
fn friction_compensator_is_the_saturated_line_of_eq_20() {
    let c = FrictionCompensator::<f64>::paper(); // a_S 0.06, b_S 0.04, a_T 0
    let half_pi = core::f64::consts::FRAC_PI_2;
    // Slope a/b through the origin, saturation at ±a.
    let u = c.compensate(&Input::new(0.01, 0.5), half_pi);
    assert!((u[0] - 0.01 * 0.06 / 0.04).abs() < 1e-15 && u[1] == 0.0);
    assert_eq!(c.compensate(&Input::new(1.0, 0.0), half_pi)[0], 0.06);
    assert_eq!(c.compensate(&Input::new(-1.0, 0.0), half_pi)[0], -0.06);
    // The 1/sin α factor, guarded near vertical.
    let at_30 = c.compensate(&Input::new(1.0, 0.0), 30f64.to_radians())[0];
    assert!((at_30 - 0.12).abs() < 1e-12);
    assert!((c.compensate(&Input::new(1.0, 0.0), 0.0)[0] - 0.06 / 0.05).abs() < 1e-12);
    assert_eq!(c.compensate(&Input::new(f64::NAN, 0.0), half_pi)[0], 0.0);
    let t = FrictionCompensator::new(0.0, 0.04, 0.05, 0.1).unwrap();
    assert!((t.compensate(&Input::new(0.0, 0.02), half_pi)[1] - 0.01).abs() < 1e-15);
    // Validation and the paper's bounds.
    assert!(FrictionCompensator::new(-0.1, 0.04, 0.0, 0.04).is_err());
    assert!(FrictionCompensator::new(0.06, 0.0, 0.0, 0.04).is_err());
    assert!(FrictionCompensator::new(0.06, 0.04, 0.0, f64::NAN).is_err());
    let p = Params::<f64>::switchblade();
    assert!(c.within_paper_bounds(&p));
    assert!(!FrictionCompensator::new(0.3, 0.04, 0.0, 0.04).unwrap().within_paper_bounds(&p));
}
