//! The design path at the horizontal equilibrium against the independent Python reference of
//! `tools/reference_design.py` (sympy Jacobians, quadrature discretization, python-control dlqr):
//! fixture `tests/fixtures/design_reference.rs`.

#[allow(dead_code)]
mod fixture {
    include!("fixtures/design_reference.rs");
}

use nalgebra::{DMatrix, SMatrix};
use switchblade::control::riccati::{RiccatiMethod, RiccatiSettings, dare_residual, dlqr};
use switchblade::control::{DesignSettings, Jacobian, design};
use switchblade::model::{Params, horizontal_equilibrium};

fn mat<const R: usize, const C: usize>(rows: &[[f64; C]; R]) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| rows[i][j])
}

/// max |a − b| / max |b|.
fn rel<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).amax() / b.amax()
}

struct Variant {
    jacobian: Jacobian,
    a: SMatrix<f64, 6, 6>,
    b: SMatrix<f64, 6, 2>,
    f: SMatrix<f64, 8, 8>,
    g: SMatrix<f64, 8, 2>,
    qd: SMatrix<f64, 8, 8>,
    rd: SMatrix<f64, 2, 2>,
    nd: SMatrix<f64, 8, 2>,
    k: SMatrix<f64, 2, 8>,
    p: SMatrix<f64, 8, 8>,
}

fn variants() -> [Variant; 2] {
    use fixture::*;
    [
        Variant {
            jacobian: Jacobian::Consistent,
            a: mat(&A_CONSISTENT),
            b: mat(&B_CONSISTENT),
            f: mat(&F_CONSISTENT),
            g: mat(&G_CONSISTENT),
            qd: mat(&QD_CONSISTENT),
            rd: mat(&RD_CONSISTENT),
            nd: mat(&ND_CONSISTENT),
            k: mat(&K_CONSISTENT),
            p: mat(&P_CONSISTENT),
        },
        Variant {
            jacobian: Jacobian::Paper,
            a: mat(&A_PAPER),
            b: mat(&B_PAPER),
            f: mat(&F_PAPER),
            g: mat(&G_PAPER),
            qd: mat(&QD_PAPER),
            rd: mat(&RD_PAPER),
            nd: mat(&ND_PAPER),
            k: mat(&K_PAPER),
            p: mat(&P_PAPER),
        },
    ]
}

#[test]
fn equilibrium_matches_reference() {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    assert!((e.w - fixture::W_STAR).abs() < 1e-15);
    assert!((e.phi - fixture::X_STAR[0]).abs() < 1e-14);
    assert!((e.u[1] - fixture::U_STAR[1]).abs() < 1e-15);
}

#[test]
fn design_matches_python_reference_for_both_jacobians() {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    for v in variants() {
        let settings = DesignSettings { jacobian: v.jacobian, ..DesignSettings::default() };
        let d = design(&p, &e, &settings).unwrap();
        // Finite differences (Richardson) vs the symbolic Jacobian: 1e-7 relative.
        let da = rel(&d.linear.a, &v.a);
        assert!(da < 1e-7, "{:?}: A rel err {da:e}", v.jacobian);
        assert!(rel(&d.linear.b, &v.b) < 1e-12);
        // Van Loan's block exponential vs quadrature.
        for (name, err) in [
            ("F", rel(&d.discrete.f, &v.f)),
            ("G", rel(&d.discrete.g, &v.g)),
            ("Qd", rel(&d.discrete.q, &v.qd)),
            ("Rd", rel(&d.discrete.r, &v.rd)),
            ("Nd", rel(&d.discrete.n, &v.nd)),
        ] {
            assert!(err < 1e-8, "{:?}: {name} rel err {err:e}", v.jacobian);
        }
        // The LQR solved on the reference F, G, Qd, Rd, Nd: python-control's K to 1e-8.
        let lqr = dlqr(&v.f, &v.g, &v.qd, &v.rd, &v.nd, &RiccatiSettings::default()).unwrap();
        let dk = rel(&lqr.k, &v.k);
        assert!(dk < 1e-8, "{:?}: K rel err {dk:e}", v.jacobian);
        assert!(rel(&lqr.p, &v.p) < 1e-9);
        // And the whole path from the model: the paper's gain is −K.
        let dk_full = rel(&d.k_paper(), &(-v.k));
        assert!(dk_full < 1e-8, "{:?}: full-path K rel err {dk_full:e}", v.jacobian);
        assert!(d.dare_residual < 1e-10, "DARE residual {:e}", d.dare_residual);
        assert!(d.spectral_radius < 1.0);
        let eig_max = fixture::EIG_ABS_CONSISTENT.iter().cloned().fold(0.0, f64::max);
        if v.jacobian == Jacobian::Consistent {
            assert!((d.spectral_radius - eig_max).abs() < 1e-8, "{} vs {eig_max}", d.spectral_radius);
        }
        println!(
            "{:?}: |dA| {da:.1e}, |dK| {dk:.1e} (reference F..) {dk_full:.1e} (full path), doubling iterations {}, residual {:.1e}, radius {:.6}",
            v.jacobian, lqr.iterations, d.dare_residual, d.spectral_radius
        );
    }
}

#[test]
fn doubling_and_plain_recursion_agree() {
    let v = &variants()[0];
    let doubling = dlqr(&v.f, &v.g, &v.qd, &v.rd, &v.nd, &RiccatiSettings::default()).unwrap();
    let settings = RiccatiSettings { method: RiccatiMethod::Recursion, ..RiccatiSettings::default() };
    let recursion = dlqr(&v.f, &v.g, &v.qd, &v.rd, &v.nd, &settings).unwrap();
    println!("iterations: doubling {}, recursion {}", doubling.iterations, recursion.iterations);
    assert!(doubling.iterations < 40, "doubling took {}", doubling.iterations);
    assert!(recursion.iterations > 1000, "recursion took only {}", recursion.iterations);
    // The recursion stops at a relative step of 1e-12 while converging at rate ~0.998 per step,
    // so its error is ~1e-12 / (1 − 0.998) ≈ 1e-9.
    assert!(rel(&recursion.p, &doubling.p) < 1e-8, "{:e}", rel(&recursion.p, &doubling.p));
    assert!(rel(&recursion.k, &doubling.k) < 1e-8);
    for lqr in [&doubling, &recursion] {
        assert!(dare_residual(&v.f, &v.g, &v.qd, &v.rd, &v.nd, &lqr.p) < 1e-10);
    }
    // Too few iterations is an error, not a loop forever or a silent answer.
    let short = RiccatiSettings { method: RiccatiMethod::Recursion, max_iterations: 100, ..RiccatiSettings::default() };
    assert!(matches!(
        dlqr(&v.f, &v.g, &v.qd, &v.rd, &v.nd, &short),
        Err(switchblade::control::DesignError::RiccatiDidNotConverge { iterations: 100, .. })
    ));
}

#[test]
fn closed_loop_eigenvalues_match_reference() {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    let d = design(&p, &e, &DesignSettings::default()).unwrap();
    let closed = d.discrete.f - d.discrete.g * d.lqr.k;
    let dynamic = DMatrix::from_column_slice(8, 8, closed.as_slice());
    let mut moduli: Vec<f64> = dynamic.complex_eigenvalues().iter().map(|z| z.norm()).collect();
    moduli.sort_by(f64::total_cmp);
    for (got, want) in moduli.iter().zip(fixture::EIG_ABS_CONSISTENT) {
        assert!((got - want).abs() < 1e-7, "{got} vs {want}");
    }
}
