//! Named scenarios (§IV-D, Figs 7–8, §III-F), each a preset whose every setting can be
//! overridden.
//!
//! - `balance`: the horizontal equilibrium α* = θ* = π/2 on a beam (ρ = 0.011 m), 10 s, with the
//!   friction compensator on (a_S = 0.06) or off (a_S = 0); b_S = b_T = 0.04, a_T = 0. Start: at
//!   rest, both stictions holding, chassis pitched +0.05 rad from the equilibrium pose.
//! - `traverse`: α* = 100°, the contact point moved 10 cm along the tread (w* from 0.02 to
//!   0.12 m: the reachable range at 100° is w* ≤ 0.134 m) in 10 s, then 2 s of holding (Fig 8).
//! - `climb`: α* = 150°, w* from 0 to rise / |cos α*| (the tread run that must pass the edge to
//!   gain `rise` in height; default rise = tread length · |cos α*|, the whole tread), in 20 s,
//!   with the five-point gain schedule; `descend` is the same path reversed.
//!
//! Traverse and climb compensate the chassis friction too (a_T = 0.05 ≤ c_T/σ_T = 0.072),
//! since α* ≠ θ* there; the paper gives no value.

use sb_control::schedule::PAPER_POINTS;
use sb_control::{
    Climb, Controller, ControllerSettings, Design, DesignSettings, FrictionCompensator, GainSchedule, NormRule, Observer,
    ObserverSchedule, ObserverSettings, Path, Reference, design, observer_design, output_feedback_radius, schedule,
};
use sb_estim::EstimatorKind;
use sb_estim::sensor_model::EncoderImperfections;
use sb_control::planner::{Plan, PlanSettings};
use sb_model::{Coords, Params, ParamsBuilder, Stair, horizontal_equilibrium};

use crate::closed_loop::{LoopSettings, Run, Sensing, run_with_progress};
use crate::trace::Retention;
use crate::plant::{Contacts, Plant};
use crate::sensors::{SensorSettings, StateEstimator};

/// Which preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Balance at the horizontal equilibrium (Fig 7, Table II).
    Balance,
    /// 10 cm traverse at α* = 100° (Fig 8).
    Traverse,
    /// Drive up a step edge on the equilibrium manifold (§III-F).
    Climb,
    /// The climb reversed.
    Descend,
}

impl Kind {
    /// Parses `balance`, `traverse`, `climb`, `descend`.
    ///
    /// # Errors
    /// A message listing the valid names.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "balance" => Ok(Self::Balance),
            "traverse" => Ok(Self::Traverse),
            "climb" => Ok(Self::Climb),
            "descend" => Ok(Self::Descend),
            _ => Err(format!("unknown scenario '{s}': expected balance, traverse, climb or descend")),
        }
    }

    /// The name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Balance => "balance",
            Self::Traverse => "traverse",
            Self::Climb => "climb",
            Self::Descend => "descend",
        }
    }
}

