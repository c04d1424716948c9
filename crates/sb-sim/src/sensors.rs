//! The sensor chain of the simulated robot (§IV-C-3): true state → encoder edges and IMU samples
//! (sb-estim's sensor models) → the same estimators and fusion the firmware runs → x̂.
//!
//! Encoders (§IV-A): the tread-shaft encoder reads φ − α directly (5000 CPR); the tread-assembly
//! motor encoder reads γ_T (α − θ) on the motor shaft (360 CPR; γ_T is sb-estim's assumed 30,
//! the paper gives none). Both count from zero at power-up; the fusion offsets are set to the
//! true relative angles at t = 0 (the robot starts from a known pose). Edges are generated from
//! the true angles sampled every `edge_sample_dt` seconds with linear interpolation between
//! samples, and stamped on the 40 MHz capture clock.
//!
//! IMU: a gyro reading θ̇ and a two-axis accelerometer at the chassis centre of mass reading
//! the specific force (body acceleration minus gravity) in chassis axes, with white noise
//! (sb-estim `ImuModelConfig`, datasheet-like defaults), sampled at each control instant.

use sb_control::Measurement;
use sb_estim::sensor_model::{EdgeGenerator, EncoderImperfections, ImuModel, ImuModelConfig};
use sb_estim::{
    AnyVelocityEstimator, EncoderConfig, EncoderReading, EstimatorKind, FusedState, FusionConfig, ImuSample,
    SensorFusion, StictionDetector, VelocityEstimator,
};
use sb_model::{Coords, State};

use crate::edge_timing::{EdgeTiming, ShaftCurve, feed_exact};

/// Settings of the modelled sensors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorSettings {
    /// Encoder velocity estimator (default like-edge, the paper's).
    pub estimator: EstimatorKind,
    /// Duty-cycle and phase errors of both encoders (default ideal).
    pub imperfections: EncoderImperfections,
    /// IMU noise (default sb-estim's datasheet-like values).
    pub imu: ImuModelConfig,
    /// Seed of the IMU noise.
    pub seed: u64,
    /// Sampling interval of the true angles for edge generation \[s\] (default 0.5 ms), with
    /// [`EdgeTiming::Sampled`], and on the floating base.
    pub edge_sample_dt: f64,
    /// How the edges are timed: at the exact crossings of the integrated trajectory (default) or
    /// sampled every `edge_sample_dt` ([`crate::edge_timing`]; on the edge model's plant: the
    /// floating base always samples).
    pub edge_timing: EdgeTiming,
    /// Fusion settings (gear ratios, filter constants).
    pub fusion: FusionConfig<f64>,
    /// Which state estimate the controller gets.
    pub state_estimator: StateEstimator,
    /// Fault injection: the tread-shaft encoder gives no edge from this time on \[s\] (a cut
    /// cable). `None` (default): it works throughout.
    pub tread_encoder_fails_at: Option<f64>,
}

impl Default for SensorSettings {
    fn default() -> Self {
        Self {
            estimator: EstimatorKind::LikeEdge,
            imperfections: EncoderImperfections::IDEAL,
            imu: ImuModelConfig::default(),
            seed: 1,
            edge_sample_dt: 5e-4,
            edge_timing: EdgeTiming::Exact,
            fusion: FusionConfig::default(),
            state_estimator: StateEstimator::default(),
            tread_encoder_fails_at: None,
        }
    }
}

/// Which state estimate the controller gets from the modelled sensors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum StateEstimator {
    /// The gain-scheduled Kalman filter with friction states and stiction detection
    /// (sb-control `Observer`, issue 12). Default.
    #[default]
    Kalman,
    /// The paper's chain (§IV-C): complementary filter, gyro low-pass, encoder pulse timing,
    /// sums (sb-estim `SensorFusion`).
    Paper,
}

impl StateEstimator {
    /// Parses `kalman` or `paper`.
    ///
    /// # Errors
    /// A message listing the valid names.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "kalman" => Ok(Self::Kalman),
            "paper" => Ok(Self::Paper),
            _ => Err(format!("unknown state estimator '{s}': expected kalman or paper")),
        }
    }

    /// The name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Kalman => "kalman",
            Self::Paper => "paper",
        }
    }
}

