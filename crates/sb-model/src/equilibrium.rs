//! The static equilibrium manifold (§III-A, eqs 13–17).
//!
//! At rest (q̇_r = 0) in mode NS, eq (13) reduces to the three equations (14), whose solution is
//!
//! - u₁* = −m g r cos α* / σ_S                                   (15)
//! - u₂* = g (m_T L_T − m w*) sin α* / σ_T                        (16)
//! - θ* = arcsin([m r cos α* − (m_T L_T − m w*) sin α*] / (m_C L_C))   (17)
//!
//! with w* from the no-slip constraint (eq 7). The derivation (`tools/derive_model.py`) confirms
//! the printed (14)–(17), up to the positive normalisations 1/√(r²+1), 1/√((r+ρ)²+1) of the
//! paper's basis, which do not change the solution. Eq (17) is the statement that the total
//! centre of mass lies on the vertical through the contact point ([`com_offset`]).
//!
//! arcsin takes the branch θ* ∈ [−π/2, π/2]: the chassis centre of mass above its pivot.

use crate::kinematics::pose;
use crate::reduced::{sprocket_angle, tread_position};
use crate::{Coords, Input, Params, Real, State};
use core::fmt;

/// A point of the equilibrium manifold: pose and feedforward commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium<T: Real> {
    /// φ* \[rad\].
    pub phi: T,
    /// α* \[rad\].
    pub alpha: T,
    /// θ* \[rad\] (eq 17).
    pub theta: T,
    /// w* \[m\] (eq 7).
    pub w: T,
    /// u* = (u₁*, u₂*) (eqs 15–16), unsaturated.
    pub u: Input<T>,
}

impl<T: Real> Equilibrium<T> {
    /// The reduced state x* = (φ*, α*, θ*, 0, 0, 0).
    #[must_use]
    pub fn state(&self) -> State<T> {
        let z = T::zero();
        State::new(self.phi, self.alpha, self.theta, z, z, z)
    }

    /// The generalized coordinates q* = (w*, φ*, α*, θ*).
    #[must_use]
    pub fn coords(&self) -> Coords<T> {
        Coords::new(self.w, self.phi, self.alpha, self.theta)
    }

    /// Whether both feedforward commands are within the actuators' range [−1, 1].
    #[must_use]
    pub fn within_torque_limits(&self) -> bool {
        self.u.iter().all(|u| u.abs() <= T::one())
    }
}

/// No equilibrium exists at the requested pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EquilibriumError {
    /// The argument of the arcsin in eq (17) is outside [−1, 1]: no chassis angle puts the
    /// centre of mass over the contact point. Try a different α* or w*.
    Unreachable {
        /// The arcsin argument that was out of range.
        asin_arg: f64,
    },
    /// An input was NaN or infinite.
    NotFinite,
}

impl fmt::Display for EquilibriumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unreachable { asin_arg } => write!(
                f,
                "no equilibrium: the arcsin argument of eq (17) is {asin_arg}, outside [-1, 1]"
            ),
            Self::NotFinite => write!(f, "equilibrium inputs must be finite"),
        }
    }
}

impl core::error::Error for EquilibriumError {}

/// The arcsin argument of eq (17), sin θ*, for tread position w and angle α.
#[must_use]
pub fn sin_theta_star<T: Real>(p: &Params<T>, w: T, alpha: T) -> T {
    let m = p.m();
    let (sa, ca) = alpha.sin_cos();
    (m * p.r() * ca - (p.m_t() * p.l_t() - m * w) * sa) / (p.m_c() * p.l_c())
}

/// The equilibrium at tread position w* and angle α*; φ* follows from eq (7).
///
/// # Errors
/// [`EquilibriumError::Unreachable`] when eq (17) has no solution; `NotFinite` for NaN/inf.
pub fn equilibrium_at_w<T: Real>(p: &Params<T>, w: T, alpha: T) -> Result<Equilibrium<T>, EquilibriumError> {
    if !(w.finite() && alpha.finite()) {
        return Err(EquilibriumError::NotFinite);
    }
    let arg = sin_theta_star(p, w, alpha);
    // Allow a few ulps past ±1 (rounding at the manifold's fold, e.g. the horizontal pose).
    let slack = T::one() + T::default_epsilon() * T::lit(16.0);
    if arg.abs() > slack {
        return Err(EquilibriumError::Unreachable { asin_arg: arg.to_f64() });
    }
    let arg = arg.clamp(-T::one(), T::one());
    let m = p.m();
    let g = p.g();
    let (sa, ca) = alpha.sin_cos();
    let u1 = -m * g * p.r() * ca / p.sigma_s();
    let u2 = g * (p.m_t() * p.l_t() - m * w) * sa / p.sigma_t();
    let phi = sprocket_angle(p, w, alpha);
    Ok(Equilibrium { phi, alpha, theta: arg.asin(), w, u: Input::new(u1, u2) })
}

/// The equilibrium at (φ*, α*) (eqs 15–17), w* from eq (7).
///
/// # Errors
/// As [`equilibrium_at_w`].
///
/// # Example
/// The climb's tread angle, α* = 150°, with the contact at φ* = 0: the centre of mass sits over
/// the contact point (eq 17) and the feed-forward needs 76 % of the sprocket motor:
/// ```
/// use sb_model::{Params, equilibrium, equilibrium::com_offset};
/// let p = Params::<f64>::switchblade();
/// let e = equilibrium(&p, 0.0, 150f64.to_radians()).unwrap();
/// assert!(com_offset(&p, &e.coords()).abs() < 1e-12);
/// assert!((e.u[0].abs() - 0.758).abs() < 1e-3);
/// ```
pub fn equilibrium<T: Real>(p: &Params<T>, phi: T, alpha: T) -> Result<Equilibrium<T>, EquilibriumError> {
    if !(phi.finite() && alpha.finite()) {
        return Err(EquilibriumError::NotFinite);
    }
    let mut e = equilibrium_at_w(p, tread_position(p, phi, alpha), alpha)?;
    e.phi = phi; // keep the caller's φ exactly (the round trip through w may round)
    Ok(e)
}

/// The horizontal equilibrium of §III-D and §IV-D: α* = θ* = π/2, which by eq (17) needs
/// w* = (m_C L_C + m_T L_T) / m.
///
/// # Errors
/// As [`equilibrium_at_w`] (never for physical parameters: the argument is exactly 1, clamped
/// against rounding).
pub fn horizontal_equilibrium<T: Real>(p: &Params<T>) -> Result<Equilibrium<T>, EquilibriumError> {
    let w = (p.m_c() * p.l_c() + p.m_t() * p.l_t()) / p.m();
    let alpha = T::frac_pi_2();
    // sin θ* = 1 analytically; rounding may put it a hair above 1, so set θ* = π/2 directly.
    let arg = sin_theta_star(p, w, alpha);
    if (arg - T::one()).abs() > T::lit(1e-4) {
        return Err(EquilibriumError::Unreachable { asin_arg: arg.to_f64() });
    }
    let g = p.g();
    let u2 = g * (p.m_t() * p.l_t() - p.m() * w) / p.sigma_t();
    let phi = alpha - w / p.r();
    Ok(Equilibrium { phi, alpha, theta: alpha, w, u: Input::new(T::zero(), u2) })
}

/// Horizontal offset of the total centre of mass from the contact point, x_com − x_contact \[m\]:
/// zero on the equilibrium manifold (the static reading of eq 17).
#[must_use]
pub fn com_offset<T: Real>(p: &Params<T>, q: &Coords<T>) -> T {
    let pose = pose(p, q);
    pose.com.x - pose.contact.x
}
