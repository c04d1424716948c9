//! MEMS gyro and two-axis accelerometer with white noise (§IV-C-3: "add white noise (the variance
//! of which is based on the manufacturer's specifications)").
//!
//! Noise: a datasheet gives a (one-sided) noise density N; a sample of a sensor whose output is
//! band-limited to B \[Hz\] has standard deviation **σ = N·√B**. The default B is the Nyquist
//! frequency of the 100 Hz loop, 50 Hz (the anti-alias filter of a sampled analog part), so
//! σ = N·√(f_s/2).
//!
//! Geometry (matching [`crate::InertialEstimator`]): the chassis angle θ is measured from
//! vertical; in the inertial XY frame (Y up) the body axes are x_b = (−cos θ, sin θ) and
//! y_b = (sin θ, cos θ). The accelerometer measures the specific force f = a − g = (a_X, a_Y + g)
//! projected on them, so at rest a_x = g sin θ and a_y = g cos θ.

// core has no inherent f64 math; with std linked (unit tests) the import is unused.
#[allow(unused_imports)]
use nalgebra::ComplexField;

use super::Rng;
use crate::{ImuSample, Real};

/// Noise and bias of the IMU model. Defaults are datasheet-like values of parts of the paper's
/// era (the paper does not name its parts; these are assumptions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuModelConfig {
    /// Gyro rate-noise density [(rad/s)/√Hz]. Default 6.98e-4 = 0.04 (°/s)/√Hz (ADXRS613-class).
    pub gyro_noise_density: f64,
    /// Constant gyro bias [rad/s]. Default 0.
    pub gyro_bias: f64,
    /// Accelerometer noise density [(m/s²)/√Hz]. Default 1.08e-3 = 110 µg/√Hz (ADXL203-class).
    pub accel_noise_density: f64,
    /// Noise bandwidth B of the sampled outputs \[Hz\]. Default 50 (Nyquist at 100 Hz).
    pub bandwidth_hz: f64,
    /// Gravitational acceleration [m/s²]. Default 9.81 (Table I).
    pub g: f64,
}

impl Default for ImuModelConfig {
    fn default() -> Self {
        Self {
            gyro_noise_density: 0.04_f64.to_radians(),
            gyro_bias: 0.0,
            accel_noise_density: 110e-6 * 9.806_65,
            bandwidth_hz: 50.0,
            g: 9.81,
        }
    }
}

impl ImuModelConfig {
    /// Per-sample gyro standard deviation σ = N·√B [rad/s].
    #[must_use]
    pub fn gyro_sigma(&self) -> f64 {
        self.gyro_noise_density * self.bandwidth_hz.sqrt()
    }

    /// Per-sample accelerometer standard deviation σ = N·√B, per axis [m/s²].
    #[must_use]
    pub fn accel_sigma(&self) -> f64 {
        self.accel_noise_density * self.bandwidth_hz.sqrt()
    }
}

/// A seeded, reproducible IMU model.
#[derive(Clone, Debug, PartialEq)]
pub struct ImuModel {
    config: ImuModelConfig,
    rng: Rng,
}

impl ImuModel {
    /// A model with noise from `seed`.
    #[must_use]
    pub fn new(config: ImuModelConfig, seed: u64) -> Self {
        Self {
            config,
            rng: Rng::seed(seed),
        }
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &ImuModelConfig {
        &self.config
    }

    /// One sample for chassis angle `theta` \[rad\], rate `thetad` [rad/s] and acceleration of the
    /// sensor point `accel` = (a_X, a_Y) in the inertial frame [m/s²].
    pub fn sample<T: Real>(&mut self, theta: f64, thetad: f64, accel: (f64, f64)) -> ImuSample<T> {
        self.sample_trig(theta.sin(), theta.cos(), thetad, accel)
    }

    /// [`ImuModel::sample`] from sin θ and cos θ already known (`s`, `co`).
    pub fn sample_trig<T: Real>(&mut self, s: f64, co: f64, thetad: f64, accel: (f64, f64)) -> ImuSample<T> {
        let c = self.config;
        let (fx, fy) = (accel.0, accel.1 + c.g);
        let gyro = thetad + c.gyro_bias + c.gyro_sigma() * self.rng.normal();
        let accel_x = -co * fx + s * fy + c.accel_sigma() * self.rng.normal();
        let accel_y = s * fx + co * fy + c.accel_sigma() * self.rng.normal();
        ImuSample {
            gyro: T::lit(gyro),
            accel_x: T::lit(accel_x),
            accel_y: T::lit(accel_y),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_rest_reads_gravity_in_body_axes() {
        let config = ImuModelConfig {
            gyro_noise_density: 0.0,
            accel_noise_density: 0.0,
            ..Default::default()
        };
        let mut m = ImuModel::new(config, 1);
        let theta = 0.7_f64;
        let s: ImuSample<f64> = m.sample(theta, 0.3, (0.0, 0.0));
        assert!((s.accel_x - 9.81 * theta.sin()).abs() < 1e-12);
        assert!((s.accel_y - 9.81 * theta.cos()).abs() < 1e-12);
        assert!((s.gyro - 0.3).abs() < 1e-15);
    }

    #[test]
    fn gyro_noise_has_stated_sigma() {
        let mut m = ImuModel::new(ImuModelConfig::default(), 42);
        let n = 100_000;
        let mut s2 = 0.0;
        for _ in 0..n {
            let s: ImuSample<f64> = m.sample(0.0, 0.0, (0.0, 0.0));
            s2 += s.gyro * s.gyro;
        }
        let sigma = (s2 / n as f64).sqrt();
        let expected = m.config().gyro_sigma();
        assert!(
            (sigma / expected - 1.0).abs() < 0.02,
            "{sigma} vs {expected}"
        );
    }

    #[test]
    fn same_seed_same_samples() {
        let mut a = ImuModel::new(ImuModelConfig::default(), 9);
        let mut b = ImuModel::new(ImuModelConfig::default(), 9);
        for _ in 0..10 {
            let (x, y): (ImuSample<f64>, ImuSample<f64>) = (
                a.sample(0.1, 0.0, (0.0, 0.0)),
                b.sample(0.1, 0.0, (0.0, 0.0)),
            );
            assert_eq!(x, y);
        }
    }
}
