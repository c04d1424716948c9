//! The scalar bound used across the workspace.

use nalgebra::RealField;

/// A real scalar the core crates are generic over: `f32` for firmware, `f64` for design and
/// simulation (the only two implementations).
///
/// A bundle of nalgebra's [`RealField`] and `Copy` plus the conversions and the one function that
/// firmware needs without going through `f64`: on a Cortex-M4F, f64 arithmetic is emulated in
/// software, so `f32` code must not convert integers through `f64` on every step.
pub trait Real: RealField + Copy {
    /// Converts an `f64` constant into this scalar (rounding for `f32`).
    #[must_use]
    #[inline]
    fn lit(x: f64) -> Self {
        nalgebra::convert(x)
    }

    /// Converts this scalar to `f64` (exact for both `f32` and `f64`).
    #[must_use]
    #[inline]
    fn to_f64(self) -> f64 {
        // f32 and f64 are both subsets of f64, so the conversion never fails for them.
        self.to_subset().unwrap_or(f64::NAN)
    }

    /// `true` when the value is neither infinite nor NaN.
    #[must_use]
    #[inline]
    fn finite(self) -> bool {
        self.to_f64().is_finite()
    }

    /// An unsigned integer (counts, clock ticks) as this scalar, rounded once.
    #[must_use]
    fn from_ticks(x: u64) -> Self;

    /// A signed integer (encoder counts) as this scalar, rounded once.
    #[must_use]
    fn from_counts(x: i64) -> Self;

    /// sin x. For `f64` the library sine; for `f32` a single-precision evaluation (Cody–Waite
    /// reduction by π/2 and minimax polynomials on [−π/4, π/4], error below 2·10⁻⁷ for
    /// |x| < 10⁴) that needs no `f64`, unlike libm's `sinf`.
    #[must_use]
    fn sin_single(self) -> Self;

    /// (sin x, cos x) by the same single-precision evaluation as [`Real::sin_single`] for `f32`
    /// (one reduction, both polynomials), the library's for `f64`. What the firmware's filter
    /// uses to rotate the accelerometer by θ*: on the M4 it keeps libm's `sincosf` and its
    /// large-argument reduction (6.8 KB of `.text`) out of the image.
    #[must_use]
    fn sin_cos_single(self) -> (Self, Self);

    /// (sin x, cos x) for the simulator's right-hand side: for `f64`
    /// [`crate::trig::sin_cos_f64`] (within 1 ulp, without the library's floating-point
    /// environment switches), for `f32` the library's.
    #[must_use]
    #[inline]
    fn sin_cos_model(self) -> (Self, Self) {
        self.sin_cos()
    }
}

impl Real for f64 {
    #[inline]
    fn from_ticks(x: u64) -> Self {
        x as f64
    }

    #[inline]
    fn from_counts(x: i64) -> Self {
        x as f64
    }

    #[inline]
    fn sin_single(self) -> Self {
        <f64 as nalgebra::ComplexField>::sin(self)
    }

    #[inline]
    fn sin_cos_single(self) -> (Self, Self) {
        <f64 as nalgebra::ComplexField>::sin_cos(self)
    }

    #[inline]
    fn sin_cos_model(self) -> (Self, Self) {
        crate::trig::sin_cos_f64(self)
    }
}

impl Real for f32 {
    #[inline]
    fn from_ticks(x: u64) -> Self {
        x as f32
    }

    #[inline]
    fn from_counts(x: i64) -> Self {
        x as f32
    }

    fn sin_single(self) -> Self {
        sin_f32(self)
    }

    fn sin_cos_single(self) -> (Self, Self) {
        sin_cos_f32(self)
    }
}

/// Single-precision sine (see [`Real::sin_single`]); NaN for non-finite input and for
/// |x| ≥ 10⁶ (see [`sin_cos_f32`]).
#[must_use]
pub fn sin_f32(x: f32) -> f32 {
    sin_cos_f32(x).0
}

/// Single-precision (sin x, cos x): Cody–Waite reduction by π/2 and minimax polynomials on
/// [−π/4, π/4], error below 2·10⁻⁷ for |x| < 10⁴, no `f64` and no library call.
///
/// NaN for non-finite x and for |x| ≥ 10⁶: there an f32 angle's spacing is 0.06 rad and its
/// sine is noise, and a NaN is what the callers' checks catch (the firmware sends its safe
/// command) — rather than a libm reduction that would bring 4 KB of tables into the image for
/// inputs that only a fault produces.
#[must_use]
pub fn sin_cos_f32(x: f32) -> (f32, f32) {
    if !(x.abs() < 1.0e6) {
        return (f32::NAN, f32::NAN);
    }
    const TWO_OVER_PI: f32 = core::f32::consts::FRAC_2_PI;
    // π/2 split so that k·PIO2_HI is exact for |k| < 2^12.
    const PIO2_HI: f32 = 1.570_312_5;
    const PIO2_LO: f32 = 4.838_267_9e-4;
    let y = x * TWO_OVER_PI;
    let k = (y + if y < 0.0 { -0.5 } else { 0.5 }) as i32;
    let kf = k as f32;
    let r = (x - kf * PIO2_HI) - kf * PIO2_LO;
    let r2 = r * r;
    // Minimax coefficients on [−π/4, π/4] (as in the Cephes single-precision sinf/cosf).
    let s = r + r * r2 * (-1.666_665_5e-1 + r2 * (8.332_161e-3 + r2 * -1.951_529_6e-4));
    let c = 1.0 - 0.5 * r2 + r2 * r2 * (4.166_664_6e-2 + r2 * (-1.388_731_6e-3 + r2 * 2.443_315_7e-5));
    match k & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::{sin_cos_f32, sin_f32};

    #[test]
    fn single_precision_cosine_is_accurate() {
        let mut worst = 0.0f64;
        for i in -200_000..=200_000 {
            let x = i as f64 * 1e-3 + 0.000_37;
            let (s, c) = sin_cos_f32(x as f32);
            assert_eq!(s, sin_f32(x as f32));
            worst = worst.max((f64::from(c) - f64::from(x as f32).cos()).abs());
        }
        assert!(worst < 2e-7, "worst error {worst:e}");
    }

    #[test]
    fn single_precision_sine_is_accurate() {
        let mut worst = 0.0f64;
        for i in -200_000..=200_000 {
            let x = i as f64 * 1e-3 + 0.000_37;
            let got = f64::from(sin_f32(x as f32));
            let want = f64::from(x as f32).sin();
            worst = worst.max((got - want).abs());
        }
        assert!(worst < 2e-7, "worst error {worst:e}");
        assert!(sin_f32(f32::NAN).is_nan() && sin_f32(f32::INFINITY).is_nan());
        assert!(sin_f32(2.0e6).is_nan() && sin_cos_f32(-1.0e7).1.is_nan());
        assert_eq!(sin_f32(0.0), 0.0);
    }
}
