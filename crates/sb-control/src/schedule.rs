//! The gain schedule of §III-F: K at n_G evenly spaced φ* along a climb, a 2×8×n_G table, and
//! linear interpolation by the reference φ*.
//!
//! **The norm rule.** The paper adjusts "Q_C and R_C at each equilibrium point to keep the norm
//! of K constant" without saying which norm or how. We scale R_C alone by a factor c (Q_C keeps
//! the Bryson excursions) and choose c by bisection on log c ∈ [10⁻³, 10³] so that the Frobenius
//! norm ‖K‖_F equals a target: given, or by default ‖K‖_F of the middle point at c = 1. ‖K‖_F
//! falls as c grows (dearer control); when the target lies outside what [10⁻³, 10³] reaches, the
//! design fails with [`DesignError::GainNormUnreachable`] naming the point and the closest norm.
//! [`NormRule::None`] keeps the same weights everywhere.
//!
//! **The default rule is [`NormRule::None`], not the paper's**, in the scenarios, the CLI
//! (`--constant-gain-norm` opts in to the paper's) and Python (`schedule(norm="none")`).
//! Measured with `switchblade estimator-table` (20 seeds × encoder errors off/on, 100 plant
//! draws): the constant norm leaves the climbs where they are (σ_S = 8 whole tread 40/40 either
//! way with the Kalman filter; ±10 % draws 49/100 either way, the planned climb 71 against
//! 64/100, within the draws' noise, measured while drawn robots still started at the model's
//! pose), but the Table I descent falls in 38 of 40 runs (2/40 against
//! 40/40; 0/40 with ideal sensors). ‖K‖_F along the whole-tread climb runs from 5.65 to 66.2
//! without it: holding it to the middle point's value weakens the gains where the descent
//! needs them.

use crate::design::{Design, DesignSettings, design};
use crate::error::DesignError;
use crate::path::ManifoldPath;
use nalgebra::SMatrix;
use sb_model::{Params, Real};

/// The paper's number of scheduled points, n_G = 5.
pub const PAPER_POINTS: usize = 5;

/// How the weights change along the schedule. The default is [`NormRule::None`] (see the module
/// docs for why).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum NormRule {
    /// The same Q_C, R_C at every point (the default).
    #[default]
    None,
    /// Scale R_C at each point so that ‖K‖_F equals `target` (or, if `None`, the middle
    /// point's ‖K‖_F with unscaled weights).
    ConstantFrobenius {
        /// Target ‖K‖_F.
        target: Option<f64>,
    },
}

/// A 2×8×N gain table indexed by φ*, stored with φ* ascending.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GainSchedule<T: Real, const N: usize> {
    /// Scheduled φ* \[rad\], ascending.
    pub phi: [T; N],
    /// The paper-convention gain (ũ = K x̄) at each φ*.
    pub k: [SMatrix<T, 2, 8>; N],
}

impl<T: Real, const N: usize> GainSchedule<T, N> {
    /// A single gain used everywhere (N copies at φ = 0, 1, ...; interpolation returns it).
    #[must_use]
    pub fn constant(k: SMatrix<T, 2, 8>) -> Self {
        Self { phi: core::array::from_fn(|i| T::lit(i as f64)), k: [k; N] }
    }

    /// K at reference φ*: linear interpolation between the neighbouring entries, held constant
    /// beyond the ends. A NaN φ* gives the first entry. Never panics, never allocates.
    #[must_use]
    pub fn gain_at(&self, phi: T) -> SMatrix<T, 2, 8> {
        if N == 0 {
            return SMatrix::zeros();
        }
        let (i, j, s) = bracket(&self.phi, phi);
        lerp(&self.k[i], &self.k[j], s)
    }

    /// The table in another scalar type (f64 design → f32 firmware).
    #[must_use]
    pub fn cast<U: Real>(&self) -> GainSchedule<U, N> {
        GainSchedule {
            phi: self.phi.map(|v| U::lit(v.to_f64())),
            k: self.k.map(|m| m.map(|v| U::lit(v.to_f64()))),
        }
    }
}

/// Where φ lies in the ascending table `phi`: the neighbouring indices (i, j) and the fraction
/// s ∈ [0, 1] from entry i to entry j. Beyond the ends (and for a NaN φ) both indices are the end
/// entry. The one interpolation rule of every scheduled table (K, the observer's matrices).
#[must_use]
pub fn bracket<T: Real, const N: usize>(phi_table: &[T; N], phi: T) -> (usize, usize, T) {
    if N == 0 {
        return (0, 0, T::zero());
    }
    if !(phi > phi_table[0]) {
        return (0, 0, T::zero());
    }
    if phi >= phi_table[N - 1] {
        return (N - 1, N - 1, T::zero());
    }
    for i in 1..N {
        if phi <= phi_table[i] {
            let span = phi_table[i] - phi_table[i - 1];
            let s = if span > T::zero() { (phi - phi_table[i - 1]) / span } else { T::zero() };
            return (i - 1, i, s);
        }
    }
    (N - 1, N - 1, T::zero())
}

