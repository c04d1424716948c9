//! The scenario commands of the `switchblade` CLI (the binary lives in the root package, which
//! adds the identification commands):
//!
//! ```text
//! switchblade balance|traverse|climb|descend [options]
//! ```
//! `switchblade --help` lists the options. Exit code 0: the run completed; 1: the robot fell or
//! the reference became infeasible; 2: invalid settings.

use crate::sensors::StateEstimator;
use std::io::{IsTerminal as _, Write as _};
use std::path::PathBuf;
use std::process::ExitCode;

use sb_estim::EstimatorKind;
use crate::scenario::{Kind, Recording, Scenario, simulate_recorded};
use crate::trace::Retention;

/// Help text of the scenario commands.
pub const HELP: &str = "\
usage: switchblade <balance|traverse|climb|descend> [options]

Runs a closed-loop simulation of the Switchblade perching robot (Morozovsky & Bewley) and prints
a summary table. Exit code 0 when the run completes, 1 when the robot falls, 2 for bad settings.

output:
  --out FILE.mcap          write the MCAP log (state, sensors, estimate, command, mode, events)
  --plots DIR              write state.svg and command.svg into DIR
  --quiet                  no progress bar
scenario:
  --duration S             simulated time [s]
  --move-time S            time to traverse the path [s] (traverse, climb, descend)
  --alpha-deg DEG          tread angle alpha* [deg]
  --w-start M, --w-end M   path along the tread [m] (traverse; climb uses --w-start and --rise)
  --rise M                 step rise [m] (climb, descend); default: the whole tread
  --pitch RAD              initial chassis pitch from the equilibrium [rad]
  --start-sliding          start in mode NS instead of TC
robot (Table I defaults):
  --params FILE.toml       parameters from a file (as written by `switchblade ident`)
  --param NAME=VALUE       any parameter by its paper name (m_C, L_T, rho, mu_k, sigma_S, ...)
  --plant-param NAME=VALUE the simulated robot differs from the designed one (repeatable;
                           applied on top of --param/--params): robustness runs
  --rho M                  step-edge radius [m] (same as --param rho=M)
  --static-normal-force    tread friction with m g sin(alpha) instead of the paper's m g / sin(alpha)
controller:
  --a-s X --b-s X --a-t X --b-t X   friction compensator (eq 20)
  --no-compensator         a_S = a_T = 0
  --phi-gain-scale X       factor on the phi gain (paper hardware: 0.6)
  --constant-gain-norm     scale R_C along the schedule to keep |K|_F constant
