//! Design of the model-based state estimator: a steady-state Kalman filter on the linearized
//! reduced model with two friction-torque states, at each scheduled equilibrium (issue 12).
//!
//! **Model.** z = (x̃, d) ∈ R⁸: the deviation x̃ = x − x* of the reduced state (§III) and the two
//! Coulomb friction torques d = (d_T, d_C) \[N·m\] of eq (3) that the linear design leaves out
//! (§III-B), entering along [`sb_model::reduced::friction_input`] (E):
//!
//! `ż = [[A, E], [0, 0]] z + [[B], [0]] ũ + w`, A, B of §III-C (consistent Jacobian),
//!
//! with w white: acceleration noise on (φ̈, α̈, θ̈) (model error) and a random walk on d (the
//! friction jumps when a relative velocity changes sign). Discretized over h with a zero-order
//! hold on ũ exactly like the controller (Van Loan, [`c2d`]); the noise covariance
//! Q_d = ∫₀ʰ e^{Aτ} W e^{Aᵀτ} dτ by the same Van Loan integral with Aᵀ.
//!
//! **Delay.** The loop samples every sensor at t_k, computes u_k from those samples and applies
//! it over [t_k, t_k + h): no sample-to-actuation delay beyond the computation (≈ 10 µs of
//! 10 ms on the M4), which is neglected. The filter therefore runs in its *current* form: the
//! prediction made at t_{k−1} is corrected with the measurement of t_k before u_k is computed
//! (gain M of [`crate::kalman`]); no delay state is needed. The paper's chain, by contrast,
//! adds lag in its filters (the 60 rad/s gyro low-pass, up to a like-edge period in the encoder
//! rates), which the LQR does not model.
//!
//! **Measurements** y ∈ R⁷ (rows of [`measurement_matrix`]):
//!
//! | row | quantity | sensor | noise σ (default) |
//! |---|---|---|---|
//! | 0 | φ − α \[rad\] | tread-shaft encoder, 5000 CPR ×4 | quantum/√12 = 9.1e-5 |
//! | 1 | α − θ \[rad\] | tread-assembly motor encoder, 360 CPR ×4 × γ_T = 30 | 4.2e-5 |
//! | 2 | θ̇ \[rad/s\] | gyro (raw, not low-passed) | 4.9e-3 (0.04 °/s/√Hz, 50 Hz) |
//! | 3, 4 | specific force − (0, g), inertial X, Y \[m/s²\] | accelerometer, rotated by θ* | 0.05 (model error; the part's own noise is 7.6e-3) |
//! | 5 | φ̇ − α̇ | like-edge rate of the tread-shaft encoder (≥ 2 edges this step), or 0 in detected stiction | 0.01 |
//! | 6 | α̇ − θ̇ | the same for the tread-assembly motor encoder | 0.01 |
//!
//! **The accelerometer is modelled, not filtered.** The paper takes atan2 of the two axes as an
//! angle "under the assumption that the body accelerations are small" and low-passes it
//! (§IV-C-1). On a climb they are not small, and an error δ common to φ, α and θ is invisible to
//! the encoders (they measure relative angles): with K's row sums ≈ 10 a common 0.02 rad costs
//! 0.2 of u₁, and the climb fails (measured: true θ with estimated everything else completes,
//! estimated common-mode angle does not). So rows 3–4 predict what the accelerometer reads:
//! rotated into the inertial frame with the reference angle θ*, the reading is
//! f̂ − (0, g) ≈ (a_X − g (θ − θ*), a_Y), a the chassis centre-of-mass acceleration
//! ([`sb_model::kinematics::chassis_acceleration`]) of the linear model's q̈; linearized
//! numerically in z and in the command of the previous step (which the accelerometer feels: the
//! command computed at t_k acts from t_k on, the sample at t_k was taken under u_{k−1}).
//!
//! Rows 5 and 6 use the encoders' timing two ways. While the detector says the relative motion
//! has stopped (sb-estim's `StictionDetector`: no edge for two periods) the row is the
//! pseudo-measurement 0 — the stiction awareness the paper's conclusion asks for. While the shaft
//! turns fast enough for at least two edges a step, the row is the paper's like-edge rate (its
//! periods all end within the step, so its lag is under one period). In between (a slow shaft,
//! whose like-edge rate would lag by up to a cycle) the row is not used. One gain is designed for
//! each of the four combinations (indexed like the plant's modes NS, T, C, TC): an inactive row
//! gets a zero row of C and unit noise, which makes its gain column exactly zero.
//!
//! **Tuning** (the defaults): the process noise is small — 1e-3 (rad/s²)²·s on the accelerations
//! and 2 N²m²/s on the friction random walk — because the model with its two friction states
//! explains the motion and the encoder angles are precise; a large acceleration noise makes the
//! filter differentiate the quantized angles, and its rate estimates then overshoot at the
//! Nyquist frequency, which the climb's stick-slip turns into a limit cycle. Measured over 20 IMU
//! seeds × encoder errors on/off with the controller fed the true state (so the estimate does not
//! act on the plant), RMS rate errors on the climb fall from (7.2, 6.1, 4.8)·10⁻³ rad/s at 10 to
//! (4.3, 2.7, 2.6)·10⁻³ at 10⁻³; in closed loop climbs complete 40/40 at 10⁻³ against 0/40 at
//! ≥ 0.1 (`examples/estimator_table.rs` in sb-sim prints the table of the README).

