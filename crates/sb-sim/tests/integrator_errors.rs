//! Invalid settings give typed errors; NaN/∞ from the right-hand side, singularities and step
//! budgets give typed errors, never a panic.

use nalgebra::{SVector, Vector1, Vector2};
use sb_sim::integrator::{Dopri5, IntegrationError, Integrator, ToleranceError, Tolerances};

#[test]
fn default_tolerances_are_valid() {
    let t = Tolerances::default();
    assert_eq!(t.validate(), Ok(()));
    assert_eq!(
        (t.rtol, t.atol, t.h_init, t.event_tol),
        (1e-9, 1e-12, None, 1e-12)
    );
}

#[test]
fn bad_tolerances_are_typed_errors() {
    let d = Tolerances::default();
    let cases: [(Tolerances, ToleranceError); 13] = [
        (
            Tolerances { rtol: 0.0, ..d },
            ToleranceError::NotPositive {
                name: "rtol",
                value: 0.0,
            },
        ),
        (
            Tolerances { rtol: -1e-6, ..d },
            ToleranceError::NotPositive {
                name: "rtol",
                value: -1e-6,
            },
        ),
        (
            Tolerances {
                rtol: f64::INFINITY,
                ..d
            },
            ToleranceError::NotFinite {
                name: "rtol",
                value: f64::INFINITY,
            },
        ),
        (
            Tolerances { rtol: 1e-16, ..d },
            ToleranceError::RtolBelowRoundoff { rtol: 1e-16 },
        ),
        (
            Tolerances { atol: 0.0, ..d },
            ToleranceError::NotPositive {
                name: "atol",
                value: 0.0,
            },
        ),
        (
            Tolerances {
                atol: f64::NEG_INFINITY,
                ..d
            },
            ToleranceError::NotFinite {
                name: "atol",
                value: f64::NEG_INFINITY,
            },
        ),
        (
            Tolerances {
                h_init: Some(-1.0),
                ..d
            },
            ToleranceError::NotPositive {
                name: "h_init",
                value: -1.0,
            },
        ),
        (
            Tolerances { h_min: -1.0, ..d },
            ToleranceError::NotPositive {
                name: "h_min",
                value: -1.0,
            },
        ),
        (
            Tolerances { h_max: 0.0, ..d },
            ToleranceError::NotPositive {
                name: "h_max",
                value: 0.0,
            },
        ),
        (
            Tolerances {
                h_min: 1.0,
                h_max: 0.5,
                ..d
            },
            ToleranceError::StepBoundsInverted {
                h_min: 1.0,
                h_max: 0.5,
            },
        ),
        (
            Tolerances { max_steps: 0, ..d },
            ToleranceError::ZeroMaxSteps,
        ),
        (
            Tolerances {
                event_tol: 0.0,
                ..d
            },
            ToleranceError::NotPositive {
                name: "event_tol",
                value: 0.0,
            },
        ),
        (
            Tolerances {
                event_tol: f64::INFINITY,
                ..d
            },
            ToleranceError::NotFinite {
                name: "event_tol",
                value: f64::INFINITY,
            },
        ),
    ];
    for (t, expected) in cases {
        assert_eq!(t.validate(), Err(expected));
        assert_eq!(Integrator::new(t).unwrap_err(), expected);
        let mut f = |_t: f64, y: &SVector<f64, 1>| -y;
        let err = Dopri5::new(&mut f, 0.0, &Vector1::new(1.0), 1.0, &t, None).unwrap_err();
        assert_eq!(err, IntegrationError::InvalidTolerances(expected));
        assert!(!expected.to_string().is_empty());
    }
    // NaN anywhere is caught, including h_max (where +∞ is allowed).
    for t in [
        Tolerances {
            rtol: f64::NAN,
            ..d
        },
        Tolerances {
            atol: f64::NAN,
            ..d
        },
        Tolerances {
            h_max: f64::NAN,
            ..d
        },
    ] {
        assert!(
            matches!(t.validate(), Err(ToleranceError::NotFinite { .. })),
            "{t:?}"
        );
    }
    assert_eq!(
        Tolerances::new(1e-6, 1e-9).map(|t| (t.rtol, t.atol)),
        Ok((1e-6, 1e-9))
    );
    assert!(Tolerances::new(1e-6, -1.0).is_err());
}

