//! Why the default gain-schedule rule is "the same weights everywhere" and not the paper's
//! constant ‖K‖ (sb-control `schedule` module docs): the Table I descent completes with the
//! first and falls with the second, while the σ_S = 8 climb completes with both.
use sb_control::NormRule;
use sb_sim::scenario::{Kind, Scenario, simulate};

fn run(kind: Kind, constant: bool, sigma_s: f64, seed: u64) -> bool {
    let mut s = Scenario::preset(kind);
    s.params.sigma_s = sigma_s;
    s.constant_gain_norm = constant;
    s.seed = seed;
    simulate(&s).unwrap().run.end.completed()
}

#[test]
fn the_default_rule_descends_where_the_papers_falls() {
    assert_eq!(NormRule::default(), NormRule::None);
    assert!(!Scenario::preset(Kind::Climb).constant_gain_norm && !Scenario::preset(Kind::Descend).constant_gain_norm);
    for seed in [1, 2, 3] {
        assert!(run(Kind::Descend, false, 4.127, seed), "seed {seed}: the default rule descends");
        assert!(!run(Kind::Descend, true, 4.127, seed), "seed {seed}: constant norm falls on the descent");
        assert!(run(Kind::Climb, false, 8.0, seed) && run(Kind::Climb, true, 8.0, seed), "seed {seed}: climbs either way");
    }
}
