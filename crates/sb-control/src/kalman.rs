//! The steady-state discrete Kalman filter gain, `dlqe`: the dual of [`dlqr`] on the same
//! Riccati code.
//!
//! For x_{k+1} = A x_k + B u_k + G w_k, y_k = C x_k + v_k with E{w wᵀ} = QN, E{v vᵀ} = RN
//! (uncorrelated), the stabilizing solution P of the filter DARE
//!
//! P = A P Aᵀ − A P Cᵀ (C P Cᵀ + RN)⁻¹ C P Aᵀ + G QN Gᵀ
//!
//! is the a-priori (predicted) error covariance. It is the control DARE of the dual system
//! (Aᵀ, Cᵀ, G QN Gᵀ, RN), so [`dlqe`] calls [`dlqr`] with those and transposes its gain. It
//! returns what python-control's `dlqe(A, G, C, QN, RN)` returns:
//!
//! - **L = A P Cᵀ (C P Cᵀ + RN)⁻¹**, the predictor gain of x̂_{k+1} = A x̂_k + B u_k + L (y_k − C x̂_k);
//! - **P**, the a-priori covariance;
//! - **E**, the eigenvalues of A − L C (the estimator poles),
//!
//! and also the filter ("current estimator") gain **M = P Cᵀ (C P Cᵀ + RN)⁻¹** (L = A M), for
//! the form that corrects the prediction with the measurement of the same instant before the
//! control is computed: x̂_k = x̂⁻_k + M (y_k − C x̂⁻_k), x̂⁻_{k+1} = A x̂_k + B u_k. That is the form
//! [`crate::observer`] runs, because the 100 Hz loop samples and commands at the same instant.

//! # Example
//!
//! A random walk seen through noise, whose filter has a closed form
//! (P = (q + √(q² + 4 q r)) / 2, L = P / (P + r)):
//!
//! ```
//! use nalgebra::Matrix1;
//! use sb_control::{RiccatiSettings, dlqe};
//!
//! let (q, r) = (1.0f64, 4.0f64);
//! let one = Matrix1::new(1.0);
//! let k = dlqe(&one, &one, &one, &Matrix1::new(q), &Matrix1::new(r), &RiccatiSettings::default()).unwrap();
//! let p = (q + (q * q + 4.0 * q * r).sqrt()) / 2.0;
//! assert!((k.p[(0, 0)] - p).abs() < 1e-9);
//! assert!((k.l[(0, 0)] - p / (p + r)).abs() < 1e-12);
//! assert!(k.e[0].re < 1.0); // the estimator pole 1 − L is stable
//! ```

use crate::error::DesignError;
use crate::riccati::{Eigenvalues, RiccatiSettings, dlqr, spd_inverse};
use nalgebra::{Complex, Const, DimMin, SMatrix};
use sb_model::Real;

/// A steady-state Kalman filter design (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqe<T: Real, const N: usize, const NY: usize> {
    /// Predictor gain L = A P Cᵀ (C P Cᵀ + RN)⁻¹ (python-control's L).
    pub l: SMatrix<T, N, NY>,
    /// Filter gain M = P Cᵀ (C P Cᵀ + RN)⁻¹, so that L = A M.
    pub m: SMatrix<T, N, NY>,
    /// A-priori error covariance P (python-control's P).
    pub p: SMatrix<T, N, N>,
    /// Eigenvalues of A − L C (python-control's E), in Schur order.
    pub e: [Complex<T>; N],
    /// Riccati iterations.
    pub iterations: usize,
}

/// Designs the steady-state Kalman filter, python-control's `dlqe(A, G, C, QN, RN)`.
///
/// # Errors
/// As [`dlqr`] on the dual problem: [`DesignError::Singular`] for an RN that is not positive
/// definite, non-finite input or a pair (A, C) that is not detectable (the Riccati iteration
/// diverges or does not converge).
#[allow(clippy::many_single_char_names)]
pub fn dlqe<T: Real, const N: usize, const NW: usize, const NY: usize>(
    a: &SMatrix<T, N, N>,
    g: &SMatrix<T, N, NW>,
    c: &SMatrix<T, NY, N>,
    qn: &SMatrix<T, NW, NW>,
    rn: &SMatrix<T, NY, NY>,
    settings: &RiccatiSettings,
) -> Result<Lqe<T, N, NY>, DesignError>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
    SMatrix<T, N, N>: Eigenvalues<T, N>,
{
    let w = g * qn * g.transpose();
    let w = (w + w.transpose()) * T::lit(0.5);
    let dual = dlqr(&a.transpose(), &c.transpose(), &w, rn, &SMatrix::<T, N, NY>::from_element(T::zero()), settings)?;
    let p = dual.p;
    let l = dual.k.transpose();
    let s_inv = spd_inverse(&(c * p * c.transpose() + rn)).ok_or(DesignError::Singular)?;
    let m = p * c.transpose() * s_inv;
    let e = (a - l * c).eigenvalues().ok_or(DesignError::Singular)?;
    if !(m.iter().chain(l.iter()).all(|v| v.finite())) {
        return Err(DesignError::Singular);
    }
    Ok(Lqe { l, m, p, e, iterations: dual.iterations })
}
