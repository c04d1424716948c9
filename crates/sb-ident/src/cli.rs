//! The identification commands of the `switchblade` CLI:
//!
//! ```text
//! switchblade excite [--ideal-sensors] --out RUN.mcap [options]
//! switchblade ident RUN.mcap [RUN.mcap ...] --out params.toml [options]
//! ```
//! `excite` records an excitation run (fixture, then edge; see [`crate::excitation`]). `ident`
//! reads one or more logs, prints the identified table with ±2σ and writes a parameter file that
//! every command reads with `--params`. Exit codes: 0 success; 1 too little excitation (the
//! message names the parameters) or a run that failed; 2 invalid arguments or unreadable files.
//!
//! The arguments are clap's ([`ExciteArgs`], [`IdentArgs`]); the binary puts them under its
//! `excite` and `ident` subcommands. `--params FILE` applies before each `--param`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use sb_model::ParamsBuilder;
use sb_sim::cli::{key_value, number};

use crate::excitation::{ExciteSettings, Signal, excite};
use crate::recording::{Setup, Source, read};
use crate::regressor::Differentiator;
use crate::unknowns::Unknown;
use crate::{IdentError, IdentSettings, identify};

/// One-paragraph summary for `switchblade --help`.
pub const SUMMARY: &str = "\
identification (paper §IV-A):
  switchblade excite [--ideal-sensors] --out RUN.mcap     record an excitation run (fixture + edge)
  switchblade ident RUN.mcap [...] --out params.toml      identify sigma, zeta, J, mu_k, c_T
  (switchblade excite --help, switchblade ident --help for their options)
";

/// U1,U2.
fn pair(v: &str) -> Result<(f64, f64), String> {
    let (a, b) = v.split_once(',').ok_or_else(|| format!("'{v}': expected U1,U2"))?;
    Ok((number(a.trim())?, number(b.trim())?))
}

fn source(v: &str) -> Result<Source, String> {
    match v {
        "estimate" => Ok(Source::Estimate),
        "state" => Ok(Source::State),
        _ => Err(format!("expected estimate or state, got '{v}'")),
    }
}

fn setup(v: &str) -> Result<Setup, String> {
    match v.split_once(':') {
        None if v == "edge" => Ok(Setup::Edge),
        Some(("supported", x)) => Ok(Setup::Supported { alpha: number(x).map_err(|_| format!("supported:ALPHA: '{x}' is not a number"))? }),
        _ => Err(format!("expected edge or supported:ALPHA, got '{v}'")),
    }
}

fn positive(v: &str) -> Result<usize, String> {
    v.parse().ok().filter(|&k: &usize| k >= 1).ok_or_else(|| format!("'{v}' is not a positive integer"))
}

fn differentiator(v: &str) -> Result<Differentiator, String> {
    match v.split_once(':') {
        None if v == "logged" => Ok(Differentiator::Logged),
        Some(("sg", m)) => Ok(Differentiator::SavitzkyGolay { half_width: positive(m).map_err(|e| format!("sg:M: {e}"))? }),
        _ => Err(format!("expected logged or sg:M, got '{v}'")),
    }
}

fn unknown(v: &str) -> Result<Unknown, String> {
    Unknown::parse(v).ok_or_else(|| format!("'{v}' is not an identified parameter ({})", Unknown::ALL.map(Unknown::name).join(", ")))
}

/// The robot: `--params FILE` then each `--param`.
fn robot(params: Option<&PathBuf>, param: &[(String, f64)], base: ParamsBuilder) -> Result<ParamsBuilder, String> {
    let mut b = base;
    if let Some(path) = params {
        b = sb_sim::params_file::read(path, b)?;
    }
    for (k, v) in param {
        b.set(k, *v).map_err(|e| format!("--param {k}: {e}"))?;
    }
    Ok(b)
}

