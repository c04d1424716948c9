//! Adaptive Dormand–Prince 5(4) integration with dense output and event location.
//!
//! The plant of §III-G ("Simulation") is "numerically integrated with a variable time step
//! Runge–Kutta method \[24\]" — \[24\] is Dormand & Prince (1980). This module is that method,
//! shaped for a hybrid system: the right-hand side is smooth between events, a contact mode and
//! a zero-order-held input are fixed during one call, and a call stops at the first zero
//! crossing of any event function so the caller can switch the mode and restart.
//!
//! Files, one concept each:
//! - this file: the API ([`Ode`], [`Integrator`], [`Outcome`]), settings ([`Tolerances`]),
//!   errors ([`ToleranceError`], [`IntegrationError`]) and counters ([`Stats`]);
//! - `tableau.rs`: the coefficients;
//! - [`dopri5`]: one adaptive step, the step-size controller and the dense output
//!   ([`Dopri5`], [`DenseOutput`]);
//! - [`events`]: sign tracking and the Illinois root finder on the dense output
//!   ([`EventFunctions`], [`EventHit`], [`Crossing`]).
//!
//! Everything is fixed-size (`SVector<f64, N>`, `[f64; E]`): no heap allocation anywhere.
//!
//! # Example
//!
//! A harmonic oscillator x'' = −ω²x stopped where x first crosses zero (t = π/(2ω)):
//!
//! ```
//! use nalgebra::{SVector, Vector2};
//! use sb_sim::integrator::{Crossing, Integrator, Outcome, Tolerances};
//!
//! let omega = 3.0;
//! // Closures need their argument types written out (`&SVector<f64, N>`).
//! let mut rhs = |_t: f64, y: &SVector<f64, 2>| Vector2::new(y[1], -omega * omega * y[0]);
//! let mut events = |_t: f64, y: &SVector<f64, 2>| [y[0]];
//! let mut integrator = Integrator::new(Tolerances::default()).unwrap();
//! let outcome = integrator
//!     .integrate_until(&mut rhs, 0.0, &Vector2::new(1.0, 0.0), 10.0, &mut events)
//!     .unwrap();
//! let Outcome::Event(hit) = outcome else { panic!("no crossing") };
//! assert_eq!((hit.index, hit.direction), (0, Crossing::Falling));
//! assert!((hit.t - core::f64::consts::PI / (2.0 * omega)).abs() < 1e-9);
//! ```

pub mod dopri5;
pub mod events;
mod tableau;

use core::fmt;
use core::ops::AddAssign;

use nalgebra::SVector;

pub use dopri5::{DenseOutput, Dopri5};
pub use events::{Crossing, EventFunctions, EventHit, NoEvents};

/// A first-order system y' = f(t, y) on Rᴺ.
///
/// Implemented for every `FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>`; a simulator struct
/// that holds the contact mode and the held input implements it directly. `&mut self` lets the
/// right-hand side keep scratch state or counters; it must still be a function of (t, y) while one
/// call of [`Integrator::integrate_until`] runs (the mode and input change only between calls).
pub trait Ode<const N: usize> {
    /// The derivative f(t, y). Returning a non-finite component makes the step fail (it is
    /// retried with a smaller step, and [`IntegrationError::NonFinite`] is reported if that does
    /// not help).
    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// f(t, y) at a node: the start of a call or the end of a step, the points where the event
    /// functions are read next. The same value as [`Ode::rhs`]; a system whose event functions
    /// share work with its right-hand side may keep that work here (the plant keeps its constraint
    /// forces). Default: [`Ode::rhs`].
    #[inline]
    fn rhs_at_node(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        self.rhs(t, y)
    }
}

impl<F, const N: usize> Ode<N> for F
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    #[inline]
    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        self(t, y)
    }
}