sensors:
  --ideal-sensors          the controller sees the true state
  --estimator NAME         kalman (default: the gain-scheduled Kalman filter with friction states and
                           stiction detection) or paper (the paper's chain, SS IV-C); the velocity
                           estimator names below also select the paper's chain with that estimator
  --velocity-estimator NAME  the paper chain's encoder velocity: like-edge (default), any-edge,
                           counts-per-step, mt, pll
  --encoder-errors         10% duty-cycle and 10 deg phase error on the encoders
  --seed N                 IMU noise seed
integrator:
  --rtol X --atol X        Dormand-Prince tolerances

estimator study (issue 12):
  switchblade estimator-table [--seeds 20] [--draws 100] [--spread 0.1]
                           completion, RMS tracking and peak u1 of ideal sensors, the paper's chain
                           and the Kalman filter over seeds x encoder errors, and over drawn plants
";

/// Parses the scenario command line (scenario name first).
///
/// # Errors
/// A message for an unknown scenario or option, or a bad value.
pub fn parse_args(args: &[String]) -> Result<(Scenario, Option<PathBuf>, Option<PathBuf>, bool), String> {
    let mut it = args.iter();
    let kind = match it.next().map(String::as_str) {
        None => return Err("missing scenario: balance, traverse, climb or descend".into()),
        Some(k) => Kind::parse(k)?,
    };
    let mut s = Scenario::preset(kind);
    let (mut out, mut plots, mut quiet) = (None, None, false);
    let mut plant_overrides: Vec<(String, f64)> = Vec::new();
    let velocity = |name: Option<&str>| -> Option<EstimatorKind> {
        match name {
            Some("like-edge") => Some(EstimatorKind::LikeEdge),
            Some("any-edge") => Some(EstimatorKind::AnyEdge),
            Some("counts-per-step") => Some(EstimatorKind::CountsPerStep),
            Some("mt") => Some(EstimatorKind::MtMethod),
            Some("pll") => Some(EstimatorKind::Pll),
            _ => None,
        }
    };
    let key_value = |flag: &str, kv: Option<&String>| -> Result<(String, f64), String> {
        let kv = kv.ok_or_else(|| format!("{flag} needs NAME=VALUE"))?;
        let (k, v) = kv.split_once('=').ok_or_else(|| format!("{flag} '{kv}': expected NAME=VALUE"))?;
        let v: f64 = v.parse().map_err(|_| format!("{flag} {k}: '{v}' is not a number"))?;
        if !sb_model::ParamsBuilder::NAMES.contains(&k) {
            return Err(format!("{flag}: unknown parameter '{k}' (known: {})", sb_model::ParamsBuilder::NAMES.join(", ")));
        }
        Ok((k.to_string(), v))
    };
    let num = |flag: &str, v: Option<&String>| -> Result<f64, String> {
        let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
        v.parse::<f64>().map_err(|_| format!("{flag}: '{v}' is not a number"))
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(PathBuf::from(it.next().ok_or("--out needs a file")?)),
            "--plots" => plots = Some(PathBuf::from(it.next().ok_or("--plots needs a directory")?)),
            "--quiet" => quiet = true,
            "--duration" => s.duration = num(a, it.next())?,
            "--move-time" => s.move_time = num(a, it.next())?,
            "--alpha-deg" => s.alpha = num(a, it.next())?.to_radians(),
            "--w-start" => s.w_start = num(a, it.next())?,
            "--w-end" => s.w_end = num(a, it.next())?,
            "--rise" => s.rise = Some(num(a, it.next())?),
            "--pitch" => s.pitch0 = num(a, it.next())?,
            "--start-sliding" => s.start_stuck = false,
            "--rho" => s.params.rho = num(a, it.next())?,
            "--params" => {
                let path = it.next().ok_or("--params needs a file")?;
                s.params = crate::params_file::read(std::path::Path::new(path), s.params)?;
            }
            "--static-normal-force" => s.params.normal_force = sb_model::NormalForce::Static,
            "--param" => {
                let (k, v) = key_value(a, it.next())?;
                s.params.set(&k, v).map_err(|e| format!("--param {k}: {e}"))?;
            }
            "--plant-param" => plant_overrides.push(key_value(a, it.next())?),
            "--a-s" => s.compensator.0 = num(a, it.next())?,
            "--b-s" => s.compensator.1 = num(a, it.next())?,
            "--a-t" => s.compensator.2 = num(a, it.next())?,
            "--b-t" => s.compensator.3 = num(a, it.next())?,
            "--no-compensator" => {
                s.compensator.0 = 0.0;
                s.compensator.2 = 0.0;
            }
            "--phi-gain-scale" => s.phi_gain_scale = num(a, it.next())?,
            "--constant-gain-norm" => s.constant_gain_norm = true,
            "--ideal-sensors" => s.ideal_sensors = true,
            "--estimator" => {
                let name = it.next().map(String::as_str);
                if let Some(v) = velocity(name) {
                    s.state_estimator = StateEstimator::Paper;
                    s.estimator = v;
                } else {
                    s.state_estimator = StateEstimator::parse(name.unwrap_or(""))
                        .map_err(|_| format!("--estimator: unknown '{}' (kalman, paper, or a velocity estimator)", name.unwrap_or("")))?;
                }
            }
            "--velocity-estimator" => {
                let name = it.next().map(String::as_str);
                s.estimator = velocity(name).ok_or_else(|| format!("--velocity-estimator: unknown '{}'", name.unwrap_or("")))?;
            }
            "--encoder-errors" => s.encoder_errors = true,
            "--seed" => {
                let v = it.next().ok_or("--seed needs a value")?;
                s.seed = v.parse().map_err(|_| format!("--seed: '{v}' is not a non-negative integer"))?;
            }
            "--rtol" => s.rtol = num(a, it.next())?,
            "--atol" => s.atol = num(a, it.next())?,
            other => return Err(format!("unknown option '{other}' (see --help)")),
        }
    }
    if !plant_overrides.is_empty() {
        let mut plant = s.params;
        for (k, v) in &plant_overrides {
            plant.set(k, *v).map_err(|e| format!("--plant-param {k}: {e}"))?;
        }
        s.plant_params = Some(plant);
    }
    if kind != Kind::Balance && s.duration < s.move_time {
        s.duration = s.move_time;
    }
    Ok((s, out, plots, quiet))
}

