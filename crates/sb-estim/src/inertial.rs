//! Inertial estimation of {θ, θ̇} from the MEMS gyro and two-axis accelerometer (§IV-C-1).
//!
//! - θ̇: the gyro rate through a first-order low-pass at 60 rad/s ([`crate::LowPass`]).
//! - θ: [`crate::ComplementaryFilter`] (ω_c = 0.5 rad/s) of the accelerometer angle
//!   `θ_a = atan2(a_x, a_y)` and the raw gyro rate. The raw rate, not the 60 rad/s-filtered one,
//!   goes into the integrator: the integration is itself a low-pass, and an extra pole would
//!   break the exact complementarity μ_GHP + μ_ALP = 1.
//!
//! Accelerometer axes (convention of this crate and of [`crate::sensor_model::ImuModel`]): at
//! rest the two axes read `a_x = g sin θ`, `a_y = g cos θ`, i.e. y_b lies along the chassis at
//! angle θ from vertical. Whether this sign of θ matches sb-model's Fig. 2 is an assumption to be
//! checked on the robot (flip the sign of `a_x` if not).
//!
//! A sample with a NaN/∞ value, a gyro rate beyond its full scale, an accelerometer axis beyond
//! its full scale, or an acceleration norm too small for atan2 to mean anything (free fall) is
//! rejected as a whole: it is flagged in [`InertialEstimate::faults`] and not fed into the filter
//! state, so the previous estimate holds and the controller can choose a safe command.

use crate::error::{ConfigError, non_negative, positive};
use crate::flags::flag_set;
use crate::{ComplementaryFilter, LowPass, Real};

/// Settings of [`InertialEstimator`]; `Default` is the paper's constants (§IV-C-1) plus
/// full-scale limits of typical parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertialConfig<T> {
    /// Control step h \[s\]. Paper: 0.01 (100 Hz loop).
    pub h: T,
    /// Gyro low-pass cutoff for θ̇ [rad/s]. Paper: 60.
    pub gyro_cutoff: T,
    /// Complementary-filter crossover ω_c [rad/s]. Paper: 0.5.
    pub crossover: T,
    /// Integral gyro-bias gain k_b [1/s²]; 0 is the paper's filter (see
    /// [`ComplementaryFilter::with_bias_gain`]).
    pub bias_gain: T,
    /// Gyro full scale [rad/s]; |rate| above it is rejected as saturated. Default 2.618
    /// (±150 °/s, an ADXRS613-class analog gyro; the paper does not name the part).
    pub gyro_range: T,
    /// Accelerometer full scale per axis [m/s²]; above it is rejected. Default 16.67 (±1.7 g,
    /// an ADXL203-class two-axis part).
    pub accel_range: T,
    /// Smallest acceleration norm [m/s²] for which atan2 is trusted. Default 2.0 (≈ 0.2 g).
    pub accel_min_norm: T,
}

impl<T: Real> Default for InertialConfig<T> {
    fn default() -> Self {
        Self {
            h: T::lit(0.01),
            gyro_cutoff: T::lit(60.0),
            crossover: T::lit(0.5),
            bias_gain: T::zero(),
            gyro_range: T::lit(150.0_f64.to_radians()),
            accel_range: T::lit(1.7 * 9.806_65),
            accel_min_norm: T::lit(2.0),
        }
    }
}

/// One IMU sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuSample<T> {
    /// Gyro rate about the chassis axis, a direct measurement of θ̇ [rad/s].
    pub gyro: T,
    /// Accelerometer x axis (`g sin θ` at rest) [m/s²].
    pub accel_x: T,
    /// Accelerometer y axis (`g cos θ` at rest) [m/s²].
    pub accel_y: T,
}

