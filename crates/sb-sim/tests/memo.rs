//! The design memo (`sb_sim::memo`): a run whose gain schedule and Kalman filter come from the
//! cache is the run that computes them, bit for bit, and robots that differ get their own.
//! (One test: the switch is global to the process.)
use sb_sim::memo;
use sb_sim::scenario::{Kind, simulate};
use sb_sim::study::preset;

#[test]
fn cached_designs_give_the_computed_runs() {
    let mut climb = preset(Kind::Climb);
    climb.duration = 6.0;
    climb.move_time = 5.0;
    let mut balance = preset(Kind::Balance);
    balance.duration = 3.0;
    for s in [climb, balance] {
        check(s);
    }
}

fn check(s: sb_sim::scenario::Scenario) {
    memo::set_enabled(false);
    let computed = simulate(&s).unwrap();
    memo::set_enabled(true);
    let first = simulate(&s).unwrap();
    let cached = simulate(&s).unwrap();
    for run in [&first, &cached] {
        assert_eq!(run.schedule, computed.schedule);
        assert_eq!(run.observer_radius, computed.observer_radius);
        assert_eq!(run.run.trace.q, computed.run.trace.q);
        assert_eq!(run.run.trace.u, computed.run.trace.u);
        assert_eq!(run.run.trace.x_hat, computed.run.trace.x_hat);
        assert_eq!(run.run.end.to_string(), computed.run.end.to_string());
    }
    // Another robot is another design, not a cache hit.
    let mut stronger = s;
    stronger.params.sigma_s = 9.0;
    let other = simulate(&stronger).unwrap();
    assert_ne!(other.schedule, computed.schedule);
    memo::set_enabled(false);
    let other_computed = simulate(&stronger).unwrap();
    assert_eq!(other.run.trace.u, other_computed.run.trace.u);
    memo::set_enabled(true);
}
