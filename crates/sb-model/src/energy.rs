//! Kinetic and potential energy (§II), computed from the body velocities and positions.
//!
//! T = ½ m_S |ṗ_S|² + ½ J_S φ̇² + ½ m_T |ṗ_T|² + ½ J_T α̇² + ½ m_C |ṗ_C|² + ½ J_C θ̇²
//!   + ½ J_SM (φ̇ − θ̇)² + ½ J_TM (α̇ − θ̇)²      (T_S + T_T + T_C + T_SM + T_TM)
//!
//! V = g (m_S y_S + m_T y_T + m_C y_C)
//!   = g [m ((r + ρ) sin α − w cos α) + m_T L_T cos α + m_C L_C cos θ].
//!
//! The kinetic energy here is built independently of [`crate::mass_matrix()`]; the tests check
//! T = ½ q̇ᵀ M(q) q̇, which ties the two together.

use crate::kinematics::{body_velocities, pose};
use crate::{Coords, Params, Real};

/// Kinetic energy T(q, q̇) \[J\].
#[must_use]
pub fn kinetic_energy<T: Real>(p: &Params<T>, q: &Coords<T>, qd: &Coords<T>) -> T {
    let (v_s, v_t, v_c) = body_velocities(p, q, qd);
    let (phid, alphad, thetad) = (qd[1], qd[2], qd[3]);
    let half = T::lit(0.5);
    let translation = p.m_s() * v_s.norm_squared() + p.m_t() * v_t.norm_squared() + p.m_c() * v_c.norm_squared();
    let rotation = p.j_s() * phid * phid
        + p.j_t() * alphad * alphad
        + p.j_c() * thetad * thetad
        + p.j_sm() * (phid - thetad) * (phid - thetad)
        + p.j_tm() * (alphad - thetad) * (alphad - thetad);
    half * (translation + rotation)
}

/// Gravitational potential energy V(q) \[J\], zero at the height of the edge centre.
#[must_use]
pub fn potential_energy<T: Real>(p: &Params<T>, q: &Coords<T>) -> T {
    let pose = pose(p, q);
    p.g() * (p.m_s() * pose.sprocket.y + p.m_t() * pose.tread_com.y + p.m_c() * pose.chassis_com.y)
}
