//! Quadrature edges from a continuous shaft angle, with the imperfections of §IV-C-2: high time ≠
//! low time (duty cycle) and an A–B phase that is not 90°.
//!
//! Model: in cycle units u = θ·CPR/(2π), channel A is high for frac(u) ∈ [0, d_A) and channel B
//! is high for frac(u − φ_B) ∈ [0, d_B). So within one cycle the four boundaries are A↑ at 0,
//! B↑ at φ_B, A↓ at d_A, B↓ at φ_B + d_B (forward order; crossed backwards they give the opposite
//! polarity). Ideal: d_A = d_B = 0.5, φ_B = 90°. With unequal duty cycles the A→B phase differs
//! between rising (φ_B) and falling (φ_B + d_B − d_A) edges, as the paper describes.
//!
//! The generator is fed angle samples; between two samples the angle is interpolated linearly to
//! locate each boundary crossing, and the edge is stamped with the first clock tick at or after
//! the crossing, `tick = ⌈t·f_clock⌉` (a capture register latching on the next clock edge). For a
//! smooth angle the interpolation error is second order in the sample spacing.

// core has no inherent f64 math; with std linked (unit tests) the import is unused.
#[allow(unused_imports)]
use nalgebra::ComplexField;

use crate::encoder::{Channel, Edge, Levels, Polarity};
use crate::error::ConfigError;

/// Duty cycles and phase of the two channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderImperfections {
    /// Fraction of a cycle channel A is high [-]. Ideal 0.5.
    pub duty_a: f64,
    /// Fraction of a cycle channel B is high [-]. Ideal 0.5.
    pub duty_b: f64,
    /// Electrical phase from A↑ to B↑ \[deg\]. Ideal 90.
    pub phase_b_deg: f64,
}

impl EncoderImperfections {
    /// Square waves in exact quadrature.
    pub const IDEAL: Self = Self {
        duty_a: 0.5,
        duty_b: 0.5,
        phase_b_deg: 90.0,
    };

    /// The "10 % duty-cycle error, 10° phase error" case of issue 4: A high 55 % of the cycle,
    /// B high 45 % (10 % of the nominal 50 %, in opposite directions), B↑ 100° after A↑.
    pub const TEN_PERCENT_TEN_DEGREES: Self = Self {
        duty_a: 0.55,
        duty_b: 0.45,
        phase_b_deg: 100.0,
    };

    /// The four boundaries in cycle units in forward order, with the channel and the polarity
    /// seen when crossing forward, if they give a valid quadrature sequence.
    fn boundaries(&self) -> Result<[(f64, Channel, Polarity); 4], ConfigError> {
        let phase = self.phase_b_deg / 360.0;
        let b_fall = phase + self.duty_b;
        let ordered = 0.0 < phase && phase < self.duty_a && self.duty_a < b_fall && b_fall < 1.0;
        if !(ordered && self.duty_a.is_finite() && self.duty_b.is_finite()) {
            return Err(ConfigError::InvalidQuadrature);
        }
        Ok([
            (0.0, Channel::A, Polarity::Rising),
            (phase, Channel::B, Polarity::Rising),
            (self.duty_a, Channel::A, Polarity::Falling),
            (b_fall, Channel::B, Polarity::Falling),
        ])
    }
}

impl Default for EncoderImperfections {
    fn default() -> Self {
        Self::IDEAL
    }
}

/// 2⁵² cycles: beyond it f64 can no longer step by one cycle, so the crossing loops could not
/// advance; such angles (or a non-finite one) produce no edges.
const LIMIT: f64 = 4_503_599_627_370_496.0;

/// ⌊x⌋ for |x| < 2⁵² (every use below is behind that bound, `LIMIT`): by the truncating
/// conversion, one instruction on x86-64 where `f64::floor` is a library call without SSE4.1.
/// The same value as `x.floor()` but for the sign of a zero (−0 → +0), which only ever meets
/// comparisons and sums here.
#[inline]
fn floor_small(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

/// ⌈x⌉ for |x| < 2⁵², as [`floor_small`] (the sign of a zero aside; the caller checks the bound).
#[inline]
fn ceil_small(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t < x { t + 1.0 } else { t }
}

/// Generates edges from angle samples, see the module doc.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeGenerator {
    cpr: f64,
    clock_hz: f64,
    boundaries: [(f64, Channel, Polarity); 4],
    duty_a: f64,
    phase_b: f64,
    duty_b: f64,
    last: Option<(f64, f64)>,
    /// [lo, hi): the boundaries on either side of the last sample (lo ≤ u < hi); a next sample
    /// in it crosses none, so `advance` returns without the loops (NaN when unknown).
    quiet: (f64, f64),
}