/// `switchblade estimator-table [--seeds N] [--draws N] [--spread X]`: the estimator study of
/// [`crate::study`] as a markdown table on stdout.
fn estimator_table(args: &[String]) -> ExitCode {
    let (mut seeds, mut draws, mut spread) = (20u64, 100u64, 0.1f64);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v = it.next();
        let parsed = match (a.as_str(), v) {
            ("--seeds", Some(v)) => v.parse().map(|n| seeds = n).map_err(|_| format!("--seeds: '{v}' is not a count")),
            ("--draws", Some(v)) => v.parse().map(|n| draws = n).map_err(|_| format!("--draws: '{v}' is not a count")),
            ("--spread", Some(v)) => match v.parse::<f64>() {
                Ok(x) if x.is_finite() && (0.0..1.0).contains(&x) => {
                    spread = x;
                    Ok(())
                }
                _ => Err(format!("--spread: '{v}' must be a fraction in [0, 1)")),
            },
            (flag, None) if flag.starts_with("--") => Err(format!("{flag} needs a value")),
            (other, _) => Err(format!("estimator-table: unknown option '{other}'")),
        };
        if let Err(e) = parsed {
            eprintln!("switchblade: {e}");
            return ExitCode::from(2);
        }
    }
    print!("{}", crate::study::estimator_table(seeds, draws, spread));
    ExitCode::SUCCESS
}

/// Runs a scenario command (`args` without the program name) and returns the exit code.
#[must_use]
pub fn main(args: &[String]) -> ExitCode {
    if args.first().map(String::as_str) == Some("estimator-table") {
        return estimator_table(&args[1..]);
    }
    if args.is_empty() || args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{HELP}");
        return if args.is_empty() { ExitCode::from(2) } else { ExitCode::SUCCESS };
    }
    let (scenario, out, plots, quiet) = match parse_args(args) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("switchblade: {e}");
            return ExitCode::from(2);
        }
    };
    let quiet = quiet || !std::io::stderr().is_terminal();
    let mut last = -1i64;
    let mut progress = |f: f64| {
        if quiet {
            return;
        }
        let pct = (f * 100.0).floor() as i64;
        if pct / 2 != last / 2 {
            last = pct;
            let bar = "#".repeat((pct / 4) as usize);
            eprint!("\r[{bar:<25}] {pct:3}%");
            let _ = std::io::stderr().flush();
        }
    };
    // The log is written while the run goes (a killed run keeps every finished chunk); the
    // trace is kept in memory only for the plots, so a long run with --out alone stays small.
    let recording = Recording {
        log: out.as_deref(),
        retention: if plots.is_some() { Retention::All } else { Retention::Latest },
    };
    let outcome = match simulate_recorded(&scenario, &mut progress, recording) {
        Ok(o) => o,
        Err(e) => {
            if !quiet {
                eprintln!();
            }
            eprintln!("switchblade: {e}");
            return ExitCode::from(2);
        }
    };
    if !quiet {
        eprintln!();
    }
    print!("{}", outcome.summary());
    if let (Some(path), Some(n)) = (&out, outcome.logged) {
        println!("log                 {} ({n} messages)", path.display());
    }
    if let Some(dir) = plots {
        match crate::plot::write_plots(&dir, scenario.kind.name(), &outcome.run.trace) {
            Ok(paths) => {
                for p in paths {
                    println!("plot                {}", p.display());
                }
            }
            Err(e) => {
                eprintln!("switchblade: cannot write plots to {}: {e}", dir.display());
                return ExitCode::from(2);
            }
        }
    }
    if outcome.run.end.completed() { ExitCode::SUCCESS } else { ExitCode::from(1) }
}
