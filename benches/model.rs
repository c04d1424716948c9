//! The model: projected accelerations (eq 12) with constraint forces, per contact mode, by the
//! reference projection and by the simulator's closed form.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector4};
use std::hint::black_box;
use switchblade::model::friction::FrictionLaw;
use switchblade::model::mode_dynamics::{MassAndBias, mode_dynamics};
use switchblade::model::{Mode, Params, projected_dynamics};

fn bench(c: &mut Criterion) {
    let p = Params::<f64>::switchblade();
    let q = Vector4::new(0.11, -0.3, 1.5, 1.7);
    let qd = Vector4::new(0.02, 0.4, -0.1, 0.3);
    let u = Vector2::new(0.1, -0.2);
    let mut g = c.benchmark_group("projected_dynamics");
    for mode in Mode::ALL {
        g.bench_function(mode.name(), |b| {
            b.iter(|| black_box(projected_dynamics(&p, mode, black_box(&q), black_box(&qd), &u, FrictionLaw::Coulomb)))
        });
    }
    let p32 = Params::<f32>::switchblade();
    let (q32, qd32, u32) = (q.cast::<f32>(), qd.cast::<f32>(), u.cast::<f32>());
    g.bench_function("NS f32", |b| {
        b.iter(|| black_box(projected_dynamics(&p32, Mode::NoSlip, black_box(&q32), &qd32, &u32, FrictionLaw::Coulomb)))
    });
    g.finish();
    // The simulator's path: M and F from one sin_cos pair per angle, the mode's system in closed
    // form (sb-model mode_dynamics), with the constraint forces.
    let mut g = c.benchmark_group("mode_dynamics");
    let force = [0.3, -0.1, 0.2, 0.05];
    for mode in Mode::ALL {
        g.bench_function(mode.name(), |b| {
            b.iter(|| {
                let mb = MassAndBias::new(&p, black_box(&q), black_box(&qd));
                black_box(mode_dynamics(&p, mode, &mb.m, black_box(&force), true))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
