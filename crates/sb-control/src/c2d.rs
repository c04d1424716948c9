//! Discretization with discretized weights (§III-E), by Van Loan's block exponential.
//!
//! With a zero-order hold over h: F = Φ(h) = e^{𝒜h}, G = Θ(h) = ∫₀ʰ e^{𝒜η} ℬ dη, and
//! Q_D = ∫₀ʰ Φᵀ Q_C Φ dτ, N_D = ∫₀ʰ Φᵀ Q_C Θ dτ, R_D = ∫₀ʰ Θᵀ Q_C Θ dτ + h R_C (the paper prints
//! R_D = ∫ (Θᵀ Q_C Θ + R_C) dτ, the same thing). N_C = 0 as in the paper (which prints it 7×2;
//! it is 8×2).
//!
//! Method (C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE TAC
//! 23(3), 1978): let Ã = [[𝒜, ℬ], [0, 0]] (10×10), so that e^{Ãτ} = [[Φ(τ), Θ(τ)], [0, I]], and
//! Q̃ = diag(Q_C, 0). Then
//!
//! exp([[−Ãᵀ, Q̃], [0, Ã]] h) = [[·, E₁₂], [0, e^{Ãh}]],  ∫₀ʰ e^{Ãᵀτ} Q̃ e^{Ãτ} dτ = e^{Ãh}ᵀ E₁₂,
//!
//! whose blocks are Q_D, N_D and ∫Θᵀ Q_C Θ. One 20×20 exponential gives everything.

use crate::augment::{AugA, AugB};
use crate::expm::expm;
use nalgebra::{Matrix2, SMatrix};
use sb_model::Real;

/// The discrete-time system x̄ₖ₊₁ = F x̄ₖ + G ũₖ and its discretized cost weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrete<T: Real> {
    /// F = Φ(h) (8×8).
    pub f: AugA<T>,
    /// G = Θ(h) (8×2).
    pub g: AugB<T>,
    /// Q_D (8×8).
    pub q: AugA<T>,
    /// R_D (2×2).
    pub r: Matrix2<T>,
    /// N_D (8×2).
    pub n: AugB<T>,
}

/// Discretizes (𝒜, ℬ) with weights (Q_C, R_C) over step h \[s\]. `None` if h is not positive
/// and finite, or an input is not finite.
#[must_use]
pub fn c2d<T: Real>(a: &AugA<T>, b: &AugB<T>, qc: &AugA<T>, rc: &Matrix2<T>, h: T) -> Option<Discrete<T>> {
    if !(h.finite() && h > T::zero()) {
        return None;
    }
    let mut at = SMatrix::<T, 10, 10>::zeros();
    at.fixed_view_mut::<8, 8>(0, 0).copy_from(a);
    at.fixed_view_mut::<8, 2>(0, 8).copy_from(b);
    let mut big = SMatrix::<T, 20, 20>::zeros();
    big.fixed_view_mut::<10, 10>(0, 0).copy_from(&(-at.transpose()));
    big.fixed_view_mut::<8, 8>(0, 10).copy_from(qc);
    big.fixed_view_mut::<10, 10>(10, 10).copy_from(&at);
    let e = expm(&(big * h))?;
    let e22: SMatrix<T, 10, 10> = e.fixed_view::<10, 10>(10, 10).into_owned();
    let e12: SMatrix<T, 10, 10> = e.fixed_view::<10, 10>(0, 10).into_owned();
    let w = e22.transpose() * e12;
    let sym = |m: AugA<T>| (m + m.transpose()) * T::lit(0.5);
    let r_int: Matrix2<T> = w.fixed_view::<2, 2>(8, 8).into_owned();
    Some(Discrete {
        f: e22.fixed_view::<8, 8>(0, 0).into_owned(),
        g: e22.fixed_view::<8, 2>(0, 8).into_owned(),
        q: sym(w.fixed_view::<8, 8>(0, 0).into_owned()),
        r: (r_int + r_int.transpose()) * T::lit(0.5) + rc * h,
        n: w.fixed_view::<8, 2>(0, 8).into_owned(),
    })
}