/// Every setting of a scenario. Build with [`Scenario::preset`], then override fields.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// Which preset this started from.
    pub kind: Kind,
    /// Robot parameters the controller and the observer are designed with (validated when the
    /// run starts).
    pub params: ParamsBuilder,
    /// Parameters of the simulated plant when they differ from the design's (robustness runs);
    /// `None`: the plant is the designed robot.
    pub plant_params: Option<ParamsBuilder>,
    /// α* \[rad\] (balance: π/2).
    pub alpha: f64,
    /// w* at the start \[m\] (balance: the horizontal equilibrium's, computed).
    pub w_start: f64,
    /// w* at the end \[m\] (climb: from `rise`).
    pub w_end: f64,
    /// Step rise for climb/descend \[m\]; `None` = the whole tread. With a `plan`, the planned
    /// stair's rise (drawn in the scene only: the path is the plan's).
    pub rise: Option<f64>,
    /// A planned path (`switchblade plan`, [`sb_control::planner`]) for climb and descend
    /// (flown backwards): replaces `alpha`, `w_start`, `w_end` and the `rise` rule.
    pub plan: Option<Path<f64>>,
    /// The stair and settings `plan` was made with, if known: with the perch calibration, a
    /// robot measured to differ from its model gets the plan made again for it (the model's plan
    /// can ask for a balance the robot does not have). `None`: the plan is flown as given.
    pub replan: Option<(Stair<f64>, PlanSettings)>,
    /// Time to move from w_start to w_end \[s\] (0 for balance).
    pub move_time: f64,
    /// Total simulated time \[s\].
    pub duration: f64,
    /// Initial chassis pitch from the equilibrium pose \[rad\].
    pub pitch0: f64,
    /// Start with both contacts stuck (TC) rather than sliding (NS).
    pub start_stuck: bool,
    /// Calibrate the chassis moment m_C L_C at rest on the edge before the run and design for
    /// it ([`crate::calibration`]; traverse, climb, descend). Changes nothing for the robot the
    /// model describes; for a drawn plant it moves the design to a robot that balances where
    /// the plant does.
    pub calibrate_chassis: bool,
    /// Friction compensator parameters (a_S, b_S, a_T, b_T) of eq 20.
    pub compensator: (f64, f64, f64, f64),
    /// Factor on the φ column of K (paper hardware: 0.6).
    pub phi_gain_scale: f64,
    /// Keep ‖K‖_F constant along the schedule.
    pub constant_gain_norm: bool,
    /// Ideal sensors (x̂ = x) instead of the sensor models.
    pub ideal_sensors: bool,
    /// State estimator with modelled sensors (default the Kalman filter).
    pub state_estimator: StateEstimator,
    /// Encoder velocity estimator of the paper's chain.
    pub estimator: EstimatorKind,
    /// Noise model of the Kalman filter (its design; default the modelled robot's sensors).
    pub observer: ObserverSettings,
    /// Encoder duty-cycle/phase errors on (10 %/10°) or off.
    pub encoder_errors: bool,
    /// How the modelled encoders time their edges ([`crate::edge_timing`]); `None` (default):
    /// the plant's own, exact on the edge model, sampled every 0.5 ms on the floating base
    /// ([`Scenario::edge_timing_used`]).
    pub edge_timing: Option<crate::edge_timing::EdgeTiming>,
    /// Noise seed.
    pub seed: u64,
    /// Fault injection: the tread-shaft encoder stops giving edges at this time \[s\].
    pub tread_encoder_fails_at: Option<f64>,
    /// Encoder watchdog window \[control periods\] (default 20).
    pub watchdog_steps: u32,
    /// Fly the floating base held on the edge ([`crate::floating`], issue 16) instead of the
    /// edge model: the same robot, controller and sensors, the bodies in z = (x, y, α, φ, θ) with
    /// the edge contact's constraint forces (default false).
    pub floating_base: bool,
    /// Coulomb coefficient of the treads on the step edge for the floating base [-] (default
    /// 0.8, rubber on wood; the edge model has no slip at the edge, eq 9, i.e. unbounded
    /// friction). Perching at rest at α needs |cot α| of it.
    pub mu_edge: f64,
    /// Integrator relative tolerance (default 1e-8, [`crate::closed_loop::simulation_tolerances`]).
    pub rtol: f64,
    /// Integrator absolute tolerance (default 1e-11).
    pub atol: f64,
}

impl Scenario {
    /// The preset of `kind` with the paper's values.
    #[must_use]
    pub fn preset(kind: Kind) -> Self {
        let base = Self {
            kind,
            params: ParamsBuilder::default(),
            plant_params: None,
            alpha: core::f64::consts::FRAC_PI_2,
            w_start: f64::NAN,
            w_end: f64::NAN,
            rise: None,
            plan: None,
            replan: None,
            move_time: 0.0,
            duration: 10.0,
            pitch0: 0.05,
            start_stuck: true,
            calibrate_chassis: true,
            compensator: (0.06, 0.04, 0.0, 0.04),
            phi_gain_scale: 1.0,
            constant_gain_norm: false,
            ideal_sensors: false,
            state_estimator: StateEstimator::Kalman,
            estimator: EstimatorKind::LikeEdge,
            observer: ObserverSettings::default(),
            encoder_errors: false,
            edge_timing: None,
            seed: 1,
            tread_encoder_fails_at: None,
            watchdog_steps: sb_estim::DEFAULT_SILENT_STEPS,
            floating_base: false,
            mu_edge: crate::floating::ContactModel::default().mu_edge,
            rtol: crate::closed_loop::simulation_tolerances().rtol,
            atol: crate::closed_loop::simulation_tolerances().atol,
        };
        match kind {
            Kind::Balance => base,
            Kind::Traverse => Self {
                alpha: 100f64.to_radians(),
                w_start: 0.02,
                w_end: 0.12,
                move_time: 10.0,
                duration: 12.0,
                pitch0: 0.0,
                compensator: (0.06, 0.04, 0.05, 0.04),
                ..base
            },
            Kind::Climb | Kind::Descend => Self {
                alpha: 150f64.to_radians(),
                w_start: 0.0,
                w_end: f64::NAN,
                move_time: 20.0,
                duration: 22.0,
                pitch0: 0.0,
                compensator: (0.06, 0.04, 0.05, 0.04),
                ..base
            },
        }
    }

