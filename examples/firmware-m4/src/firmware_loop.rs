//! The firmware loop: encoder edges in (interrupt), one command per 100 Hz tick out.
//!
//! Each tick: the two like-edge readings, the stiction detectors and the encoder watchdogs
//! (sb-estim), the Kalman filter's correction (sb-control `Observer`, issue 12), the controller
//! step, or the safe command u = 0 when the filter or a watchdog says so, and the filter's
//! prediction with the command sent.

use nalgebra::{SMatrix, Vector2};
use sb_control::{
    Command, Controller, ControllerSettings, GainSchedule, Measurement, Observer, ObserverFaults,
    ObserverSchedule, Reference,
};
use sb_estim::{
    ConfigError, Edge, EncoderConfig, EncoderReading, EncoderWatchdog, FusionConfig, ImuSample,
    Levels, LikeEdge, SensorFusion, StictionDetector, VelocityEstimator,
};
use sb_model::{Real, State};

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

/// One tick's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<T: Real> {
    /// The controller's command (the safe u = 0, with `faults.estimator` set, while the filter is
    /// not initialised or a watchdog has tripped, see [`FirmwareLoop::control_step`]).
    pub command: Command<T>,
    /// The filter's flags this tick (none set: every sensor was good).
    pub observer: ObserverFaults,
    /// An encoder watchdog has tripped (latched).
    pub watchdog: bool,
}

/// The robot's estimation and control loop (§III, §IV-C) for one scalar type.
///
/// Sharing with an interrupt: `on_edge` and `control_step` both take `&mut self`; on a robot
/// the loop lives in a `critical_section::Mutex<RefCell<_>>` and the tick takes the lock only
/// around the two encoder updates (see sb-estim's `encoder` module docs).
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
        })
    }

    /// The capture interrupt: one edge of one encoder. O(1), integer only. A rejected edge is
    /// dropped, counted, and flagged in the next tick's fusion faults.
    pub fn on_edge(&mut self, encoder: EncoderId, edge: Edge) {
        let estimator = match encoder {
            EncoderId::TreadShaft => &mut self.tread_shaft,
            EncoderId::TreadMotor => &mut self.tread_motor,
        };
        if estimator.push_edge(edge).is_err() {
            self.rejected_edges = self.rejected_edges.saturating_add(1);
        }
    }

    /// The 100 Hz tick at capture-clock time `now` \[ticks\]: encoder readings, the filter's
    /// correction, the controller step (§III-E) and the filter's prediction. Until the filter has
    /// had a good IMU sample (θ is unknown before), and after a watchdog trips, the command is the
    /// safe u = 0 and the controller state is untouched.
    pub fn control_step(&mut self, imu: ImuSample<T>, now: u64) -> Output<T> {
        let tread_shaft: EncoderReading<T> = self.tread_shaft.update(now);
        let tread_motor: EncoderReading<T> = self.tread_motor.update(now);
        let [tread_stiction, chassis_stiction] = &mut self.stiction;
        let y = Measurement::from_sensors(&self.fusion, &imu, &tread_shaft, &tread_motor, tread_stiction, chassis_stiction);
        let driven = |i: usize| (self.u_prev[i] - self.reference.u[i]).abs() >= self.driven_threshold[i];
        let (d0, d1) = (driven(0), driven(1));
        let watchdog = self.watchdogs[0].update(tread_shaft.edges, d0) | self.watchdogs[1].update(tread_motor.edges, d1);
        let estimate = self.observer.correct(&y, &self.reference);
        let command = if estimate.faults.safe_stop() || watchdog {
            Command::safe()
        } else {
            self.controller.step(&estimate.x, &self.reference)
        };
        self.observer.predict(&command.u);
        self.u_prev = command.u;
        Output { command, observer: estimate.faults, watchdog }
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
