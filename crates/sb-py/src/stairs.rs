//! `simulate("stairs", ...)`: the staircase of issue 16 on the floating base, as
//! `switchblade stairs` flies it (`sb_sim::stairs_scenario`).

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sb_model::{NormalForce, ParamsBuilder};
use sb_sim::floating::staircase::PHASE_NAMES;
use sb_sim::stairs_scenario::{StairsScenario, stairs};

use crate::errors::{type_error, value};
use crate::params::PyParams;
use crate::sim::rows;

/// The settings `simulate("stairs", ...)` takes.
pub(crate) const SETTINGS: [&str; 9] = ["steps", "rise", "run", "approach", "climb", "arc", "ideal_sensors", "seed", "normal_force"];

/// Flies the stairs scenario: `params` (Table I if None) with the normal-force law of the
/// `normal_force` setting ("static", the default, as the CLI; or "paper"), the settings of
/// [`SETTINGS`]; see `simulate`'s docs.
pub(crate) fn simulate_stairs<'py>(py: Python<'py>, params: Option<&Bound<'py, PyParams>>, out: Option<PathBuf>, keep_in_memory: bool, settings: Option<&Bound<'py, PyDict>>) -> PyResult<Bound<'py, PyDict>> {
    if !keep_in_memory {
        return Err(value("simulate(\"stairs\") keeps its run in memory (keep_in_memory=False is for the edge model's long runs)"));
    }
    let mut s = StairsScenario::default();
    let mut robot = params.map_or_else(ParamsBuilder::default, |p| p.get().inner.to_builder());
    robot.normal_force = NormalForce::Static;
    if let Some(d) = settings {
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| type_error("setting names must be str"))?;
            let number = |v: &Bound<'_, PyAny>| -> PyResult<f64> {
                if v.is_instance_of::<pyo3::types::PyBool>() {
                    return Err(type_error(format!("setting {key} must be a number, got bool")));
                }
                v.extract::<f64>().map_err(|_| type_error(format!("setting {key} must be a number")))
            };
            match key.as_str() {
                "steps" => s.steps = v.extract().map_err(|_| type_error("setting steps must be a non-negative int"))?,
                "rise" => s.rise = number(&v)?,
                "run" => s.run = number(&v)?,
                "approach" => s.approach = number(&v)?,
                "climb" => s.times.climb = number(&v)?,
                "arc" => s.times.arc = number(&v)?,
                "ideal_sensors" => s.ideal_sensors = v.extract().map_err(|_| type_error("setting ideal_sensors must be a bool"))?,
                "seed" => s.seed = v.extract().map_err(|_| type_error("setting seed must be a non-negative int"))?,
                "normal_force" => {
                    let name: String = v.extract().map_err(|_| type_error("setting normal_force must be a str: \"static\" or \"paper\""))?;
                    robot.normal_force = match name.as_str() {
                        "static" => NormalForce::Static,
                        "paper" => NormalForce::Paper,
                        other => return Err(value(format!("normal_force must be \"static\" or \"paper\", got {other:?}"))),
                    };
                }
                other => {
                    return Err(type_error(format!("simulate(\"stairs\") got an unexpected setting '{other}' (it takes {})", SETTINGS.join(", "))));
                }
            }
        }
    }
    s.params = robot;
    let log = out.clone();
    let o = py.detach(move || stairs(&s, log.as_deref())).map_err(|e| value(e.to_string()))?;
    let f = &o.flight;
    let tr = &f.run.trace;
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_slice(py, &tr.t))?;
    d.set_item("q", rows(py, &tr.q))?;
    d.set_item("qd", rows(py, &tr.qd))?;
    d.set_item("x_hat", rows(py, &tr.x_hat))?;
    d.set_item("x_ref", rows(py, &tr.x_ref))?;
    d.set_item("u", rows(py, &tr.u))?;
    d.set_item("end", &o.end)?;
    d.set_item("completed", f.on_the_face)?;
    d.set_item("progress", format!("{:?}", f.progress))?;
    d.set_item("phase_names", PHASE_NAMES.to_vec())?;
    let entered = PyList::empty(py);
    for t in f.entered {
        entered.append(t)?;
    }
    d.set_item("entered", entered)?;
    d.set_item("hand_overs", f.hand_overs)?;
    d.set_item("peak_u", PyArray1::from_slice(py, &tr.peak_u()))?;
    let plan = PyDict::new(py);
    plan.set_item("w", PyArray1::from_slice(py, f.plan.path.w()))?;
    plan.set_item("alpha", PyArray1::from_slice(py, f.plan.path.alpha()))?;
    plan.set_item("worst_margin", f.plan.worst_margin)?;
    d.set_item("plan", plan)?;
    d.set_item("log", out.map(|p| p.display().to_string()))?;
    Ok(d)
}
