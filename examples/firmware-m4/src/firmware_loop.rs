//! The firmware loop: encoder edges in (capture interrupts, through lock-free queues), one
//! command per 100 Hz tick out.
//!
//! Each tick: the edges captured up to the sampling instant taken from the two queues
//! (sb-estim `edge_queue`), the two like-edge readings, the stiction detectors and the encoder
//! watchdogs, the IMU timeout, the Kalman filter's correction (sb-control `Observer`, issue 12),
//! the controller step, or the safe command u = 0 when the filter, a watchdog, a timeout, a
//! dropped edge or an overrun says so, and the filter's prediction with the command sent.
//!
//! Latched faults (once set, every later command is the safe one until reset): an encoder
//! watchdog, the IMU timeout, a queue overflow (a dropped edge leaves the count wrong for
//! good), a deadline overrun. The filter's own `safe_stop` flags are not latched: they clear
//! when good measurements return.

use nalgebra::{SMatrix, Vector2};
use sb_control::{
    Command, Controller, ControllerSettings, GainSchedule, Measurement, Observer, ObserverFaults,
    ObserverSchedule, Reference,
};
use sb_control::telemetry::{Frame, FrameFlags};
use sb_estim::edge_queue::{Drained, EdgeConsumer};
use sb_estim::{
    ConfigError, EncoderConfig, EncoderReading, EncoderWatchdog, FusionConfig, ImuSample,
    Levels, LikeEdge, SensorFusion, StictionDetector, VelocityEstimator,
};
use sb_model::{Mode, Real, State};

/// Control periods without a new IMU sample after which the loop latches the IMU timeout and
/// sends the safe command (50 ms; the filter bridges the shorter gaps by prediction).
pub const IMU_TIMEOUT_STEPS: u32 = 5;

/// Which encoder an edge comes from (the capture unit's channel).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EncoderId {
    /// 5000-CPR tread-shaft encoder: φ − α, no gearbox (§IV-A).
    TreadShaft,
    /// 360-CPR tread-assembly motor encoder: γ_T (α − θ) (§IV-A).
    TreadMotor,
}

/// Everything the loop needs besides the code: designed on the host, stored in the image.
///
/// Plain arrays, so that a generated `const` of it can be written in f32 bit patterns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup<T: Real> {
    /// Paper-convention gain ũ = K x̄ (§III-D/E), rows u₁, u₂; columns φ, α, θ, φ̇, α̇, θ̇, ξ₁, ξ₂.
    pub k: [[T; 8]; 2],
    /// Reference state x* = (φ*, α*, θ*, φ̇*, α̇*, θ̇*) [rad, rad/s].
    pub x_star: [T; 6],
    /// Feedforward u* (eqs 15–16) [-].
    pub u_star: [T; 2],
    /// φ − α when the tread-shaft count is zero (encoder homing at power-up) \[rad\].
    pub phi_minus_alpha_offset: T,
    /// α − θ when the tread-motor count is zero (encoder homing at power-up) \[rad\].
    pub alpha_minus_theta_offset: T,
    /// Tread-shaft channel levels at power-up.
    pub tread_shaft_levels: Levels,
    /// Tread-motor channel levels at power-up.
    pub tread_motor_levels: Levels,
    /// The Kalman filter's tables at the design point (sb-control `observer_design`).
    pub observer: ObserverSchedule<T, 1>,
    /// |uᵢ − uᵢ*| above which a motor counts as driven for the encoder watchdogs (twice the
    /// stiction its contact can hold, sb-sim's `driven_thresholds`).
    pub driven_threshold: [T; 2],
}

impl<T: Real> Setup<T> {
    /// The same setup in another scalar type (f64 design → f32 firmware), rounding to nearest.
    #[must_use]
    pub fn cast<U: Real>(&self) -> Setup<U> {
        let c = |v: T| U::lit(v.to_f64());
        Setup {
            k: self.k.map(|row| row.map(c)),
            x_star: self.x_star.map(c),
            u_star: self.u_star.map(c),
            phi_minus_alpha_offset: c(self.phi_minus_alpha_offset),
            alpha_minus_theta_offset: c(self.alpha_minus_theta_offset),
            tread_shaft_levels: self.tread_shaft_levels,
            tread_motor_levels: self.tread_motor_levels,
            observer: self.observer.cast(),
            driven_threshold: self.driven_threshold.map(c),
        }
    }
}

