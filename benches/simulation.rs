//! Simulation: the 10 s `balance` scenario closed loop (target: 10 s simulated in under 1 ms,
//! i.e. faster than 10 000× real time), with the sensor models and with ideal sensors, and a
//! Monte Carlo sweep over noise seeds and parameters on one thread and on every core.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use switchblade::sim::scenario::{Kind, Scenario, simulate};

/// A sweep of `n` balance runs with seeds and ±10% stall torques, on `threads` threads.
fn sweep(n: usize, threads: usize) -> usize {
    let completed = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for t in 0..threads {
            let completed = &completed;
            scope.spawn(move || {
                for i in (t..n).step_by(threads) {
                    let mut s = Scenario::preset(Kind::Balance);
                    s.seed = i as u64 + 1;
                    let k = 0.9 + 0.2 * (i as f64 / n as f64);
                    s.params.sigma_s *= k;
                    s.params.sigma_t /= k;
                    if simulate(&s).is_ok_and(|o| o.run.end.completed()) {
                        completed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    }
                }
            });
        }
    });
    completed.into_inner()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulation");
    g.sample_size(10);
    for ideal in [false, true] {
        let mut s = Scenario::preset(Kind::Balance);
        s.ideal_sensors = ideal;
        let name = if ideal { "balance 10 s, ideal sensors" } else { "balance 10 s, sensor models" };
        g.bench_function(name, |b| b.iter(|| black_box(simulate(black_box(&s)).unwrap())));
    }
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let n = 40;
    g.bench_function(format!("sweep {n} runs, 1 thread"), |b| b.iter(|| black_box(sweep(n, 1))));
    g.bench_function(format!("sweep {n} runs, {cores} threads"), |b| b.iter(|| black_box(sweep(n, cores))));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
