//! Perched on the floor (`sb_sim::floating::floor_perch`, issue 16): the robot balanced on its
//! idler, the belt rolling on the floor.
//! - The balance is one: at θ* and u* nothing accelerates, the floor carries m g through the
//!   idler with no friction, and an α* without a balance is refused.
//! - The paper's design path at it gives a stable loop (spectral radius < 1).
//! - The floor perch's own Kalman filter holds it with the modelled sensors (seeds 1–10); the
//!   edge model's filter in its place does not.
//! - Closed loop on the floating plant, ideal sensors: from the chassis pitched 0.05 rad the
//!   robot settles on the perch (within 0.005 rad after 30 s) without the idler lifting or
//!   slipping. With the tread friction of eq (2)'s static normal force (μ_k m g r sin α): the
//!   paper's m g / sin α, a law for the edge pressing the run, puts 3.9 times m g's friction on
//!   the belt at α* = 165° (no edge presses it there), and the loop then holds the perch only
//!   in a stick–slip limit cycle (±0.03 rad in α, ±0.05 rad in θ, period 4.5 s, |u₁| up to 0.98).

use sb_control::DesignSettings;
use sb_model::Params;
use sb_sim::floating::FloatingPlant;
use sb_sim::floating::floor_perch::{FloorPerch, IDLER, floor_state, perched_contacts};
use sb_sim::plant::Contacts;

fn perch(alpha_deg: f64) -> FloorPerch {
    FloorPerch::new(FloatingPlant::on_floor(Params::<f64>::switchblade(), 0.0), alpha_deg.to_radians()).unwrap()
}

fn static_law() -> Params<f64> {
    let mut b = Params::<f64>::builder();
    b.normal_force = sb_model::params::NormalForce::Static;
    b.build().unwrap()
}

/// Flies `f`'s perch for 30 s with ideal sensors from the chassis pitched 0.05 rad: the paper's
/// design at it, the balance preset's friction compensator.
fn fly_perch(f: &FloorPerch) -> sb_sim::closed_loop::Run {
    use sb_control::{Controller, ControllerSettings, FrictionCompensator, GainSchedule, Reference};
    let p = *f.plant.params();
    let d = f.design(&DesignSettings::default()).unwrap();
    let compensator = FrictionCompensator::new(0.06, 0.04, 0.0, 0.04).unwrap();
    let mut controller = Controller::new(GainSchedule::<f64, 1>::constant(d.k_paper()), ControllerSettings { friction: compensator, ..ControllerSettings::default() });
    let r = Reference::from(f.equilibrium);
    let mut x0 = f.equilibrium.state();
    x0[2] += 0.05;
    let (z0, zd0) = floor_state(&p, f.plant.terrain.floor.unwrap(), &x0);
    let settings = sb_sim::closed_loop::LoopSettings {
        duration: 30.0,
        sensing: sb_sim::closed_loop::Sensing::Ideal,
        ..Default::default()
    };
    let h = sb_sim::floating::FloatingHybrid::from_state(
        &f.plant,
        &z0,
        &zd0,
        perched_contacts(Contacts::stuck()),
        settings.tolerances,
    )
    .unwrap();
    sb_sim::closed_loop::run_flown(
        h,
        &mut controller,
        None,
        &mut |_| Ok(r),
        &settings,
        &mut |_| {},
        None,
    )
    .unwrap()
}

#[test]
fn the_perch_is_a_balance_and_its_design_is_stable() {
    let p = Params::<f64>::switchblade();
    let f = perch(165.0);
    let e = f.equilibrium;
    println!("alpha* 165 deg: theta* {:.3} deg, u* {:?}, residual {:.2e}", e.theta.to_degrees(), e.u, f.residual());
    assert!(f.residual() < 1e-10, "z'' at the balance: {:e}", f.residual());
    // The floor's force through the idler carries m g, with no friction at rest.
    let (z, zd) = floor_state(&p, 0.0, &e.state());
    let mut joints = Contacts::stuck();
    joints.mode = sb_model::Mode::NoSlip;
    let ev = f.plant.evaluate(&perched_contacts(joints), &z, &zd, &e.u).unwrap();
    assert!((ev.points[IDLER].0 - p.m() * p.g()).abs() < 1e-9 * p.m() * p.g(), "normal force {:?}", ev.points[IDLER]);
    assert!(ev.points[IDLER].1.abs() < 1e-9, "friction at rest {:?}", ev.points[IDLER]);
    let d = f.design(&DesignSettings::default()).unwrap();
    println!("spectral radius {:.5}, K {:.3}", d.spectral_radius, d.k_paper());
    assert!(d.spectral_radius < 1.0);
    assert!(FloorPerch::new(f.plant, 120f64.to_radians()).is_err(), "no balance at 120 deg");
}

