//! A climb on the floating base (issue 16): the planned climb of the residential stair (Table I
//! robot, `switchblade plan`'s path), flown on the floating plant.
//! - With ideal sensors and an edge that grips without limit (μ = 10), it is the edge model's
//!   climb: the same trajectory to 1e-6 rad and the same contact-mode changes.
//! - The edge model's rolling (eq 9) hides a requirement: at rest on the edge at α the contact
//!   force carries the weight, vertical, against a run whose normal leans |α − 90°| from
//!   vertical, so the treads must grip with μ ≥ |cot α|. The planned path ends at α* = 138°
//!   (|cot| = 1.11): the flown climb's peak ratio of friction to normal force is within 10 % of
//!   it (1.089 with ideal sensors), μ = 1.2 climbs, and with μ = 0.8 (rubber on wood) the
//!   treads slide off the edge.

use sb_model::{Params, ParamsBuilder, Stair};
use sb_sim::scenario::{Outcome, Scenario, simulate};

fn planned(mu_edge: f64, floating_base: bool) -> (Outcome, f64) {
    let p = Params::<f64>::switchblade();
    let settings = sb_control::planner::PlanSettings::default();
    let plan = sb_control::planner::plan(&p, &Stair::residential(), &settings).unwrap();
    let (lo, hi) = plan.path.alpha_range();
    let worst_cot = (1.0 / lo.tan()).abs().max((1.0 / hi.tan()).abs());
    let s = Scenario { ideal_sensors: true, floating_base, mu_edge, ..Scenario::planned_climb(ParamsBuilder::default(), &plan, settings) };
    (simulate(&s).unwrap(), worst_cot)
}

#[test]
fn the_planned_climb_is_the_edge_models() {
    let (edge, _) = planned(10.0, false);
    let (floating, _) = planned(10.0, true);
    assert!(edge.run.end.completed() && floating.run.end.completed(), "{} / {}", edge.run.end, floating.run.end);
    let (a, b) = (&edge.run.trace, &floating.run.trace);
    let mut worst = 0.0f64;
    for (qa, qb) in a.q.iter().zip(&b.q) {
        for i in 0..4 {
            worst = worst.max((qa[i] - qb[i]).abs());
        }
    }
    let same = a.events.len() == b.events.len() && a.events.iter().zip(&b.events).all(|(x, y)| (x.kind, x.mode) == (y.kind, y.mode) && (x.t - y.t).abs() < 1e-6);
    println!("planned climb, ideal sensors: max |Δq| {worst:.2e}, mode changes {} vs {}, same sequence {same}; energy residual {:.2e} J", a.events.len(), b.events.len(), floating.run.trace.energy_residual());
    assert!(worst < 1e-6 && same);
    assert!(floating.run.trace.energy_residual().abs() < 1e-8);
}

#[test]
fn perching_on_the_edge_needs_its_friction() {
    let (gripping, worst_cot) = planned(10.0, true);
    let ratio = gripping.run.edge_load.unwrap().max_friction_ratio;
    println!("planned path: static need |cot alpha*| <= {worst_cot:.3}, flown peak {ratio:.4}");
    assert!(ratio > 0.9 * worst_cot && ratio < 1.2 * worst_cot);
    let (rubber, _) = planned(0.8, true);
    println!("mu = 0.8: {}", rubber.run.end);
    assert!(matches!(rubber.run.end, sb_sim::trace::EndReason::LeftTread { .. }), "{}", rubber.run.end);
    let (enough, _) = planned(1.2, true);
    println!("mu = 1.2: {}", enough.run.end);
    assert!(enough.run.end.completed());
}

/// The planner told the edge's friction (`PlanSettings::with_edge_friction`): for rubber on wood
/// (μ = 0.8) the Table I robot has no climb of the residential stair at all (no start: the far
/// end cannot reach the lower floor with α* ≤ 128.7°); with μ = 1.2 it has one, and the floating
/// base flies it with that friction, never needing more than it has.
#[test]
fn a_plan_for_the_edges_friction_climbs_on_the_floating_base() {
    use sb_control::planner::{PlanError, PlanSettings, plan};
    let p = Params::<f64>::switchblade();
    let stair = Stair::residential();
    let rubber = plan(&p, &stair, &PlanSettings::default().with_edge_friction(0.8));
    assert!(matches!(rubber, Err(PlanError::NoStart { .. })), "{rubber:?}");
    let settings = PlanSettings::default().with_edge_friction(1.2);
    let grip = plan(&p, &stair, &settings).unwrap();
    let (_, hi) = grip.path.alpha_range();
    assert!(hi <= 90f64.to_radians() + 1.2f64.atan() + 1e-12);
    let s = Scenario { ideal_sensors: true, floating_base: true, mu_edge: 1.2, ..Scenario::planned_climb(ParamsBuilder::default(), &grip, settings) };
    let o = simulate(&s).unwrap();
    let ratio = o.run.edge_load.unwrap().max_friction_ratio;
    println!("mu 1.2 plan: alpha* up to {:.1} deg, flown on the floating base: {}, peak friction ratio {ratio:.4}", hi.to_degrees(), o.run.end);
    assert!(o.run.end.completed() && ratio <= 1.2);
}
