//! The plant the recorder drives: sb-sim's hybrid plant ([`SimPlant`]), behind a small trait so
//! that another plant (a robot's own log, a stand-in) can be swapped in.

use sb_control::Design;
use sb_model::{Input, Params, State};

/// What the recorder needs from a simulated robot.
pub trait Plant {
    /// The true reduced state x = (φ, α, θ, φ̇, α̇, θ̇) now [rad, rad/s].
    fn state(&self) -> State<f64>;
    /// Acceleration (a_X, a_Y) of the IMU point in the inertial frame now [m/s²].
    fn imu_acceleration(&self) -> (f64, f64);
    /// Holds the command `u` for `dt` seconds.
    fn advance(&mut self, u: &Input<f64>, dt: f64);
}

/// The balance scenario's plant: sb-sim's hybrid plant (eq 12 with the four stiction modes and
/// inelastic re-entry), starting at rest in TC at x* + `dx0`, the state the paper's simulation
/// starts from (§III-G).
#[must_use]
pub fn balance_plant(p: &Params<f64>, design: &Design<f64>, dx0: State<f64>) -> impl Plant {
    SimPlant::new(p, &(design.equilibrium.state() + dx0))
}

/// sb-sim's hybrid plant behind the recorder's [`Plant`] trait.
pub struct SimPlant {
    plant: &'static sb_sim::plant::Plant,
    hybrid: sb_sim::hybrid::Hybrid<'static>,
    u: Input<f64>,
}

impl SimPlant {
    /// At rest in TC at the reduced state `x0` (rates ignored: the robot starts at rest).
    #[must_use]
    pub fn new(p: &Params<f64>, x0: &State<f64>) -> Self {
        // The generator is a short-lived host program: leaking the plant gives the stepper a
        // 'static borrow without self-reference.
        let plant: &'static sb_sim::plant::Plant = Box::leak(Box::new(sb_sim::plant::Plant::new(*p)));
        let (q, _) = sb_model::reduced::full_state(p, x0);
        let hybrid = sb_sim::hybrid::Hybrid::new(
            plant,
            &q,
            &sb_model::Coords::zeros(),
            sb_sim::plant::Contacts::stuck(),
            sb_sim::integrator::Tolerances::default(),
        )
        .expect("default tolerances are valid");
        Self { plant, hybrid, u: Input::zeros() }
    }
}

impl Plant for SimPlant {
    fn state(&self) -> State<f64> {
        let (q, qd) = self.hybrid.state();
        sb_model::reduced::reduced_state(&q, &qd)
    }

    fn imu_acceleration(&self) -> (f64, f64) {
        let (q, qd) = self.hybrid.state();
        let qdd = self.plant.evaluate(&self.hybrid.contacts, &q, &qd, &self.u).map_or(sb_model::Coords::zeros(), |e| e.qdd);
        let a = sb_model::kinematics::chassis_acceleration(self.plant.params(), &q, &qd, &qdd);
        (a.x, a.y)
    }

    fn advance(&mut self, u: &Input<f64>, dt: f64) {
        self.u = *u;
        let t_stop = self.hybrid.t + dt;
        self.hybrid.advance(u, t_stop, 1000).expect("the recorded balance run integrates");
    }
}