#[test]
fn the_robot_holds_the_perch_in_closed_loop() {
    let f = FloorPerch::new(FloatingPlant::on_floor(static_law(), 0.0), 165f64.to_radians()).unwrap();
    let run = fly_perch(&f);
    let tr = &run.trace;
    let last = tr.q.last().unwrap();
    let stair = run.stair.unwrap();
    let load = stair.loads[IDLER];
    println!(
        "{}; end: alpha {:.4} theta {:.4} (targets {:.4}, {:.4}); idler normal >= {:.2} N, friction <= {:.3} x normal; {} stair contact changes; peak u {:?}; {} joint mode changes",
        run.end, last[2], last[3], f.equilibrium.alpha, f.equilibrium.theta, load.min_normal_force, load.max_friction_ratio, stair.changes, tr.peak_u(), tr.events.len()
    );
    assert!(run.end.completed(), "{}", run.end);
    assert!((last[2] - f.equilibrium.alpha).abs() < 0.005 && (last[3] - f.equilibrium.theta).abs() < 0.005);
    assert_eq!(stair.changes, 0, "the idler lifted or slipped");
    assert!(load.min_normal_force > 0.0 && load.max_friction_ratio < f.plant.model.mu_floor);
}

/// With the treads' friction from the edge's own normal force ([`TreadFriction::EdgeNormal`]):
/// on the edge at the horizontal balance it is the paper's bound (λ_n = m g = m g / sin 90°);
/// perched on the floor no edge presses the run, and the Table I robot with the paper's model
/// settles on the perch without the stick–slip cycle of the m g / sin α law.
#[test]
fn the_edge_normal_friction_law() {
    use sb_sim::floating::{FbContacts, TreadFriction};
    let p = Params::<f64>::switchblade();
    let mut on_edge = FloatingPlant::new(p);
    on_edge.model.tread_friction = TreadFriction::EdgeNormal;
    let e = sb_model::horizontal_equilibrium(&p).unwrap();
    let (z, zd) = on_edge.floating_state(&e.coords(), &sb_model::Coords::zeros());
    let ev = on_edge.evaluate(&FbContacts::on_edge(Contacts::stuck()), &z, &zd, &e.u).unwrap();
    let paper = FloatingPlant::new(p).tread_static_bound(e.alpha, ev.normal_force);
    let own = on_edge.tread_static_bound(e.alpha, ev.normal_force);
    assert!((own - paper).abs() < 1e-9 * paper, "{own} vs {paper}");

    let mut plant = FloatingPlant::on_floor(p, 0.0);
    plant.model.tread_friction = TreadFriction::EdgeNormal;
    let f = FloorPerch::new(plant, 165f64.to_radians()).unwrap();
    let run = fly_perch(&f);
    let last = run.trace.q.last().unwrap();
    let err = (last[2] - f.equilibrium.alpha).abs().max((last[3] - f.equilibrium.theta).abs());
    println!("edge-normal law on the floor: {}, end error {err:.2e} rad, peak u {:?}, {} joint mode changes", run.end, run.trace.peak_u(), run.trace.events.len());
    assert!(run.end.completed() && err < 0.005 && run.stair.unwrap().changes == 0);
}

