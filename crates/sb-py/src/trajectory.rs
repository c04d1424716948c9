//! Climbs on the equilibrium manifold (§III-F): the reference the controller tracks.

use crate::arrays::{MatrixPair, samples, to_rows};
use crate::errors;
use crate::params::PyParams;
use nalgebra::{Vector2, Vector6};
use pyo3::prelude::*;
use sb_control::Climb;

/// The reference (x* (n, 6), u* (n, 2)) of a traverse at constant α* from w_start to w_end
/// (default the tread length) lasting `duration` [s], at the times `t` [s] (array-like), with
/// the smooth time law s = 3τ² − 2τ³. Raises EquilibriumError if a point is unreachable.
#[pyfunction]
#[pyo3(signature = (params, alpha, t, duration, *, w_start = 0.0, w_end = None))]
fn climb_reference<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyParams>,
    alpha: f64,
    t: &Bound<'py, PyAny>,
    duration: f64,
    w_start: f64,
    w_end: Option<f64>,
) -> PyResult<MatrixPair<'py>> {
    let params = params.get().inner;
    let t = samples(t, "t")?;
    let climb = Climb { alpha, w_start, w_end: w_end.unwrap_or(params.tread_length()) };
    let mut xs: Vec<Vector6<f64>> = Vec::with_capacity(t.len());
    let mut us: Vec<Vector2<f64>> = Vec::with_capacity(t.len());
    for &ti in &t {
        let r = climb.reference(&params, ti, duration).map_err(errors::infeasible)?;
        xs.push(r.x);
        us.push(r.u);
    }
    Ok((to_rows(py, &xs), to_rows(py, &us)))
}

/// (φ_S, φ_F), φ* at the start and end of the climb (eq 7) [rad].
#[pyfunction]
#[pyo3(signature = (params, alpha, *, w_start = 0.0, w_end = None))]
fn climb_phi_range(params: &Bound<'_, PyParams>, alpha: f64, w_start: f64, w_end: Option<f64>) -> (f64, f64) {
    let params = params.get().inner;
    Climb { alpha, w_start, w_end: w_end.unwrap_or(params.tread_length()) }.phi_range(&params)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(climb_reference, m)?)?;
    m.add_function(wrap_pyfunction!(climb_phi_range, m)?)?;
    Ok(())
}
