//! The reduced state and its input-affine dynamics (§III, eq 19).
//!
//! In mode NS, w follows from the no-slip constraint (eq 7), so the state is
//! x = (q_r, q̇_r), q_r = (φ, α, θ), and ẋ = f(x) + Γ(x) u with
//!
//! f(x) = (q̇_r, S' (Sᵀ M S)⁻¹ Sᵀ [δP/δq̇ − B Z(q̇) − F(q, q̇)]),
//! Γ(x) = (0₃ₓ₂, S' (Sᵀ M S)⁻¹ Sᵀ B Σ),
//!
//! where S = S_NS and S' its bottom three rows. The linearizable plant f_l (eq 19) is f without
//! the friction term δP/δq̇. (Eq 19 prints `[S_NSᵀ M S]⁻¹`; the second S is S_NS.)
//!
//! With our S_NS (see [`crate::constraints`]) S' is the identity, so ν_NS = q̇_r.

use crate::constraints::{Mode, basis_columns};
use crate::friction::{FrictionLaw, friction_force};
use crate::input::{input_matrix, motor_torque};
use crate::{Coords, Input, Params, Real, State, bias_vector, mass_matrix};
use nalgebra::{Matrix2, Matrix3, Matrix6x2, Vector3};

/// f, Γ and f_l at one reduced state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReducedDynamics<T: Real> {
    /// f(x), including Coulomb friction [rad/s, rad/s²].
    pub f: State<T>,
    /// f_l(x) of eq (19): f without friction.
    pub f_l: State<T>,
    /// Γ(x) [rad/s² per unit command].
    pub gamma: Matrix6x2<T>,
}

/// w from the no-slip constraint (eq 7): w = −r (φ − α) − ρ (π/2 − α) \[m\].
#[must_use]
#[inline]
pub fn tread_position<T: Real>(p: &Params<T>, phi: T, alpha: T) -> T {
    -p.r() * (phi - alpha) - p.rho() * (T::frac_pi_2() - alpha)
}

/// φ from eq (7) solved for it, the inverse of [`tread_position`]:
/// φ = α − (w + ρ (π/2 − α)) / r \[rad\].
#[must_use]
#[inline]
pub fn sprocket_angle<T: Real>(p: &Params<T>, w: T, alpha: T) -> T {
    alpha - (w + p.rho() * (T::frac_pi_2() - alpha)) / p.r()
}

/// The full (q, q̇) of a reduced state x, with w, ẇ from eq (7).
#[must_use]
pub fn full_state<T: Real>(p: &Params<T>, x: &State<T>) -> (Coords<T>, Coords<T>) {
    let w = tread_position(p, x[0], x[1]);
    let wd = -p.r() * x[3] + p.r_rho() * x[4];
    (Coords::new(w, x[0], x[1], x[2]), Coords::new(wd, x[3], x[4], x[5]))
}

/// The reduced state x = (φ, α, θ, φ̇, α̇, θ̇) of (q, q̇): the inverse of [`full_state`] on
/// states that satisfy eq (7).
#[must_use]
pub fn reduced_state<T: Real>(q: &Coords<T>, qd: &Coords<T>) -> State<T> {
    State::new(q[1], q[2], q[3], qd[1], qd[2], qd[3])
}

/// f(x), f_l(x) and Γ(x) in mode NS. `None` for a non-finite state.
#[must_use]
pub fn reduced_dynamics<T: Real>(p: &Params<T>, x: &State<T>, law: FrictionLaw<T>) -> Option<ReducedDynamics<T>> {
    let (q, qd) = full_state(p, x);
    let s = basis_columns(p, Mode::NoSlip, false);
    let s_prime: Matrix3<T> = s.fixed_rows::<3>(1).into_owned();
    let chol = (s.transpose() * mass_matrix(p, &q) * s).cholesky()?;
    let b = input_matrix::<T>();
    // −B Z(q̇) is B τ at u = 0.
    let smooth = b * motor_torque(p, &Input::zeros(), &qd) - bias_vector(p, &q, &qd);
    let friction = friction_force(p, &q, &qd, law);
    let accel = |force: Coords<T>| -> Vector3<T> { s_prime * chol.solve(&(s.transpose() * force)) };
    let sigma = Matrix2::new(p.sigma_s(), T::zero(), T::zero(), p.sigma_t());
    let gamma_low = s_prime * chol.solve(&(s.transpose() * b * sigma));
    let rates = qd.fixed_rows::<3>(1).into_owned();
    let stack = |low: Vector3<T>| State::new(rates[0], rates[1], rates[2], low[0], low[1], low[2]);
    let mut gamma = Matrix6x2::zeros();
    gamma.fixed_rows_mut::<3>(3).copy_from(&gamma_low);
    Some(ReducedDynamics { f: stack(accel(smooth + friction)), f_l: stack(accel(smooth)), gamma })
}

/// The reduced accelerations (rows 3..6 of ẋ) per unit generalized friction torque in mode NS:
/// column 0 for a torque d_T between treads and tread assembly, applied along eq (3)'s tread
/// direction (0, −1, 1, 0) (so d_T = μ_k m g r / sin α · sgn(φ̇ − α̇) is the Coulomb term),
/// column 1 for a torque d_C between chassis and tread assembly along (0, 0, −1, 1)
/// (d_C = c_T sgn(α̇ − θ̇)). Rows 0..3 are zero \[rad/s² per N·m\]. The observer of sb-control
/// estimates the friction as these two unknown torques. `None` for a non-finite state.
#[must_use]
pub fn friction_input<T: Real>(p: &Params<T>, x: &State<T>) -> Option<Matrix6x2<T>> {
    let (q, _) = full_state(p, x);
    let s = basis_columns(p, Mode::NoSlip, false);
    let s_prime: Matrix3<T> = s.fixed_rows::<3>(1).into_owned();
    let chol = (s.transpose() * mass_matrix(p, &q) * s).cholesky()?;
    let (o, z) = (T::one(), T::zero());
    let directions = nalgebra::Matrix4x2::new(z, z, -o, z, o, -o, z, o);
    let low = s_prime * chol.solve(&(s.transpose() * directions));
    let mut e = Matrix6x2::zeros();
    e.fixed_rows_mut::<3>(3).copy_from(&low);
    e.iter().all(|v| v.finite()).then_some(e)
}
