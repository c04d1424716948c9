//! Discrete Riccati design at any size, with python-control's conventions and errors that name
//! the cause (feature `alloc`; the fixed-size, allocation-free [`crate::dlqr`] and
//! [`crate::kalman::dlqe`] stay what the design path and firmware use).
//!
//! - [`dare`]`(A, B, Q, R, S)` → (X, closed-loop eigenvalues, G) like `control.dare`:
//!   X = AᵀXA − (AᵀXB + S)(BᵀXB + R)⁻¹(BᵀXA + Sᵀ) + Q, G = (BᵀXB + R)⁻¹(BᵀXA + Sᵀ).
//! - [`dlqr`]`(A, B, Q, R, N)` → (K, S, E) like `control.dlqr` (u = −K x).
//! - [`dlqe`]`(A, G, C, QN, RN)` → (L, P, E) like `control.dlqe`: the dual problem
//!   dare(Aᵀ, Cᵀ, G QN Gᵀ, RN), L = A P Cᵀ (C P Cᵀ + RN)⁻¹, E = eig(A − L C).
//!
//! **Checks, in this order**, each its own [`DareError`]: shapes; finite entries; R symmetric
//! positive definite (Cholesky); Q − S R⁻¹ Sᵀ symmetric positive semidefinite (its smallest
//! eigenvalue ≥ −1e-10·max(1, ‖Q‖)); (A, B) stabilizable and (Q − S R⁻¹ Sᵀ, A − B R⁻¹ Sᵀ)
//! detectable, both by the PBH rank test at each eigenvalue with |λ| ≥ 1 − 1e-10
//! (rank [A − λI, B] = n, rank [A − λI; Q̃] = n, judged by the smallest singular value against
//! 1e-9 of the matrix's largest). Under these the stabilizing solution exists and is unique.
//!
//! **Solver**: the structured doubling algorithm (Chu, Fan, Lin 2005) on A₀ = A − B R⁻¹ Sᵀ,
//! G₀ = B R⁻¹ Bᵀ, H₀ = Q − S R⁻¹ Sᵀ: Aₖ₊₁ = Aₖ (I + GₖHₖ)⁻¹ Aₖ, Gₖ₊₁ = Gₖ + Aₖ (I + GₖHₖ)⁻¹ Gₖ Aₖᵀ,
//! Hₖ₊₁ = Hₖ + Aₖᵀ Hₖ (I + GₖHₖ)⁻¹ Aₖ; Hₖ → X quadratically. Stops when
//! ‖Hₖ₊₁ − Hₖ‖ ≤ 1e-14·‖Hₖ₊₁‖ (at most [`MAX_DOUBLINGS`]), then one Newton (Hewer) step polishes X.

use alloc::vec::Vec;
use core::fmt;

use nalgebra::{Complex, DMatrix};

/// Most doubling steps (each squares the convergence factor; 60 is far more than any
/// stabilizable, detectable problem needs).
pub const MAX_DOUBLINGS: usize = 60;

/// (gain, Riccati solution, eigenvalues of the closed loop or of the estimator error): what
/// [`dlqr`] and [`dlqe`] return, in python-control's order.
pub type Triple = (DMatrix<f64>, DMatrix<f64>, Vec<Complex<f64>>);

