//! The mass matrix M(q) of eq (1).
//!
//! With m = m_S + m_T + m_C, R = r + ρ and δ = α − θ, the derivation from the energies
//! (`tools/derive_model.py`) gives
//!
//! | entry | value |
//! |---|---|
//! | M₁₁ | m |
//! | M₁₂, M₂₃ | 0 |
//! | M₁₃ | −R m |
//! | M₁₄ | −L_C m_C sin δ |
//! | M₂₂ | J_S + J_SM |
//! | M₂₄ | −J_SM |
//! | M₃₃ | J_T + J_TM + m_T L_T (L_T − 2w) + m (R² + w²) |
//! | M₃₄ | L_C m_C (R sin δ − w cos δ) − J_TM |
//! | M₄₄ | m_C L_C² + J_C + J_SM + J_TM |
//!
//! Every printed entry of the paper agrees with the derivation.

use crate::{Coords, Params, Real};
use nalgebra::Matrix4;

/// M(q), symmetric positive definite [kg, kg·m, kg·m²], for q = (w, φ, α, θ).
#[must_use]
pub fn mass_matrix<T: Real>(p: &Params<T>, q: &Coords<T>) -> Matrix4<T> {
    let (w, alpha, theta) = (q[0], q[2], q[3]);
    let (sd, cd) = (alpha - theta).sin_cos();
    let m = p.m();
    let big_r = p.r_rho();
    let a = p.m_c() * p.l_c();
    let zero = T::zero();
    let m11 = m;
    let m13 = -big_r * m;
    let m14 = -a * sd;
    let m22 = p.j_s() + p.j_sm();
    let m24 = -p.j_sm();
    let m33 = p.j_t() + p.j_tm() + p.m_t() * p.l_t() * (p.l_t() - T::lit(2.0) * w) + m * (big_r * big_r + w * w);
    let m34 = a * (big_r * sd - w * cd) - p.j_tm();
    let m44 = p.m_c() * p.l_c() * p.l_c() + p.j_c() + p.j_sm() + p.j_tm();
    Matrix4::new(
        m11, zero, m13, m14, //
        zero, m22, zero, m24, //
        m13, zero, m33, m34, //
        m14, m24, m34, m44,
    )
}
