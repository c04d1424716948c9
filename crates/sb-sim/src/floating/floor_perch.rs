//! Perched on the floor (issue 16, the sequence's first phase): the robot balanced on the idler
//! at the far end of its tread assemblies, the belt rolling on the floor, as §I describes the
//! approach to the first step.
//!
//! **Coordinates.** With the idler rolling on the floor at height h, the floating base keeps
//! three degrees of freedom, the edge model's reduced state x = (φ, α, θ, φ̇, α̇, θ̇): the gap
//! y + ℓ cos α − r − h = 0 and the rolling ẋ + ℓ cos α α̇ − r φ̇ = 0 give
//! x_S = r φ − ℓ sin α (up to a constant), y_S = h + r − ℓ cos α ([`floor_state`]).
//!
//! **Balance.** At rest the floor's force passes through the total centre of mass, which must
//! stand over the idler's contact, ℓ sin α ahead of the sprocket axis:
//! m_T L_T sin α + m_C L_C sin θ = m ℓ sin α, so sin θ* = (m ℓ − m_T L_T) sin α* / (m_C L_C)
//! (the chassis up, θ* ∈ (−90°, 90°)). For Table I that needs |sin α*| ≤ 0.38: the assemblies
//! steep, the idler below the sprocket (α* ≥ 158°). u* holds the joints there; it is solved from
//! the floating plant (z̈ = 0, two torques for three angles, consistent only at θ*:
//! [`FloorPerch::residual`]).
//!
//! **On the edge's arc** ([`FloorPerch::on_edge_arc`]: the top-face transition's middle
//! phase). The same balance on the idler where it rolls over the edge cylinder instead of a
//! face: its centre c = e + R (sin ψ, cos ψ) at angle ψ from the edge's vertical (R = r + ρ,
//! clockwise positive, toward the riser), the rolling R ψ̇ = r φ̇ (the rim's contact point
//! still: ċ + φ̇ r (u_y, −u_x) = 0 with u = −(sin ψ, cos ψ)), so ψ = ψ* + (r/R) φ with φ* = 0
//! ([`arc_state`]). The contact point c + r u is r sin ψ behind the idler's lowest point, so
//! the centre of mass must stand there: sin θ* = (m (ℓ sin α* − r sin ψ*) − m_T L_T sin α*)
//! / (m_C L_C), and at rest the stair's force is vertical, m g, its friction tan ψ* times its
//! normal part (the statics of the step onto the top face: μ_edge ≥ tan ψ). At ψ = 0 it is the
//! perch on the top face (the face tangent to the cylinder's top); at the run's end
//! (ψ = α − π/2) the edge model's balance at w = ℓ.
//!
//! **Design.** The paper's path (§III-C–E) at that equilibrium: A, B by central differences of
//! the floating plant in x (Richardson-extrapolated, as `sb_control::linearize`), the integral
//! states of eq (21), c2d with discretized weights, the discrete LQR, the paper's Bryson
//! weights. The joints are free in the linearization (mode NS, friction compensated), as in
//! the paper's.

use nalgebra::{Matrix2, Matrix6, Matrix6x2, SMatrix, SVector, Vector2};
use sb_control::linearize::Linearization;
use sb_control::observer_design::{NZ, friction_from_input, observer_from_model};
use sb_control::{Design, DesignError, DesignSettings, ObserverDesign, ObserverSettings};
use sb_model::floating_base::FbCoords;
use sb_model::{Equilibrium, Input, Mode, Params, State};

use super::plant::{EDGE, FbContacts, FloatingPlant, POINTS, Touch};
use sb_model::edge_contact::BeltPart;
use crate::plant::Contacts;

/// Index of the idler's floor contact.
pub const IDLER: usize = 2;

/// The floating state of reduced state `x` perched on the floor at height `h`.
#[must_use]
pub fn floor_state(p: &Params<f64>, h: f64, x: &State<f64>) -> (FbCoords<f64>, FbCoords<f64>) {
    let (phi, alpha, theta) = (x[0], x[1], x[2]);
    let (phid, alphad, thetad) = (x[3], x[4], x[5]);
    let (sa, ca) = alpha.sin_cos();
    let (l, r) = (p.tread_length(), p.r());
    let z = FbCoords::new(r * phi - l * sa, h + r - l * ca, alpha, phi, theta);
    let zd = FbCoords::new(r * phid - l * ca * alphad, l * sa * alphad, alphad, phid, thetad);
    (z, zd)
}

