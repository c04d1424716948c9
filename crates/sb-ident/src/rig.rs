//! The supported robot: a reduced hybrid plant for the fixture of [`crate::Setup::Supported`].
//!
//! The tread assemblies are clamped at α = A with the sprocket axis fixed (ẇ = α̇ = 0), the
//! treads are off the ground, the sprockets spin freely and the chassis swings on the pivot. The
//! dynamics are sb-model's eq (8) with those two constraints in place of no-slip: M(q), F(q, q̇),
//! B[Σu − Z q̇] from sb-model, projected onto {e_φ, e_θ} (chassis sliding) or {e_φ} (chassis
//! held by stiction) with sb-model's `project_with_basis` — the same code path as the edge plant.
//!
//! Contacts, as in sb-sim's plant: the chassis joint (rate α̇ − θ̇ = −θ̇) is stuck or slides with
//! kinetic friction c_T; it breaks away when its stiction torque reaches c_s and sticks when its
//! rate crosses zero, both located as zero crossings by sb-sim's Dormand–Prince event finder. The
//! treads carry no normal force here, so they have no friction (see [`crate::regressor`]). The
//! stick needs no velocity jump: the rate is zero at the crossing.

use nalgebra::{SMatrix, Vector2, Vector4};
use sb_model::constraints::project_with_basis;
use sb_model::input::{input_matrix, motor_torque};
use sb_model::kinematics::chassis_acceleration;
use sb_model::{Coords, Input, Params, bias_vector, mass_matrix};
use sb_sim::integrator::{
    Crossing, EventFunctions, IntegrationError, Integrator, Ode, Outcome, Tolerances,
};

/// Integrated state: (q, q̇) with w and α fixed.
pub type RigState = nalgebra::SVector<f64, 8>;

/// The chassis contact on the fixture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChassisContact {
    /// Held by stiction (θ̇ = 0).
    pub stuck: bool,
    /// Slip direction of α̇ − θ̇ (±1) while sliding.
    pub slip: f64,
}

/// The fixture plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rig {
    /// Robot parameters.
    pub params: Params<f64>,
    /// Clamped tread-assembly angle A \[rad\].
    pub alpha: f64,
}

/// One evaluation: q̈ and the chassis stiction torque λ₃ along A₃ᵀ = (0, 0, 1, −1) (0 when
/// sliding) [N·m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigEvaluation {
    /// q̈ (ẅ = α̈ = 0).
    pub qdd: Coords<f64>,
    /// λ₃ [N·m].
    pub chassis_force: f64,
}

impl Rig {
    /// q̈ with held command u. `None` for a non-finite state.
    #[must_use]
    pub fn evaluate(
        &self,
        c: &ChassisContact,
        q: &Coords<f64>,
        qd: &Coords<f64>,
        u: &Input<f64>,
    ) -> Option<RigEvaluation> {
        let p = &self.params;
        let b = input_matrix::<f64>();
        let mut force = b * motor_torque(p, u, qd) - bias_vector(p, q, qd);
        if !c.stuck {
            let f = p.c_t() * c.slip;
            force += Vector4::new(0.0, 0.0, -f, f);
        }
        let m = mass_matrix(p, q);
        let e_phi = Vector4::new(0.0, 1.0, 0.0, 0.0);
        let e_theta = Vector4::new(0.0, 0.0, 0.0, 1.0);
        let qdd = if c.stuck {
            project_with_basis(&m, &force, &SMatrix::<f64, 4, 1>::from_columns(&[e_phi]))?
        } else {
            project_with_basis(
                &m,
                &force,
                &SMatrix::<f64, 4, 2>::from_columns(&[e_phi, e_theta]),
            )?
        };
        // The joint torque holding θ: the θ row of M q̈ − Q is −λ₃.
        let chassis_force = if c.stuck { -(m * qdd - force)[3] } else { 0.0 };
        Some(RigEvaluation { qdd, chassis_force })
    }

    /// Event function of the chassis contact: stuck, c_s − |λ₃|; sliding, s · (α̇ − θ̇).
    #[must_use]
    pub fn event(
        &self,
        c: &ChassisContact,
        q: &Coords<f64>,
        qd: &Coords<f64>,
        u: &Input<f64>,
    ) -> f64 {
        if c.stuck {
            let l = self.evaluate(c, q, qd, u).map_or(0.0, |e| e.chassis_force);
            sb_model::friction::chassis_static_bound(&self.params) - l.abs()
        } else {
            c.slip * (qd[2] - qd[3])
        }
    }

