//! Successive steps (issue 16): the staircase climbed step after step in one run, one
//! [`super::staircase`] maneuver per step, each the next one's start.
//!
//! **The stair** is the step's plant with [`super::Terrain::period`]: identical steps of the
//! stair's run and rise. The plant keeps the robot in one step's frame (it moves it one period
//! once it stands on the top face alone past [`super::plant::PERIOD_SHIFT`]), so every step's
//! maneuver is the first one's, relative to its edge; the robot's sensors (relative angles, the
//! inertial rotation and acceleration) and its laws (φ, α, θ) see nothing of the move. The
//! trace's p_S and the energy are in the first step's frame.
//!
//! **The law** ([`Successive`]): the current step's maneuver; once it has held the top law to
//! its nominal end (the arc's move done and [`super::staircase::StepTimes::on_the_face`] on the
//! face), the next step's, made then from the estimate ([`Start::Estimate`]: the drive from
//! where the robot thinks it is, α* and θ* eased from the face perch's 164° to the touch's
//! 162°), [`next_back`] short of the next touch. The estimator runs on through (one filter
//! pair for every step: the maneuver relative to its edge is the same).
//!
//! Simulation only: the next step's law is designed when it is needed (on the host; a
//! firmware would hold the one law and restart it).
//!
//! **φ re-homed at each touch** ([`sb_control::Law::rehome`], `TransferSettings::rehome`):
//! eq (7) ties the sprocket angle φ to where on the run the edge is, and the belt's roll over
//! the top face moves that relation by the drive's length (−5.94 rad from one step to the
//! next). At each touch the two contacts hold the belt at the transfer table's φ − α, so the
//! transfer's first step takes that for the tread encoder's reading; the loop subtracts the
//! sum from then on (its trace keeps the sensors' φ). Without it the second step's edge
//! controller and its filter ran 5.94 rad off their schedules and handed to the arc law at
//! once. The approach's touch also needs the floor law's push (`staircase::MIN_PUSH`): the
//! second drive came to rest 0.5 mm short of the edge under a weak command, held by its
//! treads' stiction, and the swing's squeeze then spun a belt no edge held.
//!
//! **Measured** (`crates/sb-sim/tests/staircase_steps.rs`, σ_S = 8, ideal sensors): the first
//! step of a two-step flight is the one-step flight bit for bit; the shift comes in the second
//! step's drive (every round part 5 cm onto the face), the energy balance closes to 2.5e-7 J
//! over both (1.1e-7 for one), and the drive reaches the next edge: the touch seen 18.5 s after the switch with
//! the run at the two-contact pose, a run on and a rise up, and the second step completes.
//! `switchblade stairs --param sigma_S=8 --ideal-sensors --steps 3`: 3 of 3 (touches 2.55,
//! 82.48, 162.00 s; 64.0 s for the first step, 79.5 s for each after; peak |u| 0.731, 0.479).
//! With the modelled sensors the three steps complete in 18 of seeds 1–100 (step 1 in 51, step 2
//! in 27; seeds 1–10: 8, 3, 1, seed 3 all three), the later steps' touches coming at other α
//! than the plan's (`staircase::START_EASE`; `staircase`'s module docs for the first step's).

use sb_control::Law;
use sb_control::sequence::Progress;
use sb_model::{Params, Stair, State};

use super::staircase::{PHASES, StepLaw, StepTimes, Start, at_face_perch, drive_time, maneuver_from, step_plant};
use super::step::ON_THE_FACE;
use super::transfer::{TransferPose, touch_idler_x};
use crate::closed_loop::{FallLimits, LoopSettings, Run, Sensing, run_flown};
use crate::plant::Contacts;

/// One step of a staircase flight: when it started and when each phase was entered \[s\]
/// (from the run's start), where its sequence ended, its hand-overs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRecord {
    /// When its law took over \[s\].
    pub start: f64,
    /// When each phase was entered \[s\].
    pub entered: [Option<f64>; PHASES],
    /// Where its sequence ended (or, for a step left for the next, was when it was left).
    pub progress: Progress,
    /// The climb ↔ arc and arc ↔ top hand-overs of its law.
    pub hand_overs: (u32, u32),
    /// Whether it ended perched on its top face (the next step taken over from there, or, for
    /// the last, the run ending there).
    pub on_the_face: bool,
    /// Its transfer's phase at its end (its own reason if it gave up).
    pub transfer: sb_control::transfer::Phase,
    /// How often the idler landed on the floor again after a hand-over and the transfer went
    /// back to its unloading ([`sb_control::transfer::Reland`]).
    pub relands: u32,
}

