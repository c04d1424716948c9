//! The transfer law's phases (`sb_control::transfer`), on synthetic estimates, f32 and f64:
//! - the table interpolates linearly between its angles and holds beyond its ends;
//! - tracking its own reference exactly, it goes swing → unload → balance on time, and hands the
//!   loop's reference to the edge controller only then;
//! - a NaN estimate, a chassis left behind, or a swing that never arrives end in the safe state
//!   (u = 0) with the reason, and it stays there.

use sb_control::transfer::{Abort, Phase, Transfer, TransferSettings, TransferTable, loop_reference};
use sb_control::{Command, Law, Reference};
use sb_model::{Input, Real, State};

/// An edge controller stand-in that commands what its reference's u* is, and counts its steps.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Echo(u32);

impl<T: Real> Law<T> for Echo {
    fn step(&mut self, _: &State<T>, reference: &Reference<T>) -> Command<T> {
        self.0 += 1;
        let mut c = Command::safe();
        c.u = reference.u;
        c.faults = Default::default();
        c
    }
}

fn table<T: Real>() -> TransferTable<T, 3> {
    let l = T::lit;
    TransferTable { theta: [l(0.8), l(0.3), l(-0.5)], u1: [l(-0.5), l(-0.3), l(-0.1)], u2: [l(-0.1), l(0.0), l(0.07)], unload_u1: l(0.45), alpha: l(2.86), phi: l(0.1) }
}

fn settings<T: Real>() -> TransferSettings<T> {
    let l = T::lit;
    TransferSettings { h: l(0.01), swing_time: l(1.0), unload_time: l(0.5), kp: l(2.0), kd: l(0.5), kv: l(0.4), kc: l(0.07), tolerance: l(0.05), max_error: l(0.3), timeout: l(0.5), lift_off: l(0.0), overshoot: l(0.1), rehome: false, reland: None, blend: l(0.0) }
}

#[test]
fn the_table_interpolates_and_holds_at_its_ends() {
    let t = table::<f64>();
    let (u1, u2) = t.at(0.55);
    assert!((u1 + 0.4).abs() < 1e-12 && (u2 + 0.05).abs() < 1e-12, "{u1} {u2}");
    let (u1, u2) = t.at(-0.1);
    assert!((u1 + 0.2).abs() < 1e-12 && (u2 - 0.035).abs() < 1e-12, "{u1} {u2}");
    assert_eq!(t.at(2.0), (-0.5, -0.1));
    assert_eq!(t.at(-2.0), (-0.1, 0.07));
}

fn phases_on_time<T: Real>() {
    let mut law = Transfer::new(table::<T>(), settings::<T>(), Echo(0), loop_reference);
    let loop_ref = Reference { x: State::zeros(), u: Input::new(T::lit(0.42), T::lit(-0.04)) };
    let mut seen = [0usize; 3];
    for k in 0..200 {
        let r = law.tracking(&loop_ref);
        let mut x = r.x;
        if law.phase() == Phase::Balance {
            x[2] = T::lit(-0.5);
        }
        let c = law.step(&x, &loop_ref);
        assert!(c.u.iter().all(|v| v.abs() <= T::one()));
        match law.phase() {
            Phase::Swing => seen[0] += 1,
            Phase::Unload => seen[1] += 1,
            Phase::Balance => {
                seen[2] += 1;
                assert_eq!(c.u, loop_ref.u, "the edge controller's command at step {k}");
            }
            Phase::Safe(why) => panic!("gave up at step {k}: {why:?}"),
        }
    }
    // 1 s of swing and 0.5 s of unloading at 100 Hz (±1 step of rounding in f32).
    assert!((99..=101).contains(&seen[0]) && (49..=51).contains(&seen[1]), "{seen:?}");
}

#[test]
fn tracking_exactly_it_goes_through_its_phases_on_time() {
    phases_on_time::<f64>();
    phases_on_time::<f32>();
}

#[test]
fn the_unloading_ramps_u1_to_where_the_idler_lets_go() {
    let mut law = Transfer::new(table::<f64>(), settings::<f64>(), Echo(0), loop_reference);
    let r0 = Reference { x: State::zeros(), u: Input::zeros() };
    let mut last_unload = None;
    for _ in 0..160 {
        let x = law.tracking(&r0).x;
        let c = law.step(&x, &r0);
        if law.phase() == Phase::Unload {
            last_unload = Some(c.u[0]);
        }
    }
    let u1 = last_unload.unwrap();
    assert!((u1 - 0.45).abs() < 0.02, "u1 at the end of the unloading {u1}");
}