/// Why a discrete Riccati design could not be done.
#[derive(Clone, Debug, PartialEq)]
pub enum DareError {
    /// A matrix has the wrong shape.
    Shape {
        /// Which matrix.
        name: &'static str,
        /// The shape it must have.
        expected: (usize, usize),
        /// Its shape.
        got: (usize, usize),
    },
    /// A matrix has a NaN or infinite entry.
    NonFinite {
        /// Which matrix.
        name: &'static str,
    },
    /// Q or R is not symmetric.
    NotSymmetric {
        /// Which matrix.
        name: &'static str,
    },
    /// R is not symmetric positive definite.
    RNotPositiveDefinite,
    /// Q − S R⁻¹ Sᵀ is not symmetric positive semidefinite.
    QNotPositiveSemidefinite {
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// (A, B) is not stabilizable: an eigenvalue with |λ| ≥ 1 that B cannot move.
    NotStabilizable {
        /// That eigenvalue.
        eigenvalue: Complex<f64>,
    },
    /// (Q, A) is not detectable: an eigenvalue with |λ| ≥ 1 whose mode Q does not see.
    NotDetectable {
        /// That eigenvalue.
        eigenvalue: Complex<f64>,
    },
    /// (C, A) is not detectable (dlqe): an eigenvalue with |λ| ≥ 1 whose mode C does not see.
    NotObservable {
        /// That eigenvalue.
        eigenvalue: Complex<f64>,
    },
    /// (A, G) is not stabilizable (dlqe): an eigenvalue with |λ| ≥ 1 whose mode the process
    /// noise G QN Gᵀ does not excite.
    NoiseMissesMode {
        /// That eigenvalue.
        eigenvalue: Complex<f64>,
    },
    /// The doubling did not converge.
    NoConvergence {
        /// Doubling steps made.
        iterations: usize,
    },
}

impl fmt::Display for DareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Shape { name, expected, got } => {
                write!(f, "{name} must have shape {expected:?}, got {got:?}")
            }
            Self::NonFinite { name } => write!(f, "{name} has a NaN or infinite entry"),
            Self::NotSymmetric { name } => write!(f, "{name} must be symmetric"),
            Self::RNotPositiveDefinite => write!(f, "R must be symmetric positive definite"),
            Self::QNotPositiveSemidefinite { min_eigenvalue } => write!(
                f,
                "Q (less the cross term, Q - N R^-1 N^T) must be symmetric positive semidefinite; its smallest eigenvalue is {min_eigenvalue:e}"
            ),
            Self::NotStabilizable { eigenvalue } => write!(
                f,
                "(A, B) is not stabilizable: the eigenvalue {:.6}{:+.6}i of A (|z| >= 1) is uncontrollable",
                eigenvalue.re, eigenvalue.im
            ),
            Self::NotDetectable { eigenvalue } => write!(
                f,
                "(Q, A) is not detectable: the mode of A at {:.6}{:+.6}i (|z| >= 1) does not appear in the cost Q",
                eigenvalue.re, eigenvalue.im
            ),
            Self::NotObservable { eigenvalue } => write!(
                f,
                "(C, A) is not detectable: the mode of A at {:.6}{:+.6}i (|z| >= 1) is not seen by C",
                eigenvalue.re, eigenvalue.im
            ),
            Self::NoiseMissesMode { eigenvalue } => write!(
                f,
                "(A, G) is not stabilizable: the process noise G QN G^T does not excite the mode of A at {:.6}{:+.6}i (|z| >= 1)",
                eigenvalue.re, eigenvalue.im
            ),
            Self::NoConvergence { iterations } => {
                write!(f, "the Riccati doubling did not converge in {iterations} iterations")
            }
        }
    }
}

/// A solved discrete Riccati equation.
#[derive(Clone, Debug, PartialEq)]
pub struct Dare {
    /// The stabilizing solution X (n × n, symmetric).
    pub x: DMatrix<f64>,
    /// G = (BᵀXB + R)⁻¹(BᵀXA + Sᵀ) (m × n): python-control's gain, u = −G x.
    pub g: DMatrix<f64>,
    /// Eigenvalues of A − B G (all inside the unit circle).
    pub eigenvalues: Vec<Complex<f64>>,
    /// Doubling steps made.
    pub iterations: usize,
}

fn shape(name: &'static str, m: &DMatrix<f64>, expected: (usize, usize)) -> Result<(), DareError> {
    if m.shape() != expected {
        return Err(DareError::Shape { name, expected, got: m.shape() });
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(DareError::NonFinite { name });
    }
    Ok(())
}

