//! The runtime state estimator: the gain-scheduled steady-state Kalman filter of
//! [`observer_design`](mod@crate::observer_design), in the form a 100 Hz loop calls (`f32` or `f64`, no allocation,
//! no panic path).
//!
//! Each control step, in this order:
//!
//! 1. [`Observer::correct`] with this instant's [`Measurement`] and reference r_k: the prior
//!    z⁻ = (x̃⁻, d⁻) is corrected with the gain M of the detected stiction mode,
//!    z = z⁻ + M (ỹ − C z⁻), ỹ the measurement's deviation from what the reference implies;
//!    the estimate is x̂ = x* + x̃.
//! 2. the controller computes u_k from x̂ ([`crate::Controller::step`]);
//! 3. [`Observer::predict`] with the command actually applied (saturated, or the safe zero):
//!    z⁻ ← F z + G (u_k − u*_k) + R ẋ*_rates, the deviation at t_{k+1} from the reference of
//!    t_{k+1} (R: the back-EMF and damping the reference's own rates meet; the reference's
//!    acceleration is neglected).
//!
//! F, G, the accelerometer rows and the four gains are interpolated in φ* like K ([`crate::schedule::bracket`]).
//!
//! # Example
//!
//! Design at the horizontal equilibrium, then the three calls of a control step:
//!
//! ```
//! use sb_control::{
//!     Command, Controller, ControllerSettings, DesignSettings, GainSchedule, Measurement, Observer,
//!     ObserverSchedule, ObserverSettings, Reference, design, observer_design,
//! };
//! use sb_model::{Params, horizontal_equilibrium};
//!
//! let p = Params::<f64>::switchblade();
//! let eq = horizontal_equilibrium(&p).unwrap();
//! let k = design(&p, &eq, &DesignSettings::default()).unwrap().k_paper();
//! let filter = observer_design(&p, &eq, 0.01, &ObserverSettings::default()).unwrap();
//! // The firmware runs f32: design in f64, cast the tables.
//! let mut controller = Controller::<f32, 1>::new(GainSchedule::constant(k).cast(), ControllerSettings::default());
//! let mut observer = Observer::<f32, 1>::new(ObserverSchedule::constant(&filter, p.g()).cast());
//! let r = Reference::<f32> { x: eq.state().cast(), u: eq.u.cast() };
//! // At rest on the equilibrium: what the encoders (homed there) and the IMU report.
//! let theta = r.x[2];
//! let y = Measurement {
//!     tread_angle: r.x[0] - r.x[1],
//!     chassis_angle: r.x[1] - r.x[2],
//!     gyro: 0.0,
//!     accel_x: 9.81 * theta.sin(),
//!     accel_y: 9.81 * theta.cos(),
//!     tread_rate: f32::NAN, // fewer than two edges this step: no like-edge rate
//!     chassis_rate: f32::NAN,
//!     tread_stuck: true, // no edge for two periods
//!     chassis_stuck: true,
//! };
//! for _ in 0..100 {
//!     let estimate = observer.correct(&y, &r);
//!     let command = if estimate.faults.safe_stop() { Command::safe() } else { controller.step(&estimate.x, &r) };
//!     observer.predict(&command.u);
//!     assert!(command.u.iter().all(|u| u.abs() <= 1.0));
//! }
//! // At rest the estimate stays at the equilibrium.
//! let estimate = observer.correct(&y, &r);
//! assert!((estimate.x - r.x).norm() < 1e-3);
//! ```
//!
//! Bad input: a non-finite measurement row (an IMU sample the inertial checks reject, an encoder
//! angle that is not finite) is not used: its innovation is zero, i.e. the prediction stands in
//! for it, and the step is flagged. A single rejected sample is routine (the accelerometer can
//! saturate for an instant at a sticking impact); more than [`MAX_MISSING_STEPS`] in a row make
//! the estimate unsafe. A non-finite reference or an estimate that became non-finite resets the
//! filter, which re-initializes from the next good measurement. The caller sends the safe command
//! whenever [`ObserverFaults::safe_stop`] is set.

use crate::augment::AugA;
use crate::observer_design::{NY, NZ, ObserverDesign};
use crate::schedule::{ascending_order, bracket, lerp};
use crate::trajectory::Reference;
use nalgebra::{Matrix2, SMatrix, SVector, Vector2};
use sb_estim::{EncoderReading, ImuSample, SensorFusion, StictionDetector};
use sb_model::{Input, Mode, Real, State};

