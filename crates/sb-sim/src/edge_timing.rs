//! When the modelled encoders' edges happen (issue 13): sampled, or exactly.
//!
//! [`EdgeTiming::Sampled`] feeds the edge generators the true angles every
//! `SensorSettings::edge_sample_dt` (0.5 ms) from the integrator's dense output and interpolates
//! linearly between samples: the timing error is second order in the spacing, a·dt²/8 in angle
//! (a the shaft's angular acceleration). The floating base (issue 16) always samples.
//!
//! [`EdgeTiming::Exact`] (the default on the edge model's plant since 2026-12-15: more exact and
//! cheaper, issue 13) times each edge where the dense output itself crosses the boundary:
//! on each integrator step the shaft angle is a quartic in θ = (t − t₀)/h ([`ShaftCurve`], from
//! the Dormand–Prince interpolant), split into monotone pieces at the zeros of its slope (sign
//! changes on an 8-cell grid over the part of the step kept, refined by bisection; two reversals
//! in one cell are not seen, and if the wiggle between them crosses a boundary its two edges
//! are lost together), each boundary's crossing found by safeguarded Newton to
//! [`SOLVE_TIME_TOL`] in time. The edges are then those of the integrated trajectory to the
//! integrator's own accuracy. A step
//! whose curve stays between the generator's boundaries around its last angle (a conservative
//! bound of the interpolant) costs that bound alone.

use sb_estim::Edge;
use sb_estim::sensor_model::EdgeGenerator;

use crate::integrator::DenseOutput;
use crate::integrator::dopri5::interpolant_range;
use crate::plant::DIM;

/// The crossing times' tolerance \[s\]: 4·10⁻⁵ of the encoders' 25 ns clock tick, so a stamp
/// moves only for a crossing that close to a tick's edge; the integrated trajectory itself is
/// good to ~10⁻¹⁰ rad (rtol 10⁻⁸), ~10⁻¹⁰ s at a shaft rate of 1 rad/s. (Was 10⁻¹³ in θ, ~10⁻¹⁵
/// s: 0.04 M more of a modelled balance run's 13.1 M instructions, 3,052 crossings at ~3 Newton
/// iterations each.)
pub const SOLVE_TIME_TOL: f64 = 1e-12;

/// How the modelled encoders time their edges (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EdgeTiming {
    /// Samples every `edge_sample_dt`, linear between them.
    Sampled,
    /// The crossings of the integrator's dense output (the default; the floating base always
    /// samples, and its scenarios refuse an explicit `Exact` with modelled sensors).
    #[default]
    Exact,
}

impl EdgeTiming {
    /// Parses `sampled` or `exact`.
    ///
    /// # Errors
    /// A message naming the valid values.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "sampled" => Ok(Self::Sampled),
            "exact" => Ok(Self::Exact),
            _ => Err(format!("unknown edge timing '{s}': expected sampled or exact")),
        }
    }

    /// The name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Sampled => "sampled",
            Self::Exact => "exact",
        }
    }
}

/// A shaft angle over one integrator step, angle(θ) = gain·(c·q(θ) − offset) \[rad\], θ ∈ [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShaftCurve {
    /// ρ₁ … ρ₅ of the interpolant ([`DenseOutput::functional`]), scaled and offset.
    rho: [f64; 5],
    t_start: f64,
    span: f64,
}

impl ShaftCurve {
    /// The curve of gain·(c·q − offset) on `dense`'s step; `None` on a degenerate one.
    #[must_use]
    pub fn new(dense: &DenseOutput<DIM>, c: &[f64; 4], gain: f64, offset: f64) -> Option<Self> {
        Self::scaled(dense, dense.functional(&nalgebra::Vector4::from(*c)), gain, offset)
    }

    /// [`ShaftCurve::new`] for the difference of two coordinates, gain·(q_i − q_j − offset): the
    /// relative angles the encoders read. The same bits as `new` with c = e_i − e_j (its products
    /// by 0 and ±1 are exact and its sums of ±0 change nothing), without the general dot
    /// products (tested).
    #[must_use]
    #[inline]
    pub fn difference(dense: &DenseOutput<DIM>, i: usize, j: usize, gain: f64, offset: f64) -> Option<Self> {
        let r = dense.coefficients();
        Self::scaled(dense, core::array::from_fn(|k| r[k][i] - r[k][j]), gain, offset)
    }

    /// The curve gain·(ρ − offset) from a functional's interpolant ρ on `dense`'s step.
    #[inline]
    fn scaled(dense: &DenseOutput<DIM>, mut rho: [f64; 5], gain: f64, offset: f64) -> Option<Self> {
        let span = dense.span();
        if span == 0.0 {
            return None;
        }
        rho[0] -= offset;
        Some(Self { rho: rho.map(|r| gain * r), t_start: dense.t_start(), span })
    }

    /// θ at time t.
    #[must_use]
    pub fn theta(&self, t: f64) -> f64 {
        (t - self.t_start) / self.span
    }

    /// Time at θ \[s\].
    #[must_use]
    pub fn time(&self, theta: f64) -> f64 {
        self.t_start + theta * self.span
    }

    /// The angle at θ \[rad\].
    #[must_use]
    #[inline]
    pub fn angle(&self, s: f64) -> f64 {
        let [r1, r2, r3, r4, r5] = self.rho;
        let p = s * (1.0 - s);
        r1 + s * r2 + p * (r3 + s * r4 + p * r5)
    }

