//! Body positions for drawing and for checks (Fig. 2).
//!
//! The inertial frame XY is fixed at the centre of the curved step edge, Y up. With the
//! tread-assembly angle α measured from vertical, the tread's outward normal and its direction
//! (from the sprocket end toward the far end) are
//!
//! n = (−cos α, sin α),  d = (sin α, cos α).
//!
//! The sprocket axis sits r above the tread surface, which touches the edge circle (radius ρ) at
//! the contact point ρ n, a distance w from the sprocket end:
//!
//! p_S = (r + ρ) n − w d,  p_T = p_S + L_T d,  p_C = p_S + L_C (sin θ, cos θ).
//!
//! These positions reproduce the paper's V exactly and the velocity components squared in its
//! T_S, T_T, T_C (up to sign). The printed T_S repeats its second line, and the printed T_C has a
//! misplaced parenthesis in its second component (`(α̇(r sin α − w cos α + ρ sin α) − ẇ sin α) +
//! L_C θ̇ cos θ)²`); the energies here are rebuilt from these positions instead.

use crate::{Coords, Params, Real};
use nalgebra::Vector2;

/// Positions of the points of interest for a configuration q [m, in the XY frame].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose<T: Real> {
    /// Sprocket axis (the hip joint: tread-assembly and chassis pivot), p_S.
    pub sprocket: Vector2<T>,
    /// Centre of mass of the tread assemblies, p_T.
    pub tread_com: Vector2<T>,
    /// Centre of mass of the chassis, p_C.
    pub chassis_com: Vector2<T>,
    /// Centre of mass of the whole robot.
    pub com: Vector2<T>,
    /// Contact point of the tread on the edge circle, ρ n.
    pub contact: Vector2<T>,
    /// Tread surface under the sprocket (the w = 0 end of the tread run).
    pub tread_start: Vector2<T>,
    /// Far end of the tread run, `tread_length` along d from `tread_start`.
    pub tread_end: Vector2<T>,
}

/// Unit normal n and unit tread direction d at tread angle α.
#[must_use]
#[inline]
pub fn tread_frame<T: Real>(alpha: T) -> (Vector2<T>, Vector2<T>) {
    let (s, c) = alpha.sin_cos();
    (Vector2::new(-c, s), Vector2::new(s, c))
}

/// The points of interest at configuration q = (w, φ, α, θ).
#[must_use]
pub fn pose<T: Real>(p: &Params<T>, q: &Coords<T>) -> Pose<T> {
    let (w, alpha) = (q[0], q[2]);
    let (n, d) = tread_frame(alpha);
    pose_at(p, n * p.r_rho() - d * w, alpha, q[3])
}

/// The points of interest of a robot whose sprocket axis is at `sprocket` \[m\] with tread angle
/// `alpha` and chassis angle `theta` \[rad\], wherever it is: on the edge ([`pose`]'s p_S) or off
/// it (the floating base's p_S, from its state). `contact` is the point ρ n of the edge circle
/// that the tread's run faces (its contact point when it touches).
#[must_use]
pub fn pose_at<T: Real>(p: &Params<T>, sprocket: Vector2<T>, alpha: T, theta: T) -> Pose<T> {
    let (n, d) = tread_frame(alpha);
    let tread_com = sprocket + d * p.l_t();
    let (st, ct) = theta.sin_cos();
    let chassis_com = sprocket + Vector2::new(st, ct) * p.l_c();
    let com = (sprocket * p.m_s() + tread_com * p.m_t() + chassis_com * p.m_c()) / p.m();
    let tread_start = sprocket - n * p.r();
    Pose {
        sprocket,
        tread_com,
        chassis_com,
        com,
        contact: n * p.rho(),
        tread_start,
        tread_end: tread_start + d * p.tread_length(),
    }
}

/// Velocities of the three mass centres (sprocket, tread, chassis) [m/s]: the time derivatives
/// of the positions in [`pose`].
#[must_use]
pub fn body_velocities<T: Real>(
    p: &Params<T>,
    q: &Coords<T>,
    qd: &Coords<T>,
) -> (Vector2<T>, Vector2<T>, Vector2<T>) {
    let (w, alpha, theta) = (q[0], q[2], q[3]);
    let (wd, alphad, thetad) = (qd[0], qd[2], qd[3]);
    let (n, d) = tread_frame(alpha);
    // dn/dα = (sin α, cos α) = d and dd/dα = (cos α, −sin α) = −n.
    let v_s = d * (p.r_rho() * alphad) - d * wd + n * (w * alphad);
    let v_t = v_s - n * (p.l_t() * alphad);
    let (st, ct) = theta.sin_cos();
    let v_c = v_s + Vector2::new(ct, -st) * (p.l_c() * thetad);
    (v_s, v_t, v_c)
}

/// Acceleration of the chassis centre of mass p_C [m/s²] (where the IMU sits in the simulator's
/// sensor model), from q, q̇ and q̈:
///
/// p̈_S = d (R α̈ − ẅ + w α̇²) + n (2 ẇ α̇ − R α̇² + w α̈),  R = r + ρ,
/// p̈_C = p̈_S + L_C [θ̈ (cos θ, −sin θ) − θ̇² (sin θ, cos θ)].
#[must_use]
pub fn chassis_acceleration<T: Real>(p: &Params<T>, q: &Coords<T>, qd: &Coords<T>, qdd: &Coords<T>) -> Vector2<T> {
    let (sa, ca) = q[2].sin_cos();
    let (st, ct) = q[3].sin_cos();
    chassis_acceleration_trig(p, q, qd, qdd, [sa, ca, st, ct])
}

/// [`chassis_acceleration`] from [sin α, cos α, sin θ, cos θ] already known (the simulator's
/// evaluation at that instant has them).
#[must_use]
#[inline]
pub fn chassis_acceleration_trig<T: Real>(p: &Params<T>, q: &Coords<T>, qd: &Coords<T>, qdd: &Coords<T>, trig: [T; 4]) -> Vector2<T> {
    let w = q[0];
    let (wd, alphad, thetad) = (qd[0], qd[2], qd[3]);
    let (wdd, alphadd, thetadd) = (qdd[0], qdd[2], qdd[3]);
    let [sa, ca, st, ct] = trig;
    let (n, d) = (Vector2::new(-ca, sa), Vector2::new(sa, ca));
    let big_r = p.r_rho();
    let a_s = d * (big_r * alphadd - wdd + w * alphad * alphad)
        + n * (T::lit(2.0) * wd * alphad - big_r * alphad * alphad + w * alphadd);
    a_s + (Vector2::new(ct, -st) * thetadd - Vector2::new(st, ct) * (thetad * thetad)) * p.l_c()
}
