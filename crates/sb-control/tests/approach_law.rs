//! The approach law (`sb_control::approach`) on its own, with stand-in laws: it drives with the
//! floor law, declares the touch only when the measured sprocket rate stops against a commanded
//! one for `confirm` steps (not at a start from rest, not on one noisy step), hands every later
//! step to the next law, and ends in the safe state on a timeout or a non-finite estimate.

use sb_control::approach::{Approach, ApproachAbort, ApproachPhase, ApproachSettings};
use sb_control::{Command, Law, Reference};
use sb_model::{Input, State};

/// A law that always commands `u`.
struct Constant(f64);

impl Law<f64> for Constant {
    fn step(&mut self, _x: &State<f64>, _r: &Reference<f64>) -> Command<f64> {
        let mut c = Command::safe();
        c.u = Input::new(self.0, self.0);
        c.faults = Default::default();
        c
    }
}

const SETTINGS: ApproachSettings<f64> = ApproachSettings { h: 0.01, min_rate: 0.1, ratio: 1.0 / 3.0, confirm: 3, timeout: 5.0 };

/// A drive whose commanded sprocket rate eases from 0 to −0.15 rad/s over 1 s.
fn drive(tau: f64) -> Reference<f64> {
    let s = (tau / 1.0).clamp(0.0, 1.0);
    Reference { x: State::new(0.0, 2.86, 0.81, -0.15 * s * s * (3.0 - 2.0 * s), 0.0, 0.0), u: Input::zeros() }
}

fn estimate(phid: f64) -> State<f64> {
    State::new(0.0, 2.86, 0.81, phid, 0.0, 0.0)
}

fn loop_reference() -> Reference<f64> {
    Reference { x: State::zeros(), u: Input::zeros() }
}

#[test]
fn it_drives_until_the_rate_stops_then_hands_over() {
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    // Following the drive (the measured rate is the commanded one), 2 s: still driving.
    for k in 0..200 {
        let r = drive(k as f64 * 0.01);
        let c = law.step(&estimate(r.x[3]), &loop_reference());
        assert_eq!(c.u[0], 0.2, "step {k}");
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
    // The rate stops: two stopped steps are not yet a touch, the third is.
    for k in 0..2 {
        assert_eq!(law.step(&estimate(0.01), &loop_reference()).u[0], 0.2, "stopped step {k}");
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
    assert_eq!(law.step(&estimate(0.01), &loop_reference()).u[0], -0.5);
    assert_eq!(law.phase(), ApproachPhase::Handed);
    assert!((law.handed_at().unwrap() - 2.02).abs() < 1e-9, "{:?}", law.handed_at());
    // From then on the next law, whatever the rate.
    assert_eq!(law.step(&estimate(-0.15), &loop_reference()).u[0], -0.5);
}

#[test]
fn neither_the_start_from_rest_nor_one_noisy_step_is_a_touch() {
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    // At rest while the commanded rate is still below min_rate (the first ~0.3 s of the ease-in).
    for _ in 0..25 {
        law.step(&estimate(0.0), &loop_reference());
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
    // Then following, with a stopped step every other step: never three in a row.
    for k in 25..300 {
        let r = drive(k as f64 * 0.01);
        let phid = if k % 2 == 0 { 0.0 } else { r.x[3] };
        law.step(&estimate(phid), &loop_reference());
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
}

#[test]
fn no_touch_within_the_timeout_or_a_non_finite_estimate_is_the_safe_state() {
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    let mut last = Command::safe();
    for k in 0..=501 {
        last = law.step(&estimate(drive(k as f64 * 0.01).x[3]), &loop_reference());
    }
    assert_eq!(law.phase(), ApproachPhase::Safe(ApproachAbort::Timeout));
    assert_eq!(last.u, Input::zeros());
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    let c = law.step(&State::repeat(f64::NAN), &loop_reference());
    assert_eq!(law.phase(), ApproachPhase::Safe(ApproachAbort::NonFinite));
    assert_eq!(c.u, Input::zeros());
    // And it stays there.
    assert_eq!(law.step(&estimate(-0.15), &loop_reference()).u, Input::zeros());
}
