//! The maneuver's phases watched (`sb_control::sequence`), on a three-law hand-over chain and
//! synthetic estimates, f64 and f32:
//! - the phase follows the chain's hand-overs on the estimate's φ, and each phase's first entry
//!   is recorded;
//! - a phase not left by its deadline, a tracking error beyond the limit, or a non-finite
//!   estimate stops the maneuver in the safe state (u = 0) with the reason, and it stays there;
//! - bad settings (and a phase count that is not the law's) are refused.

use nalgebra::SMatrix;
use sb_control::handover::{Direction, HandOver, OnSupport};
use sb_control::sequence::{Abort, InvalidWatch, Phased, Progress, Sequence, Watch};
use sb_control::{Controller, ControllerSettings, GainSchedule, Law, Reference, Support};
use sb_model::{Input, Real, State};

type Chain<T> = HandOver<T, Controller<T, 1>, HandOver<T, Controller<T, 1>, OnSupport<Controller<T, 1>>>>;

fn gain<T: Real>(seed: f64) -> SMatrix<T, 2, 8> {
    SMatrix::from_fn(|i, j| T::lit(((i * 8 + j) as f64 * 0.37 + seed).sin() * 0.2 + if j >= 6 && i == j - 6 { 1.0 } else { 0.0 }))
}

fn controller<T: Real>(seed: f64) -> Controller<T, 1> {
    Controller::new(GainSchedule::constant(gain(seed)), ControllerSettings::default())
}

/// Edge law until φ̂ < 0, arc law until φ̂ < −1, then the top law (hysteresis 5 mrad).
fn chain<T: Real>() -> Chain<T> {
    let top = OnSupport { law: controller(2.1), support: Support::Floor };
    let arc = HandOver::new(controller(1.3), top, T::lit(-1.0), T::lit(0.005), Direction::Decreasing).unwrap();
    HandOver::new(controller(0.0), arc, T::zero(), T::lit(0.005), Direction::Decreasing).unwrap()
}

fn watch<T: Real>() -> Watch<T, 3> {
    Watch { h: T::lit(0.01), deadlines: [T::lit(0.5), T::lit(1.0), T::lit(1.0)], max_error: T::lit(0.2) }
}

/// The estimate at φ, α and θ on their reference plus `error`.
fn at<T: Real>(phi: f64, error: f64) -> (State<T>, Reference<T>) {
    let l = T::lit;
    let r = Reference { x: State::new(l(phi), l(2.5), l(0.8), l(0.0), l(0.0), l(0.0)), u: Input::new(l(0.3), l(-0.1)) };
    (State::new(l(phi), l(2.5 + error), l(0.8), l(0.0), l(0.0), l(0.0)), r)
}

#[test]
fn the_phase_follows_the_hand_overs() {
    assert_eq!(<Chain<f64> as Phased>::PHASES, 3);
    let mut s = Sequence::new(chain::<f64>(), watch()).unwrap();
    let mut phases = Vec::new();
    // φ̂ from 0.3 down by 0.02 a step: past 0 − 0.005 at step 16 (0.16 s), past −1.005 at 66.
    for k in 0..80 {
        let (x, r) = at::<f64>(0.3 - 0.02 * f64::from(k), 0.01);
        let c = s.step(&x, &r);
        assert!(!c.faults.safe_stop(), "step {k}: {:?}", s.progress());
        let Progress::Running { phase } = s.progress() else { panic!("stopped: {:?}", s.progress()) };
        if phases.last() != Some(&phase) {
            phases.push(phase);
        }
    }
    assert_eq!(phases, vec![0, 1, 2]);
    let [e0, e1, e2] = s.entered();
    println!("entered {:?}", s.entered());
    assert_eq!(e0, Some(0.0));
    assert!((e1.unwrap() - 0.16).abs() < 1e-9 && (e2.unwrap() - 0.66).abs() < 1e-9, "{e1:?} {e2:?}");
    assert_eq!(s.support(), Support::Floor);
    // The last phase has no deadline: it holds on.
    for _ in 0..200 {
        let (x, r) = at::<f64>(-1.5, 0.01);
        s.step(&x, &r);
    }
    assert_eq!(s.progress(), Progress::Running { phase: 2 });
}