#[test]
fn faults_end_in_the_safe_state_and_stay_there() {
    let r0 = Reference { x: State::zeros(), u: Input::zeros() };
    // NaN.
    let mut law = Transfer::new(table::<f32>(), settings::<f32>(), Echo(0), loop_reference);
    let mut x = law.tracking(&Reference { x: State::zeros(), u: Input::zeros() }).x;
    x[4] = f32::NAN;
    let c = law.step(&x, &Reference { x: State::zeros(), u: Input::zeros() });
    assert_eq!(law.phase(), Phase::Safe(Abort::NonFinite));
    assert!(c.u == Input::zeros() && c.faults.safe_stop());
    let x = law.tracking(&Reference { x: State::zeros(), u: Input::zeros() }).x;
    assert_eq!(law.step(&x, &Reference { x: State::zeros(), u: Input::zeros() }).u, Input::zeros(), "stays safe");
    // The chassis does not follow: stuck at θ₀.
    let mut law = Transfer::new(table::<f64>(), settings::<f64>(), Echo(0), loop_reference);
    let stuck = law.tracking(&r0).x;
    let mut k = 0;
    while !matches!(law.phase(), Phase::Safe(_)) && k < 1000 {
        law.step(&stuck, &r0);
        k += 1;
    }
    assert!(matches!(law.phase(), Phase::Safe(Abort::Tracking { phase: 0, error }) if error > 0.3), "{:?}", law.phase());
    // Within the tracking bound but never within the tolerance of θ₁: the timeout.
    let mut law = Transfer::new(table::<f64>(), settings::<f64>(), Echo(0), loop_reference);
    for _ in 0..1000 {
        let mut x = law.tracking(&r0).x;
        x[2] += 0.1;
        law.step(&x, &r0);
        if matches!(law.phase(), Phase::Safe(_)) {
            break;
        }
    }
    assert!(matches!(law.phase(), Phase::Safe(Abort::Timeout { error }) if (error - 0.1).abs() < 1e-9), "{:?}", law.phase());
}

#[test]
fn the_balance_reference_starts_its_clock_at_the_hand_over() {
    let r0 = Reference { x: State::zeros(), u: Input::zeros() };
    let clock = |tau: f64, _: &Reference<f64>| Reference { x: State::zeros(), u: Input::new(tau, 0.0) };
    let mut law = Transfer::new(table::<f64>(), settings::<f64>(), Echo(0), clock);
    let mut taus = Vec::new();
    for _ in 0..160 {
        let x = law.tracking(&r0).x;
        let c = law.step(&x, &r0);
        if law.phase() == Phase::Balance {
            taus.push(c.u[0]);
            assert_eq!(law.tracking(&r0).u[0], c.u[0], "the trace records the climb's reference");
        }
    }
    assert!(taus.len() > 5 && taus[0] == 0.0, "{taus:?}");
    assert!(taus.windows(2).all(|w| (w[1] - w[0] - 0.01).abs() < 1e-12), "{taus:?}");
}

/// With `lift_off` set, the hand-over waits for the tread-shaft encoder to see the belt move
/// (u₁ ramping on past `unload_u1` by at most `overshoot`), and gives up when it never does.
#[test]
fn the_hand_over_waits_for_the_belt_to_move() {
    let r0 = Reference { x: State::zeros(), u: Input::zeros() };
    let lifting = TransferSettings { lift_off: 0.02, ..settings::<f64>() };
    // The belt starts to move 0.2 s after the ramp's end.
    let mut law = Transfer::new(table::<f64>(), lifting, Echo(0), loop_reference);
    let (mut k_unload, mut peak_u1) = (None, f64::NEG_INFINITY);
    for k in 0..400 {
        let mut x = law.tracking(&r0).x;
        if let Some(k0) = k_unload
            && k >= k0 + 70
        {
            x[0] += 0.005 * f64::from(k - k0 - 70);
        }
        let c = law.step(&x, &r0);
        if law.phase() == Phase::Unload {
            k_unload.get_or_insert(k);
            peak_u1 = peak_u1.max(c.u[0]);
        }
        if law.phase() == Phase::Balance {
            let k0 = k_unload.unwrap();
            println!("hand-over {} periods into the unloading, u1 up to {peak_u1:.3}", k - k0);
            assert!((74..=76).contains(&(k - k0)), "{}", k - k0);
            assert!(peak_u1 > 0.45 && peak_u1 <= 0.55 + 1e-12, "{peak_u1}");
            let anchor = law.anchor().unwrap();
            assert!((anchor[0] - (x[1] + (x[0] - x[1]))).abs() < 1e-12 && law.anchor().is_none(), "the anchor, once");
            return;
        }
    }
    panic!("never handed over: {:?}", law.phase());
}