    /// The climb of `plan` (the planner's path for its stair, made with `settings`), designed
    /// for the robot `params` (the climb preset otherwise). The stair and the settings are kept
    /// (`replan`), so a robot the perch calibration measures to differ from `params` flies the
    /// plan made again for it.
    #[must_use]
    pub fn planned_climb(params: ParamsBuilder, plan: &Plan, settings: PlanSettings) -> Self {
        Self {
            params,
            plan: Some(plan.path),
            rise: Some(plan.stair.rise),
            replan: Some((plan.stair, settings)),
            ..Self::preset(Kind::Climb)
        }
    }

    /// The validated parameters.
    ///
    /// # Errors
    /// The parameter error's message.
    pub fn build_params(&self) -> Result<Params<f64>, String> {
        self.params.build().map_err(|e| e.to_string())
    }

    /// The validated parameters of the simulated plant (the design's unless `plant_params`).
    ///
    /// # Errors
    /// The parameter error's message.
    pub fn build_plant_params(&self) -> Result<Params<f64>, String> {
        match &self.plant_params {
            None => self.build_params(),
            Some(b) => b.build().map_err(|e| format!("plant parameters: {e}")),
        }
    }

    /// The path (w_start, w_end) of this scenario with defaults resolved.
    ///
    /// # Errors
    /// A message when the rise cannot be climbed with this tread at this α*.
    pub fn path(&self, p: &Params<f64>) -> Result<(f64, f64), String> {
        match self.kind {
            Kind::Balance => {
                let e = horizontal_equilibrium(p).map_err(|e| e.to_string())?;
                Ok((e.w, e.w))
            }
            Kind::Traverse => Ok((self.w_start, self.w_end)),
            Kind::Climb | Kind::Descend if self.plan.is_some() => {
                let (a, b) = self.plan.map_or((0.0, 0.0), |path| path.w_range());
                Ok(if self.kind == Kind::Descend { (b, a) } else { (a, b) })
            }
            Kind::Climb | Kind::Descend => {
                let slope = self.alpha.cos().abs();
                let run = match self.rise {
                    None => p.tread_length(),
                    Some(rise) => {
                        if !(rise.is_finite() && rise > 0.0) {
                            return Err(format!("rise must be positive, got {rise}"));
                        }
                        if slope < 1e-6 || rise / slope > p.tread_length() + 1e-12 {
                            return Err(format!(
                                "a rise of {rise} m needs {:.4} m of tread at alpha* = {:.1} deg; the tread run is {} m",
                                rise / slope.max(1e-12),
                                self.alpha.to_degrees(),
                                p.tread_length()
                            ));
                        }
                        rise / slope
                    }
                };
                let (a, b) = (self.w_start, self.w_start + run);
                Ok(if self.kind == Kind::Descend { (b, a) } else { (a, b) })
            }
        }
    }

    /// The path on the manifold that traverse, climb and descend fly: the plan (reversed for
    /// descend) or the constant-α* path from `w_start` to `w_end`. A climb's or descent's
    /// constant-α* path leaves out its part where the robot `p` would have less than
    /// [`CHASSIS_RESERVE`] of chassis moment in reserve ([`reserve_path`]); the model's robot
    /// keeps its whole tread.
    ///
    /// # Errors
    /// A message for an unreachable point or a plan that is no path for these parameters.
    pub fn manifold_path(&self, p: &Params<f64>) -> Result<Path<f64>, String> {
        if let (Some(plan), Kind::Climb | Kind::Descend) = (self.plan, self.kind) {
            let knots: Vec<(f64, f64)> = plan.w().iter().copied().zip(plan.alpha().iter().copied()).collect();
            let path = Path::new(p, &knots, 4).map_err(|e| format!("the plan is no path for these parameters: {e}"))?;
            return Ok(if self.kind == Kind::Descend { path.reversed() } else { path });
        }
        let (mut w0, mut w1) = self.path(p)?;
        if matches!(self.kind, Kind::Climb | Kind::Descend) {
            (w0, w1) = reserve_path(p, self.alpha, w0, w1)?;
        }
        let climb = Climb::between(p, self.alpha, w0, w1, 50).map_err(|e| e.to_string())?;
        Ok(Path::from_climb(&climb))
    }

