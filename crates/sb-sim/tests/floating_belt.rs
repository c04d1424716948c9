//! The belt's whole capsule and the step's top face on the floating base (issue 16): the edge
//! contact passes from the lower run onto the idler's arc (`sb_model::edge_contact::belt_contact`,
//! the part's end an event of the floating plant), and a sprocket passes between its arc on the
//! edge cylinder and the top face (`Terrain::top_face`, the face's end and the arc's top events),
//! each without an impact: the rows are continuous there.
//!
//! Rolling off the run:
//!
//! The Table I robot made rigid (both joints stuck, their stiction bounds out of reach, so the
//! belt cannot move on its sprockets and the motors neither work nor dissipate), on the edge
//! 1 mm short of the idler, rolling toward it at 4 rad/s (it slows under gravity, its centre of
//! mass on the sprocket's side):
//! - the contact reaches the run's end and moves onto the idler's arc at that instant (one part
//!   event), with the rates continuous through it (no impact: the rows are continuous);
//! - rolling on the arc, the gap stays at 0 (|g| < 1e-9 m: with a wrong rate term the
//!   stabilization would hold it off by the term's error / ω², ~1e-4 m) and the idler's centre
//!   stays at r + ρ from the edge's;
//! - the energy is conserved to 1e-9 J while it rolls (no dissipation is possible: rolling, the
//!   joints stuck, u = 0).
//!
//! Measured: the part change at t = 24.4 ms, then 176 ms on the arc; |g| ≤ 3.5e-14 m,
//! |ΔE| ≤ 7.5e-12 J; the rates move by 2.1e-3 over the 0.1 ms sample that holds the change.
//! Leaving out the arc's s α̇² u·d in J̇_n ż puts the idler's centre off r + ρ; leaving out
//! −s α̇² t·d in J̇_t ż costs 0.14 J (both checked by mutation).
//!
//! Over the edge's top, the same rigid robot standing on its idler (tread vertical, chassis up),
//! rolling at 0.3 m/s: from the arc 2° right of the cylinder's top onto the face (hand-over at
//! 9.0 ms), and from the face 3 mm short of its end onto the arc (10.0 ms): in each one event
//! hands the idler over (the edge let go, the face taken, or the reverse, at the same instant),
//! the closed contacts' |g| ≤ 9.5e-15 m, |ΔE| ≤ 2.1e-13 J, the rates move ≤ 6.6e-4 a 0.1 ms
//! sample (an impact would move them by ~0.3; the test allows 1e-9 J and 5e-3; latching the
//! wrong part at the face's end fails it).

use sb_model::Params;
use sb_model::edge_contact::BeltPart;
use sb_model::floating_base::FbCoords;
use sb_model::{Coords, Input};
use sb_sim::floating::plant::EDGE;
use sb_sim::floating::{FbContacts, FloatingHybrid, FloatingPlant, Touch};
use sb_sim::integrator::Tolerances;
use sb_sim::plant::Contacts;

