//! What a run records, and the summary statistics of Table II.

use sb_control::{Command, Reference};
use sb_model::{Mode, State};

use crate::integrator::IntegrationError;
use crate::plant::{Contacts, Y};
use crate::sensors::SensorReadings;

/// Why a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum EndReason {
    /// The whole duration was simulated.
    Completed,
    /// |θ − θ*| or |α − α*| passed its limit: tipped past recovery.
    Tipped {
        /// When \[s\].
        t: f64,
        /// θ − θ* then \[rad\].
        theta_error: f64,
        /// α − α* then \[rad\].
        alpha_error: f64,
    },
    /// The contact point left the tread run.
    LeftTread {
        /// When \[s\].
        t: f64,
        /// w then \[m\].
        w: f64,
    },
    /// The reference became infeasible (an unreachable equilibrium).
    Infeasible {
        /// When \[s\].
        t: f64,
        /// The reason.
        message: String,
    },
    /// α reached 0 or π: the model (eq 2's normal force m g / sin α) no longer holds.
    OutOfDomain {
        /// When \[s\].
        t: f64,
        /// α then \[rad\].
        alpha: f64,
    },
    /// Too many mode changes in one control period.
    Chattering {
        /// When \[s\].
        t: f64,
    },
    /// The log being written while the run went could not be written; the file keeps every
    /// chunk finished before.
    LogFailed {
        /// When \[s\].
        t: f64,
        /// The writer's error.
        message: String,
    },
    /// The integrator failed.
    IntegrationFailed {
        /// When \[s\].
        t: f64,
        /// The error.
        error: IntegrationError,
    },
}

impl EndReason {
    /// Whether the run completed.
    #[must_use]
    pub fn completed(&self) -> bool {
        matches!(self, Self::Completed)
    }
}

impl core::fmt::Display for EndReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Completed => write!(f, "completed"),
            Self::Tipped { t, theta_error, alpha_error } => write!(
                f,
                "tipped past recovery at t = {t:.3} s (theta error {theta_error:.3} rad, alpha error {alpha_error:.3} rad)"
            ),
            Self::LeftTread { t, w } => write!(f, "contact point left the tread at t = {t:.3} s (w = {w:.4} m)"),
            Self::Infeasible { t, message } => write!(f, "reference infeasible at t = {t:.3} s: {message}"),
            Self::OutOfDomain { t, alpha } => write!(
                f,
                "left the model's domain at t = {t:.3} s (alpha = {:.1} deg; the model needs 0 < alpha < 180 deg)",
                alpha.to_degrees()
            ),
            Self::Chattering { t } => write!(f, "mode chattering at t = {t:.3} s"),
            Self::IntegrationFailed { t, error } => write!(f, "integration failed at t = {t:.3} s: {error}"),
            Self::LogFailed { t, message } => write!(f, "the log could not be written at t = {t:.3} s: {message}"),
        }
    }
}

/// A contact-mode change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// A stuck contact broke away.
    Breakaway,
    /// A sliding contact stuck (inelastic impact).
    Stick,
    /// A sliding contact reversed without sticking.
    Reversal,
}

impl EventKind {
    /// The kind of a joint event that took the contacts from mode `old` to `new`: a stuck joint
    /// let go (breakaway), a sliding one caught (stick), or neither changed (reversal).
    #[must_use]
    pub fn between(old: sb_model::Mode, new: sb_model::Mode) -> Self {
        if old.tread_stiction() && !new.tread_stiction() || old.chassis_stiction() && !new.chassis_stiction() {
            Self::Breakaway
        } else if new != old {
            Self::Stick
        } else {
            Self::Reversal
        }
    }

    /// Lower-case name for logs.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Breakaway => "breakaway",
            Self::Stick => "stick",
            Self::Reversal => "reversal",
        }
    }
}

/// One mode change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventRecord {
    /// When \[s\].
    pub t: f64,
    /// What happened.
    pub kind: EventKind,
    /// The mode after it.
    pub mode: Mode,
}

