//! Contact constraints, the four contact modes and the projected dynamics (eqs 7–12).
//!
//! - No-slip between tread and step edge (eq 7), always active:
//!   w + r (φ − α) + ρ (π/2 − α) = 0, so A₁ = (1, r, −(r + ρ), 0). Its datum is w = 0 at
//!   φ = α = π/2.
//! - Tread stiction, treads not moving on the tread assemblies (φ̇ = α̇): A₂ = (0, 1, −1, 0).
//! - Chassis stiction, tread assemblies not moving on the chassis (α̇ = θ̇): A₃ = (0, 0, 1, −1).
//!
//! The modes stack these rows: NS = \[A₁\], T = [A₁; A₂], C = [A₁; A₃], TC = [A₁; A₂; A₃].
//! With S a basis of the null space of A (q̇ = S ν), eq (12) is
//!
//! q̈ = S (Sᵀ M S)⁻¹ Sᵀ Q,  Q = B [Σ u − Z(q̇)] + δP/δq̇ − F(q, q̇),
//!
//! and the constraint forces λ of eq (8) follow from Aᵀ λ = M q̈ − Q.
//!
//! **On the paper's bases (eq 9).** The paper calls its S_β "orthonormal". They are not: their
//! columns are normalised, but e.g. the first two columns of S_NS have inner product
//! −r (r + ρ) / √((r² + 1)((r + ρ)² + 1)) ≠ 0. Orthogonality is not needed: eq (12) is the same
//! for every basis S T with T invertible. The default bases here are the paper's columns without
//! normalisation, chosen so that the bottom three rows of S_NS are the identity (then ν_NS = q̇_r);
//! [`paper_basis`] gives the printed ones, and the tests check that both give the same q̈.
//!
//! The printed S_C second column is normalised by √((r + ρ)² + 2), which is right for the column
//! (r + ρ, 0, 1, 1); S_T and S_TC as printed are null vectors of their constraints.

use crate::friction::FrictionLaw;
use crate::{Coords, Input, Params, Real, applied_force, mass_matrix};
use nalgebra::{Matrix4, SMatrix, SVector, Vector4};

/// Contact mode: which constraints hold besides no-slip (§II).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// NS: no-slip only; treads slide on the tread assemblies, the joint turns.
    NoSlip,
    /// T: no-slip, treads in stiction with the tread assemblies.
    Tread,
    /// C: no-slip, chassis in stiction with the tread assemblies.
    Chassis,
    /// TC: no-slip, both in stiction; one degree of freedom is left (rolling on the edge).
    TreadChassis,
}

impl Mode {
    /// All four modes, NS, T, C, TC.
    pub const ALL: [Mode; 4] = [Mode::NoSlip, Mode::Tread, Mode::Chassis, Mode::TreadChassis];

    /// The mode with the given stictions.
    #[must_use]
    pub fn from_stiction(tread: bool, chassis: bool) -> Self {
        match (tread, chassis) {
            (false, false) => Self::NoSlip,
            (true, false) => Self::Tread,
            (false, true) => Self::Chassis,
            (true, true) => Self::TreadChassis,
        }
    }

    /// Whether the treads are in stiction (φ̇ = α̇).
    #[must_use]
    pub fn tread_stiction(self) -> bool {
        matches!(self, Self::Tread | Self::TreadChassis)
    }

    /// Whether the chassis is in stiction (α̇ = θ̇).
    #[must_use]
    pub fn chassis_stiction(self) -> bool {
        matches!(self, Self::Chassis | Self::TreadChassis)
    }

    /// The paper's short name: "NS", "T", "C" or "TC".
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::NoSlip => "NS",
            Self::Tread => "T",
            Self::Chassis => "C",
            Self::TreadChassis => "TC",
        }
    }

    /// Position in [`Mode::ALL`] (NS 0, T 1, C 2, TC 3): the index of per-mode tables and the
    /// mode code of logs and arrays.
    #[must_use]
    pub const fn index(self) -> usize {
        match self {
            Self::NoSlip => 0,
            Self::Tread => 1,
            Self::Chassis => 2,
            Self::TreadChassis => 3,
        }
    }

    /// Degrees of freedom left in this mode (the number of columns of S_β).
    #[must_use]
    pub fn dof(self) -> usize {
        4 - 1 - usize::from(self.tread_stiction()) - usize::from(self.chassis_stiction())
    }
}

/// A₁ of eq (7), the no-slip row.
#[must_use]
pub fn no_slip_row<T: Real>(p: &Params<T>) -> SMatrix<T, 1, 4> {
    SMatrix::<T, 1, 4>::new(T::one(), p.r(), -p.r_rho(), T::zero())
}

/// A₂, the tread-stiction row (φ̇ − α̇ = 0).
#[must_use]
pub fn tread_row<T: Real>() -> SMatrix<T, 1, 4> {
    SMatrix::<T, 1, 4>::new(T::zero(), T::one(), -T::one(), T::zero())
}

/// A₃, the chassis-stiction row (α̇ − θ̇ = 0).
#[must_use]
pub fn chassis_row<T: Real>() -> SMatrix<T, 1, 4> {
    SMatrix::<T, 1, 4>::new(T::zero(), T::zero(), T::one(), -T::one())
}

