//! The whole step's law watched as phases (`sb_control::sequence` over `approach`, `nearest`
//! and `transfer`, issue 16), on synthetic estimates, f64 and f32:
//! - the approach's drive is phase 0, the transfer's swing and unloading 1 and 2, the edge
//!   controller's phases after: entered in order at the touch and the transfer's own times;
//! - the tracking limit is taken against the reference the law makes itself (the drive's, the
//!   swing's), not the loop's;
//! - a phase's own law giving up (the transfer's tracking abort, the approach's timeout) stops
//!   the sequence in the safe state with the phase it happened in.

use sb_control::approach::{Approach, ApproachSettings};
use sb_control::nearest::Nearest;
use sb_control::sequence::{Abort, Phased, Progress, Sequence, Watch};
use sb_control::transfer::{Phase, Transfer, TransferSettings, TransferTable, loop_reference};
use sb_control::{Controller, ControllerSettings, GainSchedule, Law, Reference};
use sb_model::{Input, Real, State};

type TransferLaw<T> = Transfer<T, 3, Controller<T, 1>, fn(T, &Reference<T>) -> Reference<T>>;
type Step<T> = Approach<T, Controller<T, 1>, Nearest<T, TransferLaw<T>, 2>, fn(T) -> Reference<T>>;

fn table<T: Real>(alpha: f64) -> TransferTable<T, 3> {
    let l = T::lit;
    TransferTable { theta: [l(0.8), l(0.3), l(-0.5)], u1: [l(-0.5), l(-0.3), l(-0.1)], u2: [l(-0.1), l(0.0), l(0.07)], unload_u1: l(0.45), alpha: l(alpha), phi: l(0.1) }
}

fn settings<T: Real>() -> TransferSettings<T> {
    let l = T::lit;
    TransferSettings { h: l(0.01), swing_time: l(1.0), unload_time: l(0.5), kp: l(2.0), kd: l(0.5), kv: l(0.4), kc: l(0.07), tolerance: l(0.05), max_error: l(0.3), timeout: l(0.5), lift_off: l(0.0), overshoot: l(0.1), rehome: false, reland: None, blend: l(0.0) }
}

/// φ* = −0.5 τ, φ̇* = −0.5 rad/s on a floor perch at α 2.86, θ 0.8.
fn drive<T: Real>(tau: T) -> Reference<T> {
    let l = T::lit;
    Reference { x: State::new(l(-0.5) * tau, l(2.86), l(0.8), l(-0.5), T::zero(), T::zero()), u: Input::zeros() }
}

/// The approach (drive, touch after 0.2 s at the pace and 5 stopped steps, 3 s timeout) around
/// a two-member transfer family keyed in α (2.86 and 2.87).
fn step_law<T: Real>() -> Step<T> {
    let edge = Controller::new(GainSchedule::constant(nalgebra::SMatrix::zeros()), ControllerSettings::default());
    let member = |alpha: f64| Transfer::new(table::<T>(alpha), settings::<T>(), edge, loop_reference as fn(T, &Reference<T>) -> Reference<T>);
    let family = Nearest::new([member(2.86), member(2.87)], [T::lit(2.86), T::lit(2.87)], 1, 0);
    let floor = Controller::new(GainSchedule::constant(nalgebra::SMatrix::zeros()), ControllerSettings::default());
    let settings = ApproachSettings { h: T::lit(0.01), min_rate: T::lit(0.1), ratio: T::lit(0.2), confirm: 5, arm: 20, timeout: T::lit(3.0), min_push: T::zero() };
    Approach::new(floor, family, drive::<T> as fn(T) -> Reference<T>, settings)
}

fn watch<T: Real>() -> Watch<T, 4> {
    let l = T::lit;
    Watch { h: l(0.01), deadlines: [l(5.0), l(5.0), l(5.0), l(5.0)], max_error: l(0.2) }
}