/// One instant's measurements, in the quantities of the measurement rows
/// ([`observer_design`](mod@crate::observer_design)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement<T> {
    /// φ − α from the tread-shaft encoder \[rad\].
    pub tread_angle: T,
    /// α − θ from the tread-assembly motor encoder \[rad\].
    pub chassis_angle: T,
    /// Raw gyro rate θ̇ \[rad/s\].
    pub gyro: T,
    /// Accelerometer x axis (`g sin θ` at rest) \[m/s²\].
    pub accel_x: T,
    /// Accelerometer y axis (`g cos θ` at rest) \[m/s²\].
    pub accel_y: T,
    /// φ̇ − α̇ from the tread-shaft encoder's like-edge timing, when it gave at least
    /// [`MIN_RATE_EDGES`] edges this step (else NaN) \[rad/s\]: row 5 when not stuck.
    pub tread_rate: T,
    /// α̇ − θ̇ from the tread-assembly motor encoder's like-edge timing, as `tread_rate`: row 6.
    pub chassis_rate: T,
    /// The treads are in stiction (no tread-encoder edge for the detector's window): row 5
    /// measures φ̇ − α̇ = 0.
    pub tread_stuck: bool,
    /// The chassis is in stiction (no motor-encoder edge for the detector's window): row 6
    /// measures α̇ − θ̇ = 0.
    pub chassis_stuck: bool,
}

/// Edges in one control step from which the like-edge rate is used as a measurement (all the
/// periods it averages end within the step): 2.
pub const MIN_RATE_EDGES: u32 = 2;

/// Consecutive steps with a missing (non-finite) measurement row after which the estimate is
/// unsafe: 10 (0.1 s at 100 Hz).
pub const MAX_MISSING_STEPS: u32 = 10;

impl<T: Real> Measurement<T> {
    /// The measurement of one control step from sb-estim's outputs: the encoder readings (made
    /// relative angles by `fusion`'s signs, ratio and offsets), the IMU sample (NaN rows when
    /// the inertial checks reject it: range, NaN, free fall) and the two stiction detectors
    /// (updated here with this step's edge counts).
    pub fn from_sensors(
        fusion: &SensorFusion<T>,
        imu: &ImuSample<T>,
        tread_shaft: &EncoderReading<T>,
        tread_motor: &EncoderReading<T>,
        tread_detector: &mut StictionDetector,
        chassis_detector: &mut StictionDetector,
    ) -> Self {
        let (tread_angle, chassis_angle) = fusion.relative_angles(tread_shaft, tread_motor);
        let imu_ok = fusion.config().inertial.check(imu).is_empty();
        let nan = T::lit(f64::NAN);
        let ok = |v: T| if imu_ok { v } else { nan };
        Self {
            tread_angle,
            chassis_angle,
            gyro: ok(imu.gyro),
            accel_x: ok(imu.accel_x),
            accel_y: ok(imu.accel_y),
            tread_rate: if tread_shaft.edges >= MIN_RATE_EDGES {
                fusion.config().tread_shaft_sign * tread_shaft.velocity
            } else {
                nan
            },
            chassis_rate: if tread_motor.edges >= MIN_RATE_EDGES {
                fusion.config().tread_motor_sign * tread_motor.velocity / fusion.config().gamma_t
            } else {
                nan
            },
            tread_stuck: tread_detector.update(tread_shaft.edges),
            chassis_stuck: chassis_detector.update(tread_motor.edges),
        }
    }

    /// Which rate rows (5: φ̇ − α̇, 6: α̇ − θ̇) are measured this step, written as the [`Mode`]
    /// with those stictions (its [`Mode::index`] selects the gain): a row is measured when the
    /// contact is stuck (value 0) or its like-edge rate is recent.
    #[must_use]
    pub fn mode(&self) -> Mode {
        Mode::from_stiction(self.tread_stuck || self.tread_rate.finite(), self.chassis_stuck || self.chassis_rate.finite())
    }

    /// The values of rows 5 and 6 (zero when stuck).
    fn rates(&self) -> (T, T) {
        (
            if self.tread_stuck { T::zero() } else { self.tread_rate },
            if self.chassis_stuck { T::zero() } else { self.chassis_rate },
        )
    }

    /// Which of the five sensor rows are finite (φ − α, α − θ, gyro, accelerometer X and Y).
    fn rows_finite(&self) -> [bool; 5] {
        let accel = self.accel_x.finite() && self.accel_y.finite();
        [self.tread_angle.finite(), self.chassis_angle.finite(), self.gyro.finite(), accel, accel]
    }
}

