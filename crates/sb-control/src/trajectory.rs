//! Trajectories on the equilibrium manifold (§III-F).
//!
//! A climb holds α* constant and drives w* from 0 to the tread length (a [`Params`] field; the
//! paper gives none, our default is 2 L_T = 0.252 m). Along it φ* runs over [φ_S, φ_F] by eq (7)
//! (affine in w* at constant α*, so evenly spaced φ* are evenly spaced w*), θ* follows from eq
//! (17) and u* from eqs (15)–(16). Reversing the trajectory descends.
//!
//! Not every w* is reachable at every α*: eq (17) may have no solution. [`Climb::new`] reports
//! the first unreachable point instead of skipping it, and [`feasible_w_range`] finds the
//! reachable sub-interval. At α* = 100° only w* ≲ 0.10 m is reachable with Table I; a full
//! traverse needs α* near 150° (§IV-D).

use sb_model::equilibrium::{equilibrium_at_w, sin_theta_star};
use sb_model::reduced::sprocket_angle;
use sb_model::{Equilibrium, EquilibriumError, Input, Params, Real, State};

/// A straight climb on the manifold: constant α*, w* from `w_start` to `w_end`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Climb<T: Real> {
    /// α* \[rad\].
    pub alpha: T,
    /// w* at the start \[m\].
    pub w_start: T,
    /// w* at the end \[m\].
    pub w_end: T,
}

/// A point of the manifold was unreachable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Infeasible {
    /// w* of the unreachable point \[m\].
    pub w: f64,
    /// Why: the equilibrium error there.
    pub error: EquilibriumError,
}

impl core::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "trajectory point w* = {} m is infeasible: {}", self.w, self.error)
    }
}

impl core::error::Error for Infeasible {}

impl<T: Real> Climb<T> {
    /// The full climb over the tread, w* from 0 to `p.tread_length()`, at α*.
    ///
    /// # Errors
    /// [`Infeasible`] for the first of `checks` evenly spaced points (ends included) where eq
    /// (17) has no solution.
    pub fn new(p: &Params<T>, alpha: T, checks: usize) -> Result<Self, Infeasible> {
        Self::between(p, alpha, T::zero(), p.tread_length(), checks)
    }

    /// A climb from `w_start` to `w_end` at α*, checked at `checks` evenly spaced points.
    ///
    /// # Errors
    /// As [`Climb::new`].
    pub fn between(p: &Params<T>, alpha: T, w_start: T, w_end: T, checks: usize) -> Result<Self, Infeasible> {
        let climb = Self { alpha, w_start, w_end };
        let n = checks.max(2);
        for i in 0..n {
            let s = T::lit(i as f64 / (n - 1) as f64);
            climb.at(p, s)?;
        }
        Ok(climb)
    }

    /// The descent: the same path reversed.
    #[must_use]
    pub fn reversed(&self) -> Self {
        Self { alpha: self.alpha, w_start: self.w_end, w_end: self.w_start }
    }

    /// The equilibrium at fraction s ∈ [0, 1] of the path (w* = w_start + s (w_end − w_start)).
    ///
    /// # Errors
    /// [`Infeasible`] if that point is unreachable.
    pub fn at(&self, p: &Params<T>, s: T) -> Result<Equilibrium<T>, Infeasible> {
        let w = self.w_start + (self.w_end - self.w_start) * s;
        equilibrium_at_w(p, w, self.alpha).map_err(|error| Infeasible { w: w.to_f64(), error })
    }

    /// φ at the start and the end, (φ_S, φ_F), by eq (7).
    #[must_use]
    pub fn phi_range(&self, p: &Params<T>) -> (T, T) {
        (sprocket_angle(p, self.w_start, self.alpha), sprocket_angle(p, self.w_end, self.alpha))
    }

    /// The reference at time t of a traverse that lasts `duration` seconds, with the smooth
    /// time law s(t) = 3τ² − 2τ³, τ = t / duration clamped to [0, 1] (zero speed at both ends).
    ///
    /// The reference rates are the time derivatives along the path: φ̇* = −ẇ*/r (α* constant),
    /// θ̇* = (m sin α* / (m_C L_C)) ẇ* / cos θ* (from eq 17), α̇* = 0.
    ///
    /// # Errors
    /// [`Infeasible`] if the point is unreachable.
    pub fn reference(&self, p: &Params<T>, t: T, duration: T) -> Result<Reference<T>, Infeasible> {
        let zero = T::zero();
        let (s, s_dot) = time_law(t, duration);
        let eq = self.at(p, s)?;
        let w_dot = (self.w_end - self.w_start) * s_dot;
        let cos_theta = eq.theta.cos();
        let theta_dot = if cos_theta.abs() > T::lit(1e-9) {
            p.m() * self.alpha.sin() / (p.m_c() * p.l_c()) * w_dot / cos_theta
        } else {
            zero
        };
        let mut x = eq.state();
        x[3] = -w_dot / p.r();
        x[5] = theta_dot;
        Ok(Reference { x, u: eq.u })
    }
}

