//! The scenarios of sb-sim: `simulate(scenario, **settings)` runs a whole closed-loop
//! simulation in Rust (the GIL released) and returns a dict of numpy arrays.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sb_estim::EstimatorKind;
use sb_model::Mode;
use sb_sim::scenario::{Kind, Recording, Scenario, simulate_recorded};
use sb_sim::trace::Retention;
use sb_sim::sensors::StateEstimator;

use crate::errors::{type_error, value};
use crate::params::PyParams;

/// The mode names in code order: `result["mode"] == 3` means "TC".
const MODE_NAMES: [&str; 4] = [Mode::ALL[0].name(), Mode::ALL[1].name(), Mode::ALL[2].name(), Mode::ALL[3].name()];

/// The mode code of the arrays (`Mode::index`, NS 0 … TC 3).
fn mode_code(m: Mode) -> u8 {
    m.index() as u8
}

pub(crate) fn rows<'py, const N: usize>(py: Python<'py>, v: &[[f64; N]]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = v.iter().flatten().copied().collect();
    numpy::ndarray::Array2::from_shape_vec((v.len(), N), flat)
        .map(|a| a.to_pyarray(py))
        .unwrap_or_else(|_| numpy::ndarray::Array2::<f64>::zeros((0, N)).to_pyarray(py))
}

/// A dict with a trace's "t" (n,), "q", "qd" (n, 4), "x_hat", "x_ref" (n, 6), "u" (n, 2): what
/// every run's result starts with.
pub(crate) fn trajectory_dict<'py>(py: Python<'py>, tr: &sb_sim::trace::Trace) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_slice(py, &tr.t))?;
    d.set_item("q", rows(py, &tr.q))?;
    d.set_item("qd", rows(py, &tr.qd))?;
    d.set_item("x_hat", rows(py, &tr.x_hat))?;
    d.set_item("x_ref", rows(py, &tr.x_ref))?;
    d.set_item("u", rows(py, &tr.u))?;
    Ok(d)
}

pub(crate) fn float(key: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(type_error(format!("setting {key} must be a number, got bool")));
    }
    v.extract::<f64>().map_err(|_| type_error(format!("setting {key} must be a number, got {}", type_name(v))))
}

