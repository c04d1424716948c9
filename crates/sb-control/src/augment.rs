//! Integral augmentation (§III-C, eq 21).
//!
//! ξ̇ = C x̃ with C = [[1, −1, 0, 0, 0, 0], [0, 1, −1, 0, 0, 0]]: the integrated errors of
//! (φ − α), nearly the tread displacement w / r, and of (α − θ), the chassis–tread separation.
//! x̄ = (x̃, ξ) ∈ R⁸ and 𝒜 = [[A, 0], [C, 0]], ℬ = [\[B\], \[0\]].

use crate::linearize::Linearization;
use nalgebra::{Matrix2x6, SMatrix};
use sb_model::Real;

/// 𝒜 (8×8) of eq (21).
pub type AugA<T> = SMatrix<T, 8, 8>;
/// ℬ (8×2) of eq (21).
pub type AugB<T> = SMatrix<T, 8, 2>;

/// C of eq (21): the regulated outputs (φ − α, α − θ).
#[must_use]
pub fn integral_output<T: Real>() -> Matrix2x6<T> {
    let (o, z) = (T::one(), T::zero());
    Matrix2x6::new(o, -o, z, z, z, z, z, o, -o, z, z, z)
}

/// 𝒜 and ℬ of eq (21).
#[must_use]
pub fn augment<T: Real>(lin: &Linearization<T>) -> (AugA<T>, AugB<T>) {
    let mut a = AugA::zeros();
    a.fixed_view_mut::<6, 6>(0, 0).copy_from(&lin.a);
    a.fixed_view_mut::<2, 6>(6, 0).copy_from(&integral_output());
    let mut b = AugB::zeros();
    b.fixed_view_mut::<6, 2>(0, 0).copy_from(&lin.b);
    (a, b)
}
