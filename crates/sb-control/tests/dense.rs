//! Riccati design at any size (`sb_control::dense`): the DARE residual on random stabilizable
//! systems of 1–12 states and 1–4 inputs, agreement with the fixed-size doubling (a second
//! method), the dual for dlqe, and each named error for its cause.

use nalgebra::{DMatrix, SMatrix};
use sb_control::dense::{DareError, check, dare, dlqe, dlqr};

/// A small deterministic generator (64-bit LCG), uniform in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
    fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.next())
    }
}

fn residual(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>, s: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let bxb = b.transpose() * x * b + r;
    let axb = a.transpose() * x * b + s;
    let rhs = a.transpose() * x * a - &axb * bxb.clone().try_inverse().unwrap() * axb.transpose() + q;
    (x - rhs).amax() / x.amax().max(1.0)
}

#[test]
fn random_systems_of_every_size_solve_to_rounding() {
    let mut rng = Lcg(7);
    let mut solved = 0;
    for n in 1..=12 {
        for m in 1..=4 {
            let a = rng.matrix(n, n) * 0.9;
            let b = rng.matrix(n, m);
            let h = rng.matrix(n, n);
            let q = h.transpose() * &h + DMatrix::identity(n, n) * 0.1;
            let k = rng.matrix(m, m);
            let r = k.transpose() * &k + DMatrix::identity(m, m);
            let s = rng.matrix(n, m) * 0.05;
            let sol = dare(&a, &b, &q, &r, Some(&s)).unwrap_or_else(|e| panic!("n={n} m={m}: {e}"));
            let res = residual(&a, &b, &q, &r, &s, &sol.x);
            assert!(res < 1e-11, "n={n} m={m}: residual {res:e}");
            assert!((&sol.x - sol.x.transpose()).amax() < 1e-12 * sol.x.amax().max(1.0));
            assert!(sol.eigenvalues.iter().all(|z| z.norm() < 1.0), "n={n} m={m}: not stabilizing");
            assert_eq!(sol.eigenvalues.len(), n);
            solved += 1;
        }
    }
    assert_eq!(solved, 48);
}

#[test]
fn agrees_with_the_fixed_size_doubling_on_eight_states_and_two_inputs() {
    let mut rng = Lcg(11);
    for _ in 0..5 {
        let a = rng.matrix(8, 8) * 0.95;
        let b = rng.matrix(8, 2);
        let h = rng.matrix(8, 8);
        let q = h.transpose() * &h + DMatrix::identity(8, 8) * 0.01;
        let r = DMatrix::from_row_slice(2, 2, &[2.0, 0.3, 0.3, 1.0]);
        let s = rng.matrix(8, 2) * 0.02;
        let (k, x, _) = dlqr(&a, &b, &q, &r, Some(&s)).unwrap();
        let fixed = sb_control::dlqr(
            &SMatrix::<f64, 8, 8>::from_iterator(a.iter().copied()),
            &SMatrix::<f64, 8, 2>::from_iterator(b.iter().copied()),
            &SMatrix::<f64, 8, 8>::from_iterator(q.iter().copied()),
            &SMatrix::<f64, 2, 2>::from_iterator(r.iter().copied()),
            &SMatrix::<f64, 8, 2>::from_iterator(s.iter().copied()),
            &sb_control::riccati::RiccatiSettings::default(),
        )
        .unwrap();
        let dk = (k - DMatrix::from_iterator(2, 8, fixed.k.iter().copied())).amax();
        let dx = (x - DMatrix::from_iterator(8, 8, fixed.p.iter().copied())).amax();
        assert!(dk < 1e-9 * fixed.k.amax() && dx < 1e-9 * fixed.p.amax(), "dK {dk:e} dX {dx:e}");
    }
}

#[test]
fn dlqe_is_the_dual_and_its_filter_is_stable() {
    let mut rng = Lcg(3);
    let (n, ny, nw) = (5, 2, 3);
    let a = rng.matrix(n, n) * 0.9;
    let g = rng.matrix(n, nw);
    let c = rng.matrix(ny, n);
    let qn = DMatrix::identity(nw, nw) * 0.5;
    let rn = DMatrix::identity(ny, ny) * 0.1;
    let (l, p, e) = dlqe(&a, &g, &c, &qn, &rn).unwrap();
    // P solves the filter Riccati equation (the dual DARE).
    let q = &g * &qn * g.transpose();
    let res = residual(&a.transpose(), &c.transpose(), &q, &rn, &DMatrix::zeros(n, ny), &p);
    assert!(res < 1e-11, "residual {res:e}");
    // L = A P Cᵀ (C P Cᵀ + RN)⁻¹ and A − L C is stable.
    let expected = &a * &p * c.transpose() * (&c * &p * c.transpose() + &rn).try_inverse().unwrap();
    assert!((&l - expected).amax() < 1e-10);
    assert!(e.iter().all(|z| z.norm() < 1.0));
}

#[test]
fn each_cause_has_its_error() {
    let eye = |n| DMatrix::<f64>::identity(n, n);
    let d = |v: &[f64]| DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(v));
    let a = d(&[2.0, 0.5]);
    let b = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
    let ok = dare(&a, &b, &eye(2), &eye(1), None);
    assert!(ok.is_ok());
    let cases: Vec<(Result<(), DareError>, &str)> = vec![
        (check(&DMatrix::zeros(2, 3), &b, &eye(2), &eye(1), None), "A must have shape"),
        (check(&a, &DMatrix::zeros(3, 1), &eye(2), &eye(1), None), "B must have shape"),
        (check(&a, &b, &d(&[1.0, f64::NAN]), &eye(1), None), "Q has a NaN"),
        (check(&a, &b, &eye(2), &d(&[-1.0]), None), "R must be symmetric positive definite"),
        (check(&a, &b, &DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]), &eye(1), None), "Q must be symmetric"),
        (check(&a, &b, &d(&[1.0, -0.5]), &eye(1), None), "positive semidefinite"),
        // The unstable mode (2) is not reached by B.
        (check(&a, &DMatrix::from_row_slice(2, 1, &[0.0, 1.0]), &eye(2), &eye(1), None), "not stabilizable"),
        // The unstable mode is not in the cost.
        (check(&a, &b, &d(&[0.0, 1.0]), &eye(1), None), "not detectable"),
    ];
    for (result, needle) in cases {
        let e = result.expect_err(needle);
        assert!(e.to_string().contains(needle), "'{e}' lacks '{needle}'");
    }
    match check(&a, &DMatrix::from_row_slice(2, 1, &[0.0, 1.0]), &eye(2), &eye(1), None) {
        Err(DareError::NotStabilizable { eigenvalue }) => assert!((eigenvalue.re - 2.0).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    // dlqe: C does not see the unstable mode; the noise does not excite it.
    let c_blind = DMatrix::from_row_slice(1, 2, &[0.0, 1.0]);
    let e = dlqe(&a, &eye(2), &c_blind, &eye(2), &eye(1)).unwrap_err();
    assert!(matches!(e, DareError::NotObservable { .. }) && e.to_string().contains("not seen by C"), "{e}");
    let g_quiet = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let e = dlqe(&a, &g_quiet, &DMatrix::from_row_slice(1, 2, &[1.0, 1.0]), &eye(1), &eye(1)).unwrap_err();
    assert!(matches!(e, DareError::NoiseMissesMode { .. }), "{e}");
}
