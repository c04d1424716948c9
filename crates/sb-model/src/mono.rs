//! Concrete `f32` and `f64` instantiations of the generic model, compiled only with the
//! `mono-check` feature, so that `cargo build --target thumbv7em-none-eabihf --features
//! mono-check` generates machine code for both scalar types on the MCU target (a generic
//! library alone only type-checks there).

use crate::friction::FrictionLaw;
use crate::{Coords, Input, Mode, Params, ProjectedDynamics, State, ReducedDynamics};

macro_rules! mono {
    ($t:ty, $project:ident, $reduced:ident, $belt:ident) => {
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
        /// The belt's nearest part against an edge and its contact (issue 16) in this scalar type.
        #[must_use]
        pub fn $belt(
            p: &Params<$t>,
            edge: ($t, $t),
            z: &crate::floating_base::FbCoords<$t>,
            zd: &crate::floating_base::FbCoords<$t>,
        ) -> crate::edge_contact::EdgeContact<$t> {
            let part = crate::edge_contact::BeltPart::nearest(p, edge, z);
            crate::edge_contact::belt_contact(p, edge, part, z, zd)
        }
    };
}
mono!(f32, projected_dynamics_f32, reduced_dynamics_f32, belt_contact_f32);
mono!(f64, projected_dynamics_f64, reduced_dynamics_f64, belt_contact_f64);
