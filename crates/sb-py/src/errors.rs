//! Rust errors as Python exceptions.
//!
//! Every error of the core crates becomes a subclass of `ValueError` carrying the Rust `Display`
//! message unchanged, so a caller can catch `ValueError` (a bad value) or the precise class.
//! Shapes and types are checked here, in the bindings, and raise `TypeError` (see `arrays.rs`).
//! Nothing in the bindings panics on user input.

use pyo3::create_exception;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    switchblade,
    ParamError,
    PyValueError,
    "A physical parameter failed validation (negative mass, NaN, ...). The message names it."
);
create_exception!(
    switchblade,
    EquilibriumError,
    PyValueError,
    "No static equilibrium exists at the requested pose (eq 17 has no solution), or an input was not finite."
);
create_exception!(
    switchblade,
    DesignError,
    PyValueError,
    "The controller design failed: invalid setting, singular matrix, Riccati iteration not converged, or an unreachable gain norm."
);
create_exception!(
    switchblade,
    ConfigError,
    PyValueError,
    "An estimator or friction-compensator setting is outside its domain."
);
create_exception!(
    switchblade,
    EdgeError,
    PyValueError,
    "An encoder edge was rejected (timestamp backwards or repeated, impossible quadrature transition); the estimator state is untouched."
);

create_exception!(
    switchblade,
    PlanError,
    PyValueError,
    "No climb was planned: an impossible stair (a rise beyond the tread, a non-positive run), a bad planner setting, or no path on the equilibrium manifold (the message says which)."
);

/// Adds the exception classes to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ParamError", py.get_type::<ParamError>())?;
    m.add("EquilibriumError", py.get_type::<EquilibriumError>())?;
    m.add("DesignError", py.get_type::<DesignError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("EdgeError", py.get_type::<EdgeError>())?;
    m.add("PlanError", py.get_type::<PlanError>())?;
    Ok(())
}

/// A parameter error. An unknown name is a wrong call (like an unexpected keyword argument), so
/// it is a `TypeError`; everything else is a bad value.
pub(crate) fn param(e: sb_model::ParamError, name: &str) -> PyErr {
    match e {
        sb_model::ParamError::UnknownName => {
            PyTypeError::new_err(format!("unknown parameter name '{name}' (see Params.names())"))
        }
        other => ParamError::new_err(other.to_string()),
    }
}

/// A planner error, with its message.
pub(crate) fn plan(e: sb_control::planner::PlanError) -> PyErr {
    PlanError::new_err(e.to_string())
}

/// An equilibrium error, with the model's message.
pub(crate) fn equilibrium(e: sb_model::EquilibriumError) -> PyErr {
    EquilibriumError::new_err(e.to_string())
}

/// A design error; the equilibrium variant keeps its own class.
pub(crate) fn design(e: sb_control::DesignError) -> PyErr {
    match e {
        sb_control::DesignError::Equilibrium(inner) => equilibrium(inner),
        other => DesignError::new_err(other.to_string()),
    }
}

/// An infeasible trajectory point (a climb that leaves the equilibrium manifold).
pub(crate) fn infeasible(e: sb_control::trajectory::Infeasible) -> PyErr {
    EquilibriumError::new_err(e.to_string())
}

/// An estimator configuration error or an invalid friction compensator.
pub(crate) fn config(e: impl core::fmt::Display) -> PyErr {
    ConfigError::new_err(e.to_string())
}

/// A rejected encoder edge.
pub(crate) fn edge(e: sb_estim::EdgeError) -> PyErr {
    EdgeError::new_err(e.to_string())
}

/// A `ValueError` with a message of the bindings' own.
pub(crate) fn value(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// A `TypeError` with a message of the bindings' own.
pub(crate) fn type_error(msg: impl Into<String>) -> PyErr {
    PyTypeError::new_err(msg.into())
}
