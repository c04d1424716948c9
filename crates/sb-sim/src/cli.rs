//! The scenario commands of the `switchblade` CLI, parsed by clap (the binary lives in the root
//! package, which adds the identification commands):
//!
//! ```text
//! switchblade balance|traverse|climb|descend [options] [--plan FILE.toml]
//! switchblade plan [--rise M] [--run M] [robot options] [--out FILE.toml] [--verify N]
//! switchblade study [--rise M] [--seeds N] [--draws N] [--singles] [--out DIR]
//! switchblade estimator-table [--seeds N] [--draws N] [--spread X]
//! ```
//! `switchblade <command> --help` lists the options. Exit code 0: the run completed; 1: the
//! robot fell or the reference became infeasible; 2: invalid settings or usage (clap's own
//! errors included).
//!
//! Options apply in a fixed order, whatever their order on the command line: the preset, then
//! the robot of `--plan FILE`, then `--params FILE`, then each `--param` in turn, then `--rho` and `--static-normal-force`, then
//! the scenario, compensator (`--no-compensator` last: a_S = a_T = 0), sensor and integrator
//! options, then `--plant-param` on top of the designed robot.

use std::io::{IsTerminal as _, Write as _};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use sb_estim::EstimatorKind;

use crate::scenario::{Kind, Recording, Scenario, simulate_recorded};
use crate::sensors::StateEstimator;
use crate::trace::Retention;

/// A finite number (a clap value parser; sb-ident's commands use it too).
///
/// # Errors
/// `'v' is not a number`.
pub fn number(v: &str) -> Result<f64, String> {
    match v.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!("'{v}' is not a number")),
    }
}

/// NAME=VALUE with a paper parameter name (a clap value parser; sb-ident's commands use it too).
///
/// # Errors
/// A message for a missing `=`, a value that is not a number, or an unknown name.
pub fn key_value(kv: &str) -> Result<(String, f64), String> {
    let (k, v) = kv.split_once('=').ok_or_else(|| format!("'{kv}': expected NAME=VALUE"))?;
    let v = number(v)?;
    if !sb_model::ParamsBuilder::NAMES.contains(&k) {
        return Err(format!("unknown parameter '{k}' (known: {})", sb_model::ParamsBuilder::NAMES.join(", ")));
    }
    Ok((k.to_string(), v))
}

fn velocity(name: &str) -> Option<EstimatorKind> {
    match name {
        "like-edge" => Some(EstimatorKind::LikeEdge),
        "any-edge" => Some(EstimatorKind::AnyEdge),
        "counts-per-step" => Some(EstimatorKind::CountsPerStep),
        "mt" => Some(EstimatorKind::MtMethod),
        "pll" => Some(EstimatorKind::Pll),
        _ => None,
    }
}

/// `--estimator`: the state estimator, or a velocity estimator's name (the paper's chain with it).
fn estimator(name: &str) -> Result<(StateEstimator, Option<EstimatorKind>), String> {
    if let Some(v) = velocity(name) {
        return Ok((StateEstimator::Paper, Some(v)));
    }
    StateEstimator::parse(name)
        .map(|s| (s, None))
        .map_err(|_| format!("unknown estimator '{name}' (kalman, paper, or a velocity estimator: like-edge, any-edge, counts-per-step, mt, pll)"))
}

fn velocity_estimator(name: &str) -> Result<EstimatorKind, String> {
    velocity(name).ok_or_else(|| format!("unknown velocity estimator '{name}' (like-edge, any-edge, counts-per-step, mt, pll)"))
}

fn fraction(v: &str) -> Result<f64, String> {
    match v.parse::<f64>() {
        Ok(x) if x.is_finite() && (0.0..1.0).contains(&x) => Ok(x),
        _ => Err(format!("'{v}' must be a fraction in [0, 1)")),
    }
}

/// The options of a scenario command.
#[derive(Args, Clone, Debug, Default)]
#[command(allow_negative_numbers = true)]
pub struct ScenarioArgs {
    /// Write the MCAP log (state, sensors, estimate, command, mode, events, the Foxglove scene),
    /// during the run
    #[arg(long, value_name = "FILE.mcap", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Write state.svg and command.svg into DIR (keeps the whole trace in memory)
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub plots: Option<PathBuf>,
    /// No progress bar
    #[arg(long, help_heading = "Output")]
    pub quiet: bool,