    /// The edge timing the run's modelled encoders use: the one asked for, else the plant's own
    /// (exact on the edge model, sampled on the floating base).
    #[must_use]
    pub fn edge_timing_used(&self) -> crate::edge_timing::EdgeTiming {
        use crate::edge_timing::EdgeTiming;
        self.edge_timing.unwrap_or(if self.floating_base { EdgeTiming::Sampled } else { EdgeTiming::Exact })
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// A message naming the bad setting.
    pub fn validate(&self) -> Result<(), String> {
        let p = self.build_params()?;
        self.build_plant_params()?;
        let positive = |v: f64, what: &str| {
            if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("{what} must be positive and finite, got {v}")) }
        };
        let finite = |v: f64, what: &str| if v.is_finite() { Ok(()) } else { Err(format!("{what} must be finite")) };
        positive(self.duration, "duration")?;
        finite(self.alpha, "alpha")?;
        finite(self.pitch0, "pitch0")?;
        positive(self.phi_gain_scale, "phi gain scale")?;
        positive(self.mu_edge, "mu_edge")?;
        if self.floating_base && self.edge_timing == Some(crate::edge_timing::EdgeTiming::Exact) && !self.ideal_sensors {
            return Err("exact edge timing is for the edge model's plant: the floating base samples its encoders (edge timing sampled)".into());
        }
        positive(self.rtol, "rtol")?;
        positive(self.atol, "atol")?;
        if self.kind != Kind::Balance {
            positive(self.move_time, "move time")?;
            if self.move_time > self.duration {
                return Err(format!("move time {} s exceeds the duration {} s", self.move_time, self.duration));
            }
        }
        let (a_s, b_s, a_t, b_t) = self.compensator;
        FrictionCompensator::new(a_s, b_s, a_t, b_t).map_err(|e| e.to_string())?;
        let (w0, w1) = self.path(&p)?;
        if self.kind != Kind::Balance {
            self.manifold_path(&p)?;
        }
        for w in [w0, w1] {
            if !(w.is_finite() && (-1e-12..=p.tread_length() + 1e-12).contains(&w)) {
                return Err(format!("w* = {w} m is outside the tread run [0, {}] m", p.tread_length()));
            }
        }
        Ok(())
    }
}

/// The chassis moment a climb or descent keeps in reserve: its constant-α* path stays where
/// |sin θ*| ≤ 1 − 0.02 (eq 17; [`sb_control::trajectory::reserve_w_range`]).
///
/// Near |sin θ*| = 1 the chassis already sticks out horizontally: a robot whose chassis moment
/// is a few per cent below its model's has no balance there at all, and none has a margin left
/// to correct with. The paper's whole-tread path at α* = 150° starts at |sin θ*| = 0.972 (w* = 0),
/// inside the reserve, so the model's robot keeps all of it; of the robots drawn ±10 % around
/// it, half have no balance at w* = 0 (`examples/python/parameter_sensitivity.py`). With the
/// perch calibration the path is the calibrated robot's, so such a robot climbs from the first
/// point of the tread where it can perch with the reserve (about 2 cm up at the most for ±10 %)
/// and descends to the last one.
pub const CHASSIS_RESERVE: f64 = 0.02;

/// The part of the path from `w0` to `w1` (either direction) at α* = `alpha` where the robot `p`
/// keeps [`CHASSIS_RESERVE`]: the same ends when they keep it.
///
/// # Errors
/// When no point of the path keeps it.
pub fn reserve_path(p: &Params<f64>, alpha: f64, w0: f64, w1: f64) -> Result<(f64, f64), String> {
    let none = || {
        format!(
            "no point of the path w* = {w0:.4} .. {w1:.4} m at alpha* = {:.1} deg keeps a chassis moment reserve of {CHASSIS_RESERVE} (|sin theta*| <= {})",
            alpha.to_degrees(),
            1.0 - CHASSIS_RESERVE
        )
    };
    let (lo, hi) = sb_control::trajectory::reserve_w_range(p, alpha, CHASSIS_RESERVE, 1001).ok_or_else(none)?;
    let (a, b) = if w0 <= w1 { (w0.max(lo), w1.min(hi)) } else { (w0.min(hi), w1.max(lo)) };
    if (w0 <= w1 && a > b) || (w0 > w1 && a < b) {
        return Err(none());
    }
    Ok((a, b))
}

/// The outcome of a scenario: the run and what the summary table reports.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The settings that ran.
    pub scenario: Scenario,
    /// The run.
    pub run: Run,
    /// Scheduled φ* and the torque margin there, 1 − max |uᵢ*| (climb/traverse; one entry for
    /// balance).
    pub margins: Vec<(f64, f64)>,
    /// The gain table used.
    pub schedule: GainSchedule<f64, PAPER_POINTS>,
    /// At each scheduled φ*: the spectral radius of the estimator error dynamics (mode NS) and of
    /// the linear output-feedback loop plant + observer + controller (both must be < 1). Empty
    /// when the Kalman filter is not in the loop (ideal sensors or the paper's chain).
    pub observer_radius: Vec<(f64, f64, f64)>,
    /// Messages written to the log streamed during the run ([`Recording::log`]), if any.
    pub logged: Option<usize>,
}

