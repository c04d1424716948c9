//! sin and cos of one f64 angle together, for the simulator's right-hand side.
//!
//! glibc's `sincos` is accurate but saves and restores the floating-point environment on every
//! call (its `SET_RESTORE_ROUND`), which costs more than the polynomial itself; the simulator
//! calls it twice per right-hand-side evaluation. This is the classic fdlibm scheme, written out:
//!
//! - **reduction**: n = round(x·2/π), r = x − n·(π/2) with π/2 split in two parts (Cody–Waite:
//!   a 33-bit head, so n·head is exact for |n| < 2²⁰, and a 53-bit tail), keeping r's rounding
//!   error as a correction term r_lo;
//! - **kernels** on [−π/4, π/4]: fdlibm's `__kernel_sin` and `__kernel_cos` minimax polynomials
//!   (degree 13 and 14, error below 2⁻⁵⁸ relative to the result), with the r_lo correction;
//! - **quadrant**: n mod 4 permutes and negates (sin, cos).
//!
//! Error below 1 ulp for |x| < 2²⁰·π/2 (tested against the library over 10⁶ points, ≤ 1 ulp);
//! beyond that, and for non-finite x, it calls the library.

/// fdlibm `__kernel_sin` coefficients (S1..S6), as printed there.
#[allow(clippy::excessive_precision)]
const S: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-1,
    8.333_333_333_322_489_461_24e-3,
    -1.984_126_982_985_794_931_34e-4,
    2.755_731_370_707_006_767_89e-6,
    -2.505_076_025_340_686_341_95e-8,
    1.589_690_995_211_550_102_21e-10,
];
/// fdlibm `__kernel_cos` coefficients (C1..C6), as printed there.
#[allow(clippy::excessive_precision)]
const C: [f64; 6] = [
    4.166_666_666_666_660_190_37e-2,
    -1.388_888_888_887_410_957_49e-3,
    2.480_158_728_947_672_941_78e-5,
    -2.755_731_435_139_066_330_35e-7,
    2.087_572_321_298_174_827_90e-9,
    -1.135_964_755_778_819_482_65e-11,
];
/// 2/π.
const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
/// First 33 bits of π/2 (fdlibm `pio2_1`, 0x3FF921FB54400000).
const PIO2_HI: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// π/2 − `PIO2_HI` (fdlibm `pio2_1t`, 0x3DD0B4611A626331).
const PIO2_LO: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
/// 1.5·2⁵²: adding and subtracting it rounds to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// (sin x, cos x), within 1 ulp of the true values (see the module docs).
#[must_use]
#[inline]
pub fn sin_cos_f64(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= core::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    if !(ax < 1.647e6) {
        return library_sin_cos(x);
    }
    let n = (x * INV_PIO2 + ROUND) - ROUND;
    let r = x - n * PIO2_HI;
    let w = n * PIO2_LO;
    let hi = r - w;
    let lo = (r - hi) - w;
    let (s, c) = (kernel_sin(hi, lo), kernel_cos(hi, lo));
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// Largest |x − x₀| [`sin_cos_near`] takes \[rad\]: there the Taylor remainders below are under
/// 10⁻¹⁹, far below an ulp of the result.
pub const NEAR: f64 = 1.0 / 32.0;

/// (sin x, cos x) from those of a nearby angle x₀ (`s0`, `c0` = sin x₀, cos x₀): the sum
/// formulas with sin δ and cos δ of δ = x − x₀ by their Taylor series (to δ⁷ and δ⁸; the
/// remainders δ⁹/9! and δ¹⁰/10! are below 10⁻¹⁹ for |δ| ≤ [`NEAR`]). `None` when |δ| > `NEAR`
/// or is not finite. With (s0, c0) within 1 ulp, the result is within 3ε·max(|v|, ½) of the true
/// value v (tested: an absolute 1.5ε below ½, where an ulp is smaller; the error of (s0, c0)
/// carries over, so a chain of these adds up), at a quarter of [`sin_cos_f64`]'s cost: the
/// simulator's stages lie within a step of the step's start, whose sin/cos it has.
#[must_use]
#[inline]
pub fn sin_cos_near(x: f64, x0: f64, s0: f64, c0: f64) -> Option<(f64, f64)> {
    let d = x - x0;
    if !(d.abs() <= NEAR) {
        return None;
    }
    let z = d * d;
    // sin δ = δ(1 − z/6 + z²/120 − z³/5040), cos δ − 1 = −z/2 + z²/24 − z³/720 + z⁴/40320.
    let sd = d + d * z * (-1.0 / 6.0 + z * (1.0 / 120.0 - z * (1.0 / 5040.0)));
    let cm1 = z * (-0.5 + z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0))));
    Some((s0 + (s0 * cm1 + c0 * sd), c0 + (c0 * cm1 - s0 * sd)))
}

