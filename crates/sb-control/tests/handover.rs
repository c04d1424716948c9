//! The hand-over between two laws at a sprocket angle (`sb_control::handover`), on synthetic
//! estimates and gains, f64 and f32:
//! - at the hand-over the incoming law's feedback is the outgoing law's had it gone on (the
//!   integral state handed over), to rounding, with gains scheduled in φ* too;
//! - the hysteresis band keeps an estimate jittering about the angle on one side;
//! - either direction; a nested chain (edge → arc → face) reports each law's support in turn;
//! - a non-finite estimate or reference hands nothing over and the command is the safe one; bad
//!   settings are refused.

use nalgebra::SMatrix;
use sb_control::handover::{Bumpless, Direction, HandOver, InvalidHandOver, OnSupport, Side};
use sb_control::{Controller, ControllerSettings, GainSchedule, Law, Reference, Support};
use sb_model::{Input, Real, State};

/// A gain with an invertible ξ block, different for each `seed`.
fn gain<T: Real>(seed: f64) -> SMatrix<T, 2, 8> {
    SMatrix::from_fn(|i, j| {
        let v = ((i * 8 + j) as f64 * 0.37 + seed).sin() * 2.0 + if j >= 6 && i == j - 6 { 3.0 } else { 0.0 };
        T::lit(v)
    })
}

fn controller<T: Real>(seed: f64) -> Controller<T, 1> {
    Controller::new(GainSchedule::constant(gain(seed)), ControllerSettings::default())
}

/// A two-point schedule in φ* (gains `seed` at φ* = 0 and `seed` + 0.7 at φ* = 1).
fn scheduled<T: Real>(seed: f64) -> Controller<T, 2> {
    Controller::new(GainSchedule { phi: [T::zero(), T::one()], k: [gain(seed), gain(seed + 0.7)] }, ControllerSettings::default())
}

fn reference<T: Real>() -> Reference<T> {
    Reference { x: State::zeros(), u: Input::new(T::lit(0.1), T::lit(-0.05)) }
}

fn estimate<T: Real>(phi: f64) -> State<T> {
    let l = T::lit;
    State::new(l(phi), l(0.01), l(-0.02), l(0.003), l(0.0), l(0.001))
}

#[test]
fn the_incoming_law_continues_the_outgoing_ones_feedback() {
    let mut h = HandOver::new(controller::<f64>(0.0), controller::<f64>(1.3), 0.0, 0.01, Direction::Decreasing).unwrap();
    let r = reference();
    // Before: ξ builds up over a few steps.
    for _ in 0..20 {
        h.step(&estimate(0.05), &r);
    }
    assert_eq!(h.side(), Side::Before);
    assert!(h.before.integral().amax() > 1e-4, "xi {:?}", h.before.integral());
    // The outgoing law, had it gone on at the hand-over's step.
    let mut kept = h.before;
    let x = estimate(-0.05);
    let outgoing = kept.step(&x, &r);
    let incoming = h.step(&x, &r);
    assert_eq!((h.side(), h.hand_overs()), (Side::After, 1));
    let d = (outgoing.u_feedback - incoming.u_feedback).amax();
    println!("feedback at the hand-over: outgoing {:?}, incoming {:?}, |diff| {d:.1e}", outgoing.u_feedback.as_slice(), incoming.u_feedback.as_slice());
    assert!(d < 1e-12, "{d}");
    // Not a trivial match: the incoming law's own integral state was zero, with which its
    // feedback would have differed.
    let mut cold = controller::<f64>(1.3);
    assert!((cold.step(&x, &r).u_feedback - outgoing.u_feedback).amax() > 1e-3);
    // Scheduled gains, taken at the reference's φ* (0.3), not at the estimate's φ: the same.
    let mut s = HandOver::new(scheduled::<f64>(0.0), scheduled::<f64>(1.3), 0.0, 0.01, Direction::Decreasing).unwrap();
    let r3 = Reference { x: State::new(0.3, 0.0, 0.0, 0.0, 0.0, 0.0), ..r };
    for _ in 0..20 {
        s.step(&estimate(0.05), &r3);
    }
    let mut kept_s = s.before;
    let (a, b) = (kept_s.step(&x, &r3), s.step(&x, &r3));
    assert_eq!(s.side(), Side::After);
    assert!((a.u_feedback - b.u_feedback).amax() < 1e-12, "{:?} vs {:?}", a.u_feedback, b.u_feedback);
    assert!((s.before.gain_at(0.3) - s.before.gain_at(-0.05)).amax() > 0.1, "the schedule varies");
    // f32 to its rounding.
    let mut h32 = HandOver::new(controller::<f32>(0.0), controller::<f32>(1.3), 0.0, 0.01, Direction::Decreasing).unwrap();
    let r32 = reference::<f32>();
    for _ in 0..20 {
        h32.step(&estimate(0.05), &r32);
    }
    let mut kept32 = h32.before;
    let x32 = estimate::<f32>(-0.05);
    let d32 = (kept32.step(&x32, &r32).u_feedback - h32.step(&x32, &r32).u_feedback).amax();
    assert!(d32 < 1e-5, "{d32}");
}