/// The floating state of reduced state `x` perched on the idler's arc over the edge centred at
/// `edge`, the idler's centre at angle ψ = `psi` + (r/R) φ from the edge's vertical (module docs).
#[must_use]
pub fn arc_state(p: &Params<f64>, edge: (f64, f64), psi: f64, x: &State<f64>) -> (FbCoords<f64>, FbCoords<f64>) {
    let (phi, alpha, theta) = (x[0], x[1], x[2]);
    let (phid, alphad, thetad) = (x[3], x[4], x[5]);
    let (sa, ca) = alpha.sin_cos();
    let (l, r, big_r) = (p.tread_length(), p.r(), p.r_rho());
    let (sp, cp) = (psi + r / big_r * phi).sin_cos();
    let z = FbCoords::new(edge.0 + big_r * sp - l * sa, edge.1 + big_r * cp - l * ca, alpha, phi, theta);
    let zd = FbCoords::new(r * phid * cp - l * ca * alphad, -r * phid * sp + l * sa * alphad, alphad, phid, thetad);
    (z, zd)
}

/// What the idler is perched on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Support {
    /// The floor (the plant's terrain's).
    Floor,
    /// The belt's arc on the idler rolling over the edge cylinder, its centre at angle `psi`
    /// \[rad\] from the edge's vertical at φ = 0 (module docs).
    EdgeArc {
        /// ψ* \[rad\].
        psi: f64,
    },
}

/// Perched on the idler's arc over the edge (rolling), joints as given.
#[must_use]
pub fn arc_contacts(joints: Contacts) -> FbContacts {
    let mut c = FbContacts::new(joints, [Touch::Open; POINTS]);
    c.touch[EDGE] = Touch::Rolling;
    c.edge_part = BeltPart::Idler;
    c
}

/// Perched on the idler, joints free (mode NS, no Coulomb friction: the linearization's).
#[must_use]
pub fn perched_contacts(joints: Contacts) -> FbContacts {
    let mut touch = [Touch::Open; POINTS];
    touch[IDLER] = Touch::Rolling;
    FbContacts::new(joints, touch)
}

fn free_joints() -> Contacts {
    Contacts { mode: Mode::NoSlip, tread_slip: 0.0, chassis_slip: 0.0, impact_loss: 0.0 }
}

/// A balance perched on the idler, on the floor or on its arc over the edge: the equilibrium,
/// the plant it holds on and the support.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloorPerch {
    /// The floating plant (its terrain's floor is the one perched on).
    pub plant: FloatingPlant,
    /// x* = (0, α*, θ*, 0, 0, 0) and u*, as an [`Equilibrium`] (its w is 0, unused: the
    /// support, not an edge's run, holds the idler).
    pub equilibrium: Equilibrium<f64>,
    /// What the idler stands on.
    pub support: Support,
}

impl FloorPerch {
    /// The balance at tread angle `alpha` \[rad\] on `plant`'s floor.
    ///
    /// # Errors
    /// No floor, or no balance at this α (|sin θ*| would exceed 1).
    pub fn new(plant: FloatingPlant, alpha: f64) -> Result<Self, String> {
        if plant.terrain.floor.is_none() {
            return Err("perching on the floor needs a floor".into());
        }
        Self::balance(plant, alpha, Support::Floor)
    }

    /// The balance at tread angle `alpha` \[rad\] on the idler's arc over `plant`'s edge, the
    /// idler's centre at `psi` \[rad\] from the edge's vertical (module docs).
    ///
    /// # Errors
    /// No edge; |ψ| ≥ 90°; ψ > α − 90° (the edge would touch the lower run, not the arc); ψ < 0
    /// with a top face (the idler would be on the face); or no balance at this α (|sin θ*|
    /// would exceed 1).
    pub fn on_edge_arc(plant: FloatingPlant, alpha: f64, psi: f64) -> Result<Self, String> {
        if plant.terrain.edge.is_none() {
            return Err("perching on the edge's arc needs an edge".into());
        }
        if !(psi.abs() < core::f64::consts::FRAC_PI_2) {
            return Err(format!("the idler's centre at psi = {:.1} deg is not above the edge", psi.to_degrees()));
        }
        if psi > alpha - core::f64::consts::FRAC_PI_2 + 1e-12 {
            return Err(format!(
                "at psi = {:.1} deg the edge touches the lower run, not the idler's arc (psi <= alpha - 90 deg = {:.1} deg)",
                psi.to_degrees(),
                alpha.to_degrees() - 90.0
            ));
        }
        if plant.terrain.top_face && psi < 0.0 {
            return Err(format!("at psi = {:.1} deg the idler is on the top face", psi.to_degrees()));
        }
        Self::balance(plant, alpha, Support::EdgeArc { psi })
    }