/// The consumer ends of the two capture queues, one per encoder (each encoder's capture
/// interrupt holds the producer end of its own queue).
pub struct CaptureQueues<'q> {
    /// Tread-shaft edges.
    pub tread_shaft: EdgeConsumer<'q>,
    /// Tread-motor edges.
    pub tread_motor: EdgeConsumer<'q>,
}

/// One tick's result: the command and everything a telemetry frame reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<T: Real> {
    /// The command sent (the safe u = 0, with `faults.estimator` set, while the filter is not
    /// initialised, a latched fault is set, or the filter says so; see
    /// [`FirmwareLoop::control_step`]).
    pub command: Command<T>,
    /// The filter's flags this tick (none set: every sensor was good).
    pub observer: ObserverFaults,
    /// An encoder watchdog has tripped (latched).
    pub watchdog: bool,
    /// The IMU has given no new sample for more than [`IMU_TIMEOUT_STEPS`] periods (latched).
    pub imu_timeout: bool,
    /// This step had no new IMU sample.
    pub imu_stale: bool,
    /// A capture queue has dropped an edge (latched).
    pub edge_overflow: bool,
    /// A step overran its period (latched; set by [`FirmwareLoop::deadline_missed`]).
    pub deadline_overrun: bool,
    /// What this step took from the two queues (tread shaft, tread motor).
    pub drained: [Drained; 2],
    /// The two encoder positions (tread shaft, tread motor) \[counts\].
    pub counts: [i64; 2],
    /// The two encoder velocity estimates (tread shaft, tread motor) \[rad/s\].
    pub velocity: [T; 2],
    /// The IMU sample used (NaN when there was none).
    pub imu: ImuSample<T>,
    /// The filter's estimate x̂.
    pub x_hat: State<T>,
    /// The rate rows the filter used.
    pub mode: Mode,
    /// The stiction detectors (tread, chassis).
    pub stuck: [bool; 2],
}

impl<T: Real> Output<T> {
    /// Whether any latched fault is set.
    #[must_use]
    pub fn latched(&self) -> bool {
        self.watchdog || self.imu_timeout || self.edge_overflow || self.deadline_overrun
    }

    /// The telemetry frame of step `k` sampled at `now`, tracking `reference`.
    #[must_use]
    pub fn frame(&self, k: u32, now: u64, reference: &Reference<T>) -> Frame {
        let f = |v: T| v.to_f64() as f32;
        let c = &self.command;
        let rejected = self.drained.iter().any(|d| d.rejected > 0);
        let flags = FrameFlags::default()
            .with(FrameFlags::SAFE, c.faults.safe_stop())
            .with(FrameFlags::SATURATED_U1, c.faults.saturated[0])
            .with(FrameFlags::SATURATED_U2, c.faults.saturated[1])
            .with(FrameFlags::NOT_INITIALISED, self.observer.not_initialised)
            .with(FrameFlags::MISSING_MEASUREMENT, self.observer.missing_measurement)
            .with(FrameFlags::MEASUREMENT_LOST, self.observer.measurement_lost)
            .with(FrameFlags::NON_FINITE_REFERENCE, self.observer.non_finite_reference)
            .with(FrameFlags::DIVERGED, self.observer.diverged)
            .with(FrameFlags::ENCODER_WATCHDOG, self.watchdog)
            .with(FrameFlags::IMU_TIMEOUT, self.imu_timeout)
            .with(FrameFlags::DEADLINE_OVERRUN, self.deadline_overrun)
            .with(FrameFlags::EDGE_OVERFLOW, self.edge_overflow)
            .with(FrameFlags::EDGE_REJECTED, rejected)
            .with(FrameFlags::TREAD_STUCK, self.stuck[0])
            .with(FrameFlags::CHASSIS_STUCK, self.stuck[1])
            .with(FrameFlags::IMU_STALE, self.imu_stale);
        let sat16 = |v: u32| u16::try_from(v).unwrap_or(u16::MAX);
        Frame {
            k,
            now,
            flags,
            tread_edges: sat16(self.drained[0].edges),
            motor_edges: sat16(self.drained[1].edges),
            dropped_edges: sat16(self.drained[0].overflowed.saturating_add(self.drained[1].overflowed)),
            mode: self.mode,
            gyro: f(self.imu.gyro),
            accel: [f(self.imu.accel_x), f(self.imu.accel_y)],
            // The frame's counts wrap at 32 bits (ample: 2³¹ counts of the 5000-line shaft are
            // 6.7·10⁵ rad).
            tread_counts: self.counts[0] as i32,
            motor_counts: self.counts[1] as i32,
            tread_velocity: f(self.velocity[0]),
            motor_velocity: f(self.velocity[1]),
            x_hat: core::array::from_fn(|i| f(self.x_hat[i])),
            x_ref: core::array::from_fn(|i| f(reference.x[i])),
            u: [f(c.u[0]), f(c.u[1])],
            u_feedback: [f(c.u_feedback[0]), f(c.u_feedback[1])],
            u_friction: [f(c.u_friction[0]), f(c.u_friction[1])],
            u_ref: [f(reference.u[0]), f(reference.u[1])],
        }
    }
}

