//! The step from the edge onto the top face (issue 16), shared by the arc tests
//! (`arc_perch.rs`) and the climb that ends in it (`climb_onto_face.rs`): the robot, the stair's
//! plant and drawn, calibrated robots; the move itself is the library's
//! (`sb_sim::floating::step`).

#![allow(dead_code)] // each test binary uses its part

use sb_model::{Params, ParamsBuilder};
use sb_sim::floating::FloatingPlant;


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

