//! Plan files: what `switchblade plan --out FILE` writes and `switchblade climb --plan FILE`
//! flies (TOML, written and read by the `toml` crate through serde).
//!
//! ```toml
//! # switchblade plan: feasible, worst margin 0.485 (sprocket motor) at w* = 0.2320 m
//! [stair]
//! rise = 0.178
//! run = 0.279
//!
//! [verdict]
//! feasible = true
//! worst_margin = 0.485
//! binding = "sprocket motor"
//! ...
//!
//! [path]
//! w = [0.0213, 0.0248, ...]          # m
//! alpha_deg = [133.0, 133.0, ...]
//!
//! [planner]                           # the settings it was made with
//! alpha_min_deg = 95.0
//! ...
//!
//! [params]                            # the robot the plan was made for
//! sigma_S = 8.0
//! ...
//! ```
//!
//! `[verdict]` is for the reader; `[stair]`, `[path]`, `[planner]` and `[params]` are read back.
//! With `[planner]` (files written since 2026-12-15) the stair and the settings let a flown plan
//! be made again for a robot the perch calibration measures to differ from its model
//! ([`crate::scenario::Scenario::replan`]); a file without it is flown as given.

use std::path::Path as FsPath;

use sb_control::planner::{Plan, PlanSettings};
use sb_model::ParamsBuilder;
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize)]
struct StairTable {
    rise: f64,
    run: f64,
}

#[derive(Serialize)]
struct Verdict {
    feasible: bool,
    worst_margin: f64,
    worst_w: f64,
    worst_alpha_deg: f64,
    binding: &'static str,
    binding_feedforward: f64,
    binding_friction: f64,
    binding_reserve: f64,
    mean_margin: f64,
}

#[derive(Serialize, Deserialize)]
struct PathTable {
    w: Vec<f64>,
    alpha_deg: Vec<f64>,
}

/// [`PlanSettings`] with its angles in degrees.
#[derive(Serialize, Deserialize)]
struct PlannerTable {
    alpha_min_deg: f64,
    alpha_max_deg: f64,
    alpha_steps: usize,
    w_steps: usize,
    end_clearance: f64,
    max_slope: f64,
    tilt_reserve: f64,
    max_chassis_angle_deg: f64,
    /// Absent in files written before it: no end constraint.
    #[serde(default)]
    end_alpha_min_deg: f64,
    /// Absent: any start row (and in files written before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    start_alpha_deg: Option<f64>,
}

impl From<&PlanSettings> for PlannerTable {
    fn from(s: &PlanSettings) -> Self {
        Self {
            alpha_min_deg: s.alpha_min.to_degrees(),
            alpha_max_deg: s.alpha_max.to_degrees(),
            alpha_steps: s.alpha_steps,
            w_steps: s.w_steps,
            end_clearance: s.end_clearance,
            max_slope: s.max_slope,
            tilt_reserve: s.tilt_reserve,
            max_chassis_angle_deg: s.max_chassis_angle.to_degrees(),
            end_alpha_min_deg: s.end_alpha_min.to_degrees(),
            start_alpha_deg: s.start_alpha.map(f64::to_degrees),
        }
    }
}

impl From<&PlannerTable> for PlanSettings {
    fn from(t: &PlannerTable) -> Self {
        Self {
            alpha_min: t.alpha_min_deg.to_radians(),
            alpha_max: t.alpha_max_deg.to_radians(),
            alpha_steps: t.alpha_steps,
            w_steps: t.w_steps,
            end_clearance: t.end_clearance,
            max_slope: t.max_slope,
            tilt_reserve: t.tilt_reserve,
            max_chassis_angle: t.max_chassis_angle_deg.to_radians(),
            end_alpha_min: t.end_alpha_min_deg.to_radians(),
            start_alpha: t.start_alpha_deg.map(f64::to_radians),
        }
    }
}