    fn balance(plant: FloatingPlant, alpha: f64, support: Support) -> Result<Self, String> {
        let p = plant.params();
        let s = match support {
            Support::Floor => (p.m() * p.tread_length() - p.m_t() * p.l_t()) * alpha.sin() / (p.m_c() * p.l_c()),
            Support::EdgeArc { psi } => {
                (p.m() * (p.tread_length() * alpha.sin() - p.r() * psi.sin()) - p.m_t() * p.l_t() * alpha.sin()) / (p.m_c() * p.l_c())
            }
        };
        if !(s.abs() < 1.0) {
            return Err(format!("no balance on the idler at alpha* = {:.1} deg: sin theta* would be {s:.3}", alpha.to_degrees()));
        }
        let mut perch = Self { plant, equilibrium: Equilibrium { phi: 0.0, alpha, theta: s.asin(), w: 0.0, u: Input::zeros() }, support };
        // u*: z̈'s angular rows are affine in u; zero them in least squares (consistent at θ*).
        let x = perch.equilibrium.state();
        let f0 = perch.rates(&x, &Input::zeros()).ok_or("the floating plant cannot be evaluated there")?;
        let mut g = SMatrix::<f64, 3, 2>::zeros();
        for k in 0..2 {
            let mut u = Input::zeros();
            u[k] = 1.0;
            let f = perch.rates(&x, &u).ok_or("the floating plant cannot be evaluated there")?;
            for i in 0..3 {
                g[(i, k)] = f[3 + i] - f0[3 + i];
            }
        }
        let rhs = -nalgebra::Vector3::new(f0[3], f0[4], f0[5]);
        let u = (g.transpose() * g).try_inverse().ok_or("the motors cannot hold this balance")? * g.transpose() * rhs;
        perch.equilibrium.u = Input::new(u[0], u[1]);
        Ok(perch)
    }

    /// ẋ = (φ̇, α̇, θ̇, φ̈, α̈, θ̈) of the floating plant perched on the idler, joints free.
    #[must_use]
    pub fn rates(&self, x: &State<f64>, u: &Input<f64>) -> Option<State<f64>> {
        let (_, _, e) = self.evaluate(x, u)?;
        Some(State::new(x[3], x[4], x[5], e.zdd[3], e.zdd[2], e.zdd[4]))
    }

    /// The floating state of reduced state `x` perched here.
    #[must_use]
    pub fn state_of(&self, x: &State<f64>) -> Option<(FbCoords<f64>, FbCoords<f64>)> {
        let p = self.plant.params();
        Some(match self.support {
            Support::Floor => floor_state(p, self.plant.terrain.floor?, x),
            Support::EdgeArc { psi } => arc_state(p, self.plant.terrain.edge?, psi, x),
        })
    }

    /// The stair contacts of this perch with the given joints.
    #[must_use]
    pub fn contacts(&self, joints: Contacts) -> FbContacts {
        match self.support {
            Support::Floor => perched_contacts(joints),
            Support::EdgeArc { .. } => arc_contacts(joints),
        }
    }

    /// The stair contact that carries the perch ([`IDLER`] or the edge's).
    #[must_use]
    pub fn support_point(&self) -> usize {
        match self.support {
            Support::Floor => IDLER,
            Support::EdgeArc { .. } => EDGE,
        }
    }

    /// The floating state of `x` perched here and the plant's evaluation there under `u`.
    fn evaluate(&self, x: &State<f64>, u: &Input<f64>) -> Option<(FbCoords<f64>, FbCoords<f64>, super::plant::FbEvaluation)> {
        let (z, zd) = self.state_of(x)?;
        let e = self.plant.evaluate(&self.contacts(free_joints()), &z, &zd, u)?;
        Some((z, zd, e))
    }

    /// |z̈| at rest at the equilibrium with u*: 0 when it is one (rounding, ~1e-13).
    #[must_use]
    pub fn residual(&self) -> f64 {
        self.rates(&self.equilibrium.state(), &self.equilibrium.u).map_or(f64::INFINITY, |f| f.amax())
    }

