//! The closed loop (§III-G, Fig. 5): every h = 10 ms the sensors are read, the estimate goes to
//! the controller, and its command is held (zero-order hold) on the hybrid plant until the next
//! control instant. The same estimator and controller code runs here as in the firmware.

use sb_control::{Command, Controller, Estimator, Law, Observer, Reference};
use sb_estim::EncoderWatchdog;
use sb_model::reduced::reduced_state;
use sb_model::{Coords, Input, State};

use crate::hybrid::{AdvanceError, Flown, Hybrid};
use crate::integrator::{Stats, Tolerances};
use crate::plant::{Contacts, Plant, join};
use crate::sensors::{SensorChain, SensorError, SensorSettings, StateEstimator};
use crate::trace::{EndReason, Retention, StepSink, Trace};

/// How the controller sees the plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sensing {
    /// x̂ = x exactly.
    Ideal,
    /// Encoder edges and IMU samples through sb-estim (see [`crate::sensors`]).
    Models(SensorSettings),
}

impl Sensing {
    /// Ideal sensors, or the modelled ones with their default settings and the noise's `seed`.
    #[must_use]
    pub fn ideal_or_seeded(ideal: bool, seed: u64) -> Self {
        if ideal { Self::Ideal } else { Self::Models(SensorSettings { seed, ..SensorSettings::default() }) }
    }
}

/// When a run is stopped as a fall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FallLimits {
    /// Largest |θ − θ*| before the robot counts as tipped past recovery \[rad\] (default 1.0).
    pub max_theta_error: f64,
    /// Largest |α − α*| before the robot counts as tipped past recovery \[rad\] (default 0.8).
    pub max_alpha_error: f64,
    /// How far beyond the tread run [0, tread length] the contact point may go before it has left
    /// the tread \[m\] (default 0.02, the sprocket's wrap).
    pub tread_margin: f64,
}

impl Default for FallLimits {
    fn default() -> Self {
        Self { max_theta_error: 1.0, max_alpha_error: 0.8, tread_margin: 0.02 }
    }
}

/// Settings of one closed-loop run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopSettings {
    /// Simulated time \[s\].
    pub duration: f64,
    /// Control period \[s\] (default 0.01).
    pub h: f64,
    /// Integrator tolerances (default [`simulation_tolerances`]: rtol 1e-8, atol 1e-11).
    pub tolerances: Tolerances,
    /// Ideal or modelled sensors.
    pub sensing: Sensing,
    /// Fall detection.
    pub limits: FallLimits,
    /// Most mode changes in one control period before the run is stopped as chattering.
    pub max_events_per_step: usize,
    /// |uᵢ − uᵢ*| \[-\] above which the sprocket (i = 0) and tread-assembly (i = 1) motors count
    /// as driven for the encoder watchdogs: a command that far from the feed-forward moves a
    /// contact whose stiction cannot hold it. Default [`driven_thresholds`] of Table I at
    /// α = π/2.
    pub driven_threshold: [f64; 2],
    /// Periods of encoder silence while driven after which a watchdog trips (default
    /// sb-estim's `DEFAULT_SILENT_STEPS`, 0.2 s).
    pub watchdog_steps: u32,
    /// Which instants the run's trace keeps (default all; [`Retention::Latest`] with a
    /// [`StepSink`] that writes them out keeps memory bounded).
    pub retention: Retention,
    /// The picture of the run for its log (`/scene`, `/tf`), copied into [`Run::scene`]
    /// (default none).
    pub scene: Option<crate::scene::Scene>,
}

impl Default for LoopSettings {
    fn default() -> Self {
        Self {
            duration: 10.0,
            h: sb_control::design::SAMPLE_TIME,
            tolerances: simulation_tolerances(),
            sensing: Sensing::Ideal,
            limits: FallLimits::default(),
            max_events_per_step: 200,
            driven_threshold: driven_thresholds(&sb_model::Params::switchblade(), core::f64::consts::FRAC_PI_2),
            watchdog_steps: sb_estim::DEFAULT_SILENT_STEPS,
            retention: Retention::All,
            scene: None,
        }
    }
}

