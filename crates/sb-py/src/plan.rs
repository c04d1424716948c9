//! The climbing planner (sb-control `planner`): `plan(...)` returns the path and its verdict.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sb_control::planner::{PlanSettings, plan as plan_climb};
use sb_model::Stair;

use crate::errors;
use crate::params::PyParams;

/// Plans the climb of a stair (rise, run [m]; the edge radius is the robot's rho) on the
/// equilibrium manifold: the path (w*, alpha*) from the far end resting on the lower floor to
/// the end of the tread that maximizes the worst torque margin (feed-forward, tread friction
/// and stiction at that alpha, a reserve for a tilt `tilt_reserve` [rad]), within eq (17) with
/// |theta*| <= `max_chassis_angle_deg`, |d alpha*/d w*| <= `max_slope` [rad/m], and
/// `end_clearance` [m] of tread kept free at each end, alpha* >= `end_alpha_min_deg` at the
/// climb's end (the step onto the top face starts where the robot balances at the run's end),
/// the climb's start on the grid's row nearest `start_alpha_deg` if given (the floor → edge
/// transfer's touch), and, given `edge_friction` (the treads'
/// Coulomb coefficient on the edge), |alpha* - 90 deg| <= atan(edge_friction), where the treads
/// can perch at rest (default None: the paper's rolling, no limit); by dynamic programming on a
/// grid of `w_steps` x `alpha_steps` points.
///
/// Returns a dict: "feasible" (worst margin > 0), "worst_margin", "worst_w" [m], "worst_alpha"
/// [rad], "binding" ("sprocket motor" or "tread-assembly motor"), "budget" (dict: feedforward,
/// friction, reserve of the binding motor there), "mean_margin", "w", "alpha" (the knots, m and
/// rad), "rise", "run", "settings" (dict: the planner settings above). Pass it to
/// `simulate("climb", plan=...)` to fly it; with "run" and "settings" there, a robot the perch
/// calibration measures to differ from its model flies the plan made again for it.
///
/// Raises PlanError (a ValueError) for an impossible stair (a rise beyond what the tread
/// spans, a non-positive run), bad settings, or no path (naming why).
#[pyfunction]
#[pyo3(signature = (params = None, rise = 0.178, run = 0.279, *, tilt_reserve = 0.05, max_chassis_angle_deg = 80.0, max_slope = 2.0, end_clearance = 0.02, end_alpha_min_deg = 0.0, alpha_steps = 161, w_steps = 45, edge_friction = None, start_alpha_deg = None))]
#[allow(clippy::too_many_arguments)]
fn plan<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyParams>>,
    rise: f64,
    run: f64,
    tilt_reserve: f64,
    max_chassis_angle_deg: f64,
    max_slope: f64,
    end_clearance: f64,
    end_alpha_min_deg: f64,
    alpha_steps: usize,
    w_steps: usize,
    edge_friction: Option<f64>,
    start_alpha_deg: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params.map_or_else(sb_model::Params::<f64>::switchblade, |p| p.get().inner);
    let settings = PlanSettings {
        tilt_reserve,
        max_chassis_angle: max_chassis_angle_deg.to_radians(),
        max_slope,
        end_clearance,
        end_alpha_min: end_alpha_min_deg.to_radians(),
        start_alpha: start_alpha_deg.map(f64::to_radians),
        alpha_steps,
        w_steps,
        ..PlanSettings::default()
    };
    let settings = edge_friction.map_or(settings, |mu| settings.with_edge_friction(mu));
    let planned = py.detach(|| plan_climb(&p, &Stair { rise, run }, &settings)).map_err(errors::plan)?;
    let d = PyDict::new(py);
    d.set_item("feasible", planned.feasible())?;
    d.set_item("worst_margin", planned.worst_margin)?;
    d.set_item("worst_w", planned.worst_at.0)?;
    d.set_item("worst_alpha", planned.worst_at.1)?;
    d.set_item("binding", planned.binding.name())?;
    let budget = PyDict::new(py);
    budget.set_item("feedforward", planned.budget.feedforward)?;
    budget.set_item("friction", planned.budget.friction)?;
    budget.set_item("reserve", planned.budget.reserve)?;
    d.set_item("budget", budget)?;
    d.set_item("mean_margin", planned.mean_margin)?;
    d.set_item("w", PyArray1::from_slice(py, planned.path.w()))?;
    d.set_item("alpha", PyArray1::from_slice(py, planned.path.alpha()))?;
    d.set_item("rise", planned.stair.rise)?;
    d.set_item("run", planned.stair.run)?;
    let given = PyDict::new(py);
    given.set_item("tilt_reserve", settings.tilt_reserve)?;
    given.set_item("max_chassis_angle_deg", max_chassis_angle_deg)?;
    given.set_item("max_slope", settings.max_slope)?;
    given.set_item("end_clearance", settings.end_clearance)?;
    given.set_item("end_alpha_min_deg", end_alpha_min_deg)?;
    given.set_item("alpha_steps", settings.alpha_steps)?;
    given.set_item("w_steps", settings.w_steps)?;
    if let Some(mu) = edge_friction {
        given.set_item("edge_friction", mu)?;
    }
    if let Some(a) = start_alpha_deg {
        given.set_item("start_alpha_deg", a)?;
    }
    d.set_item("settings", given)?;
    Ok(d)
}

/// Adds `plan` to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan, m)?)
}
