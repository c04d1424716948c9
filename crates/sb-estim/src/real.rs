//! The scalar bound used across the crate.

use nalgebra::RealField;

/// A real scalar the estimators are generic over: `f32` for firmware, `f64` for simulation.
///
/// A bundle of nalgebra's [`RealField`] and `Copy`, so that signatures stay short (the same
/// shape as `sb_model::Real`; kept local so that this crate does not depend on the model).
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
}

impl<T: RealField + Copy> Real for T {}
