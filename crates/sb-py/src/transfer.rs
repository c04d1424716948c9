//! `switchblade.transfer`: the floor → edge transfer on the floating base (issue 16), as
//! `switchblade transfer` runs it (`sb_sim::transfer_scenario`).

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sb_sim::transfer_scenario::{TransferScenario, transfer as fly};

use crate::errors::value;
use crate::params::PyParams;

/// The floor → edge transfer on the floating base: standing on the idler with the tread run
/// against the step edge (the two-contact pose at tread angle `alpha_deg` of the stair's climb
/// start), the chassis swings over the edge (`swing` s), u1 ramps (`unload` s, and on until the
/// tread-shaft encoder sees the belt move), the edge controller takes over and lifts the perch
/// `lift` m up the edge; with `climb` (s), after 1 s there, on up a path to the main job's α*
/// and the tread's end in that time (`duration` default 14 s, or the whole run and 3 s with
/// `climb`); with `approach` (m; with the modelled sensors 29 of seeds 1–50 hold from 0.03),
/// it starts that far back perched on the idler and drives to the touch at 1 cm/s first ("approach_handed_at" [s], else None).
/// Returns {"t", "q", "qd", "x_hat", "x_ref", "u" (arrays as
/// `simulate`'s), "end", "completed", "held" (on the edge in the balance phase), "phase",
/// "stair_changes", "edge_min_normal_force", "idler_max_friction_ratio", "pose" {"w",
/// "alpha", "theta_floor", "theta_edge"}, "energy_residual", "log"}; `out` writes the MCAP
/// log. ValueError for bad settings, a stair the robot cannot span, or no perch at alpha.
#[pyfunction]
#[pyo3(signature = (params = None, *, alpha_deg = 164.0, rise = 0.178, run = 0.279, swing = 3.0, unload = 1.0, lift = 0.02, duration = None, mu_edge = 1e6, ideal_sensors = false, seed = 1, climb = None, approach = None, out = None))]
#[allow(clippy::too_many_arguments)]
fn transfer<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyParams>>,
    alpha_deg: f64,
    rise: f64,
    run: f64,
    swing: f64,
    unload: f64,
    lift: f64,
    duration: Option<f64>,
    mu_edge: f64,
    ideal_sensors: bool,
    seed: u64,
    climb: Option<f64>,
    approach: Option<f64>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = TransferScenario {
        params: params.map_or_else(sb_model::ParamsBuilder::default, |p| p.get().inner.to_builder()),
        alpha: alpha_deg.to_radians(),
        rise,
        run,
        swing,
        unload,
        lift,
        duration: duration.unwrap_or(TransferScenario::default_duration(swing, unload, climb, approach)),
        mu_edge,
        ideal_sensors,
        seed,
        climb,
        approach,
    };
    let log = out.clone();
    let o = py.detach(move || fly(&s, log.as_deref())).map_err(value)?;
    let tr = &o.run.trace;
    let d = crate::sim::trajectory_dict(py, tr)?;
    d.set_item("end", &o.end)?;
    d.set_item("completed", o.run.end.completed())?;
    d.set_item("held", o.held)?;
    d.set_item("phase", format!("{:?}", o.phase))?;
    d.set_item("approach_handed_at", o.approach.and_then(|(_, h)| h))?;
    let rec = o.run.stair.ok_or_else(|| value("the floating base reports its stair contacts".to_string()))?;
    d.set_item("stair_changes", rec.changes)?;
    d.set_item("edge_min_normal_force", rec.loads[sb_sim::floating::plant::EDGE].min_normal_force)?;
    d.set_item("idler_max_friction_ratio", rec.loads[sb_sim::floating::floor_perch::IDLER].max_friction_ratio)?;
    let pose = PyDict::new(py);
    pose.set_item("w", o.pose.w)?;
    pose.set_item("alpha", o.pose.alpha)?;
    pose.set_item("theta_floor", o.pose.theta_floor)?;
    pose.set_item("theta_edge", o.pose.edge.theta)?;
    d.set_item("pose", pose)?;
    d.set_item("energy_residual", tr.energy_residual())?;
    d.set_item("log", out.map(|p| p.display().to_string()))?;
    Ok(d)
}

/// Adds `transfer` to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(transfer, m)?)?;
    Ok(())
}
