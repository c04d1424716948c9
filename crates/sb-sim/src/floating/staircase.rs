//! One step of the staircase, the whole maneuver (issue 16): perched on the idler on the floor,
//! the approach to the step, the floor → edge transfer, the planned climb of the edge, the
//! idler's arc over the edge onto the top face, the face perch. One law, watched as six
//! phases ([`sb_control::sequence`]):
//!
//! | phase | law | entered when |
//! |---|---|---|
//! | 0 drive | the floor perch's ([`super::transfer::floor_controller`]) | the start |
//! | 1 swing | the transfer's ([`sb_control::transfer`]) | the touch, seen from the sprocket's rate ([`sb_control::approach`]) |
//! | 2 unload | the transfer's | the chassis at θ₁ (chassis encoder) |
//! | 3 climb | the edge controller along the planned path | the belt's travel: the idler lifted |
//! | 4 arc | the arc perches' ([`super::step::ArcMove`]) | φ̂ past the run's end |
//! | 5 top | the top law | φ̂ past ψ = 10° on the arc |
//!
//! The climb hands back to the unloading when the idler lands on the floor again (the re-land
//! guard, below), and the arc back to the climb on the hysteresis of φ̂; a hand-back pushes the
//! deadlines back by the time lost ([`sb_control::sequence::Watch::deadlines`]).
//!
//! Every entry is decided from the sensors (encoders, the filter); each phase but the last has
//! a deadline, the tracking error a limit, and a phase's own law may give up (the approach's
//! timeout, the transfer's); any of them ends in the safe state with its reason.
//!
//! **The climb's path** is the planner's ([`sb_control::planner`]), started where the transfer
//! hands over — the far end on the floor at the touch's α, [`PlanSettings::start_alpha`] — and
//! ended at the run's end at α* ≥ [`END_ALPHA_MIN_DEG`], where the arc starts
//! ([`PlanSettings::end_alpha_min`]). After the hand-over the references run on the transfer's
//! clock: the path in [`StepTimes::climb`] s, a hold at the run's end, the arc's move.
//!
//! **The touch's α** ([`TOUCH_ALPHA_DEG`], 162°). The floor perch on the idler needs sin θ₀ =
//! (m ℓ − m_T L_T) sin α / (m_C L_C) < 1, α > 157.6° for the σ_S = 8 robot, and at 160° the
//! approach tips on it; at 164° the transfer tips in the swing on this plant. From 162° the
//! planner's slope limit (2 rad/m) reaches the run's end at 151° (worst margin 0.467), the
//! arc's start at ψ₀ = 61°.
//!
//! **The stair's edge grips**: at the touch the run's normal leans 72° from vertical and
//! perching there needs μ ≥ |cot α| = 3.1; the plant's edge is the paper's rolling one
//! ([`MU_EDGE`]). The treads' friction is eq (2)'s with the robot's own normal-force law (the
//! tests fly [`sb_model::params::NormalForce::Static`], as the arc's); the climb's compensator
//! is the paper's balance one (a_S 0.06, `FrictionCompensator::paper`).
//!
//! **Measured** (`crates/sb-sim/tests/staircase_step.rs`, σ_S = 8, 2 cm short of the touch):
//! with ideal sensors the step completes, each phase entered once and in order, the run ending
//! at the face perch. With the modelled sensors: 8 of seeds 1–10, 51 of 1–100
//! (`switchblade stairs --param sigma_S=8 --seeds 1-100`; 3 of 10 before φ was re-homed at the
//! touch, the re-land guard and the eased hand-over and start below; the chaos of the hand-over
//! reshuffles which seeds pass at any rounding change). **The eased hand-over**
//! ([`HANDOVER_BLEND`], `TransferSettings::blend`): the climb's command eases in from the
//! unloading's over 0.2 s (without it 22 of 1–100, with it 40). **The eased start**
//! ([`START_EASE`]): a touch at another α than the plan's (the family member nearest α̂) starts
//! the climb's reference at its own two-contact pose and eases it onto the plan over 5 s (40 →
//! 51 of 100; three steps 1 → 18 of 100). **The re-land guard**
//! ([`reland_guard`], [`sb_control::transfer::Reland`]): the idler's clearance read from the
//! estimate (its slopes in φ and α at the two-contact pose, [`idler_clearance`]); under
//! [`RELAND_BELOW`] within [`RELAND_WINDOW`] of a hand-over the transfer goes back to its
//! unloading (θ held by the chassis encoder) and lifts again, at most [`RELAND_RETRIES`] times,
//! the sequence's deadline on the unloading stopping it too. Of seeds 1–100 with the eased
//! hand-over (before the eased start), 13 fell under the law, 45 stopped in the safe state on
//! both contacts (13 of those tipped later with the motors off), 40 completed. Before the eased hand-over, of seeds 1–50, 5
//! fell under the law (39 without the guard either), 34 stopped in the safe state, 11 completed
//! (11 without the guard too: the landings are the guard's to survive, not to prevent). Before the
//! guard, 14 of the 17 failures of seeds 1–20 are one mechanism: the balance at w_S(α) has no clearance below
//! it, and 0.5–1.5 s after the hand-over the belt swings back and the idler lands on the floor
//! again, where the edge controller, on the edge's model, drives the chassis back (u₂ = −1) and
//! tips the robot before the sequence's tracking limit sees it (the estimate diverges with the
//! model). The others: one tipped in the approach, two in the swing. With the IMU noiseless 10 of
//! 10 completed, at 0.3 of its noise 3 of 10. The landings are the edge controller's to avoid,
//! not the guard's: the path starts at the two-contact pose, zero clearance, the balance there
//! holds w to 1.6 mm RMS with the modelled sensors (the edge model's traverse at 162°), and the
//! paper's compensator, a_S / sin α = 0.19 where the belt's Coulomb friction is 0.03 (static
//! normal force), drives a period-2 belt oscillation (RMS φ̇ 0.34 rad/s ideal, 0.62 modelled;
//! 0.04 and 0.20 without it). Tried with the guard off, seeds 1–50 (baseline 11): the
//! compensator's line 3× less steep (10), a_S 0.01–0.03 (9–12), chassis compensation a_T
//! 0.02–0.1 (3–5), a_S sized for the static friction with a_T (2–7), a direction feed-forward
//! instead (0–5), the climb's reference lifted 2–7 mm off the floor over 0.5–3 s (0: θ* moves
//! 2.6° a cm of w there), climbs of 10–40 s (3–10), approaches of 1–5 cm (2–8), no anchor at
//! the hand-over (0); with the guard, α on two contacts from the belt and the contacts'
//! geometry instead of the table's (11 against 12).
//!
//! Against the transfer scenario's own flight (`floating::transfer::fly_transfer`, the lift 2 cm
//! in 2 s then a hold, the gain and the filter at the lifted perch) on this plant, seeds 1–10:
//! from the touch at rest 6 of 10 hold at 162°, 10 of 10 at 164°; after the 2 cm approach 5 and
//! 6. So the approach (the floor perch's filter handing to the edge's at the touch, the family
//! member picked on α̂) costs the transfer as much as the touch's α does, and the climb started
//! at once from the touch (no lift) costs the rest. Tried here and not kept (seeds 1–10): the
//! 2 cm lift first (1 of 10), the climb's filters at a tenth of the process noise (0), both (1).
//! With the edge controller's first step from the pose the contacts held instead of the
//! estimate (tried, and it breaks the transfer scenario: 1 of 10 where 10 of 10 hold the lifted
//! perch, the filter's 7 mrad tilt bias on two contacts kicking the belt uphill at the
//! hand-over being what keeps the idler off the floor there): the reference rebased onto the
//! estimate, a bumpless start continuing the unloading's command, a Hermite launch from the
//! hand-over's φ, φ̇ to the lifted perch, θ₁ shifted ±0.02–0.04 rad, R_C ×3–10, other φ, φ̇
//! weights, lift-off at 0.01–0.04 rad, no unloading overshoot, the chassis PD at ω = 20, the
//! edge's friction from its normal force, a static-normal-force compensator: 0–2 of 10 each.
//! The hand-over at the touch needs a design of its own: the launch from a one-sided support.

