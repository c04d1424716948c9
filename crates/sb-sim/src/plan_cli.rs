//! `switchblade plan` and `switchblade study`: plan the climb of a stair ([`sb_control::planner`]), print the verdict,
//! write the plan file ([`crate::plan_file`]) and optionally fly it in closed loop over seeds.
//!
//! Exit code 0: feasible (and, with `--verify`, completed in every run); 1: infeasible, no path,
//! or a verification run that did not complete; 2: invalid stair, settings or parameters.

use std::process::ExitCode;

use sb_control::planner::{PlanError, PlanSettings, plan};
use sb_model::{ParamsBuilder, Stair};

use crate::cli::{DesignStudyArgs, PlanArgs};
use crate::scenario::Scenario;

/// The planner settings these options give.
#[must_use]
pub fn settings(a: &PlanArgs) -> PlanSettings {
    let mut s = PlanSettings::default();
    if let Some(v) = a.tilt_reserve {
        s.tilt_reserve = v;
    }
    if let Some(v) = a.max_chassis_angle {
        s.max_chassis_angle = v.to_radians();
    }
    if let Some(v) = a.max_slope {
        s.max_slope = v;
    }
    if let Some(v) = a.end_clearance {
        s.end_clearance = v;
    }
    if let Some(v) = a.end_alpha_min {
        s.end_alpha_min = v.to_radians();
    }
    s.start_alpha = a.start_alpha.map(f64::to_radians);
    match a.edge_friction {
        Some(mu) => s.with_edge_friction(mu),
        None => s,
    }
}

/// Runs `switchblade plan`.
#[must_use]
pub fn run(a: &PlanArgs) -> ExitCode {
    let fail = |msg: String| {
        eprintln!("switchblade plan: {msg}");
        ExitCode::from(2)
    };
    let builder = match a.robot.apply(ParamsBuilder::default()) {
        Ok(b) => b,
        Err(e) => return fail(e),
    };
    let p = match builder.build::<f64>() {
        Ok(p) => p,
        Err(e) => return fail(e.to_string()),
    };
    let stair = match Stair::new(&p, a.rise, a.run) {
        Ok(s) => s,
        Err(e) => return fail(format!("impossible stair: {e}")),
    };
    let planned = match plan(&p, &stair, &settings(a)) {
        Ok(pl) => pl,
        Err(e @ (PlanError::NoStart { .. } | PlanError::NoPath { .. })) => {
            println!("verdict             infeasible: {e}");
            return ExitCode::from(1);
        }
        Err(e) => return fail(e.to_string()),
    };
    let (w0, w1) = planned.path.w_range();
    let (lo, hi) = planned.path.alpha_range();
    println!("stair               rise {} m, run {} m, edge radius {} m", stair.rise, stair.run, p.rho());
    println!("verdict             {}", crate::plan_file::verdict_line(&planned));
    println!(
        "path                w* {w0:.4} -> {w1:.4} m, alpha* {:.1} -> {:.1} deg (range {:.1}..{:.1}), {} knots",
        planned.path.alpha()[0].to_degrees(),
        planned.path.alpha()[planned.path.alpha().len() - 1].to_degrees(),
        lo.to_degrees(),
        hi.to_degrees(),
        planned.path.w().len()
    );
    println!("mean margin         {:.3}", planned.mean_margin);
    if let Some(out) = &a.out {
        let text = match crate::plan_file::format(&planned, &builder, &settings(a)) {
            Ok(t) => t,
            Err(e) => return fail(e),
        };
        if let Err(e) = std::fs::write(out, text) {
            return fail(format!("cannot write {}: {e}", out.display()));
        }
        println!("plan                {}", out.display());
    }
    let mut ok = planned.feasible();
    if let Some(n) = a.verify {
        let runs = crate::design_study::verification_runs(&Scenario::planned_climb(builder, &planned, settings(a)), n);
        let results = match crate::sweep::run(&runs, None) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        let done = results.iter().filter(|r| matches!(r, Ok(s) if s.completed)).count();
        println!("closed loop         {done}/{n} climbs completed (modelled sensors, Kalman filter, seeds 1..={n}, encoder errors on even seeds)");
        for (seed, r) in (1..=n).zip(&results) {
            match r {
                Ok(s) if !s.completed => println!("  seed {seed:3}: {}", s.end),
                Err(e) => println!("  seed {seed:3}: {e}"),
                _ => {}
            }
        }
        ok &= done as u64 == n;
    }
    if ok { ExitCode::SUCCESS } else { ExitCode::from(1) }
}

/// The factors and rises of the margin maps `study --out` writes.
pub const MAP_FACTORS: [f64; 10] = [0.25, 0.35, 0.5, 0.7, 0.85, 1.0, 1.2, 1.5, 1.75, 2.0];
/// Rises of the margin maps \[m\]: 0.10 to 0.20.
pub const MAP_RISES: [f64; 11] = [0.10, 0.11, 0.12, 0.13, 0.14, 0.15, 0.16, 0.17, 0.18, 0.19, 0.20];

/// Runs `switchblade study` (exit 0, or 2 for bad settings or an unwritable directory).
#[must_use]
pub fn study(a: &DesignStudyArgs) -> ExitCode {
    use crate::design_study::{StudySettings, candidates, csv, margin_map, report, run};
    let fail = |msg: String| {
        eprintln!("switchblade study: {msg}");
        ExitCode::from(2)
    };
    let settings = StudySettings { rise: a.rise, run: a.run, seeds: a.seeds, draws: a.draws, spread: a.spread, edge_friction: a.edge_friction };
    let mut list = candidates();
    if a.singles {
        list.retain(|c| c.len() <= 1);
    }
    let results = match run(&list, &settings, a.threads) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let text = report(&results, &settings);
    print!("{text}");
    if let Some(dir) = &a.out {
        let map = margin_map(&MAP_FACTORS, &MAP_RISES, a.run);
        let mut map_csv = String::from("parameter,factor,rise,margin\n");
        for (n, f, r, m) in map {
            map_csv.push_str(&format!("{n},{f},{r},{m}\n"));
        }
        let write = || -> std::io::Result<()> {
            std::fs::create_dir_all(dir)?;
            std::fs::write(dir.join("design_study.md"), &text)?;
            std::fs::write(dir.join("candidates.csv"), csv(&results))?;
            std::fs::write(dir.join("margin_map.csv"), map_csv)
        };
        if let Err(e) = write() {
            return fail(format!("cannot write into {}: {e}", dir.display()));
        }
        println!("\nwrote {}/{{design_study.md, candidates.csv, margin_map.csv}}", dir.display());
    }
    ExitCode::SUCCESS
}