/// The robot's estimation and control loop (§III, §IV-C) for one scalar type.
///
/// Sharing with the capture interrupts: the loop belongs to the control task alone; the edges
/// reach it through the lock-free queues of [`CaptureQueues`], which the ISRs fill (sb-estim's
/// `edge_queue`), so no lock is taken.
#[derive(Clone, Debug)]
pub struct FirmwareLoop<T: Real> {
    tread_shaft: LikeEdge<T>,
    tread_motor: LikeEdge<T>,
    /// The encoders' signs, ratio and homing offsets, and the IMU checks (§IV-C-3).
    fusion: SensorFusion<T>,
    stiction: [StictionDetector; 2],
    watchdogs: [EncoderWatchdog; 2],
    observer: Observer<T, 1>,
    controller: Controller<T, 5>,
    reference: Reference<T>,
    /// The command sent last tick (what the watchdogs call driven).
    u_prev: Vector2<T>,
    driven_threshold: [T; 2],
    rejected_edges: u32,
    /// Consecutive periods without a new IMU sample.
    imu_stale_steps: u32,
    imu_timeout: bool,
    edge_overflow: bool,
    deadline_overrun: bool,
}

impl<T: Real> FirmwareLoop<T> {
    /// The loop from a setup, with the paper's estimator and controller settings otherwise
    /// (fusion and IMU defaults of sb-estim, `ControllerSettings::default()`).
    ///
    /// # Errors
    /// [`ConfigError`] from the fusion settings (never for the defaults).
    pub fn new(setup: &Setup<T>) -> Result<Self, ConfigError> {
        let fusion = SensorFusion::new(FusionConfig {
            phi_minus_alpha_offset: setup.phi_minus_alpha_offset,
            alpha_minus_theta_offset: setup.alpha_minus_theta_offset,
            ..FusionConfig::default()
        })?;
        let k = SMatrix::<T, 2, 8>::from_fn(|r, c| setup.k[r][c]);
        Ok(Self {
            tread_shaft: LikeEdge::new(EncoderConfig::tread_shaft(), setup.tread_shaft_levels),
            tread_motor: LikeEdge::new(EncoderConfig::motor_shaft(), setup.tread_motor_levels),
            fusion,
            stiction: [StictionDetector::default(); 2],
            watchdogs: [EncoderWatchdog::default(); 2],
            observer: Observer::new(setup.observer),
            // One design point (the balance scenario): the schedule holds the same K five times.
            controller: Controller::new(GainSchedule::constant(k), ControllerSettings::default()),
            reference: Reference {
                x: State::from_column_slice(&setup.x_star),
                u: Vector2::new(setup.u_star[0], setup.u_star[1]),
            },
            u_prev: Vector2::zeros(),
            driven_threshold: setup.driven_threshold,
            rejected_edges: 0,
            imu_stale_steps: 0,
            imu_timeout: false,
            edge_overflow: false,
            deadline_overrun: false,
        })
    }

