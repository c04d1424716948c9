//! The floating-base model (`sb_model::floating_base`, issue 16's first part) against the edge
//! model and against its own sympy derivation:
//! - on the edge (z = z(q)), Jᵀ M J and Jᵀ (M J̇ q̇ + h) are the edge model's M(q) and F(q, q̇) of
//!   eq (1), and T and V are its energies, over random states and edge radii;
//! - M, h, T and V equal `tools/derive_floating_base.py`'s (sympy, from the energies; fixture
//!   `tests/fixtures/floating_base_reference.rs`) to 1e-12;
//! - physics: M is symmetric positive definite, and a free robot's momentum changes only by
//!   gravity (h's translational rows sum the bodies' centripetal forces and m g).

use nalgebra::{SMatrix, Vector4};
use proptest::prelude::*;
use sb_model::floating_base::{FbCoords, edge_embedding, fb_bias, fb_kinetic_energy, fb_mass_matrix, fb_potential_energy};
use sb_model::{Params, bias_vector, kinetic_energy, mass_matrix, potential_energy};

fn robot(rho: f64) -> Params<f64> {
    let mut b = Params::<f64>::builder();
    b.rho = rho;
    b.build().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn on_the_edge_it_is_the_edge_model(
        w in -0.05..0.3f64, phi in -20.0..20.0f64, alpha in 0.2..2.9f64, theta in -1.0..4.0f64,
        wd in -1.0..1.0f64, phid in -30.0..30.0f64, alphad in -5.0..5.0f64, thetad in -5.0..5.0f64,
        rho in 0.0..0.05f64,
    ) {
        let p = robot(rho);
        let (q, qd) = (Vector4::new(w, phi, alpha, theta), Vector4::new(wd, phid, alphad, thetad));
        let (z, j, jd_qd) = edge_embedding(&p, &q, &qd);
        let zd = j * qd;
        let m = fb_mass_matrix(&p, &z);
        let m_edge = j.transpose() * m * j;
        let m_ref = mass_matrix(&p, &q);
        prop_assert!((m_edge - m_ref).amax() <= 1e-12 * m_ref.amax(), "M: {:e}", (m_edge - m_ref).amax());
        let f_edge = j.transpose() * (m * jd_qd + fb_bias(&p, &z, &zd));
        let f_ref = bias_vector(&p, &q, &qd);
        prop_assert!((f_edge - f_ref).amax() <= 1e-11 * f_ref.amax().max(1.0), "F: {:e}", (f_edge - f_ref).amax());
        let t = kinetic_energy(&p, &q, &qd);
        prop_assert!((fb_kinetic_energy(&p, &z, &zd) - t).abs() <= 1e-12 * t.max(1.0));
        let v = potential_energy(&p, &q);
        prop_assert!((fb_potential_energy(&p, &z) - v).abs() <= 1e-12 * v.abs().max(1.0));
        // The embedding's Jacobian is the derivative of z(q): central differences.
        let eps = 1e-6;
        for k in 0..4 {
            let mut dq = Vector4::zeros();
            dq[k] = eps;
            let (zp, _, _) = edge_embedding(&p, &(q + dq), &qd);
            let (zm, _, _) = edge_embedding(&p, &(q - dq), &qd);
            let col = (zp - zm) / (2.0 * eps);
            prop_assert!((col - j.column(k)).amax() < 1e-8, "column {}", k);
        }
        // And J̇ q̇ the derivative of J q̇ along q̇.
        let h = 1e-6;
        let (_, jp, _) = edge_embedding(&p, &(q + qd * h), &qd);
        let (_, jm, _) = edge_embedding(&p, &(q - qd * h), &qd);
        let numeric = (jp - jm) * qd / (2.0 * h);
        prop_assert!((numeric - jd_qd).amax() < 1e-6 * jd_qd.amax().max(1.0));
    }

    #[test]
    fn the_mass_matrix_is_symmetric_positive_definite(alpha in -7.0..7.0f64, theta in -7.0..7.0f64, x in -1.0..1.0f64) {
        let p = Params::<f64>::switchblade();
        let m = fb_mass_matrix(&p, &FbCoords::new(x, 0.3, alpha, 1.0, theta));
        prop_assert_eq!(m, m.transpose());
        prop_assert!(m.cholesky().is_some());
    }
}

/// A free robot (no contact, no motor): the total momentum m v_com changes at −m g ŷ only, so
/// the translational rows of M z̈ + h = 0 give m a_com = −m g ŷ whatever the joint motion.
#[test]
fn free_fall_accelerates_the_centre_of_mass_at_g() {
    let p = Params::<f64>::switchblade();
    for (alpha, theta, ad, td, phid) in [(0.3, -1.0, 2.0, -3.0, 5.0), (2.5, 0.7, -4.0, 1.5, -2.0), (1.6, 3.0, 0.0, 6.0, 0.0)] {
        let z = FbCoords::new(0.1, 0.2, alpha, 0.4, theta);
        let zd = FbCoords::new(0.3, -0.2, ad, phid, td);
        let zdd = fb_mass_matrix(&p, &z).cholesky().unwrap().solve(&(-fb_bias(&p, &z, &zd)));
        // a_com = (m_S p̈_S + m_T p̈_T + m_C p̈_C) / m, from the body kinematics.
        let (sa, ca, st, ct) = (alpha.sin(), alpha.cos(), theta.sin(), theta.cos());
        let a_t = [zdd[0] + p.l_t() * (ca * zdd[2] - sa * ad * ad), zdd[1] + p.l_t() * (-sa * zdd[2] - ca * ad * ad)];
        let a_c = [zdd[0] + p.l_c() * (ct * zdd[4] - st * td * td), zdd[1] + p.l_c() * (-st * zdd[4] - ct * td * td)];
        let a = |i: usize| (p.m_s() * zdd[i] + p.m_t() * a_t[i] + p.m_c() * a_c[i]) / p.m();
        assert!(a(0).abs() < 1e-12, "horizontal a_com {}", a(0));
        assert!((a(1) + p.g()).abs() < 1e-12, "vertical a_com {}", a(1));
    }
}

#[allow(dead_code)]
mod fixture {
    include!("../../../tests/fixtures/floating_base_reference.rs");
}

#[test]
fn the_model_matches_its_sympy_derivation() {
    assert!(fixture::FB_CASES.len() >= 6, "fixture cases");
    assert!(fixture::FB_CASES.iter().any(|c| c.rho == 0.0), "a sharp-edge case");
    for (i, c) in fixture::FB_CASES.iter().enumerate() {
        let p = robot(c.rho);
        let (z, zd) = (FbCoords::from(c.z), FbCoords::from(c.zd));
        let m_ref = SMatrix::<f64, 5, 5>::from_fn(|r, k| c.m[r][k]);
        let dm = (fb_mass_matrix(&p, &z) - m_ref).amax();
        assert!(dm <= 1e-12 * m_ref.amax(), "case {i}: |M - M_sympy| = {dm:e}");
        let h_ref = FbCoords::from(c.h);
        let dh = (fb_bias(&p, &z, &zd) - h_ref).amax();
        assert!(dh <= 1e-12 * h_ref.amax().max(1.0), "case {i}: |h - h_sympy| = {dh:e}");
        assert!((fb_kinetic_energy(&p, &z, &zd) - c.kinetic).abs() <= 1e-12 * c.kinetic.max(1.0), "case {i}: T");
        assert!((fb_potential_energy(&p, &z) - c.potential).abs() <= 1e-12 * c.potential.abs().max(1.0), "case {i}: V");
    }
}