    /// A, B at the equilibrium: central differences in x and u with one Richardson step.
    #[must_use]
    pub fn linearize(&self) -> Option<Linearization<f64>> {
        let (x0, u0) = (self.equilibrium.state(), self.equilibrium.u);
        let d = |delta: f64, k: usize, state: bool| -> Option<State<f64>> {
            let (mut xp, mut xm, mut up, mut um) = (x0, x0, u0, u0);
            if state {
                xp[k] += delta;
                xm[k] -= delta;
            } else {
                up[k] += delta;
                um[k] -= delta;
            }
            Some((self.rates(&xp, &up)? - self.rates(&xm, &um)?) / (2.0 * delta))
        };
        let rich = |k: usize, state: bool| -> Option<State<f64>> {
            let h = 1e-3;
            Some((d(h / 2.0, k, state)? * 4.0 - d(h, k, state)?) / 3.0)
        };
        let mut a = Matrix6::zeros();
        let mut b = Matrix6x2::zeros();
        for k in 0..6 {
            a.set_column(k, &rich(k, true)?);
        }
        for k in 0..2 {
            b.set_column(k, &rich(k, false)?);
        }
        Some(Linearization { a, b })
    }

    /// The chassis centre of mass's acceleration \[m/s²\] at reduced state `x` under `u`, with
    /// generalized friction torques `d` = (d_T, d_C) on the joints (eq 3's directions, entered
    /// as the commands S d of [`sb_control::observer_design::friction_per_command`]): what the
    /// accelerometer feels perched. `None` where the plant cannot be evaluated.
    #[must_use]
    pub fn chassis_acceleration(
        &self,
        x: &State<f64>,
        u: &Input<f64>,
        d: &Input<f64>,
    ) -> Option<nalgebra::Vector2<f64>> {
        let p = self.plant.params();
        let (z, zd, e) = self.evaluate(x, &(u + sb_control::observer_design::friction_per_command(p) * d))?;
        Some(super::hybrid::chassis_acceleration(p, &z, &zd, &e.zdd))
    }

    /// The accelerometer rows (H, H_u) of the floor perch's filter: the reading
    /// (a_X − g (θ − θ*), a_Y) of [`sb_control::observer_design`](mod@sb_control::observer_design)'s module docs, by
    /// [`sb_control::observer_design::accelerometer_rows_of`] of [`Self::chassis_acceleration`]
    /// in x, u and the friction torques.
    #[must_use]
    pub fn accelerometer_rows(&self) -> Option<(SMatrix<f64, 2, NZ>, Matrix2<f64>)> {
        let (x0, u0) = (self.equilibrium.state(), self.equilibrium.u);
        let g = self.plant.params().g();
        let y = |dx: &SVector<f64, 10>| -> Option<Vector2<f64>> {
            let x = x0 + dx.fixed_rows::<6>(0);
            let u = u0 + dx.fixed_rows::<2>(6);
            let a = self.chassis_acceleration(&x, &u, &dx.fixed_rows::<2>(8).into_owned())?;
            Some(Vector2::new(a.x - g * (x[2] - x0[2]), a.y))
        };
        sb_control::observer_design::accelerometer_rows_of(y)
    }

    /// The state estimator of this balance: the Kalman filter of [`sb_control::observer_design`](mod@sb_control::observer_design)
    /// on the floor perch's model (A, B of [`Self::linearize`], E = B S, the rows of
    /// [`Self::accelerometer_rows`]), with sample time `h` \[s\].
    ///
    /// # Errors
    /// As [`sb_control::observer_design::observer_from_model`]; [`DesignError::Singular`] where
    /// the plant cannot be linearized.
    pub fn observer_design(
        &self,
        h: f64,
        settings: &ObserverSettings,
    ) -> Result<ObserverDesign<f64>, DesignError> {
        let linear = self.linearize().ok_or(DesignError::Singular)?;
        let e = friction_from_input(self.plant.params(), &linear.b);
        let accel = self.accelerometer_rows().ok_or(DesignError::Singular)?;
        observer_from_model(&self.equilibrium, &linear, &e, accel, h, settings)
    }

    /// The paper's design path at this balance (module docs).
    ///
    /// # Errors
    /// [`DesignError::Singular`] if it cannot be linearized or discretized; as
    /// [`sb_control::design::design_linear`] (which runs the path from the linearization).
    pub fn design(&self, settings: &DesignSettings<f64>) -> Result<Design<f64>, DesignError> {
        let linear = self.linearize().ok_or(DesignError::Singular)?;
        sb_control::design::design_linear(&self.equilibrium, linear, settings)
    }
}