pub(crate) fn flag(key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    v.extract::<bool>().map_err(|_| type_error(format!("setting {key} must be a bool, got {}", type_name(v))))
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

fn estimator(name: &str) -> PyResult<EstimatorKind> {
    Ok(match name {
        "like-edge" | "like_edge" => EstimatorKind::LikeEdge,
        "any-edge" | "any_edge" => EstimatorKind::AnyEdge,
        "counts-per-step" | "counts_per_step" => EstimatorKind::CountsPerStep,
        "mt" | "m/t" => EstimatorKind::MtMethod,
        "pll" => EstimatorKind::Pll,
        other => {
            return Err(value(format!(
                "unknown estimator '{other}': expected like-edge, any-edge, counts-per-step, mt or pll"
            )));
        }
    })
}

/// Applies keyword settings to a scenario (names as in the docstring of `simulate`).
fn apply(s: &mut Scenario, settings: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    let Some(d) = settings else { return Ok(()) };
    let mut plant_overrides: Option<Bound<'_, PyDict>> = None;
    let mut plan_knots: Option<Vec<(f64, f64)>> = None;
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        match key.as_str() {
            "duration" => s.duration = float(&key, &v)?,
            "move_time" => s.move_time = float(&key, &v)?,
            "alpha" => s.alpha = float(&key, &v)?,
            "alpha_deg" => s.alpha = float(&key, &v)?.to_radians(),
            "w_start" => s.w_start = float(&key, &v)?,
            "w_end" => s.w_end = float(&key, &v)?,
            "rise" => s.rise = if v.is_none() { None } else { Some(float(&key, &v)?) },
            "pitch0" => s.pitch0 = float(&key, &v)?,
            "start_stuck" => s.start_stuck = flag(&key, &v)?,
            "calibrate_chassis" => s.calibrate_chassis = flag(&key, &v)?,
            "a_S" => s.compensator.0 = float(&key, &v)?,
            "b_S" => s.compensator.1 = float(&key, &v)?,
            "a_T" => s.compensator.2 = float(&key, &v)?,
            "b_T" => s.compensator.3 = float(&key, &v)?,
            "compensator" => {
                if !flag(&key, &v)? {
                    s.compensator.0 = 0.0;
                    s.compensator.2 = 0.0;
                }
            }
            "phi_gain_scale" => s.phi_gain_scale = float(&key, &v)?,
            "constant_gain_norm" => s.constant_gain_norm = flag(&key, &v)?,
            "ideal_sensors" => s.ideal_sensors = flag(&key, &v)?,
            "floating_base" => s.floating_base = flag(&key, &v)?,
            "mu_edge" => s.mu_edge = float(&key, &v)?,
            "estimator" => {
                let name: String = v.extract().map_err(|_| type_error("setting estimator must be a str"))?;
                match name.as_str() {
                    "kalman" => s.state_estimator = StateEstimator::Kalman,
                    "paper" => s.state_estimator = StateEstimator::Paper,
                    // A velocity estimator's name: the paper's chain with that estimator.
                    other => {
                        s.estimator = estimator(other).map_err(|_| {
                            value(format!(
                                "unknown estimator '{other}': expected kalman, paper, or a velocity estimator (like-edge, any-edge, counts-per-step, mt, pll)"
                            ))
                        })?;
                        s.state_estimator = StateEstimator::Paper;
                    }
                }
            }
            "velocity_estimator" => {
                let name: String = v.extract().map_err(|_| type_error("setting velocity_estimator must be a str"))?;
                s.estimator = estimator(&name)?;
            }
            "plant_params" => {
                // A dict {paper name: value} applied on top of the design's parameters, or a Params.
                if v.is_none() {
                    s.plant_params = None;
                } else if let Ok(p) = v.cast::<PyParams>() {
                    s.plant_params = Some(p.get().inner.to_builder());
                } else {
                    let d = v.cast::<PyDict>().map_err(|_| type_error("setting plant_params must be a dict of {name: value} or a Params"))?;
                    plant_overrides = Some(d.clone());
                }
            }
            "plan" => {
                // The dict `plan()` returns (its "w", "alpha" knots and "rise"), or None.
                if v.is_none() {
                    s.plan = None;
                } else {
                    let d = v.cast::<PyDict>().map_err(|_| type_error("setting plan must be the dict plan() returns, or None"))?;
                    let get = |k: &str| -> PyResult<Vec<f64>> {
                        d.get_item(k)?
                            .ok_or_else(|| type_error(format!("setting plan lacks \"{k}\"")))?
                            .extract()
                            .map_err(|_| type_error(format!("plan[\"{k}\"] must be a sequence of numbers")))
                    };
                    let (w, alpha) = (get("w")?, get("alpha")?);
                    if w.len() != alpha.len() {
                        return Err(value(format!("plan has {} values of w and {} of alpha; they must pair up", w.len(), alpha.len())));
                    }
                    if let Some(r) = d.get_item("rise")? {
                        s.rise = Some(float("plan[\"rise\"]", &r)?);
                    }
                    s.replan = replan_of(d)?;
                    plan_knots = Some(w.into_iter().zip(alpha).collect());
                }
            }
            "encoder_errors" => s.encoder_errors = flag(&key, &v)?,
            "edge_timing" => {
                let name: String = v.extract().map_err(|_| type_error("setting edge_timing must be a str: \"sampled\" or \"exact\""))?;
                s.edge_timing = Some(sb_sim::edge_timing::EdgeTiming::parse(&name).map_err(value)?);
            }
            "seed" => s.seed = v.extract().map_err(|_| type_error("setting seed must be a non-negative int"))?,
            "rtol" => s.rtol = float(&key, &v)?,
            "atol" => s.atol = float(&key, &v)?,
            other => {
                return Err(type_error(format!(
                    "simulate() got an unexpected setting '{other}' (see help(switchblade.simulate))"
                )));
            }
        }
    }
    if let Some(knots) = plan_knots {
        if !matches!(s.kind, Kind::Climb | Kind::Descend) {
            return Err(value(format!("plan= flies a climb or a descent, not a {}", s.kind.name())));
        }
        let p = s.build_params().map_err(value)?;
        s.plan = Some(sb_control::Path::new(&p, &knots, 4).map_err(|e| value(format!("plan: {e}")))?);
    }
    // After the loop: plant_params={...} goes on top of whatever params the design got.
    if let Some(over) = plant_overrides {
        let mut plant = s.params;
        for (k, v) in over.iter() {
            let name: String = k.extract().map_err(|_| type_error("plant_params keys must be parameter names (str)"))?;
            let x = float(&format!("plant_params[{name:?}]"), &v)?;
            plant.set(&name, x).map_err(|_| {
                value(format!("plant_params: unknown parameter '{name}' (known: {})", sb_model::ParamsBuilder::NAMES.join(", ")))
            })?;
        }
        s.plant_params = Some(plant);
    }
    if s.kind != Kind::Balance && s.duration < s.move_time && !d.contains("duration")? {
        s.duration = s.move_time;
    }
    Ok(())
}