use crate::augment::AugA;
use crate::c2d::c2d;
use crate::error::DesignError;
use crate::kalman::{Lqe, dlqe};
use crate::linearize::{Jacobian, linearize};
use crate::riccati::{RiccatiSettings, spectral_radius};
use nalgebra::{ComplexField, Matrix2, SMatrix, SVector};
use sb_model::friction::FrictionLaw;
use sb_model::kinematics::chassis_acceleration;
use sb_model::reduced::{friction_input, full_state, reduced_dynamics};
use sb_model::{Coords, Equilibrium, Mode, Params, Real};

/// Number of estimator states: x̃ (6) and the two friction torques.
pub const NZ: usize = 8;
/// Number of measurement rows (see the module docs).
pub const NY: usize = 7;

/// Measurement noise (standard deviations) and process noise (spectral densities) of the
/// filter. `Default` is the modelled robot's (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverSettings {
    /// σ of the tread-shaft encoder angle φ − α \[rad\].
    pub tread_angle_sigma: f64,
    /// σ of the tread-assembly motor encoder angle α − θ \[rad\].
    pub chassis_angle_sigma: f64,
    /// σ of one gyro sample \[rad/s\].
    pub gyro_sigma: f64,
    /// σ of each accelerometer row, the part's noise plus the linear model's error \[m/s²\].
    pub accel_sigma: f64,
    /// σ of the relative-rate rows 5 and 6: a like-edge rate, or zero in detected stiction
    /// \[rad/s\].
    pub rate_sigma: f64,
    /// White acceleration noise density on φ̈, α̈, θ̈ \[(rad/s²)²·s\].
    pub accel_noise: f64,
    /// Random-walk density of the friction torques \[N²·m²/s\].
    pub friction_noise: f64,
    /// Riccati solver settings.
    pub riccati: RiccatiSettings,
}

/// σ of a quantizer of `counts_per_rev` counts per revolution: (2π/counts)/√12 \[rad\].
#[must_use]
pub fn quantization_sigma(counts_per_rev: f64) -> f64 {
    core::f64::consts::TAU / counts_per_rev / 12f64.sqrt()
}

impl Default for ObserverSettings {
    fn default() -> Self {
        Self {
            tread_angle_sigma: quantization_sigma(4.0 * 5000.0),
            chassis_angle_sigma: quantization_sigma(4.0 * 360.0 * 30.0),
            gyro_sigma: 0.04f64.to_radians() * 50f64.sqrt(),
            accel_sigma: 0.05,
            rate_sigma: 0.01,
            accel_noise: 1e-3,
            friction_noise: 2.0,
            riccati: RiccatiSettings::default(),
        }
    }
}

