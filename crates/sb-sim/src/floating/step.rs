//! The step from the edge onto the top face (issue 16): the idler's move along its arc over
//! the edge cylinder and on onto the face, its law, its references and its filter.
//!
//! **The move** ([`ArcMove`]): the arc perches ([`FloorPerch::on_edge_arc`]) from ψ₀ at sprocket
//! angle φ₀ to the cylinder's top (ψ = 0) and [`ON_THE_FACE`] on, ψ = ψ₀ + (r/R)(φ − φ₀),
//! α* linear in ψ from α₀ to the face's [`ALPHA_FACE_DEG`].
//!
//! **The law** ([`ArcMove::law`], a [`HandOver`]): the paper's design at five arc perches,
//! scheduled in φ*, until the estimate's φ passes ψ = [`TOP_FROM_DEG`]; then the top law
//! ([`ArcMove::top_controller`]) over the cylinder's top and on the face. The arc perch at the
//! top and the face perch have the same B and differ only in A's φ column (rolling on the
//! cylinder, not on a flat); each one's own design is unstable on the other's linearization
//! (spectral radius 1.034–1.052), the top law, the LQR of a blend of the two, is stable on
//! both (0.99949 on the face, 0.99917–0.99918 on the arc at ψ 0–10°), so no law changes where
//! the support does. Measured (`crates/sb-sim/tests/arc_perch.rs`, the Table I robot with eq
//! 2's static normal force, ψ₀ 50°, α₀ 146°, 30 s move): ideal sensors, every move time of 20–60
//! s completes with one hand-over; drawn plants ±10 % with the law made for each one's
//! two-perch calibration 20 of 20; the modelled sensors 27 of 30 seeds
//! ([`ArcMove::filter_settings`]). The climb that ends at the run's end and goes on through it:
//! `crates/sb-sim/tests/climb_onto_face.rs`.

use sb_control::handover::{Direction, HandOver, OnSupport};
use sb_control::{Controller, ControllerSettings, DesignSettings, FrictionCompensator, GainSchedule, Observer, ObserverDesign, ObserverSchedule, ObserverSettings, Reference, Support};
use sb_model::State;

use super::FloatingPlant;
use super::floor_perch::FloorPerch;

/// α* on the top face \[deg\].
pub const ALPHA_FACE_DEG: f64 = 164.0;
/// The hand-overs' hysteresis in the estimate's φ \[rad\].
pub const HYSTERESIS: f64 = 0.005;
/// The idler's travel on the face past the cylinder's top \[m\].
pub const ON_THE_FACE: f64 = 0.03;
/// The top law's share of the face perch's model ([`ArcMove::top_controller`]).
pub const TOP_BLEND: f64 = 0.2;
/// ψ where the top law takes over from the arc law \[deg\].
pub const TOP_FROM_DEG: f64 = 10.0;

/// The move along the idler's arc from ψ = `psi0` at sprocket angle `phi0` over the cylinder's
/// top (ψ = 0) and [`ON_THE_FACE`] on, α* linear in ψ from `alpha0` to the face's, on the
/// model `plant`.
///
/// # Example
///
/// ```
/// use sb_sim::floating::{FloatingPlant, step::ArcMove};
/// let mut plant = FloatingPlant::new(sb_model::Params::switchblade());
/// plant.terrain.top_face = true;
/// let arc = ArcMove { plant, psi0: 50f64.to_radians(), alpha0: 146f64.to_radians(), phi0: 0.0 };
/// // ψ reaches 0 where the contact reaches the cylinder's top, and stays 0 on the face.
/// assert!(arc.psi_at(arc.phi_top()).abs() < 1e-12 && arc.psi_at(arc.phi_end()) == 0.0);
/// assert!((arc.alpha_at(0.0).to_degrees() - 164.0).abs() < 1e-12);
/// // The law starts on the arc's schedule, the top law after ψ = 10°.
/// let law = arc.law().unwrap();
/// assert_eq!(law.side(), sb_control::handover::Side::Before);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct ArcMove {
    /// The model's plant (the law's and the references').
    pub plant: FloatingPlant,
    /// ψ at the start \[rad\].
    pub psi0: f64,
    /// α* at the start \[rad\].
    pub alpha0: f64,
    /// φ at the start \[rad\].
    pub phi0: f64,
}

