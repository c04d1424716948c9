//! Sensor fusion: the reduced state x = (φ, α, θ, φ̇, α̇, θ̇) from the encoders and the inertial
//! estimate (§IV-C-3: "{φ, φ̇, α, α̇} can be computed by simple addition").
//!
//! Encoders (§IV-A) and what they measure (angles relative to the body they are mounted on):
//!
//! | encoder | CPR | shaft | measures |
//! |---|---|---|---|
//! | tread shaft | 5000 | tread sprocket vs tread assembly | φ − α |
//! | tread-assembly motor | 360 | motor vs chassis, through gearbox γ_T | γ_T (α − θ) |
//! | sprocket motor | 360 | motor vs chassis, through gearbox γ_S | γ_S (φ − θ) |
//!
//! With θ, θ̇ from [`crate::InertialEstimator`]:
//!
//! ```text
//! α = θ + (α − θ),   φ = α + (φ − α)            (φ from the tread shaft, the default)
//!                    φ = θ + (φ − θ)            (φ from the sprocket motor, PhiSource::SprocketMotor)
//! and the same sums for the rates.
//! ```
//!
//! Each relative angle is `sign·(encoder angle)/ratio + offset`; the tread shaft has ratio 1.
//!
//! **Assumption (not in the paper):** the paper gives no gearbox ratios. The defaults
//! γ_T = γ_S = 30 are placeholders for a small 30:1 DC gearmotor; set the measured ratios.
//! The default offsets (0) assume the encoders are zeroed with the relative angles at zero, and
//! the default signs (+1) that each encoder counts up when its relative angle increases.
//!
//! The tread-shaft encoder is the default source of φ − α, because it measures that relative
//! angle without the gearbox backlash (§IV-C-2).

use nalgebra::Vector6;

use crate::error::{ConfigError, positive};
use crate::flags::flag_set;
use crate::{EncoderReading, ImuFaults, ImuSample, InertialConfig, InertialEstimator, Real};

/// Which encoder gives φ.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PhiSource {
    /// φ = α + (φ − α) from the 5000-CPR tread-shaft encoder (default; no backlash).
    #[default]
    TreadShaft,
    /// φ = θ + (φ − θ) from the 360-CPR sprocket-motor encoder through γ_S.
    SprocketMotor,
}

/// Settings of [`SensorFusion`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FusionConfig<T> {
    /// Inertial estimator settings (§IV-C-1).
    pub inertial: InertialConfig<T>,
    /// Tread-assembly gearbox ratio γ_T, motor turns per turn of α − θ [-]. Default 30 (assumed).
    pub gamma_t: T,
    /// Sprocket gearbox ratio γ_S, motor turns per turn of φ − θ [-]. Default 30 (assumed).
    pub gamma_s: T,
    /// Sign (±1) of the tread-shaft encoder relative to φ − α.
    pub tread_shaft_sign: T,
    /// Sign (±1) of the tread-assembly motor encoder relative to α − θ.
    pub tread_motor_sign: T,
    /// Sign (±1) of the sprocket motor encoder relative to φ − θ.
    pub sprocket_motor_sign: T,
    /// φ − α when the tread-shaft encoder reads 0 \[rad\].
    pub phi_minus_alpha_offset: T,
    /// α − θ when the tread-assembly motor encoder reads 0 \[rad\].
    pub alpha_minus_theta_offset: T,
    /// φ − θ when the sprocket motor encoder reads 0 \[rad\].
    pub phi_minus_theta_offset: T,
    /// Source of φ.
    pub phi_source: PhiSource,
}

impl<T: Real> Default for FusionConfig<T> {
    fn default() -> Self {
        Self {
            inertial: InertialConfig::default(),
            gamma_t: T::lit(30.0),
            gamma_s: T::lit(30.0),
            tread_shaft_sign: T::one(),
            tread_motor_sign: T::one(),
            sprocket_motor_sign: T::one(),
            phi_minus_alpha_offset: T::zero(),
            alpha_minus_theta_offset: T::zero(),
            phi_minus_theta_offset: T::zero(),
            phi_source: PhiSource::TreadShaft,
        }
    }
}

flag_set! {
    /// What is wrong with a [`FusedState`] (empty: every input was good this step).
    FusionFaults {
        /// The IMU sample was rejected; θ, θ̇ hold the previous values (see [`FusedState::imu`]).
        IMU_REJECTED = 0;
        /// No IMU sample was ever accepted: θ, θ̇ are meaningless. Do not run the controller.
        IMU_NOT_INITIALISED = 1;
        /// The tread-shaft encoder reported faults this step.
        TREAD_SHAFT_ENCODER = 2;
        /// The tread-assembly motor encoder reported faults this step.
        TREAD_MOTOR_ENCODER = 3;
        /// The sprocket motor encoder reported faults this step.
        SPROCKET_MOTOR_ENCODER = 4;
        /// φ was to come from the sprocket motor but no reading was given; the tread shaft was used.
        PHI_SOURCE_MISSING = 5;
    }
}

/// One step's fused estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FusedState<T> {
    /// x = (φ, α, θ, φ̇, α̇, θ̇) [rad, rad, rad, rad/s, rad/s, rad/s], the order of sb-model's
    /// reduced state (§III).
    pub x: Vector6<T>,
    /// What is wrong, if anything.
    pub faults: FusionFaults,
    /// The inertial estimator's own flags.
    pub imu: ImuFaults,
}