    /// Simulated time (s)
    #[arg(long, value_name = "S", value_parser = number, help_heading = "Scenario")]
    pub duration: Option<f64>,
    /// Time to traverse the path (s) (traverse, climb, descend)
    #[arg(long, value_name = "S", value_parser = number, help_heading = "Scenario")]
    pub move_time: Option<f64>,
    /// Tread angle alpha* (deg)
    #[arg(long, value_name = "DEG", value_parser = number, help_heading = "Scenario")]
    pub alpha_deg: Option<f64>,
    /// Start of the path along the tread (m) (traverse; climb uses it with --rise)
    #[arg(long, value_name = "M", value_parser = number, help_heading = "Scenario")]
    pub w_start: Option<f64>,
    /// End of the path along the tread (m) (traverse)
    #[arg(long, value_name = "M", value_parser = number, help_heading = "Scenario")]
    pub w_end: Option<f64>,
    /// Step rise (m) (climb, descend); default: the whole tread
    #[arg(long, value_name = "M", value_parser = number, help_heading = "Scenario")]
    pub rise: Option<f64>,
    /// Initial chassis pitch from the equilibrium (rad)
    #[arg(long, value_name = "RAD", value_parser = number, help_heading = "Scenario")]
    pub pitch: Option<f64>,
    /// Start in mode NS instead of TC
    #[arg(long, help_heading = "Scenario")]
    pub start_sliding: bool,
    /// Design for the model's chassis moment, without the perch calibration (which measures
    /// m_C L_C at rest on the edge before the run)
    #[arg(long, help_heading = "Scenario")]
    pub no_calibrate: bool,

    /// Fly a planned path (written by `switchblade plan --out`; climb, descend): its robot
    /// (its params table) applies before --params and --param
    #[arg(long, value_name = "FILE.toml", help_heading = "Scenario")]
    pub plan: Option<PathBuf>,

    /// The robot's parameters.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The simulated robot differs from the designed one (repeatable; on top of --param/--params)
    #[arg(long = "plant-param", value_name = "NAME=VALUE", value_parser = key_value, help_heading = "Robot (Table I defaults)")]
    pub plant_param: Vec<(String, f64)>,

    /// Friction compensator a_S (eq 20)
    #[arg(long = "a-s", value_name = "X", value_parser = number, help_heading = "Controller")]
    pub a_s: Option<f64>,
    /// Friction compensator b_S (eq 20)
    #[arg(long = "b-s", value_name = "X", value_parser = number, help_heading = "Controller")]
    pub b_s: Option<f64>,
    /// Friction compensator a_T (eq 20)
    #[arg(long = "a-t", value_name = "X", value_parser = number, help_heading = "Controller")]
    pub a_t: Option<f64>,
    /// Friction compensator b_T (eq 20)
    #[arg(long = "b-t", value_name = "X", value_parser = number, help_heading = "Controller")]
    pub b_t: Option<f64>,
    /// a_S = a_T = 0
    #[arg(long, help_heading = "Controller")]
    pub no_compensator: bool,
    /// Factor on the phi gain (the paper's hardware: 0.6)
    #[arg(long, value_name = "X", value_parser = number, help_heading = "Controller")]
    pub phi_gain_scale: Option<f64>,
    /// Scale R_C along the schedule to keep |K|_F constant
    #[arg(long, help_heading = "Controller")]
    pub constant_gain_norm: bool,

