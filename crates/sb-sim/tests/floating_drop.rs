//! The floating base dropped on the floor (issue 16's validation): the Table I robot, treads
//! level, chassis tipped 5° below level, released 2 cm above the floor with the motors off.
//! - It lands on the drive sprocket, the chassis breaks away and falls onto its wheel, and the
//!   robot comes to rest on the sprocket and the wheel: kinetic energy below 1e-12 J after 3 s,
//!   the normal forces carrying m g.
//! - No penetration beyond 2 × `TOUCH_TOLERANCE` = 2e-9 m at any millisecond: a touchdown is
//!   the crossing of gap = −1e-9 m, located to the integrator's event tolerance, and the
//!   constraint stabilization then holds a closed contact at gap 0 (1e-14 m at rest).
//! - Dissipation is never negative: with u = 0 the energy never rises (1e-9 J slack for the
//!   integrator and the stabilization's work), and the energy balance ΔE + W_fric + W_emf +
//!   impact losses closes to 1e-6 J.
//! - Thrown along the floor, it lands sliding and friction stops the slip within the time
//!   μ g of deceleration allows; it then rolls onto the idler and comes to rest.

use sb_model::floating_base::FbCoords;
use sb_model::{Input, Params};
use sb_sim::floating::plant::TOUCH_TOLERANCE;
use sb_sim::floating::{FbContacts, FloatingHybrid, FloatingPlant, POINTS, Touch};
use sb_sim::integrator::Tolerances;
use sb_sim::plant::Contacts;

#[test]
fn a_dropped_robot_comes_to_rest_without_penetration() {
    let p = Params::<f64>::switchblade();
    let plant = FloatingPlant::on_floor(p, 0.0);
    let z0 = FbCoords::new(0.0, p.r() + 0.02, core::f64::consts::FRAC_PI_2, 0.0, 95f64.to_radians());
    let contacts = FbContacts::new(Contacts::stuck(), [Touch::Open; POINTS]);
    let tol = Tolerances { rtol: 1e-8, atol: 1e-11, ..Tolerances::default() };
    let mut h = FloatingHybrid::from_state(&plant, &z0, &FbCoords::zeros(), contacts, tol).unwrap();
    let u = Input::zeros();
    let energy = |h: &FloatingHybrid| {
        let (z, zd) = h.floating_state();
        plant.energy(&z, &zd)
    };
    let e0 = energy(&h);
    let (mut worst_gap, mut worst_rise, mut last) = (f64::INFINITY, 0.0f64, e0);
    for k in 1..=3000 {
        h.advance_sampled(&u, k as f64 * 1e-3, 50, None).unwrap();
        let (z, zd) = h.floating_state();
        for i in 1..POINTS {
            worst_gap = worst_gap.min(plant.point(i, &z, &zd).unwrap().gap);
        }
        let e = energy(&h);
        worst_rise = worst_rise.max(e - last);
        last = e;
    }
    let (z, zd) = h.floating_state();
    let kinetic = sb_model::floating_base::fb_kinetic_energy(&p, &z, &zd);
    println!("touches: {:?}", h.touches.iter().map(|e| (format!("{:.4}", e.t), e.point, e.to)).collect::<Vec<_>>());
    println!("joints: {:?}", h.events.iter().map(|e| (format!("{:.4}", e.t), e.kind, e.mode)).collect::<Vec<_>>());
    println!("worst gap {worst_gap:.2e} m, worst energy rise {worst_rise:.2e} J, final kinetic {kinetic:.2e} J, final z {z:?}");
    assert!(worst_gap > -2.0 * TOUCH_TOLERANCE, "penetration {worst_gap:e} m");
    assert!(worst_rise < 1e-9, "energy rose by {worst_rise:e} J with the motors off");
    assert!(kinetic < 1e-12, "not at rest: {kinetic:e} J");
    // It lands on the drive sprocket first (level treads: the two sprockets' gaps differ by
    // cos(π/2) ℓ ≈ 1e-17 m), then the chassis falls onto its wheel and the robot comes to rest
    // on both: the wheel's impact tips the assembly 0.07° about the sprocket, so the idler
    // stays 0.3 mm up. The closed contacts carry the weight; the open one is apart.
    assert_eq!((h.touches[0].point, h.touches[0].to), (1, Touch::Rolling));
    assert!(h.touches.iter().any(|e| e.point == 3 && e.to.closed()), "the wheel lands");
    assert!(h.contacts.touch[1].closed() && h.contacts.touch[3].closed(), "{:?}", h.contacts.touch);
    let ev = plant.evaluate(&h.contacts, &z, &zd, &u).unwrap();
    let carried: f64 = ev.points.iter().map(|pt| pt.0).sum();
    assert!((carried - p.m() * p.g()).abs() < 1e-6 * p.m() * p.g(), "normal forces {carried} vs m g {}", p.m() * p.g());
    for i in 1..POINTS {
        let gap = plant.point(i, &z, &zd).unwrap().gap;
        println!("contact {i}: {:?}, gap {gap:.2e} m, normal force {:.3} N", h.contacts.touch[i], ev.points[i].0);
        if h.contacts.touch[i].closed() {
            assert!(gap.abs() < 1e-8 && ev.points[i].0 > 0.0);
        } else {
            assert!(gap > 0.0);
        }
    }
    let w = [h.y[10], h.y[11], h.y[12]];
    let residual = (last - e0) - (w[0] - w[1] - w[2] - h.contacts.joints.impact_loss);
    println!("energy balance residual {residual:.2e} J (impact losses {:.4} J)", h.contacts.joints.impact_loss);
    assert!(residual.abs() < 1e-6, "energy balance {residual:e} J");
}

