//! One 100 Hz firmware step: two like-edge encoder estimators, the IMU complementary filter and
//! fusion, the five-point gain-scheduled LQI controller with the friction compensator.
//! Target (issue 7): under 200 ns per step on the host, f64 and f32.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

#[path = "common.rs"]
mod common;
use common::{FirmwareLoop, imu};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("firmware_step");
    for edges in [0u64, 4] {
        let mut f = FirmwareLoop::<f64>::new();
        let s = imu::<f64>(-0.19);
        g.bench_function(format!("f64, {edges} edges/encoder"), |b| {
            b.iter(|| {
                f.push_edges(edges);
                black_box(f.step(black_box(s)))
            })
        });
        let mut f = FirmwareLoop::<f32>::new();
        let s = imu::<f32>(-0.19);
        g.bench_function(format!("f32, {edges} edges/encoder"), |b| {
            b.iter(|| {
                f.push_edges(edges);
                black_box(f.step(black_box(s)))
            })
        });
    }
    // The same step with the Kalman filter instead of the paper's chain (issue 12).
    for edges in [0u64, 4] {
        let mut f = FirmwareLoop::<f32>::new();
        let s = imu::<f32>(-0.19);
        g.bench_function(format!("f32 Kalman filter, {edges} edges/encoder"), |b| {
            b.iter(|| {
                f.push_edges(edges);
                black_box(f.step_kalman(black_box(s)))
            })
        });
    }
    // The controller alone (no estimator).
    let mut f = FirmwareLoop::<f32>::new();
    let x = f.reference.x;
    g.bench_function("f32, controller step only", |b| b.iter(|| black_box(f.controller.step(black_box(&x), &f.reference))));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