    /// The controller sees the true state
    #[arg(long, help_heading = "Sensors")]
    pub ideal_sensors: bool,
    /// Fly the floating-base plant held on the edge (issue 16) instead of the edge model
    #[arg(long, help_heading = "Plant")]
    pub floating_base: bool,
    /// Coulomb coefficient of the treads on the edge, for --floating-base (default 0.8)
    #[arg(long, value_name = "MU", value_parser = number, help_heading = "Plant")]
    pub mu_edge: Option<f64>,
    /// kalman (default: the gain-scheduled Kalman filter with friction states and stiction
    /// detection) or paper (the paper's chain, SS IV-C); a velocity estimator's name selects the
    /// paper's chain with it
    #[arg(long, value_name = "NAME", value_parser = estimator, help_heading = "Sensors")]
    pub estimator: Option<(StateEstimator, Option<EstimatorKind>)>,
    /// The paper chain's encoder velocity: like-edge (default), any-edge, counts-per-step, mt, pll
    #[arg(long, value_name = "NAME", value_parser = velocity_estimator, help_heading = "Sensors")]
    pub velocity_estimator: Option<EstimatorKind>,
    /// 10% duty-cycle and 10 deg phase error on the encoders
    #[arg(long, help_heading = "Sensors")]
    pub encoder_errors: bool,
    /// Encoder edge timing: exact (default: where the integrated trajectory crosses each
    /// boundary) or sampled (the true angles every 0.5 ms, linear between; the floating base
    /// always samples)
    #[arg(long, value_name = "HOW", value_parser = crate::edge_timing::EdgeTiming::parse, help_heading = "Sensors")]
    pub edge_timing: Option<crate::edge_timing::EdgeTiming>,
    /// IMU noise seed
    #[arg(long, value_name = "N", help_heading = "Sensors")]
    pub seed: Option<u64>,

    /// Dormand-Prince relative tolerance (default 1e-8)
    #[arg(long, value_name = "X", value_parser = number, help_heading = "Integrator")]
    pub rtol: Option<f64>,
    /// Dormand-Prince absolute tolerance (default 1e-11)
    #[arg(long, value_name = "X", value_parser = number, help_heading = "Integrator")]
    pub atol: Option<f64>,
}

/// The robot's parameters on the command line (scenario commands and `plan`).
#[derive(Args, Clone, Debug, Default)]
pub struct RobotArgs {
    /// Parameters from a file (as written by `switchblade ident`)
    #[arg(long, value_name = "FILE.toml", help_heading = "Robot (Table I defaults)")]
    pub params: Option<PathBuf>,
    /// Any parameter by its paper name (m_C, L_T, rho, mu_k, sigma_S, ...); repeatable
    #[arg(long = "param", value_name = "NAME=VALUE", value_parser = key_value, help_heading = "Robot (Table I defaults)")]
    pub param: Vec<(String, f64)>,
    /// Step-edge radius (m) (same as --param rho=M)
    #[arg(long, value_name = "M", value_parser = number, help_heading = "Robot (Table I defaults)")]
    pub rho: Option<f64>,
    /// Tread friction with m g sin(alpha) instead of the paper's m g / sin(alpha)
    #[arg(long, help_heading = "Robot (Table I defaults)")]
    pub static_normal_force: bool,
}

impl RobotArgs {
    /// `base` with `--params FILE`, each `--param`, `--rho`, `--static-normal-force` in turn.
    ///
    /// # Errors
    /// A message for a bad parameter file or parameter.
    pub fn apply(&self, base: sb_model::ParamsBuilder) -> Result<sb_model::ParamsBuilder, String> {
        let mut b = base;
        if let Some(path) = &self.params {
            b = crate::params_file::read(path, b)?;
        }
        for (k, v) in &self.param {
            b.set(k, *v).map_err(|e| format!("--param {k}: {e}"))?;
        }
        if let Some(rho) = self.rho {
            b.rho = rho;
        }
        if self.static_normal_force {
            b.normal_force = sb_model::NormalForce::Static;
        }
        Ok(b)
    }
}

