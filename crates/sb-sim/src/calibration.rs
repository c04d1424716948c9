//! Perch calibration: the chassis moment m_C L_C measured at rest on the edge, before the run.
//!
//! A robot at rest on a step edge is at its own balance: its centre of mass is above the
//! contact point (eq 17). Its encoders give w and α, its accelerometer gives θ (at rest the
//! specific force is gravity alone). Eq (17) then gives the one combination of the model's
//! parameters that balance depends on:
//!
//! m_C L_C = (m r cos α − (m_T L_T − m w) sin α) / sin θ,
//!
//! all else nominal. Calibrating L_C to it (m_C kept) moves the whole design (the manifold, u*,
//! K, the Kalman filter) to a robot that balances where this one does. The robustness
//! diagnosis (`examples/python/robustness_diagnosis.py`) shows why it matters: drawn robots fall
//! because the controller pulls them toward the model's balance.
//!
//! The measurement is the mean of [`SAMPLES`] accelerometer samples (0.5 s perched), through
//! atan2, from the run's own IMU model with a seed of its own; with ideal sensors it is exact.
//! Its spread is about 1e-4 rad, 3e-5 of m_C L_C (cot θ·δθ at θ = −76°). A correction smaller
//! than [`RESOLUTION`] (0.1 %, thirty times that) is noise and is not applied, which also leaves
//! the robot the model describes designed exactly as without calibration.

use sb_estim::ImuSample;
use sb_estim::sensor_model::{ImuModel, ImuModelConfig};
use sb_model::{Equilibrium, Params, ParamsBuilder};

/// Accelerometer samples averaged at rest (0.5 s at 100 Hz).
pub const SAMPLES: usize = 50;
/// Relative corrections of m_C L_C below this are not applied.
pub const RESOLUTION: f64 = 1e-3;

/// θ as the robot measures it at rest at true angle `theta` \[rad\]: exact with `ideal`
/// sensors, else atan2 of the mean of [`SAMPLES`] accelerometer samples of the IMU model.
#[must_use]
pub fn measured_theta(theta: f64, ideal: bool, imu: ImuModelConfig, seed: u64) -> f64 {
    if ideal {
        return theta;
    }
    // Its own stream: the run's IMU model starts where it always did.
    let mut model = ImuModel::new(imu, seed ^ 0x5CA1_AB1E_C0FF_EE00);
    let (mut ax, mut ay) = (0.0, 0.0);
    for _ in 0..SAMPLES {
        let s: ImuSample<f64> = model.sample(theta, 0.0, (0.0, 0.0));
        ax += s.accel_x;
        ay += s.accel_y;
    }
    ax.atan2(ay)
}

/// The chassis moment m_C L_C \[kg·m\] that balances the model's robot at tread position `w`,
/// angle `alpha` and chassis angle `theta` (eq 17 solved for it); `None` where sin θ ≈ 0.
#[must_use]
pub fn chassis_moment(p: &Params<f64>, w: f64, alpha: f64, theta: f64) -> Option<f64> {
    let m = p.m();
    let (sa, ca) = alpha.sin_cos();
    let sin_theta = theta.sin();
    if sin_theta.abs() < 1e-6 {
        return None;
    }
    let moment = (m * p.r() * ca - (p.m_t() * p.l_t() - m * w) * sa) / sin_theta;
    (moment.is_finite() && moment > 0.0).then_some(moment)
}

/// The design parameters calibrated to a robot measured at rest at (`start.w`, `start.alpha`,
/// `theta`): `builder` with L_C moved so that m_C L_C balances there; `None` when no valid
/// robot results or the correction is below [`RESOLUTION`].
#[must_use]
pub fn calibrated(builder: &ParamsBuilder, p: &Params<f64>, start: &Equilibrium<f64>, theta: f64) -> Option<Params<f64>> {
    let moment = chassis_moment(p, start.w, start.alpha, theta)?;
    if (moment / (p.m_c() * p.l_c()) - 1.0).abs() < RESOLUTION {
        return None;
    }
    let mut b = *builder;
    b.l_c = moment / p.m_c();
    b.build().ok()
}