impl ArcMove {
    /// α* at ψ.
    pub fn alpha_at(&self, psi: f64) -> f64 {
        self.alpha0 + (ALPHA_FACE_DEG.to_radians() - self.alpha0) * (1.0 - psi / self.psi0)
    }

    /// ψ at sprocket angle φ (R ψ̇ = r φ̇), 0 on the face.
    pub fn psi_at(&self, phi: f64) -> f64 {
        let p = self.plant.params();
        (self.psi0 + p.r() / p.r_rho() * (phi - self.phi0)).max(0.0)
    }

    /// φ where the idler's centre is at ψ (the inverse of [`Self::psi_at`] on the arc).
    pub fn phi_at(&self, psi: f64) -> f64 {
        let p = self.plant.params();
        self.phi0 + (p.r_rho() / p.r()) * (psi - self.psi0)
    }

    /// φ where the idler's contact reaches the cylinder's top (ψ = 0).
    pub fn phi_top(&self) -> f64 {
        self.phi_at(0.0)
    }

    /// φ at the move's end, [`ON_THE_FACE`] past the top.
    pub fn phi_end(&self) -> f64 {
        self.phi_top() - ON_THE_FACE / self.plant.params().r()
    }

    /// The arc perch at φ.
    ///
    /// # Errors
    /// No balance there ([`FloorPerch::on_edge_arc`]).
    pub fn perch_at(&self, phi: f64) -> Result<FloorPerch, String> {
        let psi = self.psi_at(phi);
        FloorPerch::on_edge_arc(self.plant, self.alpha_at(psi), psi)
    }

    /// The perch on the top face (a floor perch at the cylinder's top, ρ above the edge's
    /// centre).
    ///
    /// # Errors
    /// No balance at the face's α*.
    pub fn face_perch(&self) -> Result<FloorPerch, String> {
        let p = *self.plant.params();
        FloorPerch::new(FloatingPlant::on_floor(p, p.rho()), ALPHA_FACE_DEG.to_radians())
    }

    /// The design points: five φ from the start to the top.
    fn points(&self) -> [f64; 5] {
        let (phi0, top) = (self.phi0, self.phi_top());
        core::array::from_fn(|k| phi0 + k as f64 / 4.0 * (top - phi0))
    }

    /// The controllers' settings on the arc and the face: eq (20) without its sprocket and
    /// chassis terms (a_S = 0.06 drives a tread stick–slip at the control rate near the top).
    fn settings() -> ControllerSettings<f64> {
        ControllerSettings { friction: FrictionCompensator::new(0.0, 0.04, 0.0, 0.04).unwrap(), ..ControllerSettings::default() }
    }

