//! The belt's whole capsule on the floating base (issue 16): the edge contact passes from the
//! lower run onto the idler's arc (`sb_model::edge_contact::belt_contact`, the part's end an
//! event of the floating plant).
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

use sb_model::Params;
use sb_model::edge_contact::BeltPart;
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
