//! # sb-model — the Lagrangian model of the Switchblade perching robot
//!
//! Section II of *Stair Climbing via Successive Perching* (Morozovsky & Bewley), rebuilt from the
//! energies and checked term by term against the printed equations (`tools/derive_model.py`
//! keeps the symbolic derivation; `tools/derivation_report.md` lists every disagreement).
//!
//! Generalized coordinates, in this order everywhere (paper, Fig. 2):
//!
//! | index | symbol | meaning | unit |
//! |---|---|---|---|
//! | 0 | `w` (w) | distance from the sprocket axis to the contact point, along the tread | m |
//! | 1 | `phi` (φ) | sprocket rotation from vertical | rad |
//! | 2 | `alpha` (α) | tread-assembly angle from vertical | rad |
//! | 3 | `theta` (θ) | chassis angle from vertical | rad |
//!
//! Module map (one equation group a file):
//! - [`params`]: Table I, validated ([`Params`], [`ParamError`]).
//! - [`kinematics`]: body positions and velocities, centre of mass, contact point.
//! - [`energy`]: kinetic and potential energy T(q, q̇), V(q).
//! - [`mass_matrix`](mod@mass_matrix): M(q) (eq 1). [`bias`]: F(q, q̇) (eq 1).
//! - [`input`]: the input map B (eq 4) and the motor model τ = Σu − Z(q̇) (eqs 5–6).
//! - [`friction`]: Coulomb friction δP/δq̇ (eqs 2–3), with a smooth variant.
//! - [`constraints`]: no-slip and stiction constraints, the four modes, null-space bases,
//!   projected accelerations and constraint forces (eqs 7–12).
//! - [`reduced`]: the reduced state x = (φ, α, θ, φ̇, α̇, θ̇), f(x), Γ(x), f_l(x) (§III, eq 19).
//! - [`equilibrium`](mod@equilibrium): the static equilibrium manifold (eqs 13–17).
//! - [`stair`]: a step's rise and run, and where the climb of one edge starts and ends.
//! - [`floating_base`]: the same bodies as a planar floating base z = (x, y, α, φ, θ), with no
//!   contact (issue 16's first part), and the map from the edge coordinates into it.
//! - [`edge_contact`]: the treads' straight run on a step-edge cylinder in those coordinates:
//!   gap, rolling condition, their Jacobian rows (the edge model is this contact held shut).
//! - [`floor_contact`]: the sprockets (with the belt) and the chassis wheel on a horizontal face.
//!
//! Everything is `no_std`, allocation-free and generic over the scalar (`f32` or `f64`) through
//! the [`Real`] bound.
#![no_std]
#![warn(missing_docs)]

pub mod bias;
pub mod constraints;
pub mod edge_contact;
pub mod energy;
pub mod equilibrium;
pub mod floating_base;
pub mod floor_contact;
pub mod friction;
pub mod input;
pub mod kinematics;
pub mod mass_matrix;
pub mod mode_dynamics;
pub mod params;
pub mod real;
pub mod reduced;
pub mod stair;
pub mod trig;

pub use bias::bias_vector;
pub use constraints::{Mode, ProjectedDynamics, projected_dynamics};
pub use energy::{kinetic_energy, potential_energy};
pub use equilibrium::{Equilibrium, EquilibriumError, equilibrium, horizontal_equilibrium};
pub use friction::{FrictionLaw, friction_force};
pub use input::{applied_force, input_matrix, motor_torque};
pub use kinematics::{Pose, pose};
pub use mass_matrix::mass_matrix;
pub use params::{NormalForce, ParamError, Params, ParamsBuilder};
pub use real::Real;
pub use stair::{Stair, StairError};
pub use reduced::{ReducedDynamics, full_state, reduced_dynamics};

/// Generalized coordinates q = (w, φ, α, θ) [m, rad, rad, rad].
pub type Coords<T> = nalgebra::Vector4<T>;
/// Reduced state x = (φ, α, θ, φ̇, α̇, θ̇) [rad, rad/s] (§III).
pub type State<T> = nalgebra::Vector6<T>;
/// Motor commands u = (u₁, u₂), each nominally in [−1, 1] (eq 5): u₁ drives the sprockets,
/// u₂ the tread assemblies.
pub type Input<T> = nalgebra::Vector2<T>;

#[cfg(feature = "mono-check")]
pub mod mono;