    /// The arc law: the paper's design at the five points, scheduled in φ*.
    ///
    /// # Errors
    /// A point without a balance or a design.
    pub fn arc_controller(&self) -> Result<Controller<f64, 5>, String> {
        let mut points = Vec::with_capacity(5);
        for phi in self.points() {
            let d = self.perch_at(phi)?.design(&DesignSettings::default()).map_err(|e| format!("the arc perch's design: {e}"))?;
            points.push((phi, d.k_paper()));
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let schedule = GainSchedule::<f64, 5> { phi: core::array::from_fn(|i| points[i].0), k: core::array::from_fn(|i| points[i].1) };
        Ok(Controller::new(schedule, Self::settings()))
    }

    /// The law across the cylinder's top: the LQR of a model blended from the arc perch at the
    /// top (ψ = 0) and the face perch, A = (1 − [`TOP_BLEND`]) A_arc + [`TOP_BLEND`] A_face (the
    /// two differ only in A's φ column, rolling on the cylinder or on a flat; B is the same),
    /// with the paper's weights, on the arc's filters. Each support's own law is unstable on the
    /// other's linearization (spectral radius 1.03–1.05); this one is stable on both
    /// (`arc_perch.rs`), so no law changes where the support does.
    ///
    /// # Errors
    /// Either perch without a balance or a linearization, or no LQR.
    pub fn top_controller(&self) -> Result<OnSupport<Controller<f64, 1>>, String> {
        let top = self.perch_at(self.phi_top())?;
        let lin_of = |f: &FloorPerch| f.linearize().ok_or_else(|| "a perch that cannot be linearized".to_string());
        let (a, b) = (lin_of(&top)?, lin_of(&self.face_perch()?)?);
        let blend = sb_control::linearize::Linearization { a: a.a * (1.0 - TOP_BLEND) + b.a * TOP_BLEND, b: a.b * (1.0 - TOP_BLEND) + b.b * TOP_BLEND };
        // The same pose and u* on both supports: recorded at the top's.
        let d = sb_control::design::design_linear(&top.equilibrium, blend, &DesignSettings::default()).map_err(|e| format!("the top law's design: {e}"))?;
        Ok(OnSupport { law: Controller::new(GainSchedule::constant(d.k_paper()), Self::settings()), support: Support::Edge })
    }

    /// The arc law until the estimate's φ passes ψ = [`TOP_FROM_DEG`], then the top law over
    /// the cylinder's top and on the face.
    ///
    /// # Errors
    /// As [`Self::arc_controller`] and [`Self::top_controller`]; a non-finite hand-over angle.
    pub fn law(&self) -> Result<HandOver<f64, Controller<f64, 5>, OnSupport<Controller<f64, 1>>>, String> {
        HandOver::new(self.arc_controller()?, self.top_controller()?, self.phi_at(TOP_FROM_DEG.to_radians()), HYSTERESIS, Direction::Decreasing).map_err(|e| e.to_string())
    }

    /// The reference at time `t` of the move from its start at `t0` lasting `move_time` \[s\]
    /// (a quintic in time, at rest at both ends).
    ///
    /// # Errors
    /// A point of the move without a balance.
    pub fn reference(&self, t: f64, t0: f64, move_time: f64) -> Result<Reference<f64>, String> {
        let smooth = |t: f64| {
            let s = ((t - t0) / move_time).clamp(0.0, 1.0);
            s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
        };
        let at = |t: f64| -> Result<(f64, sb_model::Equilibrium<f64>), String> {
            let phi = self.phi0 + (self.phi_end() - self.phi0) * smooth(t);
            Ok((phi, self.perch_at(phi)?.equilibrium))
        };
        let (phi, e) = at(t)?;
        let dt = 1e-3;
        let ((pp, ep), (pm, em)) = (at(t + dt)?, at(t - dt)?);
        let x = State::new(phi, e.alpha, e.theta, (pp - pm) / (2.0 * dt), (ep.alpha - em.alpha) / (2.0 * dt), (ep.theta - em.theta) / (2.0 * dt));
        Ok(Reference { x, u: e.u })
    }

    /// The arc's filter settings: the defaults with a tenth of their process noise (φ̈, α̈, θ̈
    /// and the friction torques' random walk). With the defaults the IMU's noise drives the arc
    /// perch off: 15 of 30 seeds complete the step, 30 of 30 with the IMU noiseless, 24 and 18
    /// with only its gyro or its accelerometer quiet; these settings 86 of 90 (seeds 1–90,
    /// `arc_perch.rs`).
    pub fn filter_settings() -> ObserverSettings {
        let d = ObserverSettings::default();
        ObserverSettings { accel_noise: 0.1 * d.accel_noise, friction_noise: 0.1 * d.friction_noise, ..d }
    }

    /// The arc perches' Kalman filters (`FloorPerch::observer_design`, [`Self::filter_settings`])
    /// at the design points, each at its φ, in ascending φ, at sample time `h` \[s\].
    ///
    /// # Errors
    /// A point without a balance or a filter.
    pub fn observer_designs(&self, h: f64) -> Result<Vec<ObserverDesign<f64>>, String> {
        let mut designs = Vec::with_capacity(5);
        for phi in self.points() {
            let mut d = self.perch_at(phi)?.observer_design(h, &Self::filter_settings()).map_err(|e| format!("the arc perch's filter: {e}"))?;
            d.equilibrium.phi = phi;
            designs.push(d);
        }
        designs.sort_by(|a, b| a.equilibrium.phi.total_cmp(&b.equilibrium.phi));
        Ok(designs)
    }

    /// The arc's Kalman filter: [`Self::observer_designs`] scheduled in φ*, at sample time `h`
    /// \[s\] (the top law runs on it too: on the face its last design, at the cylinder's top).
    ///
    /// # Errors
    /// As [`Self::observer_designs`].
    pub fn filter(&self, h: f64) -> Result<Observer<f64, 5>, String> {
        let g = self.plant.params().g();
        let designs = <[_; 5]>::try_from(self.observer_designs(h)?).map_err(|_| "five filter designs".to_string())?;
        Ok(Observer::new(ObserverSchedule::from_designs(&designs, g)))
    }
}
