//! A family of laws designed at M values of one state component, of which the first step picks
//! the one designed nearest to the estimate and every later step runs (issue 16).
//!
//! **Why.** The floor → edge transfer ([`crate::transfer`]) is designed at one pose: the tread
//! angle α at which the run touches the edge. Where the robot really touches depends on how its
//! floor perch wandered on the way (α within ±0.1°, more if the belt climbs before the touch is
//! declared), and the transfer holds only within ~0.05° of its design: started at rest 0.05°
//! below it, 2 of 10 seeds hold, 0.1° below 0 of 10; designed at the α it starts from, 10 of 10
//! at −0.3°, −0.1° and +0.3° (`switchblade transfer`, seeds 1–10, 2026-12-15). So the approach
//! hands over to a family of transfers designed around the expected touch, and the estimate of
//! the instant picks one: the floor perch's estimate of α, which on two contacts stays where it
//! was (the assembly is held).
//!
//! Measured (`examples/approach_rates.rs`, seeds 1–50, the σ_S = 8 robot): with one transfer
//! designed at 164° the approach holds 15, 24 and 22 of 50 from 2, 3 and 5 cm back; with 41
//! designed 164° ± 1° every 0.05° (`sb_sim::floating::transfer::FAMILY`) 22, 29 and 31.
//!
//! Before its first step the family tracks (and anchors, and stands on) as its member designed
//! at `keys[default]`. No allocation, `f32` or `f64`.

use crate::controller::{Command, Law};
use crate::estimator::Support;
use crate::trajectory::Reference;
use sb_model::{Real, State};

/// M laws designed at `keys` (any order) of the state component `component`.
#[derive(Clone, Copy, Debug)]
pub struct Nearest<T: Real, L, const M: usize> {
    laws: [L; M],
    keys: [T; M],
    component: usize,
    chosen: Option<usize>,
    default: usize,
}

impl<T: Real, L: Law<T>, const M: usize> Nearest<T, L, M> {
    /// The family; `default` is the member that stands in before the first step (`component`
    /// and `default` are clamped to the state's and the family's range).
    #[must_use]
    pub fn new(laws: [L; M], keys: [T; M], component: usize, default: usize) -> Self {
        const { assert!(M > 0, "a family needs at least one law") };
        Self { laws, keys, component: component.min(5), chosen: None, default: default.min(M.saturating_sub(1)) }
    }

    /// The member chosen at the first step (`None` before it).
    #[must_use]
    pub fn chosen(&self) -> Option<usize> {
        self.chosen
    }

    /// The member running now (the default before the first step).
    #[must_use]
    pub fn active(&self) -> &L {
        &self.laws[self.chosen.unwrap_or(self.default)]
    }

    /// The index of the member designed nearest to `v` (the default for a non-finite `v`; a
    /// non-finite key is never nearest).
    fn nearest(&self, v: T) -> usize {
        if !v.finite() {
            return self.default;
        }
        let mut best = if self.keys[self.default].finite() { self.default } else { self.keys.iter().position(|k| k.finite()).unwrap_or(self.default) };
        for (i, k) in self.keys.iter().enumerate() {
            if k.finite() && (*k - v).abs() < (self.keys[best] - v).abs() {
                best = i;
            }
        }
        best
    }
}

impl<T: Real, L: Law<T>, const M: usize> Law<T> for Nearest<T, L, M> {
    fn step(&mut self, estimate: &State<T>, reference: &Reference<T>) -> Command<T> {
        let i = match self.chosen {
            Some(i) => i,
            None => {
                let i = self.nearest(estimate[self.component]);
                self.chosen = Some(i);
                i
            }
        };
        self.laws[i].step(estimate, reference)
    }

    fn tracking(&self, reference: &Reference<T>) -> Reference<T> {
        self.active().tracking(reference)
    }

    fn anchor(&mut self) -> Option<State<T>> {
        let i = self.chosen.unwrap_or(self.default);
        self.laws[i].anchor()
    }

    fn rehome(&mut self) -> Option<T> {
        let i = self.chosen.unwrap_or(self.default);
        self.laws[i].rehome()
    }

    fn support(&self) -> Support {
        self.active().support()
    }
}