/// How a run is recorded: kept in memory (the trace's arrays), streamed to an MCAP log while it
/// runs, or both.
#[derive(Clone, Copy, Debug, Default)]
pub struct Recording<'a> {
    /// Write the log here during the run ([`crate::log::LogStream`]): a run killed at any
    /// moment leaves every finished chunk in the file.
    pub log: Option<&'a std::path::Path>,
    /// Which instants the trace keeps: [`Retention::Latest`] (with a log) keeps memory bounded
    /// whatever the duration; [`Retention::All`] is refused above [`MAX_TRACE_BYTES`].
    pub retention: Retention,
}

/// Most memory a kept-in-memory trace may take \[bytes\] (1 GiB, about 2.9 million control
/// instants, 8 simulated hours): longer runs must stream to a log with [`Retention::Latest`].
pub const MAX_TRACE_BYTES: usize = 1 << 30;

/// The control instants of a `duration` s run and the bytes a trace keeping them all holds
/// ([`bytes_per_instant`] each).
#[must_use]
pub fn kept_size(duration: f64) -> (f64, f64) {
    let instants = (duration / sb_control::design::SAMPLE_TIME).round() + 1.0;
    (instants, instants * bytes_per_instant() as f64)
}

/// Bytes one control instant takes in a kept trace (all its columns, modelled sensors; the
/// floating base's sprocket axis counted for every run: the edge model's traces err 16 B an
/// instant on the safe side).
#[must_use]
pub fn bytes_per_instant() -> usize {
    use std::mem::size_of;
    size_of::<f64>() * 2
        + size_of::<[f64; 4]>() * 2
        + size_of::<sb_model::Mode>()
        + size_of::<[f64; 6]>() * 2
        + size_of::<[f64; 2]>() * 6
        + size_of::<bool>() * 2
        + size_of::<crate::sensors::SensorReadings>()
        + size_of::<[bool; 2]>()
}

/// Runs a scenario.
///
/// # Errors
/// A message for invalid settings or an infeasible design (the run itself reports falls in its
/// end reason).
///
/// # Example
/// One second of the paper's balance (Table I, modelled sensors, the Kalman filter):
/// ```
/// use sb_sim::scenario::{Kind, Scenario, simulate};
/// let mut s = Scenario::preset(Kind::Balance);
/// s.duration = 1.0;
/// let o = simulate(&s).unwrap();
/// assert!(o.run.end.completed());
/// assert_eq!(o.run.trace.t.len(), 101);
/// assert!(o.run.trace.energy_residual().abs() < 1e-8); // ΔE = work − losses
/// print!("{}", o.summary());
/// ```
pub fn simulate(s: &Scenario) -> Result<Outcome, String> {
    simulate_with_progress(s, &mut |_| {})
}