/// Accuracy and step-size settings, validated by [`Tolerances::validate`].
///
/// The error of a step is measured component-wise against `atol + rtol·max(|yᵢ|, |yᵢ,new|)` and
/// combined as a root mean square (see [`dopri5`]); a step is accepted when that norm is ≤ 1.
/// `rtol` and `atol` bound the *local* error; the global error after many steps is typically a
/// small multiple of them (the accuracy tests measure it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance [-]. Default `1e-9`. Must be finite and > 10·ε ≈ 2.2e-15 (below that
    /// round-off dominates the error estimate; `DOPRI5` has the same bound).
    pub rtol: f64,
    /// Absolute tolerance [units of y]. Default `1e-12`. Must be finite and > 0. One value for all
    /// components: scale the state so its components are of comparable size.
    pub atol: f64,
    /// First step size \[s\]. Default `None`: a later call of [`Integrator::integrate_until`] starts
    /// with the step the previous call proposed, the very first one with Hairer's starting-step
    /// heuristic (one extra right-hand-side evaluation). `Some(h)` forces `h` at every call
    /// (capped by `h_max` and the interval); must be finite and > 0.
    pub h_init: Option<f64>,
    /// Smallest step the controller may ask for \[s\]. Default `0` (only the round-off floor
    /// 10·ε·|t| applies). A rejected step that would need less fails with
    /// [`IntegrationError::StepSizeTooSmall`]. Must be finite, ≥ 0 and ≤ `h_max`.
    pub h_min: f64,
    /// Largest step \[s\]. Default `+∞` (unbounded). Must be > 0 (`+∞` allowed). Bound it when an
    /// event function may cross zero twice within one step (such a pair is not seen).
    pub h_max: f64,
    /// Most step attempts (accepted + rejected) in one call. Default `100_000`. Must be > 0.
    pub max_steps: usize,
    /// Width of the final bracket of an event time \[s\]. Default `1e-12`. Must be finite and > 0.
    pub event_tol: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-12,
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            event_tol: 1e-12,
        }
    }
}

impl Tolerances {
    /// The defaults with the given `rtol` and `atol`, validated.
    ///
    /// # Errors
    /// [`ToleranceError`] when either is non-finite, non-positive or `rtol` ≤ 10·ε.
    pub fn new(rtol: f64, atol: f64) -> Result<Self, ToleranceError> {
        let tol = Self {
            rtol,
            atol,
            ..Self::default()
        };
        tol.validate()?;
        Ok(tol)
    }

    /// Checks every field against the bounds documented on it.
    ///
    /// # Errors
    /// The first violated bound, as a [`ToleranceError`] naming the field.
    pub fn validate(&self) -> Result<(), ToleranceError> {
        positive_finite("rtol", self.rtol)?;
        if self.rtol <= 10.0 * f64::EPSILON {
            return Err(ToleranceError::RtolBelowRoundoff { rtol: self.rtol });
        }
        positive_finite("atol", self.atol)?;
        if let Some(h) = self.h_init {
            positive_finite("h_init", h)?;
        }
        if !self.h_min.is_finite() {
            return Err(ToleranceError::NotFinite {
                name: "h_min",
                value: self.h_min,
            });
        }
        if self.h_min < 0.0 {
            return Err(ToleranceError::NotPositive {
                name: "h_min",
                value: self.h_min,
            });
        }
        if self.h_max.is_nan() {
            return Err(ToleranceError::NotFinite {
                name: "h_max",
                value: self.h_max,
            });
        }
        if self.h_max <= 0.0 {
            return Err(ToleranceError::NotPositive {
                name: "h_max",
                value: self.h_max,
            });
        }
        if self.h_min > self.h_max {
            return Err(ToleranceError::StepBoundsInverted {
                h_min: self.h_min,
                h_max: self.h_max,
            });
        }
        if self.max_steps == 0 {
            return Err(ToleranceError::ZeroMaxSteps);
        }
        positive_finite("event_tol", self.event_tol)
    }
}

fn positive_finite(name: &'static str, value: f64) -> Result<(), ToleranceError> {
    if !value.is_finite() {
        Err(ToleranceError::NotFinite { name, value })
    } else if value <= 0.0 {
        Err(ToleranceError::NotPositive { name, value })
    } else {
        Ok(())
    }
}

