//! The torque margin at a point of the equilibrium manifold (issue 14, §IV-D).
//!
//! §IV-D names what eats the sprocket motor's authority on a climb: the feed-forward of eq (15),
//! the tread friction and stiction of eq (2), whose normal force m g / sin α grows as the tread
//! steepens, and the torque the regulator needs to recover from a disturbance. We count each as a
//! fraction of the motor's stall torque (the command range is [−1, 1]); the margin is what is
//! left, in the worse direction:
//!
//! - sprocket motor: 1 − |u₁*| − μ m g r / (σ_S sin α) − m g r ε / (σ_S sin α), μ = max(μ_k, μ_s);
//! - tread-assembly motor: 1 − |u₂*| − max(c_T, c_s) / σ_T − m_C g L_C ε / σ_T.
//!
//! The **regulation reserve** is the command that recovers a tilt ε of the robot about the edge
//! (default 0.05 rad, Table II's initial pitch). For the sprocket motor, a cart–pole estimate: the
//! contact point must accelerate horizontally by g ε to bring the centre of mass back, which
//! along a tread at α takes g ε / sin α and a tread force m g ε / sin α, i.e. a sprocket torque
//! m g r ε / sin α. For the tread-assembly motor, the change ε m_C g L_C of the chassis's
//! gravity torque. Both are first-order estimates meant to rank paths, not to replace the
//! closed-loop check; sin α is guarded like the friction's ([`guarded_sin`]).
//!
//! The friction counts in full in both directions: driving up the edge works against the kinetic
//! friction, and a tread in stiction must first break it (μ_s).

use sb_model::equilibrium::equilibrium_at_w;
use sb_model::friction::{chassis_static_bound, guarded_sin, tread_friction_bound, tread_static_mu};
use sb_model::{EquilibriumError, Params, Real};

/// The two motors of eq (4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motor {
    /// The sprocket motor (u₁): drives the treads.
    Sprocket,
    /// The tread-assembly motor (u₂): turns the chassis relative to the tread assemblies.
    TreadAssembly,
}

impl Motor {
    /// "sprocket motor" or "tread-assembly motor".
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Sprocket => "sprocket motor",
            Self::TreadAssembly => "tread-assembly motor",
        }
    }
}

/// What one motor's command range is spent on, as fractions of its stall torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorBudget<T: Real> {
    /// |u*|, the feed-forward (eqs 15–16).
    pub feedforward: T,
    /// The friction or stiction bound to overcome (eq 2).
    pub friction: T,
    /// The regulation reserve for a tilt ε.
    pub reserve: T,
}

impl<T: Real> MotorBudget<T> {
    /// 1 − (feed-forward + friction + reserve): negative when the motor cannot hold the point.
    #[must_use]
    pub fn margin(&self) -> T {
        T::one() - self.feedforward - self.friction - self.reserve
    }
}

/// Both motors' budgets at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueMargin<T: Real> {
    /// The sprocket motor (u₁).
    pub sprocket: MotorBudget<T>,
    /// The tread-assembly motor (u₂).
    pub tread_assembly: MotorBudget<T>,
}

impl<T: Real> TorqueMargin<T> {
    /// The smaller of the two margins.
    #[must_use]
    pub fn worst(&self) -> T {
        self.sprocket.margin().min(self.tread_assembly.margin())
    }

    /// The motor whose margin is the smaller (the binding constraint).
    #[must_use]
    pub fn binding(&self) -> Motor {
        if self.sprocket.margin() <= self.tread_assembly.margin() { Motor::Sprocket } else { Motor::TreadAssembly }
    }

    /// The budget of `motor`.
    #[must_use]
    pub fn of(&self, motor: Motor) -> MotorBudget<T> {
        match motor {
            Motor::Sprocket => self.sprocket,
            Motor::TreadAssembly => self.tread_assembly,
        }
    }
}

/// The torque margin at (w*, α*) with a tilt reserve ε \[rad\].
///
/// # Errors
/// [`EquilibriumError`] where eq (17) has no solution or an input is not finite.
///
/// # Example
/// The paper's climb angle on the Table I robot: the sprocket motor's feed-forward alone takes
/// 76 % of it and friction takes more than is left: the margin is negative, as §IV-D says.
/// ```
/// use sb_control::margin::{Motor, torque_margin};
/// use sb_model::Params;
/// let p = Params::<f64>::switchblade();
/// let m = torque_margin(&p, 0.1, 150f64.to_radians(), 0.05).unwrap();
/// assert!((m.sprocket.feedforward - 0.758).abs() < 1e-3);
/// assert!(m.worst() < 0.0);
/// assert_eq!(m.binding(), Motor::Sprocket);
/// ```
pub fn torque_margin<T: Real>(p: &Params<T>, w: T, alpha: T, tilt: T) -> Result<TorqueMargin<T>, EquilibriumError> {
    if !tilt.finite() {
        return Err(EquilibriumError::NotFinite);
    }
    let e = equilibrium_at_w(p, w, alpha)?;
    let sprocket = MotorBudget {
        feedforward: e.u[0].abs(),
        friction: tread_friction_bound(p, alpha, tread_static_mu(p)) / p.sigma_s(),
        reserve: p.m() * p.g() * p.r() * tilt.abs() / (p.sigma_s() * guarded_sin(alpha)),
    };
    let tread_assembly = MotorBudget {
        feedforward: e.u[1].abs(),
        friction: chassis_static_bound(p) / p.sigma_t(),
        reserve: p.m_c() * p.g() * p.l_c() * tilt.abs() / p.sigma_t(),
    };
    Ok(TorqueMargin { sprocket, tread_assembly })
}