/// A_β q̇ for every row of eq (7) and the two stiction rows, active or not:
/// (no-slip, φ̇ − α̇, α̇ − θ̇).
#[must_use]
pub fn constraint_rates<T: Real>(p: &Params<T>, qd: &Coords<T>) -> nalgebra::Vector3<T> {
    nalgebra::Vector3::new(
        (no_slip_row(p) * qd)[0],
        (tread_row::<T>() * qd)[0],
        (chassis_row::<T>() * qd)[0],
    )
}

/// Residual of the holonomic no-slip constraint (eq 7), w + r (φ − α) + ρ (π/2 − α) \[m\].
#[must_use]
pub fn no_slip_residual<T: Real>(p: &Params<T>, q: &Coords<T>) -> T {
    q[0] + p.r() * (q[1] - q[2]) + p.rho() * (T::frac_pi_2() - q[2])
}

/// A null-space basis S_β of the constraints of `mode`, as a 4×3 matrix whose first
/// [`Mode::dof`] columns are the basis (the rest are zero).
///
/// Columns: NS (−r, 1, 0, 0), (r+ρ, 0, 1, 0), (0, 0, 0, 1); T (ρ, 1, 1, 0), (0, 0, 0, 1);
/// C (−r, 1, 0, 0), (r+ρ, 0, 1, 1); TC (ρ, 1, 1, 1). With `normalised`, each column is divided
/// by its norm, which gives the paper's printed eq (9).
#[must_use]
pub fn basis_columns<T: Real>(p: &Params<T>, mode: Mode, normalised: bool) -> SMatrix<T, 4, 3> {
    let (o, z, r, rr, rho) = (T::one(), T::zero(), p.r(), p.r_rho(), p.rho());
    let spin = Vector4::new(-r, o, z, z); // sprocket turns, tread slides
    let roll = Vector4::new(rr, z, o, z); // tread assembly rolls on the edge
    let chassis = Vector4::new(z, z, z, o);
    let together = Vector4::new(rho, o, o, z); // treads locked to the assembly
    let all = Vector4::new(rho, o, o, o);
    let roll_chassis = Vector4::new(rr, z, o, o);
    let cols = match mode {
        Mode::NoSlip => [spin, roll, chassis],
        Mode::Tread => [together, chassis, Vector4::zeros()],
        Mode::Chassis => [spin, roll_chassis, Vector4::zeros()],
        Mode::TreadChassis => [all, Vector4::zeros(), Vector4::zeros()],
    };
    let mut s = SMatrix::<T, 4, 3>::zeros();
    for (j, c) in cols.iter().enumerate() {
        let n = c.norm();
        let scale = if normalised && n > z { o / n } else { o };
        s.set_column(j, &(c * scale));
    }
    s
}

/// The paper's printed basis (eq 9) for `mode`: [`basis_columns`] with normalised columns.
#[must_use]
pub fn paper_basis<T: Real>(p: &Params<T>, mode: Mode) -> SMatrix<T, 4, 3> {
    basis_columns(p, mode, true)
}

/// The projection of eq (12) for an explicit basis S (4×K, full column rank):
/// returns q̈ = S (Sᵀ M S)⁻¹ Sᵀ Q, or `None` if Sᵀ M S is not positive definite.
#[must_use]
pub fn project_with_basis<T: Real, const K: usize>(
    m: &Matrix4<T>,
    force: &Vector4<T>,
    s: &SMatrix<T, 4, K>,
) -> Option<Vector4<T>> {
    let reduced = s.transpose() * m * s;
    let chol = reduced.cholesky()?;
    Some(s * chol.solve(&(s.transpose() * force)))
}

/// The inelastic re-entry into a mode (§III-G): the velocity after impact,
/// q̇⁺ = S (Sᵀ M S)⁻¹ Sᵀ M q̇⁻, which conserves the generalized momentum Sᵀ M q̇ along the
/// directions the new mode allows and removes the rest. `None` if M is singular.
#[must_use]
pub fn impact_with_basis<T: Real, const K: usize>(
    m: &Matrix4<T>,
    qd: &Vector4<T>,
    s: &SMatrix<T, 4, K>,
) -> Option<Vector4<T>> {
    project_with_basis(m, &(m * qd), s)
}

/// Solves Aᵀ λ = residual in least squares for the rows of A (C×4, full row rank).
fn multipliers<T: Real, const C: usize>(a: &SMatrix<T, C, 4>, residual: &Vector4<T>) -> Option<SVector<T, C>> {
    let gram = a * a.transpose();
    Some(gram.cholesky()?.solve(&(a * residual)))
}

/// Dispatches a computation over the mode's basis with its true column count.
macro_rules! with_basis {
    ($p:expr, $mode:expr, $normalised:expr, |$s:ident| $body:expr) => {{
        let full = basis_columns($p, $mode, $normalised);
        match $mode {
            Mode::NoSlip => {
                let $s: SMatrix<T, 4, 3> = full;
                $body
            }
            Mode::Tread | Mode::Chassis => {
                let $s: SMatrix<T, 4, 2> = full.fixed_columns::<2>(0).into_owned();
                $body
            }
            Mode::TreadChassis => {
                let $s: SMatrix<T, 4, 1> = full.fixed_columns::<1>(0).into_owned();
                $body
            }
        }
    }};
}

