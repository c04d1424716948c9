//! Simulation: the 10 s `balance` scenario closed loop (target: 10 s simulated in under 1 ms,
//! i.e. faster than 10 000× real time), with the sensor models and with ideal sensors, each with
//! its design (gains, Kalman filter) and with the design shared as in a study, and a
//! Monte Carlo sweep of 1 000 runs over noise seeds and parameters on sb-sim's rayon sweep with
//! one thread and with every core (at least two).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use switchblade::sim::scenario::{Kind, Scenario, simulate};

/// A sweep of `n` balance runs with the sensor models, seeds 1..=n and stall torques spread over
/// ±10 %, on sb-sim's rayon sweep with `threads` threads (what studies run). Returns how many
/// completed.
fn sweep(n: usize, threads: usize) -> usize {
    let points: Vec<Scenario> = (0..n)
        .map(|i| {
            let mut s = Scenario::preset(Kind::Balance);
            s.seed = i as u64 + 1;
            let k = 0.9 + 0.2 * (i as f64 / n as f64);
            s.params.sigma_s *= k;
            s.params.sigma_t /= k;
            s
        })
        .collect();
    let results = switchblade::sim::sweep::run(&points, Some(threads)).expect("a thread pool");
    results.iter().filter(|r| r.as_ref().is_ok_and(|s| s.completed)).count()
}

fn bench(c: &mut Criterion) {
    // Every iteration is a whole run, its design included, as before the design memo: with the
    // memo on, the repeated identical runs would skip their design after the first.
    switchblade::sim::memo::set_enabled(false);
    let mut g = c.benchmark_group("simulation");
    g.sample_size(10);
    for ideal in [false, true] {
        let mut s = Scenario::preset(Kind::Balance);
        s.ideal_sensors = ideal;
        let name = if ideal { "balance 10 s, ideal sensors" } else { "balance 10 s, sensor models" };
        g.bench_function(name, |b| b.iter(|| black_box(simulate(black_box(&s)).unwrap())));
    }
    // The same runs as a study makes them: the design of this robot is shared (the memo, warmed by
    // one run), so an iteration is the simulation alone. This is also the work the SciPy
    // reference does (it reads its gains from a fixture).
    switchblade::sim::memo::set_enabled(true);
    for ideal in [false, true] {
        let mut s = Scenario::preset(Kind::Balance);
        s.ideal_sensors = ideal;
        simulate(&s).unwrap();
        let name = if ideal { "balance 10 s, ideal sensors, design shared" } else { "balance 10 s, sensor models, design shared" };
        g.bench_function(name, |b| b.iter(|| black_box(simulate(black_box(&s)).unwrap())));
    }
    // The modelled sensors with the true angles sampled every 0.5 ms (the default before
    // 2026-12-15) instead of the edges at the exact crossings of the dense output
    // (sb_sim::edge_timing).
    let s = Scenario { edge_timing: Some(switchblade::sim::edge_timing::EdgeTiming::Sampled), ..Scenario::preset(Kind::Balance) };
    simulate(&s).unwrap();
    g.bench_function("balance 10 s, sensor models, sampled edges, design shared", |b| b.iter(|| black_box(simulate(black_box(&s)).unwrap())));
    // What the floating base's contact solution costs on the same run (issue 16): the same
    // trajectory to 5e-10 rad, from the floating plant held on the edge.
    let s = Scenario { ideal_sensors: true, floating_base: true, ..Scenario::preset(Kind::Balance) };
    simulate(&s).unwrap();
    g.bench_function("balance 10 s, ideal sensors, design shared, floating base", |b| b.iter(|| black_box(simulate(black_box(&s)).unwrap())));
    switchblade::sim::memo::set_enabled(false);
    g.finish();
    // The sweep: 1 000 runs a sample, so fewer samples over a longer window.
    let mut g = c.benchmark_group("simulation");
    g.sample_size(10).measurement_time(std::time::Duration::from_secs(20)).warm_up_time(std::time::Duration::from_secs(1));
    let cores = std::thread::available_parallelism().map_or(1, usize::from).max(2);
    let n = 1000;
    assert_eq!(sweep(50, 1), sweep(50, cores), "the sweep's result depends on the thread count");
    g.bench_function(format!("sweep {n} runs, 1 thread"), |b| b.iter(|| black_box(sweep(n, 1))));
    g.bench_function(format!("sweep {n} runs, {cores} threads"), |b| b.iter(|| black_box(sweep(n, cores))));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
