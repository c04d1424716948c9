//! The robot as a planar floating base (issue 16, its first part): the rigid bodies with no
//! contact, in coordinates z = (x, y, α, φ, θ).
//!
//! (x, y) is the sprocket axis p_S in the inertial frame of [`crate::kinematics`] (Y up). α, φ
//! and θ are the angles of sb-model: tread assembly, sprocket and chassis, from vertical. The
//! bodies and their inertias are the edge model's: with the tread frame d = (sin α, cos α),
//!
//! p_T = p_S + L_T d,  p_C = p_S + L_C (sin θ, cos θ),
//!
//! T = ½ [m_S |ṗ_S|² + m_T |ṗ_T|² + m_C |ṗ_C|² + J_S φ̇² + J_T α̇² + J_C θ̇²
//!        + J_SM (φ̇ − θ̇)² + J_TM (α̇ − θ̇)²],
//! V = g (m_S y_S + m_T y_T + m_C y_C).
//!
//! Lagrange's equations give M(z) z̈ + h(z, ż) = Q, with Q the generalized forces (motor torques,
//! contact forces to come). M depends on α and θ only:
//!
//! | | x, y | α | φ | θ |
//! |---|---|---|---|---|
//! | x, y | m I | m_T L_T (cos α, −sin α) | 0 | m_C L_C (cos θ, −sin θ) |
//! | α | | m_T L_T² + J_T + J_TM | 0 | −J_TM |
//! | φ | | | J_S + J_SM | −J_SM |
//! | θ | | | | m_C L_C² + J_C + J_SM + J_TM |
//!
//! and h = (−m_T L_T sin α α̇² − m_C L_C sin θ θ̇², −m_T L_T cos α α̇² − m_C L_C cos θ θ̇² + m g,
//! −g m_T L_T sin α, 0, −g m_C L_C sin θ): centrifugal terms in the translational rows only, and
//! gravity.
//!
//! **The edge model is this one on the edge.** Rolling on the edge circle puts the sprocket axis
//! at p_S = (r + ρ) n − w d (n = (−cos α, sin α)), which maps q = (w, φ, α, θ) to z
//! ([`edge_embedding`]). With J = ∂z/∂q, the edge model's M(q) and F(q, q̇) of eq (1) are
//! Jᵀ M J and Jᵀ (M J̇ q̇ + h): `crates/sb-model/tests/floating_base.rs` checks that against
//! [`crate::mass_matrix()`] and [`crate::bias_vector()`], and the whole model against the sympy
//! derivation of `tools/derive_floating_base.py`.

use nalgebra::{SMatrix, SVector};

use crate::{Coords, Params, Real};

/// Floating-base coordinates z = (x, y, α, φ, θ) \[m, m, rad, rad, rad\], or their rates.
pub type FbCoords<T> = SVector<T, 5>;
/// The floating-base mass matrix.
pub type FbMatrix<T> = SMatrix<T, 5, 5>;

/// M(z) (module docs) \[kg, kg·m, kg·m²\].
#[must_use]
pub fn fb_mass_matrix<T: Real>(p: &Params<T>, z: &FbCoords<T>) -> FbMatrix<T> {
    let (sa, ca) = z[2].sin_cos();
    let (st, ct) = z[4].sin_cos();
    let (mt_lt, mc_lc) = (p.m_t() * p.l_t(), p.m_c() * p.l_c());
    let mut m = FbMatrix::zeros();
    m[(0, 0)] = p.m();
    m[(1, 1)] = p.m();
    m[(0, 2)] = mt_lt * ca;
    m[(1, 2)] = -mt_lt * sa;
    m[(0, 4)] = mc_lc * ct;
    m[(1, 4)] = -mc_lc * st;
    m[(2, 2)] = mt_lt * p.l_t() + p.j_t() + p.j_tm();
    m[(2, 4)] = -p.j_tm();
    m[(3, 3)] = p.j_s() + p.j_sm();
    m[(3, 4)] = -p.j_sm();
    m[(4, 4)] = mc_lc * p.l_c() + p.j_c() + p.j_sm() + p.j_tm();
    for r in 0..5 {
        for c in 0..r {
            m[(r, c)] = m[(c, r)];
        }
    }
    m
}