use sb_control::handover::{Direction, HandOver, OnSupport};
use sb_control::planner::{Plan, PlanSettings, plan};
use sb_control::sequence::{Progress, Sequence, Watch};
use sb_control::transfer::{Phase, Transfer};
use sb_control::{Controller, ControllerSettings, DesignSettings, FrictionCompensator, NormRule, Reference, schedule};
use sb_model::{Params, Stair};

use super::FloatingPlant;
use super::step::{ArcMove, HYSTERESIS};
use super::transfer::{ApproachStart, TABLE_POINTS, TransferPose, approach_start, floor_controller, floor_observer, transfer_family, transfer_settings, transfer_table};
use crate::closed_loop::{Run, Sensing};

/// The touch's tread angle \[deg\]: the climb starts there (the far end on the floor).
pub const TOUCH_ALPHA_DEG: f64 = 162.0;
/// The climb's end on the run's end, at least \[deg\] (the arc's start; `arc_perch.rs`).
pub const END_ALPHA_MIN_DEG: f64 = 146.0;
/// The edge's Coulomb coefficient: the paper's gripping edge.
pub const MU_EDGE: f64 = 1e6;
/// The floor law's push on the edge that a touch needs (`ApproachSettings::min_push`): a
/// robot stopped short of the edge by its treads' stiction under a weak command is not held by
/// it (the second step's approach came to rest 0.5 mm short, with u₁ 0.03 toward the step,
/// and the transfer's squeeze then spun the belt it did not hold); one pressed on it builds the
/// push in 0.1–0.2 s (u₁ 0.27 at the first step's touch).
pub const MIN_PUSH: f64 = 0.1;
/// Points of the climb's gain schedule.
pub const CLIMB_POINTS: usize = 17;
/// The phases of [`StepLaw`].
pub const PHASES: usize = 6;
/// The phases' names, by index.
pub const PHASE_NAMES: [&str; PHASES] = ["drive", "swing", "unload", "climb", "arc", "top"];