/// Receives each control instant as the closed loop records it (a log written while the run
/// goes: [`crate::log::LogStream`]).
pub trait StepSink {
    /// Called after each instant is pushed: it is the last element of `trace`'s arrays;
    /// `events` are the mode events so far. An error ends the run
    /// ([`EndReason::LogFailed`]).
    ///
    /// # Errors
    /// The sink's own (e.g. a full disk), as text.
    fn instant(&mut self, trace: &Trace, events: &[EventRecord]) -> Result<(), String>;
}

/// Which control instants a [`Trace`] keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Retention {
    /// Every instant (the default): the arrays of `simulate`.
    #[default]
    All,
    /// Only the latest instant, for runs streamed to a log (`crate::log::LogStream`): memory
    /// stays bounded whatever the duration. The summaries ([`Trace::table_two`],
    /// [`Trace::peak_u`], [`Trace::instants`]) cover every instant either way.
    Latest,
}

/// Running sums over every recorded instant, for the summaries under either [`Retention`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Sums {
    instants: usize,
    tread_error_sq: f64,
    tread_rate_sq: f64,
    u1_sq: f64,
    peak_u: [f64; 2],
}

/// Time series at the control instants, plus events and energy bookkeeping.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Which instants the arrays keep.
    pub retention: Retention,
    sums: Sums,
    /// Control instants \[s\].
    pub t: Vec<f64>,
    /// True q = (w, φ, α, θ).
    pub q: Vec<[f64; 4]>,
    /// True q̇.
    pub qd: Vec<[f64; 4]>,
    /// Contact mode at the instant.
    pub mode: Vec<Mode>,
    /// The controller's estimate x̂.
    pub x_hat: Vec<[f64; 6]>,
    /// Reference x*.
    pub x_ref: Vec<[f64; 6]>,
    /// Feedforward u*.
    pub u_ref: Vec<[f64; 2]>,
    /// Command sent (saturated).
    pub u: Vec<[f64; 2]>,
    /// Feedback part ũ.
    pub u_feedback: Vec<[f64; 2]>,
    /// Friction compensation u_F.
    pub u_friction: Vec<[f64; 2]>,
    /// Controller went safe (non-finite input).
    pub fault: Vec<bool>,
    /// T + V \[J\].
    pub energy: Vec<f64>,
    /// Sensor readings (modelled sensors only).
    pub sensors: Vec<SensorReadings>,
    /// Stiction detected from encoder silence (tread, chassis) (modelled sensors only).
    pub stuck: Vec<[bool; 2]>,
    /// The observer's friction torques (d_T, d_C) \[N·m\] (NaN with the paper's chain; modelled
    /// sensors only).
    pub friction_hat: Vec<[f64; 2]>,
    /// An encoder watchdog had tripped (modelled sensors only).
    pub watchdog: Vec<bool>,
    /// The sprocket axis p_S \[m\] in the edge model's frame, for a plant not held to the edge
    /// (the floating base; empty for the edge model, whose p_S is q's:
    /// [`sb_model::kinematics::pose`]). What the pictures draw the robot from.
    pub sprocket: Vec<[f64; 2]>,
    /// Mode changes.
    pub events: Vec<EventRecord>,
    /// Time spent in NS, T, C, TC \[s\].
    pub mode_time: [f64; 4],
    /// T + V at the start \[J\].
    pub energy0: f64,
    /// T + V at the end \[J\].
    pub energy_end: f64,
    /// (motor input work, friction loss, back-EMF loss) over the run \[J\].
    pub work: [f64; 3],
    /// Kinetic energy lost in sticking impacts \[J\].
    pub impact_loss: f64,
}