impl ObserverSettings {
    fn is_valid(&self) -> bool {
        [
            self.tread_angle_sigma,
            self.chassis_angle_sigma,
            self.gyro_sigma,
            self.accel_sigma,
            self.rate_sigma,
            self.accel_noise,
            self.friction_noise,
        ]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
    }
}

/// The measurement matrix of all seven rows (module docs) on z = (x̃, d), with the
/// accelerometer rows 3–4 given (they depend on the design point).
#[must_use]
pub fn measurement_matrix<T: Real>(accel: &SMatrix<T, 2, NZ>) -> SMatrix<T, NY, NZ> {
    let mut c = SMatrix::<T, NY, NZ>::zeros();
    let (o, m) = (T::one(), -T::one());
    c[(0, 0)] = o;
    c[(0, 1)] = m;
    c[(1, 1)] = o;
    c[(1, 2)] = m;
    c[(2, 5)] = o;
    c.fixed_view_mut::<2, NZ>(3, 0).copy_from(accel);
    c[(5, 3)] = o;
    c[(5, 4)] = m;
    c[(6, 4)] = o;
    c[(6, 5)] = m;
    c
}

/// The accelerometer rows at an equilibrium: y_a = H z + H_u ũ (module docs), by central
/// differences of the nonlinear output (step 1e-6; the output is smooth there). `None` where the
/// model cannot be evaluated.
#[must_use]
pub fn accelerometer_rows(p: &Params<f64>, eq: &Equilibrium<f64>) -> Option<(SMatrix<f64, 2, NZ>, Matrix2<f64>)> {
    let x0 = eq.state();
    let y = |dx: &SVector<f64, 10>| -> Option<nalgebra::Vector2<f64>> {
        let mut x = x0;
        for j in 0..6 {
            x[j] += dx[j];
        }
        let u = eq.u + nalgebra::Vector2::new(dx[6], dx[7]);
        let d = nalgebra::Vector2::new(dx[8], dx[9]);
        let r = reduced_dynamics(p, &x, FrictionLaw::Off)?;
        let xdot = r.f_l + r.gamma * u + friction_input(p, &x)? * d;
        let (q, qd) = full_state(p, &x);
        let qdd = Coords::new(-p.r() * xdot[3] + p.r_rho() * xdot[4], xdot[3], xdot[4], xdot[5]);
        let a = chassis_acceleration(p, &q, &qd, &qdd);
        Some(nalgebra::Vector2::new(a.x - p.g() * (x[2] - x0[2]), a.y))
    };
    accelerometer_rows_of(y)
}

/// (H, H_u) of [`accelerometer_rows`] for any model's reading `y`(δx̃, δũ, d) (10 entries:
/// the state's 6, the command's 2, the friction torques' 2), by central differences of step
/// 1e-6 about zero. What the edge model's rows and the floor perch's (sb-sim) share.
#[must_use]
pub fn accelerometer_rows_of(y: impl Fn(&SVector<f64, 10>) -> Option<nalgebra::Vector2<f64>>) -> Option<(SMatrix<f64, 2, NZ>, Matrix2<f64>)> {
    let delta = 1e-6;
    let mut jac = SMatrix::<f64, 2, 10>::zeros();
    for j in 0..10 {
        let mut plus = SVector::<f64, 10>::zeros();
        plus[j] = delta;
        let d = (y(&plus)? - y(&(-plus))?) / (2.0 * delta);
        jac.set_column(j, &d);
    }
    let mut h = SMatrix::<f64, 2, NZ>::zeros();
    h.fixed_view_mut::<2, 6>(0, 0).copy_from(&jac.fixed_view::<2, 6>(0, 0));
    h.fixed_view_mut::<2, 2>(0, 6).copy_from(&jac.fixed_view::<2, 2>(0, 8));
    let hu: Matrix2<f64> = jac.fixed_view::<2, 2>(0, 6).into_owned();
    (h.iter().chain(hu.iter()).all(|v| v.is_finite())).then_some((h, hu))
}

