//! Paths through knots on the equilibrium manifold: the constant-α* case is `Climb` bit for
//! bit, the reference rates are the time derivatives of the reference pose, and bad knots are
//! named.
use sb_control::{Climb, Path, PathError};
use sb_model::Params;

fn strong() -> Params<f64> {
    let mut b = Params::<f64>::builder();
    b.set("sigma_S", 8.0).unwrap();
    b.build().unwrap()
}

#[test]
fn two_knots_at_constant_alpha_are_the_climb() {
    let p = strong();
    let climb = Climb::between(&p, 150f64.to_radians(), 0.0, 0.252, 20).unwrap();
    for c in [climb, climb.reversed()] {
        let path = Path::from_climb(&c);
        for k in 0..=200 {
            let t = 22.0 * k as f64 / 200.0;
            assert_eq!(path.reference(&p, t, 20.0).unwrap(), c.reference(&p, t, 20.0).unwrap(), "t = {t}");
        }
    }
}

#[test]
fn reference_rates_are_derivatives_of_the_reference_pose() {
    let p = strong();
    let knots = [(0.03, 133f64.to_radians()), (0.10, 126f64.to_radians()), (0.232, 138f64.to_radians())];
    let path = Path::new(&p, &knots, 8).unwrap();
    let duration = 20.0;
    // Central differences away from the knots (α* has a kink there).
    for &t in &[2.0, 5.5, 11.0, 15.0, 18.5] {
        let h = 1e-5;
        let (a, b) = (path.reference(&p, t - h, duration).unwrap(), path.reference(&p, t + h, duration).unwrap());
        let r = path.reference(&p, t, duration).unwrap();
        for i in 0..3 {
            let fd = (b.x[i] - a.x[i]) / (2.0 * h);
            assert!((r.x[i + 3] - fd).abs() < 1e-6 * (1.0 + fd.abs()), "t = {t}, rate {i}: {} vs {fd}", r.x[i + 3]);
        }
    }
    // Reversed: the same poses backwards in time.
    let back = path.reversed();
    for k in 0..=10 {
        let s = k as f64 / 10.0;
        let (f, b) = (path.at(&p, s).unwrap(), back.at(&p, 1.0 - s).unwrap());
        assert!((f.w - b.w).abs() < 1e-12 && (f.alpha - b.alpha).abs() < 1e-12 && (f.theta - b.theta).abs() < 1e-9);
    }
}

#[test]
fn bad_knots_are_named() {
    let p = strong();
    let a = 130f64.to_radians();
    assert_eq!(Path::new(&p, &[(0.1, a)], 2), Err(PathError::TooFewKnots));
    assert_eq!(Path::new(&p, &[(0.1, a), (0.1, a)], 2), Err(PathError::WNotMonotone { knot: 1 }));
    assert_eq!(Path::new(&p, &[(0.1, a), (0.2, a), (0.15, a)], 2), Err(PathError::WNotMonotone { knot: 2 }));
    assert_eq!(Path::new(&p, &[(0.1, a), (f64::NAN, a)], 2), Err(PathError::NotFinite { knot: 1 }));
    // α* rising faster than 1/(r + ρ) per metre folds φ*.
    assert_eq!(Path::new(&p, &[(0.10, a), (0.11, a), (0.12, a + 0.2)], 2), Err(PathError::PhiNotMonotone { knot: 2 }));
    // Off the manifold: at 100° the far part of the tread is unreachable (eq 17).
    let e = Path::new(&p, &[(0.02, 100f64.to_radians()), (0.24, 100f64.to_radians())], 4).unwrap_err();
    assert!(matches!(e, PathError::Infeasible(_)), "{e}");
    let many: Vec<(f64, f64)> = (0..200).map(|i| (0.02 + 0.001 * i as f64, a)).collect();
    assert!(matches!(Path::new(&p, &many, 1), Err(PathError::TooManyKnots { given: 200 })));
}
