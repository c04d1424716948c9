//! The design path: the full five-point gain schedule from parameters (linearize, c2d,
//! Riccati at each point; target under 2 ms), one design, and the Riccati solvers compared
//! (doubling vs the plain recursion) on the horizontal equilibrium.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use switchblade::control::riccati::{RiccatiMethod, RiccatiSettings, dlqr};
use switchblade::control::schedule::PAPER_POINTS;
use switchblade::control::{Climb, DesignSettings, NormRule, design, schedule};
use switchblade::model::{Params, horizontal_equilibrium};

fn bench(c: &mut Criterion) {
    let p = Params::<f64>::switchblade();
    let settings = DesignSettings::default();
    let climb = Climb::new(&p, 150f64.to_radians(), 20).unwrap();
    let mut g = c.benchmark_group("design");
    g.bench_function("5-point schedule", |b| {
        b.iter(|| black_box(schedule::<f64, PAPER_POINTS>(&p, black_box(&climb), &settings, NormRule::None).unwrap()))
    });
    let e = horizontal_equilibrium(&p).unwrap();
    g.bench_function("one design (horizontal)", |b| b.iter(|| black_box(design(&p, black_box(&e), &settings).unwrap())));
    let d = design(&p, &e, &settings).unwrap();
    let dd = d.discrete;
    for method in [RiccatiMethod::Doubling, RiccatiMethod::Recursion] {
        let s = RiccatiSettings { method, ..RiccatiSettings::default() };
        let iterations = dlqr(&dd.f, &dd.g, &dd.q, &dd.r, &dd.n, &s).unwrap().iterations;
        g.bench_function(format!("riccati {method:?} ({iterations} iterations)"), |b| {
            b.iter(|| black_box(dlqr(&dd.f, &dd.g, &dd.q, &dd.r, &dd.n, &s).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