/// The indices that sort `phi` ascending (NaN compares equal): every scheduled table is stored
/// in this order.
#[must_use]
pub fn ascending_order<T: Real, const N: usize>(phi: &[T; N]) -> [usize; N] {
    let mut order: [usize; N] = core::array::from_fn(|i| i);
    order.sort_unstable_by(|&a, &b| phi[a].partial_cmp(&phi[b]).unwrap_or(core::cmp::Ordering::Equal));
    order
}

/// a (1 − s) + b s, entry by entry.
#[must_use]
#[inline]
pub fn lerp<T: Real, const R: usize, const C: usize>(a: &SMatrix<T, R, C>, b: &SMatrix<T, R, C>, s: T) -> SMatrix<T, R, C> {
    if s == T::zero() { *a } else { a * (T::one() - s) + b * s }
}

/// Designs the schedule along `climb` (a [`crate::Climb`] or a planned [`crate::path::Path`]) at N
/// evenly spaced points (N ≥ 2), returning the table and the
/// N designs that produced it (in path order, from the climb's start).
///
/// # Errors
/// An unreachable point ([`DesignError::Equilibrium`]), an unreachable norm target, or any
/// design error.
pub fn schedule<T: Real, const N: usize>(
    p: &Params<T>,
    climb: &impl ManifoldPath<T>,
    settings: &DesignSettings<T>,
    rule: NormRule,
) -> Result<(GainSchedule<T, N>, [Design<T>; N]), DesignError> {
    if N < 2 {
        return Err(DesignError::InvalidSetting { what: "a schedule needs at least two points" });
    }
    let eq_at = |i: usize| climb.at(p, T::lit(i as f64 / (N - 1) as f64)).map_err(|e| DesignError::Equilibrium(e.error));
    let mut eqs = [eq_at(0)?; N];
    for (i, e) in eqs.iter_mut().enumerate() {
        *e = eq_at(i)?;
    }
    let target = match rule {
        NormRule::None => None,
        NormRule::ConstantFrobenius { target: Some(t) } => Some(T::lit(t)),
        NormRule::ConstantFrobenius { target: None } => Some(design(p, &eqs[N / 2], settings)?.k_paper().norm()),
    };
    let mut designs = [design(p, &eqs[0], settings)?; N];
    for i in 0..N {
        designs[i] = match target {
            None => design(p, &eqs[i], settings)?,
            Some(t) => design_with_norm(p, &eqs[i], settings, t, i)?,
        };
    }
    let order = ascending_order(&eqs.map(|e| e.phi));
    let table = GainSchedule { phi: order.map(|i| eqs[i].phi), k: order.map(|i| designs[i].k_paper()) };
    Ok((table, designs))
}

fn design_with_norm<T: Real>(
    p: &Params<T>,
    eq: &sb_model::Equilibrium<T>,
    settings: &DesignSettings<T>,
    target: T,
    point: usize,
) -> Result<Design<T>, DesignError> {
    let at = |log_c: f64| {
        let mut s = *settings;
        s.r_scale = settings.r_scale * T::lit(libm_exp10(log_c));
        design(p, eq, &s)
    };
    let (mut lo, mut hi) = (-3.0f64, 3.0f64);
    let (d_lo, d_hi) = (at(lo)?, at(hi)?);
    let (n_lo, n_hi) = (d_lo.k_paper().norm(), d_hi.k_paper().norm());
    if target > n_lo || target < n_hi {
        let closest = if target > n_lo { n_lo } else { n_hi };
        return Err(DesignError::GainNormUnreachable { point, closest: closest.to_f64(), target: target.to_f64() });
    }
    let mut best = d_lo;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let d = at(mid)?;
        if d.k_paper().norm() > target {
            lo = mid;
        } else {
            hi = mid;
        }
        best = d;
        if ((d.k_paper().norm() - target) / target).abs().to_f64() < 1e-10 {
            break;
        }
    }
    Ok(best)
}

/// 10^x without std.
fn libm_exp10(x: f64) -> f64 {
    <f64 as nalgebra::ComplexField>::exp(x * core::f64::consts::LN_10)
}