/// `switchblade excite`: simulates an excitation run for in-situ identification and writes its
/// MCAP log: first the robot on a fixture (tread assemblies clamped horizontal, treads off the
/// ground, chassis swinging on the pivot) driven open loop by multisines, then the robot balancing
/// on a step edge with multisines added to the controller's feedforward. The log has /state,
/// /sensors, /estimate, /command and a /setup channel that marks the two parts.
#[derive(Args, Clone, Debug)]
#[command(allow_negative_numbers = true)]
pub struct ExciteArgs {
    /// The log (required)
    #[arg(long, value_name = "FILE.mcap", required = true)]
    pub out: Option<PathBuf>,
    /// /estimate is the true state (default: encoder and IMU models)
    #[arg(long)]
    pub ideal_sensors: bool,
    /// Sensor noise seed
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Fixture part, s (default 6; 0 skips it)
    #[arg(long, value_name = "S", value_parser = number)]
    pub supported_duration: Option<f64>,
    /// Edge part, s (default 10; 0 skips it)
    #[arg(long, value_name = "S", value_parser = number)]
    pub edge_duration: Option<f64>,
    /// Scale every multisine amplitude by X
    #[arg(long, value_name = "X", value_parser = number)]
    pub amplitude: Option<f64>,
    /// Constant commands on the fixture instead of multisines (too little excitation, for
    /// checks; the edge part is skipped)
    #[arg(long, value_name = "U1,U2", value_parser = pair)]
    pub constant: Option<(f64, f64)>,
    /// The simulated robot (default Table I)
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Any parameter by its paper name (repeatable)
    #[arg(long = "param", value_name = "NAME=VALUE", value_parser = key_value)]
    pub param: Vec<(String, f64)>,
}

/// `switchblade ident`: identifies sigma_S, zeta_S, sigma_T, zeta_T, J_SM, J_TM, J_C, J_T, J_S,
/// mu_k and c_T from logged runs by least squares (faer QR) and bounded least squares
/// (clarabel), given the measured masses and lengths. Prints the table with asymptotic ±2σ
/// intervals and the regressor's condition number, and writes a parameter file for --params
/// (the bounded estimates). Exit code 1 when the runs do not excite every parameter (the message
/// names them).
#[derive(Args, Clone, Debug)]
pub struct IdentArgs {
    /// The logs
    #[arg(value_name = "RUN.mcap")]
    pub files: Vec<PathBuf>,
    /// The parameter file to write
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
    /// Measured masses, lengths, rho, g (default Table I)
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Override one of them (repeatable)
    #[arg(long = "param", value_name = "NAME=VALUE", value_parser = key_value)]
    pub param: Vec<(String, f64)>,
    /// /estimate (what a robot logs; default) or /state (simulator truth)
    #[arg(long, value_name = "estimate|state", value_parser = source, default_value = "estimate")]
    pub source: Source,
    /// Setup of logs without a /setup channel
    #[arg(long, value_name = "edge|supported:ALPHA", value_parser = setup, default_value = "edge")]
    pub setup: Setup,
    /// Half-width of the integration window, control steps (default 4)
    #[arg(long, value_name = "K", value_parser = positive)]
    pub window: Option<usize>,
    /// Velocities for the small terms: logged (default) or Savitzky-Golay slopes over 2M+1
    /// samples (sg:M)
    #[arg(long, value_name = "logged|sg:M", value_parser = differentiator)]
    pub differentiator: Option<Differentiator>,
    /// Hold a parameter at its --params value (repeatable)
    #[arg(long, value_name = "NAME", value_parser = unknown)]
    pub fix: Vec<Unknown>,
    /// Relative singular value below which a direction is unidentifiable
    #[arg(long, value_name = "X", value_parser = number, default_value_t = 1e-6)]
    pub rank_tol: f64,
    /// Also print the error against these parameters (simulated runs)
    #[arg(long, value_name = "FILE.toml")]
    pub truth: Option<PathBuf>,
}

fn scale(sig: Signal, x: f64) -> Signal {
    match sig {
        Signal::Multisine {
            amplitude,
            f_lo,
            f_hi,
            count,
        } => Signal::Multisine {
            amplitude: amplitude * x,
            f_lo,
            f_hi,
            count,
        },
        other => other,
    }
}

