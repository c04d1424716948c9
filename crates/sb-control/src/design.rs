//! The whole design path at one equilibrium: linearize (§III-C), augment (eq 21), discretize with
//! discretized weights (§III-E), solve the discrete LQR (§III-D/E).

use crate::augment::{AugA, AugB, augment};
use crate::bryson::Bryson;
use crate::c2d::{Discrete, c2d};
use crate::error::DesignError;
use crate::linearize::{Jacobian, Linearization, linearize};
use crate::riccati::{Lqr, RiccatiSettings, dare_residual, dlqr, spectral_radius};
use nalgebra::SMatrix;
use sb_model::{Equilibrium, Params, Real};

/// Control sample time of the paper, h = 0.01 s (§III-E).
pub const SAMPLE_TIME: f64 = 0.01;

/// Everything a design takes besides the model and the equilibrium. `Default` is the paper's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignSettings<T: Real> {
    /// Sample time h \[s\] (default 0.01).
    pub h: T,
    /// Bryson excursions for Q_C, R_C (default §III-D).
    pub weights: Bryson<T>,
    /// Multiplier on R_C (default 1; the gain schedule's norm rule adjusts it).
    pub r_scale: T,
    /// Jacobian variant (default consistent).
    pub jacobian: Jacobian,
    /// Riccati solver settings (default doubling, tol 1e-12).
    pub riccati: RiccatiSettings,
}

impl<T: Real> Default for DesignSettings<T> {
    fn default() -> Self {
        Self {
            h: T::lit(SAMPLE_TIME),
            weights: Bryson::default(),
            r_scale: T::one(),
            jacobian: Jacobian::Consistent,
            riccati: RiccatiSettings::default(),
        }
    }
}

/// A design and everything that produced it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design<T: Real> {
    /// The equilibrium designed at.
    pub equilibrium: Equilibrium<T>,
    /// A, B of §III-C.
    pub linear: Linearization<T>,
    /// 𝒜 of eq (21).
    pub a_aug: AugA<T>,
    /// ℬ of eq (21).
    pub b_aug: AugB<T>,
    /// Q_C used (after `r_scale`, R_C is `rc`).
    pub qc: AugA<T>,
    /// R_C used.
    pub rc: nalgebra::Matrix2<T>,
    /// F, G, Q_D, R_D, N_D of §III-E.
    pub discrete: Discrete<T>,
    /// The LQR solution (K for u = −Kx, P, iterations).
    pub lqr: Lqr<T, 8, 2>,
    /// Spectral radius of F − G K (must be < 1).
    pub spectral_radius: T,
    /// Relative DARE residual of P.
    pub dare_residual: T,
}

impl<T: Real> Design<T> {
    /// The paper's gain for ũ = K x̄ (the negative of python-control's).
    #[must_use]
    pub fn k_paper(&self) -> SMatrix<T, 2, 8> {
        self.lqr.k_paper()
    }
}

/// Runs the design path at `eq`.
///
/// # Errors
/// [`DesignError::InvalidSetting`] for bad weights or h; [`DesignError::Singular`] if the model
/// cannot be linearized there; the Riccati errors of [`dlqr`].
///
/// # Example
/// The paper's design at the horizontal equilibrium, and the 100 Hz step that uses it: a
/// pitched chassis gets a bounded command, a NaN estimate the safe zero command.
/// ```
/// use sb_control::{Controller, ControllerSettings, DesignSettings, GainSchedule, Reference, design};
/// use sb_model::{Input, Params, State, horizontal_equilibrium};
/// let p = Params::<f64>::switchblade();
/// let e = horizontal_equilibrium(&p).unwrap();
/// let d = design(&p, &e, &DesignSettings::default()).unwrap();
/// assert!(d.spectral_radius < 1.0); // the closed loop of the linear model is stable
/// let mut controller = Controller::new(GainSchedule::<f64, 1>::constant(d.k_paper()), ControllerSettings::default());
/// let r = Reference::from(e);
/// let mut x = r.x;
/// x[2] += 0.05; // the chassis pitched 0.05 rad
/// for _ in 0..10 {
///     let cmd = controller.step(&x, &r);
///     assert!(cmd.u.amax() <= 1.0 && !cmd.faults.safe_stop());
/// }
/// let cmd = controller.step(&State::repeat(f64::NAN), &r);
/// assert!(cmd.faults.safe_stop() && cmd.u == Input::zeros());
/// ```
pub fn design<T: Real>(p: &Params<T>, eq: &Equilibrium<T>, settings: &DesignSettings<T>) -> Result<Design<T>, DesignError> {
    validate(settings)?;
    let linear = linearize(p, eq, settings.jacobian).ok_or(DesignError::Singular)?;
    from_linear(eq, linear, settings)
}

/// The design path from a linearization (A, B) made elsewhere (a floating-base perch's, a
/// blend of two supports'), recorded at `eq`: the integral states of eq (21), c2d with
/// discretized weights, the discrete LQR; what [`design`] does after linearizing the edge
/// model.
///
/// # Errors
/// [`DesignError::InvalidSetting`] for bad weights or h; [`DesignError::Singular`] if it cannot
/// be discretized; the Riccati errors of [`dlqr`].
pub fn design_linear<T: Real>(eq: &Equilibrium<T>, linear: Linearization<T>, settings: &DesignSettings<T>) -> Result<Design<T>, DesignError> {
    validate(settings)?;
    from_linear(eq, linear, settings)
}

/// The path after the linearization, the settings checked.
fn from_linear<T: Real>(eq: &Equilibrium<T>, linear: Linearization<T>, settings: &DesignSettings<T>) -> Result<Design<T>, DesignError> {
    let (a_aug, b_aug) = augment(&linear);
    let qc = settings.weights.q();
    let rc = settings.weights.r() * settings.r_scale;
    let discrete = c2d(&a_aug, &b_aug, &qc, &rc, settings.h).ok_or(DesignError::Singular)?;
    let lqr = dlqr(&discrete.f, &discrete.g, &discrete.q, &discrete.r, &discrete.n, &settings.riccati)?;
    let closed = discrete.f - discrete.g * lqr.k;
    let spectral_radius = spectral_radius(&closed).ok_or(DesignError::Singular)?;
    let dare_residual = dare_residual(&discrete.f, &discrete.g, &discrete.q, &discrete.r, &discrete.n, &lqr.p);
    Ok(Design { equilibrium: *eq, linear, a_aug, b_aug, qc, rc, discrete, lqr, spectral_radius, dare_residual })
}

fn validate<T: Real>(settings: &DesignSettings<T>) -> Result<(), DesignError> {
    if !settings.weights.is_valid() {
        return Err(DesignError::InvalidSetting { what: "Bryson excursions must be positive and finite" });
    }
    if !(settings.r_scale.finite() && settings.r_scale > T::zero()) {
        return Err(DesignError::InvalidSetting { what: "R scale must be positive and finite" });
    }
    if !(settings.h.finite() && settings.h > T::zero()) {
        return Err(DesignError::InvalidSetting { what: "sample time h must be positive and finite" });
    }
    Ok(())
}