/// The distance from the face perch (the idler [`ON_THE_FACE`] past the cylinder's top) to the
/// next step's touch along the floor \[m\]: the next step's approach (0.135 m for the
/// residential step and the σ_S = 8 robot).
///
/// # Errors
/// No transfer pose at the touch's α.
pub fn next_back(model: &Params<f64>, stair: &Stair<f64>, alpha: f64) -> Result<f64, String> {
    let plant = step_plant(*model, stair);
    let pose = TransferPose::new(model, stair, alpha)?;
    Ok(stair.run - ON_THE_FACE - touch_idler_x(&plant, &pose))
}

/// The law of `steps` successive steps (module docs).
pub struct Successive {
    model: Params<f64>,
    stair: Stair<f64>,
    times: StepTimes,
    steps: usize,
    current: Box<StepLaw>,
    /// The current step's nominal duration \[s\] and start.
    duration: f64,
    start: f64,
    back: f64,
    t: f64,
    done: Vec<StepRecord>,
    /// Why the next step's law could not be made, if it could not.
    pub error: Option<String>,
}

impl Successive {
    /// The first step's law `first` (nominal duration `duration`), then up to `steps` − 1 more,
    /// each `back` short of its touch, with `times`.
    #[must_use]
    pub fn new(model: Params<f64>, stair: Stair<f64>, times: StepTimes, steps: usize, first: Box<StepLaw>, duration: f64, back: f64) -> Self {
        Self { model, stair, times, steps, current: first, duration, start: 0.0, back, t: 0.0, done: Vec::new(), error: None }
    }

    /// The current step's law.
    #[must_use]
    pub fn current(&self) -> &StepLaw {
        &self.current
    }

    fn record(&self, on_the_face: bool) -> StepRecord {
        let law = &self.current;
        let entered = law.entered().map(|e| e.map(|t| t + self.start));
        let transfer = law.law.next().active();
        let balance = &transfer.balance().0;
        StepRecord { start: self.start, entered, progress: law.progress(), hand_overs: (balance.hand_overs(), balance.after.hand_overs()), on_the_face, transfer: transfer.phase(), relands: transfer.relands() }
    }

    /// The steps left for the next (each on its face), then the current one, whose
    /// `on_the_face` is `last_on_the_face`.
    #[must_use]
    pub fn records(&self, last_on_the_face: bool) -> Vec<StepRecord> {
        let mut all = self.done.clone();
        all.push(self.record(last_on_the_face));
        all
    }
}

impl Law<f64> for Successive {
    fn step(&mut self, estimate: &State<f64>, reference: &sb_control::Reference<f64>) -> sb_control::Command<f64> {
        let h = sb_control::design::SAMPLE_TIME;
        let held = self.t - self.start >= self.duration - 0.5 * h && self.current.progress() == (Progress::Running { phase: (PHASES - 1) as u8 });
        if held && self.done.len() + 1 < self.steps && self.error.is_none() {
            match maneuver_from(&self.model, &self.stair, Start::Estimate { x: *estimate, back: self.back }, self.times, Sensing::Ideal) {
                Ok(m) => {
                    self.done.push(self.record(true));
                    self.current = m.law;
                    self.duration = m.duration;
                    self.start = self.t;
                }
                Err(e) => self.error = Some(e),
            }
        }
        self.t += h;
        self.current.step(estimate, reference)
    }

    fn tracking(&self, reference: &sb_control::Reference<f64>) -> sb_control::Reference<f64> {
        self.current.tracking(reference)
    }

    fn anchor(&mut self) -> Option<State<f64>> {
        self.current.anchor()
    }

    fn rehome(&mut self) -> Option<f64> {
        self.current.rehome()
    }