/// How long each part of the maneuver takes \[s\] (the approach's drive is the distance over its
/// speed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepTimes {
    /// The transfer's chassis swing and its unloading ramp.
    pub swing: f64,
    /// See `swing`.
    pub unload: f64,
    /// The climb along the planned path.
    pub climb: f64,
    /// The hold at the run's end.
    pub at_the_end: f64,
    /// The arc's move onto the face.
    pub arc: f64,
    /// The hold on the face at the end.
    pub on_the_face: f64,
    /// Slack on each phase's planned end before its deadline.
    pub slack: f64,
}

impl Default for StepTimes {
    /// 3 s swing, 1 s ramp (the transfer scenario's), a 20 s climb, 2 s at the end, a 30 s arc
    /// (the joined climb's), 5 s on the face, 5 s slack.
    fn default() -> Self {
        Self { swing: 3.0, unload: 1.0, climb: 20.0, at_the_end: 2.0, arc: 30.0, on_the_face: 5.0, slack: 5.0 }
    }
}

/// The step's plant for robot `p` on `stair`: the lower floor a rise below the edge, the edge
/// ([`MU_EDGE`]), its top face.
#[must_use]
pub fn step_plant(p: Params<f64>, stair: &Stair<f64>) -> FloatingPlant {
    let mut plant = FloatingPlant::new(p);
    plant.model.mu_edge = MU_EDGE;
    plant.terrain.top_face = true;
    plant.terrain.floor = Some(p.rho() - stair.rise);
    plant
}

/// The planner's settings for the step: from the touch's α to the run's end at α* ≥
/// [`END_ALPHA_MIN_DEG`], no clearance at the ends.
#[must_use]
pub fn plan_settings() -> PlanSettings {
    PlanSettings { end_clearance: 0.0, end_alpha_min: END_ALPHA_MIN_DEG.to_radians(), start_alpha: Some(TOUCH_ALPHA_DEG.to_radians()), ..PlanSettings::default() }
}

/// The law after the transfer: the climb's edge controller, then the arc law and the top law.
pub type Balance = HandOver<f64, Controller<f64, CLIMB_POINTS>, HandOver<f64, Controller<f64, 5>, OnSupport<Controller<f64, 1>>>>;
/// The references after the transfer's hand-over, on its clock.
pub type After = Box<dyn FnMut(f64, &Reference<f64>) -> Reference<f64> + Send>;
/// The approach's drive reference.
pub type Drive = Box<dyn FnMut(f64) -> Reference<f64> + Send>;
/// The whole step's law.
pub type StepLaw = Sequence<f64, sb_control::approach::Approach<f64, Controller<f64, 1>, sb_control::nearest::Nearest<f64, Transfer<f64, TABLE_POINTS, Boxed<Balance>, After>, { super::transfer::FAMILY }>, Drive>, PHASES>;

