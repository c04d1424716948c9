//! A path on the equilibrium manifold through knots (w*, α*) (issue 14): what the planner
//! returns and what a planned climb flies. [`Climb`] (constant α*) is the two-knot case.
//!
//! Between knots α* is linear in w*; w* is strictly monotone (increasing: a climb; decreasing: a
//! descent) and so is φ* (eq 7: φ* = α*(1 + ρ/r) − (w* + ρ π/2)/r), because the gain and observer
//! tables are indexed by φ* ([`mod@crate::schedule`]). θ* follows from eq (17) and u* from (15)–(16)
//! at every point.
//!
//! The time law is the one of [`Climb::reference`]: s(t) = 3τ² − 2τ³ of the way in w*, and the
//! reference rates are the time derivatives along the path, ẇ* = (w_end − w_start) ṡ,
//! α̇* = (dα*/dw*) ẇ*, φ̇* = α̇*(1 + ρ/r) − ẇ*/r and, from eq (17),
//! cos θ* θ̇* = [m sin α* ẇ* − (m r sin α* + (m_T L_T − m w*) cos α*) α̇*] / (m_C L_C).
//! For a two-knot constant-α* path these are, bit for bit, [`Climb`]'s.

use crate::trajectory::{Climb, Infeasible, Reference, time_law};
use sb_model::equilibrium::equilibrium_at_w;
use sb_model::reduced::sprocket_angle;
use sb_model::{Equilibrium, Params, Real};
use core::fmt;

/// The largest number of knots a [`Path`] holds.
pub const MAX_KNOTS: usize = 96;

/// Anything the gain schedule can be designed along: the equilibrium at fraction s ∈ [0, 1].
pub trait ManifoldPath<T: Real> {
    /// The equilibrium at fraction s of the path.
    ///
    /// # Errors
    /// [`Infeasible`] where eq (17) has no solution.
    fn at(&self, p: &Params<T>, s: T) -> Result<Equilibrium<T>, Infeasible>;
}

impl<T: Real> ManifoldPath<T> for Climb<T> {
    fn at(&self, p: &Params<T>, s: T) -> Result<Equilibrium<T>, Infeasible> {
        Climb::at(self, p, s)
    }
}

/// Why knots do not make a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PathError {
    /// Fewer than two knots.
    TooFewKnots,
    /// More knots than [`MAX_KNOTS`].
    TooManyKnots {
        /// Knots given.
        given: usize,
    },
    /// A knot is NaN or infinite.
    NotFinite {
        /// Index of the knot.
        knot: usize,
    },
    /// w* does not move strictly one way at this knot.
    WNotMonotone {
        /// Index of the knot.
        knot: usize,
    },
    /// φ* does not move strictly one way at this knot: the tables indexed by φ* would fold.
    PhiNotMonotone {
        /// Index of the knot.
        knot: usize,
    },
    /// A point of the path is off the manifold.
    Infeasible(Infeasible),
}

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooFewKnots => write!(f, "a path needs at least two knots"),
            Self::TooManyKnots { given } => write!(f, "a path holds at most {MAX_KNOTS} knots, got {given}"),
            Self::NotFinite { knot } => write!(f, "knot {knot} of the path is not finite"),
            Self::WNotMonotone { knot } => write!(f, "w* must move strictly one way along the path; it does not at knot {knot}"),
            Self::PhiNotMonotone { knot } => write!(
                f,
                "phi* must move strictly one way along the path (the gain table is indexed by it); it does not at knot {knot}"
            ),
            Self::Infeasible(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for PathError {}

/// A path through up to [`MAX_KNOTS`] knots (w*, α*), α* piecewise linear in w*.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path<T: Real> {
    w: [T; MAX_KNOTS],
    alpha: [T; MAX_KNOTS],
    len: usize,
}

impl<T: Real> Path<T> {
    /// The path through `knots` = [(w*, α*)], checked: finite, w* and φ* strictly monotone,
    /// and every knot and `checks` evenly spaced points between each pair on the manifold.
    ///
    /// # Errors
    /// [`PathError`] naming the first bad knot.
    pub fn new(p: &Params<T>, knots: &[(T, T)], checks: usize) -> Result<Self, PathError> {
        if knots.len() < 2 {
            return Err(PathError::TooFewKnots);
        }
        if knots.len() > MAX_KNOTS {
            return Err(PathError::TooManyKnots { given: knots.len() });
        }
        let mut path = Self { w: [T::zero(); MAX_KNOTS], alpha: [T::zero(); MAX_KNOTS], len: knots.len() };
        for (i, &(w, a)) in knots.iter().enumerate() {
            if !(w.finite() && a.finite()) {
                return Err(PathError::NotFinite { knot: i });
            }
            path.w[i] = w;
            path.alpha[i] = a;
        }
        let up = knots[1].0 > knots[0].0;
        let phi_down = sprocket_angle(p, knots[1].0, knots[1].1) < sprocket_angle(p, knots[0].0, knots[0].1);
        for i in 1..knots.len() {
            let (w0, a0) = knots[i - 1];
            let (w1, a1) = knots[i];
            if !(if up { w1 > w0 } else { w1 < w0 }) {
                return Err(PathError::WNotMonotone { knot: i });
            }
            let (f0, f1) = (sprocket_angle(p, w0, a0), sprocket_angle(p, w1, a1));
            if !(if phi_down { f1 < f0 } else { f1 > f0 }) {
                return Err(PathError::PhiNotMonotone { knot: i });
            }
        }
        let n = (knots.len() - 1) * (checks.max(1)) + 1;
        for i in 0..n {
            path.at(p, T::lit(i as f64 / (n - 1) as f64)).map_err(PathError::Infeasible)?;
        }
        Ok(path)
    }