/// Runs a scenario of sb-sim and returns its recording.
///
/// `scenario` is "balance", "traverse", "climb" or "descend" (the presets of sb-sim; the
/// paper's values), or "stairs" (issue 16's whole step on the floating base, as `switchblade
/// stairs`: settings steps (1 to 20, one after the other), rise, run, approach [m], climb, arc
/// [s], ideal_sensors, seed, normal_force ("static", the default there, or "paper"); it returns
/// "t", "q", "qd", "x_hat", "x_ref", "u", "end", "completed" (every step done, perched on the
/// last top face), "completed_steps", "progress" (the last step's sequence), "phase_names",
/// "entered" and "hand_overs" (the first step's: each phase's entry [s] or None), "steps"
/// (each step begun: {"start", "entered", "progress", "hand_overs", "on_the_face"}),
/// "peak_u", "plan" {"w", "alpha", "worst_margin"}, "log"; a stair the planner refuses is a
/// ValueError before the run). Keyword settings override the preset: duration, move_time [s], alpha [rad]
/// or alpha_deg, w_start, w_end, rise [m], pitch0 [rad], start_stuck, calibrate_chassis (the
/// perch calibration of the chassis moment, on by default), a_S, b_S, a_T, b_T,
/// compensator (False: a_S = a_T = 0), phi_gain_scale, constant_gain_norm, ideal_sensors,
/// floating_base (fly the floating-base plant held on the edge, issue 16, instead of the edge
/// model), mu_edge (its treads' Coulomb coefficient on the edge, default 0.8),
/// estimator ("kalman", the default; "paper", the paper's chain; or a velocity estimator's name,
/// "like-edge", "any-edge", "counts-per-step", "mt", "pll", for the paper's chain with it),
/// velocity_estimator, plan (the dict `plan()` returns: climb flies its path, descend flies it
/// backwards; with its "run" and "settings", a robot the perch calibration measures to differ
/// from its model flies the plan made again for it), plant_params (a dict {paper name: value}
/// on top of `params`, or a Params: the simulated robot differs from the designed one),
/// encoder_errors, edge_timing ("exact", the default on the edge model: where the integrated
/// trajectory crosses each boundary; "sampled", the floating base's: the true angles every
/// 0.5 ms, linear between), seed, rtol, atol;
/// `params` a Params (what the controller and the observer are designed with); `out` a path to
/// write the MCAP log to, written while the run goes (a run killed at any moment leaves every
/// finished chunk, which `read_log` recovers); `keep_in_memory` (default True): False keeps only
/// the latest instant, for runs too long for memory (it needs `out`; the arrays then hold the
/// final instant only, the summaries still cover the whole run). A kept run longer than about 7
/// simulated hours (1 GiB of trace) is refused with ValueError before it starts.
///
/// Returns a dict: arrays "t" (n,), "q", "qd" (n, 4), "mode" (n,) codes into "mode_names",
/// "x_hat", "x_ref" (n, 6), "u", "u_feedback", "u_friction", "u_ref" (n, 2), "fault" (n,),
/// with modelled sensors "stuck" (n, 2) (stiction detected, tread and chassis, 0/1),
/// "friction_hat" (n, 2) (the Kalman filter's friction torques [N·m], NaN with the paper's chain),
/// "watchdog" (n,) (an encoder watchdog had tripped), and "observer_radius" (k, 3) (φ*, the
/// estimator's and the output-feedback loop's spectral radius at each scheduled point; no rows
/// unless the Kalman filter ran),
/// "energy" (n,); and "events" (list of dicts), "end" (str), "completed" (bool), "held"
/// (bool: completed and near the reference at the end, as the estimator table counts), "table2"
/// (dict), "peak_u", "mode_time" (NS, T, C, TC [s]), "switches", "energy_residual" [J], "work",
/// "impact_loss", "margins" (k, 2), "steps", "rhs_evals", "summary" (the CLI's table), "log",
/// "edge_load" (floating_base only, else None: {"min_normal_force" [N], "max_friction_ratio"},
/// what the edge contact carried).
#[pyfunction]
#[pyo3(signature = (scenario, *, params = None, out = None, keep_in_memory = true, **settings))]
fn simulate<'py>(
    py: Python<'py>,
    scenario: &str,
    params: Option<&Bound<'py, PyParams>>,
    out: Option<PathBuf>,
    keep_in_memory: bool,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    if scenario == "stairs" {
        return crate::stairs::simulate_stairs(py, params, out, keep_in_memory, settings);
    }
    let s = scenario_from(scenario, params, settings)?;
    if !keep_in_memory && out.is_none() {
        return Err(value("keep_in_memory=False needs out=PATH: the run is kept only in its log".to_string()));
    }
    let retention = if keep_in_memory { Retention::All } else { Retention::Latest };
    let log_path = out.clone();
    let outcome = py
        .detach(move || simulate_recorded(&s, &mut |_| {}, Recording { log: log_path.as_deref(), retention }))
        .map_err(value)?;
    let log = out;
    let tr = &outcome.run.trace;
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_slice(py, &tr.t))?;
    d.set_item("q", rows(py, &tr.q))?;
    d.set_item("qd", rows(py, &tr.qd))?;
    let modes: Vec<u8> = tr.mode.iter().map(|m| mode_code(*m)).collect();
    d.set_item("mode", PyArray1::from_vec(py, modes))?;
    d.set_item("mode_names", MODE_NAMES.to_vec())?;
    d.set_item("x_hat", rows(py, &tr.x_hat))?;
    d.set_item("x_ref", rows(py, &tr.x_ref))?;
    d.set_item("u", rows(py, &tr.u))?;
    d.set_item("u_feedback", rows(py, &tr.u_feedback))?;
    d.set_item("u_friction", rows(py, &tr.u_friction))?;
    d.set_item("u_ref", rows(py, &tr.u_ref))?;
    d.set_item("fault", PyArray1::from_vec(py, tr.fault.clone()))?;
    let stuck: Vec<[f64; 2]> = tr.stuck.iter().map(|s| [f64::from(u8::from(s[0])), f64::from(u8::from(s[1]))]).collect();
    d.set_item("stuck", rows(py, &stuck))?;
    d.set_item("friction_hat", rows(py, &tr.friction_hat))?;
    d.set_item("watchdog", PyArray1::from_vec(py, tr.watchdog.clone()))?;
    let radius: Vec<[f64; 3]> = outcome.observer_radius.iter().map(|&(a, b, c)| [a, b, c]).collect();
    d.set_item("observer_radius", rows(py, &radius))?;
    d.set_item("energy", PyArray1::from_slice(py, &tr.energy))?;
    let events = PyList::empty(py);
    for e in &tr.events {
        let ev = PyDict::new(py);
        ev.set_item("t", e.t)?;
        ev.set_item("kind", e.kind.name())?;
        ev.set_item("mode", e.mode.name())?;
        events.append(ev)?;
    }
    d.set_item("events", events)?;
    d.set_item("end", outcome.run.end.to_string())?;
    d.set_item("completed", outcome.run.end.completed())?;
    d.set_item("held", sb_sim::study::held(&outcome))?;
    let t2 = tr.table_two();
    let table = PyDict::new(py);
    table.set_item("rms_tread_error", t2.rms_tread_error)?;
    table.set_item("rms_tread_rate", t2.rms_tread_rate)?;
    table.set_item("rms_u1", t2.rms_u1)?;
    d.set_item("table2", table)?;
    d.set_item("peak_u", PyArray1::from_slice(py, &tr.peak_u()))?;
    d.set_item("mode_time", PyArray1::from_slice(py, &tr.mode_time))?;
    d.set_item("switches", tr.switches())?;
    d.set_item("energy_residual", tr.energy_residual())?;
    d.set_item("work", PyArray1::from_slice(py, &tr.work))?;
    d.set_item("impact_loss", tr.impact_loss)?;
    match outcome.run.edge_load {
        Some(load) => {
            let e = PyDict::new(py);
            e.set_item("min_normal_force", load.min_normal_force)?;
            e.set_item("max_friction_ratio", load.max_friction_ratio)?;
            d.set_item("edge_load", e)?;
        }
        None => d.set_item("edge_load", py.None())?,
    }
    let margins: Vec<[f64; 2]> = outcome.margins.iter().map(|(phi, m)| [*phi, *m]).collect();
    d.set_item("margins", rows(py, &margins))?;
    d.set_item("steps", outcome.run.stats.steps)?;
    d.set_item("rhs_evals", outcome.run.stats.rhs_evals)?;
    d.set_item("summary", outcome.summary())?;
    d.set_item("log", log.map(|p| p.display().to_string()))?;
    Ok(d)
}