impl EdgeGenerator {
    /// A generator for an encoder of `cpr` cycles per revolution stamping edges with a clock of
    /// `clock_hz` \[Hz\].
    ///
    /// # Errors
    /// [`ConfigError::NotPositive`] for a zero `cpr`/`clock_hz`,
    /// [`ConfigError::InvalidQuadrature`] for imperfections that break the edge order.
    pub fn new(
        cpr: u32,
        clock_hz: u64,
        imperfections: EncoderImperfections,
    ) -> Result<Self, ConfigError> {
        if cpr == 0 {
            return Err(ConfigError::NotPositive { name: "cpr" });
        }
        if clock_hz == 0 {
            return Err(ConfigError::NotPositive { name: "clock_hz" });
        }
        Ok(Self {
            cpr: cpr as f64,
            clock_hz: clock_hz as f64,
            boundaries: imperfections.boundaries()?,
            duty_a: imperfections.duty_a,
            phase_b: imperfections.phase_b_deg / 360.0,
            duty_b: imperfections.duty_b,
            last: None,
            quiet: (f64::NAN, f64::NAN),
        })
    }

    /// The channel levels at shaft angle `angle` \[rad\].
    #[must_use]
    pub fn levels_at(&self, angle: f64) -> Levels {
        let u = angle * self.cpr / core::f64::consts::TAU;
        let frac = |x: f64| x - x.floor();
        Levels {
            a: frac(u) < self.duty_a,
            b: frac(u - self.phase_b) < self.duty_b,
        }
    }

    /// Starts at time `t` \[s\] and angle `angle` \[rad\]; returns the levels there (give them to
    /// the estimator's constructor).
    pub fn start(&mut self, t: f64, angle: f64) -> Levels {
        let u = angle * self.cpr / core::f64::consts::TAU;
        self.last = Some((t, u));
        self.quiet = self.bracket(u);
        self.levels_at(angle)
    }

    /// Whether every shaft angle in [lo, hi] \[rad\] lies between the same two boundaries as the
    /// last sample, so that samples there would produce no edge (lo ≤ hi; false before
    /// [`EdgeGenerator::start`]).
    #[must_use]
    pub fn quiet_over(&self, lo: f64, hi: f64) -> bool {
        let scale = self.cpr / core::f64::consts::TAU;
        self.last.is_some() && self.quiet.0 <= lo * scale && hi * scale < self.quiet.1
    }

    /// The boundaries around cycle position u: the largest at or below it and the smallest above
    /// it, computed as `advance` computes them (n + offset, n = ⌊u⌋). NaN beyond 2^52 cycles.
    fn bracket(&self, u: f64) -> (f64, f64) {
        if !(u.abs() < LIMIT) {
            return (f64::NAN, f64::NAN);
        }
        let n = floor_small(u);
        let (mut lo, mut hi) = (n, n + 1.0);
        for &(offset, _, _) in &self.boundaries {
            let b = n + offset;
            if b <= u {
                lo = lo.max(b);
            } else {
                hi = hi.min(b);
            }
        }
        (lo, hi)
    }

    /// Advances to time `t` \[s\] (≥ the previous sample's) and angle `angle` \[rad\], calling `sink`
    /// with every edge crossed since the previous sample, in time order. The first call without
    /// [`Self::start`] only starts. Angles beyond 2⁵² cycles, or not finite, give no edges.
    #[inline]
    pub fn advance(&mut self, t: f64, angle: f64, sink: impl FnMut(Edge)) {
        let u1 = angle * self.cpr / core::f64::consts::TAU;
        let Some((t0, u0)) = self.last.replace((t, u1)) else {
            return;
        };
        // The common case at a fine sampling: no boundary in between (inlined; the rest is not).
        if self.quiet.0 <= u1 && u1 < self.quiet.1 {
            return;
        }
        self.cross(t0, u0, t, u1, sink);
    }

    /// Advances to time `t` \[s\] and angle `angle` \[rad\] along a stretch on which the shaft
    /// angle was monotone since the previous call, stamping each boundary crossed at
    /// `time_of(b)`: the time \[s\] the shaft passed angle b \[rad\] (the caller's root of its
    /// own angle curve), instead of [`EdgeGenerator::advance`]'s linear interpolation between
    /// samples. The first call without [`Self::start`] only starts.
    #[inline]
    pub fn advance_along(&mut self, t: f64, angle: f64, time_of: impl Fn(f64) -> f64, sink: impl FnMut(Edge)) {
        let u1 = angle * self.cpr / core::f64::consts::TAU;
        let Some((_, u0)) = self.last.replace((t, u1)) else {
            return;
        };
        if self.quiet.0 <= u1 && u1 < self.quiet.1 {
            return;
        }
        let per_cycle = core::f64::consts::TAU / self.cpr;
        self.cross_with(u0, u1, |b| time_of(b * per_cycle), sink);
    }

    /// The edges between samples (t0, u0) and (t, u1) in cycle units, after the quiet test failed.
    #[inline(never)]
    fn cross(&mut self, t0: f64, u0: f64, t: f64, u1: f64, sink: impl FnMut(Edge)) {
        self.cross_with(u0, u1, |b| t0 + (b - u0) / (u1 - u0) * (t - t0), sink);
    }

