//! The runtime step: bounded and finite for any input, safe on faults, anti-windup, and it
//! stabilizes the linear plant it was designed for.

use nalgebra::{SMatrix, SVector, Vector2};
use proptest::prelude::*;
use sb_control::{
    Controller, ControllerSettings, DesignSettings, FrictionCompensator, GainSchedule, Reference, design,
};
use sb_model::{Params, State, horizontal_equilibrium};

fn horizontal() -> (sb_control::Design<f64>, Reference<f64>) {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    (design(&p, &e, &DesignSettings::default()).unwrap(), Reference::from(e))
}

fn controller<T: sb_model::Real>(k: SMatrix<f64, 2, 8>, friction: bool) -> Controller<T, 5> {
    let mut settings = ControllerSettings::<T>::default();
    if !friction {
        settings.friction = FrictionCompensator::off();
    }
    Controller::new(GainSchedule::<f64, 5>::constant(k).cast(), settings)
}

fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => prop::num::f64::ANY,
        1 => Just(1e300),
    ]
}

macro_rules! bounded_for_any_input {
    ($name:ident, $t:ty) => {
        proptest! {
            #[test]
            fn $name(x in prop::array::uniform6(any_value()), r in prop::array::uniform8(any_value()), steps in 1..20usize) {
                let (d, _) = horizontal();
                let mut c = controller::<$t>(d.k_paper(), true);
                let x = State::<$t>::from_fn(|i, _| x[i] as $t);
                let reference = Reference {
                    x: State::<$t>::from_fn(|i, _| r[i] as $t),
                    u: Vector2::new(r[6] as $t, r[7] as $t),
                };
                for _ in 0..steps {
                    let cmd = c.step(&x, &reference);
                    prop_assert!(cmd.u.iter().all(|u| u.is_finite() && u.abs() <= 1.0), "u = {:?}", cmd.u);
                    prop_assert!(c.integral().iter().all(|v| v.is_finite()));
                    let bad = !x.iter().all(|v| v.is_finite()) || !reference.x.iter().chain(reference.u.iter()).all(|v| v.is_finite());
                    if bad {
                        prop_assert!(cmd.faults.safe_stop());
                        prop_assert_eq!(cmd.u, Vector2::zeros());
                    }
                }
            }
        }
    };
}
bounded_for_any_input!(command_bounded_and_finite_for_any_input_f64, f64);
bounded_for_any_input!(command_bounded_and_finite_for_any_input_f32, f32);

#[test]
fn at_the_reference_the_command_is_the_feedforward() {
    let (d, r) = horizontal();
    let mut c = controller::<f64>(d.k_paper(), true);
    let cmd = c.step(&r.x, &r);
    assert_eq!(cmd.u, r.u);
    assert_eq!(cmd.faults, sb_control::Faults::default());
}

#[test]
fn a_fault_keeps_the_integral_and_stops_the_motors() {
    let (d, r) = horizontal();
    let mut c = controller::<f64>(d.k_paper(), false);
    let mut x = r.x;
    x[0] += 0.01;
    c.step(&x, &r);
    let xi = c.integral();
    assert!(xi[0] != 0.0);
    let mut bad = x;
    bad[4] = f64::NAN;
    let cmd = c.step(&bad, &r);
    assert!(cmd.faults.non_finite_estimate && cmd.u == Vector2::zeros());
    assert_eq!(c.integral(), xi);
}

/// A set integral state continues another law's command (the bumpless hand-over): the
/// command at the same x̃ equals K x̄ with the set ξ; it is held to the integral limit, and a
/// non-finite one is ignored.
#[test]
fn a_set_integral_enters_the_command_and_is_bounded() {
    let (d, r) = horizontal();
    let mut c = controller::<f64>(d.k_paper(), false);
    let mut x = r.x;
    x[1] += 0.002;
    c.set_integral(Vector2::new(0.003, -0.001));
    let cmd = c.step(&x, &r);
    let k = d.k_paper();
    let want = k.fixed_columns::<6>(0) * (x - r.x) + k.fixed_columns::<2>(6) * Vector2::new(0.003, -0.001) + r.u;
    assert!((cmd.u - want).amax() < 1e-15, "{:?} vs {want:?}", cmd.u);
    let lim = c.settings().integral_limit;
    c.set_integral(Vector2::new(10.0 * lim, -10.0 * lim));
    assert_eq!(c.integral(), Vector2::new(lim, -lim));
    c.set_integral(Vector2::new(f64::NAN, 0.0));
    assert_eq!(c.integral(), Vector2::new(lim, -lim));
}

