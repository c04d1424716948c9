//! The perch procedure of a run: before a climb or descent the robot rests on the edge, measures
//! itself, and is designed for what it measured ([`designed_for`]).
//!
//! 1. **Where it perches.** At the path's start, unless the robot itself would have less than
//!    [`CHASSIS_RESERVE`](crate::scenario::CHASSIS_RESERVE) of chassis moment in reserve there: then at the path's first point
//!    where it has it (a robot a few per cent short of chassis moment, ~2 cm up the tread for
//!    ±10 %).
//! 2. **What it measures.** Its chassis angle at rest there, from the accelerometer
//!    ([`calibration::measured_theta`]); on a climb or descent a second time
//!    [`calibration::SECOND_PERCH`] further along the path.
//! 3. **What it is designed for.** Eq (17) at the perches gives m_C L_C, and with two perches m_T
//!    L_T too ([`calibration::calibrated_two`]); L_C (and L_T) move to them. With a plan whose
//!    stair and settings are known ([`Scenario::replan`]), the plan is made again for that robot.
//!
//! The design stays the model's when calibration is off, for balance, when the robot has no
//! balance where it would perch (it cannot be at rest there), when the corrections are within
//! the measurement's resolution (so the model's own robot is designed exactly as without the
//! procedure), and when the calibrated robot could not fly its path.
//!
//! The robot is not simulated while it perches: its balance at each perch is eq (17) with its own
//! parameters, and the measurement adds the IMU model's noise.

use sb_control::Path;
use sb_estim::sensor_model::ImuModelConfig;
use sb_model::Params;
use sb_model::equilibrium::equilibrium_at_w;

use crate::calibration::{self, Perch};
use crate::scenario::{Kind, Scenario, reserve_path};

/// The parameters a run is designed with, and the plan made again for them if any (module docs).
///
/// # Errors
/// An invalid scenario (its paths or parameters).
pub fn designed_for(s: &Scenario, nominal: &Params<f64>) -> Result<(Params<f64>, Option<Path<f64>>), String> {
    let model = Ok((*nominal, None));
    if !s.calibrate_chassis || s.kind == Kind::Balance {
        return model;
    }
    let plant = s.build_plant_params()?;
    let climb = matches!(s.kind, Kind::Climb | Kind::Descend);
    let path = s.manifold_path(nominal)?;
    let imu = crate::sensors::SensorSettings::default().imu;
    let Some(start) = first_perch(s, nominal, &plant, &path)? else { return model };
    let Ok(own) = equilibrium_at_w(&plant, start.w, start.alpha) else { return model };
    let theta = calibration::measured_theta(own.theta + s.pitch0, s.ideal_sensors, imu, s.seed);
    let second = if climb { second_perch(s, nominal, &plant, &path, start.w, imu) } else { None };
    let first = Perch { w: start.w, alpha: start.alpha, theta };
    let calibrated = match second {
        Some(second) => calibration::calibrated_two(&s.params, nominal, first, second),
        None => calibration::calibrated(&s.params, nominal, &start, theta),
    };
    let Some(p) = calibrated else { return model };
    let replanned = s.replan.and_then(|(stair, settings)| sb_control::planner::plan(&p, &stair, &settings).ok()).map(|pl| pl.path);
    let flown = Scenario { plan: replanned.or(s.plan), ..*s };
    let flyable = flown.manifold_path(&p).is_ok_and(|path| (0..=96).all(|k| path.at(&p, f64::from(k) / 96.0).is_ok()));
    Ok(if flyable { (p, replanned) } else { (*nominal, None) })
}

/// The first perch, as a point of the model's manifold: the path's start, or on a constant-α*
/// climb or descent the first point where the robot `plant` keeps
/// [`CHASSIS_RESERVE`](crate::scenario::CHASSIS_RESERVE). `None`
/// when the model has no balance there.
fn first_perch(s: &Scenario, nominal: &Params<f64>, plant: &Params<f64>, path: &Path<f64>) -> Result<Option<sb_model::Equilibrium<f64>>, String> {
    let start = path.at(nominal, 0.0).map_err(|e| e.to_string())?;
    if s.plan.is_some() || !matches!(s.kind, Kind::Climb | Kind::Descend) {
        return Ok(Some(start));
    }
    let end = path.at(nominal, 1.0).map_err(|e| e.to_string())?;
    Ok(match reserve_path(plant, start.alpha, start.w, end.w) {
        Ok((w, _)) if w != start.w => equilibrium_at_w(nominal, w, start.alpha).ok(),
        _ => Some(start),
    })
}

/// The second perch: the first point of the model's `path` at least
/// [`calibration::SECOND_PERCH`] from the first (in w), measured with an IMU seed of its own;
/// `None` when the path is shorter or the robot has no balance there.
fn second_perch(s: &Scenario, nominal: &Params<f64>, plant: &Params<f64>, path: &Path<f64>, w1: f64, imu: ImuModelConfig) -> Option<Perch> {
    let far = (1..=96)
        .filter_map(|k| path.at(nominal, f64::from(k) / 96.0).ok())
        .find(|e| (e.w - w1).abs() >= calibration::SECOND_PERCH);
    let seed = s.seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    far.and_then(|e| equilibrium_at_w(plant, e.w, e.alpha).ok()).map(|own| Perch {
        w: own.w,
        alpha: own.alpha,
        theta: calibration::measured_theta(own.theta, s.ideal_sensors, imu, seed),
    })
}
