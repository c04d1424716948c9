//! Coulomb friction as generalized forces, δP/δq̇ of eqs (2)–(3).
//!
//! Two sliding contacts dissipate energy: the treads rubbing on the tread assemblies (relative
//! rate φ̇ − α̇, torque bound μ_k N r with N the normal force, see [`NormalForce`]) and the
//! chassis–tread-assembly joint (relative rate α̇ − θ̇, torque c_T):
//!
//! δP/δq̇ = (0, −f_T s(φ̇ − α̇), f_T s(φ̇ − α̇) − c_T s(α̇ − θ̇), c_T s(α̇ − θ̇)),
//!
//! with f_T = μ_k m g r / sin α (paper) and s the sign function, or a smooth tanh of a stated
//! width. sgn(0) = 0: at zero relative rate the friction force is left to the stiction
//! constraint (see [`crate::constraints`]).

use crate::params::{MIN_SIN_ALPHA, NormalForce};
use crate::{Coords, Params, Real};

/// The friction law used for the sign function of eq (3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionLaw<T> {
    /// Ideal Coulomb friction, sgn(v) with sgn(0) = 0 (eq 3).
    Coulomb,
    /// tanh(v / width): smooth, for integrators and linearizations that need it [rad/s].
    Smooth {
        /// Relative rate at which the friction reaches tanh(1) ≈ 76% of its bound [rad/s].
        width: T,
    },
    /// No friction (energy-conservation checks).
    Off,
}

impl<T: Real> FrictionLaw<T> {
    /// The sign-like factor of eq (3) for relative rate `v`.
    #[must_use]
    #[inline]
    pub fn sign(self, v: T) -> T {
        match self {
            Self::Coulomb => signum0(v),
            Self::Smooth { width } => (v / width).tanh(),
            Self::Off => T::zero(),
        }
    }
}

/// sgn with sgn(0) = 0 (and NaN mapped to 0).
#[must_use]
#[inline]
pub fn signum0<T: Real>(v: T) -> T {
    if v > T::zero() {
        T::one()
    } else if v < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

/// The tread stiction coefficient a contact at rest holds up to: max(μ_s, μ_k).
///
/// A static coefficient below the kinetic one makes the contact at rest ill-posed: when
/// μ_s N < |applied| < μ_k N it can neither stick (the force exceeds the static bound) nor
/// slide (kinetic friction stops it at once, either way), and a hybrid simulation meets that as
/// Zeno stick–slip. The set-valued Coulomb law at zero slip supplies up to the larger bound, so
/// the contact sticks until the applied force exceeds both. Equal to μ_s whenever μ_s ≥ μ_k
/// (Table I has them equal).
#[must_use]
#[inline]
pub fn tread_static_mu<T: Real>(p: &Params<T>) -> T {
    p.mu_s().max(p.mu_k())
}

/// The chassis joint's stiction bound \[N·m\]: max(c_s, c_T), for the reason given at
/// [`tread_static_mu`].
#[must_use]
#[inline]
pub fn chassis_static_bound<T: Real>(p: &Params<T>) -> T {
    p.c_s().max(p.c_t())
}

/// The guarded |sin α| used in the paper's 1/sin α factors: max(|sin α|, [`MIN_SIN_ALPHA`]).
#[must_use]
#[inline]
pub fn guarded_sin<T: Real>(alpha: T) -> T {
    // sin_single: in f32 no f64 emulation on the MCU (this runs in the firmware's compensator).
    alpha.sin_single().abs().max(T::lit(MIN_SIN_ALPHA))
}

/// Bound of the tread friction torque, μ N r [N·m], for coefficient `mu` (μ_k sliding, μ_s
/// for the stiction bound).
///
/// Paper (default): μ m g r / sin α, with sin α guarded by [`guarded_sin`].
/// Static option: μ m g r |sin α|.
#[must_use]
#[inline]
pub fn tread_friction_bound<T: Real>(p: &Params<T>, alpha: T, mu: T) -> T {
    let base = mu * p.m() * p.g() * p.r();
    match p.normal_force() {
        NormalForce::Paper => base / guarded_sin(alpha),
        NormalForce::Static => base * alpha.sin().abs(),
    }
}

/// [`tread_friction_bound`] from sin α already at hand (the simulator's right-hand side has it
/// from [`crate::mode_dynamics::MassAndBias`]), the same guard applied to it.
#[must_use]
#[inline]
pub fn tread_friction_bound_from_sin<T: Real>(p: &Params<T>, sin_alpha: T, mu: T) -> T {
    let base = mu * p.m() * p.g() * p.r();
    match p.normal_force() {
        NormalForce::Paper => base / sin_alpha.abs().max(T::lit(MIN_SIN_ALPHA)),
        NormalForce::Static => base * sin_alpha.abs(),
    }
}

/// Generalized friction forces δP/δq̇ of eq (3) [N, N·m].
#[must_use]
pub fn friction_force<T: Real>(p: &Params<T>, q: &Coords<T>, qd: &Coords<T>, law: FrictionLaw<T>) -> Coords<T> {
    let tread = tread_friction_bound(p, q[2], p.mu_k()) * law.sign(qd[1] - qd[2]);
    let chassis = p.c_t() * law.sign(qd[2] - qd[3]);
    Coords::new(T::zero(), -tread, tread - chassis, chassis)
}
