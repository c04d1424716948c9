//! A maneuver as explicit phases, watched (issue 16): the staircase's climb → arc → top as one
//! law with its phase, each phase's deadline, and a safe state with its reason.
//!
//! **Phases and their entry conditions.** The phases are the laws of a hand-over chain
//! ([`crate::handover::HandOver`], nested), numbered in order ([`Phased`]): for
//! `HandOver(edge, HandOver(arc, top))` the climb 0, the arc 1, the top 2. A phase is entered
//! when the chain hands over to its law, i.e. on the estimate's sprocket angle φ̂ passing the
//! hand-over's angle (the sensors alone: the encoders and the filter). The chain may hand back
//! (the idler rolling back over a hand-over's angle); the phase follows it.
//!
//! **Timeouts.** Phase k must be left (a later phase entered) by `deadlines[k]` \[s\] after the
//! maneuver's start (the planned end of its move plus a margin); the last phase has no
//! deadline (it holds the robot where the maneuver ends). A phase overdue is a stall: the robot
//! is not where the plan says.
//!
//! **Safe state** ([`Progress::Safe`], u = 0, with its [`Abort`] reason, and it stays there): a
//! non-finite estimate or reference, a tracking error |α̂ − α*| or |θ̂ − θ*| beyond `max_error`
//! \[rad\], or a phase past its deadline. u = 0 is the motors off: for a robot balanced on an edge
//! that is a controlled stop, not a recovery; the reason is what the log and the firmware's
//! supervisor need.
//!
//! No allocation, no panic path; `f32` or `f64`.

use crate::controller::{Command, Controller, Law};
use crate::estimator::Support;
use crate::handover::{Bumpless, HandOver, OnSupport, Side};
use crate::trajectory::Reference;
use sb_model::{Real, State};

/// A law made of numbered phases: the index of the one that runs now.
pub trait Phased {
    /// How many phases the law has.
    const PHASES: u8;
    /// The phase running now, in 0..PHASES.
    fn phase(&self) -> u8;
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
    /// not used: the last phase has no deadline).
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
        Ok(Self { law, watch, steps: 0, progress: Progress::Running { phase }, entered })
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
        let error = (estimate[1] - reference.x[1]).abs().max((estimate[2] - reference.x[2]).abs());
        if error > self.watch.max_error {
            return self.stop(Abort::Tracking { phase, error: error.to_f64() });
        }
        let c = self.law.step(estimate, reference);
        let now = self.law.phase();
        let t_step = T::lit(f64::from(self.steps)) * self.watch.h;
        if self.entered[usize::from(now)].is_none() {
            self.entered[usize::from(now)] = Some(t_step);
        }
        self.steps = self.steps.saturating_add(1);
        let t = T::lit(f64::from(self.steps)) * self.watch.h;
        // A phase is done once a later one was entered; the one running now must not be
        // overdue (the last has no deadline).
        let last = P - 1;
        if usize::from(now) < last && t > self.watch.deadlines[usize::from(now)] {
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

    fn support(&self) -> Support {
        self.law.support()
    }
}