#[test]
fn a_stall_a_tracking_error_or_a_bad_estimate_stops_it_safely() {
    // Stalled on the edge: phase 0 overdue after 0.5 s.
    let mut s = Sequence::new(chain::<f64>(), watch()).unwrap();
    let mut stopped_at = None;
    for k in 0..100 {
        let (x, r) = at::<f64>(0.3, 0.0);
        let c = s.step(&x, &r);
        if c.faults.safe_stop() && stopped_at.is_none() {
            stopped_at = Some(k);
            assert_eq!(c.u, Input::zeros());
        }
    }
    assert!(matches!(s.progress(), Progress::Safe(Abort::Timeout { phase: 0, t }) if (t - 0.51).abs() < 1e-9), "{:?}", s.progress());
    assert_eq!(stopped_at, Some(50));
    // It stays safe, whatever comes next.
    let (x, r) = at::<f64>(-2.0, 0.0);
    assert!(s.step(&x, &r).faults.safe_stop());
    // A tracking error beyond 0.2 rad in the arc phase.
    let mut s = Sequence::new(chain::<f64>(), watch()).unwrap();
    let (x, r) = at::<f64>(-0.5, 0.0);
    s.step(&x, &r);
    assert_eq!(s.progress(), Progress::Running { phase: 1 });
    let (x, r) = at::<f64>(-0.5, 0.25);
    assert!(s.step(&x, &r).faults.safe_stop());
    assert!(matches!(s.progress(), Progress::Safe(Abort::Tracking { phase: 1, error }) if (error - 0.25).abs() < 1e-9), "{:?}", s.progress());
    // A NaN estimate, f32.
    let mut s32 = Sequence::new(chain::<f32>(), watch()).unwrap();
    let (mut x, r) = at::<f32>(0.3, 0.0);
    x[4] = f32::NAN;
    assert!(s32.step(&x, &r).faults.safe_stop());
    assert_eq!(s32.progress(), Progress::Safe(Abort::NonFinite { phase: 0 }));
}

#[test]
fn bad_watches_are_refused() {
    let w = watch::<f64>();
    assert!(Sequence::new(chain::<f64>(), w).is_ok());
    for bad in [Watch { h: 0.0, ..w }, Watch { max_error: f64::NAN, ..w }, Watch { deadlines: [0.5, -1.0, 1.0], ..w }] {
        assert_eq!(Sequence::new(chain::<f64>(), bad).err(), Some(InvalidWatch));
    }
    // Two phases watched on a three-phase law.
    let two = Watch { h: 0.01, deadlines: [1.0, 1.0], max_error: 0.2 };
    assert_eq!(Sequence::new(chain::<f64>(), two).err(), Some(InvalidWatch));
}

/// A hand-back pushes the deadlines back by the time lost: on the edge law 0.1 s, on the arc law
/// 0.3 s, back on the edge law: its 0.5 s deadline is now 0.8 s (it was left at 0.1 s and
/// re-entered at 0.4 s): still running at 0.7 s, overdue just after 0.8 s.
#[test]
fn a_hand_back_pushes_the_deadlines_back_by_the_time_lost() {
    let mut s = Sequence::new(chain::<f64>(), watch()).unwrap();
    let mut stopped_at = None;
    for k in 0..120 {
        let phi = if (10..40).contains(&k) { -0.1 } else { 0.3 };
        let (x, r) = at::<f64>(phi, 0.0);
        s.step(&x, &r);
        if k == 20 {
            assert_eq!(s.progress(), Progress::Running { phase: 1 });
        }
        if k == 70 {
            assert_eq!(s.progress(), Progress::Running { phase: 0 }, "0.71 s: within the pushed-back deadline");
        }
        if stopped_at.is_none() && matches!(s.progress(), Progress::Safe(_)) {
            stopped_at = Some(k);
        }
    }
    let k = stopped_at.expect("overdue at last");
    assert!(matches!(s.progress(), Progress::Safe(Abort::Timeout { phase: 0, .. })), "{:?}", s.progress());
    assert!((79..=81).contains(&k), "stopped at step {k}");
}