    fn support(&self) -> sb_control::Support {
        self.current.support()
    }
}

/// A staircase flight.
pub struct StairsFlight {
    /// The run (p_S and the energy in the first step's frame).
    pub run: Run,
    /// Each step begun.
    pub steps: Vec<StepRecord>,
    /// The steps that ended on their top face.
    pub completed: usize,
    /// The first step's plan (every step's).
    pub plan: sb_control::planner::Plan,
    /// The face perch each step ends at.
    pub face: sb_model::Equilibrium<f64>,
    /// Why a next step's law could not be made, if it could not.
    pub error: Option<String>,
}

/// Flies `steps` successive steps (module docs) of `stair`, the law made for `model`, the plant
/// with parameters `flown`, from `back` short of the first touch, with `times` and `sensing`.
///
/// # Errors
/// As [`super::staircase::maneuver`]; no steps; the closed loop's settings.
#[allow(clippy::too_many_arguments)]
pub fn fly_stairs(model: &Params<f64>, flown: &Params<f64>, stair: &Stair<f64>, steps: usize, back: f64, times: StepTimes, sensing: Sensing, record: super::transfer::Recording<'_>) -> Result<StairsFlight, String> {
    if steps == 0 {
        return Err("at least one step".to_string());
    }
    let mut m = maneuver_from(model, stair, Start::Rest { back }, times, sensing)?;
    let back_next = next_back(model, stair, m.pose.alpha)?;
    // The later steps' nominal duration: the first's with the longer drive.
    let later = m.duration - drive_time(back, false) + drive_time(back_next, true);
    let duration = m.duration + later * (steps - 1) as f64;
    let (instants, bytes) = crate::scenario::kept_size(duration);
    if record.retention == crate::trace::Retention::All && !(bytes <= crate::scenario::MAX_TRACE_BYTES as f64) {
        return Err(format!("a {duration:.4e} s flight would keep {instants:.3e} control instants in memory, above the bound of {} GiB: shorter times", crate::scenario::MAX_TRACE_BYTES >> 30));
    }
    let mut plant = step_plant(*flown, stair);
    plant.terrain.period = (steps > 1).then_some((stair.run, stair.rise));
    // The contact leaves the run by design: no "left the tread".
    let limits = FallLimits { tread_margin: f64::INFINITY, ..Default::default() };
    let loop_settings = LoopSettings { duration, sensing, limits, retention: record.retention, scene: record.scene, ..Default::default() };
    let contacts = super::floor_perch::perched_contacts(Contacts::stuck());
    let h = super::FloatingHybrid::from_state(&plant, &m.z0, &m.zd0, contacts, loop_settings.tolerances).map_err(|e| e.to_string())?;
    let perch = sb_control::Reference::from(m.pose.edge);
    let mut quiet = |_: f64| {};
    let progress = match record.progress {
        Some(p) => p,
        None => &mut quiet,
    };
    let plan = m.plan;
    let first_duration = m.duration;
    let mut law = Successive::new(*model, *stair, times, steps, m.law, first_duration, back_next);
    let estimator = m.filters.as_mut().map(|f| f as &mut dyn sb_control::Estimator<f64>);
    let run = run_flown(h, &mut law, estimator, &mut |_| Ok(perch), &loop_settings, progress, record.sink).map_err(|e| e.to_string())?;
    let face = m.arc.face_perch()?.equilibrium;
    // On the face perch: each step left for the next at the instant of the switch, the last at
    // the run's end.
    let tr = &run.trace;
    let at_face = |t: f64| tr.t.iter().position(|&s| s >= t - 1e-9).or(tr.t.len().checked_sub(1)).is_some_and(|i| at_face_perch(&tr.q[i], &face));
    let last_ok = run.end.completed() && law.current().progress() == (Progress::Running { phase: (PHASES - 1) as u8 }) && at_face(f64::INFINITY);
    let mut records = law.records(last_ok);
    for k in 0..records.len() - 1 {
        let switch = records[k + 1].start;
        records[k].on_the_face = at_face(switch);
    }
    let completed = records.iter().filter(|r| r.on_the_face).count();
    Ok(StairsFlight { run, steps: records, completed, plan, face, error: law.error.clone() })
}
