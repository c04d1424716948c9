//! A static friction bound below the kinetic one (a plant draw with μ_k > μ_s, or c_T > c_s)
//! is ill-posed at rest: the contact can neither stick nor slide, and the simulator used to end
//! such runs as Zeno stick-slip ("mode chattering"). The plant now sticks up to the larger bound
//! (`Plant::tread_static_bound`): such a plant behaves exactly as one whose static bound equals
//! the kinetic one, and the runs that chattered complete.
use sb_sim::scenario::{Kind, Scenario, simulate};

fn climb(extra: &[(&str, f64)]) -> Scenario {
    let mut s = Scenario::preset(Kind::Climb);
    s.params.set("sigma_S", 8.0).unwrap();
    for (k, v) in extra {
        s.params.set(k, *v).unwrap();
    }
    s.ideal_sensors = true;
    s
}

#[test]
fn kinetic_above_static_is_the_same_plant_as_equal_bounds() {
    for (low, equal) in [
        (vec![("mu_k", 0.22)], vec![("mu_k", 0.22), ("mu_s", 0.22)]),
        (vec![("c_T", 2.3)], vec![("c_T", 2.3), ("c_s", 2.3)]),
    ] {
        let a = simulate(&climb(&low)).unwrap();
        let b = simulate(&climb(&equal)).unwrap();
        assert!(a.run.end.completed(), "{low:?}: {}", a.run.end);
        assert_eq!(a.run.trace.q, b.run.trace.q, "{low:?}");
        assert_eq!(a.run.trace.events.len(), b.run.trace.events.len());
        // Stick-slip still happens (the treads stick and break away), it just does not chatter.
        assert!(a.run.trace.events.len() > 2, "{} events", a.run.trace.events.len());
    }
}

#[test]
fn static_above_kinetic_still_holds_longer() {
    // The rule only lifts a static bound that is too low: μ_s > μ_k keeps its own bound, and
    // the treads spend more time stuck than with μ_s = μ_k.
    let equal = simulate(&climb(&[])).unwrap();
    let sticky = simulate(&climb(&[("mu_s", 0.30)])).unwrap();
    let stuck = |o: &sb_sim::scenario::Outcome| {
        let m = o.run.trace.mode_time;
        m[sb_model::Mode::Tread.index()] + m[sb_model::Mode::TreadChassis.index()]
    };
    assert!(stuck(&sticky) > stuck(&equal), "{} vs {}", stuck(&sticky), stuck(&equal));
}