/// A law on the heap: the transfer family's 41 members each own their balance law (the
/// climb's 17-point schedule and the arc's), 4.6 kB apiece.
pub struct Boxed<L>(pub Box<L>);

impl<L: sb_control::Law<f64>> sb_control::Law<f64> for Boxed<L> {
    fn step(&mut self, estimate: &sb_model::State<f64>, reference: &Reference<f64>) -> sb_control::Command<f64> {
        self.0.step(estimate, reference)
    }
    fn tracking(&self, reference: &Reference<f64>) -> Reference<f64> {
        self.0.tracking(reference)
    }
    fn anchor(&mut self) -> Option<sb_model::State<f64>> {
        self.0.anchor()
    }
    fn rehome(&mut self) -> Option<f64> {
        self.0.rehome()
    }
    fn restart(&mut self) {
        self.0.restart();
    }
    fn support(&self) -> sb_control::Support {
        self.0.support()
    }
}

impl<L: sb_control::sequence::Phased> sb_control::sequence::Phased for Boxed<L> {
    const PHASES: u8 = L::PHASES;
    fn phase(&self) -> u8 {
        self.0.phase()
    }
    fn gave_up(&self) -> bool {
        self.0.gave_up()
    }
}

/// The step made for a robot: the plan, the transfer's pose, the arc's move, the law, the
/// filters and where the flight starts.
pub struct StepManeuver {
    /// The climb's plan.
    pub plan: Plan,
    /// The transfer's two-contact pose (the climb's start).
    pub pose: TransferPose,
    /// The arc's move from the climb's end.
    pub arc: ArcMove,
    /// The law.
    pub law: Box<StepLaw>,
    /// The filters (floor perch's, edge and arc's), with the modelled sensors and the Kalman
    /// filter.
    pub filters: Option<sb_control::PerSupport<f64, 9>>,
    /// The start: perched on the idler, `back` short of the touch, at rest.
    pub z0: sb_model::floating_base::FbCoords<f64>,
    /// See `z0`.
    pub zd0: sb_model::floating_base::FbCoords<f64>,
    /// The run's duration: the nominal maneuver and the hold on the face \[s\].
    pub duration: f64,
}

/// Where a step's maneuver starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    /// Perched on the idler at rest `back` m short of the touch: the first step.
    Rest {
        /// \[m\]
        back: f64,
    },
    /// Perched on the idler on the floor (the last step's top face) with the estimate `x`, about
    /// `back` m short of the touch: a step after the first ([`super::steps`]). The drive starts
    /// from the estimate ([`super::transfer::approach_from`]); `back` sets its deadline.
    Estimate {
        /// The estimate (φ̂, α̂, θ̂, φ̂̇, α̂̇, θ̂̇).
        x: sb_model::State<f64>,
        /// \[m\]
        back: f64,
    },
}

/// The maneuver for the robot `model` on `plant`'s stair (`stair`), `back` m short of the touch,
/// with `times`; filters when `sensing` is the modelled sensors with the Kalman filter.
///
/// # Errors
/// No plan (the planner's verdict, e.g. no path from the touch), no pose, design or filter on
/// the way.
pub fn maneuver(model: &Params<f64>, stair: &Stair<f64>, back: f64, times: StepTimes, sensing: Sensing) -> Result<StepManeuver, String> {
    maneuver_from(model, stair, Start::Rest { back }, times, sensing)
}