/// A [`Tolerances`] field is out of its documented range.
///
/// Nothing was integrated. Handle it by correcting the named field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToleranceError {
    /// The field is NaN or infinite (for `h_max`: NaN).
    NotFinite {
        /// Field name (`rtol`, `atol`, `h_init`, `h_min`, `h_max`, `event_tol`).
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The field is zero or negative (`h_min`: negative).
    NotPositive {
        /// Field name.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// `rtol` ≤ 10·ε: the error estimate would be round-off.
    RtolBelowRoundoff {
        /// The rejected value.
        rtol: f64,
    },
    /// `h_min > h_max`.
    StepBoundsInverted {
        /// Smallest step \[s\].
        h_min: f64,
        /// Largest step \[s\].
        h_max: f64,
    },
    /// `max_steps == 0`.
    ZeroMaxSteps,
}

impl fmt::Display for ToleranceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite { name, value } => {
                write!(f, "tolerance `{name}` = {value} is not finite")
            }
            Self::NotPositive { name, value } => {
                write!(f, "tolerance `{name}` = {value} must be positive")
            }
            Self::RtolBelowRoundoff { rtol } => {
                write!(
                    f,
                    "rtol = {rtol:e} is at or below 10·ε; the error estimate would be round-off"
                )
            }
            Self::StepBoundsInverted { h_min, h_max } => {
                write!(f, "h_min = {h_min:e} s exceeds h_max = {h_max:e} s")
            }
            Self::ZeroMaxSteps => write!(f, "max_steps is 0"),
        }
    }
}

impl std::error::Error for ToleranceError {}

/// An integration could not be completed.
///
/// Each variant carries the time reached, so the caller can report where the trajectory failed;
/// nothing past that time was returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrationError {
    /// The settings were invalid (from [`Dopri5::new`]; [`Integrator::new`] reports it as a bare
    /// [`ToleranceError`]).
    InvalidTolerances(ToleranceError),
    /// `t0` or `t_end` is not finite, or `t_end < t0` (only forward integration is supported).
    InvalidInterval {
        /// Start \[s\].
        t0: f64,
        /// Requested end \[s\].
        t_end: f64,
    },
    /// The initial state, or the right-hand side at the initial point, is not finite; or every
    /// step from `t`, down to the smallest allowed step, met a non-finite derivative. Usually a
    /// modelling error (a singular mass matrix, a division by zero) at or just after `t`.
    NonFinite {
        /// Time of the last finite state \[s\].
        t: f64,
    },
    /// An event function returned NaN or ±∞.
    EventNonFinite {
        /// Index of the event function.
        index: usize,
        /// Time at which it was evaluated \[s\].
        t: f64,
    },
    /// The error test needed a step below `max(h_min, 10·ε·|t|)`: a singularity, a discontinuity
    /// the caller did not declare as an event, or a stiff mode. Lower `h_min`, loosen the
    /// tolerances, or stop at the discontinuity with an event.
    StepSizeTooSmall {
        /// Time reached \[s\].
        t: f64,
        /// The step the controller asked for \[s\].
        h: f64,
    },
    /// `max_steps` step attempts were made without reaching `t_end` or an event.
    TooManySteps {
        /// Time reached \[s\].
        t: f64,
        /// Attempts made (accepted + rejected).
        steps: usize,
    },
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidTolerances(e) => write!(f, "invalid tolerances: {e}"),
            Self::InvalidInterval { t0, t_end } => {
                write!(
                    f,
                    "invalid interval [{t0}, {t_end}]: must be finite with t_end >= t0"
                )
            }
            Self::NonFinite { t } => write!(f, "non-finite state or derivative at t = {t} s"),
            Self::EventNonFinite { index, t } => {
                write!(f, "event function {index} is not finite at t = {t} s")
            }
            Self::StepSizeTooSmall { t, h } => {
                write!(f, "step size {h:e} s too small at t = {t} s")
            }
            Self::TooManySteps { t, steps } => {
                write!(
                    f,
                    "{steps} step attempts without finishing, stopped at t = {t} s"
                )
            }
        }
    }
}

impl std::error::Error for IntegrationError {}

impl From<ToleranceError> for IntegrationError {
    fn from(e: ToleranceError) -> Self {
        Self::InvalidTolerances(e)
    }
}

/// Work counters.
///
/// With Hairer's starting step, one call of [`Integrator::integrate_until`] costs
/// `rhs_evals = 6·(steps + rejected) + 2` (FSAL: the 7th stage of a step is the 1st of the next;
/// one evaluation at the start, one for the heuristic), `+ 1` fewer with a known first step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts (error test failed or a non-finite value appeared).
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Event-function evaluations (one per accepted step plus the root finder's).
    pub event_evals: usize,
}

impl AddAssign for Stats {
    fn add_assign(&mut self, rhs: Self) {
        self.steps += rhs.steps;
        self.rejected += rhs.rejected;
        self.rhs_evals += rhs.rhs_evals;
        self.event_evals += rhs.event_evals;
    }
}

