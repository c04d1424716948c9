//! The runtime controller: what a 100 Hz firmware loop calls (§III-E, Fig. 5).
//!
//! Each [`Controller::step`]:
//! 1. x̃ = x̂ − x*, x̄ = (x̃, ξ);
//! 2. K from the gain schedule at the reference φ*, with the φ column scaled by
//!    `phi_gain_scale` (the paper cut it by 40% on the robot, §IV-D; default 1);
//! 3. ũ = K x̄ (the paper's sign), u_F from eq (20), u = ũ + u* + u_F;
//! 4. each input saturated to [−1, 1];
//! 5. ξ ← ξ + h C x̃ (rectangular rule, eq 21), **unless** a command saturated: anti-windup by
//!    conditional integration (the paper is silent; freezing ξ while the actuator is at its limit
//!    keeps the integral from winding up during a transient). ξ is also clamped to
//!    ±`integral_limit`.
//!
//! A non-finite estimate or reference gives u = 0 (motors off: the safe command) with a fault
//! flag, and leaves ξ untouched. No allocation, no panic path: every operation is on fixed-size
//! nalgebra types, and non-finite intermediate values are caught before they reach u or ξ.

use crate::augment::integral_output;
use crate::friction_comp::FrictionCompensator;
use crate::schedule::GainSchedule;
use crate::trajectory::Reference;
use nalgebra::{SMatrix, SVector, Vector2};
use sb_model::{Input, Real, State};

/// Runtime settings. `Default` is the paper's (h = 0.01 s, compensator of §IV-D, full gain).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerSettings<T: Real> {
    /// Control period h \[s\].
    pub h: T,
    /// Friction compensator (eq 20).
    pub friction: FrictionCompensator<T>,
    /// Factor on the φ column of K (paper's hardware: 0.6; default 1).
    pub phi_gain_scale: T,
    /// Bound on |ξᵢ| [rad·s] (default 10).
    pub integral_limit: T,
}

impl<T: Real> Default for ControllerSettings<T> {
    fn default() -> Self {
        Self {
            h: T::lit(crate::design::SAMPLE_TIME),
            friction: FrictionCompensator::paper(),
            phi_gain_scale: T::one(),
            integral_limit: T::lit(10.0),
        }
    }
}

/// What went wrong in a step, if anything.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Faults {
    /// The estimate had a NaN or infinite entry: u = 0.
    pub non_finite_estimate: bool,
    /// The reference had a NaN or infinite entry: u = 0.
    pub non_finite_reference: bool,
    /// The feedback computation overflowed (huge estimate): u = 0.
    pub overflow: bool,
    /// Which commands were saturated at ±1.
    pub saturated: [bool; 2],
    /// The estimator (or a sensor watchdog) said its estimate must not be used: u = 0.
    pub estimator: bool,
}

impl Faults {
    /// Whether the command was forced to zero.
    #[must_use]
    pub fn safe_stop(&self) -> bool {
        self.non_finite_estimate || self.non_finite_reference || self.overflow || self.estimator
    }
}

/// One step's output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<T: Real> {
    /// The saturated command u ∈ [−1, 1]² sent to the motors.
    pub u: Input<T>,
    /// The feedback part ũ = K x̄ (before saturation).
    pub u_feedback: Input<T>,
    /// The friction compensation u_F (eq 20).
    pub u_friction: Input<T>,
    /// Fault flags.
    pub faults: Faults,
}

impl<T: Real> Command<T> {
    /// The safe command (u = 0, motors off) for an estimate that must not be used; ξ is not
    /// touched because [`Controller::step`] is not called.
    #[must_use]
    pub fn safe() -> Self {
        let zero = Input::zeros();
        Command { u: zero, u_feedback: zero, u_friction: zero, faults: Faults { estimator: true, ..Faults::default() } }
    }
}

/// A control law the 100 Hz loop runs: a command from the estimate and the reference. The
/// [`Controller`] is one; a maneuver that switches between laws by phase is another
/// ([`crate::transfer::Transfer`]). Implementations never allocate and always return a finite command in
/// [−1, 1]².
pub trait Law<T: Real> {
    /// One control step.
    fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T>;

    /// The reference the law tracks after its last step, given the loop's: what a log records
    /// and a fall is judged against. Default: the loop's.
    fn tracking(&self, reference: &Reference<T>) -> Reference<T> {
        *reference
    }

    /// A state the law knows the plant is in now, for the state estimator to take
    /// ([`crate::Observer::anchor`]), asked once after each step: the transfer, at its
    /// hand-over, knows the pose the two contacts held. Default: none.
    fn anchor(&mut self) -> Option<State<T>> {
        None
    }

    /// Once, when the law re-homes the sprocket angle φ: by how much \[rad\] the sensors' φ
    /// less the law's grows from this step on (the loop subtracts the sum from the tread
    /// encoder's φ − α before the state estimator, and from an ideal sensor's φ). Eq (7) ties φ
    /// to the contact's place w on the run of the edge the robot stands on; the belt's travel
    /// over a floor moves that relation, so successive perching re-homes φ at each edge's touch
    /// ([`crate::transfer`]). Asked once after each step, like [`Law::anchor`]. Default: never.
    fn rehome(&mut self) -> Option<T> {
        None
    }

