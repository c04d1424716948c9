//! `dlqe`: the filter DARE solved as the dual of `dlqr`, checked against the closed form of a
//! scalar filter, against the filter Riccati equation itself, and the two Riccati methods
//! against each other on the observer's own 8-state problem. (python-control's `dlqe` on the
//! same matrices: tests/python/test_bindings_kalman.py.)

use nalgebra::{Matrix1, SMatrix};
use sb_control::observer_design::{NY, NZ, measurement_matrix, observer_design};
use sb_control::{ObserverSettings, RiccatiMethod, RiccatiSettings, dlqe};
use sb_model::{Params, horizontal_equilibrium};

#[test]
fn scalar_random_walk_matches_the_closed_form() {
    // x+ = x + w, y = x + v: P = (q + sqrt(q² + 4 q r)) / 2 (a-priori), L = P / (P + r).
    for (q, r) in [(1.0f64, 1.0f64), (0.01, 4.0), (10.0, 0.1)] {
        let k = dlqe(
            &Matrix1::new(1.0),
            &Matrix1::new(1.0),
            &Matrix1::new(1.0),
            &Matrix1::new(q),
            &Matrix1::new(r),
            &RiccatiSettings::default(),
        )
        .unwrap();
        let p = (q + (q * q + 4.0 * q * r).sqrt()) / 2.0;
        assert!((k.p[(0, 0)] - p).abs() < 1e-10 * p, "P {} vs {p}", k.p[(0, 0)]);
        assert!((k.l[(0, 0)] - p / (p + r)).abs() < 1e-12);
        assert!((k.m[(0, 0)] - p / (p + r)).abs() < 1e-12, "A = 1: M = L");
        assert!((k.e[0].re - (1.0 - p / (p + r))).abs() < 1e-12 && k.e[0].im == 0.0);
    }
}

fn observer_problem() -> (SMatrix<f64, NZ, NZ>, SMatrix<f64, NZ, NZ>, SMatrix<f64, NY, NZ>, SMatrix<f64, NY, NY>) {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    let o = observer_design(&p, &e, 0.01, &ObserverSettings::default()).unwrap();
    let mut c = measurement_matrix(&o.accel);
    c.row_mut(5).fill(0.0);
    c.row_mut(6).fill(0.0);
    let rn = SMatrix::<f64, NY, NY>::from_diagonal(&nalgebra::SVector::from_column_slice(&[
        1e-8, 1e-9, 2.4e-5, 2.5e-3, 2.5e-3, 1.0, 1.0,
    ]));
    (o.f, o.q, c, rn)
}

#[test]
fn observer_gain_solves_the_filter_riccati_equation() {
    let (a, q, c, rn) = observer_problem();
    let k = dlqe(&a, &SMatrix::<f64, NZ, NZ>::identity(), &c, &q, &rn, &RiccatiSettings::default()).unwrap();
    let s = c * k.p * c.transpose() + rn;
    let s_inv = s.try_inverse().unwrap();
    let residual = a * k.p * a.transpose() - a * k.p * c.transpose() * s_inv * c * k.p * a.transpose() + q - k.p;
    assert!(residual.norm() < 1e-9 * k.p.norm(), "filter DARE residual {}", residual.norm() / k.p.norm());
    assert!((k.l - a * k.m).norm() < 1e-12 * k.l.norm(), "L = A M");
    assert!((k.p - k.p.transpose()).norm() < 1e-12 * k.p.norm());
    let radius = k.e.iter().map(|z| z.re.hypot(z.im)).fold(0.0, f64::max);
    assert!(radius < 1.0, "estimator poles inside the unit circle: {radius}");
}

#[test]
fn doubling_and_recursion_give_the_same_filter() {
    let (a, q, c, rn) = observer_problem();
    let g = SMatrix::<f64, NZ, NZ>::identity();
    let fast = dlqe(&a, &g, &c, &q, &rn, &RiccatiSettings::default()).unwrap();
    let slow = RiccatiSettings { method: RiccatiMethod::Recursion, ..RiccatiSettings::default() };
    let slow = dlqe(&a, &g, &c, &q, &rn, &slow).unwrap();
    assert!(fast.iterations < 60 && slow.iterations > fast.iterations, "{} / {}", fast.iterations, slow.iterations);
    assert!((fast.l - slow.l).norm() < 1e-7 * fast.l.norm(), "{}", (fast.l - slow.l).norm() / fast.l.norm());
}

#[test]
fn undetectable_or_singular_problems_are_errors() {
    let s = RiccatiSettings::default();
    // An unstable mode the output cannot see: the Riccati iteration cannot converge.
    let a = nalgebra::Matrix2::new(1.2, 0.0, 0.0, 0.5);
    let c = SMatrix::<f64, 1, 2>::new(0.0, 1.0);
    let q = nalgebra::Matrix2::identity();
    assert!(dlqe(&a, &q, &c, &q, &Matrix1::new(1.0), &s).is_err());
    // A singular (zero) measurement noise.
    let c = SMatrix::<f64, 1, 2>::new(1.0, 1.0);
    assert!(dlqe(&a, &q, &c, &q, &Matrix1::new(0.0), &s).is_err());
    // NaN input.
    assert!(dlqe(&a.map(|_| f64::NAN), &q, &c, &q, &Matrix1::new(1.0), &s).is_err());
}
