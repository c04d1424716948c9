//! # sb-control — LQR design with integral action, friction compensation, gain scheduling
//!
//! Section III of *Stair Climbing via Successive Perching*. Two halves:
//!
//! **Design** (offline, still `no_std` and allocation-free, meant for `f64`):
//! [`linearize`](linearize::linearize) the reduced dynamics at an equilibrium (§III-C; the
//! consistent Jacobian by default, the paper's as an option), [`augment`](augment::augment) with
//! the integral states (eq 21), [`c2d`](fn@c2d::c2d) by Van Loan's block exponential with
//! discretized weights (§III-E; our own Padé-13 [`expm`](fn@expm::expm)), [`Bryson`]
//! weights (§III-D), discrete LQR with cross term by Riccati iteration
//! ([`dlqr`]: doubling by default, plain recursion as the reference), trajectories
//! on the equilibrium manifold ([`Climb`]) and the gain
//! [`schedule`](fn@schedule::schedule) (§III-F).
//!
//! **Runtime** (what the 100 Hz loop calls, `f32` or `f64`): [`Controller::step`]:
//! u = sat(K x̄ + u* + u_F) with the friction compensator of eq (20).
//!
//! ## Sign convention
//! The paper writes ũ = K x̄. python-control and MATLAB write u = −K x. [`riccati::Lqr::k`] is
//! python-control's K; [`design::Design::k_paper`] and the gain tables hold the paper's, −K.
//!
//! ## The gain at the horizontal equilibrium
//! α* = θ* = π/2, Table I, Bryson weights of §III-D, h = 0.01 s, consistent Jacobian (paper
//! convention ũ = K x̄, columns φ, α, θ, φ̇, α̇, θ̇, ξ₁, ξ₂), as printed by
//! `cargo run --example design`:
//!
//! ```text
//! K = [ 6.5208  1.3962  2.2032  0.5469  0.2825  0.7864 -0.3425 -0.1290 ]
//!     [ 0.1816  1.6416 -1.1775  0.0139  0.0909 -0.0403 -0.1691  0.1465 ]
//! closed-loop |z|: 0.8309 0.8320 0.8320 0.9408 0.9408 0.9663 0.9984 0.9993
//! ```
//!
//! (python-control's `dlqr` on the same F, G, Q_D, R_D, N_D agrees to 1e-8 relative:
//! `tests/reference_gains.rs`.)
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod approach;
pub mod augment;
pub mod bryson;
pub mod c2d;
pub mod controller;
#[cfg(feature = "alloc")]
pub mod dense;
pub mod design;
pub mod error;
pub mod estimator;
pub mod expm;
pub mod friction_comp;
pub mod handover;
pub mod kalman;
pub mod linearize;
pub mod margin;
pub mod nearest;
pub mod observer;
pub mod observer_design;
pub mod path;
#[cfg(feature = "alloc")]
pub mod planner;
pub mod riccati;
pub mod schedule;
pub mod sequence;
pub mod telemetry;
pub mod trajectory;
pub mod transfer;

pub use bryson::Bryson;
pub use controller::{Command, Controller, ControllerSettings, Faults, Law};
pub use design::{Design, DesignSettings, design};
pub use error::DesignError;
pub use estimator::{Estimator, PerSupport, Support};
pub use friction_comp::FrictionCompensator;
pub use kalman::{Lqe, dlqe};
pub use linearize::Jacobian;
pub use observer::{Estimate, Measurement, Observer, ObserverFaults, ObserverSchedule};
pub use observer_design::{
    ObserverDesign, ObserverSettings, observer_design, output_feedback_radius,
};
pub use path::{ManifoldPath, Path, PathError};
pub use riccati::{Lqr, RiccatiMethod, RiccatiSettings, dlqr};
pub use schedule::{GainSchedule, NormRule, schedule};
pub use trajectory::{Climb, Reference};

#[cfg(feature = "mono-check")]
pub mod mono;
