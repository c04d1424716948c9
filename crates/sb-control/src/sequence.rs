//! A maneuver as explicit phases, watched (issue 16): the staircase's climb → arc → top as one
//! law with its phase, each phase's deadline, and a safe state with its reason.
//!
//! **Phases and their entry conditions.** The phases are the laws of a hand-over chain
//! ([`crate::handover::HandOver`], nested), numbered in order ([`Phased`]): for
//! `HandOver(edge, HandOver(arc, top))` the climb 0, the arc 1, the top 2. A phase is entered
//! when the chain hands over to its law, i.e. on the estimate's sprocket angle φ̂ passing the
//! hand-over's angle (the sensors alone: the encoders and the filter). The chain may hand back
//! (the idler rolling back over a hand-over's angle); the phase follows it. The whole step
//! (`sb_sim::floating::staircase`) puts the approach and the transfer in front:
//! [`crate::approach::Approach`]'s drive is phase 0 (left at the touch seen from the sprocket's
//! rate), [`crate::transfer::Transfer`]'s swing and unloading the next two (left at θ₁ on the
//! chassis encoder, at the belt's travel on the tread-shaft encoder), the edge controller's
//! phases after; a [`crate::nearest::Nearest`] family is its active member's.
//!
//! **Timeouts.** Phase k must be left (a later phase entered) by `deadlines[k]` \[s\] after the
//! maneuver's start (the planned end of its move plus a margin); the last phase has no
//! deadline (it holds the robot where the maneuver ends). A phase overdue is a stall: the robot
//! is not where the plan says.
//!
//! **Safe state** ([`Progress::Safe`], u = 0, with its [`Abort`] reason, and it stays there): a
//! non-finite estimate or reference, a tracking error |α̂ − α*| or |θ̂ − θ*| beyond `max_error`
//! \[rad\] (against the reference the law tracks, [`Law::tracking`]), a phase's own law giving
//! up ([`Phased::gave_up`]), or a phase past its deadline. u = 0 is the motors off: for a
//! robot balanced on an edge that is a controlled stop, not a recovery; the reason is what the
//! log and the firmware's supervisor need.
//!
//! No allocation, no panic path; `f32` or `f64`.

use crate::approach::{Approach, ApproachPhase};
use crate::controller::{Command, Controller, Law};
use crate::nearest::Nearest;
use crate::transfer::{Phase as TransferPhase, Transfer};
use crate::estimator::Support;
use crate::handover::{Bumpless, HandOver, OnSupport, Side};
use crate::trajectory::Reference;
use sb_model::{Real, State};

/// A law made of numbered phases: the index of the one that runs now.
pub trait Phased {
    /// How many phases the law has.
    const PHASES: u8;
    /// The phase running now, in 0..PHASES (once the law gave up, the one it gave up in).
    fn phase(&self) -> u8;
    /// Whether the law stopped itself in its own safe state (u = 0 with its own reason, e.g.
    /// the transfer's [`crate::transfer::Phase::Safe`]). Default: never.
    fn gave_up(&self) -> bool {
        false
    }
}

impl<T: Real, const N: usize> Phased for Controller<T, N> {
    const PHASES: u8 = 1;
    fn phase(&self) -> u8 {
        0
    }
}

impl<L: Phased> Phased for OnSupport<L> {
    const PHASES: u8 = L::PHASES;
    fn phase(&self) -> u8 {
        self.law.phase()
    }
}

impl<T: Real, A: Bumpless<T> + Phased, B: Bumpless<T> + Phased> Phased for HandOver<T, A, B> {
    const PHASES: u8 = A::PHASES + B::PHASES;
    fn phase(&self) -> u8 {
        match self.side() {
            Side::Before => self.before.phase(),
            Side::After => A::PHASES + self.after.phase(),
        }
    }
}