fn symmetric(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

fn is_symmetric(m: &DMatrix<f64>) -> bool {
    let scale = m.amax().max(1.0);
    (m - m.transpose()).amax() <= 1e-10 * scale
}

/// Full rank of a complex matrix by its smallest singular value (of min(rows, cols)).
fn full_rank(m: &DMatrix<Complex<f64>>, rank: usize) -> bool {
    let sv = m.clone().singular_values();
    let largest = sv.iter().copied().fold(0.0, f64::max);
    sv.len() >= rank && sv.iter().take(rank).all(|&s| s > 1e-9 * largest.max(f64::MIN_POSITIVE))
}

fn complexify(m: &DMatrix<f64>) -> DMatrix<Complex<f64>> {
    m.map(|v| Complex::new(v, 0.0))
}

/// The PBH test: for every eigenvalue λ of `a` with |λ| ≥ 1 − 1e-10, [a − λI, other] (side by
/// side when `columns`, else stacked) must have rank n. Returns the first λ that fails.
fn pbh(a: &DMatrix<f64>, other: &DMatrix<f64>, columns: bool) -> Option<Complex<f64>> {
    let n = a.nrows();
    let ac = complexify(a);
    let oc = complexify(other);
    for lambda in a.complex_eigenvalues().iter() {
        // |λ|² against (1 − 1e-10)²: `norm` needs std.
        if lambda.norm_sqr() < (1.0 - 1e-10) * (1.0 - 1e-10) {
            continue;
        }
        let shifted = &ac - DMatrix::<Complex<f64>>::identity(n, n) * *lambda;
        let m = if columns {
            let mut m = DMatrix::zeros(n, n + oc.ncols());
            m.view_mut((0, 0), (n, n)).copy_from(&shifted);
            m.view_mut((0, n), (n, oc.ncols())).copy_from(&oc);
            m
        } else {
            let mut m = DMatrix::zeros(n + oc.nrows(), n);
            m.view_mut((0, 0), (n, n)).copy_from(&shifted);
            m.view_mut((n, 0), (oc.nrows(), n)).copy_from(&oc);
            m
        };
        if !full_rank(&m, n) {
            return Some(*lambda);
        }
    }
    None
}

/// The problem with the cross term removed, after every check passed.
struct Prepared {
    a0: DMatrix<f64>,
    g0: DMatrix<f64>,
    h0: DMatrix<f64>,
    s: DMatrix<f64>,
}

/// Runs every check of [`dare`] without solving: `Ok` when the stabilizing solution exists.
///
/// # Errors
/// The first failed check, as [`dare`] reports it.
pub fn check(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>, s: Option<&DMatrix<f64>>) -> Result<(), DareError> {
    prepare(a, b, q, r, s).map(|_| ())
}

fn prepare(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>, s: Option<&DMatrix<f64>>) -> Result<Prepared, DareError> {
    let n = a.nrows();
    shape("A", a, (n, n))?;
    let m = b.ncols();
    shape("B", b, (n, m))?;
    shape("Q", q, (n, n))?;
    shape("R", r, (m, m))?;
    let s = match s {
        Some(s) => {
            shape("S", s, (n, m))?;
            s.clone()
        }
        None => DMatrix::zeros(n, m),
    };
    if n == 0 || m == 0 {
        return Err(DareError::Shape { name: "A", expected: (n.max(1), n.max(1)), got: a.shape() });
    }
    if !is_symmetric(r) {
        return Err(DareError::NotSymmetric { name: "R" });
    }
    let r_chol = symmetric(r).cholesky().ok_or(DareError::RNotPositiveDefinite)?;
    if !is_symmetric(q) {
        return Err(DareError::NotSymmetric { name: "Q" });
    }
    // Remove the cross term: A₀ = A − B R⁻¹ Sᵀ, H₀ = Q − S R⁻¹ Sᵀ.
    let r_inv_st = r_chol.solve(&s.transpose());
    let a0 = a - b * &r_inv_st;
    let h0 = symmetric(&(q - &s * &r_inv_st));
    let min_eigenvalue = h0.clone().symmetric_eigenvalues().iter().copied().fold(f64::INFINITY, f64::min);
    if min_eigenvalue < -1e-10 * q.amax().max(1.0) {
        return Err(DareError::QNotPositiveSemidefinite { min_eigenvalue });
    }
    if let Some(eigenvalue) = pbh(a, b, true) {
        return Err(DareError::NotStabilizable { eigenvalue });
    }
    if let Some(eigenvalue) = pbh(&a0, &h0, false) {
        return Err(DareError::NotDetectable { eigenvalue });
    }
    let g0 = symmetric(&(b * r_chol.solve(&b.transpose())));
    Ok(Prepared { a0, g0, h0, s })
}

/// Solves the discrete algebraic Riccati equation with cross term `s` (n × m, zero if `None`),
/// as `control.dare(A, B, Q, R, S)`.
///
/// # Errors
/// [`DareError`], naming the cause (see the module docs for the checks).
///
/// # Example
/// A double integrator sampled at 0.1 s:
/// ```
/// use nalgebra::DMatrix;
/// use sb_control::dense::dare;
/// let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
/// let sol = dare(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1), None).unwrap();
/// assert!(sol.eigenvalues.iter().all(|z| z.norm() < 1.0));
/// // X solves the equation: its residual is at rounding level.
/// let (x, g) = (&sol.x, &sol.g);
/// let residual = a.transpose() * x * &a - x - (a.transpose() * x * &b) * g + DMatrix::identity(2, 2);
/// assert!(residual.amax() < 1e-9);
/// ```
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<Dare, DareError> {
    let Prepared { a0, g0, h0, s } = prepare(a, b, q, r, s)?;
    let (x, iterations) = doubling(a0, g0, h0)?;
    // One Newton (Hewer) step on X: the closed loop of the current gain, Lyapunov by doubling.
    let x = newton_step(a, b, q, r, &s, &x).unwrap_or(x);
    let gain = gain(a, b, r, &s, &x).ok_or(DareError::NoConvergence { iterations })?;
    let eigenvalues = (a - b * &gain).complex_eigenvalues().iter().copied().collect::<Vec<_>>();
    if eigenvalues.iter().any(|z| !(z.norm_sqr() < 1.0)) {
        return Err(DareError::NoConvergence { iterations });
    }
    Ok(Dare { x, g: gain, eigenvalues, iterations })
}

/// G = (BᵀXB + R)⁻¹(BᵀXA + Sᵀ).
fn gain(a: &DMatrix<f64>, b: &DMatrix<f64>, r: &DMatrix<f64>, s: &DMatrix<f64>, x: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let btx = b.transpose() * x;
    let lhs = symmetric(&(&btx * b + r));
    lhs.cholesky().map(|c| c.solve(&(&btx * a + s.transpose())))
}

fn doubling(mut ak: DMatrix<f64>, mut gk: DMatrix<f64>, mut hk: DMatrix<f64>) -> Result<(DMatrix<f64>, usize), DareError> {
    let n = ak.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    for k in 1..=MAX_DOUBLINGS {
        let w = (&eye + &gk * &hk).lu();
        let (Some(w_a), Some(w_g)) = (w.solve(&ak), w.solve(&gk)) else {
            return Err(DareError::NoConvergence { iterations: k });
        };
        let h_next = symmetric(&(&hk + ak.transpose() * &hk * &w_a));
        let g_next = symmetric(&(&gk + &ak * &w_g * ak.transpose()));
        let a_next = &ak * &w_a;
        let change = (&h_next - &hk).amax();
        let scale = h_next.amax().max(f64::MIN_POSITIVE);
        if !change.is_finite() {
            return Err(DareError::NoConvergence { iterations: k });
        }
        ak = a_next;
        gk = g_next;
        hk = h_next;
        if change <= 1e-14 * scale {
            return Ok((hk, k));
        }
    }
    Err(DareError::NoConvergence { iterations: MAX_DOUBLINGS })
}

/// X⁺ solving X⁺ = A_cᵀ X⁺ A_c + Q + GᵀRG − S G − GᵀSᵀ with the gain G of X and A_c = A − B G
/// (the Lyapunov equation by doubling: A_c is stable). `None` if it does not converge.
fn newton_step(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>, s: &DMatrix<f64>, x: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let g = gain(a, b, r, s, x)?;
    let ac = a - b * &g;
    let mut w = symmetric(&(q + g.transpose() * r * &g - s * &g - g.transpose() * s.transpose()));
    let mut p = ac.clone();
    let mut sum = w.clone();
    for _ in 0..MAX_DOUBLINGS {
        w = p.transpose() * &sum * &p;
        let next = &sum + &w;
        let done = w.amax() <= 1e-16 * next.amax();
        sum = next;
        p = &p * &p;
        if done {
            return Some(symmetric(&sum));
        }
    }
    None
}

/// The cross term of [`dlqr`] has B's shape (named N, as python-control does).
fn n_shape(a: &DMatrix<f64>, b: &DMatrix<f64>, n: Option<&DMatrix<f64>>) -> Result<(), DareError> {
    n.map_or(Ok(()), |n| shape("N", n, (a.nrows(), b.ncols())))
}

/// Runs every check of [`dlqr`] without solving.
///
/// # Errors
/// As [`dlqr`].
pub fn check_dlqr(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>, n: Option<&DMatrix<f64>>) -> Result<(), DareError> {
    n_shape(a, b, n)?;
    check(a, b, q, r, n)
}

/// Discrete LQR with cross term `n`, as `control.dlqr(A, B, Q, R, N)`: (K, S, E) with u = −K x,
/// S the Riccati solution, E the closed-loop eigenvalues.
///
/// # Errors
/// As [`dare`].
pub fn dlqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
) -> Result<Triple, DareError> {
    n_shape(a, b, n)?;
    let d = dare(a, b, q, r, n)?;
    Ok((d.g, d.x, d.eigenvalues))
}