#[test]
fn the_contact_rolls_off_the_run_onto_the_idler_without_an_impact() {
    // Stiction bounds out of reach: the joints hold whatever the rolling asks of them.
    let mut b = Params::<f64>::builder();
    b.mu_s = 1e4;
    b.c_s = 1e4;
    let p = b.build().unwrap();
    let mut plant = FloatingPlant::new(p);
    plant.model.mu_edge = 1e6;
    let l = p.tread_length();
    // Rigid, rolling: ẇ + r φ̇ − (r + ρ) α̇ = 0 with φ̇ = α̇ = θ̇ gives ẇ = ρ α̇.
    let rate = 4.0;
    let q = Coords::new(l - 0.001, 0.0, 100f64.to_radians(), 60f64.to_radians());
    let qd = Coords::new(p.rho() * rate, rate, rate, rate);
    let (z0, zd0) = plant.floating_state(&q, &qd);
    let tol = Tolerances { rtol: 1e-10, atol: 1e-12, ..Tolerances::default() };
    let mut h = FloatingHybrid::from_state(&plant, &z0, &zd0, FbContacts::on_edge(Contacts::stuck()), tol).unwrap();
    let u = Input::zeros();
    let e0 = plant.energy(&z0, &zd0);
    let (mut worst_gap, mut worst_energy, mut on_arc_ms) = (0.0f64, 0.0f64, 0);
    let mut prev = h.floating_state();
    let mut jump_at_part = None;
    for k in 1..=2000 {
        h.advance_sampled(&u, k as f64 * 1e-4, 20, None).unwrap();
        let (z, zd) = h.floating_state();
        if h.contacts.touch[EDGE] != Touch::Rolling {
            break;
        }
        let c = sb_model::edge_contact::belt_contact(&p, (0.0, 0.0), h.contacts.edge_part, &z, &zd);
        worst_gap = worst_gap.max(c.gap.abs());
        worst_energy = worst_energy.max((plant.energy(&z, &zd) - e0).abs());
        if h.contacts.edge_part == BeltPart::Idler {
            on_arc_ms += 1;
            // The idler's centre at r + ρ from the edge's.
            let (sa, ca) = z[2].sin_cos();
            let dist = (z[0] + l * sa).hypot(z[1] + l * ca);
            assert!((dist - p.r_rho()).abs() < 1e-9, "idler centre at {dist} m from the edge");
            if jump_at_part.is_none() {
                // Over the 0.1 ms that holds the part change the rates move by the
                // accelerations' share only (no impact).
                jump_at_part = Some((zd - prev.1).amax());
            }
        }
        prev = (z, zd);
    }
    println!("parts {:?}, touches {:?}", h.edge_parts, h.touches);
    println!("worst |gap| {worst_gap:.2e} m, worst |ΔE| {worst_energy:.2e} J, {on_arc_ms} samples on the arc, rate change over the part change's sample {jump_at_part:?}");
    assert_eq!(h.edge_parts.len(), 1, "one part change: {:?}", h.edge_parts);
    assert_eq!(h.edge_parts[0].1, BeltPart::Idler);
    assert!(on_arc_ms >= 20, "rolled on the arc for {on_arc_ms} samples");
    assert!(worst_gap < 1e-9, "gap {worst_gap:e} m");
    assert!(worst_energy < 1e-9, "energy {worst_energy:e} J");
    assert!(jump_at_part.is_some_and(|j| j < 1e-2), "rates jumped by {jump_at_part:?} at the part change");
}

/// The rigid robot standing on its idler (tread vertical, chassis up) on the step's top face or
/// on the idler's arc over the edge cylinder, rolling at `speed` \[m/s\] along x, its rates
/// projected onto the contact (`FloatingPlant::impact`).
fn standing_on_idler(plant: &FloatingPlant, idler_centre: (f64, f64), speed: f64, contacts: FbContacts) -> (FbCoords<f64>, FbCoords<f64>) {
    let l = plant.params().tread_length();
    let z = FbCoords::new(idler_centre.0, idler_centre.1 + l, core::f64::consts::PI, 0.0, 0.0);
    // Rigid and rolling along x at the idler's centre's speed v: ω = v/r (clockwise positive),
    // and at α = π the sprocket's axis moves at v + ℓ ω; projected onto the contact.
    let w = speed / plant.params().r();
    let guess = FbCoords::new(speed + l * w, 0.0, w, w, w);
    let (zd, _) = plant.impact(&contacts, &z, &guess).unwrap();
    (z, zd)
}

/// Runs the rigid robot for `ms` milliseconds with u = 0 and returns the worst gap of the closed
/// stair contacts, the worst energy change and the largest change of the rates over one 0.1 ms
/// sample.
fn roll(plant: &FloatingPlant, z: FbCoords<f64>, zd: FbCoords<f64>, contacts: FbContacts, ms: usize) -> (FloatingHybrid<'_>, f64, f64, f64) {
    let tol = Tolerances { rtol: 1e-10, atol: 1e-12, ..Tolerances::default() };
    let mut h = FloatingHybrid::from_state(plant, &z, &zd, contacts, tol).unwrap();
    let e0 = plant.energy(&z, &zd);
    let (mut gap, mut energy, mut jump) = (0.0f64, 0.0f64, 0.0f64);
    let mut prev = zd;
    for k in 1..=10 * ms {
        h.advance_sampled(&Input::zeros(), k as f64 * 1e-4, 20, None).unwrap();
        let (z, zd) = h.floating_state();
        for i in (0..sb_sim::floating::POINTS).filter(|&i| h.contacts.touch[i].closed()) {
            let pt = if i == EDGE {
                sb_model::edge_contact::belt_contact(plant.params(), plant.terrain.edge.unwrap(), h.contacts.edge_part, &z, &zd).gap
            } else {
                plant.point(i, &z, &zd).unwrap().gap
            };
            gap = gap.max(pt.abs());
        }
        energy = energy.max((plant.energy(&z, &zd) - e0).abs());
        jump = jump.max((zd - prev).amax());
        prev = zd;
    }
    (h, gap, energy, jump)
}

