//! The robot as a planar floating base in contact with the stair (issue 16): the bodies of
//! [`sb_model::floating_base`] with contacts instead of the edge model's coordinates.
//!
//! - [`plant`]: the floating plant with unilateral Coulomb contacts on the stair (the tread's
//!   run on the edge; the sprockets and the chassis wheel on the floor) and the edge model's two
//!   joints, its evaluation, events, impacts and contact changes;
//! - [`hybrid`]: it stepped in time with events, as [`crate::hybrid`] steps the edge model;
//! - [`floor_perch`]: balanced on the idler on the floor (the approach's perch), its
//!   equilibrium and the paper's design path at it;
//! - [`transfer`]: the floor → edge transfer's pose and its statics on two contacts, the table
//!   the firmware's transfer law ([`sb_control::transfer`]) flies;
//! - [`step`]: the step from the edge onto the top face, the idler rolling over the edge
//!   cylinder: its move, law (arc perches, then the top law), references and filter;
//! - [`staircase`]: one step of the staircase, the whole maneuver (approach, transfer, climb,
//!   arc, top) as one law watched as six phases;
//! - [`steps`]: successive steps in one run, the plant's stair repeating
//!   ([`Terrain::period`]), each step's maneuver the next one's start.
//!
//! The closed loop ([`crate::closed_loop::run_flown`]) flies either plant with the same
//! controller, observer and sensor models; `tests/floating_edge.rs` holds the two to each other.

pub mod floor_perch;
pub mod hybrid;
pub mod plant;
pub mod staircase;
pub mod step;
pub mod steps;
pub mod transfer;

pub use hybrid::{ContactLoad, EdgeLoad, FloatingHybrid, StairRecord, TouchEvent};
pub use plant::{ContactModel, FB_DIM, FbContacts, FbEvaluation, FbY, FloatingPlant, POINTS, Terrain, Touch, TreadFriction};