/// Runs every check of [`dlqe`] without solving.
///
/// # Errors
/// As [`dlqe`].
pub fn check_dlqe(a: &DMatrix<f64>, g: &DMatrix<f64>, c: &DMatrix<f64>, qn: &DMatrix<f64>, rn: &DMatrix<f64>) -> Result<(), DareError> {
    dual(a, g, c, qn, rn, false).map(|_| ())
}

/// The estimator's checks, and with `solve` the dual DARE solved.
fn dual(a: &DMatrix<f64>, g: &DMatrix<f64>, c: &DMatrix<f64>, qn: &DMatrix<f64>, rn: &DMatrix<f64>, solve: bool) -> Result<Option<Dare>, DareError> {
    let n = a.nrows();
    shape("A", a, (n, n))?;
    shape("G", g, (n, g.ncols()))?;
    shape("QN", qn, (g.ncols(), g.ncols()))?;
    shape("C", c, (c.nrows(), n))?;
    shape("RN", rn, (c.nrows(), c.nrows()))?;
    if !is_symmetric(qn) {
        return Err(DareError::NotSymmetric { name: "QN" });
    }
    if !is_symmetric(rn) {
        return Err(DareError::NotSymmetric { name: "RN" });
    }
    let q = symmetric(&(g * qn * g.transpose()));
    // The dual problem; its pair conditions read back as the estimator's.
    let map = |e: DareError| match e {
        DareError::NotStabilizable { eigenvalue } => DareError::NotObservable { eigenvalue },
        DareError::NotDetectable { eigenvalue } => DareError::NoiseMissesMode { eigenvalue },
        other => other,
    };
    if solve {
        dare(&a.transpose(), &c.transpose(), &q, rn, None).map(Some).map_err(map)
    } else {
        check(&a.transpose(), &c.transpose(), &q, rn, None).map(|()| None).map_err(map)
    }
}


/// Discrete Kalman estimator gain, as `control.dlqe(A, G, C, QN, RN)`: (L, P, E) with
/// L = A P Cᵀ (C P Cᵀ + RN)⁻¹ (the predictor gain), P the prediction-error covariance, E the
/// eigenvalues of A − L C.
///
/// # Errors
/// As [`dare`] on the dual problem (the messages name A, B = Cᵀ, Q = G QN Gᵀ, R = RN); also a
/// shape error for G, C, QN; [`DareError::NotObservable`] and [`DareError::NoiseMissesMode`]
/// for the estimator's pair conditions.
pub fn dlqe(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    c: &DMatrix<f64>,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
) -> Result<Triple, DareError> {
    let d = dual(a, g, c, qn, rn, true)?.ok_or(DareError::NoConvergence { iterations: 0 })?;
    // The dual's gain is (C P Cᵀ + RN)⁻¹ C P Aᵀ = Lᵀ, and Aᵀ − Cᵀ Lᵀ = (A − L C)ᵀ has the
    // estimator's eigenvalues.
    Ok((d.g.transpose(), d.x, d.eigenvalues))
}
