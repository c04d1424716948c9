//! Discrete LQR with a cross term by Riccati iteration (§III-E).
//!
//! Cost Σ x̄ᵀ Q x̄ + 2 x̄ᵀ N ũ + ũᵀ R ũ for x̄ₖ₊₁ = F x̄ₖ + G ũₖ. The stabilizing solution P of
//!
//! P = Fᵀ P F − (Fᵀ P G + N)(R + Gᵀ P G)⁻¹(Gᵀ P F + Nᵀ) + Q            (DARE)
//!
//! gives K = (R + Gᵀ P G)⁻¹ (Gᵀ P F + Nᵀ) for **u = −K x** (python-control's and MATLAB's
//! convention, which [`Lqr::k`] holds). The paper writes ũ = K x̄, so its gain is −K
//! ([`Lqr::k_paper`]).
//!
//! Two solvers, which the tests check against each other and against python-control:
//!
//! - [`RiccatiMethod::Recursion`], the plain fixed-point recursion above from P₀ = Q. Simple and
//!   the reference, but linear: with closed-loop poles at |z| ≈ 0.999 (the integrators) it needs
//!   ~10⁴ iterations. P is re-symmetrized every step: without that, in f64 the recursion drifts out
//!   of symmetry and overflows.
//! - [`RiccatiMethod::Doubling`] (default), the structure-preserving doubling algorithm (Chu, Fan,
//!   Lin, Wang 2004): with Ā = F − G R⁻¹ Nᵀ, Q̄ = Q − N R⁻¹ Nᵀ (removing the cross term),
//!   A₀ = Ā, G₀ = G R⁻¹ Gᵀ, H₀ = Q̄ and W = I + Gₖ Hₖ,
//!   Aₖ₊₁ = Aₖ W⁻¹ Aₖ, Gₖ₊₁ = Gₖ + Aₖ W⁻¹ Gₖ Aₖᵀ, Hₖ₊₁ = Hₖ + Aₖᵀ Hₖ W⁻¹ Aₖ → P.
//!   Each step squares the closed-loop map, so convergence is quadratic: ~15 iterations.
//!
//! Both stop when ‖Pₖ₊₁ − Pₖ‖_F ≤ tol ‖Pₖ₊₁‖_F and return
//! [`DesignError::RiccatiDidNotConverge`] after `max_iterations` otherwise.

use crate::error::DesignError;
use nalgebra::{Complex, Const, DimMin, SMatrix};
use sb_model::Real;

/// Riccati solver choice (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RiccatiMethod {
    /// Structure-preserving doubling: quadratic convergence. Default.
    #[default]
    Doubling,
    /// Plain fixed-point recursion of the DARE: the reference.
    Recursion,
}

/// Riccati iteration settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiccatiSettings {
    /// Solver.
    pub method: RiccatiMethod,
    /// Relative change of P at which to stop (default 1e-12).
    pub tol: f64,
    /// Iteration bound (default 200 000; doubling needs ~15, the recursion ~2·10⁴ here).
    pub max_iterations: usize,
}

impl Default for RiccatiSettings {
    fn default() -> Self {
        Self { method: RiccatiMethod::Doubling, tol: 1e-12, max_iterations: 200_000 }
    }
}

/// An LQR solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr<T: Real, const N: usize, const M: usize> {
    /// K for u = −K x (python-control convention).
    pub k: SMatrix<T, M, N>,
    /// The stabilizing DARE solution P.
    pub p: SMatrix<T, N, N>,
    /// Iterations the solver ran.
    pub iterations: usize,
}

impl<T: Real, const N: usize, const M: usize> Lqr<T, N, M> {
    /// The paper's gain, for ũ = K x̄: the negative of [`Lqr::k`].
    #[must_use]
    pub fn k_paper(&self) -> SMatrix<T, M, N> {
        -self.k
    }
}

fn symmetrize<T: Real, const N: usize>(m: &SMatrix<T, N, N>) -> SMatrix<T, N, N> {
    (m + m.transpose()) * T::lit(0.5)
}

fn relative_change<T: Real, const N: usize>(new: &SMatrix<T, N, N>, old: &SMatrix<T, N, N>) -> T {
    let scale = new.norm();
    if scale > T::zero() { (new - old).norm() / scale } else { (new - old).norm() }
}

/// K = (R + Gᵀ P G)⁻¹ (Gᵀ P F + Nᵀ) for a given P.
fn gain<T: Real, const N: usize, const M: usize>(
    f: &SMatrix<T, N, N>,
    g: &SMatrix<T, N, M>,
    r: &SMatrix<T, M, M>,
    n: &SMatrix<T, N, M>,
    p: &SMatrix<T, N, N>,
) -> Option<SMatrix<T, M, N>> {
    spd_inverse(&(r + g.transpose() * p * g)).map(|s_inv| s_inv * (g.transpose() * p * f + n.transpose()))
}