/// The scenario of `simulate`'s arguments: the preset, `params`, then the settings.
fn scenario_from(scenario: &str, params: Option<&Bound<'_, PyParams>>, settings: Option<&Bound<'_, PyDict>>) -> PyResult<Scenario> {
    let kind = Kind::parse(scenario).map_err(value)?;
    let mut s = Scenario::preset(kind);
    if let Some(p) = params {
        s.params = p.get().inner.to_builder();
    }
    apply(&mut s, settings)?;
    Ok(s)
}

/// The summary of one sweep point as the dict `switchblade.sweep` makes its rows from.
fn summary_dict<'py>(py: Python<'py>, r: &sb_sim::sweep::Summary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("completed", r.completed)?;
    d.set_item("end", &r.end)?;
    d.set_item("t_end", r.t_end)?;
    d.set_item("rms_tread_error", r.rms_tread_error)?;
    d.set_item("rms_tread_rate", r.rms_tread_rate)?;
    d.set_item("rms_u1", r.rms_u1)?;
    d.set_item("peak_u1", r.peak_u[0])?;
    d.set_item("peak_u2", r.peak_u[1])?;
    d.set_item("switches", r.switches)?;
    d.set_item("energy_residual", r.energy_residual)?;
    d.set_item("steps", r.steps)?;
    d.set_item("rhs_evals", r.rhs_evals)?;
    Ok(d)
}