impl ScenarioArgs {
    /// The scenario these options give for `kind` (see the module docs for the order).
    ///
    /// # Errors
    /// A message for a bad parameter file or parameter.
    pub fn scenario(&self, kind: Kind) -> Result<Scenario, String> {
        let mut s = Scenario::preset(kind);
        let mut knots = None;
        if let Some(path) = &self.plan {
            if !matches!(kind, Kind::Climb | Kind::Descend) {
                return Err(format!("--plan flies a climb or a descent, not a {}", kind.name()));
            }
            let file = crate::plan_file::read(path, s.params)?;
            s.params = file.params;
            s.rise = Some(file.stair.0);
            s.replan = file.settings.map(|settings| (sb_model::Stair { rise: file.stair.0, run: file.stair.1 }, settings));
            knots = Some((path.clone(), file.knots));
        }
        s.params = self.robot.apply(s.params)?;
        if let Some((file, knots)) = knots {
            let p = s.build_params()?;
            let path = sb_control::Path::new(&p, &knots, 4)
                .map_err(|e| format!("{}: the plan is no path for this robot: {e}", file.display()))?;
            s.plan = Some(path);
        }
        let set = |target: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *target = v;
            }
        };
        set(&mut s.duration, self.duration);
        set(&mut s.move_time, self.move_time);
        if let Some(deg) = self.alpha_deg {
            s.alpha = deg.to_radians();
        }
        set(&mut s.w_start, self.w_start);
        set(&mut s.w_end, self.w_end);
        if self.rise.is_some() {
            if self.plan.is_some() {
                return Err("--rise and --plan: the plan's stair sets the rise".into());
            }
            s.rise = self.rise;
        }
        set(&mut s.pitch0, self.pitch);
        if self.start_sliding {
            s.start_stuck = false;
        }
        if self.no_calibrate {
            s.calibrate_chassis = false;
        }
        set(&mut s.compensator.0, self.a_s);
        set(&mut s.compensator.1, self.b_s);
        set(&mut s.compensator.2, self.a_t);
        set(&mut s.compensator.3, self.b_t);
        if self.no_compensator {
            s.compensator.0 = 0.0;
            s.compensator.2 = 0.0;
        }
        set(&mut s.phi_gain_scale, self.phi_gain_scale);
        s.constant_gain_norm |= self.constant_gain_norm;
        s.ideal_sensors |= self.ideal_sensors;
        s.floating_base |= self.floating_base;
        set(&mut s.mu_edge, self.mu_edge);
        if let Some((state, velocity)) = self.estimator {
            s.state_estimator = state;
            if let Some(v) = velocity {
                s.estimator = v;
            }
        }
        if let Some(v) = self.velocity_estimator {
            s.estimator = v;
        }
        s.encoder_errors |= self.encoder_errors;
        if let Some(e) = self.edge_timing {
            s.edge_timing = Some(e);
        }
        if let Some(seed) = self.seed {
            s.seed = seed;
        }
        set(&mut s.rtol, self.rtol);
        set(&mut s.atol, self.atol);
        if !self.plant_param.is_empty() {
            let mut plant = s.params;
            for (k, v) in &self.plant_param {
                plant.set(k, *v).map_err(|e| format!("--plant-param {k}: {e}"))?;
            }
            s.plant_params = Some(plant);
        }
        if kind != Kind::Balance && s.duration < s.move_time {
            // A longer --move-time alone stretches the run; an explicit --duration shorter than
            // the move is refused, not silently extended (Python's simulate refuses it too).
            if let Some(d) = self.duration {
                return Err(format!(
                    "--duration {d} s is shorter than the move time {} s: give a longer --duration or a shorter --move-time",
                    s.move_time
                ));
            }
            s.duration = s.move_time;
        }
        Ok(s)
    }
}

/// The options of `estimator-table`.
#[derive(Args, Clone, Debug)]
pub struct StudyArgs {
    /// Noise seeds per cell
    #[arg(long, default_value_t = 20)]
    pub seeds: u64,
    /// Plant draws per robustness row
    #[arg(long, default_value_t = 100)]
    pub draws: u64,
    /// Relative spread of the plant draws, a fraction in [0, 1)
    #[arg(long, default_value_t = 0.1, value_parser = fraction)]
    pub spread: f64,
}

