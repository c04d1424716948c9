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
//! **Two perches.** On a climb's or descent's path the robot perches twice, at its start and
//! [`SECOND_PERCH`] further along it, and eq (17) at both gives two linear equations,
//!
//! m_C L_C sin θᵢ + m_T L_T sin αᵢ = m (r cos αᵢ + wᵢ sin αᵢ), i = 1, 2,
//!
//! for both moments (per unit of the model's total mass m: statics cannot see a common scale of
//! the masses). [`calibrated_two`] moves L_C and L_T to them. One moment is not enough there: a
//! tread assembly heavier than its model, calibrated into L_C at one w, makes the model's balance
//! drift from the robot's along the path, and the drawn descents that failed all had m_T up to
//! 10 % high (`examples/python/parameter_sensitivity.py`, the estimator table).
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
/// Distance along the path between the two perches \[m\]. With 0.1 m, sin θ differs by ~0.8
/// between them and the measurement's spread makes ~5e-5 of m_C L_C and ~2e-4 of m_T L_T, both
/// well inside [`RESOLUTION`].
pub const SECOND_PERCH: f64 = 0.1;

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

/// A perch: the robot at rest at tread position `w` \[m\] and angle `alpha` \[rad\] (its encoders),
/// with chassis angle `theta` \[rad\] (its accelerometer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perch {
    /// w \[m\].
    pub w: f64,
    /// α \[rad\].
    pub alpha: f64,
    /// θ as measured \[rad\].
    pub theta: f64,
}

/// The moments (m_C L_C, m_T L_T) \[kg·m\] that balance the model's robot (its total mass m, its
/// r) at two perches: eq (17) at both, m_C L_C sin θᵢ + m_T L_T sin αᵢ = m (r cos αᵢ + wᵢ sin αᵢ),
/// solved by Cramer's rule. `None` when the perches are too alike (determinant below 1e-6) or a
/// moment comes out non-positive.
///
/// # Example
///
/// A robot whose tread assembly is 8 % heavier than its model, at rest at two points of the
/// paper's path (α* = 150°): both of its moments come back, scaled by the model's total mass.
///
/// ```
/// use sb_model::{Params, ParamsBuilder, equilibrium::equilibrium_at_w};
/// use sb_sim::calibration::{Perch, moments};
///
/// let model = Params::<f64>::switchblade();
/// let mut b = ParamsBuilder::default();
/// b.m_t *= 1.08;
/// let robot = b.build::<f64>().unwrap();
/// let alpha = 150f64.to_radians();
/// let perch = |w: f64| Perch { w, alpha, theta: equilibrium_at_w(&robot, w, alpha).unwrap().theta };
/// let (chassis, tread) = moments(&model, perch(0.02), perch(0.12)).unwrap();
/// let scale = model.m() / robot.m();
/// assert!((chassis / (robot.m_c() * robot.l_c() * scale) - 1.0).abs() < 1e-12);
/// assert!((tread / (robot.m_t() * robot.l_t() * scale) - 1.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn moments(p: &Params<f64>, first: Perch, second: Perch) -> Option<(f64, f64)> {
    let m = p.m();
    let rhs = |q: &Perch| m * (p.r() * q.alpha.cos() + q.w * q.alpha.sin());
    let (s1, s2) = (first.theta.sin(), second.theta.sin());
    let (a1, a2) = (first.alpha.sin(), second.alpha.sin());
    let det = s1 * a2 - s2 * a1;
    if det.abs() < 1e-6 {
        return None;
    }
    let (b1, b2) = (rhs(&first), rhs(&second));
    let chassis = (b1 * a2 - b2 * a1) / det;
    let tread = (s1 * b2 - s2 * b1) / det;
    (chassis.is_finite() && tread.is_finite() && chassis > 0.0 && tread > 0.0).then_some((chassis, tread))
}

/// The design parameters calibrated to a robot measured at rest at two perches: `builder` with
/// L_C and L_T moved so that m_C L_C and m_T L_T are [`moments`]; `None` when no valid robot
/// results or both corrections are below [`RESOLUTION`].
#[must_use]
pub fn calibrated_two(builder: &ParamsBuilder, p: &Params<f64>, first: Perch, second: Perch) -> Option<Params<f64>> {
    let (chassis, tread) = moments(p, first, second)?;
    let moved = |new: f64, old: f64| (new / old - 1.0).abs() >= RESOLUTION;
    if !moved(chassis, p.m_c() * p.l_c()) && !moved(tread, p.m_t() * p.l_t()) {
        return None;
    }
    let mut b = *builder;
    b.l_c = chassis / p.m_c();
    b.l_t = tread / p.m_t();
    b.build().ok()
}