/// Velocity after re-entering `mode` as an inelastic collision (see [`impact_with_basis`]).
/// `None` if M is singular (a non-finite state).
#[must_use]
pub fn impact<T: Real>(p: &Params<T>, mode: Mode, q: &Coords<T>, qd: &Coords<T>) -> Option<Coords<T>> {
    let m = mass_matrix(p, q);
    with_basis!(p, mode, false, |s| impact_with_basis(&m, qd, &s))
}

/// Accelerations and constraint forces in one contact mode (eqs 8, 12).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectedDynamics<T: Real> {
    /// q̈ = (ẅ, φ̈, α̈, θ̈) [m/s², rad/s²].
    pub qdd: Coords<T>,
    /// λ₁, the no-slip constraint force along A₁ᵀ \[N\].
    pub no_slip_force: T,
    /// λ₂, torque holding the treads to the tread assemblies along A₂ᵀ = (0, 1, −1, 0) [N·m];
    /// zero when the treads slide. Stiction holds while |λ₂| is within the tread friction bound.
    pub tread_force: T,
    /// λ₃, torque holding the chassis to the tread assemblies along A₃ᵀ = (0, 0, 1, −1) [N·m];
    /// zero when the joint turns. Stiction holds while |λ₃| ≤ c_s.
    pub chassis_force: T,
}

/// Projected accelerations (eq 12) and constraint forces (eq 8) in `mode`, for state (q, q̇) and
/// commands u, with the default basis.
///
/// Returns `None` only when the reduced mass matrix is not positive definite, which happens for
/// non-finite inputs.
///
/// # Example
/// At the horizontal equilibrium (α* = θ* = π/2) with its feed-forward u*, the robot is at rest
/// in every contact mode:
/// ```
/// use nalgebra::Vector4;
/// use sb_model::{FrictionLaw, Mode, Params, horizontal_equilibrium, projected_dynamics};
/// let p = Params::<f64>::switchblade();
/// let e = horizontal_equilibrium(&p).unwrap();
/// for mode in Mode::ALL {
///     let d = projected_dynamics(&p, mode, &e.coords(), &Vector4::zeros(), &e.u, FrictionLaw::Coulomb).unwrap();
///     assert!(d.qdd.amax() < 1e-12, "{}", mode.name());
/// }
/// ```
#[must_use]
pub fn projected_dynamics<T: Real>(
    p: &Params<T>,
    mode: Mode,
    q: &Coords<T>,
    qd: &Coords<T>,
    u: &Input<T>,
    law: FrictionLaw<T>,
) -> Option<ProjectedDynamics<T>> {
    let m = mass_matrix(p, q);
    let force = applied_force(p, q, qd, u, law);
    projected_dynamics_from(p, mode, &m, &force, false)
}

/// The projected accelerations q̈ of eq (12) alone (no constraint forces: cheaper, for
/// integrators), from a mass matrix and applied force already evaluated, with the default
/// (`normalised = false`) or the paper's normalised basis. `None` if SᵀMS is not positive
/// definite (non-finite input).
#[must_use]
pub fn projected_acceleration_from<T: Real>(
    p: &Params<T>,
    mode: Mode,
    m: &Matrix4<T>,
    force: &Coords<T>,
    normalised: bool,
) -> Option<Coords<T>> {
    with_basis!(p, mode, normalised, |s| project_with_basis(m, force, &s))
}

/// [`projected_dynamics`] from a mass matrix and applied force already evaluated, with the
/// default (`normalised = false`) or the paper's normalised basis.
#[must_use]
pub fn projected_dynamics_from<T: Real>(
    p: &Params<T>,
    mode: Mode,
    m: &Matrix4<T>,
    force: &Coords<T>,
    normalised: bool,
) -> Option<ProjectedDynamics<T>> {
    let qdd = projected_acceleration_from(p, mode, m, force, normalised)?;
    let residual = m * qdd - force;
    let (a1, a2, a3) = (no_slip_row(p), tread_row::<T>(), chassis_row::<T>());
    let z = T::zero();
    let (no_slip_force, tread_force, chassis_force) = match mode {
        Mode::NoSlip => (multipliers(&a1, &residual)?[0], z, z),
        Mode::Tread => {
            let l = multipliers(&nalgebra::Matrix2x4::from_rows(&[a1, a2]), &residual)?;
            (l[0], l[1], z)
        }
        Mode::Chassis => {
            let l = multipliers(&nalgebra::Matrix2x4::from_rows(&[a1, a3]), &residual)?;
            (l[0], z, l[1])
        }
        Mode::TreadChassis => {
            let l = multipliers(&nalgebra::Matrix3x4::from_rows(&[a1, a2, a3]), &residual)?;
            (l[0], l[1], l[2])
        }
    };
    Some(ProjectedDynamics { qdd, no_slip_force, tread_force, chassis_force })
}