/// [`maneuver`] from `start`.
///
/// # Errors
/// As [`maneuver`].
pub fn maneuver_from(model: &Params<f64>, stair: &Stair<f64>, start: Start, times: StepTimes, sensing: Sensing) -> Result<StepManeuver, String> {
    let p = *model;
    let back = match start {
        Start::Rest { back } | Start::Estimate { back, .. } => back,
    };
    for (v, what) in [(times.swing, "swing"), (times.unload, "unload"), (times.climb, "climb"), (times.arc, "arc"), (times.at_the_end, "at_the_end"), (times.on_the_face, "on_the_face"), (times.slack, "slack")] {
        if !(v.is_finite() && v >= 0.0) || (v == 0.0 && !matches!(what, "at_the_end" | "on_the_face")) {
            return Err(format!("{what} must be positive and finite, got {v}"));
        }
    }
    let plant = step_plant(p, stair);
    let planned = plan(&p, stair, &plan_settings()).map_err(|e| format!("no climb of this stair: {e}"))?;
    if !planned.feasible() {
        return Err(format!("the planner finds no climb with a positive torque margin (worst {:.3})", planned.worst_margin));
    }
    let path = planned.path;
    let pose = TransferPose::new(&p, stair, path.alpha()[0])?;
    let design = DesignSettings::default();
    let (gains, _) = schedule::<f64, CLIMB_POINTS>(&p, &path, &design, NormRule::None).map_err(|e| e.to_string())?;
    let (_, climb_designs) = schedule::<f64, 5>(&p, &path, &design, NormRule::None).map_err(|e| e.to_string())?;
    // The climb's law, with the paper's balance compensator (with the joined climb's, a_S = 0,
    // the step tips within 2 s of the hand-over even with ideal sensors).
    let edge = Controller::new(gains, ControllerSettings { friction: FrictionCompensator::paper(), ..ControllerSettings::default() });
    let end = path.at(&p, 1.0).map_err(|e| e.to_string())?;
    let arc = ArcMove { plant, psi0: end.alpha - core::f64::consts::FRAC_PI_2, alpha0: end.alpha, phi0: end.phi };
    let balance: Balance = HandOver::new(edge, arc.law()?, end.phi, HYSTERESIS, Direction::Decreasing).map_err(|e| e.to_string())?;
    // Re-homed at each touch: the steps after the first start with the belt rolled on.
    let settings = sb_control::transfer::TransferSettings { rehome: true, reland: Some(reland_guard(&p, stair, &pose)), blend: HANDOVER_BLEND, ..transfer_settings(&p, times.swing, times.unload, 10.0) };
    let arc_start = times.climb + times.at_the_end;
    let arc_time = times.arc;
    let path_start = (pose.w, pose.alpha);
    let after = move |from: &TransferPose| -> After {
        let mut last: Option<Reference<f64>> = None;
        // The member's two-contact pose less the plan's start: eased out over START_EASE.
        let (dw, da) = (from.w - path_start.0, from.alpha - path_start.1);
        let ease = START_EASE;
        Box::new(move |tau: f64, r: &Reference<f64>| {
            let next = if tau < arc_start { path.reference(&p, tau.min(times.climb), times.climb).map_err(|e| e.to_string()) } else { arc.reference(tau, arc_start, arc_time) };
            let next = match next {
                Ok(on_path) if (dw != 0.0 || da != 0.0) && tau < ease.min(arc_start) && ease > 0.0 => from_the_touch(&p, &on_path, dw, da, tau, ease),
                other => other,
            };
            let next = next.unwrap_or(last.unwrap_or(*r));
            last = Some(next);
            next
        })
    };
    let family = transfer_family(&p, &pose, |at, _| Ok(Transfer::new(transfer_table::<TABLE_POINTS>(&plant, at)?, settings, Boxed(Box::new(balance)), after(at))))?;
    let rest = ApproachStart { back, ..ApproachStart::DEFAULT };
    if !(back.is_finite() && back > 0.0) {
        return Err(format!("the approach needs a positive distance, got {back} m"));
    }
    let (z0, zd0, floor, drive) = approach_start(&plant, &pose, rest)?;
    let (floor, drive) = match start {
        Start::Rest { .. } => (floor, Box::new(drive) as Drive),
        Start::Estimate { x, .. } => {
            let (floor, drive) = super::transfer::approach_from(&plant, &pose, &x, back, rest.speed)?;
            (floor, Box::new(drive) as Drive)
        }
    };
    let drive_time = drive_time(back, matches!(start, Start::Estimate { .. }));
    // The touch comes about half a second before the drive's nominal end: time enough for a
    // longer approach than the settings' 10 s.
    let timeout = (drive_time + times.slack).max(rest.settings.timeout);
    let approach = sb_control::approach::Approach::new(floor_controller(&floor)?, family, drive, sb_control::approach::ApproachSettings { h: settings.h, timeout, min_push: MIN_PUSH, ..rest.settings });
    // Deadlines from the start: each phase's planned end plus the slack.
    let handed = drive_time + times.swing + times.unload;
    let climbed = handed + arc_start;
    let s = times.slack;
    let deadlines = [drive_time + s, drive_time + times.swing + s, handed + s, climbed + 0.5 * times.arc + s, climbed + times.arc + s, climbed + times.arc + times.on_the_face];
    let watch = Watch { h: settings.h, deadlines, max_error: 0.6 };
    let law = Box::new(Sequence::new(approach, watch).map_err(|e| e.to_string())?);
    let kalman = matches!(sensing, Sensing::Models(s) if s.state_estimator == crate::sensors::StateEstimator::Kalman);
    let filters = if kalman {
        // The edge model's filters along the climb, the arc perches' past the run's end, one
        // schedule in φ* (the joined climb's); the floor perch's on the floor.
        let h = settings.h;
        let mut all: Vec<_> = climb_designs.iter().map(|d| sb_control::observer_design(&p, &d.equilibrium, h, &sb_control::ObserverSettings::default())).collect::<Result<_, _>>().map_err(|e| format!("the climb's filter: {e}"))?;
        all.extend(arc.observer_designs(h)?.into_iter().filter(|d| d.equilibrium.phi < end.phi - 1e-9));
        let all = <[_; 9]>::try_from(all).map_err(|_| "nine filter designs".to_string())?;
        let edge = sb_control::Observer::new(sb_control::ObserverSchedule::from_designs(&all, p.g()));
        Some(sb_control::PerSupport::new(edge, floor_observer(&floor, h)?, sb_control::Support::Floor))
    } else {
        None
    };
    Ok(StepManeuver { plan: planned, pose, arc, law, filters, z0, zd0, duration: climbed + times.arc + times.on_the_face })
}

