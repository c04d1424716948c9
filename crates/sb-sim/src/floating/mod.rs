//! The robot as a planar floating base in contact with the stair (issue 16): the bodies of
//! [`sb_model::floating_base`] with contacts instead of the edge model's coordinates.
//!
//! - [`plant`]: the floating plant held on one step edge (normal and rolling rows, with the
//!   edge model's two Coulomb contacts), its evaluation, events and impacts;
//! - [`hybrid`]: it stepped in time with events, as [`crate::hybrid`] steps the edge model.
//!
//! The closed loop ([`crate::closed_loop::run_floating`]) flies either plant with the same
//! controller, observer and sensor models; `tests/floating_edge.rs` holds the two to each other.

pub mod hybrid;
pub mod plant;

pub use hybrid::{EdgeLoad, FloatingHybrid};
pub use plant::{FB_DIM, FbEvaluation, FbY, FloatingPlant};