/// The options of `plan`.
#[derive(Args, Clone, Debug)]
#[command(allow_negative_numbers = true)]
pub struct PlanArgs {
    /// Step rise (m)
    #[arg(long, value_name = "M", default_value_t = 0.178, value_parser = number)]
    pub rise: f64,
    /// Step run (m)
    #[arg(long, value_name = "M", default_value_t = 0.279, value_parser = number)]
    pub run: f64,
    /// The robot's parameters.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Regulation reserve: the tilt to recover from (rad)
    #[arg(long, value_name = "RAD", value_parser = number, help_heading = "Planner")]
    pub tilt_reserve: Option<f64>,
    /// Largest chassis angle |theta*| (deg)
    #[arg(long, value_name = "DEG", value_parser = number, help_heading = "Planner")]
    pub max_chassis_angle: Option<f64>,
    /// Largest |d alpha*/d w*| (rad/m)
    #[arg(long, value_name = "RAD_PER_M", value_parser = number, help_heading = "Planner")]
    pub max_slope: Option<f64>,
    /// Tread kept free at each end (m)
    #[arg(long, value_name = "M", value_parser = number, help_heading = "Planner")]
    pub end_clearance: Option<f64>,
    /// Smallest alpha* at the climb's end (deg): end where the robot still balances with the
    /// edge at the run's end, for the step onto the top face (with --end-clearance 0)
    #[arg(long, value_name = "DEG", value_parser = number, help_heading = "Planner")]
    pub end_alpha_min: Option<f64>,
    /// The climb's start tread angle (deg): the grid row nearest it is the only start (the
    /// floor -> edge transfer touches at 164 deg)
    #[arg(long, value_name = "DEG", value_parser = number, help_heading = "Planner")]
    pub start_alpha: Option<f64>,
    /// Coulomb coefficient of the treads on the edge: keep alpha* where they can perch,
    /// |alpha* - 90 deg| <= atan(MU) (default: the paper's rolling, no limit)
    #[arg(long, value_name = "MU", value_parser = number, help_heading = "Planner")]
    pub edge_friction: Option<f64>,
    /// Write the plan (TOML; `switchblade climb --plan FILE` flies it)
    #[arg(long, value_name = "FILE.toml", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Fly the plan in closed loop with the modelled sensors over N noise seeds (half with
    /// encoder errors) and report the completion
    #[arg(long, value_name = "N", help_heading = "Output")]
    pub verify: Option<u64>,
}