/// The floor perch's own Kalman filter (`FloorPerch::observer_design`: the floor's A, B,
/// E = B S and accelerometer rows) holds the approach's perch with the modelled sensors: the
/// σ_S = 8 robot on the transfer's plant at α* = 164°, the approach's floor law
/// (`transfer::floor_controller`), 10 s at rest from the perch 5 cm short of the touch, seeds
/// 1–10: every run completes with α and θ within 0.02 and 0.05 rad of the perch (measured
/// 0.0033 both: the chassis joint stays stuck, α − θ constant) and the belt rolls less than 2 cm (2.9 mm). The edge model's filter in
/// its place (designed at the edge perch of the same α) lets the robot fall in all ten.
#[test]
fn the_floor_perchs_filter_holds_the_perch_with_the_modelled_sensors() {
    use sb_sim::floating::transfer::{floor_controller, floor_observer};
    let mut b = Params::<f64>::builder();
    b.sigma_s = 8.0;
    let p = b.build().unwrap();
    let plant =
        sb_sim::transfer_scenario::transfer_plant(p, &sb_model::Stair::<f64>::residential(), 1e6);
    let stair = sb_model::Stair::<f64>::residential();
    let pose =
        sb_sim::floating::transfer::TransferPose::new(&p, &stair, 164f64.to_radians()).unwrap();
    let f = FloorPerch::new(plant, pose.alpha).unwrap();
    // 5 cm back from the touch (the idler rolled back with the belt).
    let (mut z0, zd0) =
        sb_sim::floating::transfer::two_contact_state(&plant, &pose, pose.theta_floor);
    let toward = -z0[0].signum();
    z0[0] -= toward * 0.05;
    z0[3] -= toward * 0.05 / p.r();
    let mut r = sb_control::Reference::from(f.equilibrium);
    r.x[0] = z0[3];
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    // The edge model's filter (at the edge perch of the same α) in its place tips the robot.
    let edge = sb_control::observer_design(
        &p,
        &pose.edge,
        0.01,
        &sb_control::ObserverSettings::default(),
    )
    .unwrap();
    let mut tipped = 0;
    for seed in 1..=10 {
        let mut observer = floor_observer(&f, 0.01).unwrap();
        let mut wrong = sb_control::Observer::<f64, 1>::new(
            sb_control::ObserverSchedule::constant(&edge, p.g()),
        );
        let sensing = sb_sim::closed_loop::Sensing::Models(sb_sim::sensors::SensorSettings {
            seed,
            ..Default::default()
        });
        let settings = sb_sim::closed_loop::LoopSettings {
            duration: 10.0,
            sensing,
            ..Default::default()
        };
        let h = sb_sim::floating::FloatingHybrid::from_state(
            &plant,
            &z0,
            &zd0,
            perched_contacts(Contacts::stuck()),
            settings.tolerances,
        )
        .unwrap();
        // The same start, the same floor law, with one filter or the other.
        let fly = |estimator: &mut dyn sb_control::Estimator<f64>| {
            sb_sim::closed_loop::run_flown(
                h.clone(),
                &mut floor_controller(&f).unwrap(),
                Some(estimator),
                &mut |_| Ok(r),
                &settings,
                &mut |_| {},
                None,
            )
            .unwrap()
        };
        let run = fly(&mut observer);
        let with_edge_filter = fly(&mut wrong);
        if !with_edge_filter.end.completed() {
            tipped += 1;
        } else {
            println!("seed {seed}: the edge model's filter held too");
        }
        assert!(run.end.completed(), "seed {seed}: {}", run.end);
        for q in &run.trace.q {
            worst.0 = worst.0.max((q[2] - f.equilibrium.alpha).abs());
            worst.1 = worst.1.max((q[3] - f.equilibrium.theta).abs());
            worst.2 = worst.2.max(((q[1] - z0[3]) * p.r()).abs());
        }
    }
    println!(
        "seeds 1-10, 10 s: max |alpha - alpha*| {:.4} rad, |theta - theta*| {:.4} rad, belt travel {:.4} m; with the edge model's filter {tipped}/10 fell",
        worst.0, worst.1, worst.2
    );
    assert!(
        worst.0 < 0.02 && worst.1 < 0.05 && worst.2 < 0.02,
        "{worst:?}"
    );
    assert_eq!(tipped, 10, "the edge model's filter on the floor");
}