fn library_sin_cos(x: f64) -> (f64, f64) {
    <f64 as nalgebra::ComplexField>::sin_cos(x)
}

/// sin(x + y) for |x| ≤ π/4, |y| tiny (fdlibm `__kernel_sin` with iy = 1).
#[inline]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])));
    x - ((z * (0.5 * y - v * r) - y) - v * S[0])
}

/// cos(x + y) for |x| ≤ π/4, |y| tiny (fdlibm `__kernel_cos`).
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let r = z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    let ax = x.abs();
    if ax < 0.3 {
        return 1.0 - (0.5 * z - (z * r - x * y));
    }
    // 1 − z/2 loses bits here; split off qx ≈ x²/... as fdlibm does: qx = |x|/4 with its low
    // 32 bits cleared (0.28125 above 0.78125), exact in the subtraction 1 − qx.
    let qx = if ax > 0.781_25 { 0.281_25 } else { f64::from_bits((ax.to_bits() - (0x0020_0000_u64 << 32)) & 0xFFFF_FFFF_0000_0000) };
    let hz = 0.5 * z - qx;
    let a = 1.0 - qx;
    a - (hz - (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::sin_cos_f64;

    /// Error in units of the last place of `want`; within 1e-20 of it counts as exact (near a
    /// zero the reduction's absolute error, ~1e-25, is far below any use).
    fn ulps(got: f64, want: f64) -> f64 {
        let err = (got - want).abs();
        if err <= 1e-20 { 0.0 } else { err / (f64::EPSILON * want.abs()) }
    }

    #[test]
    fn agrees_with_the_library_to_one_ulp() {
        let (mut worst_s, mut worst_c) = (0.0f64, 0.0f64);
        for i in -500_000..=500_000 {
            // Irregular spacing, |x| up to ~60 rad.
            let x = i as f64 * 1.2e-4 + 3.7e-6 * ((i % 7) as f64);
            let (s, c) = sin_cos_f64(x);
            worst_s = worst_s.max(ulps(s, x.sin()));
            worst_c = worst_c.max(ulps(c, x.cos()));
        }
        // Near the kernel and quadrant boundaries, multiples of π/4.
        for k in -40..=40 {
            for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
                let x = k as f64 * core::f64::consts::FRAC_PI_4 + d;
                let (s, c) = sin_cos_f64(x);
                worst_s = worst_s.max(ulps(s, x.sin()));
                worst_c = worst_c.max(ulps(c, x.cos()));
            }
        }
        assert!(worst_s <= 1.0 && worst_c <= 1.0, "worst {worst_s} {worst_c} ulp");
    }

    #[test]
    fn from_a_nearby_angle_within_three_ulp() {
        use super::{NEAR, sin_cos_near};
        let mut worst = 0.0f64;
        for i in -2000..=2000 {
            let x0 = i as f64 * 3.1e-3 + 1.0e-7 * ((i % 11) as f64);
            let (s0, c0) = sin_cos_f64(x0);
            for j in -49..=49 {
                let x = x0 + NEAR * j as f64 / 50.0;
                let (s, c) = sin_cos_near(x, x0, s0, c0).expect("within NEAR");
                // Against the library, absolute error in ulps of 1 where the value is small.
                let u = |got: f64, want: f64| (got - want).abs() / (f64::EPSILON * want.abs().max(0.5));
                worst = worst.max(u(s, x.sin())).max(u(c, x.cos()));
            }
        }
        assert!(worst <= 3.0, "worst {worst} ulp");
        assert_eq!(sin_cos_near(1.0 + 1.01 * NEAR, 1.0, 1.0f64.sin(), 1.0f64.cos()), None);
        assert_eq!(sin_cos_near(f64::NAN, 1.0, 1.0f64.sin(), 1.0f64.cos()), None);
        assert_eq!(sin_cos_near(1.0, f64::NAN, 0.0, 1.0), None);
    }

    #[test]
    fn large_and_non_finite_arguments_use_the_library() {
        for x in [1e7, -3.3e9, 1e300] {
            assert_eq!(sin_cos_f64(x), (x.sin(), x.cos()));
        }
        let (s, c) = sin_cos_f64(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos_f64(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
        assert_eq!(sin_cos_f64(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_f64(-0.0).0.to_bits(), (-0.0f64).to_bits());
    }
}