/// Inverse of a symmetric positive-definite M×M matrix by a written-out Cholesky factorization,
/// `None` if it is not positive definite (or not finite). (Written out: the trait solver cannot
/// pick nalgebra's Cholesky for a second const dimension inside functions that carry a
/// `Const<N>: DimMin` bound.)
pub(crate) fn spd_inverse<T: Real, const M: usize>(m: &SMatrix<T, M, M>) -> Option<SMatrix<T, M, M>> {
    if M == 2 {
        // The closed form for the two inputs of the controller: the gains (and so every
        // trajectory and table made with them) stay bit for bit what they were before the
        // solver took other sizes.
        let (a, b, c, d) = (m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
        let det = a * d - b * c;
        if !(a > T::zero() && det > T::zero()) {
            return None;
        }
        let mut inv = SMatrix::<T, M, M>::zeros();
        inv[(0, 0)] = d / det;
        inv[(0, 1)] = -b / det;
        inv[(1, 0)] = -c / det;
        inv[(1, 1)] = a / det;
        return Some(inv);
    }
    // m = L Lᵀ, column by column.
    let mut l = SMatrix::<T, M, M>::zeros();
    for j in 0..M {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d > T::zero()) {
            return None;
        }
        let djj = d.sqrt();
        l[(j, j)] = djj;
        for i in j + 1..M {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / djj;
        }
    }
    // L⁻¹ by forward substitution, then m⁻¹ = L⁻ᵀ L⁻¹.
    let mut li = SMatrix::<T, M, M>::zeros();
    for c in 0..M {
        for i in c..M {
            let mut s = if i == c { T::one() } else { T::zero() };
            for k in c..i {
                s -= l[(i, k)] * li[(k, c)];
            }
            li[(i, c)] = s / l[(i, i)];
        }
    }
    let inv = li.transpose() * li;
    inv.iter().all(|v| v.finite()).then_some(inv)
}

/// Relative DARE residual ‖Fᵀ P F − (Fᵀ P G + N) K − P + Q‖_F / ‖P‖_F of a candidate P.
#[must_use]
pub fn dare_residual<T: Real, const N: usize, const M: usize>(
    f: &SMatrix<T, N, N>,
    g: &SMatrix<T, N, M>,
    q: &SMatrix<T, N, N>,
    r: &SMatrix<T, M, M>,
    n: &SMatrix<T, N, M>,
    p: &SMatrix<T, N, N>,
) -> T {
    let Some(k) = gain(f, g, r, n, p) else { return T::max_value().unwrap_or(T::one()) };
    let res = f.transpose() * p * f - (f.transpose() * p * g + n) * k - p + q;
    res.norm() / p.norm()
}

/// Solves the discrete LQR problem with cross term N (N states, M inputs).
///
/// # Errors
/// [`DesignError::RiccatiDidNotConverge`] after `settings.max_iterations`;
/// [`DesignError::Singular`] if R (or R + GᵀPG) is not positive definite or a value is not finite;
/// [`DesignError::InvalidSetting`] for a non-positive tolerance.
pub fn dlqr<T: Real, const N: usize, const M: usize>(
    f: &SMatrix<T, N, N>,
    g: &SMatrix<T, N, M>,
    q: &SMatrix<T, N, N>,
    r: &SMatrix<T, M, M>,
    n: &SMatrix<T, N, M>,
    settings: &RiccatiSettings,
) -> Result<Lqr<T, N, M>, DesignError> where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    if !(settings.tol.is_finite() && settings.tol > 0.0) {
        return Err(DesignError::InvalidSetting { what: "Riccati tolerance must be positive and finite" });
    }
    let finite = f.iter().chain(g.iter()).chain(q.iter()).chain(r.iter()).chain(n.iter()).all(|v| v.finite());
    if !finite {
        return Err(DesignError::Singular);
    }
    let tol = T::lit(settings.tol);
    let problem = Problem { f, g, q, r, n };
    let (p, iterations) = match settings.method {
        RiccatiMethod::Recursion => recursion(&problem, tol, settings.max_iterations)?,
        RiccatiMethod::Doubling => doubling(&problem, tol, settings.max_iterations)?,
    };
    let k = gain(f, g, r, n, &p).ok_or(DesignError::Singular)?;
    if !k.iter().all(|v| v.finite()) {
        return Err(DesignError::Singular);
    }
    Ok(Lqr { k, p, iterations })
}