/// How a call of [`Integrator::integrate_until`] ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome<const N: usize> {
    /// `t_end` was reached without an event.
    Reached {
        /// Exactly the requested `t_end` \[s\].
        t: f64,
        /// y(t_end).
        y: SVector<f64, N>,
    },
    /// An event function crossed zero first.
    Event(EventHit<N>),
}

impl<const N: usize> Outcome<N> {
    /// The time the call stopped at \[s\].
    #[must_use]
    pub fn t(&self) -> f64 {
        match self {
            Self::Reached { t, .. } => *t,
            Self::Event(hit) => hit.t,
        }
    }

    /// The state the call stopped at.
    #[must_use]
    pub fn y(&self) -> &SVector<f64, N> {
        match self {
            Self::Reached { y, .. } => y,
            Self::Event(hit) => &hit.y,
        }
    }
}

/// A reusable driver: validated settings, cumulative [`Stats`], and the step size carried from
/// one call to the next.
///
/// The hybrid simulator calls [`integrate_until`](Self::integrate_until) once per mode segment
/// within each 10 ms control period; keeping the proposed step across calls saves the starting
/// heuristic and the ramp-up of the controller. After a discontinuity that makes the old step
/// meaningless, [`forget_step`](Self::forget_step) restarts from the heuristic.
#[derive(Clone, Debug)]
pub struct Integrator {
    tol: Tolerances,
    stats: Stats,
    h_next: Option<f64>,
}

impl Integrator {
    /// A driver with validated settings.
    ///
    /// # Errors
    /// [`ToleranceError`] when a field of `tol` is out of range.
    pub fn new(tol: Tolerances) -> Result<Self, ToleranceError> {
        tol.validate()?;
        Ok(Self {
            tol,
            stats: Stats::default(),
            h_next: None,
        })
    }

    /// The settings.
    #[must_use]
    pub fn tolerances(&self) -> &Tolerances {
        &self.tol
    }

    /// Counters summed over every call since construction or [`reset_stats`](Self::reset_stats).
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Zeroes the counters.
    pub fn reset_stats(&mut self) {
        self.stats = Stats::default();
    }

    /// The first step the next call will try, if one is carried over \[s\].
    #[must_use]
    pub fn step_hint(&self) -> Option<f64> {
        self.h_next
    }

    /// Drops the carried step: the next call starts from `h_init` or Hairer's heuristic.
    pub fn forget_step(&mut self) {
        self.h_next = None;
    }

    /// Integrates y' = f(t, y) from (t0, y0) towards `t_end`, stopping at the first zero crossing
    /// of any event function.
    ///
    /// Event semantics (see [`events`]): a crossing is a strict sign change of gₖ(t, y(t)) after
    /// `t0`, or gₖ reaching exactly 0 at a step end. A gₖ that is exactly 0 at `t0` does not fire;
    /// it takes the sign it moves to. The reported time is within `event_tol` after the root of
    /// gₖ along the computed trajectory, on the far side: gₖ(t_e, y_e) already has the new sign
    /// (or is 0). Among several crossings in one step the earliest wins (ties: the lower index).
    ///
    /// # Errors
    /// [`IntegrationError`]: invalid interval, non-finite values, step too small, too many steps.
    pub fn integrate_until<S, Ev, const N: usize, const E: usize>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &SVector<f64, N>,
        t_end: f64,
        events: &mut Ev,
    ) -> Result<Outcome<N>, IntegrationError>
    where
        S: Ode<N>,
        Ev: EventFunctions<N, E>,
    {
        let hint = self.tol.h_init.or(self.h_next);
        let mut stepper = Dopri5::start(sys, t0, y0, t_end, &self.tol, hint)?;
        let result = events::run_until_event(&mut stepper, sys, events, &self.tol);
        self.stats += stepper.stats();
        // A zero-length call has no step to learn from; keep the older hint.
        if stepper.stats().steps > 0 {
            self.h_next = Some(stepper.proposed_step());
        }
        result
    }

    /// Integrates from (t0, y0) to `t_end` without events and returns y(t_end).
    ///
    /// # Errors
    /// As [`integrate_until`](Self::integrate_until).
    pub fn integrate<S, const N: usize>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &SVector<f64, N>,
        t_end: f64,
    ) -> Result<SVector<f64, N>, IntegrationError>
    where
        S: Ode<N>,
    {
        self.integrate_until(sys, t0, y0, t_end, &mut NoEvents)
            .map(|outcome| *outcome.y())
    }
}