/// What the sensors produced in one control step (for the log).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorReadings {
    /// The IMU sample.
    pub imu: ImuSample<f64>,
    /// Tread-shaft encoder reading (counts, rad, rad/s, edges this step).
    pub tread_shaft: EncoderReading<f64>,
    /// Tread-assembly motor encoder reading.
    pub tread_motor: EncoderReading<f64>,
}

/// Generators, estimators and fusion for one run.
#[derive(Clone, Debug)]
pub struct SensorChain {
    settings: SensorSettings,
    tread_gen: EdgeGenerator,
    motor_gen: EdgeGenerator,
    tread_est: AnyVelocityEstimator<f64>,
    motor_est: AnyVelocityEstimator<f64>,
    imu: ImuModel,
    fusion: SensorFusion<f64>,
    /// Relative angles (φ − α, α − θ) at power-up [rad].
    rel0: [f64; 2],
    /// Edges the estimators rejected (should stay 0 with the generators).
    edge_errors: u64,
    /// Stiction from tread-shaft encoder silence.
    tread_stiction: StictionDetector,
    /// Stiction from tread-assembly motor encoder silence.
    chassis_stiction: StictionDetector,
}

/// One control instant's output of the chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensed {
    /// The paper chain's x̂ (NaN entries until the IMU is initialised).
    pub x: State<f64>,
    /// The paper chain's fused state and flags.
    pub fused: FusedState<f64>,
    /// The observer's measurement (relative angles, raw gyro, accelerometer angle, stiction).
    pub measurement: Measurement<f64>,
    /// The raw readings.
    pub readings: SensorReadings,
}

/// The sensor settings were invalid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorError(pub sb_estim::ConfigError);

impl core::fmt::Display for SensorError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "invalid sensor settings: {:?}", self.0)
    }
}

impl std::error::Error for SensorError {}

impl SensorChain {
    /// Starts the chain at time `t0` and true configuration `q0`.
    ///
    /// # Errors
    /// [`SensorError`] if the encoder, IMU or fusion settings are invalid.
    pub fn new(settings: SensorSettings, t0: f64, q0: &Coords<f64>) -> Result<Self, SensorError> {
        let tread_cfg = EncoderConfig::tread_shaft();
        let motor_cfg = EncoderConfig::motor_shaft();
        let mut tread_gen =
            EdgeGenerator::new(tread_cfg.cpr(), tread_cfg.clock_hz(), settings.imperfections).map_err(SensorError)?;
        let mut motor_gen =
            EdgeGenerator::new(motor_cfg.cpr(), motor_cfg.clock_hz(), settings.imperfections).map_err(SensorError)?;
        // Encoders read zero at power-up: their shaft angles are measured from the start pose.
        let tread_levels = tread_gen.start(t0, 0.0);
        let motor_levels = motor_gen.start(t0, 0.0);
        let mut fusion_cfg = settings.fusion;
        fusion_cfg.phi_minus_alpha_offset = q0[1] - q0[2];
        fusion_cfg.alpha_minus_theta_offset = q0[2] - q0[3];
        let fusion = SensorFusion::new(fusion_cfg).map_err(SensorError)?;
        Ok(Self {
            settings: SensorSettings { fusion: fusion_cfg, ..settings },
            tread_gen,
            motor_gen,
            tread_est: AnyVelocityEstimator::new(settings.estimator, tread_cfg, tread_levels),
            motor_est: AnyVelocityEstimator::new(settings.estimator, motor_cfg, motor_levels),
            imu: ImuModel::new(settings.imu, settings.seed),
            fusion,
            rel0: [q0[1] - q0[2], q0[2] - q0[3]],
            edge_errors: 0,
            tread_stiction: StictionDetector::default(),
            chassis_stiction: StictionDetector::default(),
        })
    }

    /// The settings in use.
    #[must_use]
    pub fn settings(&self) -> &SensorSettings {
        &self.settings
    }

    /// Edges the estimators rejected so far.
    #[must_use]
    pub fn edge_errors(&self) -> u64 {
        self.edge_errors
    }