/// The closed loop's integrator tolerances: rtol 1e-8, atol 1e-11 (the integrator's own default
/// is 1e-9, 1e-12). Chosen from the work–precision diagram (`examples/work_precision.rs`, in the
/// README): with the step capped by the 10 ms control period, the balance run at these settings
/// stays within 2.6e-10 rad of a reference at rtol 1e-12 over 10 s with the same mode switches,
/// its energy balance closes to 6e-10 J (the climb's to 1.4e-9 J, against the 1e-8 J the tests
/// require; at 1e-7 the climb's is 1.9e-8 J), at 61 % of the right-hand-side evaluations of
/// rtol 1e-9.
#[must_use]
pub fn simulation_tolerances() -> Tolerances {
    Tolerances { rtol: 1e-8, atol: 1e-11, ..Tolerances::default() }
}

/// The watchdogs' driven thresholds at tread angle α: twice the stiction bound of each contact in
/// command units, 2 μ_s m g r / (σ_S sin α) for the treads (eq 2's normal force) and 2 c_s / σ_T
/// for the chassis joint. Below them a silent encoder may be a contact that stiction holds.
#[must_use]
pub fn driven_thresholds(p: &sb_model::Params<f64>, alpha: f64) -> [f64; 2] {
    [
        2.0 * sb_model::friction::tread_friction_bound(p, alpha, p.mu_s()) / p.sigma_s(),
        2.0 * p.c_s() / p.sigma_t(),
    ]
}

/// Why a run could not start.
#[derive(Debug)]
pub enum LoopError {
    /// Invalid sensor settings.
    Sensor(SensorError),
    /// Invalid integrator tolerances.
    Tolerance(crate::integrator::ToleranceError),
    /// A setting is out of range.
    Setting(&'static str),
}

impl core::fmt::Display for LoopError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Sensor(e) => write!(f, "{e}"),
            Self::Tolerance(e) => write!(f, "invalid integrator tolerances: {e}"),
            Self::Setting(s) => write!(f, "invalid setting: {s}"),
        }
    }
}

impl std::error::Error for LoopError {}

/// A finished run: the trace, why it ended, the integrator's counters.
#[derive(Clone, Debug)]
pub struct Run {
    /// Everything recorded.
    pub trace: Trace,
    /// Why the run ended.
    pub end: EndReason,
    /// Integrator counters.
    pub stats: Stats,
    /// Edges rejected by the estimators (0 expected).
    pub edge_errors: u64,
    /// The picture of the run for its log, from [`LoopSettings::scene`].
    pub scene: Option<crate::scene::Scene>,
    /// What the edge contact carried, when the plant was the floating base
    /// ([`crate::floating`]); `None` for the edge model, whose contact has no normal force.
    pub edge_load: Option<crate::floating::EdgeLoad>,
    /// Every stair contact's loads and how often they changed, for the floating base.
    pub stair: Option<crate::floating::StairRecord>,
}

/// Runs the closed loop from rest-or-motion state (q0, q̇0) in contact state `contacts`, with
/// the controller and a reference function of time (an `Err` from it ends the run as
/// infeasible).
///
/// # Errors
/// [`LoopError`] for invalid settings; failures during the run end it with an [`EndReason`].
pub fn run<const N: usize>(
    plant: &Plant,
    q0: &Coords<f64>,
    qd0: &Coords<f64>,
    contacts: Contacts,
    controller: &mut Controller<f64, N>,
    reference: &mut dyn FnMut(f64) -> Result<Reference<f64>, String>,
    settings: &LoopSettings,
) -> Result<Run, LoopError> {
    run_with_progress::<N, 1>(plant, q0, qd0, contacts, controller, None, reference, settings, &mut |_| {}, None)
}