    /// The constant-α* path of a [`Climb`] (two knots, no checks: `Climb` has made them).
    #[must_use]
    pub fn from_climb(c: &Climb<T>) -> Self {
        let mut path = Self { w: [T::zero(); MAX_KNOTS], alpha: [T::zero(); MAX_KNOTS], len: 2 };
        path.w[0] = c.w_start;
        path.w[1] = c.w_end;
        path.alpha[0] = c.alpha;
        path.alpha[1] = c.alpha;
        path
    }

    /// The knots' w* \[m\].
    #[must_use]
    pub fn w(&self) -> &[T] {
        &self.w[..self.len]
    }

    /// The knots' α* \[rad\].
    #[must_use]
    pub fn alpha(&self) -> &[T] {
        &self.alpha[..self.len]
    }

    /// w* at the start and the end \[m\].
    #[must_use]
    pub fn w_range(&self) -> (T, T) {
        (self.w[0], self.w[self.len - 1])
    }

    /// The smallest and largest α* of the knots (α* is linear between them) \[rad\].
    #[must_use]
    pub fn alpha_range(&self) -> (T, T) {
        let a = self.alpha();
        a.iter().fold((a[0], a[0]), |(lo, hi), &v| (lo.min(v), hi.max(v)))
    }

    /// The same path backwards (a climb's descent).
    #[must_use]
    pub fn reversed(&self) -> Self {
        let mut r = *self;
        for i in 0..self.len {
            r.w[i] = self.w[self.len - 1 - i];
            r.alpha[i] = self.alpha[self.len - 1 - i];
        }
        r
    }

    /// (w*, α*, dα*/dw*) at fraction s ∈ [0, 1] of the way in w* (clamped).
    #[must_use]
    pub fn point(&self, s: T) -> (T, T, T) {
        let (w_start, w_end) = self.w_range();
        let s = s.max(T::zero()).min(T::one());
        let w = w_start + (w_end - w_start) * s;
        // The segment holding w (knots are monotone in w, either way).
        let mut k = 1;
        while k < self.len - 1 && (if w_end > w_start { w > self.w[k] } else { w < self.w[k] }) {
            k += 1;
        }
        let (w0, w1, a0, a1) = (self.w[k - 1], self.w[k], self.alpha[k - 1], self.alpha[k]);
        if w1 == w0 {
            return (w, a0, T::zero());
        }
        let slope = (a1 - a0) / (w1 - w0);
        let alpha = a0 + (a1 - a0) * ((w - w0) / (w1 - w0));
        (w, alpha, slope)
    }

    /// The equilibrium at fraction s of the path.
    ///
    /// # Errors
    /// [`Infeasible`] if that point is unreachable.
    pub fn at(&self, p: &Params<T>, s: T) -> Result<Equilibrium<T>, Infeasible> {
        let (w, alpha, _) = self.point(s);
        equilibrium_at_w(p, w, alpha).map_err(|error| Infeasible { w: w.to_f64(), error })
    }

    /// The reference at time t of a traverse lasting `duration` seconds (see the module docs).
    ///
    /// # Errors
    /// [`Infeasible`] if the point is unreachable.
    pub fn reference(&self, p: &Params<T>, t: T, duration: T) -> Result<Reference<T>, Infeasible> {
        let (zero, one) = (T::zero(), T::one());
        let (s, s_dot) = time_law(t, duration);
        let (_, _, slope) = self.point(s);
        let eq = self.at(p, s)?;
        let (w_start, w_end) = self.w_range();
        let w_dot = (w_end - w_start) * s_dot;
        let alpha_dot = slope * w_dot;
        let cos_theta = eq.theta.cos();
        let (sa, ca) = (eq.alpha.sin(), eq.alpha.cos());
        let theta_dot = if cos_theta.abs() > T::lit(1e-9) {
            let d_alpha = if alpha_dot == zero {
                zero
            } else {
                -(p.m() * p.r() * sa + (p.m_t() * p.l_t() - p.m() * eq.w) * ca) / (p.m_c() * p.l_c()) * alpha_dot
            };
            (p.m() * sa / (p.m_c() * p.l_c()) * w_dot + d_alpha) / cos_theta
        } else {
            zero
        };
        let mut x = eq.state();
        x[3] = if alpha_dot == zero { -w_dot / p.r() } else { alpha_dot * (one + p.rho() / p.r()) - w_dot / p.r() };
        x[4] = alpha_dot;
        x[5] = theta_dot;
        Ok(Reference { x, u: eq.u })
    }
}

impl<T: Real> ManifoldPath<T> for Path<T> {
    fn at(&self, p: &Params<T>, s: T) -> Result<Equilibrium<T>, Infeasible> {
        Path::at(self, p, s)
    }
}
