//! The floor → edge transfer as a scenario (issue 16): its settings, validated, flown on the
//! floating base over the residential stair (or any), with its MCAP log. What
//! `switchblade transfer` ([`crate::transfer_cli`]) and Python's `switchblade.transfer` run.

use std::path::Path;

use sb_control::transfer::Phase;
use sb_model::{ParamsBuilder, Stair};

use crate::closed_loop::{Run, Sensing};
use crate::floating::FloatingPlant;
use crate::floating::transfer::{AfterHandover, ApproachStart, Recording, TransferPose, fly_approach, fly_transfer, transfer_settings};
use sb_control::approach::ApproachPhase;
use crate::trace::Retention;

/// The settings of a transfer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransferScenario {
    /// The robot.
    pub params: ParamsBuilder,
    /// Tread angle of the two-contact pose (where the run touches the edge) \[rad\].
    pub alpha: f64,
    /// The step's rise and run \[m\].
    pub rise: f64,
    /// See `rise`.
    pub run: f64,
    /// Chassis swing and unloading ramp \[s\].
    pub swing: f64,
    /// See `swing`.
    pub unload: f64,
    /// How far the perch moves up the edge after the hand-over, in 2 s \[m\].
    pub lift: f64,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Coulomb coefficient of the treads on the edge.
    pub mu_edge: f64,
    /// Ideal sensors instead of the modelled ones and the Kalman filter.
    pub ideal_sensors: bool,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Climb on after the lift \[s\]: 1 s at the lifted perch, then a path to the main job's
    /// α* and up the tread to its end in this time (`None`: hold the lifted perch). With the
    /// modelled sensors a slow pace is what holds (50 s: 47 of seeds 1–50 reach the end,
    /// `crates/sb-sim/tests/floor_edge_transfer.rs`).
    pub climb: Option<f64>,
    /// Start this far back from the touch \[m\], perched on the idler, and drive to it at
    /// `APPROACH_SPEED` ([`crate::floating::transfer::fly_approach`]; with the modelled sensors
    /// 29 of seeds 1–50 hold from 3 cm back, 22 from 2 cm, the failures tipping in the transfer
    /// after a touch that turned the assembly). `None`: start at the touch.
    pub approach: Option<f64>,
}

/// The approach's speed along the floor \[m/s\] ([`ApproachStart::DEFAULT`]).
pub const APPROACH_SPEED: f64 = ApproachStart::DEFAULT.speed;

/// The hold at the lifted perch before a climb \[s\].
pub const CLIMB_SETTLE: f64 = 1.0;

impl TransferScenario {
    /// The duration a run of these phases needs: 14 s without a climb; with one, the swing,
    /// the ramp, the lift, the hold, the climb and 3 s; with an approach, its drive and 1 s
    /// more (what the CLI and Python default to).
    #[must_use]
    pub fn default_duration(swing: f64, unload: f64, climb: Option<f64>, approach: Option<f64>) -> f64 {
        let transfer = match climb {
            Some(c) => Self::transfer_time(swing, unload, c) + 3.0,
            None => 14.0,
        };
        transfer + approach.map_or(0.0, |back| back / APPROACH_SPEED + 1.0)
    }

    /// The swing, the ramp, the lift, the hold and a climb of `climb` s \[s\].
    fn transfer_time(swing: f64, unload: f64, climb: f64) -> f64 {
        swing + unload + AfterHandover::LIFTED.lift_time + CLIMB_SETTLE + climb
    }
}

/// The floating plant of a transfer on `stair`: its lower floor, its edge at the origin with
/// Coulomb coefficient `mu_edge`, the treads' friction from the edge's normal force.
#[must_use]
pub fn transfer_plant(p: sb_model::Params<f64>, stair: &Stair<f64>, mu_edge: f64) -> FloatingPlant {
    let mut plant = FloatingPlant::new(p);
    plant.terrain.floor = Some(p.rho() - stair.rise);
    plant.model.mu_edge = mu_edge;
    plant.model.tread_friction = crate::floating::TreadFriction::EdgeNormal;
    plant
}

impl Default for TransferScenario {
    /// Table I on the residential stair, the touch at 164°, 3 s swing, 1 s ramp, 2 cm lift,
    /// 14 s, the paper's gripping edge (μ = 10⁶), modelled sensors, seed 1.
    fn default() -> Self {
        Self {
            params: ParamsBuilder::default(),
            alpha: 164f64.to_radians(),
            rise: 0.178,
            run: 0.279,
            swing: 3.0,
            unload: 1.0,
            lift: 0.02,
            duration: 14.0,
            mu_edge: 1e6,
            ideal_sensors: false,
            seed: 1,
            climb: None,
            approach: None,
        }
    }
}

/// A flown transfer.
#[derive(Debug)]
pub struct TransferOutcome {
    /// The closed-loop run.
    pub run: Run,
    /// The transfer law's phase at the end.
    pub phase: Phase,
    /// The two-contact pose it started from.
    pub pose: TransferPose,
    /// Whether it ended on the edge in the balance phase.
    pub held: bool,
    /// How it ended, in words (the law's reason first when it gave up).
    pub end: String,
    /// Messages written to the log, if one was.
    pub logged: Option<usize>,
    /// With an approach: its phase at the end and when it handed over \[s\].
    pub approach: Option<(ApproachPhase, Option<f64>)>,
}