/// Which measurement rows a mode uses: 0–4 always, 5 with tread stiction, 6 with chassis
/// stiction.
#[must_use]
pub fn active_rows(mode: Mode) -> [bool; NY] {
    [true, true, true, true, true, mode.tread_stiction(), mode.chassis_stiction()]
}


/// The estimator at one equilibrium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverDesign<T: Real> {
    /// The equilibrium designed at.
    pub equilibrium: Equilibrium<T>,
    /// Discrete transition matrix of z over h (8×8).
    pub f: AugA<T>,
    /// Discrete input matrix of z for ũ over h (8×2).
    pub g: SMatrix<T, NZ, 2>,
    /// Discrete process-noise covariance (8×8).
    pub q: AugA<T>,
    /// Discrete effect of the reference's own rates over h (8×3): the manifold trajectory is not
    /// an equilibrium (back-EMF and damping at φ̇*, θ̇*), so z⁻ ← F z + G ũ + R ẋ*_rates.
    pub reference_rates: SMatrix<T, NZ, 3>,
    /// Accelerometer rows H of C (2×8).
    pub accel: SMatrix<T, 2, NZ>,
    /// Accelerometer feedthrough H_u of the previous step's ũ (2×2).
    pub accel_u: Matrix2<T>,
    /// Kalman designs for the modes NS, T, C, TC (in [`Mode::index`] order).
    pub lqe: [Lqe<T, NZ, NY>; 4],
    /// Spectral radius of the estimator error dynamics F − L C for each mode.
    pub spectral_radius: [T; 4],
}

/// Designs the filter at `eq` with sample time `h`.
///
/// # Errors
/// [`DesignError::InvalidSetting`] for non-positive noise or h; [`DesignError::Singular`] if the
/// model cannot be linearized there; the Riccati errors of [`dlqe`].
pub fn observer_design(
    p: &Params<f64>,
    eq: &Equilibrium<f64>,
    h: f64,
    settings: &ObserverSettings,
) -> Result<ObserverDesign<f64>, DesignError> {
    let lin = linearize(p, eq, Jacobian::Consistent).ok_or(DesignError::Singular)?;
    let e = friction_input(p, &eq.state()).ok_or(DesignError::Singular)?;
    let accel = accelerometer_rows(p, eq).ok_or(DesignError::Singular)?;
    observer_from_model(eq, &lin, &e, accel, h, settings)
}

/// The friction input E from the input matrix B of a linearization: eq (3)'s tread torque acts
/// along (φ, α) = (−1, 1), which is u₁/σ_S − u₂/σ_T of eq (4)'s B (τ₁ on (φ, θ) = (−1, 1), τ₂ on
/// (α, θ) = (−1, 1)), and the chassis torque along (α, θ) = (−1, 1) is u₂/σ_T: E = B S with
/// S = [[1/σ_S, 0], [−1/σ_T, 1/σ_T]]. For any model whose torques enter through eq (4), e.g. the
/// floor perch's, whose friction directions are the same joints'.
#[must_use]
pub fn friction_from_input(
    p: &Params<f64>,
    b: &nalgebra::Matrix6x2<f64>,
) -> nalgebra::Matrix6x2<f64> {
    b * friction_per_command(p)
}

/// S of [`friction_from_input`]: the commands that make eq (3)'s two friction torques of 1 N·m.
#[must_use]
pub fn friction_per_command(p: &Params<f64>) -> Matrix2<f64> {
    Matrix2::new(
        1.0 / p.sigma_s(),
        0.0,
        -1.0 / p.sigma_t(),
        1.0 / p.sigma_t(),
    )
}