flag_set! {
    /// Why an IMU sample was rejected (empty for an accepted sample).
    ImuFaults {
        /// The gyro value is NaN or infinite.
        GYRO_NOT_FINITE = 0;
        /// |gyro| exceeds [`InertialConfig::gyro_range`] (saturated).
        GYRO_RANGE = 1;
        /// An accelerometer value is NaN or infinite.
        ACCEL_NOT_FINITE = 2;
        /// An accelerometer axis exceeds [`InertialConfig::accel_range`].
        ACCEL_RANGE = 3;
        /// The acceleration norm is below [`InertialConfig::accel_min_norm`].
        ACCEL_LOW_NORM = 4;
        /// No sample has been accepted yet: θ and θ̇ are meaningless zeros.
        NOT_INITIALISED = 5;
    }
}

/// Output of [`InertialEstimator::update`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertialEstimate<T> {
    /// Chassis angle θ from the complementary filter \[rad\].
    pub theta: T,
    /// Chassis rate θ̇, gyro through the 60 rad/s low-pass [rad/s].
    pub thetad: T,
    /// Empty when this step's sample was accepted; otherwise why it was rejected (the values
    /// above are then the previous step's).
    pub faults: ImuFaults,
}

/// {θ, θ̇} from gyro and accelerometer, §IV-C-1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertialEstimator<T> {
    config: InertialConfig<T>,
    gyro_lowpass: LowPass<T>,
    complementary: ComplementaryFilter<T>,
    initialised: bool,
}

impl<T: Real> InertialConfig<T> {
    /// Checks one sample against NaN and the configured ranges.
    #[must_use]
    pub fn check(&self, sample: &ImuSample<T>) -> ImuFaults {
        let c = self;
        let mut faults = ImuFaults::EMPTY;
        if !sample.gyro.finite() {
            faults |= ImuFaults::GYRO_NOT_FINITE;
        } else if sample.gyro.abs() > c.gyro_range {
            faults |= ImuFaults::GYRO_RANGE;
        }
        if !sample.accel_x.finite() || !sample.accel_y.finite() {
            faults |= ImuFaults::ACCEL_NOT_FINITE;
        } else if sample.accel_x.abs() > c.accel_range || sample.accel_y.abs() > c.accel_range {
            faults |= ImuFaults::ACCEL_RANGE;
        } else if sample.accel_x * sample.accel_x + sample.accel_y * sample.accel_y < c.accel_min_norm * c.accel_min_norm {
            // Squared norms: both axes are within the range here, so nothing overflows, and no
            // square root is needed (libm's f32 `hypot` works in f64: ~300 soft-float
            // instructions a step on the M4).
            faults |= ImuFaults::ACCEL_LOW_NORM;
        }
        faults
    }

}

