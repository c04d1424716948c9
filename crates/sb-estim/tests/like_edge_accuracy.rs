//! The like-edge estimator (§IV-C-2) on hand-built edge trains whose periods are whole ticks, so
//! "exact" can be checked to 1e-9 relative: constant speed (ideal and asymmetric encoders, slow
//! and fast), direction reversal reads zero, a stopped shaft decays to zero.
//!
//! Tolerances: f64 1e-9 relative (the claim); f32 1e-6 relative (a few ulps of f32).

use sb_estim::{Channel, Edge, EncoderConfig, Levels, LikeEdge, Polarity, VelocityEstimator};

const STEP: u64 = 400_000; // 10 ms at 40 MHz
const FORWARD: [(Channel, Polarity); 4] = [
    (Channel::A, Polarity::Rising),
    (Channel::B, Polarity::Rising),
    (Channel::A, Polarity::Falling),
    (Channel::B, Polarity::Falling),
];

/// Forward edges from levels 00 with the sub-periods `subs` (ticks) repeating, `n` edges from
/// tick `start`.
fn forward_train(start: u64, subs: [u64; 4], n: usize) -> impl Iterator<Item = Edge> {
    let mut tick = start;
    (0..n).map(move |i| {
        tick += subs[i % 4];
        let (c, p) = FORWARD[(i + 1) % 4];
        Edge::new(c, p, tick)
    })
}

/// Pushes `edges` and updates every `STEP` ticks up to `until`; returns (now, velocity) pairs.
fn run<T: sb_estim::Real>(est: &mut LikeEdge<T>, edges: &[Edge], until: u64) -> Vec<(u64, T)> {
    let mut out = Vec::new();
    let mut i = 0;
    let mut now = STEP;
    while now <= until {
        while i < edges.len() && edges[i].tick <= now {
            est.push_edge(edges[i]).unwrap();
            i += 1;
        }
        let r = est.update(now);
        assert!(r.faults.is_empty(), "{:?}", r.faults);
        out.push((now, r.velocity));
        now += STEP;
    }
    out
}