#[test]
fn an_idler_that_never_lifts_times_out_to_the_safe_state() {
    let r0 = Reference { x: State::zeros(), u: Input::zeros() };
    let mut law = Transfer::new(table::<f64>(), TransferSettings { lift_off: 0.02, ..settings::<f64>() }, Echo(0), loop_reference);
    for _ in 0..400 {
        let x = law.tracking(&r0).x;
        law.step(&x, &r0);
    }
    assert!(matches!(law.phase(), Phase::Safe(Abort::Timeout { error }) if error == 0.0), "{:?}", law.phase());
}

/// Re-homing at the touch (`TransferSettings::rehome`, issue 16's later steps): the belt has
/// rolled 5.94 rad since the encoder was homed, so the estimate's φ − α is the table's + 5.94.
/// With `rehome` the law hands the loop that difference once, at its first step, and works in
/// the re-homed φ: as the loop then takes it off the estimate, the lift-off's anchor puts φ at
/// the table's φ plus the belt's travel since the unloading began. Without it: no re-homing,
/// and the anchor carries the 5.94 rad (the edge controller's φ off its schedule).
#[test]
fn the_touch_rehomes_the_sprocket_angle() {
    let rolled = 5.94;
    let r0 = Reference { x: State::zeros(), u: Input::zeros() };
    for rehome in [true, false] {
        let mut law = Transfer::new(table::<f64>(), TransferSettings { lift_off: 0.02, rehome, ..settings::<f64>() }, Echo(0), loop_reference);
        let (mut offset, mut handed, mut travel) = (0.0, Vec::new(), 0.0);
        for _ in 0..300 {
            let mut x = law.tracking(&r0).x;
            if law.phase() == Phase::Unload {
                travel += 0.001; // the belt creeps on its assembly: the idler lifts after 20 steps
            }
            x[0] = table::<f64>().phi + rolled + travel - offset;
            x[1] = table::<f64>().alpha;
            law.step(&x, &r0);
            if let Some(d) = law.rehome() {
                handed.push(d);
                offset += d;
            }
            if let Some(a) = law.anchor() {
                let expected = table::<f64>().phi + travel + if rehome { 0.0 } else { rolled };
                assert!((a[0] - expected).abs() < 1e-9, "rehome {rehome}: anchor phi {} against {expected}", a[0]);
                assert_eq!(law.phase(), Phase::Balance);
                assert_eq!(handed.len(), usize::from(rehome), "{handed:?}");
                if rehome {
                    assert!((handed[0] - rolled).abs() < 1e-12, "{handed:?}");
                }
                break;
            }
        }
        assert_eq!(law.phase(), Phase::Balance, "rehome {rehome}: handed over");
    }
}