/// Drives 0.5 s at the pace, stalls (the touch), then tracks whatever the law tracks; returns the
/// phases seen and the sequence.
fn fly<T: Real>(mut perturb: impl FnMut(usize, &mut State<T>)) -> (Vec<u8>, Sequence<T, Step<T>, 4>) {
    let mut s = Sequence::new(step_law::<T>(), watch()).unwrap();
    // The loop's reference: far from every pose the law flies (α 0, θ 0).
    let loop_ref = Reference { x: State::zeros(), u: Input::zeros() };
    let mut phases = Vec::new();
    let mut stall = None;
    for k in 0..400 {
        let mut x = s.tracking(&loop_ref).x;
        if k >= 50 {
            // Stopped at the edge: the sprocket still, behind the drive.
            let at = *stall.get_or_insert(x[0]);
            if s.law.phase() == sb_control::approach::ApproachPhase::Driving {
                x[0] = at;
                x[3] = T::zero();
            }
        }
        perturb(k, &mut x);
        s.step(&x, &loop_ref);
        match s.progress() {
            Progress::Running { phase } => {
                if phases.last() != Some(&phase) {
                    phases.push(phase);
                }
            }
            Progress::Safe(_) => break,
        }
    }
    (phases, s)
}

fn phases_in_order<T: Real>() {
    assert_eq!(<Step<T> as Phased>::PHASES, 4);
    let (phases, s) = fly::<T>(|_, _| {});
    let entered = s.entered();
    println!("phases {phases:?}, entered {entered:?}, transfer {:?}", s.law.next().active().phase());
    assert_eq!(phases, vec![0, 1, 2, 3]);
    assert_eq!(s.progress(), Progress::Running { phase: 3 });
    assert_eq!(s.law.next().active().phase(), Phase::Balance);
    let t = |i: usize| entered[i].unwrap().to_f64();
    // The touch 5 stopped steps after the stall at 0.5 s; the swing's 1 s, the unloading's 0.5 s.
    assert!((t(1) - 0.55).abs() < 0.015, "{entered:?}");
    assert!((t(2) - t(1) - 1.0).abs() < 0.015 && (t(3) - t(2) - 0.5).abs() < 0.015, "{entered:?}");
}

/// The phases in order, with the loop's reference nowhere near the poses flown: only the law's
/// own references are tracked.
#[test]
fn the_drive_the_transfer_and_the_edge_controller_are_phases_0_to_3() {
    phases_in_order::<f64>();
    phases_in_order::<f32>();
}

/// The chassis falling behind the swing by 3 mrad a step (seen by the chassis encoder, half of
/// it in α̂ and half in θ̂, so the sequence's own 0.2 rad limit is reached only at 0.4): the
/// transfer's 0.3 rad limit gives up first, and the sequence stops with `Law` in phase 1 (the
/// swing), the motors off and staying off.
#[test]
fn a_phase_whose_law_gives_up_stops_the_sequence_in_it() {
    // The chassis lags the swing's reference by a growing 3 mrad a step from the touch on.
    let mut lag = 0.0;
    let (phases, mut s) = fly::<f64>(|k, x| {
        if k > 56 {
            lag += 0.003;
            x[1] += lag * 0.5;
            x[2] += lag * 0.5 - lag;
        }
    });
    println!("phases {phases:?}, {:?}, transfer {:?}", s.progress(), s.law.next().active().phase());
    assert!(matches!(s.law.next().active().phase(), Phase::Safe(sb_control::transfer::Abort::Tracking { phase: 0, .. })));
    assert_eq!(s.progress(), Progress::Safe(Abort::Law { phase: 1 }));
    let x = s.tracking(&Reference { x: State::zeros(), u: Input::zeros() }).x;
    assert_eq!(s.step(&x, &Reference { x: State::zeros(), u: Input::zeros() }).u, Input::zeros());
}

/// No touch within the approach's 3 s: its timeout stops the sequence in phase 0.
#[test]
fn an_approach_that_never_touches_stops_in_phase_0() {
    let mut s = Sequence::new(step_law::<f64>(), watch()).unwrap();
    let r = Reference { x: State::zeros(), u: Input::zeros() };
    for _ in 0..400 {
        let x = s.tracking(&r).x;
        s.step(&x, &r);
    }
    assert_eq!(s.progress(), Progress::Safe(Abort::Law { phase: 0 }));
    assert_eq!(s.law.phase(), sb_control::approach::ApproachPhase::Safe(sb_control::approach::ApproachAbort::Timeout));
}