    /// Back to how it starts, for a law handed the robot again (the transfer's balance law after
    /// the idler landed and lifted again): an integral state zero, a hand-over chain on its
    /// first law. Default: nothing to reset.
    fn restart(&mut self) {}

    /// What the robot stands on after the last step, i.e. whose model the state estimator runs
    /// ([`crate::estimator`]). Default: the edge.
    fn support(&self) -> crate::estimator::Support {
        crate::estimator::Support::Edge
    }
}

impl<T: Real, const N: usize> Law<T> for Controller<T, N> {
    fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T> {
        Controller::step(self, estimate, reference)
    }

    /// ξ = 0.
    fn restart(&mut self) {
        self.xi = Vector2::zeros();
    }
}

/// The gain-scheduled LQI controller with friction compensation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller<T: Real, const N: usize> {
    schedule: GainSchedule<T, N>,
    settings: ControllerSettings<T>,
    xi: Vector2<T>,
}

/// Saturates to [−1, 1]; NaN maps to 0. Returns the value and whether it was clipped.
#[inline]
pub(crate) fn saturate<T: Real>(v: T) -> (T, bool) {
    let one = T::one();
    if v > one {
        (one, true)
    } else if v < -one {
        (-one, true)
    } else if v.partial_cmp(&v).is_some() {
        (v, false)
    } else {
        (T::zero(), true)
    }
}

impl<T: Real, const N: usize> Controller<T, N> {
    /// A controller with integral state ξ = 0.
    #[must_use]
    pub fn new(schedule: GainSchedule<T, N>, settings: ControllerSettings<T>) -> Self {
        Self { schedule, settings, xi: Vector2::zeros() }
    }

    /// The integral state ξ [rad·s].
    #[must_use]
    pub fn integral(&self) -> Vector2<T> {
        self.xi
    }

    /// Sets ξ (a bumpless hand-over from another law: the ξ that makes this law's command
    /// continue the other's); non-finite entries leave ξ as it is, and each entry is held to
    /// the settings' integral limit.
    pub fn set_integral(&mut self, xi: Vector2<T>) {
        if xi.iter().all(|v| v.finite()) {
            let lim = self.settings.integral_limit;
            self.xi = xi.map(|v| v.max(-lim).min(lim));
        }
    }

    /// Resets ξ to zero (e.g. on re-engaging after a fault).
    pub fn reset(&mut self) {
        self.xi = Vector2::zeros();
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &ControllerSettings<T> {
        &self.settings
    }

    /// The gain table.
    #[must_use]
    pub fn schedule(&self) -> &GainSchedule<T, N> {
        &self.schedule
    }

    /// The gain on x̄ = (x̃, ξ) that a step at φ* = `phi` applies: the schedule's, its φ column
    /// scaled by the settings' `phi_gain_scale`.
    #[must_use]
    pub fn gain_at(&self, phi: T) -> SMatrix<T, 2, 8> {
        let mut k = self.schedule.gain_at(phi);
        let scaled = k.column(0) * self.settings.phi_gain_scale;
        k.set_column(0, &scaled);
        k
    }

    /// One control step (see the module docs). Never allocates, never panics, never returns a
    /// non-finite or out-of-range command.
    pub fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T> {
        let zero = Input::zeros();
        let mut faults = Faults {
            non_finite_estimate: !estimate.iter().all(|v| v.finite()),
            non_finite_reference: !reference.is_finite(),
            ..Faults::default()
        };
        if faults.non_finite_estimate || faults.non_finite_reference {
            return Command { u: zero, u_feedback: zero, u_friction: zero, faults };
        }
        let x_tilde = estimate - reference.x;
        let k = self.gain_at(reference.x[0]);
        let mut x_bar = SVector::<T, 8>::zeros();
        x_bar.fixed_rows_mut::<6>(0).copy_from(&x_tilde);
        x_bar.fixed_rows_mut::<2>(6).copy_from(&self.xi);
        let u_feedback = k * x_bar;
        let u_friction = self.settings.friction.compensate(&u_feedback, estimate[1]);
        let raw = u_feedback + reference.u + u_friction;
        if !raw.iter().all(|v| v.finite()) {
            faults.overflow = true;
            return Command { u: zero, u_feedback: zero, u_friction: zero, faults };
        }
        let (u1, s1) = saturate(raw[0]);
        let (u2, s2) = saturate(raw[1]);
        faults.saturated = [s1, s2];
        if !(s1 || s2) {
            let next = self.xi + integral_output::<T>() * x_tilde * self.settings.h;
            let lim = self.settings.integral_limit;
            if next.iter().all(|v| v.finite()) {
                self.xi = next.map(|v| v.max(-lim).min(lim));
            }
        }
        Command { u: Vector2::new(u1, u2), u_feedback, u_friction, faults }
    }
}
