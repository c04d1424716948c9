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

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use sb_model::ParamsBuilder;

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

/// Help of `excite`.
pub const EXCITE_HELP: &str = "\
usage: switchblade excite --out RUN.mcap [options]

Simulates an excitation run for in-situ identification and writes its MCAP log: first the robot
on a fixture (tread assemblies clamped horizontal, treads off the ground, chassis swinging on the
pivot) driven open loop by multisines, then the robot balancing on a step edge with multisines
added to the controller's feedforward. The log has /state, /sensors, /estimate, /command and a
/setup channel that marks the two parts.

  --out FILE.mcap          the log (required)
  --ideal-sensors          /estimate is the true state (default: encoder and IMU models)
  --seed N                 sensor noise seed (default 1)
  --supported-duration S   fixture part [s] (default 6; 0 skips it)
  --edge-duration S        edge part [s] (default 10; 0 skips it)
  --amplitude X            scale every multisine amplitude by X (default 1)
  --constant U1,U2         constant commands on the fixture instead of multisines (too little
                           excitation, for checks; the edge part is skipped)
  --params FILE.toml       the simulated robot (default Table I)
  --param NAME=VALUE       any parameter by its paper name
";

/// Help of `ident`.
pub const IDENT_HELP: &str = "\
usage: switchblade ident RUN.mcap [RUN.mcap ...] --out params.toml [options]

Identifies sigma_S, zeta_S, sigma_T, zeta_T, J_SM, J_TM, J_C, J_T, J_S, mu_k and c_T from logged
runs by least squares (faer QR) and bounded least squares (clarabel), given the measured masses and
lengths. Prints the table with asymptotic ±2σ intervals and the regressor's condition number, and
writes a parameter file for --params (the bounded estimates). Exit code 1 when the runs do not
excite every parameter (the message names them).

  --out FILE.toml          the parameter file to write
  --params FILE.toml       measured masses, lengths, rho, g (default Table I)
  --param NAME=VALUE       override one of them
  --source estimate|state  /estimate (what a robot logs; default) or /state (simulator truth)
  --setup edge|supported:ALPHA   setup of logs without a /setup channel (default edge)
  --window K               half-width of the integration window [control steps] (default 4)
  --differentiator logged|sg:M   velocities for the small terms: logged (default) or
                           Savitzky-Golay slopes over 2M+1 samples
  --fix NAME               hold a parameter at its --params value (repeatable)
  --rank-tol X             relative singular value below which a direction is unidentifiable (1e-6)
  --truth FILE.toml        also print the error against these parameters (simulated runs)
";

fn params_arg(b: &mut ParamsBuilder, flag: &str, value: Option<&String>) -> Result<(), String> {
    let v = value.ok_or_else(|| format!("{flag} needs a value"))?;
    match flag {
        "--params" => *b = sb_sim::params_file::read(Path::new(v), *b)?,
        _ => {
            let (k, x) = v
                .split_once('=')
                .ok_or_else(|| format!("--param '{v}': expected NAME=VALUE"))?;
            let x: f64 = x
                .parse()
                .map_err(|_| format!("--param {k}: '{x}' is not a number"))?;
            b.set(k, x)
                .map_err(|_| format!("--param: unknown parameter '{k}'"))?;
        }
    }
    Ok(())
}

fn number(flag: &str, v: Option<&String>) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.parse::<f64>()
        .map_err(|_| format!("{flag}: '{v}' is not a number"))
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