/// The re-land guard (`TransferSettings::reland`): after the hand-over, an estimate whose
/// idler clearance (per_phi (φ̂ − φ_S) + per_alpha (α̂ − α_S)) falls under `below` within
/// `window` sends the law back to the unloading, `settle` s before the ramp's end, with no
/// lift-off counted before that end; the belt's travel from there hands over again (a second
/// anchor); after `retries` returns the next landing gives up (`Abort::Relanded`). Past the
/// window a landing is not watched.
#[test]
fn a_landing_after_the_hand_over_goes_back_to_the_unloading() {
    use sb_control::transfer::Reland;
    let t = table::<f64>();
    let guard = Reland { per_phi: -0.06, per_alpha: -0.04, below: 2e-4, window: 0.5, retries: 1, settle: 0.2 };
    let mut law = Transfer::new(t, TransferSettings { lift_off: 0.02, reland: Some(guard), ..settings::<f64>() }, Echo(0), loop_reference);
    let r0 = Reference { x: State::zeros(), u: Input::zeros() };
    // The belt's travel on its assembly, φ − α − (φ_S − α_S): negative is up the edge (clearance
    // −0.06 per rad of φ: positive).
    let mut belt = 0.0;
    let mut step = |law: &mut Transfer<f64, 3, Echo, _>, belt: f64| {
        let mut x = law.tracking(&r0).x;
        if law.phase() != Phase::Swing {
            x[2] = t.theta[2]; // the chassis held at θ₁
        }
        x[1] = t.alpha;
        x[0] = t.phi + belt;
        law.step(&x, &r0);
        law.anchor().is_some()
    };
    let mut anchors = 0;
    // Swing (1 s), then the unloading until the belt has travelled 0.02 rad up.
    for _ in 0..150 {
        if law.phase() == Phase::Unload {
            belt -= 0.001;
        }
        anchors += usize::from(step(&mut law, belt));
        if law.phase() == Phase::Balance {
            break;
        }
    }
    assert_eq!((law.phase(), anchors), (Phase::Balance, 1));
    // Clear of the floor (0.02 rad up: 1.2 mm): balance goes on.
    for _ in 0..10 {
        step(&mut law, belt);
    }
    assert_eq!((law.phase(), law.relands()), (Phase::Balance, 0));
    // Back down to the two-contact pose: back to the unloading, no lift-off before the ramp's end
    // even as the belt creeps up again.
    step(&mut law, 0.0);
    assert_eq!((law.phase(), law.relands()), (Phase::Unload, 1));
    belt = 0.0;
    let mut k = 0;
    while law.phase() == Phase::Unload && k < 100 {
        belt -= 0.001;
        anchors += usize::from(step(&mut law, belt));
        k += 1;
    }
    // 0.2 s of settling (20 steps), then 0.02 rad of travel from there (20 more).
    assert_eq!((law.phase(), anchors), (Phase::Balance, 2));
    assert!((39..=42).contains(&k), "handed over again after {k} steps");
    // The next landing within the window: no retries left, the safe state.
    step(&mut law, 0.0);
    assert_eq!(law.phase(), Phase::Safe(Abort::Relanded { times: 1 }));
    // Past the window a landing is not watched.
    let mut law = Transfer::new(t, TransferSettings { lift_off: 0.02, reland: Some(guard), ..settings::<f64>() }, Echo(0), loop_reference);
    let mut belt = 0.0;
    for _ in 0..200 {
        if law.phase() == Phase::Balance {
            break;
        }
        if law.phase() == Phase::Unload {
            belt -= 0.001;
        }
        step(&mut law, belt);
    }
    assert_eq!(law.phase(), Phase::Balance);
    for _ in 0..60 {
        step(&mut law, belt);
    }
    step(&mut law, 0.0);
    assert_eq!((law.phase(), law.relands()), (Phase::Balance, 0));
}

/// `TransferSettings::blend`: after the hand-over the command eases from the unloading's last
/// to the balance law's, k h / blend of the latter at the k-th balance step; after `blend` s
/// it is the balance law's alone.
#[test]
fn the_balance_command_eases_in_from_the_unloading() {
    let t = table::<f64>();
    let blend = 0.05;
    let mut law = Transfer::new(t, TransferSettings { blend, ..settings::<f64>() }, Echo(0), loop_reference);
    let balance_u = Input::new(0.42, -0.04);
    let loop_ref = Reference { x: State::zeros(), u: balance_u };
    let (mut last_unload, mut seen) = (None, Vec::new());
    for _ in 0..200 {
        let mut x = law.tracking(&loop_ref).x;
        if law.phase() == Phase::Balance {
            x[2] = -0.5;
        }
        let before = law.phase();
        let c = law.step(&x, &loop_ref);
        match (before, law.phase()) {
            (_, Phase::Unload) => last_unload = Some(c.u),
            (_, Phase::Balance) => seen.push(c.u),
            _ => {}
        }
    }
    let from = last_unload.expect("unloaded");
    assert!((from - balance_u).norm() > 0.1, "the two commands differ: {from} {balance_u}");
    for (k, u) in seen.iter().enumerate().take(8) {
        let lambda = (((k + 1) as f64) * 0.01 / blend).min(1.0);
        let expected = from * (1.0 - lambda) + balance_u * lambda;
        assert!((u - expected).norm() < 1e-12, "balance step {}: {u} against {expected}", k + 1);
    }
}