/// [`run`] with the observer (used when the sensing is modelled and its state estimator is
/// [`StateEstimator::Kalman`]; without one the paper's chain is used), a progress callback,
/// called with the fraction done (0..=1) every control step, and a sink that receives every
/// instant as it is recorded (a log written during the run).
///
/// Each step with modelled sensors: sense at t_k; the observer corrects with that measurement
/// (or the paper's chain fuses it); the controller computes u_k, or the safe command u = 0 when
/// the observer flags its estimate or an encoder watchdog has tripped (no edge for `watchdog_steps` periods while
/// |uᵢ − uᵢ*| ≥ `driven_threshold[i]`); u_k is held over [t_k, t_k + h); the observer predicts t_{k+1}.
///
/// # Errors
/// As [`run`].
#[allow(clippy::too_many_arguments)]
pub fn run_with_progress<const N: usize, const M: usize>(
    plant: &Plant,
    q0: &Coords<f64>,
    qd0: &Coords<f64>,
    contacts: Contacts,
    controller: &mut Controller<f64, N>,
    observer: Option<&mut Observer<f64, M>>,
    reference: &mut dyn FnMut(f64) -> Result<Reference<f64>, String>,
    settings: &LoopSettings,
    progress: &mut dyn FnMut(f64),
    sink: Option<&mut dyn StepSink>,
) -> Result<Run, LoopError> {
    check(settings)?;
    let hybrid = Hybrid::new(plant, q0, qd0, contacts, settings.tolerances).map_err(LoopError::Tolerance)?;
    fly(hybrid, controller, observer.map(|o| o as &mut dyn Estimator<f64>), reference, settings, progress, sink)
}

/// The settings [`fly`] cannot start without.
fn check(settings: &LoopSettings) -> Result<(), LoopError> {
    if !(settings.duration.is_finite() && settings.duration >= 0.0) {
        return Err(LoopError::Setting("duration must be finite and non-negative"));
    }
    if !(settings.h.is_finite() && settings.h > 0.0) {
        return Err(LoopError::Setting("control period h must be positive"));
    }
    Ok(())
}

/// The loop on any [`Flown`] plant already started, e.g. the floating base from a floating
/// state anywhere on the stair ([`crate::floating::FloatingHybrid::from_state`], perched on the
/// floor: [`crate::floating::floor_perch`]), with any state estimator (an [`Observer`], or one
/// per support the law switches between: [`sb_control::PerSupport`]).
///
/// # Errors
/// As [`run`].
#[allow(clippy::too_many_arguments)]
pub fn run_flown<H: Flown>(
    hybrid: H,
    controller: &mut dyn Law<f64>,
    observer: Option<&mut dyn Estimator<f64>>,
    reference: &mut dyn FnMut(f64) -> Result<Reference<f64>, String>,
    settings: &LoopSettings,
    progress: &mut dyn FnMut(f64),
    sink: Option<&mut dyn StepSink>,
) -> Result<Run, LoopError> {
    check(settings)?;
    fly(hybrid, controller, observer, reference, settings, progress, sink)
}