/// What went wrong in an observer step, if anything.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ObserverFaults {
    /// No good measurement yet: the estimate is the reference. Send the safe command.
    pub not_initialised: bool,
    /// A measurement row was NaN or infinite this step and was replaced by the prediction.
    pub missing_measurement: bool,
    /// Rows have been missing for more than [`MAX_MISSING_STEPS`] steps. Send the safe command.
    pub measurement_lost: bool,
    /// The reference was NaN or infinite: the filter was reset. Send the safe command.
    pub non_finite_reference: bool,
    /// The estimate became non-finite: the filter was reset. Send the safe command.
    pub diverged: bool,
}

impl ObserverFaults {
    /// Whether any flag is set.
    #[must_use]
    pub fn any(&self) -> bool {
        self.not_initialised || self.missing_measurement || self.measurement_lost || self.non_finite_reference || self.diverged
    }

    /// Whether the estimate must not be used for control.
    #[must_use]
    pub fn safe_stop(&self) -> bool {
        self.not_initialised || self.measurement_lost || self.non_finite_reference || self.diverged
    }
}

/// One step's estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate<T: Real> {
    /// x̂ = (φ, α, θ, φ̇, α̇, θ̇) [rad, rad/s].
    pub x: State<T>,
    /// Estimated friction torques (d_T, d_C) \[N·m\].
    pub friction: Vector2<T>,
    /// Innovation ỹ − C z⁻ of the six rows (zero for rows not used this step).
    pub innovation: SVector<T, NY>,
    /// Rate rows measured this step (as a [`Mode`], see [`Measurement::mode`]).
    pub mode: Mode,
    /// Fault flags.
    pub faults: ObserverFaults,
}

/// The estimator's tables: F, G and the gains of the four stiction modes at N scheduled φ*
/// (ascending, the same points as the controller's [`crate::GainSchedule`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverSchedule<T: Real, const N: usize> {
    /// Scheduled φ* \[rad\], ascending.
    pub phi: [T; N],
    /// Transition matrices F.
    pub f: [AugA<T>; N],
    /// Input matrices G (for ũ = u − u*).
    pub g: [SMatrix<T, NZ, 2>; N],
    /// Filter gains M, by mode index ([`Mode::index`]).
    pub m: [[SMatrix<T, NZ, NY>; 4]; N],
    /// Effect of the reference's rates over h (8×3).
    pub reference_rates: [SMatrix<T, NZ, 3>; N],
    /// Accelerometer rows H (2×8).
    pub accel: [SMatrix<T, 2, NZ>; N],
    /// Accelerometer feedthrough H_u of the previous step's ũ.
    pub accel_u: [Matrix2<T>; N],
    /// Gravitational acceleration \[m/s²\] (Table I's g).
    pub gravity: T,
}

impl<T: Real, const N: usize> ObserverSchedule<T, N> {
    /// The table of N designs (in any order; sorted by φ* here).
    #[must_use]
    pub fn from_designs(designs: &[ObserverDesign<T>; N], g: T) -> Self {
        let order = ascending_order(&core::array::from_fn(|i| designs[i].equilibrium.phi));
        Self {
            phi: order.map(|i| designs[i].equilibrium.phi),
            f: order.map(|i| designs[i].f),
            g: order.map(|i| designs[i].g),
            m: order.map(|i| designs[i].lqe.map(|l| l.m)),
            reference_rates: order.map(|i| designs[i].reference_rates),
            accel: order.map(|i| designs[i].accel),
            accel_u: order.map(|i| designs[i].accel_u),
            gravity: g,
        }
    }

    /// One design used everywhere (N copies at φ = 0, 1, ...).
    #[must_use]
    pub fn constant(design: &ObserverDesign<T>, g: T) -> Self {
        Self {
            phi: core::array::from_fn(|i| T::lit(i as f64)),
            f: [design.f; N],
            g: [design.g; N],
            m: [design.lqe.map(|l| l.m); N],
            reference_rates: [design.reference_rates; N],
            accel: [design.accel; N],
            accel_u: [design.accel_u; N],
            gravity: g,
        }
    }

    /// The table in another scalar type (f64 design → f32 firmware).
    #[must_use]
    pub fn cast<U: Real>(&self) -> ObserverSchedule<U, N> {
        let c = |v: &T| U::lit(v.to_f64());
        ObserverSchedule {
            phi: self.phi.map(|v| c(&v)),
            f: self.f.map(|m| m.map(|v| c(&v))),
            g: self.g.map(|m| m.map(|v| c(&v))),
            m: self.m.map(|ms| ms.map(|m| m.map(|v| c(&v)))),
            reference_rates: self.reference_rates.map(|m| m.map(|v| c(&v))),
            accel: self.accel.map(|m| m.map(|v| c(&v))),
            accel_u: self.accel_u.map(|m| m.map(|v| c(&v))),
            gravity: c(&self.gravity),
        }
    }
}