/// The approach's drive is phase 0, the next law's phases follow.
impl<T: Real, F: Law<T>, N: Law<T> + Phased, D: FnMut(T) -> Reference<T>> Phased for Approach<T, F, N, D> {
    const PHASES: u8 = 1 + N::PHASES;
    fn phase(&self) -> u8 {
        match Approach::phase(self) {
            ApproachPhase::Handed => 1 + self.next().phase(),
            ApproachPhase::Driving | ApproachPhase::Safe(_) => 0,
        }
    }
    fn gave_up(&self) -> bool {
        match Approach::phase(self) {
            ApproachPhase::Handed => self.next().gave_up(),
            ApproachPhase::Driving => false,
            ApproachPhase::Safe(_) => true,
        }
    }
}

/// The family member that runs (before the first step, the default one).
impl<T: Real, L: Law<T> + Phased, const M: usize> Phased for Nearest<T, L, M> {
    const PHASES: u8 = L::PHASES;
    fn phase(&self) -> u8 {
        self.active().phase()
    }
    fn gave_up(&self) -> bool {
        self.active().gave_up()
    }
}

/// The swing 0, the unloading 1, then the edge controller's phases.
impl<T: Real, const N: usize, L: Law<T> + Phased, A: FnMut(T, &Reference<T>) -> Reference<T>> Phased for Transfer<T, N, L, A> {
    const PHASES: u8 = 2 + L::PHASES;
    fn phase(&self) -> u8 {
        match self.given_up_in().unwrap_or(Transfer::phase(self)) {
            TransferPhase::Swing | TransferPhase::Safe(_) => 0,
            TransferPhase::Unload => 1,
            TransferPhase::Balance => 2 + self.balance().phase(),
        }
    }
    fn gave_up(&self) -> bool {
        matches!(Transfer::phase(self), TransferPhase::Safe(_)) || self.balance().gave_up()
    }
}

/// Why the maneuver stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Abort {
    /// The estimate or the reference had a NaN or infinite entry.
    NonFinite {
        /// The phase it happened in.
        phase: u8,
    },
    /// |α̂ − α*| or |θ̂ − θ*| exceeded the limit.
    Tracking {
        /// The phase it happened in.
        phase: u8,
        /// The larger of the two errors \[rad\].
        error: f64,
    },
    /// The phase's own law gave up ([`Phased::gave_up`]; its reason is the law's, e.g. the
    /// transfer's [`crate::transfer::Abort`]).
    Law {
        /// The phase it gave up in.
        phase: u8,
    },
    /// The phase was not left by its deadline.
    Timeout {
        /// The overdue phase.
        phase: u8,
        /// When \[s\] since the start.
        t: f64,
    },
}

/// Where the maneuver is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Progress {
    /// Running phase `phase`.
    Running {
        /// The phase.
        phase: u8,
    },
    /// Stopped: u = 0 from here on.
    Safe(Abort),
}

/// The limits a [`Sequence`] watches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Watch<T: Real, const P: usize> {
    /// Control period \[s\].
    pub h: T,
    /// Time since the start \[s\] by which each phase must have been left (the last entry is
    /// not used: the last phase has no deadline), each pushed back by the time lost in
    /// hand-backs: a phase re-entered from a later one (the climb handing back to the arc's
    /// predecessor, the transfer's unloading after the idler landed again) adds the time since
    /// it was last left.
    pub deadlines: [T; P],
    /// Largest |α̂ − α*| and |θ̂ − θ*| \[rad\].
    pub max_error: T,
}

/// A settings value was not finite or not positive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InvalidWatch;

impl core::fmt::Display for InvalidWatch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("a watch needs a positive period, positive deadlines and a positive error limit, all finite")
    }
}

impl core::error::Error for InvalidWatch {}

