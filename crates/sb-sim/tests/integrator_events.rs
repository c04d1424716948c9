//! Event location: crossing times against closed forms, direction, no re-trigger at the start,
//! restarts across many events (the hybrid simulator's loop), several event functions.

use std::f64::consts::PI;

use nalgebra::{SVector, Vector1, Vector2};
use sb_sim::integrator::{Crossing, EventHit, IntegrationError, Integrator, Outcome, Tolerances};

const OMEGA: f64 = 3.0;

fn oscillator(_t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
    Vector2::new(y[1], -OMEGA * OMEGA * y[0])
}

fn hit<const N: usize>(outcome: Outcome<N>) -> EventHit<N> {
    match outcome {
        Outcome::Event(hit) => hit,
        Outcome::Reached { t, .. } => panic!("no event before t = {t}"),
    }
}

fn integrator() -> Integrator {
    Integrator::new(Tolerances::default()).unwrap()
}

/// x(0) = 1, ẋ(0) = 0: x = cos ωt first crosses zero, falling, at π/(2ω).
#[test]
fn first_zero_crossing_of_the_oscillator() {
    let mut events = |_t: f64, y: &SVector<f64, 2>| [y[0]];
    let mut f = oscillator;
    let outcome = integrator()
        .integrate_until(&mut f, 0.0, &Vector2::new(1.0, 0.0), 10.0, &mut events)
        .unwrap();
    let hit = hit(outcome);
    let exact = PI / (2.0 * OMEGA);
    println!(
        "first crossing: t_e − π/(2ω) = {:.3e} s, x(t_e) = {:.3e}",
        hit.t - exact,
        hit.y[0]
    );
    assert_eq!(hit.index, 0);
    assert_eq!(hit.direction, Crossing::Falling);
    assert!(
        (hit.t - exact).abs() <= 1e-9,
        "located at {} vs {exact}",
        hit.t
    );
    // Far side: x(t_e) has already changed sign (or is 0), and ẋ = −ω.
    assert!(hit.y[0] <= 0.0);
    assert!((hit.y[1] + OMEGA).abs() < 1e-7);
}

/// The simulator's loop: restart at each event from the returned state. Crossing k is at
/// (2k + 1)π/(2ω), alternating direction; each restart starts on the far side, so the event
/// function is nonzero there and must not fire at once.
#[test]
fn restarting_at_each_event_finds_every_crossing() {
    let mut events = |_t: f64, y: &SVector<f64, 2>| [y[0]];
    let mut f = oscillator;
    let mut integrator = integrator();
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    let mut worst = 0.0f64;
    for k in 0..20 {
        let hit = hit(integrator
            .integrate_until(&mut f, t, &y, 100.0, &mut events)
            .unwrap());
        let exact = (2 * k + 1) as f64 * PI / (2.0 * OMEGA);
        let expected = if k % 2 == 0 {
            Crossing::Falling
        } else {
            Crossing::Rising
        };
        assert_eq!(hit.direction, expected, "crossing {k}");
        worst = worst.max((hit.t - exact).abs());
        assert!(
            (hit.t - exact).abs() <= 1e-9,
            "crossing {k} at {} vs {exact}",
            hit.t
        );
        (t, y) = (hit.t, hit.y);
    }
    println!(
        "20 restarted crossings: worst |t_e − t*| = {worst:.3e} s; {:?}",
        integrator.stats()
    );
}

/// Starting exactly on the surface (x(0) = 0, ẋ(0) = ω) must not fire at t = 0: the function
/// takes the sign it moves to (+) and the first event is the falling crossing at π/ω.
#[test]
fn event_zero_at_start_does_not_fire() {
    let mut events = |_t: f64, y: &SVector<f64, 2>| [y[0]];
    let mut f = oscillator;
    let outcome = integrator()
        .integrate_until(&mut f, 0.0, &Vector2::new(0.0, OMEGA), 10.0, &mut events)
        .unwrap();
    let hit = hit(outcome);
    assert_eq!(hit.direction, Crossing::Falling);
    assert!((hit.t - PI / OMEGA).abs() <= 1e-9, "fired at {}", hit.t);
}

/// A function that starts at 0, leaves and comes back within the first step is still caught:
/// a ball thrown up from the floor (x'' = −g, exact for DOPRI5, so a first step of 1 s is
/// accepted) lands again at 2v₀/g inside that step.
#[test]
fn event_zero_at_start_returning_within_the_first_step_is_caught() {
    const G: f64 = 9.81;
    let v0 = 2.0;
    let mut f = |_t: f64, y: &SVector<f64, 2>| Vector2::new(y[1], -G);
    let mut events = |_t: f64, y: &SVector<f64, 2>| [y[0]];
    let t = Tolerances {
        h_init: Some(1.0),
        ..Tolerances::default()
    };
    let mut integrator = Integrator::new(t).unwrap();
    let hit = hit(integrator
        .integrate_until(&mut f, 0.0, &Vector2::new(0.0, v0), 10.0, &mut events)
        .unwrap());
    assert_eq!(
        integrator.stats().steps,
        1,
        "the return must fall inside the first step"
    );
    assert_eq!(hit.direction, Crossing::Falling);
    assert!(
        (hit.t - 2.0 * v0 / G).abs() <= 1e-12,
        "found {} vs {}",
        hit.t,
        2.0 * v0 / G
    );
}

