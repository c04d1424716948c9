//! The simulator's closed-form eq (12) (`mode_dynamics`) against the reference projection
//! (`projected_dynamics_from`): the same q̈ and constraint forces in every mode, to rounding, over
//! random states; the fused M and F against `mass_matrix` and `bias_vector`; the fast energy
//! against the body-velocity one; and f32 agreeing with f64.

use nalgebra::Vector4;
use proptest::prelude::*;
use sb_model::constraints::projected_dynamics_from;
use sb_model::mode_dynamics::{MassAndBias, ModelConstants, mechanical_energy, mode_dynamics};
use sb_model::{Mode, Params, bias_vector, kinetic_energy, mass_matrix, potential_energy};

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale.max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn closed_form_equals_the_reference_projection(
        w in -0.05..0.3f64, phi in -20.0..20.0f64, alpha in 0.2..2.9f64, theta in -1.0..4.0f64,
        wd in -1.0..1.0f64, phid in -30.0..30.0f64, alphad in -5.0..5.0f64, thetad in -5.0..5.0f64,
        f0 in -20.0..20.0f64, f1 in -2.0..2.0f64, f2 in -5.0..5.0f64, f3 in -5.0..5.0f64,
    ) {
        let p = Params::<f64>::switchblade();
        let q = Vector4::new(w, phi, alpha, theta);
        let qd = Vector4::new(wd, phid, alphad, thetad);
        // T + V the simulator's way (½ q̇ᵀMq̇, V closed form) against T from the bodies' velocities
        // and V from their positions (sb-model's energy.rs).
        let (kinetic, potential) = (kinetic_energy(&p, &q, &qd), potential_energy(&p, &q));
        let fast = mechanical_energy(&ModelConstants::new(&p), &q, &qd);
        prop_assert!(close(fast, kinetic + potential, kinetic.abs() + potential.abs()), "T + V {} vs {}", fast, kinetic + potential);
        let mb = MassAndBias::new(&p, &q, &qd);
        let m_ref = mass_matrix(&p, &q);
        let f_ref = bias_vector(&p, &q, &qd);
        let m = mb.m.matrix();
        for i in 0..4 {
            prop_assert!(close(mb.bias[i], f_ref[i], f_ref.amax()), "F[{i}] {} vs {}", mb.bias[i], f_ref[i]);
            for j in 0..4 {
                prop_assert!(close(m[(i, j)], m_ref[(i, j)], m_ref.amax()), "M[{i},{j}]");
            }
        }
        prop_assert_eq!(m, m.transpose());
        prop_assert!((mb.sin_alpha - alpha.sin()).abs() <= f64::EPSILON * alpha.sin().abs());
        let force = Vector4::new(f0, f1, f2, f3);
        for mode in Mode::ALL {
            let fast = mode_dynamics(&p, mode, &mb.m, &[f0, f1, f2, f3], true).unwrap();
            let reference = projected_dynamics_from(&p, mode, &m_ref, &force, false).unwrap();
            let scale = reference.qdd.amax();
            for i in 0..4 {
                prop_assert!(close(fast.qdd[i], reference.qdd[i], scale), "{} q̈[{i}] {} vs {}", mode.name(), fast.qdd[i], reference.qdd[i]);
            }
            let fscale = force.amax();
            prop_assert!(close(fast.no_slip_force, reference.no_slip_force, fscale), "{} λ1", mode.name());
            prop_assert!(close(fast.tread_force, reference.tread_force, fscale), "{} λ2 {} vs {}", mode.name(), fast.tread_force, reference.tread_force);
            prop_assert!(close(fast.chassis_force, reference.chassis_force, fscale), "{} λ3", mode.name());
            // Without forces, the same q̈ bit for bit and zero forces.
            let bare = mode_dynamics(&p, mode, &mb.m, &[f0, f1, f2, f3], false).unwrap();
            prop_assert_eq!(bare.qdd, fast.qdd);
            prop_assert_eq!((bare.tread_force, bare.chassis_force), (0.0, 0.0));
        }
    }
}

#[test]
fn q_ddot_keeps_the_mode_constraints() {
    // In mode TC, q̈ is along (ρ, 1, 1, 1): the treads, tread assemblies and chassis turn together.
    let p = Params::<f64>::switchblade();
    let q = Vector4::new(0.1, 0.3, 1.4, 1.9);
    let qd = Vector4::new(0.05, 0.2, 0.2, 0.2);
    let mb = MassAndBias::new(&p, &q, &qd);
    let f = [1.0, -0.3, 0.7, 0.2];
    let tc = mode_dynamics(&p, Mode::TreadChassis, &mb.m, &f, false).unwrap().qdd;
    assert!((tc[1] - tc[2]).abs() < 1e-15 && (tc[2] - tc[3]).abs() < 1e-15);
    assert!((tc[0] - p.rho() * tc[2]).abs() < 1e-15);
    for mode in Mode::ALL {
        let a = mode_dynamics(&p, mode, &mb.m, &f, false).unwrap().qdd;
        // No-slip (eq 9): ẅ + r φ̈ − (r + ρ) α̈ = 0 in every mode.
        assert!((a[0] + p.r() * a[1] - p.r_rho() * a[2]).abs() < 1e-13, "{}", mode.name());
        if mode.tread_stiction() {
            assert!((a[1] - a[2]).abs() < 1e-13);
        }
        if mode.chassis_stiction() {
            assert!((a[2] - a[3]).abs() < 1e-13);
        }
    }
}

#[test]
fn non_finite_input_is_none_not_a_panic() {
    let p = Params::<f64>::switchblade();
    let q = Vector4::new(0.1, 0.0, f64::NAN, 1.0);
    let mb = MassAndBias::new(&p, &q, &Vector4::zeros());
    for mode in Mode::ALL {
        assert!(mode_dynamics(&p, mode, &mb.m, &[0.0; 4], true).is_none(), "{}", mode.name());
    }
}

#[test]
fn f32_agrees_with_f64() {
    let p = Params::<f64>::switchblade();
    let p32 = p.cast::<f32>().unwrap();
    let q = Vector4::new(0.12, -0.4, 1.6, 1.8);
    let qd = Vector4::new(0.03, 0.5, -0.2, 0.1);
    let f = [0.4, -0.1, 0.3, 0.2];
    let a = mode_dynamics(&p, Mode::NoSlip, &MassAndBias::new(&p, &q, &qd).m, &f, true).unwrap();
    let b = mode_dynamics(&p32, Mode::NoSlip, &MassAndBias::new(&p32, &q.cast(), &qd.cast()).m, &f.map(|x| x as f32), true).unwrap();
    for i in 0..4 {
        assert!((a.qdd[i] - f64::from(b.qdd[i])).abs() < 1e-4 * a.qdd[i].abs().max(1.0), "{i}");
    }
}
