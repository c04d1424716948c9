//! The matrix exponential e^A by scaling and squaring with a degree-13 Padé approximant
//! (Higham, "The scaling and squaring method for the matrix exponential revisited", SIAM J.
//! Matrix Anal. Appl. 26(4), 2005, Algorithm 2.3 with m = 13 only).
//!
//! With s = max(0, ⌈log₂(‖A‖₁ / θ₁₃)⌉), θ₁₃ = 5.371920351148152, e^A = r₁₃(A / 2ˢ)^(2ˢ), where
//! r₁₃ = q⁻¹ p is the [13/13] Padé approximant. Backward error is at unit roundoff in f64 for every
//! ‖A‖. No heap: any fixed size `SMatrix<T, N, N>`.

use nalgebra::{Const, DimMin, SMatrix};
use sb_model::Real;

/// Padé [13/13] numerator coefficients b₀..b₁₃ (Higham 2005, Table 2.3 / eq 2.13).
const B13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// θ₁₃: the largest ‖A‖₁ for which r₁₃(A) is accurate to unit roundoff in double precision.
const THETA_13: f64 = 5.371_920_351_148_152;

/// e^A, or `None` if A has a non-finite entry (or the Padé denominator is singular, which
/// cannot happen for finite A after scaling).
#[must_use]
pub fn expm<T: Real, const N: usize>(a: &SMatrix<T, N, N>) -> Option<SMatrix<T, N, N>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    if !a.iter().all(|x| x.finite()) {
        return None;
    }
    let norm1 = a.column_iter().map(|c| c.iter().fold(T::zero(), |s, x| s + x.abs())).fold(T::zero(), T::max);
    let ratio = norm1.to_f64() / THETA_13;
    let squarings: i32 = if ratio > 1.0 { libm_ceil_log2(ratio) } else { 0 };
    let scaled = a * T::lit(libm_pow2(-squarings));
    let b = |i: usize| T::lit(B13[i]);
    let id = SMatrix::<T, N, N>::identity();
    let a2 = scaled * scaled;
    let a4 = a2 * a2;
    let a6 = a4 * a2;
    let u_inner = a6 * (a6 * b(13) + a4 * b(11) + a2 * b(9)) + a6 * b(7) + a4 * b(5) + a2 * b(3) + id * b(1);
    let u = scaled * u_inner;
    let v = a6 * (a6 * b(12) + a4 * b(10) + a2 * b(8)) + a6 * b(6) + a4 * b(4) + a2 * b(2) + id * b(0);
    let lu = (v - u).lu();
    let mut r = lu.solve(&(v + u))?;
    for _ in 0..squarings {
        r = r * r;
    }
    Some(r)
}

/// ⌈log₂ x⌉ for x > 1, without `std` (exact for powers of two).
fn libm_ceil_log2(x: f64) -> i32 {
    let mut s = 0;
    let mut p = 1.0;
    while p < x && s < 1100 {
        p *= 2.0;
        s += 1;
    }
    s
}

/// 2^k for integer k, exactly.
fn libm_pow2(k: i32) -> f64 {
    let mut r = 1.0;
    let (f, n) = if k < 0 { (0.5, -k) } else { (2.0, k) };
    for _ in 0..n {
        r *= f;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3};

    #[test]
    fn rotation_generator_gives_rotation() {
        // e^{[[0, -w], [w, 0]] t} = [[cos wt, -sin wt], [sin wt, cos wt]], at a norm needing squarings.
        for wt in [0.1f64, 1.0, 7.5, 40.0] {
            let e = expm(&Matrix2::new(0.0, -wt, wt, 0.0)).unwrap();
            let exact = Matrix2::new(wt.cos(), -wt.sin(), wt.sin(), wt.cos());
            assert!((e - exact).amax() < 1e-12 * (1.0 + wt), "wt = {wt}: {:e}", (e - exact).amax());
        }
    }

    #[test]
    fn jordan_block_and_diagonal_are_exact() {
        // e^{[[l, 1, 0], [0, l, 1], [0, 0, l]]} = e^l [[1, 1, 1/2], [0, 1, 1], [0, 0, 1]].
        let l = -2.3f64;
        let j = Matrix3::new(l, 1.0, 0.0, 0.0, l, 1.0, 0.0, 0.0, l);
        let exact = Matrix3::new(1.0, 1.0, 0.5, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0) * l.exp();
        assert!((expm(&j).unwrap() - exact).amax() < 1e-14);
        let d = Matrix2::new(3.0, 0.0, 0.0, -20.0);
        let e = expm(&d).unwrap();
        assert!((e[(0, 0)] / 3f64.exp() - 1.0).abs() < 1e-14 && (e[(1, 1)] / (-20f64).exp() - 1.0).abs() < 1e-13);
    }

    #[test]
    fn non_finite_input_is_rejected() {
        assert!(expm(&Matrix2::new(f64::NAN, 0.0, 0.0, 0.0)).is_none());
    }
}