/// The gain-scheduled Kalman filter (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observer<T: Real, const N: usize> {
    table: ObserverSchedule<T, N>,
    /// Prior (before `correct`) or posterior (after it) of z = (x̃, d).
    z: SVector<T, NZ>,
    initialised: bool,
    /// Interpolation bracket of the last `correct` (or `anchor`), reused by `predict`.
    at: (usize, usize, T),
    /// u* of the last `correct`'s (or `anchor`'s) reference.
    u_star: Input<T>,
    /// Consecutive steps with a missing row.
    missing: u32,
    /// The command applied over the last period (what the accelerometer sample felt).
    u_prev: Input<T>,
    /// Reference rates (φ̇*, α̇*, θ̇*) of the last `correct` (or `anchor`).
    rates_ref: nalgebra::Vector3<T>,
    /// (θ*, sin θ*, cos θ*) of the last rotation (recomputed only when θ* changes).
    trig: (T, T, T),
}

impl<T: Real, const N: usize> Observer<T, N> {
    /// A filter that initializes from its first good measurement.
    #[must_use]
    pub fn new(table: ObserverSchedule<T, N>) -> Self {
        Self { table, z: SVector::zeros(), initialised: false, at: (0, 0, T::zero()), u_star: Input::zeros(), missing: 0, u_prev: Input::zeros(), rates_ref: nalgebra::Vector3::zeros(), trig: (T::zero(), T::zero(), T::one()) }
    }

    /// The tables.
    #[must_use]
    pub fn schedule(&self) -> &ObserverSchedule<T, N> {
        &self.table
    }

    /// Forgets the state; the next good measurement initializes it.
    pub fn reset(&mut self) {
        self.z = SVector::zeros();
        self.initialised = false;
        self.missing = 0;
    }

    /// Takes `x` as the estimate (relative to `reference`: this instant's, the one the next
    /// `predict` steps from) with no friction
    /// estimate, and goes on from there: a state known from elsewhere, e.g. the pose two
    /// contacts held ([`crate::Law::anchor`]), or another filter's last estimate
    /// ([`crate::estimator::PerSupport`]). The next [`Observer::predict`] is from here.
    pub fn anchor(&mut self, x: &State<T>, reference: &Reference<T>) {
        if !(x.iter().all(|v| v.finite()) && reference.is_finite()) {
            return;
        }
        self.z = SVector::zeros();
        self.z.fixed_rows_mut::<6>(0).copy_from(&(x - reference.x));
        self.initialised = true;
        // What `predict` takes from the instant's reference (the same values as this instant's
        // `correct` set, when there was one with this reference).
        self.at = bracket(&self.table.phi, reference.x[0]);
        self.u_star = reference.u;
        self.rates_ref = reference.x.fixed_rows::<3>(3).into_owned();
    }

