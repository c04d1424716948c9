//! The approach (issue 16, the sequence's first phase, §I): perched on the floor on the idler,
//! the robot drives toward the step along a reference until its tread run touches the edge,
//! then the next law (the floor → edge transfer, [`crate::transfer`]) takes over from its start.
//!
//! **The touch, from the sensors alone.** While the robot drives, the belt rolls on the floor
//! and the sprocket's rate φ̇ follows the commanded φ̇*. When the run meets the edge the robot is
//! held on two contacts and φ̇ stops: the touch is declared when |φ̇̂| stays below
//! `ratio`·|φ̇*| for `confirm` consecutive steps while |φ̇*| ≥ `min_rate` and the estimate is
//! behind the drive's reference ((φ* − φ̂) sgn φ̇* > 0: a held robot falls behind, one slowing
//! after a surge is ahead) and the floor law's last u₁ pushes toward the step by `min_push`
//! (u₁ sgn φ̇* ≥ `min_push`: a robot stopped short of the edge by its own treads' stiction under a
//! weak command is not held by the edge), and only once it has rolled at the pace (φ̇̂ at least
//! (1 − `ratio`)·|φ̇*| in φ̇*'s direction for `arm` consecutive steps, since the drive's rate
//! was last under `min_rate`): neither the start from rest nor a sluggish acceleration counts,
//! after a stop on the way either. The hand-over must be prompt: under the floor
//! controller, still driving, a gripping belt pressed on the edge climbs it.
//!
//! With the modelled sensors the floor perch's speed wanders ±120 % of a 1 cm/s pace
//! (φ̇ −0.04 to −0.41 rad/s against −0.152), so a rate test alone fires early: over seeds 1–20
//! (`examples/approach_rates.rs`, 3 cm back) no run held without the "behind" condition and
//! 6 with it (`ratio` 1/3, `confirm` 3, `arm` 20), 9 of the 14 failures early hand-overs; with
//! `ratio` 0.2 and `confirm` 5 (a held robot's estimate stays under 0.03 rad/s of the
//! commanded 0.152) none of seeds 1–20 hands over early, and the failures left tip in the
//! transfer after the hand-over.
//!
//! **Phases.** [`ApproachPhase::Driving`] (the floor law on the drive reference) →
//! [`ApproachPhase::Handed`] (the next law, every step from the hand-over's on, with the loop's
//! reference); [`ApproachPhase::Safe`] (u = 0) when no touch comes within `timeout` s or the
//! estimate is not finite. No allocation, `f32` or `f64`.

use crate::controller::{Command, Law};
use crate::estimator::Support;
use crate::trajectory::Reference;
use sb_model::{Real, State};

/// Settings of the approach and its touch test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproachSettings<T: Real> {
    /// Control period \[s\].
    pub h: T,
    /// Commanded sprocket rate below which the touch test is off \[rad/s\].
    pub min_rate: T,
    /// The measured rate's fraction of the commanded one that counts as stopped.
    pub ratio: T,
    /// Consecutive stopped steps that declare the touch.
    pub confirm: u32,
    /// Consecutive steps rolling at the pace that arm the test.
    pub arm: u32,
    /// Longest drive before giving up \[s\].
    pub timeout: T,
    /// The floor law's last u₁ must push toward the step by at least this, u₁ sgn φ̇* ≥
    /// `min_push`, for a stop to count as the touch (≤ 0: any): the robot is held by the edge,
    /// not by its own treads' stiction short of it.
    pub min_push: T,
}

/// Why the approach gave up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ApproachAbort {
    /// No touch within the timeout.
    Timeout,
    /// A non-finite estimate.
    NonFinite,
}

/// Where the approach is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ApproachPhase {
    /// Driving on the floor toward the step.
    Driving,
    /// The touch was seen; the next law runs.
    Handed,
    /// Motors off, with the reason.
    Safe(ApproachAbort),
}

/// The approach law around the floor law `F` and the next law `N`; `D` gives the drive's
/// reference at the time since the start \[s\].
#[derive(Clone, Copy)]
pub struct Approach<T: Real, F, N, D> {
    floor: F,
    next: N,
    drive: D,
    settings: ApproachSettings<T>,
    phase: ApproachPhase,
    tau: T,
    stopped: u32,
    /// Consecutive steps rolling at the pace, and whether that has happened (the test armed).
    rolling: u32,
    armed: bool,
    /// The drive's reference of the last step (of τ = 0 before the first).
    last: Reference<T>,
    /// Time of the hand-over since the start \[s\].
    handed_at: Option<T>,
    /// The floor law's last u₁.
    push: T,
}

