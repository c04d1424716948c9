//! First-order discrete low-pass filter (§IV-C-1).
//!
//! Discretization: backward Euler of τ·ẏ = x − y with τ = 1/ω_c,
//!
//! ```text
//! (y_k − y_{k−1}) / h = ω_c (x_k − y_k)   ⇒   y_k = (1 − μ) y_{k−1} + μ x_k,   μ = h / (1/ω_c + h)
//! ```
//!
//! which is the paper's μ_ALP (§IV-C-1, the complementary-filter constants) with ω_c the cutoff.
//! Backward Euler keeps 0 < μ < 1 for every ω_c > 0, h > 0, so the filter is stable and has
//! no overshoot whatever the step; its DC gain is exactly one.

use crate::Real;
use crate::error::{ConfigError, positive};

/// First-order discrete low-pass filter `y_k = (1 − μ) y_{k−1} + μ x_k`, μ = h/(1/ω_c + h).
///
/// The first sample seeds the state (`y_0 = x_0`), so there is no start-up transient from zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowPass<T> {
    mu: T,
    y: T,
    seeded: bool,
}

impl<T: Real> LowPass<T> {
    /// A filter with cutoff `cutoff` [rad/s] sampled every `h` \[s\].
    ///
    /// # Errors
    /// [`ConfigError::NotPositive`] when `cutoff` or `h` is not finite and > 0.
    pub fn new(cutoff: T, h: T) -> Result<Self, ConfigError> {
        let cutoff = positive(cutoff, "cutoff")?;
        let h = positive(h, "h")?;
        Ok(Self::from_mu(h / (T::one() / cutoff + h)))
    }

    /// A filter from its discrete constant μ ∈ (0, 1] (no validation; μ outside (0, 2) diverges).
    #[must_use]
    pub fn from_mu(mu: T) -> Self {
        Self {
            mu,
            y: T::zero(),
            seeded: false,
        }
    }

    /// The discrete constant μ = h/(1/ω_c + h) [-].
    #[must_use]
    pub fn mu(&self) -> T {
        self.mu
    }

    /// Feeds one sample `x` and returns the new output `y_k` (same unit as `x`).
    pub fn update(&mut self, x: T) -> T {
        if self.seeded {
            self.y += self.mu * (x - self.y);
        } else {
            self.y = x;
            self.seeded = true;
        }
        self.y
    }

    /// The current output y_k.
    #[must_use]
    pub fn output(&self) -> T {
        self.y
    }

    /// Forgets the state; the next sample seeds it again.
    pub fn reset(&mut self) {
        self.y = T::zero();
        self.seeded = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mu_matches_paper_constant() {
        let f = LowPass::<f64>::new(0.5, 0.01).unwrap();
        assert!((f.mu() - 0.01 / 2.01).abs() < 1e-15);
    }

    #[test]
    fn step_response_is_backward_euler() {
        let mut f = LowPass::<f64>::new(60.0, 0.01).unwrap();
        f.update(0.0);
        let mu = 0.01 / (1.0 / 60.0 + 0.01);
        let mut y = 0.0;
        for _ in 0..20 {
            y = (1.0 - mu) * y + mu;
            assert!((f.update(1.0) - y).abs() < 1e-15);
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(LowPass::<f32>::new(0.0, 0.01).is_err());
        assert!(LowPass::<f32>::new(1.0, f32::NAN).is_err());
        assert!(LowPass::<f32>::new(-1.0, 0.01).is_err());
    }
}