    /// The contact after its event: breakaway (slide against λ₃) or stick (if the stiction
    /// can hold, else slide the other way).
    #[must_use]
    pub fn transition(
        &self,
        c: &ChassisContact,
        q: &Coords<f64>,
        qd: &Coords<f64>,
        u: &Input<f64>,
    ) -> ChassisContact {
        if c.stuck {
            let l = self.evaluate(c, q, qd, u).map_or(0.0, |e| e.chassis_force);
            ChassisContact {
                stuck: false,
                slip: if l > 0.0 { -1.0 } else { 1.0 },
            }
        } else {
            let held = ChassisContact {
                stuck: true,
                slip: 0.0,
            };
            let holds = self
                .evaluate(&held, q, qd, u)
                .is_some_and(|e| e.chassis_force.abs() <= sb_model::friction::chassis_static_bound(&self.params));
            if holds {
                held
            } else {
                ChassisContact {
                    stuck: false,
                    slip: -c.slip,
                }
            }
        }
    }

    /// Start state: clamped at α = A, chassis at θ₀, at rest.
    #[must_use]
    pub fn start(&self, theta0: f64) -> RigState {
        let mut y = RigState::zeros();
        y[2] = self.alpha;
        y[3] = theta0;
        y
    }

    /// Chassis-centre acceleration (for the IMU model) [m/s²].
    #[must_use]
    pub fn chassis_acceleration(
        &self,
        q: &Coords<f64>,
        qd: &Coords<f64>,
        qdd: &Coords<f64>,
    ) -> Vector2<f64> {
        chassis_acceleration(&self.params, q, qd, qdd)
    }

    /// Integrates over [t0, t1] with held u, handling every stick/slip event. Returns the state
    /// at t1 and the number of events.
    ///
    /// # Errors
    /// The integrator's error.
    pub fn advance(
        &self,
        integrator: &mut Integrator,
        c: &mut ChassisContact,
        y: &mut RigState,
        t0: f64,
        t1: f64,
        u: &Input<f64>,
    ) -> Result<usize, IntegrationError> {
        let mut t = t0;
        let mut events = 0;
        // Break away at once if the new command exceeds the stiction.
        if c.stuck {
            let (q, qd) = split(y);
            if self.event(c, &q, &qd, u) < 0.0 {
                *c = self.transition(c, &q, &qd, u);
                events += 1;
            }
        }
        while t < t1 && events < 200 {
            let mut sys = RigSegment {
                rig: self,
                contact: *c,
                u: *u,
            };
            let mut ev = sys;
            match integrator.integrate_until(&mut sys, t, y, t1, &mut ev)? {
                Outcome::Reached { y: ye, .. } => {
                    *y = ye;
                    t = t1;
                }
                Outcome::Event(hit) => {
                    t = hit.t;
                    *y = hit.y;
                    if hit.direction == Crossing::Falling {
                        let (q, qd) = split(y);
                        if !c.stuck {
                            // Stick exactly: the rate is zero within the event tolerance.
                            y[7] = y[6];
                        }
                        *c = self.transition(c, &q, &qd, u);
                        integrator.forget_step();
                        events += 1;
                    }
                }
            }
        }
        Ok(events)
    }
}

/// (q, q̇) of a rig state.
#[must_use]
pub fn split(y: &RigState) -> (Coords<f64>, Coords<f64>) {
    (
        y.fixed_rows::<4>(0).into_owned(),
        y.fixed_rows::<4>(4).into_owned(),
    )
}

#[derive(Clone, Copy)]
struct RigSegment<'a> {
    rig: &'a Rig,
    contact: ChassisContact,
    u: Input<f64>,
}

impl Ode<8> for RigSegment<'_> {
    fn rhs(&mut self, _t: f64, y: &RigState) -> RigState {
        let (q, qd) = split(y);
        let mut out = RigState::repeat(f64::NAN);
        if let Some(e) = self.rig.evaluate(&self.contact, &q, &qd, &self.u) {
            out.fixed_rows_mut::<4>(0).copy_from(&qd);
            out.fixed_rows_mut::<4>(4).copy_from(&e.qdd);
        }
        out
    }
}

impl EventFunctions<8, 1> for RigSegment<'_> {
    fn values(&mut self, _t: f64, y: &RigState) -> [f64; 1] {
        let (q, qd) = split(y);
        [self.rig.event(&self.contact, &q, &qd, &self.u)]
    }
}

/// Default integrator tolerances for the rig: the integrator's default, rtol 1e-9, atol 1e-12
/// (tighter than the closed loop's 1e-8: the identification fits accelerations differenced from
/// the recorded rates).
#[must_use]
pub fn tolerances() -> Tolerances {
    Tolerances::default()
}
