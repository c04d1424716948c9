//! `switchblade transfer`: the floor → edge transfer of issue 16 on the floating base
//! ([`crate::floating::transfer`]), from standing on the idler with the run against the step
//! edge to balancing on the edge, 2 cm up it. Exit code 0 when the robot ends on the edge in
//! the transfer law's balance phase, 1 when it fell or the law gave up (the reason printed and
//! logged), 2 for invalid settings.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use sb_control::transfer::Phase;
use sb_model::Stair;

use crate::cli::{RobotArgs, number};
use crate::closed_loop::Sensing;
use crate::floating::FloatingPlant;
use crate::floating::transfer::{AfterHandover, Recording, TransferPose, fly_transfer, transfer_settings};
use crate::trace::Retention;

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
    /// Simulated time (s)
    #[arg(long, value_name = "S", value_parser = number, default_value_t = 14.0)]
    pub duration: f64,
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
    let b = a.robot.apply(sb_model::ParamsBuilder::default())?;
    let p = b.build::<f64>().map_err(|e| e.to_string())?;
    for (v, what) in [(a.swing, "--swing"), (a.unload, "--unload"), (a.duration, "--duration"), (a.mu_edge, "--mu-edge")] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{what} must be positive and finite, got {v}"));
        }
    }
    if !(a.lift.is_finite() && a.lift >= 0.0) {
        return Err(format!("--lift must be non-negative and finite, got {}", a.lift));
    }
    let stair = Stair::new(&p, a.rise, a.run_depth).map_err(|e| e.to_string())?;
    let pose = TransferPose::new(&p, &stair, a.alpha.to_radians())?;
    let mut plant = FloatingPlant::new(p);
    plant.terrain.floor = Some(p.rho() - stair.rise);
    plant.model.mu_edge = a.mu_edge;
    let sensing = if a.ideal_sensors { Sensing::Ideal } else { Sensing::Models(crate::sensors::SensorSettings { seed: a.seed, ..Default::default() }) };
    let scene = crate::scene::Scene::new(p, Some(stair.rise));
    let mut log = match &a.out {
        Some(path) => Some(crate::log::LogStream::create(path, Some(scene)).map_err(|e| format!("cannot write {}: {e}", path.display()))?),
        None => None,
    };
    let record = Recording {
        retention: Retention::All,
        sink: log.as_mut().map(|l| l as &mut dyn crate::trace::StepSink),
        scene: Some(scene),
        progress: None,
    };
    let after = AfterHandover { lift: a.lift, ..AfterHandover::LIFTED };
    let (run, phase) = fly_transfer(&plant, &pose, transfer_settings(&p, a.swing, a.unload, 10.0), after, a.duration, sensing, record)?;
    let held = run.end.completed() && phase == Phase::Balance;
    let end = match phase {
        Phase::Safe(why) => format!("the transfer gave up ({why:?}), motors off; then: {}", run.end),
        _ => run.end.to_string(),
    };
    let rec = run.stair.ok_or("the floating base reports its stair contacts")?;
    println!("scenario            transfer (floor -> edge, alpha {:.1} deg, w_S {:.4} m)", a.alpha, pose.w);
    println!("end                 {end}");
    println!("phase               {phase:?}");
    println!("stair contact changes {}", rec.changes);
    println!("edge normal >=      {:.2} N", rec.loads[crate::floating::plant::EDGE].min_normal_force);
    println!("peak u              {:.3} {:.3}", run.trace.peak_u()[0], run.trace.peak_u()[1]);
    if let (Some(log), Some(path)) = (log, &a.out) {
        let mut meta = std::collections::BTreeMap::new();
        meta.insert("scenario".to_string(), "transfer".to_string());
        meta.insert("alpha_star_rad".to_string(), format!("{:?}", pose.alpha));
        meta.insert("duration_s".to_string(), format!("{:?}", a.duration));
        meta.insert("ideal_sensors".to_string(), a.ideal_sensors.to_string());
        meta.insert("seed".to_string(), a.seed.to_string());
        meta.insert("rise_m".to_string(), format!("{:?}", stair.rise));
        meta.insert("phase".to_string(), format!("{phase:?}"));
        for name in sb_model::ParamsBuilder::NAMES {
            if let Some(v) = b.get(name) {
                meta.insert(format!("param.{name}"), format!("{v:?}"));
            }
        }
        meta.insert("end".to_string(), end.clone());
        let n = log.finish(&run.trace, &run.trace.events, &end, &meta).map_err(|e| format!("cannot finish {}: {e}", path.display()))?;
        println!("log                 {} ({n} messages)", path.display());
    }
    Ok(if held { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
