//! Concrete `f32` and `f64` instantiations of the generic model, compiled only with the
//! `mono-check` feature, so that `cargo build --target thumbv7em-none-eabihf --features
//! mono-check` generates machine code for both scalar types on the MCU target (a generic
//! library alone only type-checks there).

use crate::friction::FrictionLaw;
use crate::{Coords, Input, Mode, Params, ProjectedDynamics, State, ReducedDynamics};

macro_rules! mono {
    ($t:ty, $project:ident, $reduced:ident) => {
        /// Projected dynamics (eq 12) in this scalar type.
        #[must_use]
        pub fn $project(p: &Params<$t>, mode: Mode, q: &Coords<$t>, qd: &Coords<$t>, u: &Input<$t>) -> Option<ProjectedDynamics<$t>> {
            crate::projected_dynamics(p, mode, q, qd, u, FrictionLaw::Coulomb)
        }
        /// Reduced dynamics f, f_l, Γ (eq 19) in this scalar type.
        #[must_use]
        pub fn $reduced(p: &Params<$t>, x: &State<$t>) -> Option<ReducedDynamics<$t>> {
            crate::reduced_dynamics(p, x, FrictionLaw::Coulomb)
        }
    };
}
mono!(f32, projected_dynamics_f32, reduced_dynamics_f32);
mono!(f64, projected_dynamics_f64, reduced_dynamics_f64);