    /// Feeds the true configuration at time t to the edge generators (call at every sample of
    /// the true trajectory, in time order).
    pub fn sample(&mut self, t: f64, q: &Coords<f64>) {
        self.feed(t, q[1], q[2], q[3]);
    }

    /// [`SensorChain::sample`] from the three angles the encoders read (φ, α, θ) \[rad\].
    #[inline]
    fn feed(&mut self, t: f64, phi: f64, alpha: f64, theta: f64) {
        let tread_angle = (phi - alpha) - self.rel0[0];
        let motor_angle = self.settings.fusion.gamma_t * ((alpha - theta) - self.rel0[1]);
        let mut errors = 0;
        let est = &mut self.tread_est;
        let failed = self.settings.tread_encoder_fails_at.is_some_and(|tf| t >= tf);
        self.tread_gen.advance(t, tread_angle, |e| {
            if !failed {
                errors += u64::from(est.push_edge(e).is_err());
            }
        });
        let est = &mut self.motor_est;
        self.motor_gen.advance(t, motor_angle, |e| errors += u64::from(est.push_edge(e).is_err()));
        self.edge_errors += errors;
    }

    /// The control-instant measurement at time t: closes the encoder step, samples the IMU at the
    /// chassis (true θ̇, and the chassis's acceleration and sin/cos θ in `motion`), fuses (the
    /// paper's chain) and forms the observer's measurement.
    pub fn measure(&mut self, t: f64, q: &Coords<f64>, qd: &Coords<f64>, motion: ChassisMotion) -> Sensed {
        let readings = self.read(t, q, qd, motion);
        let SensorReadings { imu, tread_shaft, tread_motor } = readings;
        let fused = self.fusion.update(imu, &tread_shaft, &tread_motor, None);
        let x = if fused.faults.contains(sb_estim::FusionFaults::IMU_NOT_INITIALISED) {
            State::repeat(f64::NAN)
        } else {
            fused.x
        };
        let measurement = self.observer_measurement(&readings);
        Sensed { x, fused, measurement, readings }
    }

    /// [`SensorChain::measure`] without the paper's chain: the observer's measurement and the raw
    /// readings, for a loop whose estimate is the Kalman filter's (the fusion's state feeds only
    /// the paper chain's x̂; the measurement needs only its fixed offsets and ratios).
    pub fn measure_for_observer(&mut self, t: f64, q: &Coords<f64>, qd: &Coords<f64>, motion: ChassisMotion) -> (Measurement<f64>, SensorReadings) {
        let readings = self.read(t, q, qd, motion);
        (self.observer_measurement(&readings), readings)
    }

    /// Closes the encoder step at t and samples the IMU. (The sample at t repeats the step's last
    /// point, sampled or exact, so it adds no edge; it is there for a plant that fed nothing.)
    fn read(&mut self, t: f64, q: &Coords<f64>, qd: &Coords<f64>, motion: ChassisMotion) -> SensorReadings {
        self.sample(t, q);
        let now = (t * self.tread_est.config().clock_hz() as f64).ceil().max(0.0) as u64;
        let tread_shaft = self.tread_est.update(now);
        let tread_motor = self.motor_est.update(now);
        let imu: ImuSample<f64> = self.imu.sample_trig(motion.sin_theta, motion.cos_theta, qd[3], motion.accel);
        SensorReadings { imu, tread_shaft, tread_motor }
    }

    /// The observer's measurement from this instant's readings (advances the stiction detectors).
    fn observer_measurement(&mut self, r: &SensorReadings) -> Measurement<f64> {
        Measurement::from_sensors(
            &self.fusion,
            &r.imu,
            &r.tread_shaft,
            &r.tread_motor,
            &mut self.tread_stiction,
            &mut self.chassis_stiction,
        )
    }
}

impl SensorChain {
    /// [`QUIET_MARGIN`] in the motor encoder's angle (γ_T times the relative angle's).
    fn motor_margin(&self) -> f64 {
        QUIET_MARGIN * self.settings.fusion.gamma_t.abs().max(1.0)
    }
}

/// Margin added to the integrator's bounds of the shaft angles before the quiet test \[rad\]: it
/// covers the rounding between the bound and the sampled angles (both ~1e-14 rad).
pub(crate) const QUIET_MARGIN: f64 = 1e-9;