/// The phased law `law` (P phases) watched (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sequence<T: Real, L, const P: usize> {
    /// The phased law.
    pub law: L,
    watch: Watch<T, P>,
    /// Steps taken (time = steps · h, not a running sum).
    steps: u32,
    progress: Progress,
    entered: [Option<T>; P],
    /// When each phase was last left \[s\].
    left: [Option<T>; P],
    /// Time lost in hand-backs \[s\] ([`Watch::deadlines`]).
    lost: T,
}

impl<T: Real, L: Law<T> + Phased, const P: usize> Sequence<T, L, P> {
    /// Watches `law` with `watch`.
    ///
    /// # Errors
    /// [`InvalidWatch`] for a non-finite or non-positive period, deadline or error limit, or a
    /// law whose phase count is not P.
    pub fn new(law: L, watch: Watch<T, P>) -> Result<Self, InvalidWatch> {
        let positive = |v: T| v.finite() && v > T::zero();
        if usize::from(L::PHASES) != P || !positive(watch.h) || !positive(watch.max_error) || !watch.deadlines.iter().all(|&d| positive(d)) {
            return Err(InvalidWatch);
        }
        let phase = law.phase();
        let mut entered = [None; P];
        entered[usize::from(phase)] = Some(T::zero());
        Ok(Self { law, watch, steps: 0, progress: Progress::Running { phase }, entered, left: [None; P], lost: T::zero() })
    }

    /// Where the maneuver is.
    #[must_use]
    pub fn progress(&self) -> Progress {
        self.progress
    }

    /// When each phase was first entered \[s\] since the start (`None`: not yet).
    #[must_use]
    pub fn entered(&self) -> [Option<T>; P] {
        self.entered
    }

    fn stop(&mut self, why: Abort) -> Command<T> {
        self.progress = Progress::Safe(why);
        Command::safe()
    }
}

impl<T: Real, L: Law<T> + Phased, const P: usize> Law<T> for Sequence<T, L, P> {
    fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T> {
        let Progress::Running { phase } = self.progress else {
            return Command::safe();
        };
        if !estimate.iter().all(|v| v.finite()) || !reference.is_finite() {
            return self.stop(Abort::NonFinite { phase });
        }
        // Against the reference the law tracks (the loop's, or the one a phase makes itself: the
        // approach's drive, the transfer's swing and climb), as of its last step.
        let tracked = self.law.tracking(reference);
        let error = (estimate[1] - tracked.x[1]).abs().max((estimate[2] - tracked.x[2]).abs());
        if error > self.watch.max_error {
            return self.stop(Abort::Tracking { phase, error: error.to_f64() });
        }
        let c = self.law.step(estimate, reference);
        let now = self.law.phase();
        let t_step = T::lit(f64::from(self.steps)) * self.watch.h;
        if self.entered[usize::from(now)].is_none() {
            self.entered[usize::from(now)] = Some(t_step);
        }
        if now != phase {
            // Handed back: the time since `now` was last left is lost.
            if let Some(left) = self.left[usize::from(now)].filter(|_| now < phase) {
                self.lost += t_step - left;
            }
            self.left[usize::from(phase)] = Some(t_step);
        }
        self.steps = self.steps.saturating_add(1);
        let t = T::lit(f64::from(self.steps)) * self.watch.h;
        if self.law.gave_up() {
            return self.stop(Abort::Law { phase: now });
        }
        // A phase is done once a later one was entered; the one running now must not be
        // overdue (the last has no deadline).
        let last = P - 1;
        if usize::from(now) < last && t > self.watch.deadlines[usize::from(now)] + self.lost {
            return self.stop(Abort::Timeout { phase: now, t: t.to_f64() });
        }
        self.progress = Progress::Running { phase: now };
        c
    }

    fn tracking(&self, reference: &Reference<T>) -> Reference<T> {
        self.law.tracking(reference)
    }

    fn anchor(&mut self) -> Option<State<T>> {
        self.law.anchor()
    }

    fn rehome(&mut self) -> Option<T> {
        self.law.rehome()
    }

    fn support(&self) -> Support {
        self.law.support()
    }
}
