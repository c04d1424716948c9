//! # switchblade
//!
//! Reference implementation of *Stair Climbing via Successive Perching* (Morozovsky & Bewley):
//! this crate re-exports the workspace's crates and carries the `switchblade` CLI, the
//! top-level `tests/` and `examples/`.
//!
//! - [`model`] (`sb-model`, `no_std`): the Lagrangian model (§II).
//! - [`control`] (`sb-control`, `no_std`): LQR design, friction compensation, gain schedule,
//!   the firmware step (§III).
//! - [`estim`] (`sb-estim`, `no_std`): complementary filter, encoder velocity, fusion (§IV-C).
//! - [`sim`] (`sb-sim`): the hybrid simulator, scenarios, MCAP logs, CLI (§III-G, §IV-D).
//! - [`ident`] (`sb-ident`): parameter identification from logs.
#![warn(missing_docs)]

pub use sb_control as control;
pub use sb_estim as estim;
pub use sb_ident as ident;
pub use sb_model as model;
pub use sb_sim as sim;
