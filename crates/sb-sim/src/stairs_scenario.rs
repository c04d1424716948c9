//! The staircase as a scenario (issue 16): its settings, validated, the step flown
//! ([`crate::floating::staircase`]) with its MCAP log. What `switchblade stairs`
//! ([`crate::stairs_cli`]) runs.
//!
//! `steps` successive steps (the Foxglove scene and the animation draw them all) ([`crate::floating::steps`]): the stair repeats, each step's
//! maneuver starting where the last one left the robot, perched on its top face.

use std::path::Path;

use sb_model::{ParamsBuilder, Stair};

use crate::closed_loop::Sensing;
use crate::floating::staircase::{PHASE_NAMES, PHASES, StepTimes};
use crate::floating::steps::{StairsFlight, fly_stairs};
use crate::floating::transfer::Recording;
use crate::trace::Retention;

/// The settings of a flight up the stairs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StairsScenario {
    /// The robot (see [`StairsScenario::default`] on its normal-force law).
    pub params: ParamsBuilder,
    /// Steps to climb (1 to [`MAX_STEPS`]).
    pub steps: u32,
    /// The step's rise and run \[m\].
    pub rise: f64,
    /// See `rise`.
    pub run: f64,
    /// How far short of the touch the robot starts, perched on the idler \[m\].
    pub approach: f64,
    /// How long each part takes.
    pub times: StepTimes,
    /// Ideal sensors instead of the modelled ones and the Kalman filter.
    pub ideal_sensors: bool,
    /// Seed of the sensor noise.
    pub seed: u64,
}

impl Default for StairsScenario {
    /// Table I with the static normal force in eq (2)'s tread friction
    /// ([`sb_model::NormalForce::Static`]: at the touch's α = 162° the paper's m g / sin α is ten
    /// times the static m g sin α the transfer was designed for), one residential step (0.178 m,
    /// 0.279 m), 2 cm short of the touch, the step's default times, modelled sensors, seed 1.
    fn default() -> Self {
        let params = ParamsBuilder { normal_force: sb_model::NormalForce::Static, ..ParamsBuilder::default() };
        Self { params, steps: 1, rise: 0.178, run: 0.279, approach: 0.02, times: StepTimes::default(), ideal_sensors: false, seed: 1 }
    }
}

/// The most steps a flight takes.
pub const MAX_STEPS: u32 = 20;

/// A flight up the stairs.
pub struct StairsOutcome {
    /// The steps flown.
    pub flight: StairsFlight,
    /// How it ended, in words (the sequence's reason first when it stopped).
    pub end: String,
    /// Messages written to the log, if one was.
    pub logged: Option<usize>,
}

/// Why a flight was not made.
#[derive(Clone, Debug, PartialEq)]
pub enum StairsError {
    /// A setting is out of range (the message names it).
    Setting(String),
    /// The planner finds no climb of this stair for this robot (its verdict).
    NoClimb(String),
}

impl core::fmt::Display for StairsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Setting(m) => f.write_str(m),
            Self::NoClimb(m) => write!(f, "the robot cannot climb this stair: {m}"),
        }
    }
}

impl std::error::Error for StairsError {}

