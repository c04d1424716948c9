//! The edge contact's rows (`sb_model::edge_contact`, issue 16) against finite differences and
//! against the edge model:
//! - J_n is the gradient of the gap, J̇_n ż and J̇_t ż the derivatives of the rows along the
//!   motion (central differences over random states, edge centres and radii);
//! - on the edge embedding the gap is 0, J_n J = 0 and J_t J = −a₁ (eq 9's no-slip row), so the
//!   edge model's motions are the contact's rolling ones, and w is recovered;
//! - the belt's slip rate is the material point's velocity along d, computed from the bodies'
//!   positions (the belt point carried by the assembly plus the belt's drive).

use nalgebra::Vector4;
use proptest::prelude::*;
use sb_model::Params;
use sb_model::edge_contact::{edge_contact, edge_coordinates};
use sb_model::floating_base::{FbCoords, edge_embedding};

fn robot(rho: f64) -> Params<f64> {
    let mut b = Params::<f64>::builder();
    b.rho = rho;
    b.build().unwrap()
}

fn state(v: [f64; 10]) -> (FbCoords<f64>, FbCoords<f64>) {
    (FbCoords::new(v[0], v[1], v[2], v[3], v[4]), FbCoords::new(v[5], v[6], v[7], v[8], v[9]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn rows_and_rate_terms_are_the_derivatives(
        x in -0.3..0.3f64, y in -0.3..0.3f64, alpha in -3.0..3.0f64, phi in -9.0..9.0f64, theta in -3.0..3.0f64,
        xd in -2.0..2.0f64, yd in -2.0..2.0f64, alphad in -5.0..5.0f64, phid in -30.0..30.0f64, thetad in -5.0..5.0f64,
        ex in -0.2..0.2f64, ey in -0.2..0.2f64, rho in 0.0..0.05f64,
    ) {
        let p = robot(rho);
        let edge = (ex, ey);
        let (z, zd) = state([x, y, alpha, phi, theta, xd, yd, alphad, phid, thetad]);
        let c = edge_contact(&p, edge, &z, &zd);
        // ∇g = J_n, by central differences in each coordinate.
        let eps = 1e-6;
        for k in 0..5 {
            let mut dz = FbCoords::zeros();
            dz[k] = eps;
            let gp = edge_contact(&p, edge, &(z + dz), &zd).gap;
            let gm = edge_contact(&p, edge, &(z - dz), &zd).gap;
            prop_assert!(((gp - gm) / (2.0 * eps) - c.normal[k]).abs() < 1e-8, "dg/dz{}", k);
        }
        // J̇ ż: the rows differentiated along the motion z + ż t.
        let h = 1e-6;
        let cp = edge_contact(&p, edge, &(z + zd * h), &zd);
        let cm = edge_contact(&p, edge, &(z - zd * h), &zd);
        let jn_dot = (cp.normal - cm.normal).dot(&zd) / (2.0 * h);
        let jt_dot = (cp.tangent - cm.tangent).dot(&zd) / (2.0 * h);
        let scale = zd.amax() * zd.amax() + 1.0;
        prop_assert!((jn_dot - c.normal_rate).abs() < 1e-6 * scale, "J̇n ż {} vs {}", jn_dot, c.normal_rate);
        prop_assert!((jt_dot - c.tangent_rate).abs() < 1e-6 * scale, "J̇t ż {} vs {}", jt_dot, c.tangent_rate);
        // ẇ is the derivative of w along the motion.
        prop_assert!(((cp.w - cm.w) / (2.0 * h) - c.w_rate).abs() < 1e-6 * scale);
        // The slip rate from the bodies: the belt point at the contact, carried by the assembly
        // (p_S − r n + w d, rotating at α̇) and driven along d at −r (φ̇ − α̇).
        let (sa, ca) = alpha.sin_cos();
        let (d, n) = ((sa, ca), (-ca, sa));
        let carried = (xd - p.r() * alphad * d.0 - c.w * alphad * n.0, yd - p.r() * alphad * d.1 - c.w * alphad * n.1);
        let belt = -p.r() * (phid - alphad);
        let along = carried.0 * d.0 + carried.1 * d.1 + belt;
        prop_assert!((along - c.slip_rate(&zd)).abs() < 1e-12 * scale);
    }

    #[test]
    fn on_the_edge_it_is_the_edge_models_rolling(
        w in -0.05..0.3f64, phi in -20.0..20.0f64, alpha in 0.2..2.9f64, theta in -1.0..4.0f64,
        wd in -1.0..1.0f64, phid in -30.0..30.0f64, alphad in -5.0..5.0f64, thetad in -5.0..5.0f64,
        rho in 0.0..0.05f64,
    ) {
        let p = robot(rho);
        let (q, qd) = (Vector4::new(w, phi, alpha, theta), Vector4::new(wd, phid, alphad, thetad));
        let (z, j, _) = edge_embedding(&p, &q, &qd);
        let zd = j * qd;
        let c = edge_contact(&p, (0.0, 0.0), &z, &zd);
        prop_assert!(c.gap.abs() < 1e-14);
        prop_assert!((c.normal.transpose() * j).amax() < 1e-14);
        let a1 = Vector4::new(1.0, p.r(), -p.r_rho(), 0.0);
        prop_assert!((c.tangent.transpose() * j + a1.transpose()).amax() < 1e-14);
        let (q_back, qd_back) = edge_coordinates(&p, (0.0, 0.0), &z, &zd);
        prop_assert!((q_back - q).amax() < 1e-14 * (1.0 + q.amax()));
        prop_assert!((qd_back - qd).amax() < 1e-13 * (1.0 + qd.amax()));
    }
}

#[allow(dead_code)]
mod fixture {
    include!("../../../tests/fixtures/floating_base_reference.rs");
}

/// `tools/derive_floating_base.py` derives the contact from the geometry and the belt point's
/// velocity (sympy, 30 digits); the implementation agrees to 1e-12.
#[test]
fn agrees_with_the_sympy_derivation() {
    assert!(fixture::EDGE_CASES.len() >= 6 && fixture::EDGE_CASES.iter().any(|c| c.rho == 0.0));
    for (i, c) in fixture::EDGE_CASES.iter().enumerate() {
        let p = robot(c.rho);
        let (z, zd) = (FbCoords::from(c.z), FbCoords::from(c.zd));
        let got = edge_contact(&p, (c.edge[0], c.edge[1]), &z, &zd);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(got.gap, c.gap) && close(got.w, c.w) && close(got.w_rate, c.w_rate), "case {i}: gap, w, w'");
        assert!(close(got.normal_rate, c.normal_rate) && close(got.tangent_rate, c.tangent_rate), "case {i}: rate terms");
        for k in 0..5 {
            assert!(close(got.normal[k], c.normal[k]) && close(got.tangent[k], c.tangent[k]), "case {i}: rows, column {k}");
        }
    }
}