impl<T> FusedState<T> {
    /// `true` when no fault is flagged.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        self.faults.is_empty()
    }
}

/// The estimator of §IV-C: inertial estimation plus encoder sums.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorFusion<T> {
    config: FusionConfig<T>,
    inertial: InertialEstimator<T>,
}

impl<T: Real> SensorFusion<T> {
    /// A new estimator.
    ///
    /// # Errors
    /// [`ConfigError`] from the inertial settings, or for a gear ratio that is not > 0.
    pub fn new(config: FusionConfig<T>) -> Result<Self, ConfigError> {
        positive(config.gamma_t, "gamma_t")?;
        positive(config.gamma_s, "gamma_s")?;
        Ok(Self {
            config,
            inertial: InertialEstimator::new(config.inertial)?,
        })
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &FusionConfig<T> {
        &self.config
    }

    /// The relative angles (φ − α, α − θ) \[rad\] the tread-shaft and tread-assembly motor
    /// encoders measure, with the configured signs, gear ratio and offsets.
    #[must_use]
    pub fn relative_angles(&self, tread_shaft: &EncoderReading<T>, tread_motor: &EncoderReading<T>) -> (T, T) {
        let c = &self.config;
        (
            c.tread_shaft_sign * tread_shaft.angle + c.phi_minus_alpha_offset,
            c.tread_motor_sign * tread_motor.angle / c.gamma_t + c.alpha_minus_theta_offset,
        )
    }

    /// One control step: this step's IMU sample and encoder readings (the sprocket motor is
    /// optional unless it is the φ source).
    ///
    /// # Example
    /// The robot at rest with the chassis upright (θ = π/2: the accelerometer reads g along x),
    /// the encoders still: after the inertial estimator's start-up the fused θ and α are π/2.
    /// ```
    /// use sb_estim::{EncoderFaults, EncoderReading, FusionConfig, FusionFaults, ImuSample, SensorFusion};
    /// let mut fusion = SensorFusion::<f32>::new(FusionConfig::default()).unwrap();
    /// let still = EncoderReading { counts: 0, angle: 0.0, velocity: 0.0, edges: 0, faults: EncoderFaults::EMPTY };
    /// let imu = ImuSample { gyro: 0.0, accel_x: 9.81, accel_y: 0.0 };
    /// let mut fused = fusion.update(imu, &still, &still, None);
    /// for _ in 0..200 {
    ///     fused = fusion.update(imu, &still, &still, None);
    /// }
    /// assert!(fused.faults.is_empty());
    /// let half_pi = core::f32::consts::FRAC_PI_2;
    /// assert!((fused.x[2] - half_pi).abs() < 1e-3 && (fused.x[1] - half_pi).abs() < 1e-3);
    /// ```
    pub fn update(
        &mut self,
        imu: ImuSample<T>,
        tread_shaft: &EncoderReading<T>,
        tread_motor: &EncoderReading<T>,
        sprocket_motor: Option<&EncoderReading<T>>,
    ) -> FusedState<T> {
        let c = &self.config;
        let inertial = self.inertial.update(imu);
        let mut faults = FusionFaults::EMPTY;
        if inertial.faults.contains(ImuFaults::NOT_INITIALISED) {
            faults |= FusionFaults::IMU_NOT_INITIALISED;
        }
        if !inertial
            .faults
            .difference(ImuFaults::NOT_INITIALISED)
            .is_empty()
        {
            faults |= FusionFaults::IMU_REJECTED;
        }
        if !tread_shaft.faults.is_empty() {
            faults |= FusionFaults::TREAD_SHAFT_ENCODER;
        }
        if !tread_motor.faults.is_empty() {
            faults |= FusionFaults::TREAD_MOTOR_ENCODER;
        }
        if sprocket_motor.is_some_and(|r| !r.faults.is_empty()) {
            faults |= FusionFaults::SPROCKET_MOTOR_ENCODER;
        }

        let (theta, thetad) = (inertial.theta, inertial.thetad);
        let (_, alpha_rel) = self.relative_angles(tread_shaft, tread_motor);
        let alphad_rel = c.tread_motor_sign * tread_motor.velocity / c.gamma_t;
        let alpha = theta + alpha_rel;
        let alphad = thetad + alphad_rel;
        let from_tread = || {
            (
                // Summed left to right (not alpha + (φ − α)): the paper chain's numbers, and the
                // firmware stream recorded from them, stay bit for bit what they were.
                alpha + c.tread_shaft_sign * tread_shaft.angle + c.phi_minus_alpha_offset,
                alphad + c.tread_shaft_sign * tread_shaft.velocity,
            )
        };
        let (phi, phid) = match (c.phi_source, sprocket_motor) {
            (PhiSource::TreadShaft, _) => from_tread(),
            (PhiSource::SprocketMotor, Some(r)) => (
                theta + c.sprocket_motor_sign * r.angle / c.gamma_s + c.phi_minus_theta_offset,
                thetad + c.sprocket_motor_sign * r.velocity / c.gamma_s,
            ),
            (PhiSource::SprocketMotor, None) => {
                faults |= FusionFaults::PHI_SOURCE_MISSING;
                from_tread()
            }
        };
        FusedState {
            x: Vector6::new(phi, alpha, theta, phid, alphad, thetad),
            faults,
            imu: inertial.faults,
        }
    }
}