/// [`simulate`] with a progress callback (fraction done, 0..=1).
///
/// # Errors
/// As [`simulate`].
pub fn simulate_with_progress(s: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Outcome, String> {
    simulate_recorded(s, progress, Recording::default())
}

/// [`simulate_with_progress`], recorded as `recording` says: with a log, the log is written
/// during the run and finished (end event, metadata, summary) after it.
///
/// # Errors
/// As [`simulate`]; also a log that cannot be created or finished, and a kept-in-memory run
/// whose trace would exceed [`MAX_TRACE_BYTES`] (refused before it starts).
///
/// # Example
/// A run streamed to its log, keeping nothing else, then read back:
/// ```
/// use sb_sim::log::read_messages;
/// use sb_sim::scenario::{Kind, Recording, Scenario, simulate_recorded};
/// use sb_sim::trace::Retention;
/// let path = std::env::temp_dir().join(format!("sb-doc-{}.mcap", std::process::id()));
/// let mut s = Scenario::preset(Kind::Balance);
/// s.duration = 0.5;
/// let o = simulate_recorded(&s, &mut |_| {}, Recording { log: Some(&path), retention: Retention::Latest }).unwrap();
/// let messages = read_messages(&path).unwrap();
/// assert_eq!(Some(messages.len()), o.logged);
/// assert_eq!(messages.iter().filter(|m| m.topic == "/state").count(), 51);
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn simulate_recorded(s: &Scenario, progress: &mut dyn FnMut(f64), recording: Recording<'_>) -> Result<Outcome, String> {
    s.validate()?;
    if recording.retention == Retention::All {
        let (instants, bytes) = kept_size(s.duration);
        if bytes > MAX_TRACE_BYTES as f64 {
            return Err(format!(
                "a {} s run would keep {instants:.0} control instants (~{:.1} GiB) in memory, above the bound of {} GiB: \
                 stream it to a log instead (Python: simulate(..., out=PATH, keep_in_memory=False); CLI: --out without --plots)",
                s.duration,
                bytes / (1u64 << 30) as f64,
                MAX_TRACE_BYTES >> 30
            ));
        }
    }
    let (p, replanned) = crate::perch::designed_for(s, &s.build_params()?)?;
    let with_plan;
    let s = match replanned {
        Some(path) => {
            with_plan = Scenario { plan: Some(path), ..*s };
            &with_plan
        }
        None => s,
    };
    let plant = Plant::new(s.build_plant_params()?);
    let settings = DesignSettings::<f64>::default();
    let (a_s, b_s, a_t, b_t) = s.compensator;
    let compensator = FrictionCompensator::new(a_s, b_s, a_t, b_t).map_err(|e| e.to_string())?;
    let csettings = ControllerSettings { friction: compensator, phi_gain_scale: s.phi_gain_scale, ..ControllerSettings::default() };
    let (table, designs, start, mut reference): (_, Vec<Design<f64>>, _, Box<dyn FnMut(f64) -> Result<Reference<f64>, String>>) =
        if s.kind == Kind::Balance {
            let e = horizontal_equilibrium(&p).map_err(|e| e.to_string())?;
            let key = format!("{p:?}|{e:?}|{settings:?}");
            let d = BALANCE_DESIGNS.get_or_try_insert(key, || design(&p, &e, &settings).map_err(|e| e.to_string()))?;
            let r = Reference::from(e);
            (GainSchedule::constant(d.k_paper()), vec![d], e, Box::new(move |_| Ok(r)))
        } else {
            let path = s.manifold_path(&p)?;
            let rule = if s.constant_gain_norm { NormRule::ConstantFrobenius { target: None } } else { NormRule::None };
            let key = format!("{p:?}|{path:?}|{settings:?}|{rule:?}");
            let (table, designs) = SCHEDULES.get_or_try_insert(key, || {
                schedule::<f64, PAPER_POINTS>(&p, &path, &settings, rule).map(|(t, d)| (t, d.to_vec())).map_err(|e| e.to_string())
            })?;
            let start = path.at(&p, 0.0).map_err(|e| e.to_string())?;
            let move_time = s.move_time;
            (table, designs, start, Box::new(move |t| path.reference(&p, t, move_time).map_err(|e| e.to_string())))
        };
    // The watchdog's "driven" threshold at the path's α* with the largest tread friction bound.
    let driven_threshold = match s.plan {
        Some(plan) if s.kind != Kind::Balance => {
            let (lo, hi) = plan.alpha_range();
            let (a, b) = (crate::closed_loop::driven_thresholds(&p, lo), crate::closed_loop::driven_thresholds(&p, hi));
            [a[0].max(b[0]), a[1].max(b[1])]
        }
        _ => crate::closed_loop::driven_thresholds(&p, s.alpha),
    };
    let margins = designs.iter().map(|d| (d.equilibrium.phi, 1.0 - d.equilibrium.u.amax())).collect();
    // The observer is scheduled exactly like K: designed at K's points, interpolated in φ* the
    // same way. (A 17-point table was tried: the same completion over the estimator table, so
    // the paper's n_G = 5 stays.) Designed only when it runs: modelled sensors, Kalman filter.
    let (mut observer, observer_radius) = if !s.ideal_sensors && s.state_estimator == StateEstimator::Kalman {
        let points: Vec<_> = designs.iter().map(|d| d.equilibrium).collect();
        let key = format!("{p:?}|{points:?}|{settings:?}|{:?}", s.observer);
        let (observer, radius) = OBSERVERS.get_or_try_insert(key, || scheduled_observer(&p, &designs, &settings, &s.observer))?;
        (Some(observer), radius)
    } else {
        (None, Vec::new())
    };
    let mut controller = Controller::new(table, csettings);
    let mut q0: Coords<f64> = initial_pose(plant.params(), &start, s.plant_params.is_some());
    q0[3] += s.pitch0;
    let contacts = if s.start_stuck {
        Contacts::stuck()
    } else {
        Contacts { mode: sb_model::Mode::NoSlip, tread_slip: 1.0, chassis_slip: 1.0, impact_loss: 0.0 }
    };
    let sensing = if s.ideal_sensors {
        Sensing::Ideal
    } else {
        Sensing::Models(SensorSettings {
            estimator: s.estimator,
            imperfections: if s.encoder_errors {
                EncoderImperfections::TEN_PERCENT_TEN_DEGREES
            } else {
                EncoderImperfections::IDEAL
            },
            seed: s.seed,
            state_estimator: s.state_estimator,
            tread_encoder_fails_at: s.tread_encoder_fails_at,
            edge_timing: s.edge_timing_used(),
            ..SensorSettings::default()
        })
    };
    let mut tolerances = crate::integrator::Tolerances::default();
    tolerances.rtol = s.rtol;
    tolerances.atol = s.atol;
    let loop_settings = LoopSettings {
        duration: s.duration,
        tolerances,
        sensing,
        watchdog_steps: s.watchdog_steps,
        driven_threshold,
        retention: recording.retention,
        scene: Some(crate::scene::Scene::new(*plant.params(), s.rise)),
        ..LoopSettings::default()
    };
    let mut stream = crate::log::LogStream::create_at(recording.log, loop_settings.scene)?;
    let sink = stream.as_mut().map(|l| l as &mut dyn crate::trace::StepSink);
    let run = if s.floating_base {
        let mut floating = crate::floating::FloatingPlant::new(*plant.params());
        floating.model.mu_edge = s.mu_edge;
        // The same loop on the floating base, started from the edge model's state embedded on
        // its edge (issue 16).
        let hybrid = crate::floating::FloatingHybrid::new(&floating, &q0, &Coords::zeros(), contacts, loop_settings.tolerances).map_err(|e| e.to_string())?;
        crate::closed_loop::run_flown(hybrid, &mut controller, observer.as_mut().map(|o| o as _), &mut *reference, &loop_settings, progress, sink)
    } else {
        run_with_progress(&plant, &q0, &Coords::zeros(), contacts, &mut controller, observer.as_mut(), &mut *reference, &loop_settings, progress, sink)
    }
    .map_err(|e| e.to_string())?;
    let mut outcome = Outcome { scenario: *s, run, margins, schedule: table, observer_radius, logged: None };
    if let (Some(stream), Some(path)) = (stream, recording.log) {
        let end = outcome.run.end.to_string();
        let n = stream
            .finish(&outcome.run.trace, &outcome.run.trace.events, &end, &outcome.metadata())
            .map_err(|e| format!("cannot finish {}: {e}", path.display()))?;
        outcome.logged = Some(n);
    }
    Ok(outcome)
}

/// The gain schedules of the runs so far, by their inputs (a study's runs share them).
static SCHEDULES: crate::memo::Memo<(GainSchedule<f64, PAPER_POINTS>, Vec<Design<f64>>)> = crate::memo::Memo::new();
/// The balance designs of the runs so far (one equilibrium each), by their inputs.
static BALANCE_DESIGNS: crate::memo::Memo<Design<f64>> = crate::memo::Memo::new();
/// The Kalman filters of the runs so far, by their inputs.
static OBSERVERS: crate::memo::Memo<(Observer<f64, PAPER_POINTS>, Vec<(f64, f64, f64)>)> = crate::memo::Memo::new();

/// Where the simulated robot starts: at rest at the path's first equilibrium, and when the plant
/// is not the robot the controller was designed for (`plant_params`, a robustness run), at the
/// plant's own balance at that point (same w*, α*; θ from eq 17 with the plant's masses and
/// lengths). A robot at rest on an edge can be nowhere else: started at the model's θ* instead,
/// a drawn robot is released off balance and falls before the integral states find the
/// difference (`examples/python/robustness_diagnosis.py`). Falls back to the model's pose when
/// the plant has no balance there.
fn initial_pose(plant: &sb_model::Params<f64>, start: &sb_model::Equilibrium<f64>, drawn: bool) -> Coords<f64> {
    if drawn {
        if let Ok(own) = sb_model::equilibrium::equilibrium_at_w(plant, start.w, start.alpha) {
            return own.coords();
        }
    }
    start.coords()
}

/// The observer scheduled at K's design points, and its check at each: (φ*, the estimator's
/// spectral radius in mode NS, the output-feedback loop's). One design gives a constant filter.
pub(crate) fn scheduled_observer(
    p: &sb_model::Params<f64>,
    designs: &[Design<f64>],
    settings: &DesignSettings<f64>,
    osettings: &ObserverSettings,
) -> Result<(Observer<f64, PAPER_POINTS>, Vec<(f64, f64, f64)>), String> {
    let observers = designs
        .iter()
        .map(|d| observer_design(p, &d.equilibrium, settings.h, osettings))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("observer design: {e}"))?;
    let radius = observers
        .iter()
        .zip(designs)
        .map(|(o, d)| Ok((d.equilibrium.phi, o.spectral_radius[0], output_feedback_radius(o, &d.k_paper(), settings.h)?)))
        .collect::<Result<Vec<_>, sb_control::DesignError>>()
        .map_err(|e| format!("output-feedback check: {e}"))?;
    let table: ObserverSchedule<f64, PAPER_POINTS> = match observers.as_slice() {
        [one] => ObserverSchedule::constant(one, p.g()),
        many => ObserverSchedule::from_designs(
            &<[_; PAPER_POINTS]>::try_from(many).map_err(|_| "observer schedule size".to_string())?,
            p.g(),
        ),
    };
    Ok((Observer::new(table), radius))
}

