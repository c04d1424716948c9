//! `switchblade stairs`: the staircase of issue 16 on the floating base
//! ([`crate::stairs_scenario`]), from perched on the idler short of the first step to perched on
//! its top face: the approach, the transfer, the planned climb, the arc and the top law, one
//! law watched as six phases; with `--steps N` the next steps after it
//! ([`crate::floating::steps`]). Exit code 0 when every step ends perched on its top face, 1 when
//! the planner refuses the stair (before the run) or the robot fell or the sequence stopped
//! (the reason printed and logged), 2 for invalid settings.
//!
//! The robot's tread friction takes the static normal force (eq 2 with m g sin α,
//! `--static-normal-force` of the other commands) unless `--paper-normal-force` is given: at the
//! touch's α = 162° the paper's m g / sin α is 3.2 m g where the belt carries 0.31 m g, ten
//! times the friction the transfer was designed for, and the σ_S = 8 robot tips in the swing
//! with it (ideal sensors, the sequence's tracking limit in phase 1).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use crate::cli::{RobotArgs, number};
use crate::floating::staircase::{PHASE_NAMES, StepTimes};
use crate::stairs_scenario::{StairsError, StairsScenario, stairs};

/// The options of `stairs`.
#[derive(Args, Clone, Debug)]
pub struct StairsArgs {
    /// Write the MCAP log (the channels of every run, the Foxglove scene), during the run
    #[arg(long, value_name = "FILE.mcap", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Steps to climb, one after the other (1 to 20)
    #[arg(long, default_value_t = 1)]
    pub steps: u32,
    /// The step's rise (m)
    #[arg(long, value_name = "M", value_parser = number, default_value_t = 0.178)]
    pub rise: f64,
    /// The step's run (m)
    #[arg(long = "run", value_name = "M", value_parser = number, default_value_t = 0.279)]
    pub run_depth: f64,
    /// Start this far short of the touch (m), perched on the idler
    #[arg(long, value_name = "M", value_parser = number, default_value_t = 0.02)]
    pub approach: f64,
    /// Duration of the climb along the planned path (s)
    #[arg(long, value_name = "S", value_parser = number, default_value_t = StepTimes::default().climb)]
    pub climb: f64,
    /// Duration of the idler's move over the edge onto the top face (s)
    #[arg(long, value_name = "S", value_parser = number, default_value_t = StepTimes::default().arc)]
    pub arc: f64,
    /// Ideal sensors (x̂ = x) instead of the modelled ones and the Kalman filter (with the
    /// modelled sensors the step completes in 3 of seeds 1-20: issue 16)
    #[arg(long)]
    pub ideal_sensors: bool,
    /// Seed of the sensor noise
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The tread friction with the paper's normal force m g / sin α (eq 2) instead of the
    /// static m g sin α that this command flies by default
    #[arg(long, conflicts_with = "static_normal_force")]
    pub paper_normal_force: bool,
    /// The robot
    #[command(flatten)]
    pub robot: RobotArgs,
}

/// Runs `stairs`.
#[must_use]
pub fn run(a: &StairsArgs) -> ExitCode {
    let base = sb_model::ParamsBuilder { normal_force: sb_model::NormalForce::Static, ..Default::default() };
    let params = match a.robot.apply(base) {
        Ok(p) if a.paper_normal_force => sb_model::ParamsBuilder { normal_force: sb_model::NormalForce::Paper, ..p },
        Ok(p) => p,
        Err(e) => {
            eprintln!("switchblade: {e}");
            return ExitCode::from(2);
        }
    };
    let s = StairsScenario {
        params,
        steps: a.steps,
        rise: a.rise,
        run: a.run_depth,
        approach: a.approach,
        times: StepTimes { climb: a.climb, arc: a.arc, ..StepTimes::default() },
        ideal_sensors: a.ideal_sensors,
        seed: a.seed,
    };
    let o = match stairs(&s, a.out.as_deref()) {
        Ok(o) => o,
        Err(e @ StairsError::NoClimb(_)) => {
            eprintln!("switchblade: {e}");
            return ExitCode::from(1);
        }
        Err(e) => {
            eprintln!("switchblade: {e}");
            return ExitCode::from(2);
        }
    };
    let f = &o.flight;
    let (w, al) = (f.plan.path.w(), f.plan.path.alpha());
    println!("scenario            stairs ({} step{}, rise {:.3} m, run {:.3} m, {:.3} m short of the touch)", s.steps, if s.steps == 1 { "" } else { "s" }, s.rise, s.run, s.approach);
    println!("plan                w* {:.4} -> {:.4} m, alpha* {:.1} -> {:.1} deg, worst margin {:.3}", w[0], w[w.len() - 1], al[0].to_degrees(), al[al.len() - 1].to_degrees(), f.plan.worst_margin);
    println!("end                 {}", o.end);
    println!("steps completed     {} of {}", f.completed, s.steps);
    for (k, step) in f.steps.iter().enumerate() {
        let label = if f.steps.len() == 1 { String::new() } else { format!("step {} ", k + 1) };
        println!("{label:<20}{}", if step.on_the_face { "on the top face" } else { "not done" });
        println!("sequence            {:?}", step.progress);
        let phases: Vec<String> = PHASE_NAMES.iter().zip(step.entered).map(|(n, t)| t.map_or(format!("{n} -"), |t| format!("{n} {t:.2} s"))).collect();
        println!("phases entered      {}", phases.join(", "));
        println!("hand-overs          climb <-> arc {}, arc <-> top {}", step.hand_overs.0, step.hand_overs.1);
    }
    if let Some(e) = &f.error {
        println!("next step           not made: {e}");
    }
    let peak = f.run.trace.peak_u();
    println!("peak u              {:.3} {:.3}", peak[0], peak[1]);
    if let (Some(path), Some(n)) = (&a.out, o.logged) {
        println!("log                 {} ({n} messages)", path.display());
    }
    if f.completed == f.steps.len() && f.steps.len() == s.steps as usize { ExitCode::SUCCESS } else { ExitCode::from(1) }
}
