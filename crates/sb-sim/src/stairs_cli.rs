//! `switchblade stairs`: the staircase of issue 16 on the floating base
//! ([`crate::stairs_scenario`]), from perched on the idler short of the first step to perched on
//! its top face: the approach, the transfer, the planned climb, the arc and the top law, one
//! law watched as six phases; with `--steps N` the next steps after it
//! ([`crate::floating::steps`]). Exit code 0 when every step ends perched on its top face, 1 when
//! the planner refuses the stair (before the run) or the robot fell or the sequence stopped
//! (the reason printed and logged), 2 for invalid settings. `--seeds A-B` flies every seed
//! (the modelled sensors' noise) in parallel and prints the completion table instead
//! ([`crate::stairs_scenario::stairs_over_seeds`]); exit 0 only if every seed completes.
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
    /// modelled sensors the step completes in 5 of seeds 1-20: issue 16)
    #[arg(long)]
    pub ideal_sensors: bool,
    /// Seed of the sensor noise
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Fly every seed from A to B (or 1 to N) with the modelled sensors, in parallel, and print
    /// the completion table (steps done, each step's time, peak torques, how each ended)
    /// instead of one run's report; no log. Exit 0 only if every seed completes every step
    #[arg(long, value_name = "A-B|N", value_parser = seed_range, conflicts_with_all = ["out", "seed", "ideal_sensors"])]
    pub seeds: Option<(u64, u64)>,
    /// The tread friction with the paper's normal force m g / sin α (eq 2) instead of the
    /// static m g sin α that this command flies by default
    #[arg(long, conflicts_with = "static_normal_force")]
    pub paper_normal_force: bool,
    /// The robot
    #[command(flatten)]
    pub robot: RobotArgs,
}

/// The most seeds one `--seeds` flies (each a whole flight in memory while it runs).
const MAX_SEEDS: u64 = 10_000;

/// `A-B` (A ≤ B) or `N` (1 to N, N ≥ 1), at most [`MAX_SEEDS`] seeds.
fn seed_range(v: &str) -> Result<(u64, u64), String> {
    let bad = || format!("expected A-B (A <= B) or N >= 1, at most {MAX_SEEDS} seeds, got {v:?}");
    let number = |s: &str| s.trim().parse::<u64>().map_err(|_| bad());
    let (a, b) = match v.split_once('-') {
        Some((a, b)) => (number(a)?, number(b)?),
        None => (1, number(v)?),
    };
    if a > b || b - a >= MAX_SEEDS { Err(bad()) } else { Ok((a, b)) }
}

/// Says why no flight was made; exit 1 for the planner's refusal, 2 for a bad setting.
fn refused(e: &StairsError) -> ExitCode {
    eprintln!("switchblade: {e}");
    ExitCode::from(if matches!(e, StairsError::NoClimb(_)) { 1 } else { 2 })
}

/// The report's first line: the stair and the start.
fn scenario_line(s: &StairsScenario) -> String {
    format!("scenario            stairs ({} step{}, rise {:.3} m, run {:.3} m, {:.3} m short of the touch)", s.steps, if s.steps == 1 { "" } else { "s" }, s.rise, s.run, s.approach)
}

/// The completion table of `--seeds`: one row a seed, then the rates.
fn table(s: &StairsScenario, (first, last): (u64, u64)) -> ExitCode {
    let rows = match crate::stairs_scenario::stairs_over_seeds(s, first..=last) {
        Ok(rows) => rows,
        Err(e) => return refused(&e),
    };
    let n = rows.len();
    println!("{}, modelled sensors, seeds {first}-{last}", scenario_line(s));
    println!("{:<6}{:<7}{:<24}{:<16}end", "seed", "steps", "step times (s)", "peak |u1| |u2|");
    for r in &rows {
        let times: Vec<String> = r.step_times.iter().map(|t| format!("{t:.1}")).collect();
        let times = if times.is_empty() { "-".to_string() } else { times.join(" ") };
        println!("{:<6}{:<7}{:<24}{:<16}{}", r.seed, format!("{}/{}", r.completed, s.steps), times, r.peak_u.map_or("-".to_string(), |u| format!("{:.3} {:.3}", u[0], u[1])), r.end);
    }
    let per_step: Vec<String> = (1..=s.steps as usize).map(|k| format!("step {k} {} of {n}", rows.iter().filter(|r| r.completed >= k).count())).collect();
    let all = rows.iter().filter(|r| r.completed == s.steps as usize).count();
    println!("completed           {all} of {n} ({}); peak |u| over the steps done", per_step.join(", "));
    if all == n { ExitCode::SUCCESS } else { ExitCode::from(1) }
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
    if let Some(range) = a.seeds {
        return table(&s, range);
    }
    let o = match stairs(&s, a.out.as_deref()) {
        Ok(o) => o,
        Err(e) => return refused(&e),
    };
    let f = &o.flight;
    let (w, al) = (f.plan.path.w(), f.plan.path.alpha());
    println!("{}", scenario_line(&s));
    println!("plan                w* {:.4} -> {:.4} m, alpha* {:.1} -> {:.1} deg, worst margin {:.3}", w[0], w[w.len() - 1], al[0].to_degrees(), al[al.len() - 1].to_degrees(), f.plan.worst_margin);
    println!("end                 {}", o.end);
    println!("steps completed     {} of {}", f.completed, s.steps);
    for (k, step) in f.steps.iter().enumerate() {
        let label = if f.steps.len() == 1 { String::new() } else { format!("step {} ", k + 1) };
        println!("{label:<20}{}", if step.on_the_face { "on the top face" } else { "not done" });
        println!("sequence            {:?}", step.progress);
        let phases: Vec<String> = PHASE_NAMES.iter().zip(step.entered).map(|(n, t)| t.map_or(format!("{n} -"), |t| format!("{n} {t:.2} s"))).collect();
        println!("phases entered      {}", phases.join(", "));
        println!("hand-overs          climb <-> arc {}, arc <-> top {}; the idler landed again {} time{}", step.hand_overs.0, step.hand_overs.1, step.relands, if step.relands == 1 { "" } else { "s" });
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