/// The data of one DARE (see the module docs).
struct Problem<'a, T: Real, const N: usize, const M: usize> {
    f: &'a SMatrix<T, N, N>,
    g: &'a SMatrix<T, N, M>,
    q: &'a SMatrix<T, N, N>,
    r: &'a SMatrix<T, M, M>,
    n: &'a SMatrix<T, N, M>,
}

fn recursion<T: Real, const N: usize, const M: usize>(
    pr: &Problem<'_, T, N, M>,
    tol: T,
    max_iterations: usize,
) -> Result<(SMatrix<T, N, N>, usize), DesignError> {
    let Problem { f, g, q, r, n } = *pr;
    let mut p = *q;
    let mut change = T::zero();
    for it in 1..=max_iterations {
        let fpg_n = f.transpose() * p * g + n;
        let s_inv = spd_inverse(&(r + g.transpose() * p * g)).ok_or(DesignError::Singular)?;
        let next = symmetrize(&(f.transpose() * p * f - fpg_n * s_inv * fpg_n.transpose() + q));
        if !next.iter().all(|v| v.finite()) {
            return Err(DesignError::Singular);
        }
        change = relative_change(&next, &p);
        p = next;
        if change <= tol {
            return Ok((p, it));
        }
    }
    Err(DesignError::RiccatiDidNotConverge { iterations: max_iterations, last_change: change.to_f64() })
}

fn doubling<T: Real, const N: usize, const M: usize>(
    pr: &Problem<'_, T, N, M>,
    tol: T,
    max_iterations: usize,
) -> Result<(SMatrix<T, N, N>, usize), DesignError>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let Problem { f, g, q, r, n } = *pr;
    let r_inv = spd_inverse(r).ok_or(DesignError::Singular)?;
    let r_inv_nt = r_inv * n.transpose(); // R⁻¹ Nᵀ
    let mut a = f - g * r_inv_nt;
    let mut gk = symmetrize(&(g * r_inv * g.transpose()));
    let mut h = symmetrize(&(q - n * r_inv_nt));
    let id = SMatrix::<T, N, N>::identity();
    let mut change = T::zero();
    for it in 1..=max_iterations {
        let w = (id + gk * h).lu();
        let x = w.solve(&a).ok_or(DesignError::Singular)?; // W⁻¹ A
        let y = w.solve(&gk).ok_or(DesignError::Singular)?; // W⁻¹ G
        let h_next = symmetrize(&(h + a.transpose() * h * x));
        let g_next = symmetrize(&(gk + a * y * a.transpose()));
        a *= x;
        if !h_next.iter().all(|v| v.finite()) {
            return Err(DesignError::Singular);
        }
        change = relative_change(&h_next, &h);
        h = h_next;
        gk = g_next;
        if change <= tol {
            return Ok((h, it));
        }
    }
    Err(DesignError::RiccatiDidNotConverge { iterations: max_iterations, last_change: change.to_f64() })
}

/// Eigenvalues of a fixed-size square matrix (complex, in the order of nalgebra's real Schur
/// form), `None` if the Schur iteration fails. Implemented for N = 1..=16. (A trait with one impl
/// per size, because a generic `DefaultAllocator` bound confuses the trait solver in the generic
/// Riccati functions.)
pub trait Eigenvalues<T: Real, const N: usize> {
    /// The N eigenvalues.
    fn eigenvalues(&self) -> Option<[Complex<T>; N]>;
}

macro_rules! impl_eigenvalues {
    ($($n:literal)*) => {$(
        impl<T: Real> Eigenvalues<T, $n> for SMatrix<T, $n, $n> {
            fn eigenvalues(&self) -> Option<[Complex<T>; $n]> {
                let schur = nalgebra::linalg::Schur::try_new(*self, T::default_epsilon(), 10_000)?;
                let eig = schur.complex_eigenvalues();
                Some(core::array::from_fn(|i| eig[i]))
            }
        }
    )*};
}
impl_eigenvalues!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);

/// Spectral radius of a square matrix (largest |eigenvalue|), via nalgebra's real Schur form.
/// `None` if the Schur iteration fails.
#[must_use]
pub fn spectral_radius<T: Real, const N: usize>(m: &SMatrix<T, N, N>) -> Option<T>
where
    SMatrix<T, N, N>: Eigenvalues<T, N>,
{
    let eig = m.eigenvalues()?;
    Some(eig.iter().map(|z| (z.re * z.re + z.im * z.im).sqrt()).fold(T::zero(), T::max))
}
