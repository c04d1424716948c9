//! The bias vector F(q, q̇) of eq (1): Coriolis and centrifugal terms plus the gravity
//! gradient ∂V/∂q.
//!
//! With m, R = r + ρ, δ = α − θ as in [`crate::mass_matrix()`]:
//!
//! - F₁ = (m_T L_T − m w) α̇² + m_C L_C θ̇² cos δ − m g cos α
//! - F₂ = 0
//! - F₃ = 2 (m w − m_T L_T) ẇ α̇ − m_C L_C θ̇² (R cos δ + w sin δ) + m g R cos α + g (m w − m_T L_T) sin α
//! - F₄ = m_C L_C [R α̇² cos δ − 2 α̇ ẇ cos δ + α̇² w sin δ − g sin θ]
//!
//! Paper erratum: the printed F₄ ends in `q sin θ`; the derivation gives `g sin θ` (the gravity
//! torque on the chassis, ∂V/∂θ = −m_C L_C g sin θ). All other printed terms agree.

use crate::{Coords, Params, Real};

/// F(q, q̇) [N, N·m]: M(q) q̈ + F(q, q̇) = generalized forces.
#[must_use]
pub fn bias_vector<T: Real>(p: &Params<T>, q: &Coords<T>, qd: &Coords<T>) -> Coords<T> {
    let (w, alpha, theta) = (q[0], q[2], q[3]);
    let (wd, alphad, thetad) = (qd[0], qd[2], qd[3]);
    let (sd, cd) = (alpha - theta).sin_cos();
    let (sa, ca) = alpha.sin_cos();
    let m = p.m();
    let g = p.g();
    let big_r = p.r_rho();
    let a = p.m_c() * p.l_c();
    let two = T::lit(2.0);
    let tread_moment = p.m_t() * p.l_t() - m * w;
    let f1 = tread_moment * alphad * alphad + a * thetad * thetad * cd - m * g * ca;
    let f3 = -two * tread_moment * wd * alphad - a * thetad * thetad * (big_r * cd + w * sd)
        + m * g * big_r * ca
        - g * tread_moment * sa;
    // Paper prints `q sin θ`; the derivation gives g sin θ.
    let f4 = a * (big_r * alphad * alphad * cd - two * alphad * wd * cd + alphad * alphad * w * sd - g * theta.sin());
    Coords::new(f1, T::zero(), f3, f4)
}