/// What the IMU model reads of the chassis at an instant, besides θ̇: the acceleration of its
/// centre of mass in the inertial frame (a_X, a_Y) [m/s²] and sin θ, cos θ, which rotate it (and
/// gravity) into the sensor's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChassisMotion {
    /// (a_X, a_Y) [m/s²].
    pub accel: (f64, f64),
    /// sin θ.
    pub sin_theta: f64,
    /// cos θ.
    pub cos_theta: f64,
}

impl ChassisMotion {
    /// At chassis angle `theta` \[rad\] (its sin and cos by the library, as
    /// [`sb_estim::sensor_model::ImuModel::sample`] takes them) with acceleration `accel`.
    #[must_use]
    pub fn at(theta: f64, accel: (f64, f64)) -> Self {
        Self { accel, sin_theta: theta.sin(), cos_theta: theta.cos() }
    }
}

impl crate::hybrid::Sampler for SensorChain {
    fn sample(&mut self, t: f64, q: &Coords<f64>) {
        SensorChain::sample(self, t, q);
    }

    /// The grid loop with only φ, α, θ interpolated (the same arithmetic as the whole state's,
    /// so the same angles) and the generators' quiet test inlined.
    fn sample_step(&mut self, dense: &crate::integrator::DenseOutput<{ crate::plant::DIM }>, k_first: f64, dt: f64, t_to: f64) {
        let mut k = k_first;
        loop {
            let t = k * dt;
            if t > t_to {
                break;
            }
            let q = dense.eval_rows::<1, 3>(t);
            self.feed(t, q[0], q[1], q[2]);
            k += 1.0;
        }
    }

    fn exact(&self) -> bool {
        self.settings.edge_timing == EdgeTiming::Exact
    }

    /// Both shafts' curves on the step, fed to their generators piece by monotone piece; an
    /// edge stamped at or after the tread-shaft encoder's failure time is dropped (sampled
    /// timing drops the edges of every sample at or after it: the same cut to one sample).
    fn sample_exact(&mut self, dense: &crate::integrator::DenseOutput<{ crate::plant::DIM }>, t_from: f64, t_to: f64) {
        let g = self.settings.fusion.gamma_t;
        let (Some(tread), Some(motor)) = (
            ShaftCurve::difference(dense, 1, 2, 1.0, self.rel0[0]),
            ShaftCurve::difference(dense, 2, 3, g, self.rel0[1]),
        ) else {
            return;
        };
        let (lo, hi) = (tread.theta(t_from), tread.theta(t_to));
        let clock = self.tread_est.config().clock_hz() as f64;
        let fails = self.settings.tread_encoder_fails_at.map_or(u64::MAX, |tf| (tf * clock).ceil().max(0.0) as u64);
        let mut errors = 0;
        let est = &mut self.tread_est;
        feed_exact(&mut self.tread_gen, &tread, lo, hi, QUIET_MARGIN, |e| {
            if e.tick < fails {
                errors += u64::from(est.push_edge(e).is_err());
            }
        });
        let margin = self.motor_margin();
        let est = &mut self.motor_est;
        feed_exact(&mut self.motor_gen, &motor, lo, hi, margin, |e| errors += u64::from(est.push_edge(e).is_err()));
        self.edge_errors += errors;
    }

    /// Quiet when neither shaft can reach an edge boundary in the step: then the samples in
    /// between produce nothing and the last one alone leaves the generators as all of them would.
    fn quiet(&self, range: &dyn Fn(&Coords<f64>) -> (f64, f64)) -> bool {
        let (a, b) = range(&Coords::new(0.0, 1.0, -1.0, 0.0));
        let tread = (a - self.rel0[0] - QUIET_MARGIN, b - self.rel0[0] + QUIET_MARGIN);
        let (a, b) = range(&Coords::new(0.0, 0.0, 1.0, -1.0));
        let g = self.settings.fusion.gamma_t;
        let (m0, m1) = (g * (a - self.rel0[1]), g * (b - self.rel0[1]));
        let margin = self.motor_margin();
        self.tread_gen.quiet_over(tread.0, tread.1) && self.motor_gen.quiet_over(m0.min(m1) - margin, m0.max(m1) + margin)
    }
}