    /// The edges crossed from u0 to u1 (cycle units), boundary b at time `time_of(b)` \[s\].
    #[inline]
    fn cross_with(&mut self, u0: f64, u1: f64, time_of: impl Fn(f64) -> f64, mut sink: impl FnMut(Edge)) {
        self.quiet = self.bracket(u1);
        if !(u1.abs() < LIMIT && u0.abs() < LIMIT) || u1 == u0 {
            return;
        }
        let stamp = |b: f64| {
            let ticks = time_of(b) * self.clock_hz;
            (if ticks.abs() < LIMIT { ceil_small(ticks) } else { ticks.ceil() }).max(0.0) as u64
        };
        let flip = |p: Polarity| match p {
            Polarity::Rising => Polarity::Falling,
            Polarity::Falling => Polarity::Rising,
        };
        if u1 > u0 {
            // Crossing forward: boundary b with u0 < b ≤ u1 (the level function is right-continuous).
            let mut n = floor_small(u0);
            while n <= u1 {
                for &(offset, channel, polarity) in &self.boundaries {
                    let b = n + offset;
                    if b > u0 && b <= u1 {
                        sink(Edge::new(channel, polarity, stamp(b)));
                    }
                }
                n += 1.0;
            }
        } else {
            // Crossing backward: boundary b with u1 < b ≤ u0, in descending order.
            let mut n = floor_small(u0);
            let last = floor_small(u1);
            while n >= last {
                for &(offset, channel, polarity) in self.boundaries.iter().rev() {
                    let b = n + offset;
                    if b > u1 && b <= u0 {
                        sink(Edge::new(channel, flip(polarity), stamp(b)));
                    }
                }
                n -= 1.0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::vec::Vec;

    #[test]
    fn the_small_floor_and_ceil_are_the_library_s() {
        let mut x: f64 = -3.0e15;
        let mut cases: Vec<f64> = Vec::new();
        while x < 3.0e15 {
            // x and its neighbours a few ulp away (`next_up` is newer than the crate's MSRV).
            cases.extend([x, x * (1.0 + f64::EPSILON), x * (1.0 - f64::EPSILON), -x]);
            x = if x.abs() < 1e-3 { x + 1.7e-4 } else { x * if x < 0.0 { 0.93 } else { 1.07 } };
        }
        cases.extend([0.5, -0.5, 0.0, -0.0, 1.0 - f64::EPSILON, -1.0 + f64::EPSILON / 2.0, 4_503_599_627_370_495.5, -4_503_599_627_370_495.5]);
        for x in cases {
            assert!(x.abs() < super::LIMIT);
            // Equal as numbers (a zero's sign aside: −0 and +0 compare equal).
            assert_eq!(super::floor_small(x), x.floor(), "floor {x:e}");
            assert_eq!(super::ceil_small(x), x.ceil(), "ceil {x:e}");
        }
    }

    use super::*;
    use crate::encoder::{Direction, QuadratureDecoder};

    fn edges(generator: &mut EdgeGenerator, samples: &[(f64, f64)]) -> Vec<Edge> {
        let mut out = Vec::new();
        for &(t, a) in samples {
            generator.advance(t, a, |e| out.push(e));
        }
        out
    }

    #[test]
    fn ideal_edges_are_evenly_spaced_and_decode_forward() {
        let mut g = EdgeGenerator::new(360, 40_000_000, EncoderImperfections::IDEAL).unwrap();
        let cycle = core::f64::consts::TAU / 360.0;
        let levels = g.start(0.0, 0.1 * cycle);
        let samples: Vec<_> = (1..=1000)
            .map(|k| (k as f64 * 1e-4, 0.1 * cycle + k as f64 * 1e-4))
            .collect();
        let out = edges(&mut g, &samples);
        let mut d = QuadratureDecoder::new(levels);
        for e in &out {
            assert_eq!(d.accept(*e).unwrap().direction, Direction::Forward);
        }
        // 0.1 rad at 4·360 counts per revolution.
        assert_eq!(
            d.count(),
            (0.1 * 1440.0 / core::f64::consts::TAU + 0.1 * 4.0).floor() as i64
        );
        for w in out.windows(2) {
            let dt = w[1].tick as i64 - w[0].tick as i64;
            let nominal = cycle / 4.0 / 1.0 * 40e6;
            assert!(
                (dt as f64 - nominal).abs() <= 1.0,
                "dt {dt}, nominal {nominal}"
            );
        }
    }

    #[test]
    fn back_and_forth_returns_to_same_count_and_levels() {
        let mut g = EdgeGenerator::new(
            100,
            1_000_000,
            EncoderImperfections::TEN_PERCENT_TEN_DEGREES,
        )
        .unwrap();
        let levels = g.start(0.0, 0.013);
        let mut d = QuadratureDecoder::new(levels);
        let path = [0.2, -0.3, 0.05, 0.013];
        for (k, &a) in path.iter().enumerate() {
            g.advance((k + 1) as f64, a, |e| {
                d.accept(e).unwrap();
            });
            assert_eq!(d.levels(), g.levels_at(a));
        }
        assert_eq!(d.count(), 0);
    }

    #[test]
    fn rejects_impossible_imperfections() {
        let bad = EncoderImperfections {
            duty_a: 0.2,
            duty_b: 0.5,
            phase_b_deg: 90.0,
        };
        assert_eq!(
            EdgeGenerator::new(100, 1, bad),
            Err(ConfigError::InvalidQuadrature)
        );
    }
}