/// One sweep point run here: `simulate`'s arguments (the settings as a dict), its summary as a
/// dict (`completed`, `end`, `t_end`, `rms_tread_error`, `rms_tread_rate`, `rms_u1`, `peak_u1`,
/// `peak_u2`, `switches`, `energy_residual`, `steps`, `rhs_evals`). What `switchblade.sweep`
/// runs on an executor's workers. ValueError/TypeError for bad settings, as `simulate`.
#[pyfunction]
#[pyo3(name = "_summarize", signature = (scenario, params = None, settings = None))]
fn summarize<'py>(
    py: Python<'py>,
    scenario: &str,
    params: Option<&Bound<'py, PyParams>>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario_from(scenario, params, settings)?;
    let r = py.detach(move || sb_sim::sweep::summarize(&s)).map_err(value)?;
    summary_dict(py, &r)
}

/// Many sweep points on sb-sim's rayon pool (`threads`, default one per core), the GIL released:
/// `points` is a list of (scenario, params or None, settings dict or None). Returns one entry a
/// point, in order: its summary dict, or the error message (str) of a point whose settings are
/// invalid; the other points still run.
#[pyfunction]
#[pyo3(name = "_sweep_rayon", signature = (points, threads = None))]
fn sweep_rayon<'py>(
    py: Python<'py>,
    points: Vec<(String, Option<Bound<'py, PyParams>>, Option<Bound<'py, PyDict>>)>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyList>> {
    // Settings are read here (under the GIL); only the valid points run.
    let mut scenarios = Vec::with_capacity(points.len());
    let mut entries: Vec<Result<usize, String>> = Vec::with_capacity(points.len());
    for (scenario, params, settings) in &points {
        match scenario_from(scenario, params.as_ref(), settings.as_ref()) {
            Ok(s) => {
                entries.push(Ok(scenarios.len()));
                scenarios.push(s);
            }
            Err(e) => entries.push(Err(e.value(py).to_string())),
        }
    }
    let results = py.detach(move || sb_sim::sweep::run(&scenarios, threads)).map_err(value)?;
    let out = PyList::empty(py);
    for entry in entries {
        match entry.map(|i| &results[i]) {
            Ok(Ok(r)) => out.append(summary_dict(py, r)?)?,
            Ok(Err(e)) => out.append(e)?,
            Err(e) => out.append(e)?,
        }
    }
    Ok(out)
}