#[derive(Serialize)]
struct Written {
    stair: StairTable,
    verdict: Verdict,
    path: PathTable,
    planner: PlannerTable,
}

#[derive(Deserialize)]
struct Read {
    stair: StairTable,
    path: PathTable,
    planner: Option<PlannerTable>,
}

/// What a plan file holds for a climb: the stair, the knots (w* \[m\], α* \[rad\]) and the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanFile {
    /// (rise, run) \[m\].
    pub stair: (f64, f64),
    /// The knots (w*, α*) \[m, rad\].
    pub knots: Vec<(f64, f64)>,
    /// The robot the plan was made for, on top of the base given to [`read`].
    pub params: ParamsBuilder,
    /// The planner settings it was made with (`None`: a file from before they were written).
    pub settings: Option<PlanSettings>,
}

/// The one-line verdict (also the file's first comment line).
#[must_use]
pub fn verdict_line(plan: &Plan) -> String {
    format!(
        "{}, worst margin {:.3} ({}: feed-forward {:.3}, friction {:.3}, reserve {:.3}) at w* = {:.4} m, alpha* = {:.1} deg",
        if plan.feasible() { "feasible" } else { "infeasible" },
        plan.worst_margin,
        plan.binding.name(),
        plan.budget.feedforward,
        plan.budget.friction,
        plan.budget.reserve,
        plan.worst_at.0,
        plan.worst_at.1.to_degrees()
    )
}

/// The file text for `plan`, made for the robot `params` with `settings`.
///
/// # Errors
/// The TOML serializer's message (never expected for finite numbers).
pub fn format(plan: &Plan, params: &ParamsBuilder, settings: &PlanSettings) -> Result<String, String> {
    let written = Written {
        stair: StairTable { rise: plan.stair.rise, run: plan.stair.run },
        verdict: Verdict {
            feasible: plan.feasible(),
            worst_margin: plan.worst_margin,
            worst_w: plan.worst_at.0,
            worst_alpha_deg: plan.worst_at.1.to_degrees(),
            binding: plan.binding.name(),
            binding_feedforward: plan.budget.feedforward,
            binding_friction: plan.budget.friction,
            binding_reserve: plan.budget.reserve,
            mean_margin: plan.mean_margin,
        },
        path: PathTable { w: plan.path.w().to_vec(), alpha_deg: plan.path.alpha().iter().map(|a| a.to_degrees()).collect() },
        planner: PlannerTable::from(settings),
    };
    let body = toml::to_string(&written).map_err(|e| e.to_string())?;
    let header = format!("switchblade plan: {}\nthe robot it was made for is [params]", verdict_line(plan));
    Ok(format!("{}\n{}", body, crate::params_file::format(params, &header).replace("\n[params]", "\n\n[params]")))
}

/// Reads a plan file, its `[params]` on top of `base`.
///
/// # Errors
/// A message with the file name: unreadable, not TOML, a missing table, paths of different
/// lengths, or a bad parameter.
pub fn read(path: &FsPath, base: ParamsBuilder) -> Result<PlanFile, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    parse(&text, base).map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses plan-file text, its `[params]` on top of `base`.
///
/// # Errors
/// As [`read`].
pub fn parse(text: &str, base: ParamsBuilder) -> Result<PlanFile, String> {
    let read: Read = toml::from_str(text).map_err(|e| e.to_string().trim_end().replace('\n', "\n  "))?;
    if read.path.w.len() != read.path.alpha_deg.len() {
        return Err(format!(
            "[path] has {} values of w and {} of alpha_deg; they must pair up",
            read.path.w.len(),
            read.path.alpha_deg.len()
        ));
    }
    let params = crate::params_file::parse(text, base)?;
    Ok(PlanFile {
        stair: (read.stair.rise, read.stair.run),
        knots: read.path.w.iter().zip(&read.path.alpha_deg).map(|(&w, &a)| (w, a.to_radians())).collect(),
        params,
        settings: read.planner.as_ref().map(PlanSettings::from),
    })
}