/// `switchblade excite` (args after the command name).
#[must_use]
pub fn excite_main(args: &[String]) -> ExitCode {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{EXCITE_HELP}");
        return ExitCode::SUCCESS;
    }
    let parsed = (|| -> Result<(ExciteSettings, PathBuf), String> {
        let mut s = ExciteSettings::default();
        let mut out = None;
        let mut it = args.iter();
        while let Some(a) = it.next() {
            match a.as_str() {
                "--out" => out = Some(PathBuf::from(it.next().ok_or("--out needs a file")?)),
                "--ideal-sensors" => s.ideal_sensors = true,
                "--seed" => {
                    let v = it.next().ok_or("--seed needs a value")?;
                    s.seed = v
                        .parse()
                        .map_err(|_| format!("--seed: '{v}' is not a non-negative integer"))?;
                }
                "--supported-duration" => s.supported_duration = number(a, it.next())?,
                "--edge-duration" => s.edge_duration = number(a, it.next())?,
                "--amplitude" => {
                    let x = number(a, it.next())?;
                    s.rig_u = s.rig_u.map(|g| scale(g, x));
                    s.edge_u = s.edge_u.map(|g| scale(g, x));
                }
                "--constant" => {
                    let v = it.next().ok_or("--constant needs U1,U2")?;
                    let (a1, a2) = v
                        .split_once(',')
                        .ok_or_else(|| format!("--constant '{v}': expected U1,U2"))?;
                    let u1: f64 = a1
                        .trim()
                        .parse()
                        .map_err(|_| format!("--constant: '{a1}' is not a number"))?;
                    let u2: f64 = a2
                        .trim()
                        .parse()
                        .map_err(|_| format!("--constant: '{a2}' is not a number"))?;
                    s.rig_u = [Signal::Constant(u1), Signal::Constant(u2)];
                    s.edge_duration = 0.0;
                }
                "--params" | "--param" => params_arg(&mut s.params, a, it.next())?,
                other => {
                    return Err(format!(
                        "unknown option '{other}' (see switchblade excite --help)"
                    ));
                }
            }
        }
        for (d, what) in [
            (s.supported_duration, "--supported-duration"),
            (s.edge_duration, "--edge-duration"),
        ] {
            if !(d.is_finite() && d >= 0.0) {
                return Err(format!("{what} must be finite and non-negative, got {d}"));
            }
        }
        if s.supported_duration == 0.0 && s.edge_duration == 0.0 {
            return Err("nothing to record: both durations are 0".into());
        }
        s.params.build::<f64>().map_err(|e| e.to_string())?;
        Ok((s, out.ok_or("--out FILE.mcap is required")?))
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

struct IdentArgs {
    files: Vec<PathBuf>,
    out: Option<PathBuf>,
    base: ParamsBuilder,
    truth: Option<ParamsBuilder>,
    source: Source,
    setup: Setup,
    settings: IdentSettings,
}

fn parse_ident(args: &[String]) -> Result<IdentArgs, String> {
    let mut a = IdentArgs {
        files: Vec::new(),
        out: None,
        base: ParamsBuilder::default(),
        truth: None,
        source: Source::Estimate,
        setup: Setup::Edge,
        settings: IdentSettings::default(),
    };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--out" => a.out = Some(PathBuf::from(it.next().ok_or("--out needs a file")?)),
            "--params" | "--param" => params_arg(&mut a.base, arg, it.next())?,
            "--truth" => {
                let v = it.next().ok_or("--truth needs a file")?;
                a.truth = Some(sb_sim::params_file::read(
                    Path::new(v),
                    ParamsBuilder::default(),
                )?);
            }
            "--source" => {
                a.source = match it.next().map(String::as_str) {
                    Some("estimate") => Source::Estimate,
                    Some("state") => Source::State,
                    other => {
                        return Err(format!(
                            "--source: expected estimate or state, got '{}'",
                            other.unwrap_or("")
                        ));
                    }
                }
            }
            "--setup" => {
                let v = it.next().ok_or("--setup needs edge or supported:ALPHA")?;
                a.setup = match v.split_once(':') {
                    None if v == "edge" => Setup::Edge,
                    Some(("supported", x)) => Setup::Supported {
                        alpha: x.parse().map_err(|_| {
                            format!("--setup supported:ALPHA: '{x}' is not a number")
                        })?,
                    },
                    _ => {
                        return Err(format!(
                            "--setup: expected edge or supported:ALPHA, got '{v}'"
                        ));
                    }
                }
            }
            "--window" => {
                let v = it.next().ok_or("--window needs a value")?;
                a.settings.regressor.window = v
                    .parse()
                    .ok()
                    .filter(|&k: &usize| k >= 1)
                    .ok_or_else(|| format!("--window: '{v}' is not a positive integer"))?;
            }
            "--differentiator" => {
                let v = it.next().ok_or("--differentiator needs logged or sg:M")?;
                a.settings.regressor.differentiator = match v.split_once(':') {
                    None if v == "logged" => Differentiator::Logged,
                    Some(("sg", m)) => Differentiator::SavitzkyGolay {
                        half_width: m.parse().ok().filter(|&m: &usize| m >= 1).ok_or_else(
                            || format!("--differentiator sg:M: '{m}' is not a positive integer"),
                        )?,
                    },
                    _ => {
                        return Err(format!(
                            "--differentiator: expected logged or sg:M, got '{v}'"
                        ));
                    }
                }
            }
            "--fix" => {
                let v = it.next().ok_or("--fix needs a parameter name")?;
                let u = Unknown::parse(v).ok_or_else(|| {
                    format!(
                        "--fix: '{v}' is not an identified parameter ({})",
                        Unknown::ALL.map(Unknown::name).join(", ")
                    )
                })?;
                a.settings.fixed.push(u);
            }
            "--rank-tol" => a.settings.rank_tol = number(arg, it.next())?,
            other if other.starts_with("--") => {
                return Err(format!(
                    "unknown option '{other}' (see switchblade ident --help)"
                ));
            }
            file => a.files.push(PathBuf::from(file)),
        }
    }
    if a.files.is_empty() {
        return Err("no log given: switchblade ident RUN.mcap [...] --out params.toml".into());
    }
    if !(a.settings.rank_tol.is_finite() && a.settings.rank_tol > 0.0 && a.settings.rank_tol < 1.0)
    {
        return Err(format!(
            "--rank-tol must be in (0, 1), got {}",
            a.settings.rank_tol
        ));
    }
    a.base.build::<f64>().map_err(|e| e.to_string())?;
    Ok(a)
}

/// `switchblade ident` (args after the command name).
#[must_use]
pub fn ident_main(args: &[String]) -> ExitCode {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{IDENT_HELP}");
        return ExitCode::SUCCESS;
    }
    let a = match parse_ident(args) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("switchblade ident: {e}");
            return ExitCode::from(2);
        }
    };
    let p = match a.base.build::<f64>() {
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
    let id = match identify(&segments, &a.base, &a.settings) {
        Ok(id) => id,
        Err(e) => {
            eprintln!("switchblade ident: {e}");
            return ExitCode::from(match e {
                IdentError::Unidentifiable { .. } | IdentError::NoData(_) => 1,
                _ => 2,
            });
        }
    };
    print!("{}", id.table(a.truth.as_ref()));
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

/// Dispatches `excite` or `ident` (`args[0]` is the command); `None` for any other command.
#[must_use]
pub fn main(args: &[String]) -> Option<ExitCode> {
    match args.first().map(String::as_str) {
        Some("excite") => Some(excite_main(&args[1..])),
        Some("ident") => Some(ident_main(&args[1..])),
        _ => None,
    }
}