#[test]
fn integral_freezes_while_saturated() {
    let (d, r) = horizontal();
    let mut c = controller::<f64>(d.k_paper(), false);
    let mut x = r.x;
    x[0] += 1.0; // 1 rad of tread error: K₁₁ = 6.5 saturates u₁
    let cmd = c.step(&x, &r);
    assert!(cmd.faults.saturated[0]);
    assert_eq!(c.integral(), Vector2::zeros());
    // A small error integrates at h C x̃.
    let mut x = r.x;
    x[0] += 0.01;
    c.step(&x, &r);
    assert!((c.integral()[0] - 0.01 * 0.01).abs() < 1e-15);
}

#[test]
fn phi_gain_scale_scales_only_the_phi_column() {
    let (d, r) = horizontal();
    let mut full = controller::<f64>(d.k_paper(), false);
    let mut settings = ControllerSettings::<f64> { phi_gain_scale: 0.6, ..ControllerSettings::default() };
    settings.friction = FrictionCompensator::off();
    let mut cut = Controller::new(GainSchedule::<f64, 5>::constant(d.k_paper()), settings);
    let mut x = r.x;
    x[0] += 0.02;
    let a = full.step(&x, &r).u_feedback;
    let b = cut.step(&x, &r).u_feedback;
    assert!((b - a * 0.6).amax() < 1e-15);
    let mut x = r.x;
    x[1] += 0.02;
    assert_eq!(full.step(&x, &r).u_feedback, cut.step(&x, &r).u_feedback);
}

#[test]
fn stabilizes_the_linearized_plant_in_closed_loop() {
    // The design model's own discrete plant, driven by Controller::step (no friction, so the
    // loop is linear): the sign convention, the ξ update and the gain must fit together.
    let (d, r) = horizontal();
    let f6: SMatrix<f64, 6, 6> = d.discrete.f.fixed_view::<6, 6>(0, 0).into_owned();
    let g6: SMatrix<f64, 6, 2> = d.discrete.g.fixed_view::<6, 2>(0, 0).into_owned();
    let mut c = controller::<f64>(d.k_paper(), false);
    let mut x_tilde = SVector::<f64, 6>::new(0.05, -0.03, 0.04, 0.1, 0.0, -0.1);
    let start = x_tilde.norm();
    for _ in 0..6000 {
        let cmd = c.step(&(r.x + x_tilde), &r);
        assert!(!cmd.faults.saturated.iter().any(|s| *s));
        x_tilde = f6 * x_tilde + g6 * (cmd.u - r.u);
    }
    assert!(x_tilde.norm() < 1e-3 * start, "|x~| went from {start} to {}", x_tilde.norm());
    assert!(c.integral().norm() < 1e-2);
}

#[test]
fn f32_step_tracks_f64_step() {
    let (d, r) = horizontal();
    let mut c64 = controller::<f64>(d.k_paper(), true);
    let mut c32 = controller::<f32>(d.k_paper(), true);
    let r32 = Reference { x: r.x.cast::<f32>(), u: r.u.cast::<f32>() };
    for i in 0..200 {
        let s = f64::from(i) * 0.05;
        let mut x = r.x;
        x[0] += 0.01 * s.sin();
        x[2] += 0.005 * (1.3 * s).cos();
        x[3] += 0.1 * s.cos();
        let u64 = c64.step(&x, &r).u;
        let u32 = c32.step(&x.cast::<f32>(), &r32).u;
        assert!((u64 - u32.cast::<f64>()).amax() < 1e-5, "step {i}: {u64} vs {u32}");
    }
}
