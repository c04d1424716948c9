//! Complementary filter for the chassis angle θ (§IV-C-1).
//!
//! The accelerometer angle θ_a is low-passed with μ_ALP, the integrated gyro rate is high-passed
//! with μ_GHP, and because μ_GHP + μ_ALP = 1 the two sum to one estimate (paper, §IV-C-1):
//!
//! ```text
//! μ_GHP = (1/ω_c) / (1/ω_c + h),   μ_ALP = h / (1/ω_c + h)
//! θ_k   = μ_GHP (θ_{k−1} + h·(g_k − b̂_{k−1})) + μ_ALP θ_a,k
//! ```
//!
//! This is the sum of the backward-Euler low-pass of θ_a and the backward-Euler high-pass of
//! Σ h·g, so, in transfer-function form, `θ = H_A(z) θ_a + H_G(z) g` with
//! `H_A(z) = μ_ALP / (1 − μ_GHP z⁻¹)` (unit DC gain, |H_A| ≈ 1/√2 at ω_c) and the gyro path
//! its complement.
//!
//! **Gyro bias.** With the paper's first-order filter a constant gyro bias b does not drift the
//! estimate (the high-pass stops the integral from growing) but it leaves a constant offset
//! b/ω_c (steady state of the recursion above with b̂ = 0). To remove it in steady state the
//! filter has an optional integral bias estimate `b̂_k = b̂_{k−1} + k_b·h·(θ_k − θ_a,k)`
//! ([`ComplementaryFilter::with_bias_gain`]); the error dynamics are then `s² + ω_c s + k_b`,
//! critically damped at k_b = ω_c²/4. The default k_b = 0 is the paper's filter.

use crate::Real;
use crate::error::{ConfigError, non_negative, positive};

/// The complementary filter of §IV-C-1 with state θ \[rad\] and optional gyro-bias estimate b̂.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplementaryFilter<T> {
    mu_ghp: T,
    mu_alp: T,
    h: T,
    bias_gain: T,
    theta: T,
    bias: T,
    seeded: bool,
}

impl<T: Real> ComplementaryFilter<T> {
    /// The paper's filter: crossover `crossover` = ω_c [rad/s] (paper: 0.5), step `h` \[s\]
    /// (paper: 0.01), no bias estimation.
    ///
    /// # Errors
    /// [`ConfigError::NotPositive`] when `crossover` or `h` is not finite and > 0.
    pub fn new(crossover: T, h: T) -> Result<Self, ConfigError> {
        Self::with_bias_gain(crossover, h, T::zero())
    }

    /// As [`Self::new`] plus the integral gyro-bias estimate with gain `bias_gain` = k_b [1/s²]
    /// (0 switches it off; ω_c²/4 is critically damped).
    ///
    /// # Errors
    /// [`ConfigError`] when `crossover` or `h` is not > 0, or `bias_gain` is negative/not finite.
    pub fn with_bias_gain(crossover: T, h: T, bias_gain: T) -> Result<Self, ConfigError> {
        let crossover = positive(crossover, "crossover")?;
        let h = positive(h, "h")?;
        let bias_gain = non_negative(bias_gain, "bias_gain")?;
        let tau = T::one() / crossover;
        Ok(Self {
            mu_ghp: tau / (tau + h),
            mu_alp: h / (tau + h),
            h,
            bias_gain,
            theta: T::zero(),
            bias: T::zero(),
            seeded: false,
        })
    }

    /// μ_GHP = (1/ω_c)/(1/ω_c + h) [-], the integrated-gyro high-pass constant.
    #[must_use]
    pub fn mu_ghp(&self) -> T {
        self.mu_ghp
    }

    /// μ_ALP = h/(1/ω_c + h) [-], the accelerometer low-pass constant; μ_GHP + μ_ALP = 1.
    #[must_use]
    pub fn mu_alp(&self) -> T {
        self.mu_alp
    }

    /// One step: gyro rate `gyro` [rad/s] and accelerometer angle `accel_angle` \[rad\];
    /// returns θ_k \[rad\].
    ///
    /// The first call seeds θ with the accelerometer angle (otherwise the estimate would take
    /// several 1/ω_c = 2 s to converge from zero). `accel_angle` is unwrapped to within ±π of the
    /// current estimate, so an atan2 result jumping across ±π does not kick the filter.
    pub fn update(&mut self, gyro: T, accel_angle: T) -> T {
        if !self.seeded {
            self.theta = accel_angle;
            self.seeded = true;
            return self.theta;
        }
        let accel_angle = self.theta + wrap_pi(accel_angle - self.theta);
        self.theta =
            self.mu_ghp * (self.theta + self.h * (gyro - self.bias)) + self.mu_alp * accel_angle;
        self.bias += self.bias_gain * self.h * (self.theta - accel_angle);
        self.theta
    }

    /// The current estimate θ_k \[rad\].
    #[must_use]
    pub fn theta(&self) -> T {
        self.theta
    }

    /// The current gyro-bias estimate b̂ [rad/s] (stays 0 when the bias gain is 0).
    #[must_use]
    pub fn bias(&self) -> T {
        self.bias
    }
}

/// `x` wrapped to [−π, π] \[rad\].
#[must_use]
pub fn wrap_pi<T: Real>(x: T) -> T {
    let two_pi = T::two_pi();
    x - two_pi * (x / two_pi).round()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_sum_to_one_and_match_paper() {
        let f = ComplementaryFilter::<f64>::new(0.5, 0.01).unwrap();
        assert!((f.mu_ghp() + f.mu_alp() - 1.0).abs() < 1e-15);
        assert!((f.mu_ghp() - 2.0 / 2.01).abs() < 1e-15);
    }

    #[test]
    fn accel_angle_across_pi_is_unwrapped() {
        let mut f = ComplementaryFilter::<f64>::new(0.5, 0.01).unwrap();
        f.update(0.0, 3.1);
        // atan2 jumps to the negative side; the estimate must stay near π, not swing to −π.
        let theta = f.update(0.0, -3.1);
        assert!(theta > 3.0, "theta = {theta}");
    }

    #[test]
    fn wrap_pi_range() {
        for &x in &[0.0, 3.0, 4.0, -4.0, 100.0, -100.0] {
            let w = wrap_pi::<f64>(x);
            assert!(w.abs() <= core::f64::consts::PI + 1e-12);
            assert!(
                ((x - w) / core::f64::consts::TAU - ((x - w) / core::f64::consts::TAU).round())
                    .abs()
                    < 1e-9
            );
        }
    }
}