impl Outcome {
    /// The end-of-run summary table (plain text).
    #[must_use]
    pub fn summary(&self) -> String {
        use std::fmt::Write as _;
        let tr = &self.run.trace;
        let t2 = tr.table_two();
        let peak = tr.peak_u();
        let total: f64 = tr.mode_time.iter().sum::<f64>().max(1e-12);
        let mut s = String::new();
        let _ = writeln!(s, "scenario            {}", self.scenario.kind.name());
        let _ = writeln!(s, "result              {}", self.run.end);
        let _ = writeln!(s, "simulated           {:.2} s, {} control steps", tr.t.last().copied().unwrap_or(0.0), tr.instants());
        let _ = writeln!(s, "RMS (phi-alpha) err {:.4} rad", t2.rms_tread_error);
        let _ = writeln!(s, "RMS tread rate      {:.4} rad/s", t2.rms_tread_rate);
        let _ = writeln!(s, "RMS u1              {:.4}", t2.rms_u1);
        let _ = writeln!(s, "peak |u1|, |u2|     {:.3}, {:.3}", peak[0], peak[1]);
        let _ = writeln!(
            s,
            "mode time NS/T/C/TC {:.1}% / {:.1}% / {:.1}% / {:.1}%",
            100.0 * tr.mode_time[0] / total,
            100.0 * tr.mode_time[1] / total,
            100.0 * tr.mode_time[2] / total,
            100.0 * tr.mode_time[3] / total
        );
        let _ = writeln!(s, "mode switches       {}", tr.switches());
        let _ = writeln!(s, "energy balance      {:.2e} J (dE - work + losses)", tr.energy_residual());
        if let Some(load) = self.run.edge_load {
            let _ = writeln!(
                s,
                "edge contact        normal force >= {:.2} N, friction <= {:.4} x normal (floating base)",
                load.min_normal_force, load.max_friction_ratio
            );
        }
        let st = self.run.stats;
        let _ = writeln!(s, "integrator          {} steps, {} rejected, {} rhs evaluations", st.steps, st.rejected, st.rhs_evals);
        let _ = writeln!(s, "torque margin 1 - max|u*| at the scheduled points:");
        for (phi, m) in &self.margins {
            let _ = writeln!(s, "  phi* = {phi:8.4} rad   margin {m:.3}{}", if *m < 0.0 { "  (feedforward exceeds the motor)" } else { "" });
        }
        if !self.scenario.ideal_sensors && self.scenario.state_estimator == StateEstimator::Kalman {
            let _ = writeln!(s, "observer: spectral radius of the estimator error | of plant + observer + controller:");
            for (phi, re, rc) in &self.observer_radius {
                let _ = writeln!(s, "  phi* = {phi:8.4} rad   {re:.4} | {rc:.4}{}", if *rc >= 1.0 { "  (unstable)" } else { "" });
            }
        }
        s
    }