#[test]
fn the_hysteresis_keeps_a_jittering_estimate_on_one_side() {
    let mut h = HandOver::new(controller::<f64>(0.0), controller::<f64>(1.3), 0.0, 0.01, Direction::Decreasing).unwrap();
    let r = reference();
    // Inside the band from before: no hand-over.
    for k in 0..50 {
        h.step(&estimate(if k % 2 == 0 { 0.009 } else { -0.009 }), &r);
    }
    assert_eq!((h.side(), h.hand_overs()), (Side::Before, 0));
    h.step(&estimate(-0.011), &r);
    assert_eq!((h.side(), h.hand_overs()), (Side::After, 1));
    for k in 0..50 {
        h.step(&estimate(if k % 2 == 0 { 0.009 } else { -0.009 }), &r);
    }
    assert_eq!((h.side(), h.hand_overs()), (Side::After, 1));
    // Back past the band: the first law again.
    h.step(&estimate(0.011), &r);
    assert_eq!((h.side(), h.hand_overs()), (Side::Before, 2));
    // Increasing: the same at +φ, there and back.
    let mut up = HandOver::new(controller::<f64>(0.0), controller::<f64>(1.3), 0.2, 0.01, Direction::Increasing).unwrap();
    for phi in [0.205, 0.195, 0.209] {
        up.step(&estimate(phi), &r);
        assert_eq!(up.side(), Side::Before, "{phi}");
    }
    up.step(&estimate(0.215), &r);
    assert_eq!((up.side(), up.hand_overs()), (Side::After, 1));
    for phi in [0.195, 0.205, 0.191] {
        up.step(&estimate(phi), &r);
        assert_eq!(up.side(), Side::After, "{phi}");
    }
    up.step(&estimate(0.189), &r);
    assert_eq!((up.side(), up.hand_overs()), (Side::Before, 2));
}

#[test]
fn a_chain_reports_each_laws_support() {
    let face = OnSupport { law: controller::<f64>(2.1), support: Support::Floor };
    let arc = HandOver::new(controller::<f64>(1.3), face, -1.0, 0.005, Direction::Decreasing).unwrap();
    let mut chain = HandOver::new(controller::<f64>(0.0), arc, 0.0, 0.005, Direction::Decreasing).unwrap();
    let r = reference();
    let mut seen = Vec::new();
    for k in 0..30usize {
        let phi = 0.5 - 0.06 * k as f64;
        chain.step(&estimate(phi), &r);
        let state = (chain.side(), chain.after.side(), chain.support());
        if seen.last().map(|s: &(usize, _)| s.1) != Some(state) {
            seen.push((k, state));
        }
    }
    // The edge law to φ = 0 − 0.005 (k = 9: φ −0.04), the arc law to −1 − 0.005 (k = 26: −1.06),
    // then the face law on the floor's filter.
    assert_eq!(
        seen,
        vec![
            (0, (Side::Before, Side::Before, Support::Edge)),
            (9, (Side::After, Side::Before, Support::Edge)),
            (26, (Side::After, Side::After, Support::Floor)),
        ]
    );
    assert_eq!((chain.hand_overs(), chain.after.hand_overs()), (1, 1));
    // The chain's gain is the face law's now.
    assert_eq!(chain.gain_at(0.0), gain::<f64>(2.1));
}

#[test]
fn a_bad_estimate_hands_nothing_over_and_bad_settings_are_refused() {
    let mut h = HandOver::new(controller::<f64>(0.0), controller::<f64>(1.3), 0.0, 0.01, Direction::Decreasing).unwrap();
    let r = reference();
    let mut bad = estimate::<f64>(-0.5);
    bad[2] = f64::NAN;
    let c = h.step(&bad, &r);
    assert_eq!((h.side(), h.hand_overs()), (Side::Before, 0));
    assert!(c.faults.safe_stop() && c.u == Input::zeros());
    let mut bad_ref = reference::<f64>();
    bad_ref.u[1] = f64::INFINITY;
    let c = h.step(&estimate(-0.5), &bad_ref);
    assert_eq!((h.side(), h.hand_overs()), (Side::Before, 0));
    assert!(c.faults.safe_stop() && c.u == Input::zeros());
    assert_eq!(HandOver::new(controller::<f64>(0.0), controller::<f64>(1.3), f64::NAN, 0.01, Direction::Decreasing).err(), Some(InvalidHandOver));
    assert_eq!(HandOver::new(controller::<f64>(0.0), controller::<f64>(1.3), 0.0, -0.01, Direction::Decreasing).err(), Some(InvalidHandOver));
}