/// The first event of the oscillator started at x = 1 with these event functions.
fn oscillator_hit<const E: usize>(
    events: &mut impl FnMut(f64, &SVector<f64, 2>) -> [f64; E],
) -> EventHit<2> {
    let mut f = oscillator;
    hit(integrator()
        .integrate_until(&mut f, 0.0, &Vector2::new(1.0, 0.0), 10.0, events)
        .unwrap())
}

/// Several event functions: the earliest crossing wins and its index is reported.
#[test]
fn earliest_of_several_events_wins() {
    // x = cos 3t: x − 0.5 falls at acos(0.5)/3, x + 0.5 at acos(−0.5)/3, ẋ + 1 at asin(1/3)/3.
    let hit =
        oscillator_hit(&mut |_t: f64, y: &SVector<f64, 2>| [y[0] + 0.5, y[0] - 0.5, y[1] + 1.0]);
    assert_eq!((hit.index, hit.direction), (2, Crossing::Falling));
    assert!((hit.t - (1.0f64 / 3.0).asin() / OMEGA).abs() <= 1e-9);
    // Without the velocity event, index 1 comes first.
    let hit = oscillator_hit(&mut |_t: f64, y: &SVector<f64, 2>| [y[0] + 0.5, y[0] - 0.5]);
    assert_eq!((hit.index, hit.direction), (1, Crossing::Falling));
    assert!((hit.t - 0.5f64.acos() / OMEGA).abs() <= 1e-9);
}

/// A rising crossing, and a time-only event (a "control instant" as an event).
#[test]
fn rising_crossing_and_time_events() {
    let mut events = |t: f64, y: &SVector<f64, 1>| [y[0] - 2.0, t - 0.25];
    let mut f = |_t: f64, y: &SVector<f64, 1>| y * 1.0;
    let mut integrator = integrator();
    let first = hit(integrator
        .integrate_until(&mut f, 0.0, &Vector1::new(1.0), 5.0, &mut events)
        .unwrap());
    assert_eq!((first.index, first.direction), (1, Crossing::Rising));
    assert!((first.t - 0.25).abs() <= 1e-12);
    let second = hit(integrator
        .integrate_until(&mut f, first.t, &first.y, 5.0, &mut events)
        .unwrap());
    assert_eq!((second.index, second.direction), (0, Crossing::Rising));
    assert!(
        (second.t - 2f64.ln()).abs() <= 1e-9,
        "{}",
        second.t - 2f64.ln()
    );
    assert!((second.y[0] - 2.0).abs() < 1e-8);
}

/// No crossing before t_end: `Reached` with t exactly t_end.
#[test]
fn no_crossing_reaches_the_end() {
    let mut events = |_t: f64, y: &SVector<f64, 2>| [y[0] - 2.0];
    let mut f = oscillator;
    let outcome = integrator()
        .integrate_until(&mut f, 0.0, &Vector2::new(1.0, 0.0), 1.0, &mut events)
        .unwrap();
    match outcome {
        Outcome::Reached { t, y } => {
            assert_eq!(t, 1.0);
            assert!((y[0] - OMEGA.cos()).abs() < 1e-8);
        }
        Outcome::Event(hit) => panic!("spurious event {hit:?}"),
    }
}

/// A bouncing ball (g = 9.81, restitution e = 0.8) as a hybrid system: event at height 0,
/// velocity reset, restart on the surface. Impact times are closed-form:
/// t₁ = √(2h/g), then intervals 2·eᵏ·v₁/g.
#[test]
fn bouncing_ball_impacts() {
    const G: f64 = 9.81;
    const E: f64 = 0.8;
    let mut f = |_t: f64, y: &SVector<f64, 2>| Vector2::new(y[1], -G);
    let mut events = |_t: f64, y: &SVector<f64, 2>| [y[0]];
    let mut integrator = integrator();
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    let v1 = (2.0 * G).sqrt();
    let mut exact = (2.0 / G).sqrt();
    for k in 0..8 {
        let hit = hit(integrator
            .integrate_until(&mut f, t, &y, 100.0, &mut events)
            .unwrap());
        assert_eq!(hit.direction, Crossing::Falling, "impact {k}");
        assert!(
            (hit.t - exact).abs() <= 1e-9,
            "impact {k} at {} vs {exact}",
            hit.t
        );
        // Reset onto the surface, as the simulator does when it enters a new mode.
        (t, y) = (hit.t, Vector2::new(0.0, -E * hit.y[1]));
        exact += 2.0 * E.powi(k + 1) * v1 / G;
    }
}

#[test]
fn non_finite_event_function_is_an_error() {
    let mut events = |t: f64, _y: &SVector<f64, 2>| [1.0, if t > 0.1 { f64::NAN } else { 1.0 }];
    let mut f = oscillator;
    let err = integrator()
        .integrate_until(&mut f, 0.0, &Vector2::new(1.0, 0.0), 1.0, &mut events)
        .unwrap_err();
    assert!(
        matches!(err, IntegrationError::EventNonFinite { index: 1, t } if t > 0.1),
        "{err:?}"
    );
}

/// Event evaluations are counted: one at the start, one per step, and the root finder's.
#[test]
fn event_evaluations_are_counted() {
    let mut events = |_t: f64, y: &SVector<f64, 2>| [y[0]];
    let mut f = oscillator;
    let mut integrator = integrator();
    integrator
        .integrate_until(&mut f, 0.0, &Vector2::new(1.0, 0.0), 10.0, &mut events)
        .unwrap();
    let s = integrator.stats();
    let root_finding = s.event_evals - 1 - s.steps;
    println!("root finding took {root_finding} evaluations ({:?})", s);
    assert!(root_finding > 0 && root_finding < 20, "{s:?}");
}
