//! The scalar bound: sb-model's [`Real`] (`nalgebra::RealField + Copy` with `lit`, `to_f64`,
//! `finite`), shared so that one generic function can use the model, the estimators and the
//! controller together.

pub use sb_model::Real;
