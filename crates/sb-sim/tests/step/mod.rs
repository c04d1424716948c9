//! The step from the edge onto the top face (issue 16), shared by the arc tests
//! (`arc_perch.rs`) and the climb that ends in it (`climb_onto_face.rs`): the robot, the stair's
//! plant, and the move along the idler's arc with its law, references and filters.

#![allow(dead_code)] // each test binary uses its part

use sb_control::handover::{Direction, HandOver, OnSupport};
use sb_control::{Controller, ControllerSettings, DesignSettings, FrictionCompensator, GainSchedule, Observer, ObserverDesign, ObserverSchedule, ObserverSettings, Reference, Support};
use sb_model::{Params, ParamsBuilder, State};
use sb_sim::floating::FloatingPlant;
use sb_sim::floating::floor_perch::FloorPerch;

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

/// Table I with the treads' friction from eq (2)'s static normal force, as the floor perch's
/// closed-loop tests fly (the paper's m g / sin α is a law for the edge pressing the run).
pub fn static_builder() -> ParamsBuilder {
    let mut b = Params::<f64>::builder();
    b.normal_force = sb_model::params::NormalForce::Static;
    b
}

/// [`static_builder`]'s robot.
pub fn params() -> Params<f64> {
    static_builder().build().unwrap()
}

/// Draw `draw` of the design study's `DRAWN` parameters (masses, inertias, L_C, motor and
/// friction constants) of `base`, each scaled by a factor uniform in [0.9, 1.1].
pub fn drawn(base: ParamsBuilder, draw: u64) -> Params<f64> {
    let mut rng = sb_estim::sensor_model::Rng::seed(draw.wrapping_mul(0x9E37_79B9).wrapping_add(12));
    let mut b = base;
    for name in sb_sim::study::DRAWN {
        let v = b.get(name).unwrap();
        b.set(name, v * (1.0 + 0.1 * (2.0 * rng.uniform() - 1.0))).unwrap();
    }
    b.build().unwrap()
}

/// The robot `flown` as its perch calibration sees it: the model `base` with L_C and L_T moved
/// to the moments measured at rest on the edge at two perches (α 150°, w 5 and 15 cm; the
/// measurement exact).
pub fn calibrated(base: ParamsBuilder, flown: Params<f64>) -> Params<f64> {
    use sb_sim::calibration::{Perch, calibrated_two};
    let nominal = base.build().unwrap();
    let alpha = 150f64.to_radians();
    let perch = |w: f64| Perch { w, alpha, theta: sb_model::equilibrium::equilibrium_at_w(&flown, w, alpha).unwrap().theta };
    calibrated_two(&base, &nominal, perch(0.05), perch(0.15)).unwrap_or(nominal)
}

/// The stair for the step: the edge (μ_edge = 2), its top face, the floor a residential rise below.
pub fn step_plant(p: Params<f64>) -> FloatingPlant {
    let mut plant = FloatingPlant::new(p);
    plant.model.mu_edge = 2.0;
    plant.terrain.top_face = true;
    plant.terrain.floor = Some(p.rho() - 0.178);
    plant
}

