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
use crate::params::parse_normal_force;
use crate::sim::{flag, float, trajectory_dict};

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
            let number = |v: &Bound<'_, PyAny>| float(&key, v);
            match key.as_str() {
                "steps" => s.steps = v.extract().map_err(|_| type_error("setting steps must be a non-negative int"))?,
                "rise" => s.rise = number(&v)?,
                "run" => s.run = number(&v)?,
                "approach" => s.approach = number(&v)?,
                "climb" => s.times.climb = number(&v)?,
                "arc" => s.times.arc = number(&v)?,
                "ideal_sensors" => s.ideal_sensors = flag(&key, &v)?,
                "seed" => s.seed = v.extract().map_err(|_| type_error("setting seed must be a non-negative int"))?,
                "normal_force" => {
                    let name: String = v.extract().map_err(|_| type_error("setting normal_force must be a str: \"static\" or \"paper\""))?;
                    robot.normal_force = parse_normal_force(&name)?;
                }
                other => {
                    return Err(type_error(format!("simulate(\"stairs\") got an unexpected setting '{other}' (it takes {})", SETTINGS.join(", "))));
                }
            }
        }
    }
    s.params = robot;
    let s_steps = s.steps as usize;
    let log = out.clone();
    let o = py.detach(move || stairs(&s, log.as_deref())).map_err(|e| value(e.to_string()))?;
    let f = &o.flight;
    let tr = &f.run.trace;
    let d = trajectory_dict(py, tr)?;
    d.set_item("end", &o.end)?;
    let last = f.steps.last().copied().ok_or_else(|| value("no step flown"))?;
    d.set_item("completed", f.completed == f.steps.len() && f.steps.len() == s_steps)?;
    d.set_item("completed_steps", f.completed)?;
    d.set_item("progress", format!("{:?}", last.progress))?;
    d.set_item("phase_names", PHASE_NAMES.to_vec())?;
    let per_step = PyList::empty(py);
    for step in &f.steps {
        let e = PyDict::new(py);
        let entered = PyList::empty(py);
        for t in step.entered {
            entered.append(t)?;
        }
        e.set_item("start", step.start)?;
        e.set_item("entered", entered)?;
        e.set_item("progress", format!("{:?}", step.progress))?;
        e.set_item("hand_overs", step.hand_overs)?;
        e.set_item("on_the_face", step.on_the_face)?;
        e.set_item("relands", step.relands)?;
        per_step.append(e)?;
    }
    let first = f.steps[0];
    let entered = PyList::empty(py);
    for t in first.entered {
        entered.append(t)?;
    }
    d.set_item("entered", entered)?;
    d.set_item("hand_overs", first.hand_overs)?;
    d.set_item("steps", per_step)?;
    d.set_item("peak_u", PyArray1::from_slice(py, &tr.peak_u()))?;
    let plan = PyDict::new(py);
    plan.set_item("w", PyArray1::from_slice(py, f.plan.path.w()))?;
    plan.set_item("alpha", PyArray1::from_slice(py, f.plan.path.alpha()))?;
    plan.set_item("worst_margin", f.plan.worst_margin)?;
    d.set_item("plan", plan)?;
    d.set_item("log", out.map(|p| p.display().to_string()))?;
    Ok(d)
}
