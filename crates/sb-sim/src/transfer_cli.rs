//! `switchblade transfer`: the floor → edge transfer of issue 16 on the floating base
//! ([`crate::floating::transfer`]), from standing on the idler with the run against the step
//! edge to balancing on the edge, 2 cm up it (and with `--climb S` on up the tread to its end).
//! Exit code 0 when the robot ends on the edge in
//! the transfer law's balance phase, 1 when it fell or the law gave up (the reason printed and
//! logged), 2 for invalid settings.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use crate::cli::{RobotArgs, number};
use crate::transfer_scenario::{TransferScenario, transfer};

/// The options of `transfer`.
#[derive(Args, Clone, Debug)]
pub struct TransferArgs {
    /// Write the MCAP log (the channels of every run, the Foxglove scene), during the run
    #[arg(long, value_name = "FILE.mcap", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Tread angle where the run touches the edge (deg): the two-contact pose of the stair's
    /// climb start at it
    #[arg(long, value_name = "DEG", value_parser = number, default_value_t = 164.0)]
    pub alpha: f64,
    /// The step's rise (m)
    #[arg(long, value_name = "M", value_parser = number, default_value_t = 0.178)]
    pub rise: f64,
    /// The step's run (m)
    #[arg(long = "run", value_name = "M", value_parser = number, default_value_t = 0.279)]
    pub run_depth: f64,
    /// Duration of the chassis swing (s)
    #[arg(long, value_name = "S", value_parser = number, default_value_t = 3.0)]
    pub swing: f64,
    /// Duration of the unloading ramp (s)
    #[arg(long, value_name = "S", value_parser = number, default_value_t = 1.0)]
    pub unload: f64,
    /// How far the perch moves up the edge after the hand-over, in 2 s (m)
    #[arg(long, value_name = "M", value_parser = number, default_value_t = 0.02)]
    pub lift: f64,
    /// Simulated time (s; default 14, or the transfer and the climb and 3 s with --climb)
    #[arg(long, value_name = "S", value_parser = number)]
    pub duration: Option<f64>,
    /// Climb on up the tread to its end at the main job's alpha* in this time (s), after 1 s at
    /// the lifted perch (with the modelled sensors a slow pace holds: 50 s)
    #[arg(long, value_name = "S", value_parser = number)]
    pub climb: Option<f64>,
    /// Start this far back from the touch (m), perched on the idler, and drive to it at 1 cm/s;
    /// the touch is seen from the sprocket's rate (with the modelled sensors 29 of seeds 1-50
    /// hold from 0.03, 22 from 0.02)
    #[arg(long, value_name = "M", value_parser = number)]
    pub approach: Option<f64>,
    /// Coulomb coefficient of the treads on the edge (default: the paper's gripping edge)
    #[arg(long, value_name = "MU", value_parser = number, default_value_t = 1e6)]
    pub mu_edge: f64,
    /// Ideal sensors (x̂ = x) instead of the modelled ones and the Kalman filter
    #[arg(long)]
    pub ideal_sensors: bool,
    /// Seed of the sensor noise
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The robot
    #[command(flatten)]
    pub robot: RobotArgs,
}

/// Runs `transfer`.
#[must_use]
pub fn run(a: &TransferArgs) -> ExitCode {
    match fly(a) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("switchblade: {e}");
            ExitCode::from(2)
        }
    }
}

fn fly(a: &TransferArgs) -> Result<ExitCode, String> {
    let s = TransferScenario {
        params: a.robot.apply(sb_model::ParamsBuilder::default())?,
        alpha: a.alpha.to_radians(),
        rise: a.rise,
        run: a.run_depth,
        swing: a.swing,
        unload: a.unload,
        lift: a.lift,
        duration: a.duration.unwrap_or(TransferScenario::default_duration(a.swing, a.unload, a.climb, a.approach)),
        mu_edge: a.mu_edge,
        ideal_sensors: a.ideal_sensors,
        seed: a.seed,
        climb: a.climb,
        approach: a.approach,
    };
    let o = transfer(&s, a.out.as_deref())?;
    let rec = o.run.stair.ok_or("the floating base reports its stair contacts")?;
    let peak = o.run.trace.peak_u();
    println!("scenario            transfer (floor -> edge, alpha {:.1} deg, w_S {:.4} m)", a.alpha, o.pose.w);
    println!("end                 {}", o.end);
    if let Some((phase, handed)) = o.approach {
        let touched = rec.first_touchdown[crate::floating::plant::EDGE];
        match (handed, touched) {
            (Some(h), Some(t)) => println!("approach            handed over at {h:.2} s (the edge touched at {t:.2} s)"),
            _ => println!("approach            {phase:?}"),
        }
    }
    println!("phase               {:?}", o.phase);
    if let Some(last) = o.run.trace.q.last() {
        println!("end pose            w {:.4} m, alpha {:.2} deg, theta {:.2} deg", last[0], last[2].to_degrees(), last[3].to_degrees());
    }
    println!("stair contact changes {}", rec.changes);
    println!("edge normal >=      {:.2} N", rec.loads[crate::floating::plant::EDGE].min_normal_force);
    println!("peak u              {:.3} {:.3}", peak[0], peak[1]);
    if let (Some(path), Some(n)) = (&a.out, o.logged) {
        println!("log                 {} ({n} messages)", path.display());
    }
    Ok(if o.held { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
