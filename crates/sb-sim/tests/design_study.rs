//! The design study of issue 14 on small settings: candidates get their own plan, the closed
//! loop counts seeds and drawn plants, the result does not depend on the thread count, and bad
//! settings are named.
use sb_sim::design_study::{CHANGES, StudySettings, candidates, margin_map, report, robot, run};

#[test]
fn candidates_cover_every_single_change_and_pair() {
    let c = candidates();
    let singles = CHANGES.len() * 4;
    let pairs = CHANGES.len() * (CHANGES.len() - 1) / 2 * 16;
    assert_eq!(c.len(), 1 + singles + pairs);
    assert!(c[0].is_empty());
    assert!(c.iter().filter(|x| x.len() == 2).all(|x| x[0].0 != x[1].0));
    // A timing belt lowers static and kinetic friction together.
    let b = robot(&[("mu_k", 0.5), ("c_T", 0.5)]).unwrap();
    let t = sb_model::ParamsBuilder::default();
    assert_eq!((b.mu_k, b.mu_s, b.c_t, b.c_s), (t.mu_k * 0.5, t.mu_s * 0.5, t.c_t * 0.5, t.c_s * 0.5));
    assert!(robot(&[("wheels", 2.0)]).is_err());
}

#[test]
fn a_small_study_plans_each_candidate_and_flies_it() {
    let list = vec![vec![], vec![("sigma_S", 2.0)], vec![("sigma_S", 0.5)], vec![("m_C", 0.5), ("L_C", 1.5)]];
    let s = StudySettings { seeds: 2, draws: 2, ..StudySettings::default() };
    let one = run(&list, &s, Some(1)).unwrap();
    let two = run(&list, &s, Some(2)).unwrap();
    assert_eq!(one, two, "the thread count changes nothing");
    // Each candidate's margin is the planner's for that robot.
    for r in &one {
        let p = robot(&r.changes).unwrap().build::<f64>().unwrap();
        let direct = sb_control::planner::plan(&p, &sb_model::Stair::residential(), &Default::default()).map(|pl| pl.worst_margin);
        assert_eq!(r.margin.as_ref().ok(), direct.as_ref().ok(), "{}", r.label());
        assert!((r.size - r.changes.iter().map(|(_, f): &(&str, f64)| f.ln().abs()).sum::<f64>()).abs() < 1e-15);
    }
    // A stronger motor keeps more margin; a weaker one has none, and is not flown as if it had.
    assert!(one[1].margin.as_ref().unwrap() > one[0].margin.as_ref().unwrap());
    assert!(*one[2].margin.as_ref().unwrap() < 0.0);
    assert_eq!(one[0].seeds.1, 2);
    assert_eq!(one[0].draws.1, 2);
    assert!(one[1].seeds.0 == 2, "sigma_S x2 climbs its plan: {:?}", one[1]);
    let text = report(&one, &s);
    assert!(text.contains("| sigma_S x2 |") && text.contains("- Table I: margin"), "{text}");
    assert!(text.contains("smallest single change that climbs: sigma_S x2") || text.contains("smallest single change that climbs: sigma_S x0.5") || !one[1].climbs(), "{text}");
}

#[test]
fn bad_settings_are_named_and_maps_mark_missing_plans() {
    let s = StudySettings { rise: 0.5, ..StudySettings::default() };
    assert!(run(&[vec![]], &s, Some(1)).unwrap_err().contains("impossible stair"));
    let s = StudySettings { spread: 1.5, ..StudySettings::default() };
    assert!(run(&[vec![]], &s, Some(1)).unwrap_err().contains("spread"));
    let map = margin_map(&[1.0], &[0.178, 0.31], 0.279);
    assert_eq!(map.len(), CHANGES.len() * 2);
    // 0.31 m has no start for any of these robots at the default grid.
    assert!(map.iter().filter(|r| r.2 == 0.31).all(|r| r.3.is_nan()));
    assert!(map.iter().filter(|r| r.2 == 0.178).all(|r| r.3.is_finite()));
}

/// Told the edge's friction, the study plans only where the treads can perch: with rubber on
/// wood (μ = 0.8) the Table I robot and σ_S × 2 have no climb of the residential stair (no
/// start), with μ = 1.2 both do, within |α* − 90°| ≤ atan 1.2, and σ_S × 2 flies it.
#[test]
fn the_edge_friction_narrows_the_plans() {
    let list = vec![vec![], vec![("sigma_S", 2.0)]];
    let rubber = run(&list, &StudySettings { seeds: 1, draws: 1, edge_friction: Some(0.8), ..StudySettings::default() }, Some(1)).unwrap();
    for r in &rubber {
        assert!(r.margin.as_ref().is_err_and(|e| e.contains("no climb can start")), "{}: {:?}", r.label(), r.margin);
        assert_eq!(r.seeds.1, 0, "nothing to fly without a plan");
    }
    let s = StudySettings { seeds: 2, draws: 1, edge_friction: Some(1.2), ..StudySettings::default() };
    let grip = run(&list, &s, Some(1)).unwrap();
    assert!(grip.iter().all(|r| r.margin.is_ok()), "{grip:?}");
    assert_eq!(grip[1].seeds, (2, 2), "sigma_S x2 climbs its plan");
    let p = robot(&[("sigma_S", 2.0)]).unwrap().build::<f64>().unwrap();
    let plan = sb_control::planner::plan(&p, &sb_model::Stair::residential(), &s.plan_settings()).unwrap();
    assert!(plan.path.alpha_range().1 <= 90f64.to_radians() + 1.2f64.atan() + 1e-12);
}