/// h(z, ż): centrifugal and gravity terms, M z̈ + h = Q (module docs) \[N, N·m\].
#[must_use]
pub fn fb_bias<T: Real>(p: &Params<T>, z: &FbCoords<T>, zd: &FbCoords<T>) -> FbCoords<T> {
    let (sa, ca) = z[2].sin_cos();
    let (st, ct) = z[4].sin_cos();
    let (mt_lt, mc_lc, g) = (p.m_t() * p.l_t(), p.m_c() * p.l_c(), p.g());
    let (ad2, td2) = (zd[2] * zd[2], zd[4] * zd[4]);
    FbCoords::new(
        -mt_lt * sa * ad2 - mc_lc * st * td2,
        -mt_lt * ca * ad2 - mc_lc * ct * td2 + p.m() * g,
        -g * mt_lt * sa,
        T::zero(),
        -g * mc_lc * st,
    )
}

/// Kinetic energy ½ żᵀ M(z) ż \[J\].
#[must_use]
pub fn fb_kinetic_energy<T: Real>(p: &Params<T>, z: &FbCoords<T>, zd: &FbCoords<T>) -> T {
    T::lit(0.5) * zd.dot(&(fb_mass_matrix(p, z) * zd))
}

/// Potential energy V(z) \[J\], zero at the height of the edge centre (as [`crate::potential_energy()`]).
#[must_use]
pub fn fb_potential_energy<T: Real>(p: &Params<T>, z: &FbCoords<T>) -> T {
    let y = z[1];
    p.g() * (p.m() * y + p.m_t() * p.l_t() * z[2].cos() + p.m_c() * p.l_c() * z[4].cos())
}

/// The edge model's configuration in floating-base coordinates: z(q), the Jacobian J = ∂z/∂q
/// (5 × 4) and J̇ q̇, for the sprocket axis at p_S = (r + ρ) n(α) − w d(α) (module docs).
#[must_use]
pub fn edge_embedding<T: Real>(p: &Params<T>, q: &Coords<T>, qd: &Coords<T>) -> (FbCoords<T>, SMatrix<T, 5, 4>, FbCoords<T>) {
    let (w, phi, alpha, theta) = (q[0], q[1], q[2], q[3]);
    let (wd, alphad) = (qd[0], qd[2]);
    let (sa, ca) = alpha.sin_cos();
    let big_r = p.r_rho();
    // p_S = R (−cos α, sin α) − w (sin α, cos α).
    let x = -big_r * ca - w * sa;
    let y = big_r * sa - w * ca;
    // ∂p_S/∂w = −d, ∂p_S/∂α = R (sin α, cos α) − w (cos α, −sin α).
    let (dx_da, dy_da) = (big_r * sa - w * ca, big_r * ca + w * sa);
    let mut j = SMatrix::<T, 5, 4>::zeros();
    j[(0, 0)] = -sa;
    j[(1, 0)] = -ca;
    j[(0, 2)] = dx_da;
    j[(1, 2)] = dy_da;
    j[(2, 2)] = T::one();
    j[(3, 1)] = T::one();
    j[(4, 3)] = T::one();
    // J̇ q̇: d/dt of (−d ẇ + ∂p_S/∂α α̇) beyond the q̈ terms.
    let two = T::lit(2.0);
    let jd_qd_x = -two * ca * alphad * wd + (big_r * ca + w * sa) * alphad * alphad;
    let jd_qd_y = two * sa * alphad * wd + (-big_r * sa + w * ca) * alphad * alphad;
    let z = FbCoords::new(x, y, alpha, phi, theta);
    (z, j, FbCoords::new(jd_qd_x, jd_qd_y, T::zero(), T::zero(), T::zero()))
}