/// Flies `s`, writing the MCAP log to `log` if given (during the run: a run cut short keeps
/// what was written).
///
/// # Errors
/// [`StairsError::Setting`] for a bad setting (steps outside 1 to [`MAX_STEPS`], a stair the
/// robot cannot span, non-positive times or distance), [`StairsError::NoClimb`] when the planner's verdict
/// refuses the stair, before anything is flown.
pub fn stairs(s: &StairsScenario, log: Option<&Path>) -> Result<StairsOutcome, StairsError> {
    let p = s.params.build::<f64>().map_err(|e| StairsError::Setting(e.to_string()))?;
    if !(1..=MAX_STEPS).contains(&s.steps) {
        return Err(StairsError::Setting(format!("steps must be 1 to {MAX_STEPS}, got {}", s.steps)));
    }
    let stair = Stair::new(&p, s.rise, s.run).map_err(|e| StairsError::Setting(e.to_string()))?;
    // The planner's verdict first: a stair this robot cannot climb is refused before the run.
    let planned = sb_control::planner::plan(&p, &stair, &crate::floating::staircase::plan_settings()).map_err(|e| StairsError::NoClimb(e.to_string()))?;
    if !planned.feasible() {
        return Err(StairsError::NoClimb(format!("worst torque margin {:.3} ({}) at w* = {:.4} m, alpha* = {:.1} deg", planned.worst_margin, planned.binding.name(), planned.worst_at.0, planned.worst_at.1.to_degrees())));
    }
    let sensing = Sensing::ideal_or_seeded(s.ideal_sensors, s.seed);
    let scene = crate::scene::Scene::new(p, Some(stair.rise)).with_stairs(stair.run, s.steps);
    let mut stream = crate::log::LogStream::create_at(log, Some(scene)).map_err(StairsError::Setting)?;
    let record = Recording { retention: Retention::All, sink: stream.as_mut().map(|l| l as &mut dyn crate::trace::StepSink), scene: Some(scene), progress: None };
    let flight = fly_stairs(&p, &p, &stair, s.steps as usize, s.approach, s.times, sensing, record).map_err(StairsError::Setting)?;
    let last = flight.steps.last().copied().ok_or_else(|| StairsError::Setting("no step flown".to_string()))?;
    let step = if s.steps > 1 { format!("step {}: ", flight.steps.len()) } else { String::new() };
    let end = match last.progress {
        sb_control::sequence::Progress::Safe(why) => {
            // A phase's own law gave up: the transfer says why.
            let own = match (why, last.transfer) {
                (sb_control::sequence::Abort::Law { .. }, sb_control::transfer::Phase::Safe(reason)) => format!(": the transfer's {reason:?}"),
                _ => String::new(),
            };
            format!("{step}the sequence stopped ({why:?}{own}), motors off; then: {}", flight.run.end)
        }
        sb_control::sequence::Progress::Running { phase } if !last.on_the_face => format!("{step}in phase {} ({}) at the end: {}", phase, PHASE_NAMES[usize::from(phase)], flight.run.end),
        _ => flight.run.end.to_string(),
    };
    let logged = match (stream, log) {
        (Some(stream), Some(path)) => {
            let mut meta = std::collections::BTreeMap::new();
            meta.insert("scenario".to_string(), "stairs".to_string());
            meta.insert("steps".to_string(), s.steps.to_string());
            meta.insert("rise_m".to_string(), format!("{:?}", stair.rise));
            meta.insert("run_m".to_string(), format!("{:?}", stair.run));
            meta.insert("approach_m".to_string(), format!("{:?}", s.approach));
            meta.insert("ideal_sensors".to_string(), s.ideal_sensors.to_string());
            meta.insert("seed".to_string(), s.seed.to_string());
            meta.insert("normal_force".to_string(), format!("{:?}", s.params.normal_force).to_lowercase());
            meta.insert("progress".to_string(), format!("{:?}", last.progress));
            meta.insert("completed_steps".to_string(), flight.completed.to_string());
            for (j, step) in flight.steps.iter().enumerate() {
                let prefix = if j == 0 { String::new() } else { format!("step.{}.", j + 1) };
                for (k, name) in PHASE_NAMES.iter().enumerate().take(PHASES) {
                    if let Some(t) = step.entered[k] {
                        meta.insert(format!("{prefix}phase.{k}.{name}_s"), format!("{t:?}"));
                    }
                }
            }
            crate::scenario::insert_params(&mut meta, "param.", &s.params);
            meta.insert("end".to_string(), end.clone());
            Some(stream.finish(&flight.run.trace, &flight.run.trace.events, &end, &meta).map_err(|e| StairsError::Setting(format!("cannot finish {}: {e}", path.display())))?)
        }
        _ => None,
    };
    Ok(StairsOutcome { flight, end, logged })
}

/// One seed's flight in a completion table ([`stairs_over_seeds`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SeedRow {
    /// The sensor noise's seed.
    pub seed: u64,
    /// Steps ended on their top faces (a step is only flown after the last ended there: these
    /// are the first `completed`).
    pub completed: usize,
    /// Each completed step's time \[s\]: from its start to the next step's (the last one's to
    /// the run's end, its hold on the face included).
    pub step_times: Vec<f64>,
    /// The largest |u₁| and |u₂| over the completed steps (`None` without one).
    pub peak_u: Option<[f64; 2]>,
    /// How it ended ([`StairsOutcome::end`]).
    pub end: String,
}

/// Flies `s` once for each seed of `seeds` with the modelled sensors, in parallel (rayon), with
/// no log: the completion table of a staircase over seeds (issue 16). Each flight's trace is
/// kept while it runs (one a thread).
///
/// # Errors
/// As [`stairs`] (one seed's error: the settings are every seed's), and
/// [`StairsError::Setting`] for ideal sensors (a seed changes nothing there) or no seeds.
pub fn stairs_over_seeds(s: &StairsScenario, seeds: std::ops::RangeInclusive<u64>) -> Result<Vec<SeedRow>, StairsError> {
    use rayon::prelude::*;
    if s.ideal_sensors {
        return Err(StairsError::Setting("seeds are the modelled sensors' noise: not with ideal sensors".to_string()));
    }
    if seeds.is_empty() {
        return Err(StairsError::Setting(format!("no seeds in {}-{}", seeds.start(), seeds.end())));
    }
    seeds
        .into_par_iter()
        .map(|seed| {
            let o = stairs(&StairsScenario { seed, ..*s }, None)?;
            let f = &o.flight;
            let t_end = f.run.trace.t.last().copied().unwrap_or(0.0);
            let step_times: Vec<f64> = (0..f.completed).map(|k| f.steps.get(k + 1).map_or(t_end, |next| next.start) - f.steps[k].start).collect();
            let done_by = step_times.iter().sum::<f64>();
            let tr = &f.run.trace;
            let peak_u = (f.completed > 0).then(|| tr.t.iter().zip(&tr.u).filter(|(t, _)| **t <= done_by + 1e-9).fold([0.0f64; 2], |m, (_, u)| [m[0].max(u[0].abs()), m[1].max(u[1].abs())]));
            Ok(SeedRow { seed, completed: f.completed, step_times, peak_u, end: o.end })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seeds are the modelled sensors' noise: with ideal sensors, or none of them, no table.
    #[test]
    fn a_table_over_seeds_needs_the_modelled_sensors_and_a_seed() {
        let ideal = StairsScenario { ideal_sensors: true, ..StairsScenario::default() };
        assert!(matches!(stairs_over_seeds(&ideal, 1..=2), Err(StairsError::Setting(m)) if m.contains("ideal sensors")));
        #[allow(clippy::reversed_empty_ranges)]
        let none = 2..=1;
        assert!(matches!(stairs_over_seeds(&StairsScenario::default(), none), Err(StairsError::Setting(m)) if m.contains("no seeds")));
    }
}