    /// The 100 Hz tick sampled at capture-clock time `now` \[ticks\]: the edges captured up to
    /// `now` from the two queues (later ones stay queued), the encoder readings, the IMU sample
    /// (`None`: the IMU gave no new one this period), the filter's correction, the controller
    /// step (§III-E) and the filter's prediction.
    ///
    /// The command is the safe u = 0 (and the controller state is untouched) until the filter
    /// has had a good IMU sample (θ is unknown before), while the filter says its estimate must
    /// not be used, and for good after a latched fault: an encoder watchdog, the IMU timeout
    /// ([`IMU_TIMEOUT_STEPS`]), a dropped edge, a deadline overrun.
    pub fn control_step(&mut self, queues: &mut CaptureQueues<'_>, imu: Option<ImuSample<T>>, now: u64) -> Output<T> {
        let drained = [queues.tread_shaft.drain_until(&mut self.tread_shaft, now), queues.tread_motor.drain_until(&mut self.tread_motor, now)];
        for d in &drained {
            self.rejected_edges = self.rejected_edges.saturating_add(d.rejected);
            self.edge_overflow |= d.overflowed > 0;
        }
        let tread_shaft: EncoderReading<T> = self.tread_shaft.update(now);
        let tread_motor: EncoderReading<T> = self.tread_motor.update(now);
        let nan = T::lit(f64::NAN);
        let imu_stale = imu.is_none();
        self.imu_stale_steps = if imu_stale { self.imu_stale_steps.saturating_add(1) } else { 0 };
        self.imu_timeout |= self.imu_stale_steps > IMU_TIMEOUT_STEPS;
        // No sample: NaN rows, which the filter replaces by its prediction (and flags).
        let imu = imu.unwrap_or(ImuSample { gyro: nan, accel_x: nan, accel_y: nan });
        let [tread_stiction, chassis_stiction] = &mut self.stiction;
        let y = Measurement::from_sensors(&self.fusion, &imu, &tread_shaft, &tread_motor, tread_stiction, chassis_stiction);
        let driven = |i: usize| (self.u_prev[i] - self.reference.u[i]).abs() >= self.driven_threshold[i];
        let (d0, d1) = (driven(0), driven(1));
        let watchdog = self.watchdogs[0].update(tread_shaft.edges, d0) | self.watchdogs[1].update(tread_motor.edges, d1);
        let estimate = self.observer.correct(&y, &self.reference);
        let latched = watchdog || self.imu_timeout || self.edge_overflow || self.deadline_overrun;
        let command = if estimate.faults.safe_stop() || latched {
            Command::safe()
        } else {
            self.controller.step(&estimate.x, &self.reference)
        };
        self.observer.predict(&command.u);
        self.u_prev = command.u;
        Output {
            command,
            observer: estimate.faults,
            watchdog,
            imu_timeout: self.imu_timeout,
            imu_stale,
            edge_overflow: self.edge_overflow,
            deadline_overrun: self.deadline_overrun,
            drained,
            counts: [tread_shaft.counts, tread_motor.counts],
            velocity: [tread_shaft.velocity, tread_motor.velocity],
            imu,
            x_hat: estimate.x,
            mode: estimate.mode,
            stuck: [y.tread_stuck, y.chassis_stuck],
        }
    }

    /// The step that produced `output` finished after the next tick had started: latches the
    /// overrun and turns `output` into the safe command (its command is late, and the filter's
    /// prediction assumed it would be applied for a whole period).
    pub fn deadline_missed(&mut self, output: &mut Output<T>) {
        self.deadline_overrun = true;
        output.deadline_overrun = true;
        output.command = Command::safe();
        self.u_prev = output.command.u;
    }

    /// Edges rejected by the estimators since start-up.
    #[must_use]
    pub fn rejected_edges(&self) -> u32 {
        self.rejected_edges
    }

    /// The reference tracked (the balance equilibrium).
    #[must_use]
    pub fn reference(&self) -> &Reference<T> {
        &self.reference
    }
}
