//! Sweeps on rayon: the same results on 1 and 2 threads, seed for seed, as the runs one by one;
//! a point with invalid settings is marked and every other point still returns.

use sb_sim::scenario::{Kind, Scenario};
use sb_sim::sweep::{run, summarize};

fn points() -> Vec<Scenario> {
    (0..8)
        .map(|i| {
            let mut s = Scenario::preset(Kind::Balance);
            s.duration = 2.0;
            s.seed = 10 + i;
            s.params.sigma_s *= 0.9 + 0.025 * i as f64;
            if i == 5 {
                s.params.m_c = -1.0; // invalid: a negative mass
            }
            s
        })
        .collect()
}

#[test]
fn the_same_results_on_any_number_of_threads_with_bad_points_marked() {
    let scenarios = points();
    let one = run(&scenarios, Some(1)).unwrap();
    let two = run(&scenarios, Some(2)).unwrap();
    assert_eq!(one, two);
    for (i, (r, s)) in one.iter().zip(&scenarios).enumerate() {
        if i == 5 {
            let e = r.as_ref().unwrap_err();
            assert!(e.contains("m_C"), "{e}");
        } else {
            let summary = r.as_ref().unwrap_or_else(|e| panic!("point {i}: {e}"));
            assert!(summary.completed, "point {i}: {}", summary.end);
            assert_eq!(summary, &summarize(s).unwrap(), "point {i}");
            assert!((summary.t_end - 2.0).abs() < 1e-12);
        }
    }
    // Different seeds give different runs (the sweep does not repeat one).
    assert_ne!(one[0].as_ref().unwrap().rms_tread_rate, one[1].as_ref().unwrap().rms_tread_rate);
    assert!(run(&scenarios, Some(0)).is_err());
}
