//! `switchblade plan`: plan the climb of a stair ([`sb_control::planner`]), print the verdict,
//! write the plan file ([`crate::plan_file`]) and optionally fly it in closed loop over seeds.
//!
//! Exit code 0: feasible (and, with `--verify`, completed in every run); 1: infeasible, no path,
//! or a verification run that did not complete; 2: invalid stair, settings or parameters.

use std::process::ExitCode;

use sb_control::planner::{PlanError, PlanSettings, plan};
use sb_model::{ParamsBuilder, Stair};

use crate::cli::PlanArgs;
use crate::scenario::{Kind, Scenario};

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
    s
}

/// The climbs `--verify N` flies: the planned path with the modelled sensors and the Kalman
/// filter, noise seeds 1..=N, encoder errors on for the even seeds.
#[must_use]
pub fn verification_runs(params: ParamsBuilder, path: sb_control::Path<f64>, rise: f64, n: u64) -> Vec<Scenario> {
    (1..=n)
        .map(|seed| {
            let mut s = Scenario::preset(Kind::Climb);
            s.params = params;
            s.plan = Some(path);
            s.rise = Some(rise);
            s.seed = seed;
            s.encoder_errors = seed % 2 == 0;
            s
        })
        .collect()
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
        let text = match crate::plan_file::format(&planned, &builder) {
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
        let runs = verification_runs(builder, planned.path, stair.rise, n);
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