/// How long a climb started from a two-contact pose off the plan's start (a touch at another α
/// than the plan's, a family member of [`super::transfer::transfer_family`]) eases its
/// reference from that pose onto the plan \[s\]. The later steps arrive off the plan's start
/// (seed 1's second touch at 161.4°: the climb's reference jumped 0.6° in α at its hand-over).
/// Seeds 1–100, modelled sensors, three steps: 18 complete all three (1 starting on the plan:
/// step 1 41 of 100, step 2 3), one step 51 (40); eased over 2 s 11 and 40, 3 s 12 and 53, 4 s
/// 15 and 46, 6 s 13 and 51, 8 s 7 and 53.
pub const START_EASE: f64 = 5.0;

/// The climb's reference `on_path` moved by (Δw, Δα), the member's two-contact pose less the
/// plan's start, eased out over `ease` s (smoothstep): the equilibrium at (w* + k Δw, α* + k Δα),
/// k = 1 − s(τ / ease), with the path's rates and the offset's own in φ̇* and α̇*.
fn from_the_touch(p: &Params<f64>, on_path: &Reference<f64>, dw: f64, da: f64, tau: f64, ease: f64) -> Result<Reference<f64>, String> {
    let (e, e_dot) = sb_control::trajectory::time_law(tau, ease);
    let k = 1.0 - e;
    let w = sb_model::reduced::tread_position(p, on_path.x[0], on_path.x[1]) + dw * k;
    let eq = sb_model::equilibrium::equilibrium_at_w(p, w, on_path.x[1] + da * k).map_err(|e| e.to_string())?;
    let (w_dot, alpha_dot) = (-dw * e_dot, -da * e_dot);
    let mut x = eq.state();
    // ẇ = (r + ρ) α̇ − r φ̇ on the edge (eq 7).
    x[3] = on_path.x[3] + ((p.r() + p.rho()) * alpha_dot - w_dot) / p.r();
    x[4] = on_path.x[4] + alpha_dot;
    x[5] = on_path.x[5];
    Ok(Reference { x, u: eq.u })
}

/// The idler's clearance over the lower floor on the edge model at sprocket angle φ and tread
/// angle α \[m\]: [`Stair::far_end_clearance`] at the contact's place w by eq (7); 0 at the
/// transfer's two-contact pose.
#[must_use]
pub fn idler_clearance(p: &Params<f64>, stair: &Stair<f64>, phi: f64, alpha: f64) -> f64 {
    stair.far_end_clearance(p, sb_model::reduced::tread_position(p, phi, alpha), alpha)
}