/// The move along the idler's arc from ψ = `psi0` at sprocket angle `phi0` over the cylinder's
/// top (ψ = 0) and [`ON_THE_FACE`] on, α* linear in ψ from `alpha0` to the face's, on the
/// model `plant`.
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

    /// φ where the idler's contact reaches the cylinder's top.
    pub fn phi_top(&self) -> f64 {
        let p = self.plant.params();
        self.phi0 - (p.r_rho() / p.r()) * self.psi0
    }

    /// φ at the move's end, [`ON_THE_FACE`] past the top.
    pub fn phi_end(&self) -> f64 {
        self.phi_top() - ON_THE_FACE / self.plant.params().r()
    }

    /// The arc perch at φ.
    pub fn perch_at(&self, phi: f64) -> FloorPerch {
        let psi = self.psi_at(phi);
        FloorPerch::on_edge_arc(self.plant, self.alpha_at(psi), psi).unwrap()
    }

    /// The perch on the top face.
    pub fn face_perch(&self) -> FloorPerch {
        let p = *self.plant.params();
        FloorPerch::new(FloatingPlant::on_floor(p, p.rho()), ALPHA_FACE_DEG.to_radians()).unwrap()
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
    pub fn arc_controller(&self) -> Controller<f64, 5> {
        let mut points: Vec<(f64, nalgebra::SMatrix<f64, 2, 8>)> =
            self.points().iter().map(|&phi| (phi, self.perch_at(phi).design(&DesignSettings::default()).unwrap().k_paper())).collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let schedule = GainSchedule::<f64, 5> { phi: core::array::from_fn(|i| points[i].0), k: core::array::from_fn(|i| points[i].1) };
        Controller::new(schedule, Self::settings())
    }

    /// The law across the cylinder's top: the LQR of a model blended from the arc perch at the
    /// top (ψ = 0) and the face perch, A = (1 − [`TOP_BLEND`]) A_arc + [`TOP_BLEND`] A_face (the
    /// two differ only in A's φ column, rolling on the cylinder or on a flat; B is the same),
    /// with the paper's weights, on the arc's filters. Each support's own law is unstable on the
    /// other's linearization (spectral radius 1.03–1.05); this one is stable on both
    /// (`arc_perch.rs`), so no law changes where the support does.
    pub fn top_controller(&self) -> OnSupport<Controller<f64, 1>> {
        use sb_control::augment::augment;
        use sb_control::c2d::c2d;
        use sb_control::linearize::Linearization;
        use sb_control::riccati::dlqr;
        let s = DesignSettings::default();
        let (top, face) = (self.perch_at(self.phi_top()).linearize().unwrap(), self.face_perch().linearize().unwrap());
        let lin = Linearization { a: top.a * (1.0 - TOP_BLEND) + face.a * TOP_BLEND, b: top.b * (1.0 - TOP_BLEND) + face.b * TOP_BLEND };
        let (a_aug, b_aug) = augment(&lin);
        let d = c2d(&a_aug, &b_aug, &s.weights.q(), &(s.weights.r() * s.r_scale), s.h).unwrap();
        let k = dlqr(&d.f, &d.g, &d.q, &d.r, &d.n, &s.riccati).unwrap().k_paper();
        OnSupport { law: Controller::new(GainSchedule::constant(k), Self::settings()), support: Support::Edge }
    }

    /// φ where the idler's centre is at ψ.
    pub fn phi_at(&self, psi: f64) -> f64 {
        let p = self.plant.params();
        self.phi0 + (p.r_rho() / p.r()) * (psi - self.psi0)
    }

    /// The arc law until the estimate's φ passes ψ = [`TOP_FROM_DEG`], then the top law over
    /// the cylinder's top and on the face.
    pub fn law(&self) -> HandOver<f64, Controller<f64, 5>, OnSupport<Controller<f64, 1>>> {
        HandOver::new(self.arc_controller(), self.top_controller(), self.phi_at(TOP_FROM_DEG.to_radians()), HYSTERESIS, Direction::Decreasing).unwrap()
    }

    /// The reference at time `t` of the move from its start at `t0` lasting `move_time` \[s\]
    /// (a quintic in time, at rest at both ends).
    pub fn reference(&self, t: f64, t0: f64, move_time: f64) -> Reference<f64> {
        let smooth = |t: f64| {
            let s = ((t - t0) / move_time).clamp(0.0, 1.0);
            s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
        };
        let at = |t: f64| {
            let phi = self.phi0 + (self.phi_end() - self.phi0) * smooth(t);
            (phi, self.perch_at(phi).equilibrium)
        };
        let (phi, e) = at(t);
        let dt = 1e-3;
        let ((pp, ep), (pm, em)) = (at(t + dt), at(t - dt));
        let x = State::new(phi, e.alpha, e.theta, (pp - pm) / (2.0 * dt), (ep.alpha - em.alpha) / (2.0 * dt), (ep.theta - em.theta) / (2.0 * dt));
        Reference { x, u: e.u }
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
    pub fn observer_designs(&self, h: f64) -> Vec<ObserverDesign<f64>> {
        let mut designs: Vec<_> = self
            .points()
            .iter()
            .map(|&phi| {
                let mut d = self.perch_at(phi).observer_design(h, &Self::filter_settings()).unwrap();
                d.equilibrium.phi = phi;
                d
            })
            .collect();
        designs.sort_by(|a, b| a.equilibrium.phi.total_cmp(&b.equilibrium.phi));
        designs
    }

    /// The arc's Kalman filter: [`Self::observer_designs`] scheduled in φ*, at sample time `h`
    /// \[s\] (the top law runs on it too: on the face its last design, at the cylinder's top).
    pub fn filter(&self, h: f64) -> Observer<f64, 5> {
        let g = self.plant.params().g();
        Observer::new(ObserverSchedule::from_designs(&<[_; 5]>::try_from(self.observer_designs(h)).unwrap(), g))
    }
}
