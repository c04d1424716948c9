//! A phase-locked-loop (angle tracking observer) velocity estimator, as motor-control firmware
//! uses: a type-2 loop on the count angle θ_m = counts·2π/(4·CPR), run once per control step
//! with the measured Δt:
//!
//! ```text
//! e = θ_m − θ̂,   ω_i ← ω_i + k_i·Δt·e,   ω̂ = k_p·e + ω_i,   θ̂ ← θ̂ + Δt·ω̂
//! k_p = 2·bw, k_i = bw²   (closed loop (k_p s + k_i)/(s² + k_p s + k_i): critically damped, ζ = 1)
//! ```
//!
//! The output is ω̂. The discrete loop needs bw·h well below 1 (default bw = 40 rad/s with
//! h = 0.01 s gives 0.4); an update interval with bw·Δt > 1 re-locks the loop on the measured
//! angle (velocity 0) rather than run it unstable.

use super::{
    Edge, EdgeError, EncoderConfig, EncoderReading, Levels, QuadratureDecoder, VelocityEstimator,
};
use crate::Real;
use crate::error::{ConfigError, positive};

/// PLL velocity estimator, see the module doc.
#[derive(Clone, Debug)]
pub struct Pll<T> {
    config: EncoderConfig,
    decoder: QuadratureDecoder,
    kp: T,
    ki: T,
    angle: T,
    integral: T,
    velocity: T,
    locked: bool,
}

impl<T: Real> Pll<T> {
    /// Default loop bandwidth [rad/s].
    pub const DEFAULT_BANDWIDTH: f64 = 40.0;

    /// A fresh estimator with loop bandwidth `bandwidth` [rad/s] (k_p = 2·bw, k_i = bw²).
    ///
    /// # Errors
    /// [`ConfigError::NotPositive`] when `bandwidth` is not finite and > 0.
    pub fn new(config: EncoderConfig, levels: Levels, bandwidth: T) -> Result<Self, ConfigError> {
        Ok(Self::build(
            config,
            levels,
            positive(bandwidth, "bandwidth")?,
        ))
    }

    /// As [`Self::new`] with [`Self::DEFAULT_BANDWIDTH`].
    #[must_use]
    pub fn with_default_bandwidth(config: EncoderConfig, levels: Levels) -> Self {
        Self::build(config, levels, T::lit(Self::DEFAULT_BANDWIDTH))
    }

    fn build(config: EncoderConfig, levels: Levels, bw: T) -> Self {
        Self {
            config,
            decoder: QuadratureDecoder::new(levels),
            kp: T::lit(2.0) * bw,
            ki: bw * bw,
            angle: T::zero(),
            integral: T::zero(),
            velocity: T::zero(),
            locked: false,
        }
    }
}

impl<T: Real> VelocityEstimator<T> for Pll<T> {
    fn push_edge(&mut self, edge: Edge) -> Result<(), EdgeError> {
        self.decoder.accept(edge).map(|_| ())
    }

    fn update(&mut self, now: u64) -> EncoderReading<T> {
        let step = self.decoder.begin_update(now);
        let measured: T = self.config.counts_to_rad(self.decoder.count());
        if !self.locked {
            self.angle = measured;
            self.locked = true;
        } else if let Some(elapsed) = step.elapsed {
            let dt: T = self.config.ticks_to_seconds(elapsed);
            if self.kp * dt > T::lit(2.0) {
                // bw·Δt > 1: the discrete loop would be unstable over such a gap (a stalled control
                // loop, a huge timestamp jump); re-lock on the measured angle instead.
                self.angle = measured;
                self.integral = T::zero();
                self.velocity = T::zero();
            } else {
                let error = measured - self.angle;
                self.integral += self.ki * dt * error;
                self.velocity = self.kp * error + self.integral;
                self.angle += dt * self.velocity;
            }
        }
        self.decoder.reading(&self.config, self.velocity, &step)
    }

    fn config(&self) -> &EncoderConfig {
        &self.config
    }
}
