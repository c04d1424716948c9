//! What the loop estimates the state with, as one interface: a single Kalman filter
//! ([`crate::Observer`], the edge model's), or one filter per support that the law switches
//! between ([`PerSupport`]: the floor perch's filter while the robot drives on the floor, the
//! edge model's from the moment the law hands over to the transfer).
//!
//! **Why two.** A filter's model must be the robot's: the edge model's (eq 12) takes the tread
//! assembly as turning about the edge contact, and perched on the idler on the floor it turns
//! about the idler; fed the floor's motion, the edge model's filter misreads α and its rates and
//! the floor perch tips within 0.2 s (measured with the modelled sensors, seeds 1–5). Both
//! filters estimate the same reduced state x = (φ, α, θ, φ̇, α̇, θ̇) and read the same sensors,
//! so at the switch the new one starts from the old one's last estimate ([`crate::Observer::anchor`]).
//!
//! **Order in a control step** (the loop's): [`Estimator::correct`] with this instant's
//! measurement; the law's step; [`Estimator::select`] with the support the law is on now;
//! [`Estimator::anchor`] if the law knows the state; [`Estimator::predict`] with the
//! command applied. No allocation, `f32` or `f64`.

use crate::observer::{Estimate, Measurement, Observer};
use crate::trajectory::Reference;
use sb_model::{Input, Real, State};

/// What the robot stands on, i.e. which model the state estimator runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Support {
    /// The tread's run on the step edge (eq 12): the edge model's filter (also on two contacts
    /// during the transfer, where its measurements correct its model).
    #[default]
    Edge,
    /// Perched on the idler on a horizontal face: the floor perch's filter.
    Floor,
}

/// A state estimator the control loop runs (module docs for the order of the calls).
pub trait Estimator<T: Real> {
    /// Corrects the prediction with this instant's measurement; `reference` is the one the law
    /// tracked (the estimate is relative to it).
    fn correct(&mut self, y: &Measurement<T>, reference: &Reference<T>) -> Estimate<T>;

    /// The support the law is on after its step, with the reference it tracks now: a change
    /// switches the filter, and returns true (an anchor of the same step is then relative to
    /// this reference, the new filter's). Default: one filter for every support.
    fn select(&mut self, support: Support, reference: &Reference<T>) -> bool {
        let _ = (support, reference);
        false
    }

    /// Takes `x` as the state, relative to `reference` ([`Observer::anchor`]).
    fn anchor(&mut self, x: &State<T>, reference: &Reference<T>);

    /// Predicts the next instant from the command applied.
    fn predict(&mut self, u_applied: &Input<T>);

    /// Forgets the state; the next good measurement initializes it.
    fn reset(&mut self);
}

impl<T: Real, const N: usize> Estimator<T> for Observer<T, N> {
    fn correct(&mut self, y: &Measurement<T>, reference: &Reference<T>) -> Estimate<T> {
        Observer::correct(self, y, reference)
    }

    fn anchor(&mut self, x: &State<T>, reference: &Reference<T>) {
        Observer::anchor(self, x, reference);
    }

    fn predict(&mut self, u_applied: &Input<T>) {
        Observer::predict(self, u_applied);
    }

    fn reset(&mut self) {
        Observer::reset(self);
    }
}

/// One filter per support (module docs): `edge` scheduled at N points, `floor` at one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerSupport<T: Real, const N: usize> {
    /// The edge model's filter.
    pub edge: Observer<T, N>,
    /// The floor perch's filter.
    pub floor: Observer<T, 1>,
    active: Support,
    /// The active filter's last estimate, what the next one starts from.
    last: Option<State<T>>,
    switches: u32,
}

impl<T: Real, const N: usize> PerSupport<T, N> {
    /// The two filters, starting on `start`.
    #[must_use]
    pub fn new(edge: Observer<T, N>, floor: Observer<T, 1>, start: Support) -> Self {
        Self {
            edge,
            floor,
            active: start,
            last: None,
            switches: 0,
        }
    }

    /// The support whose filter runs now.
    #[must_use]
    pub fn active(&self) -> Support {
        self.active
    }

    /// How many times the filter was switched.
    #[must_use]
    pub fn switches(&self) -> u32 {
        self.switches
    }

    fn filter(&mut self) -> &mut dyn Estimator<T> {
        match self.active {
            Support::Edge => &mut self.edge,
            Support::Floor => &mut self.floor,
        }
    }
}

impl<T: Real, const N: usize> Estimator<T> for PerSupport<T, N> {
    fn correct(&mut self, y: &Measurement<T>, reference: &Reference<T>) -> Estimate<T> {
        let e = self.filter().correct(y, reference);
        // Only an estimate the filter vouches for is carried over a switch.
        self.last = (!e.faults.safe_stop()).then_some(e.x);
        e
    }

    /// A change of support starts the new filter from the last estimate (or, without one, from
    /// its next measurement) relative to `reference`.
    fn select(&mut self, support: Support, reference: &Reference<T>) -> bool {
        if support == self.active {
            return false;
        }
        self.active = support;
        self.switches = self.switches.saturating_add(1);
        let last = self.last;
        let next = self.filter();
        match last {
            Some(x) => next.anchor(&x, reference),
            None => next.reset(),
        }
        true
    }

    fn reset(&mut self) {
        self.edge.reset();
        self.floor.reset();
        self.last = None;
    }

    fn anchor(&mut self, x: &State<T>, reference: &Reference<T>) {
        self.filter().anchor(x, reference);
    }

    fn predict(&mut self, u_applied: &Input<T>) {
        self.filter().predict(u_applied);
    }
}