impl<T: Real> InertialEstimator<T> {
    /// A new estimator.
    ///
    /// # Errors
    /// [`ConfigError`] when a rate, step or limit is not > 0, or the bias gain is negative.
    pub fn new(config: InertialConfig<T>) -> Result<Self, ConfigError> {
        positive(config.gyro_range, "gyro_range")?;
        positive(config.accel_range, "accel_range")?;
        non_negative(config.accel_min_norm, "accel_min_norm")?;
        Ok(Self {
            config,
            gyro_lowpass: LowPass::new(config.gyro_cutoff, config.h)?,
            complementary: ComplementaryFilter::with_bias_gain(
                config.crossover,
                config.h,
                config.bias_gain,
            )?,
            initialised: false,
        })
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &InertialConfig<T> {
        &self.config
    }

    /// The complementary filter inside (for its constants and bias estimate).
    #[must_use]
    pub fn complementary(&self) -> &ComplementaryFilter<T> {
        &self.complementary
    }

    /// Checks one sample against NaN and the configured ranges ([`InertialConfig::check`]).
    #[must_use]
    pub fn check(&self, sample: &ImuSample<T>) -> ImuFaults {
        self.config.check(sample)
    }

    /// One control step with one IMU sample; see the module doc for the rejection rule.
    ///
    /// # Example
    /// The chassis held at θ = 0.3 rad, a gyro with a 0.02 rad/s bias: the complementary filter
    /// takes the angle from the accelerometer (crossover 0.5 rad/s, so after ~10 s it has
    /// settled) and the rate from the gyro through the 60 rad/s low-pass.
    /// ```
    /// use sb_estim::{ImuSample, InertialConfig, InertialEstimator};
    /// let mut est = InertialEstimator::new(InertialConfig::<f64>::default()).unwrap();
    /// let (theta, g) = (0.3f64, 9.806_65);
    /// let sample = ImuSample { gyro: 0.02, accel_x: g * theta.sin(), accel_y: g * theta.cos() };
    /// let mut e = est.update(sample);
    /// for _ in 0..2000 {
    ///     e = est.update(sample); // 20 s at 100 Hz
    /// }
    /// assert!((e.theta - theta).abs() < 0.05, "{}", e.theta); // the bias leaks in as 0.02 / 0.5
    /// assert!((e.thetad - 0.02).abs() < 1e-6);
    /// // A saturated gyro is flagged, and the sample is not used.
    /// assert!(!est.check(&ImuSample { gyro: 10.0, ..sample }).is_empty());
    /// ```
    pub fn update(&mut self, sample: ImuSample<T>) -> InertialEstimate<T> {
        let mut faults = self.check(&sample);
        if faults.is_empty() {
            self.gyro_lowpass.update(sample.gyro);
            self.complementary
                .update(sample.gyro, sample.accel_x.atan2(sample.accel_y));
            self.initialised = true;
        }
        if !self.initialised {
            faults |= ImuFaults::NOT_INITIALISED;
        }
        InertialEstimate {
            theta: self.complementary.theta(),
            thetad: self.gyro_lowpass.output(),
            faults,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn est() -> InertialEstimator<f64> {
        InertialEstimator::new(InertialConfig::default()).unwrap()
    }

    #[test]
    fn nan_sample_holds_previous_estimate() {
        let mut e = est();
        let good = ImuSample {
            gyro: 0.1,
            accel_x: 9.81 * 0.3_f64.sin(),
            accel_y: 9.81 * 0.3_f64.cos(),
        };
        let a = e.update(good);
        assert!(a.faults.is_empty());
        let b = e.update(ImuSample {
            gyro: f64::NAN,
            ..good
        });
        assert!(b.faults.contains(ImuFaults::GYRO_NOT_FINITE));
        assert_eq!((a.theta, a.thetad), (b.theta, b.thetad));
        let c = e.update(ImuSample {
            accel_x: f64::INFINITY,
            ..good
        });
        assert!(c.faults.contains(ImuFaults::ACCEL_NOT_FINITE));
        let d = e.update(ImuSample {
            gyro: 100.0,
            ..good
        });
        assert!(d.faults.contains(ImuFaults::GYRO_RANGE));
        let z = e.update(ImuSample {
            gyro: 0.0,
            accel_x: 0.0,
            accel_y: 0.0,
        });
        assert!(z.faults.contains(ImuFaults::ACCEL_LOW_NORM));
        assert_eq!(a.theta, z.theta);
    }

    #[test]
    fn not_initialised_until_first_good_sample() {
        let mut e = est();
        let r = e.update(ImuSample {
            gyro: f64::NAN,
            accel_x: 0.0,
            accel_y: 9.81,
        });
        assert!(r.faults.contains(ImuFaults::NOT_INITIALISED));
        let r = e.update(ImuSample {
            gyro: 0.0,
            accel_x: 0.0,
            accel_y: 9.81,
        });
        assert!(r.faults.is_empty());
    }

    #[test]
    fn accel_angle_convention() {
        let mut e = est();
        let theta = 1.2_f64;
        let r = e.update(ImuSample {
            gyro: 0.0,
            accel_x: 9.81 * theta.sin(),
            accel_y: 9.81 * theta.cos(),
        });
        assert!((r.theta - theta).abs() < 1e-12);
    }
}
