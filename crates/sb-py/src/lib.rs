//! # sb-py — the `switchblade._core` extension module
//!
//! Thin pyo3 bindings over sb-model, sb-control, sb-estim, sb-sim and sb-ident. The
//! pure-Python package `switchblade` (`python/switchblade/`) re-exports everything here and adds
//! the figures; the stubs `python/switchblade/_core.pyi` document the Python signatures.
//!
//! One concern a file: `params` (Table I), `model` (M, F, modes, equilibrium, poses),
//! `design` (linearize, c2d, dlqr, design, schedule), `kalman` (dlqe), `trajectory` (climb
//! references), `compensator` (eq 20), `estim` (encoders, filters), `sim` (the scenarios of
//! sb-sim), `stairs` (`simulate("stairs")`), `plan` (the climbing planner), `ident` (excitation runs and identification),
//! `errors` (exceptions) and `arrays` (numpy ⇄ nalgebra with shape checks).
//!
//! Conventions: float64 numpy arrays in and out; shapes are checked (`TypeError`); every Rust
//! error becomes a `ValueError` subclass with the Rust message; long computations release the
//! GIL (`Python::detach`).
#![warn(missing_docs)]

mod arrays;
mod compensator;
mod design;
mod errors;
mod estim;
mod ident;
mod kalman;
mod model;
mod params;
mod plan;
mod riccati;
mod sim;
mod stairs;
mod trajectory;
mod transfer;

use pyo3::prelude::*;

/// The extension module. Registration is per file so that a new file (e.g. `sim.rs`) adds one
/// line here.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    params::register(m)?;
    model::register(m)?;
    design::register(m)?;
    kalman::register(m)?;
    riccati::register(m)?;
    trajectory::register(m)?;
    compensator::register(m)?;
    estim::register(m)?;
    sim::register(m)?;
    plan::register(m)?;
    ident::register(m)?;
    transfer::register(m)?;
    Ok(())
}