impl<T: Real, F: Law<T>, N: Law<T>, D: FnMut(T) -> Reference<T>> Approach<T, F, N, D> {
    /// Starts driving.
    #[must_use]
    pub fn new(floor: F, next: N, mut drive: D, settings: ApproachSettings<T>) -> Self {
        // Tracked from the start: the state estimator's first correction is relative to it (a
        // filter's deviation taken from another reference would jump at the first step).
        let last = drive(T::zero());
        Self {
            floor,
            next,
            drive,
            settings,
            phase: ApproachPhase::Driving,
            tau: T::zero(),
            stopped: 0,
            rolling: 0,
            armed: false,
            last,
            handed_at: None,
            push: T::zero(),
        }
    }

    /// The phase now.
    #[must_use]
    pub fn phase(&self) -> ApproachPhase {
        self.phase
    }

    /// The next law (the transfer), to read its own phase.
    #[must_use]
    pub fn next(&self) -> &N {
        &self.next
    }

    /// When the touch was declared, in time since the start \[s\] (`None` before).
    #[must_use]
    pub fn handed_at(&self) -> Option<T> {
        self.handed_at
    }
}

impl<T: Real, F: Law<T>, N: Law<T>, D: FnMut(T) -> Reference<T>> Law<T> for Approach<T, F, N, D> {
    fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T> {
        match self.phase {
            ApproachPhase::Safe(_) => return Command::safe(),
            ApproachPhase::Handed => return self.next.step(estimate, reference),
            ApproachPhase::Driving => {}
        }
        if !estimate.iter().all(|v| v.finite()) {
            self.phase = ApproachPhase::Safe(ApproachAbort::NonFinite);
            return Command::safe();
        }
        let st = self.settings;
        let r = (self.drive)(self.tau);
        let (commanded, measured) = (r.x[3], estimate[3]);
        let driven = commanded.abs() >= st.min_rate;
        // Armed once the robot has rolled at the pace (a sluggish start is not a touch).
        let rolling =
            driven && measured * commanded.signum() >= (T::one() - st.ratio) * commanded.abs();
        self.rolling = if rolling {
            self.rolling.saturating_add(1)
        } else {
            0
        };
        if self.rolling >= st.arm {
            self.armed = true;
        }
        // A drive that stops (|φ̇*| under `min_rate`) and starts again arms anew.
        if !driven {
            self.armed = false;
        }
        let behind = (r.x[0] - estimate[0]) * commanded.signum() > T::zero();
        let pushing = st.min_push <= T::zero() || self.push * commanded.signum() >= st.min_push;
        let stopped = self.armed && driven && behind && pushing && measured.abs() < st.ratio * commanded.abs();
        self.stopped = if stopped { self.stopped + 1 } else { 0 };
        if self.stopped >= st.confirm {
            self.phase = ApproachPhase::Handed;
            self.handed_at = Some(self.tau);
            return self.next.step(estimate, reference);
        }
        if self.tau >= st.timeout {
            self.phase = ApproachPhase::Safe(ApproachAbort::Timeout);
            return Command::safe();
        }
        self.last = r;
        self.tau += st.h;
        let command = self.floor.step(estimate, &r);
        self.push = command.u[0];
        command
    }

    /// The drive's reference while driving, the next law's after.
    fn tracking(&self, reference: &Reference<T>) -> Reference<T> {
        if self.phase == ApproachPhase::Handed { self.next.tracking(reference) } else { self.last }
    }

    fn anchor(&mut self) -> Option<State<T>> {
        if self.phase == ApproachPhase::Handed { self.next.anchor() } else { None }
    }

    fn rehome(&mut self) -> Option<T> {
        if self.phase == ApproachPhase::Handed { self.next.rehome() } else { None }
    }

    /// The floor until the hand-over (and in the safe state, still perched), the next law's
    /// after.
    fn support(&self) -> Support {
        if self.phase == ApproachPhase::Handed {
            self.next.support()
        } else {
            Support::Floor
        }
    }
}
