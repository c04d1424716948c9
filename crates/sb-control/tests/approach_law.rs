//! The approach law (`sb_control::approach`) on its own, with stand-in laws: it drives with the
//! floor law, declares the touch only when the measured sprocket rate stops against a commanded
//! one for `confirm` steps behind the drive, once armed by `arm` steps at the pace (not at a
//! start from rest, not in a sluggish start, not on one noisy step, not slowing while ahead),
//! hands every later step to the next law, and ends in the safe state on a timeout or a
//! non-finite estimate.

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

const SETTINGS: ApproachSettings<f64> = ApproachSettings {
    h: 0.01,
    min_rate: 0.1,
    ratio: 1.0 / 3.0,
    confirm: 3,
    arm: 5,
    timeout: 5.0,
    min_push: 0.0,
};

/// A drive whose commanded sprocket rate eases from 0 to −0.15 rad/s over 1 s (φ* its integral).
fn drive(tau: f64) -> Reference<f64> {
    let s = (tau / 1.0).clamp(0.0, 1.0);
    let phi = if tau < 1.0 {
        -0.15 * (s * s * s - 0.5 * s * s * s * s)
    } else {
        -0.15 * (tau - 0.5)
    };
    Reference {
        x: State::new(phi, 2.86, 0.81, -0.15 * s * s * (3.0 - 2.0 * s), 0.0, 0.0),
        u: Input::zeros(),
    }
}

/// The estimate at sprocket angle φ and rate φ̇.
fn at(phi: f64, phid: f64) -> State<f64> {
    State::new(phi, 2.86, 0.81, phid, 0.0, 0.0)
}

/// The estimate following the drive exactly at step k.
fn following(k: usize) -> State<f64> {
    let r = drive(k as f64 * 0.01);
    at(r.x[0], r.x[3])
}

fn loop_reference() -> Reference<f64> {
    Reference { x: State::zeros(), u: Input::zeros() }
}