/// `switchblade excite`.
#[must_use]
pub fn excite_main(args: &ExciteArgs) -> ExitCode {
    let parsed = (|| -> Result<(ExciteSettings, PathBuf), String> {
        let mut s = ExciteSettings::default();
        s.ideal_sensors = args.ideal_sensors;
        s.seed = args.seed;
        if let Some(d) = args.supported_duration {
            s.supported_duration = d;
        }
        if let Some(d) = args.edge_duration {
            s.edge_duration = d;
        }
        if let Some(x) = args.amplitude {
            s.rig_u = s.rig_u.map(|g| scale(g, x));
            s.edge_u = s.edge_u.map(|g| scale(g, x));
        }
        if let Some((u1, u2)) = args.constant {
            s.rig_u = [Signal::Constant(u1), Signal::Constant(u2)];
            s.edge_duration = 0.0;
        }
        s.params = robot(args.params.as_ref(), &args.param, s.params)?;
        for (d, what) in [(s.supported_duration, "--supported-duration"), (s.edge_duration, "--edge-duration")] {
            if !(d.is_finite() && d >= 0.0) {
                return Err(format!("{what} must be finite and non-negative, got {d}"));
            }
        }
        if s.supported_duration == 0.0 && s.edge_duration == 0.0 {
            return Err("nothing to record: both durations are 0".into());
        }
        s.params.build::<f64>().map_err(|e| e.to_string())?;
        Ok((s, args.out.clone().ok_or("--out FILE.mcap is required")?))
    })();
    let (settings, out) = match parsed {
        Ok(v) => v,
        Err(e) => {
            eprintln!("switchblade excite: {e}");
            return ExitCode::from(2);
        }
    };
    let ex = match excite(&settings) {
        Ok(ex) => ex,
        Err(e) => {
            eprintln!("switchblade excite: {e}");
            return ExitCode::from(1);
        }
    };
    for (name, run) in [("supported", &ex.supported), ("edge", &ex.edge)] {
        if let Some(r) = run {
            let tr = &r.trace;
            let peak = tr.peak_u();
            println!(
                "{name:<10} {:.2} s, {} samples, peak |u1| {:.3}, |u2| {:.3}, {} mode switches",
                tr.t.last().copied().unwrap_or(0.0),
                tr.t.len(),
                peak[0],
                peak[1],
                tr.switches()
            );
        }
    }
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        let _ = std::fs::create_dir_all(parent);
    }
    match ex.write(&out) {
        Ok(n) => {
            println!("log        {} ({n} messages)", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("switchblade excite: cannot write {}: {e}", out.display());
            ExitCode::from(2)
        }
    }
}

/// What `ident` runs with, from its arguments.
struct IdentRun {
    base: ParamsBuilder,
    truth: Option<ParamsBuilder>,
    settings: IdentSettings,
}

fn ident_run(a: &IdentArgs) -> Result<IdentRun, String> {
    if a.files.is_empty() {
        return Err("no log given: switchblade ident RUN.mcap [...] --out params.toml".into());
    }
    if !(a.rank_tol > 0.0 && a.rank_tol < 1.0) {
        return Err(format!("--rank-tol must be in (0, 1), got {}", a.rank_tol));
    }
    let base = robot(a.params.as_ref(), &a.param, ParamsBuilder::default())?;
    base.build::<f64>().map_err(|e| e.to_string())?;
    let truth = a.truth.as_ref().map(|t| sb_sim::params_file::read(t, ParamsBuilder::default())).transpose()?;
    let mut settings = IdentSettings::default();
    if let Some(k) = a.window {
        settings.regressor.window = k;
    }
    if let Some(d) = a.differentiator {
        settings.regressor.differentiator = d;
    }
    settings.fixed.extend(a.fix.iter().copied());
    settings.rank_tol = a.rank_tol;
    Ok(IdentRun { base, truth, settings })
}

/// `switchblade ident`.
#[must_use]
pub fn ident_main(args: &IdentArgs) -> ExitCode {
    let run = match ident_run(args) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("switchblade ident: {e}");
            return ExitCode::from(2);
        }
    };
    let a = args;
    let p = match run.base.build::<f64>() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("switchblade ident: {e}");
            return ExitCode::from(2);
        }
    };
    let mut segments = Vec::new();
    for f in &a.files {
        match read(f, a.source, &p, a.setup) {
            Ok(s) => segments.extend(s),
            Err(e) => {
                eprintln!("switchblade ident: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let id = match identify(&segments, &run.base, &run.settings) {
        Ok(id) => id,
        Err(e) => {
            eprintln!("switchblade ident: {e}");
            return ExitCode::from(match e {
                IdentError::Unidentifiable { .. } | IdentError::NoData(_) => 1,
                _ => 2,
            });
        }
    };
    print!("{}", id.table(run.truth.as_ref()));
    if let Some(out) = &a.out {
        let names: Vec<String> = a.files.iter().map(|f| f.display().to_string()).collect();
        let header = format!(
            "identified by switchblade ident from {}\nbounded least squares; condition number {:.3e}; masses and lengths as given",
            names.join(", "),
            id.fit.condition_number
        );
        if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
            let _ = std::fs::create_dir_all(parent);
        }
        if let Err(e) = std::fs::write(out, id.file(&header)) {
            eprintln!("switchblade ident: cannot write {}: {e}", out.display());
            return ExitCode::from(2);
        }
        println!("parameters written to {}", out.display());
    }
    ExitCode::SUCCESS
}