/// Thrown along the floor at 1 m/s, 1 mm up, treads level and locked (joints stuck, so the belt
/// cannot roll): it lands sliding, friction brings it to rest, and the energy only falls.
#[test]
fn a_robot_sliding_on_the_floor_stops() {
    let p = Params::<f64>::switchblade();
    let plant = FloatingPlant::on_floor(p, 0.0);
    let z0 = FbCoords::new(0.0, p.r() + 0.001, core::f64::consts::FRAC_PI_2, 0.0, 95f64.to_radians());
    let zd0 = FbCoords::new(1.0, 0.0, 0.0, 0.0, 0.0);
    let contacts = FbContacts::new(Contacts::stuck(), [Touch::Open; POINTS]);
    let tol = Tolerances { rtol: 1e-8, atol: 1e-11, ..Tolerances::default() };
    let mut h = FloatingHybrid::from_state(&plant, &z0, &zd0, contacts, tol).unwrap();
    let u = Input::zeros();
    let energy = |h: &FloatingHybrid| {
        let (z, zd) = h.floating_state();
        plant.energy(&z, &zd)
    };
    let (mut worst_gap, mut worst_rise, mut last) = (f64::INFINITY, 0.0f64, energy(&h));
    let mut slid = false;
    for k in 1..=2000 {
        h.advance_sampled(&u, k as f64 * 1e-3, 50, None).unwrap();
        let (z, zd) = h.floating_state();
        for i in 1..POINTS {
            let g = plant.point(i, &z, &zd).unwrap().gap;
            worst_gap = worst_gap.min(g);
        }
        slid |= h.contacts.touch.iter().any(|t| matches!(t, Touch::Sliding(_)));
        let e = energy(&h);
        worst_rise = worst_rise.max(e - last);
        last = e;
    }
    let (z, zd) = h.floating_state();
    let kinetic = sb_model::floating_base::fb_kinetic_energy(&p, &z, &zd);
    println!("slid {slid}, x at rest {:.4} m, worst gap {worst_gap:.2e} m, worst rise {worst_rise:.2e} J, kinetic {kinetic:.2e} J", z[0]);
    println!("touches: {:?}", h.touches.iter().map(|e| (format!("{:.4}", e.t), e.point, e.to)).collect::<Vec<_>>());
    assert!(slid, "it never slid");
    assert!(worst_gap > -2.0 * TOUCH_TOLERANCE && worst_rise < 1e-9 && kinetic < 1e-12);
    // It lands sliding on the drive sprocket, and friction (at most μ g of deceleration, less
    // while the chassis's weight is shared) stops the slip no sooner than 1 m/s / (μ g)
    // minus what the landing took, and no later than that: within (0, 1/(μ g)] ≈ 0.127 s.
    let slide = h.touches.iter().find(|e| matches!(e.to, Touch::Sliding(_))).expect("a slide");
    let stick = h.touches.iter().find(|e| e.point == slide.point && e.t > slide.t && e.to == Touch::Rolling).expect("a stick");
    let bound = 1.0 / (plant.model.mu_floor * p.g());
    println!("slid {:.4} s on contact {} (bound {bound:.4} s)", stick.t - slide.t, slide.point);
    assert!(stick.t > slide.t && stick.t - slide.t <= bound + 1e-3);
    // Then, the belt locked, the robot rolls on the drive sprocket's circle and pitches onto
    // the idler, and the chassis falls onto its wheel, tipping the idler up again (as in the
    // drop): the sprocket and the wheel carry it at rest.
    assert!(h.touches.iter().any(|e| e.point == 2 && e.to.closed()), "the idler lands");
    assert!(h.contacts.touch[1].closed() && h.contacts.touch[3].closed(), "{:?}", h.contacts.touch);
}