/// Adds the simulation functions to the module.
/// Decodes a firmware telemetry capture (the bytes of 144-byte frames, sb-control's
/// `telemetry`) into an MCAP log at `out` with the simulator's channels (`/sensors`,
/// `/estimate`, `/command`, `/mode`, `/events`) and `/telemetry`, as
/// `switchblade telemetry` does. `clock_hz` is the capture clock of the frames' sampling
/// instants. Returns {"frames", "skipped_bytes", "rejected_frames", "gaps", "messages"}.
/// ValueError when the capture cannot be read, the log cannot be written, or `clock_hz` is not
/// positive.
#[pyfunction]
#[pyo3(signature = (capture, out, *, clock_hz = 40e6))]
fn decode_telemetry<'py>(py: Python<'py>, capture: PathBuf, out: PathBuf, clock_hz: f64) -> PyResult<Bound<'py, PyDict>> {
    if !(clock_hz.is_finite() && clock_hz > 0.0) {
        return Err(value(format!("clock_hz must be finite and positive, got {clock_hz}")));
    }
    let r = py
        .detach(|| sb_sim::telemetry::capture_to_mcap(&capture, &out, clock_hz))
        .map_err(|e| value(format!("telemetry {}: {e}", capture.display())))?;
    let d = PyDict::new(py);
    d.set_item("frames", r.frames)?;
    d.set_item("skipped_bytes", r.skipped_bytes)?;
    d.set_item("rejected_frames", r.rejected_frames)?;
    d.set_item("gaps", r.gaps)?;
    d.set_item("messages", r.messages)?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(decode_telemetry, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(summarize, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_rayon, m)?)?;
    m.add("MODE_NAMES", MODE_NAMES.to_vec())?;
    Ok(())
}

/// The stair and planner settings of a `plan()` dict ("rise", "run", "settings"), for making the
/// plan again for a robot the perch calibration measures to differ from its model; `None` when
/// the dict lacks them (a hand-made plan is flown as given).
fn replan_of(d: &Bound<'_, PyDict>) -> PyResult<Option<(sb_model::Stair<f64>, sb_control::planner::PlanSettings)>> {
    let (Some(rise), Some(run), Some(given)) = (d.get_item("rise")?, d.get_item("run")?, d.get_item("settings")?) else {
        return Ok(None);
    };
    let given = given.cast::<PyDict>().map_err(|_| type_error("plan[\"settings\"] must be the dict plan() returns"))?;
    let mut settings = sb_control::planner::PlanSettings::default();
    let mut edge_friction = None;
    for (k, v) in given.iter() {
        let key: String = k.extract().map_err(|_| type_error("plan[\"settings\"] keys must be str"))?;
        let name = format!("plan[\"settings\"][{key:?}]");
        match key.as_str() {
            "tilt_reserve" => settings.tilt_reserve = float(&name, &v)?,
            "max_chassis_angle_deg" => settings.max_chassis_angle = float(&name, &v)?.to_radians(),
            "max_slope" => settings.max_slope = float(&name, &v)?,
            "end_clearance" => settings.end_clearance = float(&name, &v)?,
            "end_alpha_min_deg" => settings.end_alpha_min = float(&name, &v)?.to_radians(),
            "start_alpha_deg" => settings.start_alpha = Some(float(&name, &v)?.to_radians()),
            "alpha_steps" => settings.alpha_steps = v.extract().map_err(|_| type_error(format!("{name} must be an int")))?,
            "w_steps" => settings.w_steps = v.extract().map_err(|_| type_error(format!("{name} must be an int")))?,
            "edge_friction" => edge_friction = Some(float(&name, &v)?),
            other => return Err(type_error(format!("plan[\"settings\"] has an unknown setting '{other}'"))),
        }
    }
    let settings = edge_friction.map_or(settings, |mu| settings.with_edge_friction(mu));
    let stair = sb_model::Stair { rise: float("plan[\"rise\"]", &rise)?, run: float("plan[\"run\"]", &run)? };
    Ok(Some((stair, settings)))
}