    /// d angle / dθ \[rad\].
    #[must_use]
    #[inline]
    pub fn slope(&self, s: f64) -> f64 {
        let [_, r2, r3, r4, r5] = self.rho;
        let p = s * (1.0 - s);
        let dp = 1.0 - 2.0 * s;
        r2 + dp * (r3 + s * r4 + p * r5) + p * (r4 + dp * r5)
    }

    /// θ in [lo, hi] where the angle is `b`, the curve monotone there with `b` between its ends
    /// (safeguarded Newton from the chord's guess; the nearer end if `b` is just outside, as
    /// rounding can put it).
    #[must_use]
    pub fn solve(&self, b: f64, lo: f64, hi: f64) -> f64 {
        let (mut a, mut c) = (lo, hi);
        let (fa, fc) = (self.angle(a) - b, self.angle(c) - b);
        if fa == 0.0 {
            return a;
        }
        if fa.signum() == fc.signum() {
            return if fa.abs() <= fc.abs() { a } else { c };
        }
        let rising = fc > fa;
        // To SOLVE_TIME_TOL in time: a fraction of the clock tick far below it.
        let tol = (SOLVE_TIME_TOL / self.span).max(1e-15);
        let mut s = a + (c - a) * (fa / (fa - fc));
        for _ in 0..40 {
            let f = self.angle(s) - b;
            if f == 0.0 {
                return s;
            }
            // Keep the bracket: [a, c] with angle − b < 0 at the low side of a rising curve.
            if (f < 0.0) == rising {
                a = s;
            } else {
                c = s;
            }
            let d = self.slope(s);
            let mut next = s - f / d;
            if !(next > a && next < c) {
                next = 0.5 * (a + c);
            }
            let done = (next - s).abs() < tol;
            s = next;
            if done || c - a < tol {
                break;
            }
        }
        s
    }

    /// Whether the curve is monotone on the whole step by its coefficients alone: the slope's
    /// variable part is within |ρ₃| + |ρ₄| + |ρ₅|/4 + (|ρ₄| + |ρ₅|)/4 of ρ₂.
    #[must_use]
    #[inline]
    pub fn surely_monotone(&self) -> bool {
        let [_, r2, r3, r4, r5] = self.rho.map(f64::abs);
        r2 > r3 + 1.25 * r4 + 0.5 * r5
    }

    /// Bounds [lo, hi] of the angle over the whole step ([`interpolant_range`], as
    /// [`DenseOutput::bound`]).
    #[must_use]
    #[inline]
    pub fn range(&self) -> (f64, f64) {
        interpolant_range(&self.rho)
    }

    /// The θ in (lo, hi) where the slope changes sign, in order (the slope is a cubic: at most
    /// three; see the module docs). A grid point where the slope is exactly zero (a shaft at
    /// rest at the step's start) is passed over: the sign is compared with the last nonzero one.
    #[must_use]
    pub fn reversals(&self, lo: f64, hi: f64) -> ([f64; 8], usize) {
        const GRID: usize = 8;
        let mut out = [0.0; 8];
        let mut n = 0;
        if self.surely_monotone() {
            return (out, n);
        }
        let mut a = lo;
        let mut da = self.slope(a);
        if da == 0.0 {
            // At rest at the start: the direction it leaves in.
            da = self.slope(lo + (hi - lo) * 1e-6);
        }
        for k in 1..=GRID {
            let b = lo + (hi - lo) * (k as f64 / GRID as f64);
            let db = self.slope(b);
            if db == 0.0 || db.is_nan() {
                continue;
            }
            if da == 0.0 {
                (a, da) = (b, db);
                continue;
            }
            if da.signum() != db.signum() && n < out.len() {
                // Bisection on the slope.
                let (mut x0, mut x1, mut d0) = (a, b, da);
                for _ in 0..45 {
                    let m = 0.5 * (x0 + x1);
                    let dm = self.slope(m);
                    if dm == 0.0 {
                        x0 = m;
                        x1 = m;
                        break;
                    }
                    if dm.signum() == d0.signum() {
                        x0 = m;
                        d0 = dm;
                    } else {
                        x1 = m;
                    }
                }
                out[n] = 0.5 * (x0 + x1);
                n += 1;
            }
            a = b;
            da = db;
        }
        (out, n)
    }
}

/// Feeds `generator` the curve from θ = `lo` to `hi`, piece by monotone piece, each boundary
/// stamped at its exact crossing; `sink` gets the edges in time order. Nothing when the curve,
/// widened by `margin` \[rad\] (the rounding between its bound and its values), stays between
/// the generator's boundaries around its last angle.
pub fn feed_exact(generator: &mut EdgeGenerator, curve: &ShaftCurve, lo: f64, hi: f64, margin: f64, mut sink: impl FnMut(Edge)) {
    let (a, b) = curve.range();
    if generator.quiet_over(a - margin, b + margin) {
        return;
    }
    let (turns, n) = curve.reversals(lo, hi);
    let mut from = lo;
    for &to in turns[..n].iter().chain(core::iter::once(&hi)) {
        // The piece is monotone and its boundaries come in time order: each one's crossing is
        // searched for after the last one's (the same roots to the solver's tolerance, found
        // from a nearer start).
        let after = core::cell::Cell::new(from);
        let solve = |b: f64| {
            let s = curve.solve(b, after.get(), to);
            after.set(s);
            curve.time(s)
        };
        generator.advance_along(curve.time(to), curve.angle(to), solve, &mut sink);
        from = to;
    }
}