/// The climb after the lift: from the lifted perch to the main job's α* 2 cm further up, then
/// along α* to the end of the main job's climb (`Scenario::preset(Kind::Climb)` for this robot).
///
/// # Errors
/// No climb for this robot at α*, or a path off the equilibrium manifold.
pub fn climb_path(s: &TransferScenario, p: &sb_model::Params<f64>, pose: &TransferPose) -> Result<sb_control::Path<f64>, String> {
    let mut main = crate::scenario::Scenario::preset(crate::scenario::Kind::Climb);
    main.params = s.params;
    let (_, w_end) = main.manifold_path(p)?.w_range();
    let w_lifted = pose.w + s.lift;
    let knots = [(w_lifted, pose.alpha), (w_lifted + 0.02, main.alpha), (w_end, main.alpha)];
    if !(w_lifted + 0.02 < w_end) {
        return Err(format!("the lifted perch (w = {w_lifted:.3} m) leaves no climb below the tread's end ({w_end:.3} m)"));
    }
    sb_control::Path::new(p, &knots, 8).map_err(|e| format!("no climb from the lifted perch: {e:?}"))
}

/// Flies `s`, writing the MCAP log to `log` if given (during the run).
///
/// # Errors
/// A message naming the bad setting (non-positive times or μ, a negative lift, a stair the
/// robot cannot span, no perch on the idler or the edge at α), or the log's failure.
pub fn transfer(s: &TransferScenario, log: Option<&Path>) -> Result<TransferOutcome, String> {
    let p = s.params.build::<f64>().map_err(|e| e.to_string())?;
    if let Some(c) = s.climb.filter(|c| !(c.is_finite() && *c > 0.0)) {
        return Err(format!("climb must be positive and finite, got {c}"));
    }
    if let Some(b) = s.approach {
        if !(b.is_finite() && b > 0.0) {
            return Err(format!("approach must be a positive distance, got {b}"));
        }
    }
    for (v, what) in [(s.swing, "swing"), (s.unload, "unload"), (s.duration, "duration"), (s.mu_edge, "mu_edge")] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{what} must be positive and finite, got {v}"));
        }
    }
    if !(s.lift.is_finite() && s.lift >= 0.0) {
        return Err(format!("lift must be non-negative and finite, got {}", s.lift));
    }
    if !s.alpha.is_finite() {
        return Err("alpha must be finite".into());
    }
    let stair = Stair::new(&p, s.rise, s.run).map_err(|e| e.to_string())?;
    let pose = TransferPose::new(&p, &stair, s.alpha)?;
    let plant = transfer_plant(p, &stair, s.mu_edge);
    let sensing = Sensing::ideal_or_seeded(s.ideal_sensors, s.seed);
    let scene = crate::scene::Scene::new(p, Some(stair.rise));
    let mut stream = crate::log::LogStream::create_at(log, Some(scene))?;
    let record = Recording { retention: Retention::All, sink: stream.as_mut().map(|l| l as &mut dyn crate::trace::StepSink), scene: Some(scene), progress: None };
    let mut after = AfterHandover { lift: s.lift, ..AfterHandover::LIFTED };
    if let Some(move_time) = s.climb {
        after = AfterHandover { path: Some(climb_path(s, &p, &pose)?), settle: CLIMB_SETTLE, move_time, ..after };
        let needed = TransferScenario::transfer_time(s.swing, s.unload, move_time);
        if s.duration < needed {
            return Err(format!("duration {} s is shorter than the transfer and the climb ({needed:.1} s)", s.duration));
        }
    }
    let settings = transfer_settings(&p, s.swing, s.unload, 10.0);
    let (run, phase, approach) = match s.approach {
        None => {
            let (run, phase) = fly_transfer(&plant, &pose, settings, after, s.duration, sensing, record)?;
            (run, phase, None)
        }
        Some(back) => {
            let start = ApproachStart { back, ..ApproachStart::DEFAULT };
            let (run, approach, phase, handed) = fly_approach(&plant, &pose, start, settings, after, s.duration, sensing, record)?;
            (run, phase, Some((approach, handed)))
        }
    };
    let approached = approach.is_none_or(|(a, _)| a == ApproachPhase::Handed);
    let held = run.end.completed() && phase == Phase::Balance && approached;
    let end = match (approach, phase) {
        (Some((ApproachPhase::Safe(why), _)), _) => format!("the approach gave up ({why:?}), motors off; then: {}", run.end),
        (Some((ApproachPhase::Driving, _)), _) => format!("still approaching at the end: {}", run.end),
        (_, Phase::Safe(why)) => format!("the transfer gave up ({why:?}), motors off; then: {}", run.end),
        _ => run.end.to_string(),
    };
    let logged = match (stream, log) {
        (Some(stream), Some(path)) => {
            let mut meta = std::collections::BTreeMap::new();
            meta.insert("scenario".to_string(), "transfer".to_string());
            meta.insert("alpha_star_rad".to_string(), format!("{:?}", pose.alpha));
            meta.insert("duration_s".to_string(), format!("{:?}", s.duration));
            meta.insert("ideal_sensors".to_string(), s.ideal_sensors.to_string());
            meta.insert("seed".to_string(), s.seed.to_string());
            meta.insert("rise_m".to_string(), format!("{:?}", stair.rise));
            meta.insert("phase".to_string(), format!("{phase:?}"));
            if let Some(c) = s.climb {
                meta.insert("climb_s".to_string(), format!("{c:?}"));
            }
            if let Some(b) = s.approach {
                meta.insert("approach_m".to_string(), format!("{b:?}"));
            }
            crate::scenario::insert_params(&mut meta, "param.", &s.params);
            meta.insert("end".to_string(), end.clone());
            Some(stream.finish(&run.trace, &run.trace.events, &end, &meta).map_err(|e| format!("cannot finish {}: {e}", path.display()))?)
        }
        _ => None,
    };
    Ok(TransferOutcome { run, phase, pose, held, end, logged, approach })
}