fn rigid_on_a_step() -> FloatingPlant {
    let mut b = Params::<f64>::builder();
    b.mu_s = 1e4;
    b.c_s = 1e4;
    let mut plant = FloatingPlant::new(b.build().unwrap());
    plant.model.mu_edge = 1e6;
    plant.model.mu_floor = 1e6;
    plant.terrain.top_face = true;
    plant.terrain.floor = Some(plant.params().rho() - 0.178);
    plant
}

/// The idler on its arc just right of the edge cylinder's top, rolling left (−x): its contact
/// reaches the top and the idler goes on on the top face, the edge contact let go at the same
/// instant, with no impact; it then rolls on the face.
#[test]
fn the_idler_rolls_over_the_edge_onto_the_top_face() {
    let plant = rigid_on_a_step();
    let p = *plant.params();
    let beta = 2f64.to_radians();
    let centre = (p.r_rho() * beta.sin(), p.r_rho() * beta.cos());
    let mut c = FbContacts::new(Contacts::stuck(), [Touch::Open; sb_sim::floating::POINTS]);
    c.touch[EDGE] = Touch::Rolling;
    c.edge_part = BeltPart::Idler;
    let (z, zd) = standing_on_idler(&plant, centre, -0.3, c);
    let (h, gap, energy, jump) = roll(&plant, z, zd, c, 30);
    println!("touches {:?}, parts {:?}; worst |gap| {gap:.2e} m, |ΔE| {energy:.2e} J, rate change a sample {jump:.2e}", h.touches, h.edge_parts);
    let idler_on = h.touches.iter().find(|e| e.point == 2).expect("the idler lands on the face");
    let edge_off = h.touches.iter().find(|e| e.point == EDGE).expect("the edge lets go");
    assert_eq!((idler_on.from, idler_on.to, edge_off.from, edge_off.to), (Touch::Open, Touch::Rolling, Touch::Rolling, Touch::Open));
    assert!((idler_on.t - edge_off.t).abs() < 1e-15 && idler_on.t > 1e-3, "hand-over at {} and {}", idler_on.t, edge_off.t);
    assert_eq!(h.touches.len(), 2, "{:?}", h.touches);
    assert_eq!(h.contacts.touch, [Touch::Open, Touch::Open, Touch::Rolling, Touch::Open]);
    let (z_end, _) = h.floating_state();
    let x_idler = z_end[0] + p.tread_length() * z_end[2].sin();
    println!("the idler's lowest point at x = {x_idler:.5} m at the end");
    assert!(x_idler < -5e-4, "the idler rolled onto the face: x = {x_idler} m");
    assert!(gap < 1e-9 && energy < 1e-9, "gap {gap:e} m, energy {energy:e} J");
    assert!(jump < 5e-3, "the rates jumped by {jump:e} in a sample");
}

/// The reverse: the idler on the top face 3 mm short of its end, rolling right (+x), goes on on
/// its arc over the edge cylinder at the face's end, with no impact.
#[test]
fn the_idler_rolls_off_the_top_face_onto_the_edge() {
    let plant = rigid_on_a_step();
    let p = *plant.params();
    let centre = (-0.003, p.rho() + p.r());
    let mut c = FbContacts::new(Contacts::stuck(), [Touch::Open; sb_sim::floating::POINTS]);
    c.touch[2] = Touch::Rolling;
    let (z, zd) = standing_on_idler(&plant, centre, 0.3, c);
    let (h, gap, energy, jump) = roll(&plant, z, zd, c, 30);
    println!("touches {:?}, parts {:?}; worst |gap| {gap:.2e} m, |ΔE| {energy:.2e} J, rate change a sample {jump:.2e}", h.touches, h.edge_parts);
    let idler_off = h.touches.iter().find(|e| e.point == 2).expect("the idler leaves the face");
    let edge_on = h.touches.iter().find(|e| e.point == EDGE).expect("the edge takes it");
    assert_eq!((idler_off.from, idler_off.to, edge_on.from, edge_on.to), (Touch::Rolling, Touch::Open, Touch::Open, Touch::Rolling));
    assert!((idler_off.t - edge_on.t).abs() < 1e-15 && idler_off.t > 1e-3);
    assert_eq!((h.contacts.touch[EDGE], h.contacts.edge_part), (Touch::Rolling, BeltPart::Idler));
    assert_eq!(h.edge_parts, [(edge_on.t, BeltPart::Idler)]);
    assert_eq!(h.touches.len(), 2, "{:?}", h.touches);
    assert!(gap < 1e-9 && energy < 1e-9, "gap {gap:e} m, energy {energy:e} J");
    assert!(jump < 5e-3, "the rates jumped by {jump:e} in a sample");
}
