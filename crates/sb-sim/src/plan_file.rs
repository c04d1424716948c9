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
//! [params]                            # the robot the plan was made for
//! sigma_S = 8.0
//! ...
//! ```
//!
//! `[verdict]` is for the reader; only `[stair]`, `[path]` and `[params]` are read back.

use std::path::Path as FsPath;

use sb_control::planner::Plan;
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

#[derive(Serialize)]
struct Written {
    stair: StairTable,
    verdict: Verdict,
    path: PathTable,
}

#[derive(Deserialize)]
struct Read {
    stair: StairTable,
    path: PathTable,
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

/// The file text for `plan`, made for the robot `params`.
///
/// # Errors
/// The TOML serializer's message (never expected for finite numbers).
pub fn format(plan: &Plan, params: &ParamsBuilder) -> Result<String, String> {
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
    })
}
