//! The edge contact's rows (`sb_model::edge_contact`, issue 16) against finite differences and
//! against the edge model:
//! - J_n is the gradient of the gap, J̇_n ż and J̇_t ż the derivatives of the rows along the
//!   motion (central differences over random states, edge centres and radii);
//! - on the edge embedding the gap is 0, J_n J = 0 and J_t J = −a₁ (eq 9's no-slip row), so the
//!   edge model's motions are the contact's rolling ones, and w is recovered;
//! - the belt's slip rate is the material point's velocity along d, computed from the bodies'
//!   positions (the belt point carried by the assembly plus the belt's drive);
//! - the whole belt (`belt_contact`): every part's rows are the derivatives of its gap and
//!   slip, the nearest part is the one with the smallest gap, and at the run's ends the arcs'
//!   gap, J_n and J_t are the run's (the capsule's gap is C¹).

use nalgebra::Vector4;
use proptest::prelude::*;
use sb_model::Params;
use sb_model::edge_contact::{BeltPart, belt_contact, edge_contact, edge_coordinates};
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

const PARTS: [BeltPart; 4] = [BeltPart::LowerRun, BeltPart::UpperRun, BeltPart::Idler, BeltPart::Drive];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn belt_parts_rows_are_the_derivatives(
        x in -0.3..0.3f64, y in -0.3..0.3f64, alpha in -3.0..3.0f64, phi in -9.0..9.0f64, theta in -3.0..3.0f64,
        xd in -2.0..2.0f64, yd in -2.0..2.0f64, alphad in -5.0..5.0f64, phid in -30.0..30.0f64, thetad in -5.0..5.0f64,
        ex in -0.4..0.4f64, ey in -0.4..0.4f64, rho in 0.0..0.05f64,
    ) {
        let p = robot(rho);
        let edge = (ex, ey);
        let (z, zd) = state([x, y, alpha, phi, theta, xd, yd, alphad, phid, thetad]);
        let scale = zd.amax() * zd.amax() + 1.0;
        for part in PARTS {
            let c = belt_contact(&p, edge, part, &z, &zd);
            // An arc's distance is singular at its centre: states near it are skipped.
            let arc = matches!(part, BeltPart::Idler | BeltPart::Drive);
            if arc && c.gap + p.r_rho() < 1e-3 {
                continue;
            }
            let eps = 1e-6;
            for k in 0..5 {
                let mut dz = FbCoords::zeros();
                dz[k] = eps;
                let gp = belt_contact(&p, edge, part, &(z + dz), &zd).gap;
                let gm = belt_contact(&p, edge, part, &(z - dz), &zd).gap;
                prop_assert!(((gp - gm) / (2.0 * eps) - c.normal[k]).abs() < 1e-7, "{:?}: dg/dz{}", part, k);
            }
            let h = 1e-6;
            let cp = belt_contact(&p, edge, part, &(z + zd * h), &zd);
            let cm = belt_contact(&p, edge, part, &(z - zd * h), &zd);
            let jn_dot = (cp.normal - cm.normal).dot(&zd) / (2.0 * h);
            let jt_dot = (cp.tangent - cm.tangent).dot(&zd) / (2.0 * h);
            let curv = if arc { scale / (c.gap + p.r_rho()).min(1.0) } else { scale };
            prop_assert!((jn_dot - c.normal_rate).abs() < 1e-5 * curv, "{:?}: J̇n ż {} vs {}", part, jn_dot, c.normal_rate);
            prop_assert!((jt_dot - c.tangent_rate).abs() < 1e-5 * curv, "{:?}: J̇t ż {} vs {}", part, jt_dot, c.tangent_rate);
            // The slip of the belt's material point from the bodies: on a run the assembly's point
            // plus the belt's drive; on an arc the rim point of a sprocket turning at φ̇.
            let (sa, ca) = alpha.sin_cos();
            let (d, n) = ((sa, ca), (-ca, sa));
            let along = match part {
                BeltPart::LowerRun | BeltPart::UpperRun => {
                    let side = if part == BeltPart::LowerRun { -1.0 } else { 1.0 };
                    let (ux, uy) = (side * n.0, side * n.1);
                    let carried = (xd - c.w * alphad * n.0, yd - c.w * alphad * n.1);
                    let v = (carried.0 + phid * p.r() * uy, carried.1 - phid * p.r() * ux);
                    -uy * v.0 + ux * v.1
                }
                _ => {
                    let s = if part == BeltPart::Idler { p.tread_length() } else { 0.0 };
                    let (cx, cy) = (x + s * d.0, y + s * d.1);
                    let (cvx, cvy) = (xd - s * alphad * n.0, yd - s * alphad * n.1);
                    let dist = ((ex - cx).powi(2) + (ey - cy).powi(2)).sqrt();
                    let (ux, uy) = ((ex - cx) / dist, (ey - cy) / dist);
                    let v = (cvx + phid * p.r() * uy, cvy - phid * p.r() * ux);
                    -uy * v.0 + ux * v.1
                }
            };
            prop_assert!((along - c.slip_rate(&zd)).abs() < 1e-12 * scale * 10.0, "{:?}: slip", part);
        }
        // The nearest part's gap is the capsule's distance (to the segment between the
        // sprockets' axes) less r + ρ.
        let near = BeltPart::nearest(&p, edge, &z);
        let cn = belt_contact(&p, edge, near, &z, &zd);
        let l = p.tread_length();
        let (px, py) = (x - ex, y - ey);
        let (sa, ca) = alpha.sin_cos();
        let t = (-(sa * px + ca * py)).clamp(0.0, l);
        let (qx, qy) = (px + t * sa, py + t * ca);
        let dist = (qx * qx + qy * qy).sqrt();
        prop_assume!(dist > 1e-3);
        prop_assert!((cn.gap - (dist - p.r_rho())).abs() < 1e-12, "{:?}: gap {} vs capsule {}", near, cn.gap, dist - p.r_rho());
    }

    #[test]
    fn arcs_meet_the_run_without_a_jump(
        x in -0.3..0.3f64, y in -0.3..0.3f64, alpha in -3.0..3.0f64, phi in -9.0..9.0f64, theta in -3.0..3.0f64,
        xd in -2.0..2.0f64, yd in -2.0..2.0f64, alphad in -5.0..5.0f64, phid in -30.0..30.0f64, thetad in -5.0..5.0f64,
        off in 0.0..0.05f64, idler in proptest::bool::ANY, upper in proptest::bool::ANY, rho in 0.0..0.05f64,
    ) {
        let p = robot(rho);
        let (z, zd) = state([x, y, alpha, phi, theta, xd, yd, alphad, phid, thetad]);
        let (sa, ca) = alpha.sin_cos();
        let s = if idler { p.tread_length() } else { 0.0 };
        // The edge's centre at the run's end, r + ρ + off from the run (the lower run's −n side
        // or the upper run's +n side).
        let k = (p.r_rho() + off) * if upper { -1.0 } else { 1.0 };
        let edge = (x + s * sa + k * ca, y + s * ca - k * sa);
        let run = belt_contact(&p, edge, if upper { BeltPart::UpperRun } else { BeltPart::LowerRun }, &z, &zd);
        let arc = belt_contact(&p, edge, if idler { BeltPart::Idler } else { BeltPart::Drive }, &z, &zd);
        prop_assert!((run.w - s).abs() < 1e-14);
        prop_assert!((run.gap - arc.gap).abs() < 1e-14 && (run.gap - off).abs() < 1e-14);
        prop_assert!((run.normal - arc.normal).amax() < 1e-14 && (run.tangent - arc.tangent).amax() < 1e-14);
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

/// Every part of the belt agrees with the sympy derivation of its own distance function and belt
/// point to 1e-12 (`tools/derive_floating_base.py`, 30 digits).
#[test]
fn belt_agrees_with_the_sympy_derivation() {
    assert!(fixture::BELT_CASES.len() >= 8);
    for (i, c) in fixture::BELT_CASES.iter().enumerate() {
        let p = robot(c.rho);
        let (z, zd) = (FbCoords::from(c.z), FbCoords::from(c.zd));
        let part = PARTS[usize::from(c.part)];
        assert_eq!(BeltPart::nearest(&p, (c.edge[0], c.edge[1]), &z), part, "case {i}: the nearest part");
        let got = belt_contact(&p, (c.edge[0], c.edge[1]), part, &z, &zd);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(got.gap, c.gap), "case {i} ({part:?}): gap {} vs {}", got.gap, c.gap);
        assert!(close(got.normal_rate, c.normal_rate) && close(got.tangent_rate, c.tangent_rate), "case {i} ({part:?}): rate terms");
        for k in 0..5 {
            assert!(close(got.normal[k], c.normal[k]) && close(got.tangent[k], c.tangent[k]), "case {i} ({part:?}): rows, column {k}");
        }
    }
}