/// The smooth time law of every traverse: s(t) = 3τ² − 2τ³ and its rate ṡ, τ = t / duration
/// clamped to [0, 1] (zero speed at both ends; s = 1 for a non-positive duration).
#[must_use]
pub fn time_law<T: Real>(t: T, duration: T) -> (T, T) {
    let (zero, one) = (T::zero(), T::one());
    let tau = if duration > zero { (t / duration).max(zero).min(one) } else { one };
    let s = tau * tau * (T::lit(3.0) - T::lit(2.0) * tau);
    let s_dot = if duration > zero && tau > zero && tau < one { T::lit(6.0) * tau * (one - tau) / duration } else { zero };
    (s, s_dot)
}

/// What the controller tracks: the reference state x* (pose and rates) and feedforward u*.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<T: Real> {
    /// x* = (φ*, α*, θ*, φ̇*, α̇*, θ̇*).
    pub x: State<T>,
    /// u* (eqs 15–16).
    pub u: Input<T>,
}

impl<T: Real> From<Equilibrium<T>> for Reference<T> {
    fn from(eq: Equilibrium<T>) -> Self {
        Self { x: eq.state(), u: eq.u }
    }
}

impl<T: Real> Reference<T> {
    /// Whether every entry is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.x.iter().chain(self.u.iter()).all(|v| v.finite())
    }
}

/// The reachable interval of w* ⊂ [0, tread length] at α*, by sampling `samples` points and
/// bisecting the boundary to 1e-9 m; `None` if no sample is reachable. Since sin θ* is affine in
/// w* (eq 17), the reachable set is one interval.
#[must_use]
pub fn feasible_w_range<T: Real>(p: &Params<T>, alpha: T, samples: usize) -> Option<(T, T)> {
    w_range_within(p, alpha, T::one(), samples)
}

/// The interval of w* ⊂ [0, tread length] at α* where the chassis keeps a moment in reserve:
/// |sin θ*| ≤ 1 − `reserve` (eq 17). At |sin θ*| = 1 the chassis already sticks out horizontally,
/// as far as it reaches; with `reserve` = 0.02 it could still balance 2 % more of the other
/// bodies' moment about the edge than the model's robot needs there. Found like
/// [`feasible_w_range`] (which is the case `reserve` = 0); `None` where no sample keeps it.
///
/// # Example
///
/// At α* = 150° the Table I robot balances on the whole tread, with |sin θ*| = 0.972 at w* = 0;
/// a chassis 5 % shorter keeps the 2 % reserve only from a little way up the tread.
///
/// ```
/// use sb_control::trajectory::{feasible_w_range, reserve_w_range};
/// use sb_model::{Params, ParamsBuilder};
///
/// let alpha = 150f64.to_radians();
/// let model = Params::<f64>::switchblade();
/// assert_eq!(reserve_w_range(&model, alpha, 0.02, 1001), feasible_w_range(&model, alpha, 1001));
/// let mut b = ParamsBuilder::default();
/// b.l_c *= 0.95;
/// let short = b.build::<f64>().unwrap();
/// let (lo, hi) = reserve_w_range(&short, alpha, 0.02, 1001).unwrap();
/// assert!(lo > 0.005 && lo < 0.03 && hi == short.tread_length());
/// assert!(feasible_w_range(&short, alpha, 1001).unwrap().0 < lo);
/// ```
#[must_use]
pub fn reserve_w_range<T: Real>(p: &Params<T>, alpha: T, reserve: T, samples: usize) -> Option<(T, T)> {
    w_range_within(p, alpha, T::one() - reserve, samples)
}

/// The interval of w* ⊂ [0, tread length] at α* where |sin θ*| ≤ `bound`.
fn w_range_within<T: Real>(p: &Params<T>, alpha: T, bound: T, samples: usize) -> Option<(T, T)> {
    let n = samples.max(2);
    let len = p.tread_length();
    let ok = |w: T| sin_theta_star(p, w, alpha).abs() <= bound;
    let w_at = |i: usize| len * T::lit(i as f64 / (n - 1) as f64);
    let first = (0..n).find(|&i| ok(w_at(i)))?;
    let last = (0..n).rev().find(|&i| ok(w_at(i)))?;
    let refine = |mut good: T, mut bad: T| {
        for _ in 0..60 {
            let mid = (good + bad) * T::lit(0.5);
            if ok(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    };
    let lo = if first == 0 { T::zero() } else { refine(w_at(first), w_at(first - 1)) };
    let hi = if last == n - 1 { len } else { refine(w_at(last), w_at(last + 1)) };
    Some((lo, hi))
}
