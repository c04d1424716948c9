//! Bryson's rule for the LQR weights (§III-D): each weight is one over the square of the largest
//! acceptable excursion of its state or input.
//!
//! The paper's values for the horizontal equilibrium, over x̄ = (φ, α, θ, φ̇, α̇, θ̇, ξ₁, ξ₂) and
//! u = (u₁, u₂): excursions (k, k, k, π, l, l, 4/5, 7/5) with k = 1/8, l = 7/2, and (2/5, 1/4).
//! N_C = 0.

use crate::augment::AugA;
use nalgebra::{Matrix2, SVector, Vector2};
use sb_model::Real;

/// Largest acceptable excursions, from which Bryson's rule builds Q_C and R_C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bryson<T: Real> {
    /// Excursions of x̄ = (φ, α, θ \[rad\], φ̇, α̇, θ̇ [rad/s], ξ₁, ξ₂ [rad·s]).
    pub state: SVector<T, 8>,
    /// Excursions of u = (u₁, u₂) [normalised command].
    pub input: Vector2<T>,
}

impl<T: Real> Default for Bryson<T> {
    /// The paper's §III-D values.
    fn default() -> Self {
        let k = 1.0 / 8.0;
        let l = 7.0 / 2.0;
        let pi = core::f64::consts::PI;
        let s = [k, k, k, pi, l, l, 4.0 / 5.0, 7.0 / 5.0];
        Self { state: SVector::from_fn(|i, _| T::lit(s[i])), input: Vector2::new(T::lit(2.0 / 5.0), T::lit(1.0 / 4.0)) }
    }
}

impl<T: Real> Bryson<T> {
    /// Q_C = diag(1 / excursion²) over x̄.
    #[must_use]
    pub fn q(&self) -> AugA<T> {
        AugA::from_diagonal(&self.state.map(|e| T::one() / (e * e)))
    }

    /// R_C = diag(1 / excursion²) over u.
    #[must_use]
    pub fn r(&self) -> Matrix2<T> {
        Matrix2::from_diagonal(&self.input.map(|e| T::one() / (e * e)))
    }

    /// Whether every excursion is positive and finite.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        self.state.iter().chain(self.input.iter()).all(|e| e.finite() && *e > T::zero())
    }
}
