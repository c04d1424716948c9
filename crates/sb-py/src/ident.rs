//! Identification (sb-ident): `excite(...)` records an excitation run as an MCAP log,
//! `identify(logs, ...)` fits the eleven unknowns of Table I to logs.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sb_ident::excitation::{ExciteSettings, excite as run_excitation};
use sb_ident::identify::{IdentSettings, identify as fit};
use sb_ident::recording::{Setup, Source, read};
use sb_ident::unknowns::Unknown;

use crate::errors::value;
use crate::params::PyParams;

/// Records the identification runs of sb-ident into an MCAP log at `out`: the robot on a
/// fixture (tread assemblies clamped, chassis swinging, multisine commands) for
/// `supported_duration` [s], then balancing on a step edge with multisines on the feed-forward
/// for `edge_duration` [s] (0 skips a part); the simulated robot is `params` (default Table I),
/// with the modelled sensors unless `ideal_sensors`. Returns {"messages": n, "supported": bool,
/// "edge": bool}. ValueError for bad durations or a run that fell (lower the amplitudes).
#[pyfunction]
#[pyo3(signature = (out, *, params = None, supported_duration = 6.0, edge_duration = 10.0, ideal_sensors = false, seed = 1))]
fn excite<'py>(
    py: Python<'py>,
    out: PathBuf,
    params: Option<&Bound<'py, PyParams>>,
    supported_duration: f64,
    edge_duration: f64,
    ideal_sensors: bool,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    for (d, what) in [(supported_duration, "supported_duration"), (edge_duration, "edge_duration")] {
        if !(d.is_finite() && d >= 0.0) {
            return Err(value(format!("{what} must be finite and non-negative, got {d}")));
        }
    }
    if supported_duration == 0.0 && edge_duration == 0.0 {
        return Err(value("nothing to record: both durations are 0".to_string()));
    }
    let mut s = ExciteSettings::default();
    if let Some(p) = params {
        s.params = p.get().inner.to_builder();
    }
    s.supported_duration = supported_duration;
    s.edge_duration = edge_duration;
    s.ideal_sensors = ideal_sensors;
    s.seed = seed;
    let (n, supported, edge) = py
        .detach(|| {
            let ex = run_excitation(&s)?;
            let n = ex.write(&out).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
            Ok::<_, String>((n, ex.supported.is_some(), ex.edge.is_some()))
        })
        .map_err(value)?;
    let d = PyDict::new(py);
    d.set_item("messages", n)?;
    d.set_item("supported", supported)?;
    d.set_item("edge", edge)?;
    Ok(d)
}

/// Identifies sigma_S, zeta_S, sigma_T, zeta_T, J_SM, J_TM, J_C, J_T, J_S, mu_k and c_T from
/// the MCAP `logs` (as `switchblade ident` does: windowed equations of motion, least squares by
/// faer, bounded least squares by clarabel), given the measured masses and lengths in `params`
/// (default Table I's). `source` is "estimate" (what a robot logs) or "state" (the simulator's
/// truth). Returns {"params": {name: bounded estimate}, "unbounded": {...}, "two_sigma":
/// {...}, "at_bound": [names], "condition_number", "rows", "file" (the parameter file's text,
/// which `--params` and `Params` read)}. ValueError for unreadable logs or too little
/// excitation (the message names the parameters).
#[pyfunction]
#[pyo3(signature = (logs, *, params = None, source = "estimate"))]
fn identify<'py>(py: Python<'py>, logs: Vec<PathBuf>, params: Option<&Bound<'py, PyParams>>, source: &str) -> PyResult<Bound<'py, PyDict>> {
    let source = match source {
        "estimate" => Source::Estimate,
        "state" => Source::State,
        other => return Err(value(format!("source must be \"estimate\" or \"state\", got {other:?}"))),
    };
    if logs.is_empty() {
        return Err(value("no log given".to_string()));
    }
    let base = params.map_or_else(sb_model::ParamsBuilder::default, |p| p.get().inner.to_builder());
    let p = base.build::<f64>().map_err(|e| value(e.to_string()))?;
    let id = py
        .detach(|| {
            let mut segments = Vec::new();
            for f in &logs {
                segments.extend(read(f, source, &p, Setup::Edge).map_err(|e| e.to_string())?);
            }
            fit(&segments, &base, &IdentSettings::default()).map_err(|e| e.to_string())
        })
        .map_err(value)?;
    let d = PyDict::new(py);
    let (bounded, unbounded, two_sigma) = (PyDict::new(py), PyDict::new(py), PyDict::new(py));
    let mut at_bound = Vec::new();
    for u in Unknown::ALL {
        let i = u.index();
        bounded.set_item(u.name(), id.bounded[i])?;
        unbounded.set_item(u.name(), id.unbounded[i])?;
        two_sigma.set_item(u.name(), 2.0 * id.sigma[i])?;
        if id.at_bound[i] {
            at_bound.push(u.name());
        }
    }
    d.set_item("params", bounded)?;
    d.set_item("unbounded", unbounded)?;
    d.set_item("two_sigma", two_sigma)?;
    d.set_item("at_bound", at_bound)?;
    d.set_item("condition_number", id.fit.condition_number)?;
    d.set_item("rows", id.rows)?;
    d.set_item("file", id.file("identified by switchblade.identify"))?;
    Ok(d)
}

/// Adds `excite` and `identify` to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(excite, m)?)?;
    m.add_function(wrap_pyfunction!(identify, m)?)
}