#[test]
fn it_drives_until_the_rate_stops_then_hands_over() {
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    // Following the drive (the measured rate is the commanded one), 2 s: still driving.
    for k in 0..200 {
        let c = law.step(&following(k), &loop_reference());
        assert_eq!(c.u[0], 0.2, "step {k}");
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
    // Held where it was at 2 s: two stopped steps are not yet a touch, the third is.
    let held = following(199)[0];
    for k in 0..2 {
        assert_eq!(
            law.step(&at(held, 0.01), &loop_reference()).u[0],
            0.2,
            "stopped step {k}"
        );
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
    assert_eq!(law.step(&at(held, 0.01), &loop_reference()).u[0], -0.5);
    assert_eq!(law.phase(), ApproachPhase::Handed);
    assert!((law.handed_at().unwrap() - 2.02).abs() < 1e-9, "{:?}", law.handed_at());
    // From then on the next law, whatever the rate.
    assert_eq!(law.step(&at(held, -0.15), &loop_reference()).u[0], -0.5);
}

#[test]
fn neither_the_start_from_rest_nor_one_noisy_step_is_a_touch() {
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    // At rest while the commanded rate is still below min_rate (the first ~0.3 s of the ease-in).
    for _ in 0..25 {
        law.step(&at(0.0, 0.0), &loop_reference());
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
    // Then following, with a stopped step every other step: never three in a row.
    for k in 25..300 {
        let x = following(k);
        law.step(
            &if k % 2 == 0 { at(x[0], 0.0) } else { x },
            &loop_reference(),
        );
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
}

#[test]
fn a_sluggish_start_or_a_slowdown_ahead_of_the_drive_is_not_a_touch() {
    // Never at the pace (a third of it, behind the drive): not armed, no touch, for 3 s.
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    let mut phi = 0.0;
    for k in 0..300 {
        let rate = drive(k as f64 * 0.01).x[3] * 0.3;
        phi += rate * 0.01;
        law.step(&at(phi, rate), &loop_reference());
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
    // Armed, then stopping 1 mrad ahead of the drive: not a touch (a slowdown after a surge).
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    for k in 0..150 {
        law.step(&following(k), &loop_reference());
    }
    for k in 150..160 {
        law.step(
            &at(drive(k as f64 * 0.01).x[0] - 0.001, 0.0),
            &loop_reference(),
        );
    }
    assert_eq!(law.phase(), ApproachPhase::Driving);
    // The same stop behind the drive is one.
    for k in 160..163 {
        law.step(
            &at(drive(k as f64 * 0.01).x[0] + 0.001, 0.0),
            &loop_reference(),
        );
    }
    assert_eq!(law.phase(), ApproachPhase::Handed);
}

#[test]
fn no_touch_within_the_timeout_or_a_non_finite_estimate_is_the_safe_state() {
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    let mut last = Command::safe();
    for k in 0..=501 {
        last = law.step(&following(k), &loop_reference());
    }
    assert_eq!(law.phase(), ApproachPhase::Safe(ApproachAbort::Timeout));
    assert_eq!(last.u, Input::zeros());
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), drive, SETTINGS);
    let c = law.step(&State::repeat(f64::NAN), &loop_reference());
    assert_eq!(law.phase(), ApproachPhase::Safe(ApproachAbort::NonFinite));
    assert_eq!(c.u, Input::zeros());
    // And it stays there.
    assert_eq!(
        law.step(&at(0.0, -0.15), &loop_reference()).u,
        Input::zeros()
    );
}

/// A drive that stops on the way and starts again (the later steps' approach:
/// `sb_sim::floating::transfer::approach_from`) arms anew: armed by 2 s at the pace, a stop of
/// the commanded rate disarms it, so a robot lagging the restart (behind the drive, under a
/// third of its rate) is no touch until it has rolled at the pace again for `arm` steps; then a
/// stall is.
#[test]
fn a_drive_that_stops_and_starts_again_arms_anew() {
    // 0.15 rad/s eased in over 1 s, to 2 s; stopped 2-3 s; eased in again over 1 s from 3 s.
    let stop_and_go = |tau: f64| {
        let mut r = drive(tau.min(2.0));
        if tau >= 2.0 {
            r.x[3] = 0.0;
        }
        if tau >= 3.0 {
            let again = drive(tau - 3.0);
            r.x[0] += again.x[0];
            r.x[3] = again.x[3];
        }
        r
    };
    let mut law = Approach::new(Constant(0.2), Constant(-0.5), stop_and_go, SETTINGS);
    let follow = |k: usize| {
        let r = stop_and_go(k as f64 * 0.01);
        at(r.x[0], r.x[3])
    };
    for k in 0..300 {
        law.step(&follow(k), &loop_reference());
    }
    // The restart: the robot lags at a fifth of the commanded rate behind the drive for 1 s.
    for k in 300..400 {
        let r = stop_and_go(k as f64 * 0.01);
        law.step(&at(r.x[0] + 0.01, 0.2 * r.x[3]), &loop_reference());
        assert_eq!(law.phase(), ApproachPhase::Driving, "step {k}: a lagging restart is no touch");
    }
    // At the pace again for `arm` steps, then stalled: the touch, confirmed after 3 steps.
    for k in 400..400 + 5 {
        law.step(&follow(k), &loop_reference());
    }
    let held = follow(404)[0];
    for _ in 0..3 {
        law.step(&at(held, 0.0), &loop_reference());
    }
    assert_eq!(law.phase(), ApproachPhase::Handed);
}

/// `min_push` (the staircase's later steps): a robot stopped behind the drive while the floor
/// law pushes it toward the step with u₁ = −0.03 (its treads' stiction holds it short of the
/// edge) is no touch with `min_push` 0.1, and is one without; pushing with −0.2 (held by the
/// edge), it is a touch either way. (The drive's φ̇* < 0: u₁ < 0 pushes toward the step.)
#[test]
fn a_stop_under_a_weak_push_is_not_a_touch() {
    for (push, min_push, touch) in [(-0.03, 0.1, false), (-0.03, 0.0, true), (-0.2, 0.1, true), (0.2, 0.1, false)] {
        let mut law = Approach::new(Constant(push), Constant(-0.5), drive, ApproachSettings { min_push, ..SETTINGS });
        for k in 0..200 {
            law.step(&following(k), &loop_reference());
        }
        let held = following(199)[0];
        for _ in 0..50 {
            law.step(&at(held, 0.0), &loop_reference());
        }
        let expected = if touch { ApproachPhase::Handed } else { ApproachPhase::Driving };
        assert_eq!(law.phase(), expected, "push {push}, min_push {min_push}");
    }
}