    /// Step 1 (module docs): corrects the prediction with the measurement of this instant.
    pub fn correct(&mut self, y: &Measurement<T>, reference: &Reference<T>) -> Estimate<T> {
        let mode = y.mode();
        let mut faults = ObserverFaults::default();
        let mut innovation = SVector::<T, NY>::zeros();
        if !reference.is_finite() || N == 0 {
            self.reset();
            faults.non_finite_reference = true;
            faults.not_initialised = true;
            return Estimate { x: reference.x, friction: Vector2::zeros(), innovation, mode, faults };
        }
        self.at = bracket(&self.table.phi, reference.x[0]);
        self.u_star = reference.u;
        self.rates_ref = reference.x.fixed_rows::<3>(3).into_owned();
        let finite = y.rows_finite();
        if finite.iter().all(|ok| *ok) {
            self.missing = 0;
        } else {
            faults.missing_measurement = true;
            self.missing = self.missing.saturating_add(1);
            faults.measurement_lost = self.missing > MAX_MISSING_STEPS;
        }
        if !self.initialised {
            if finite.iter().all(|ok| *ok) {
                // From the measurement alone: θ from the accelerometer's gravity direction, α
                // and φ by the encoder sums (§IV-C-3), θ̇ from the gyro, the other rates and the
                // friction zero.
                let theta = y.accel_x.atan2(y.accel_y);
                let alpha = theta + y.chassis_angle;
                let phi = alpha + y.tread_angle;
                let x = State::new(phi, alpha, theta, T::zero(), T::zero(), y.gyro);
                self.z = SVector::zeros();
                self.z.fixed_rows_mut::<6>(0).copy_from(&(x - reference.x));
                self.initialised = true;
                let (st, ct) = reference.x[2].sin_cos_single();
                self.trig = (reference.x[2], st, ct);
            } else {
                faults.not_initialised = true;
            }
        } else {
            let (i, j, s) = self.at;
            // At a table entry (s = 0: a one-point schedule, or the ends) the tables are used in
            // place; between entries they are interpolated into these.
            let (m_lerp, h_lerp, hu_lerp);
            let (m, h, hu) = if s == T::zero() {
                (&self.table.m[i][mode.index()], &self.table.accel[i], &self.table.accel_u[i])
            } else {
                m_lerp = lerp(&self.table.m[i][mode.index()], &self.table.m[j][mode.index()], s);
                h_lerp = lerp(&self.table.accel[i], &self.table.accel[j], s);
                hu_lerp = lerp(&self.table.accel_u[i], &self.table.accel_u[j], s);
                (&m_lerp, &h_lerp, &hu_lerp)
            };
            let xr = reference.x;
            // The accelerometer reading rotated into the inertial frame with θ* (module docs of
            // observer_design), minus gravity.
            if xr[2] != self.trig.0 {
                let (st, ct) = xr[2].sin_cos_single();
                self.trig = (xr[2], st, ct);
            }
            let (_, st, ct) = self.trig;
            let f_x = -ct * y.accel_x + st * y.accel_y;
            let f_y = st * y.accel_x + ct * y.accel_y - self.table.gravity;
            // What the linear model expects besides H z: the previous command's feedthrough and
            // the reference's own rates (x* moves along the manifold).
            let rates_ref = xr.fixed_rows::<3>(3);
            let expected = hu * (self.u_prev - reference.u) + h.fixed_view::<2, 3>(0, 3) * rates_ref;
            let rates = y.rates();
            let y_dev = SVector::<T, NY>::from_column_slice(&[
                y.tread_angle - (xr[0] - xr[1]),
                y.chassis_angle - (xr[1] - xr[2]),
                y.gyro - xr[5],
                f_x - expected[0],
                f_y - expected[1],
                rates.0 - (xr[3] - xr[4]),
                rates.1 - (xr[4] - xr[5]),
            ]);
            // C z of observer_design::measurement_matrix, written out (most of C is 0 and ±1).
            let z = &self.z;
            let hz = h * z;
            let predicted = SVector::<T, NY>::from_column_slice(&[z[0] - z[1], z[1] - z[2], z[5], hz[0], hz[1], z[3] - z[4], z[4] - z[5]]);
            innovation = y_dev - predicted;
            for (row, ok) in finite.iter().enumerate() {
                if !ok {
                    innovation[row] = T::zero();
                }
            }
            if !mode.tread_stiction() {
                innovation[5] = T::zero();
            }
            if !mode.chassis_stiction() {
                innovation[6] = T::zero();
            }
            self.z += m * innovation;
        }
        if !self.z.iter().all(|v| v.finite()) {
            self.reset();
            faults.diverged = true;
        }
        let x = reference.x + self.z.fixed_rows::<6>(0);
        let friction = Vector2::new(self.z[6], self.z[7]);
        Estimate { x, friction, innovation, mode, faults }
    }

    /// Step 3 (module docs): predicts the next instant from the command applied over [t_k, t_k + h).
    pub fn predict(&mut self, u_applied: &Input<T>) {
        if !self.initialised {
            return;
        }
        let (i, j, s) = self.at;
        let (f_lerp, g_lerp, rr_lerp);
        let (f, g, rr) = if s == T::zero() {
            (&self.table.f[i], &self.table.g[i], &self.table.reference_rates[i])
        } else {
            f_lerp = lerp(&self.table.f[i], &self.table.f[j], s);
            g_lerp = lerp(&self.table.g[i], &self.table.g[j], s);
            rr_lerp = lerp(&self.table.reference_rates[i], &self.table.reference_rates[j], s);
            (&f_lerp, &g_lerp, &rr_lerp)
        };
        let u = if u_applied.iter().all(|v| v.finite()) { *u_applied } else { Input::zeros() };
        self.u_prev = u;
        let u_tilde = u - self.u_star;
        let next = f * self.z + g * u_tilde + rr * self.rates_ref;
        if next.iter().all(|v| v.finite()) {
            self.z = next;
        } else {
            self.reset();
        }
    }
}