/// The loop itself, on any [`Flown`] plant.
#[allow(clippy::too_many_arguments)]
fn fly<H: Flown>(
    mut hybrid: H,
    controller: &mut dyn Law<f64>,
    mut observer: Option<&mut dyn Estimator<f64>>,
    reference: &mut dyn FnMut(f64) -> Result<Reference<f64>, String>,
    settings: &LoopSettings,
    progress: &mut dyn FnMut(f64),
    mut sink: Option<&mut dyn StepSink>,
) -> Result<Run, LoopError> {
    let (q0, _) = hybrid.state();
    let q0 = &q0;
    let mut sensors = match settings.sensing {
        Sensing::Ideal => None,
        Sensing::Models(s) => {
            if !(s.edge_sample_dt.is_finite() && s.edge_sample_dt > 0.0) {
                return Err(LoopError::Setting("edge_sample_dt must be positive"));
            }
            Some(SensorChain::new(s, 0.0, q0).map_err(LoopError::Sensor)?)
        }
    };
    let use_observer = matches!(settings.sensing, Sensing::Models(s) if s.state_estimator == StateEstimator::Kalman);
    if !use_observer {
        observer = None;
    }
    let steps = (settings.duration / settings.h).round() as usize;
    let mut trace = match settings.retention {
        Retention::All => Trace::with_capacity(steps.saturating_add(1)),
        Retention::Latest => Trace::latest_only(),
    };
    trace.energy0 = hybrid.energy();
    let mut u_prev: Input<f64> = Input::zeros();
    let mut u_star_prev: Input<f64> = Input::zeros();
    let watchdog = EncoderWatchdog::new(settings.watchdog_steps).map_err(|_| LoopError::Setting("watchdog_steps must be > 0"))?;
    let mut watchdogs = [watchdog; 2];
    let mut end = EndReason::Completed;
    // The sensors' φ less the law's ([`Law::rehome`]): taken off the tread encoder's φ − α
    // (or an ideal sensor's φ) before the estimate, added back to what the trace records.
    let mut phi_offset = 0.0;
    'control: for k in 0..=steps {
        let t = k as f64 * settings.h;
        progress(k as f64 / steps.max(1) as f64);
        let (q, qd) = hybrid.state();
        let r = match reference(t) {
            Ok(r) => r,
            Err(message) => {
                end = EndReason::Infeasible { t, message };
                break 'control;
            }
        };
        let r_observed = controller.tracking(&r);
        // Sense and estimate.
        let x_true = reduced_state(&q, &qd);
        let (mut x_hat, readings, safe, extra) = match sensors.as_mut() {
            None => (x_true, None, false, None),
            Some(chain) => {
                let motion = hybrid.chassis_motion(&u_prev);
                // The paper's chain runs only when its x̂ is the estimate.
                let (mut m, readings, x_paper) = if observer.is_some() {
                    let (m, readings) = chain.measure_for_observer(t, &q, &qd, motion);
                    (m, readings, None)
                } else {
                    let sensed = chain.measure(t, &q, &qd, motion);
                    (sensed.measurement, sensed.readings, Some(sensed.x))
                };
                // The Kalman filter's estimate is in the law's φ from its measurement on.
                m.tread_angle -= phi_offset;
                let driven = |i: usize| (u_prev[i] - u_star_prev[i]).abs() >= settings.driven_threshold[i];
                let silent = watchdogs[0].update(readings.tread_shaft.edges, driven(0))
                    | watchdogs[1].update(readings.tread_motor.edges, driven(1));
                let (x, friction, estimator_safe) = match (observer.as_deref_mut(), x_paper) {
                    (Some(obs), _) => {
                        // Scheduled by what the law tracked (a Controller: the loop's reference).
                        let e = obs.correct(&m, &r_observed);
                        (e.x, [e.friction[0], e.friction[1]], e.faults.safe_stop())
                    }
                    (None, x) => (x.unwrap_or_else(|| State::repeat(f64::NAN)), [f64::NAN; 2], false),
                };
                let extra = StepExtra { stuck: [m.tread_stuck, m.chassis_stuck], friction, watchdog: silent };
                (x, Some(readings), estimator_safe || silent, Some(extra))
            }
        };
        // In the law's φ: the ideal sensor's and the paper's chain's estimates (the filter's is
        // already, from its measurement).
        if observer.is_none() {
            x_hat[0] -= phi_offset;
        }
        // Decide.
        let cmd: Command<f64> = if safe { Command::safe() } else { controller.step(&x_hat, &r) };
        let mut r = controller.tracking(&r);
        let rehome = controller.rehome();
        if let Some(obs) = observer.as_deref_mut() {
            let switched = obs.select(controller.support(), &r);
            // Relative to the reference the filter was corrected with, or, just switched, to the
            // one the new filter starts from.
            let base = if switched { r } else { r_observed };
            if let Some(x) = controller.anchor() {
                obs.anchor(&x, &base);
            } else if let Some(d) = rehome {
                // Re-homed without an anchor: this estimate and its reference in the new φ.
                let (mut x, mut base) = (x_hat, base);
                x[0] -= d;
                if !switched {
                    base.x[0] -= d;
                }
                obs.anchor(&x, &base);
            }
            obs.predict(&cmd.u);
        }
        // Recorded in the sensors' φ (the plant's, q's): x̂ in this step's, the reference in
        // the next's.
        x_hat[0] += phi_offset;
        if let Some(d) = rehome {
            phi_offset += d;
        }
        r.x[0] += phi_offset;
        trace.push(t, &join(&q, &qd), hybrid.contacts(), &x_hat, &r, &cmd, hybrid.energy(), readings.as_ref());
        if let Some(p) = hybrid.sprocket() {
            trace.sprocket.push(p);
        }
        if let Some(e) = extra {
            trace.stuck.push(e.stuck);
            trace.friction_hat.push(e.friction);
            trace.watchdog.push(e.watchdog);
        }
        if let Some(sink) = sink.as_deref_mut() {
            if let Err(message) = sink.instant(&trace, hybrid.events()) {
                end = EndReason::LogFailed { t, message };
                break 'control;
            }
        }
        u_star_prev = r.u;
        if let Some(reason) = fallen(hybrid.params(), &q, hybrid.tread_position(), &r, &settings.limits, t) {
            end = reason;
            break 'control;
        }
        if k == steps {
            break;
        }
        // Act: hold u over [t, t + h] on the hybrid plant; the encoder model samples the true
        // angles on its grid from the integrator's dense output.
        u_prev = cmd.u;
        let t_next = (k + 1) as f64 * settings.h;
        let advanced = match sensors.as_mut() {
            Some(chain) => {
                let dt = chain.settings().edge_sample_dt;
                hybrid.advance_sampled(&cmd.u, t_next, settings.max_events_per_step, Some((dt, chain)))
            }
            None => hybrid.advance_sampled(&cmd.u, t_next, settings.max_events_per_step, None),
        };
        match advanced {
            Ok(_) => {}
            Err(AdvanceError::Chattering { t }) => {
                end = EndReason::Chattering { t };
                break 'control;
            }
            Err(AdvanceError::Integration { t, error }) => {
                end = EndReason::IntegrationFailed { t, error };
                break 'control;
            }
        }
    }
    trace.work = hybrid.work();
    trace.impact_loss = hybrid.contacts().impact_loss;
    trace.energy_end = hybrid.energy();
    let (edge_load, stair) = (hybrid.edge_load(), hybrid.stair());
    let (events, mode_time, stats) = hybrid.finish();
    trace.mode_time = mode_time;
    trace.events = events;
    Ok(Run { trace, end, stats, edge_errors: sensors.map_or(0, |s| s.edge_errors()), scene: settings.scene, edge_load, stair })
}

/// What a modelled-sensor step records besides the trace's common columns.
struct StepExtra {
    stuck: [bool; 2],
    friction: [f64; 2],
    watchdog: bool,
}

/// A fall: the model's domain left (α ∉ (0, π), where eq (2)'s normal force m g / sin α is
/// undefined), the contact point off the tread, or |θ − θ*|, |α − α*| past their limits.
fn fallen(params: &sb_model::Params<f64>, q: &Coords<f64>, w: Option<f64>, r: &Reference<f64>, limits: &FallLimits, t: f64) -> Option<EndReason> {
    let alpha = q[2];
    if !(alpha > 0.0 && alpha < core::f64::consts::PI) {
        return Some(EndReason::OutOfDomain { t, alpha });
    }
    let len = params.tread_length();
    if let Some(w) = w.filter(|&w| w < -limits.tread_margin || w > len + limits.tread_margin) {
        return Some(EndReason::LeftTread { t, w });
    }
    let theta_err = q[3] - r.x[2];
    let alpha_err = q[2] - r.x[1];
    if theta_err.abs() > limits.max_theta_error || alpha_err.abs() > limits.max_alpha_error {
        return Some(EndReason::Tipped { t, theta_error: theta_err, alpha_error: alpha_err });
    }
    None
}