/// The filter of [`observer_design`] for any linear model at `eq`: A, B (§III-C), the friction
/// input E (8-state model of the module docs) and the accelerometer rows (H, H_u). What the edge
/// model's [`observer_design`] and the floor perch's (sb-sim) share.
///
/// # Errors
/// As [`observer_design`].
pub fn observer_from_model(
    eq: &Equilibrium<f64>,
    lin: &crate::linearize::Linearization<f64>,
    e: &nalgebra::Matrix6x2<f64>,
    (accel, accel_u): (SMatrix<f64, 2, NZ>, Matrix2<f64>),
    h: f64,
    settings: &ObserverSettings,
) -> Result<ObserverDesign<f64>, DesignError> {
    if !settings.is_valid() {
        return Err(DesignError::InvalidSetting { what: "observer noise levels must be positive and finite" });
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(DesignError::InvalidSetting { what: "sample time h must be positive and finite" });
    }
    let mut a = AugA::<f64>::zeros();
    a.fixed_view_mut::<6, 6>(0, 0).copy_from(&lin.a);
    a.fixed_view_mut::<6, 2>(0, 6).copy_from(e);
    let mut b = SMatrix::<f64, NZ, 2>::zeros();
    b.fixed_view_mut::<6, 2>(0, 0).copy_from(&lin.b);
    let noise = SVector::<f64, NZ>::from_column_slice(&[
        0.0,
        0.0,
        0.0,
        settings.accel_noise,
        settings.accel_noise,
        settings.accel_noise,
        settings.friction_noise,
        settings.friction_noise,
    ]);
    let w = AugA::from_diagonal(&noise);
    let disc = c2d(&a, &b, &AugA::zeros(), &Matrix2::identity(), h).ok_or(DesignError::Singular)?;
    // d/dt x̃ = A x̃ + B ũ + E d + (A (x* − x_eq) − ẋ*): with x* − x_eq = (0, rates*) and the
    // position rows of A the identity on the rates, the forcing is (0, A_low rates*, 0) (ẍ* of the
    // smooth time law is neglected). Over h with the rates held: R = ∫₀ʰ e^{Aτ} dτ [0; A_low; 0],
    // the top-right block of exp([[A, Bᵣ], [0, 0]] h).
    let mut big = SMatrix::<f64, 11, 11>::zeros();
    big.fixed_view_mut::<NZ, NZ>(0, 0).copy_from(&a);
    big.fixed_view_mut::<3, 3>(3, NZ).copy_from(&lin.a.fixed_view::<3, 3>(3, 3));
    let reference_rates: SMatrix<f64, NZ, 3> =
        crate::expm::expm(&(big * h)).ok_or(DesignError::Singular)?.fixed_view::<NZ, 3>(0, NZ).into_owned();
    // ∫ e^{Aτ} W e^{Aᵀτ} dτ is c2d's weight integral for Aᵀ.
    let q = c2d(&a.transpose(), &SMatrix::zeros(), &w, &Matrix2::identity(), h).ok_or(DesignError::Singular)?.q;
    let sig = [
        settings.tread_angle_sigma,
        settings.chassis_angle_sigma,
        settings.gyro_sigma,
        settings.accel_sigma,
        settings.accel_sigma,
        settings.rate_sigma,
        settings.rate_sigma,
    ];
    let c_all = measurement_matrix::<f64>(&accel);
    let design_mode = |mode: Mode| -> Result<(Lqe<f64, NZ, NY>, f64), DesignError> {
        let rows = active_rows(mode);
        let mut c = c_all;
        let mut rn = SMatrix::<f64, NY, NY>::identity();
        for i in 0..NY {
            if rows[i] {
                rn[(i, i)] = sig[i] * sig[i];
            } else {
                c.row_mut(i).fill(0.0);
            }
        }
        let lqe = dlqe(&disc.f, &AugA::identity(), &c, &q, &rn, &settings.riccati)?;
        let rho = spectral_radius(&(disc.f - lqe.l * c)).ok_or(DesignError::Singular)?;
        Ok((lqe, rho))
    };
    let [d0, d1, d2, d3] = Mode::ALL;
    let designs = [design_mode(d0)?, design_mode(d1)?, design_mode(d2)?, design_mode(d3)?];
    let lqe = designs.map(|(l, _)| l);
    let spectral_radius = designs.map(|(_, rho)| rho);
    Ok(ObserverDesign {
        equilibrium: *eq,
        f: disc.f,
        g: disc.g,
        q,
        reference_rates,
        accel,
        accel_u,
        lqe,
        spectral_radius,
    })
}

