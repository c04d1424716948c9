//! The equilibrium manifold (eqs 13–17): the robot is at rest there, its centre of mass is over
//! the contact point, and unreachable poses are errors.

use sb_model::equilibrium::{com_offset, equilibrium_at_w};
use sb_model::friction::FrictionLaw;
use sb_model::{EquilibriumError, Mode, Params, equilibrium, horizontal_equilibrium, projected_dynamics, reduced_dynamics};

fn manifold_points() -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for alpha_deg in [60.0, 90.0, 100.0, 120.0, 150.0] {
        for i in 0..=10 {
            v.push((i as f64 * 0.0252, f64::to_radians(alpha_deg)));
        }
    }
    v
}

#[test]
fn at_equilibrium_the_accelerations_vanish_in_every_mode() {
    let p = Params::<f64>::switchblade();
    let mut checked = 0;
    for (w, alpha) in manifold_points() {
        let Ok(e) = equilibrium_at_w(&p, w, alpha) else { continue };
        checked += 1;
        let q = e.coords();
        let zero = nalgebra::Vector4::zeros();
        for mode in Mode::ALL {
            let d = projected_dynamics(&p, mode, &q, &zero, &e.u, FrictionLaw::Coulomb).unwrap();
            assert!(d.qdd.amax() < 1e-12, "w={w} alpha={alpha} {}: {}", mode.name(), d.qdd);
        }
        // Reduced form: f_l(x*) + Γ(x*) u* = 0.
        let r = reduced_dynamics(&p, &e.state(), FrictionLaw::Coulomb).unwrap();
        assert!((r.f_l + r.gamma * e.u).amax() < 1e-12);
        // The static reading of eq 17.
        assert!(com_offset(&p, &q).abs() < 1e-14, "com offset {}", com_offset(&p, &q));
    }
    assert!(checked > 30, "only {checked} feasible points");
}

#[test]
fn off_the_manifold_the_centre_of_mass_is_not_over_the_contact() {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    let mut q = e.coords();
    q[3] += 0.05;
    // The chassis centre moves by L_C (1 − cos 0.05) m_C / m ≈ 1.0e-4 m.
    assert!(com_offset(&p, &q).abs() > 5e-5, "{}", com_offset(&p, &q));
    // Driving the treads 0.2 rad along (keeping eq 7) moves the robot r·0.2 = 13.2 mm off the edge.
    let mut q = e.coords();
    q[1] += 0.2;
    q[0] -= p.r() * 0.2;
    assert!((com_offset(&p, &q).abs() - 0.0132).abs() < 1e-12, "{}", com_offset(&p, &q));
    let zero = nalgebra::Vector4::zeros();
    let d = projected_dynamics(&p, Mode::NoSlip, &q, &zero, &e.u, FrictionLaw::Off).unwrap();
    assert!(d.qdd[2].abs() > 0.1, "the robot must start to tip: {}", d.qdd);
}

#[test]
fn horizontal_equilibrium_is_the_papers() {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    let w = (3.662 * 0.122 + 1.828 * 0.126) / 5.580;
    assert!((e.w - w).abs() < 1e-15);
    assert_eq!(e.theta, core::f64::consts::FRAC_PI_2);
    assert!(e.u[0].abs() < 1e-15);
    // u2* = g (m_T L_T − m w*) / σ_T = −g m_C L_C / σ_T.
    assert!((e.u[1] + 9.81 * 3.662 * 0.122 / 31.595).abs() < 1e-15);
    // The general formula agrees with the special case.
    let g = equilibrium(&p, e.phi, e.alpha).unwrap();
    assert!((g.theta - e.theta).abs() < 1e-6 && (g.w - e.w).abs() < 1e-15);
}

#[test]
fn unreachable_pose_is_an_error_not_nan() {
    let p = Params::<f64>::switchblade();
    // At α* = 100° the far end of the tread needs sin θ* > 1.
    match equilibrium_at_w(&p, 0.252, 100f64.to_radians()) {
        Err(EquilibriumError::Unreachable { asin_arg }) => assert!(asin_arg > 1.0),
        other => panic!("expected Unreachable, got {other:?}"),
    }
    assert_eq!(equilibrium(&p, f64::NAN, 1.0), Err(EquilibriumError::NotFinite));
    assert!(format!("{}", EquilibriumError::Unreachable { asin_arg: 2.4 }).contains("2.4"));
}

#[test]
fn friction_stays_finite_near_vertical_tread() {
    let p = Params::<f64>::switchblade();
    for alpha in [0.0, 1e-12, -1e-9, core::f64::consts::PI] {
        let q = nalgebra::Vector4::new(0.1, 0.0, alpha, 0.3);
        let qd = nalgebra::Vector4::new(0.0, 1.0, 0.0, 0.0);
        let f = sb_model::friction_force(&p, &q, &qd, FrictionLaw::Coulomb);
        let bound = 0.216 * 5.58 * 9.81 * 0.066 / sb_model::params::MIN_SIN_ALPHA;
        assert!(f.iter().all(|x| x.is_finite()));
        assert!((f[1].abs() - bound).abs() < 1e-9, "{f}");
    }
}