    /// Key settings as strings, for the log's metadata record.
    #[must_use]
    pub fn metadata(&self) -> std::collections::BTreeMap<String, String> {
        let s = &self.scenario;
        let mut m = std::collections::BTreeMap::new();
        m.insert("scenario".into(), s.kind.name().into());
        m.insert("alpha_star_rad".into(), format!("{:?}", s.alpha));
        m.insert("duration_s".into(), format!("{:?}", s.duration));
        m.insert("compensator".into(), format!("{:?}", s.compensator));
        m.insert("phi_gain_scale".into(), format!("{:?}", s.phi_gain_scale));
        m.insert("ideal_sensors".into(), s.ideal_sensors.to_string());
        m.insert("state_estimator".into(), s.state_estimator.name().into());
        m.insert("estimator".into(), s.estimator.name().into());
        if !s.ideal_sensors {
            m.insert("edge_timing".into(), s.edge_timing_used().name().into());
        }
        m.insert("seed".into(), s.seed.to_string());
        insert_params(&mut m, "param.", &s.params);
        if let Some(b) = &s.plant_params {
            insert_params(&mut m, "plant_param.", b);
        }
        m.insert("end".into(), self.run.end.to_string());
        m
    }
}

/// The log metadata of a robot: `PREFIX NAME` → value for each parameter `b` holds.
pub(crate) fn insert_params(m: &mut std::collections::BTreeMap<String, String>, prefix: &str, b: &ParamsBuilder) {
    for name in ParamsBuilder::NAMES {
        if let Some(v) = b.get(name) {
            m.insert(format!("{prefix}{name}"), format!("{v:?}"));
        }
    }
}