impl Trace {
    /// An empty trace with room for n instants.
    #[must_use]
    pub fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            q: Vec::with_capacity(n),
            qd: Vec::with_capacity(n),
            mode: Vec::with_capacity(n),
            x_hat: Vec::with_capacity(n),
            x_ref: Vec::with_capacity(n),
            u_ref: Vec::with_capacity(n),
            u: Vec::with_capacity(n),
            u_feedback: Vec::with_capacity(n),
            u_friction: Vec::with_capacity(n),
            fault: Vec::with_capacity(n),
            energy: Vec::with_capacity(n),
            ..Self::default()
        }
    }

    /// An empty trace that keeps only the latest instant ([`Retention::Latest`]).
    #[must_use]
    pub fn latest_only() -> Self {
        Self { retention: Retention::Latest, ..Self::default() }
    }

    /// Instants recorded so far (all of them, whatever the retention).
    #[must_use]
    pub fn instants(&self) -> usize {
        self.sums.instants
    }

    /// Records one control instant. Under [`Retention::Latest`] the arrays are first emptied, so
    /// that they hold this instant only (with whatever the caller pushes to `stuck`,
    /// `friction_hat` and `watchdog` after it).
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        t: f64,
        y: &Y,
        c: &Contacts,
        x_hat: &State<f64>,
        r: &Reference<f64>,
        cmd: &Command<f64>,
        energy: f64,
        sensors: Option<&SensorReadings>,
    ) {
        if self.retention == Retention::Latest {
            self.clear_instants();
        }
        let sums = &mut self.sums;
        sums.instants += 1;
        sums.tread_error_sq += ((y[1] - y[2]) - (r.x[0] - r.x[1])).powi(2);
        sums.tread_rate_sq += (y[5] - y[6]).powi(2);
        sums.u1_sq += cmd.u[0].powi(2);
        sums.peak_u = [sums.peak_u[0].max(cmd.u[0].abs()), sums.peak_u[1].max(cmd.u[1].abs())];
        self.t.push(t);
        self.q.push([y[0], y[1], y[2], y[3]]);
        self.qd.push([y[4], y[5], y[6], y[7]]);
        self.mode.push(c.mode);
        self.x_hat.push((*x_hat).into());
        self.x_ref.push(r.x.into());
        self.u_ref.push(r.u.into());
        self.u.push(cmd.u.into());
        self.u_feedback.push(cmd.u_feedback.into());
        self.u_friction.push(cmd.u_friction.into());
        self.fault.push(cmd.faults.safe_stop());
        self.energy.push(energy);
        if let Some(s) = sensors {
            self.sensors.push(*s);
        }
    }

    fn clear_instants(&mut self) {
        self.t.clear();
        self.q.clear();
        self.qd.clear();
        self.mode.clear();
        self.x_hat.clear();
        self.x_ref.clear();
        self.u_ref.clear();
        self.u.clear();
        self.u_feedback.clear();
        self.u_friction.clear();
        self.fault.clear();
        self.energy.clear();
        self.sensors.clear();
        self.stuck.clear();
        self.friction_hat.clear();
        self.watchdog.clear();
        self.sprocket.clear();
    }

    /// Number of mode changes.
    #[must_use]
    pub fn switches(&self) -> usize {
        self.events.iter().filter(|e| e.kind != EventKind::Reversal).count()
    }

    /// Energy balance residual: ΔE − (W_in − W_fric − W_emf − W_impact) \[J\]; zero up to the
    /// integration error when modes and impacts are right.
    #[must_use]
    pub fn energy_residual(&self) -> f64 {
        (self.energy_end - self.energy0) - (self.work[0] - self.work[1] - self.work[2] - self.impact_loss)
    }

    /// The Table II statistics of this run.
    #[must_use]
    pub fn table_two(&self) -> TableTwo {
        let n = self.sums.instants.max(1) as f64;
        TableTwo {
            rms_tread_error: (self.sums.tread_error_sq / n).sqrt(),
            rms_tread_rate: (self.sums.tread_rate_sq / n).sqrt(),
            rms_u1: (self.sums.u1_sq / n).sqrt(),
        }
    }

    /// Largest |uᵢ| over the run.
    #[must_use]
    pub fn peak_u(&self) -> [f64; 2] {
        self.sums.peak_u
    }
}

/// The columns of Table II.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableTwo {
    /// RMS of (φ − α) − (φ* − α*) \[rad\].
    pub rms_tread_error: f64,
    /// RMS of φ̇ − α̇ [rad/s].
    pub rms_tread_rate: f64,
    /// RMS of u₁.
    pub rms_u1: f64,
}