/// Spectral radius of the linear closed loop plant + this estimator (mode NS gain) + the
/// controller `k_paper` (ũ = K x̄, paper sign) at one scheduled point, exactly as the runtime
/// runs it: x_{k+1} = F_p x_k + G_p ũ_k; the filter corrects with y_k = C x_k and predicts with
/// ũ_k; ξ_{k+1} = ξ_k + h C_ξ x̂_k (the controller integrates the estimate). State
/// (x̃, ξ, z⁻) ∈ R¹⁶; the loop is stable iff the result is < 1. (The friction torques are zero in
/// the linear plant; the accelerometer's feedthrough of ũ_{k−1} is in both the plant's output and
/// the filter's prediction, so it cancels from the innovation and is left out.)
///
/// # Errors
/// [`DesignError::Singular`] if the eigenvalue iteration fails.
pub fn output_feedback_radius(obs: &ObserverDesign<f64>, k_paper: &SMatrix<f64, 2, 8>, h: f64) -> Result<f64, DesignError> {
    let fp: SMatrix<f64, 6, 6> = obs.f.fixed_view::<6, 6>(0, 0).into_owned();
    let gp: SMatrix<f64, 6, 2> = obs.g.fixed_view::<6, 2>(0, 0).into_owned();
    let c = measurement_matrix::<f64>(&obs.accel);
    let cx: SMatrix<f64, NY, 6> = c.fixed_view::<NY, 6>(0, 0).into_owned();
    let m = obs.lqe[Mode::NoSlip.index()].m;
    let mz = AugA::<f64>::identity() - m * c; // z = mz z⁻ + mx x
    let mx = m * cx;
    let sel = SMatrix::<f64, 6, NZ>::identity(); // x̂ = sel z
    let kx: SMatrix<f64, 2, 6> = k_paper.fixed_view::<2, 6>(0, 0).into_owned();
    let kxi: SMatrix<f64, 2, 2> = k_paper.fixed_view::<2, 2>(0, 6).into_owned();
    let c_xi = crate::augment::integral_output::<f64>();
    // ũ = ux x + uxi ξ + uz z⁻
    let ux = kx * sel * mx;
    let uz = kx * sel * mz;
    let mut big = SMatrix::<f64, 16, 16>::zeros();
    big.fixed_view_mut::<6, 6>(0, 0).copy_from(&(fp + gp * ux));
    big.fixed_view_mut::<6, 2>(0, 6).copy_from(&(gp * kxi));
    big.fixed_view_mut::<6, 8>(0, 8).copy_from(&(gp * uz));
    big.fixed_view_mut::<2, 6>(6, 0).copy_from(&(c_xi * sel * mx * h));
    big.fixed_view_mut::<2, 2>(6, 6).copy_from(&Matrix2::identity());
    big.fixed_view_mut::<2, 8>(6, 8).copy_from(&(c_xi * sel * mz * h));
    big.fixed_view_mut::<8, 6>(8, 0).copy_from(&(obs.f * mx + obs.g * ux));
    big.fixed_view_mut::<8, 2>(8, 6).copy_from(&(obs.g * kxi));
    big.fixed_view_mut::<8, 8>(8, 8).copy_from(&(obs.f * mz + obs.g * uz));
    spectral_radius(&big).ok_or(DesignError::Singular)
}