/// The options of `study` (the design study of issue 14).
#[derive(Args, Clone, Debug)]
pub struct DesignStudyArgs {
    /// Step rise (m)
    #[arg(long, value_name = "M", default_value_t = 0.178, value_parser = number)]
    pub rise: f64,
    /// Step run (m)
    #[arg(long, value_name = "M", default_value_t = 0.279, value_parser = number)]
    pub run: f64,
    /// Noise seeds per candidate
    #[arg(long, default_value_t = 20)]
    pub seeds: u64,
    /// Plants drawn per candidate
    #[arg(long, default_value_t = 40)]
    pub draws: u64,
    /// Relative spread of the drawn plants, a fraction in [0, 1)
    #[arg(long, default_value_t = 0.1, value_parser = fraction)]
    pub spread: f64,
    /// Only Table I and the single changes (no pairs)
    #[arg(long)]
    pub singles: bool,
    /// Coulomb coefficient of the treads on the edge: plan only where they can perch,
    /// |alpha* - 90 deg| <= atan(MU) (default: the paper's rolling, no limit)
    #[arg(long, value_name = "MU", value_parser = number)]
    pub edge_friction: Option<f64>,
    /// Worker threads (default: all cores)
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Write design_study.md, candidates.csv and margin_map.csv into DIR
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// The scenario commands and the estimator study.
#[derive(Subcommand, Clone, Debug)]
pub enum Command {
    /// Balance at the horizontal equilibrium, alpha* = theta* = pi/2 (Table II)
    Balance(ScenarioArgs),
    /// Move along the tread at a constant alpha* (default 100 deg)
    Traverse(ScenarioArgs),
    /// Climb a step edge at alpha* = 150 deg (section IV-D)
    Climb(ScenarioArgs),
    /// The climb backwards
    Descend(ScenarioArgs),
    /// Plan a climb of a stair on the equilibrium manifold: the path with the largest worst
    /// torque margin, its verdict and binding constraint (exit code 1 if infeasible)
    Plan(PlanArgs),
    /// The design study: which change to Table I climbs a stair (each candidate planned, then
    /// flown over seeds and drawn plants), and the planner's margin maps
    Study(DesignStudyArgs),
    /// Completion, hold at the end, RMS tracking and peak u1 of ideal sensors, the paper's chain and the
    /// filter, over seeds x encoder errors and over drawn plants (issue 12)
    EstimatorTable(StudyArgs),
    /// The floor -> edge transfer on the floating base (issue 16): from standing on the idler
    /// with the run against the edge to balancing on the edge (exit 1 if it falls or gives up)
    Transfer(crate::transfer_cli::TransferArgs),
    /// The staircase on the floating base (issue 16): perched on the idler short of the step,
    /// the approach, the transfer, the planned climb, the arc onto the top face, one law watched
    /// as six phases, and with --steps N the next steps after it (exit 1 if the planner refuses
    /// the stair, it falls, a sequence stops or a step is not done)
    Stairs(crate::stairs_cli::StairsArgs),
    /// Decode a firmware telemetry capture (144-byte frames, e.g. a UART dump) into an MCAP
    /// log with the simulator's channels; exit 1 if it holds no good frame
    Telemetry(TelemetryArgs),
}

/// The options of `telemetry` (issue 17).
#[derive(Args, Clone, Debug)]
pub struct TelemetryArgs {
    /// The capture: the raw bytes the firmware sent
    #[arg(value_name = "CAPTURE")]
    pub capture: PathBuf,
    /// The MCAP log to write
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// The firmware's capture clock, the unit of the frames' sampling instants (Hz)
    #[arg(long, value_name = "HZ", default_value_t = crate::telemetry::DEFAULT_CLOCK_HZ, value_parser = number)]
    pub clock_hz: f64,
}

fn telemetry(a: &TelemetryArgs) -> ExitCode {
    if !(a.clock_hz > 0.0) {
        eprintln!("switchblade: --clock-hz must be positive, not {}", a.clock_hz);
        return ExitCode::from(2);
    }
    match crate::telemetry::capture_to_mcap(&a.capture, &a.out, a.clock_hz) {
        Ok(r) => {
            println!(
                "{}: {} frames ({} bytes skipped, {} frames rejected, {} gaps) -> {} ({} messages)",
                a.capture.display(),
                r.frames,
                r.skipped_bytes,
                r.rejected_frames,
                r.gaps,
                a.out.display(),
                r.messages
            );
            if r.frames == 0 { ExitCode::FAILURE } else { ExitCode::SUCCESS }
        }
        Err(e) => {
            eprintln!("switchblade: telemetry {}: {e}", a.capture.display());
            ExitCode::from(2)
        }
    }
}

/// The scenario commands on their own (what `main` parses; the binary adds identification).
#[derive(Parser, Debug)]
#[command(name = "switchblade", about = "Closed-loop simulations of the Switchblade perching robot (Morozovsky & Bewley)", arg_required_else_help = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Parses `args` (without the program name) as a scenario command and runs it.
#[must_use]
pub fn main(args: &[String]) -> ExitCode {
    match Cli::try_parse_from(std::iter::once("switchblade".to_string()).chain(args.iter().cloned())) {
        Ok(cli) => run(cli.command),
        Err(e) => {
            let _ = e.print();
            ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2))
        }
    }
}

/// Runs a parsed command and returns the exit code.
#[must_use]
pub fn run(command: Command) -> ExitCode {
    let (kind, args) = match command {
        Command::Balance(a) => (Kind::Balance, a),
        Command::Traverse(a) => (Kind::Traverse, a),
        Command::Climb(a) => (Kind::Climb, a),
        Command::Descend(a) => (Kind::Descend, a),
        Command::Plan(a) => return crate::plan_cli::run(&a),
        Command::Study(a) => return crate::plan_cli::study(&a),
        Command::Telemetry(a) => return telemetry(&a),
        Command::Transfer(a) => return crate::transfer_cli::run(&a),
        Command::Stairs(a) => return crate::stairs_cli::run(&a),
        Command::EstimatorTable(a) => {
            print!("{}", crate::study::estimator_table(a.seeds, a.draws, a.spread));
            return ExitCode::SUCCESS;
        }
    };
    let scenario = match args.scenario(kind) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("switchblade: {e}");
            return ExitCode::from(2);
        }
    };
    let (out, plots, quiet) = (args.out, args.plots, args.quiet);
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
