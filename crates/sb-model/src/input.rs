//! Motor inputs: the input map B (eq 4) and the linear motor model (eqs 5–6).
//!
//! τ = Σ u − Z(q̇), Σ = diag(σ_S, σ_T), Z(q̇) = (ζ_S (θ̇ − φ̇), ζ_T (θ̇ − α̇)).
//!
//! τ₁ acts between chassis and sprockets, τ₂ between chassis and tread assemblies; a positive
//! torque turns the chassis forward and reacts on the sprockets / tread assemblies, hence
//! B = [[0, 0], [−1, 0], [0, −1], [1, 1]].

use crate::friction::{FrictionLaw, friction_force};
use crate::{Coords, Input, Params, Real, bias_vector};
use nalgebra::Matrix4x2;

/// B of eq (4): maps the motor torques τ to generalized forces on q = (w, φ, α, θ).
#[must_use]
pub fn input_matrix<T: Real>() -> Matrix4x2<T> {
    let (o, z) = (T::one(), T::zero());
    Matrix4x2::new(z, z, -o, z, z, -o, o, o)
}

/// Motor torques τ = Σ u − Z(q̇) (eq 5) [N·m], for commands u (not saturated here).
#[must_use]
pub fn motor_torque<T: Real>(p: &Params<T>, u: &Input<T>, qd: &Coords<T>) -> Input<T> {
    let (phid, alphad, thetad) = (qd[1], qd[2], qd[3]);
    Input::new(
        p.sigma_s() * u[0] - p.zeta_s() * (thetad - phid),
        p.sigma_t() * u[1] - p.zeta_t() * (thetad - alphad),
    )
}

/// The right-hand side Q = B τ + δP/δq̇ − F(q, q̇) of eq (6), so that M q̈ = Q (+ Aᵀλ).
#[must_use]
pub fn applied_force<T: Real>(
    p: &Params<T>,
    q: &Coords<T>,
    qd: &Coords<T>,
    u: &Input<T>,
    law: FrictionLaw<T>,
) -> Coords<T> {
    input_matrix::<T>() * motor_torque(p, u, qd) + friction_force(p, q, qd, law) - bias_vector(p, q, qd)
}