/// The transfer's watch for the idler landing again ([`sb_control::transfer::Reland`]): the
/// clearance's slopes at the two-contact pose by central differences of [`idler_clearance`],
/// landed under [`RELAND_BELOW`], watched for [`RELAND_WINDOW`] after each hand-over, at most
/// [`RELAND_RETRIES`] returns.
#[must_use]
pub fn reland_guard(p: &Params<f64>, stair: &Stair<f64>, pose: &TransferPose) -> sb_control::transfer::Reland<f64> {
    let h = 1e-6;
    let c = |phi: f64, alpha: f64| idler_clearance(p, stair, phi, alpha);
    let per_phi = (c(pose.phi + h, pose.alpha) - c(pose.phi - h, pose.alpha)) / (2.0 * h);
    let per_alpha = (c(pose.phi, pose.alpha + h) - c(pose.phi, pose.alpha - h)) / (2.0 * h);
    sb_control::transfer::Reland { per_phi, per_alpha, below: RELAND_BELOW, window: RELAND_WINDOW, retries: RELAND_RETRIES, settle: RELAND_SETTLE }
}

/// How long the climb's command eases in from the unloading's at each hand-over \[s\]
/// (`TransferSettings::blend`). Seeds 1–100, one step, modelled sensors: 40 complete (23 of
/// 1–50, 17 of 51–100) against 22 at once (11, 11); 0.15 s 37, 0.25 s 37, 0.3 s 39, 0.6 s 27,
/// 1 s 10.
pub const HANDOVER_BLEND: f64 = 0.2;
/// The clearance under which the idler counts as landed again \[m\].
pub const RELAND_BELOW: f64 = 0.0002;
/// How long after each hand-over the transfer watches for a landing \[s\].
pub const RELAND_WINDOW: f64 = 5.0;
/// How long each return settles on two contacts before the ramp's end \[s\].
pub const RELAND_SETTLE: f64 = 1.0;
/// Returns to the unloading before the transfer gives up.
pub const RELAND_RETRIES: u32 = 3;

/// A flown step.
pub struct StepFlight {
    /// The run.
    pub run: Run,
    /// Where the sequence ended (its phase, or why it stopped).
    pub progress: Progress,
    /// When each phase was entered \[s\].
    pub entered: [Option<f64>; PHASES],
    /// The transfer's phase at the end (its own reason if it gave up).
    pub transfer: Phase,
    /// Whether the run completed with the robot near the face perch (α within 0.05 rad, θ within
    /// 0.1 rad), the sequence in its last phase.
    pub on_the_face: bool,
    /// The face perch the maneuver ends at.
    pub face: sb_model::Equilibrium<f64>,
    /// The hand-overs climb ↔ arc and arc ↔ top of the law that flew.
    pub hand_overs: (u32, u32),
    /// How often the idler landed again after a hand-over ([`sb_control::transfer::Reland`]).
    pub relands: u32,
    /// The climb's plan.
    pub plan: Plan,
}

/// Flies the maneuver made for `model` on a plant with parameters `flown` (the same robot, or a
/// drawn one), with `sensing`.
///
/// # Errors
/// As [`maneuver`]; the closed loop's settings.
pub fn fly_step(model: &Params<f64>, flown: &Params<f64>, stair: &Stair<f64>, back: f64, times: StepTimes, sensing: Sensing, record: super::transfer::Recording<'_>) -> Result<StepFlight, String> {
    let f = super::steps::fly_stairs(model, flown, stair, 1, back, times, sensing, record)?;
    let step = f.steps[0];
    Ok(StepFlight { run: f.run, progress: step.progress, entered: step.entered, transfer: step.transfer, on_the_face: step.on_the_face, face: f.face, hand_overs: step.hand_overs, relands: step.relands, plan: f.plan })
}

/// Whether `q` is near the face perch `face`: α within 0.05 rad, θ within 0.1 rad (with the
/// modelled sensors the filter's tilt on the face is off by 0.02–0.04).
#[must_use]
pub fn at_face_perch(q: &[f64; 4], face: &sb_model::Equilibrium<f64>) -> bool {
    (q[2] - face.alpha).abs() < 0.05 && (q[3] - face.theta).abs() < 0.1
}

/// How long a step's drive to its touch takes nominally \[s\]: `back` at the approach's pace
/// and its 1 s ease, and for a step after the first ([`Start::Estimate`]) the first drive's
/// ease out and [`super::transfer::SETTLE_TIME`]'s hold.
#[must_use]
pub fn drive_time(back: f64, after_the_first: bool) -> f64 {
    back / ApproachStart::DEFAULT.speed + 1.0 + if after_the_first { 1.0 + super::transfer::SETTLE_TIME } else { 0.0 }
}