macro_rules! exactness_tests {
    ($mod:ident, $t:ty, $tol:expr) => {
        mod $mod {
            use super::*;

            fn check_exact(subs: [u64; 4]) {
                let config = EncoderConfig::motor_shaft();
                let period: u64 = subs.iter().sum();
                let expected = config.cycle_rad() * config.clock_hz() as f64 / period as f64;
                // Start one edge into the cycle, so the first edge from levels 00 is B↑.
                let edges: Vec<Edge> = forward_train(1_000, subs, 4 * 400).collect();
                let last = edges.last().unwrap().tick;
                let mut est = LikeEdge::<$t>::new(config, Levels { a: true, b: false });
                let readings = run(&mut est, &edges, last);
                let settled = edges[5].tick;
                let mut checked = 0;
                for (now, v) in readings
                    .into_iter()
                    .filter(|(now, _)| *now > settled + STEP)
                {
                    let rel = (f64::from(v) - expected).abs() / expected;
                    assert!(
                        rel < $tol,
                        "now {now}: v = {v}, expected {expected}, rel {rel:e}"
                    );
                    checked += 1;
                }
                assert!(checked > 10);
            }

            #[test]
            fn exact_at_constant_speed_ideal_edges_few_per_step() {
                check_exact([100_000; 4]); // 4 edges per step
            }

            #[test]
            fn exact_at_constant_speed_ideal_edges_under_one_per_step() {
                check_exact([1_000_000; 4]); // 0.4 edges per step
            }

            #[test]
            fn exact_at_constant_speed_ideal_edges_many_per_step() {
                check_exact([10_000; 4]); // 40 edges per step
            }

            #[test]
            fn exact_with_asymmetric_edges() {
                // Duty cycle and phase errors: sub-periods 28 %, 27 %, 18 %, 27 % of the cycle.
                check_exact([28_000, 27_000, 18_000, 27_000]);
                check_exact([280_000, 270_000, 180_000, 270_000]);
                check_exact([2_800_000, 2_700_000, 1_800_000, 2_700_000]);
            }

            #[test]
            fn reversal_reads_zero() {
                let config = EncoderConfig::motor_shaft();
                let mut est = LikeEdge::<$t>::new(config, Levels::default());
                // Forward at 0.4 edges per step: A↑ B↑ A↓ B↓ A↑ B↑ A↓ B↓ A↑ ...
                let mut tick = 0;
                for i in 0..9 {
                    tick += 1_000_000;
                    let (c, p) = FORWARD[i % 4];
                    est.push_edge(Edge::new(c, p, tick)).unwrap();
                }
                let r = est.update(tick + 10);
                assert!(f64::from(r.velocity) > 0.0);
                // Channel A outputs the opposite edge before B outputs any: the shaft turned back.
                tick += 500_000;
                est.push_edge(Edge::new(Channel::A, Polarity::Falling, tick))
                    .unwrap();
                let r = est.update(tick + 10);
                assert_eq!(r.velocity, 0.0, "reversal must read zero");
                assert_eq!(r.counts, 8);
                // Until each edge kind has a period on the new side, the estimate stays zero;
                // then it reads the backward speed exactly.
                let backward = [
                    (Channel::B, Polarity::Rising),
                    (Channel::A, Polarity::Rising),
                    (Channel::B, Polarity::Falling),
                    (Channel::A, Polarity::Falling),
                ];
                let expected = -config.cycle_rad() * config.clock_hz() as f64 / 4_000_000.0;
                for i in 0..12 {
                    tick += 1_000_000;
                    let (c, p) = backward[i % 4];
                    est.push_edge(Edge::new(c, p, tick)).unwrap();
                    let v = f64::from(est.update(tick + 10).velocity);
                    if i < 3 {
                        assert_eq!(v, 0.0, "edge {i} after the reversal");
                    } else if i >= 4 {
                        assert!(
                            ((v - expected) / expected).abs() < $tol,
                            "edge {i}: {v} vs {expected}"
                        );
                    }
                }
            }

            #[test]
            fn stopped_shaft_decays_to_zero() {
                let config = EncoderConfig::motor_shaft();
                let subs = [100_000; 4];
                let v0 = config.cycle_rad() * config.clock_hz() as f64 / 400_000.0;
                let edges: Vec<Edge> = forward_train(0, subs, 40).collect();
                let stop = edges.last().unwrap().tick;
                let mut est = LikeEdge::<$t>::new(config, Levels { a: true, b: false });
                let readings = run(&mut est, &edges, stop + 1000 * STEP);
                let after: Vec<(u64, f64)> = readings
                    .iter()
                    .filter(|(now, _)| *now > stop)
                    .map(|&(n, v)| (n, f64::from(v)))
                    .collect();
                // Non-increasing, positive, below the full-cycle bound, and negligible after 10 s.
                for w in after.windows(2) {
                    assert!(w[1].1 <= w[0].1 && w[1].1 > 0.0);
                }
                let oldest = stop - 300_000;
                for &(now, v) in &after {
                    let bound =
                        config.cycle_rad() * config.clock_hz() as f64 / (now - oldest) as f64;
                    assert!(v <= bound * (1.0 + $tol), "{v} > bound {bound}");
                }
                let (_, last) = *after.last().unwrap();
                assert!(last < 1e-3 * v0, "after 10 s: {last} vs {v0}");
            }
        }
    };
}

exactness_tests!(f64_tests, f64, 1e-9);
exactness_tests!(f32_tests, f32, 1e-6);

#[test]
fn lost_pulse_never_overestimates_and_recovers() {
    // Losing a whole A pulse (A↓ and the next A↑) looks to the decoder like two direction
    // changes: the estimate dips toward zero for a step, never above the true speed, and is exact
    // again once every edge kind has a fresh period. The count is off by one cycle (4 counts).
    let config = EncoderConfig::motor_shaft();
    let mut est = LikeEdge::<f64>::new(config, Levels { a: true, b: false });
    let mut edges: Vec<Edge> = forward_train(0, [100_000; 4], 80).collect();
    let v0 = config.cycle_rad() * config.clock_hz() as f64 / 400_000.0;
    let lost: Vec<usize> = (20..28)
        .filter(|&i| edges[i].channel == Channel::A)
        .take(2)
        .collect();
    for &i in lost.iter().rev() {
        edges.remove(i);
    }
    let loss_tick = edges[20].tick;
    let mut i = 0;
    let mut now = STEP;
    let mut counts = 0;
    while i < edges.len() {
        while i < edges.len() && edges[i].tick <= now {
            est.push_edge(edges[i]).unwrap();
            i += 1;
        }
        let r = est.update(now);
        counts = r.counts;
        assert!(
            r.velocity >= 0.0 && r.velocity <= v0 * (1.0 + 1e-9),
            "now {now}: {}",
            r.velocity
        );
        if now > 2 * STEP && (now < loss_tick || now > loss_tick + 3 * STEP) {
            assert!(
                (r.velocity - v0).abs() / v0 < 1e-9,
                "now {now}: {} vs {v0}",
                r.velocity
            );
        }
        now += STEP;
    }
    assert_eq!(counts, 80 - 4);
}