fn run<F: FnMut(f64, &SVector<f64, 2>) -> SVector<f64, 2>>(
    mut f: F,
    y0: Vector2<f64>,
    t_end: f64,
) -> Result<Vector2<f64>, IntegrationError> {
    Integrator::new(Tolerances::default())
        .unwrap()
        .integrate(&mut f, 0.0, &y0, t_end)
}

#[test]
fn nan_rhs_is_non_finite_not_a_panic() {
    let err = run(
        |_t, _y| Vector2::new(f64::NAN, 0.0),
        Vector2::new(1.0, 0.0),
        1.0,
    )
    .unwrap_err();
    assert_eq!(err, IntegrationError::NonFinite { t: 0.0 });
}

/// A derivative that turns NaN at t = 0.5: the steps shrink onto it and the error names the
/// last finite time, just before 0.5.
#[test]
fn nan_rhs_later_reports_where() {
    let err = run(
        |t, y| {
            if t > 0.5 {
                Vector2::new(f64::NAN, f64::NAN)
            } else {
                Vector2::new(y[1], -y[0])
            }
        },
        Vector2::new(1.0, 0.0),
        1.0,
    )
    .unwrap_err();
    match err {
        IntegrationError::NonFinite { t } => assert!((0.5 - 1e-9..=0.5).contains(&t), "t = {t}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn infinite_rhs_and_state_are_non_finite() {
    let err = run(
        |_t, y| Vector2::new(f64::INFINITY, y[0]),
        Vector2::new(1.0, 0.0),
        1.0,
    )
    .unwrap_err();
    assert_eq!(err, IntegrationError::NonFinite { t: 0.0 });
    let err = run(|_t, y| -y, Vector2::new(f64::NAN, 0.0), 1.0).unwrap_err();
    assert_eq!(err, IntegrationError::NonFinite { t: 0.0 });
}

/// An overflow to ∞ inside a step (y' = y⁴ blows up at t = 1/3) never yields an accepted
/// infinite state. (The pole is weak, y ~ (1/3 − t)^(−1/3), so the last finite state may lie a
/// hair past it.)
#[test]
fn blow_up_is_an_error() {
    let err = run(
        |_t, y| Vector2::new(y[0].powi(4), 0.0),
        Vector2::new(1.0, 0.0),
        1.0,
    )
    .unwrap_err();
    match err {
        IntegrationError::StepSizeTooSmall { t, .. } | IntegrationError::NonFinite { t } => {
            assert!((0.33..0.334).contains(&t), "{err:?}");
        }
        other => panic!("{other:?}"),
    }
}

/// y' = y² past its pole at t = 1: the controller cannot go on.
#[test]
fn singularity_gives_step_size_too_small() {
    let t = Tolerances {
        h_min: 1e-8,
        ..Tolerances::default()
    };
    let mut f = |_t: f64, y: &SVector<f64, 1>| y.component_mul(y);
    let err = Integrator::new(t)
        .unwrap()
        .integrate(&mut f, 0.0, &Vector1::new(1.0), 2.0)
        .unwrap_err();
    match err {
        IntegrationError::StepSizeTooSmall { t, h } => {
            assert!(h < 1e-8 && (0.99..1.0).contains(&t), "{err:?}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn step_budget_gives_too_many_steps() {
    let t = Tolerances {
        max_steps: 10,
        ..Tolerances::default()
    };
    let mut f = |_t: f64, y: &SVector<f64, 2>| Vector2::new(y[1], -100.0 * y[0]);
    let err = Integrator::new(t)
        .unwrap()
        .integrate(&mut f, 0.0, &Vector2::new(1.0, 0.0), 100.0)
        .unwrap_err();
    assert!(
        matches!(err, IntegrationError::TooManySteps { steps: 10, t } if t > 0.0 && t < 100.0),
        "{err:?}"
    );
}

#[test]
fn invalid_intervals_are_errors() {
    let mut f = |_t: f64, y: &SVector<f64, 1>| -y;
    let mut integrator = Integrator::new(Tolerances::default()).unwrap();
    for (t0, t_end) in [(1.0, 0.0), (f64::NAN, 1.0), (0.0, f64::INFINITY)] {
        let err = integrator
            .integrate(&mut f, t0, &Vector1::new(1.0), t_end)
            .unwrap_err();
        assert!(
            matches!(err, IntegrationError::InvalidInterval { .. }),
            "{err:?}"
        );
        assert!(!err.to_string().is_empty());
    }
}
