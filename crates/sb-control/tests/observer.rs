//! The runtime observer: it converges on the linear plant it was designed for (f64 and f32),
//! its accelerometer rows predict the nonlinear model's reading, the output-feedback loop is
//! stable at every scheduled point of the climb, and bad input is flagged without divergence.

use nalgebra::{SVector, Vector2};
use sb_control::observer_design::{NZ, accelerometer_rows, observer_design};
use sb_control::{
    Climb, DesignSettings, Measurement, NormRule, Observer, ObserverSchedule, ObserverSettings, Reference, design,
    output_feedback_radius, schedule,
};
use sb_model::friction::FrictionLaw;
use sb_model::kinematics::chassis_acceleration;
use sb_model::reduced::full_state;
use sb_model::{Input, Mode, Params, Real, horizontal_equilibrium, projected_dynamics};

/// The measurement a noise-free linear plant in deviation z (reference `r`, previous command
/// deviation `u_prev`) gives the observer. The accelerometer reads the specific force
/// f = (a_X, a_Y + g) in body axes x_b = (−cos θ, sin θ), y_b = (sin θ, cos θ) (sb-estim's IMU
/// model), with the linear model's centre-of-mass acceleration a = rows + (g δθ, 0).
fn measure<T: Real>(
    z: &SVector<f64, NZ>,
    u_prev: &Vector2<f64>,
    r: &Reference<f64>,
    o: &sb_control::ObserverDesign<f64>,
    g: f64,
) -> Measurement<T> {
    let x = r.x + z.fixed_rows::<6>(0);
    let rows = o.accel * z + o.accel_u * u_prev;
    let (fx, fy) = (rows[0] + g * (x[2] - r.x[2]), rows[1] + g);
    let (st, ct) = x[2].sin_cos();
    Measurement {
        tread_angle: T::lit(x[0] - x[1]),
        chassis_angle: T::lit(x[1] - x[2]),
        gyro: T::lit(x[5]),
        accel_x: T::lit(-ct * fx + st * fy),
        accel_y: T::lit(st * fx + ct * fy),
        tread_rate: T::lit(f64::NAN),
        chassis_rate: T::lit(f64::NAN),
        tread_stuck: false,
        chassis_stuck: false,
    }
}

fn horizontal_observer() -> (sb_control::ObserverDesign<f64>, Reference<f64>, Params<f64>) {
    let p = Params::<f64>::switchblade();
    let e = horizontal_equilibrium(&p).unwrap();
    (observer_design(&p, &e, 0.01, &ObserverSettings::default()).unwrap(), Reference::from(e), p)
}

macro_rules! converges_on_the_linear_plant {
    ($name:ident, $t:ty, $tol:expr) => {
        #[test]
        fn $name() {
            let (o, r, p) = horizontal_observer();
            let mut obs = Observer::<$t, 3>::new(ObserverSchedule::constant(&o, p.g()).cast());
            let rt = Reference::<$t> { x: r.x.map(|v| <$t>::lit(v)), u: r.u.map(|v| <$t>::lit(v)) };
            // A true deviation in every state and a friction torque on each joint, then the free
            // linear plant under a known command.
            let mut z = SVector::<f64, NZ>::from_column_slice(&[0.02, -0.01, 0.03, 0.1, -0.2, 0.15, 0.4, -0.3]);
            // The plant is an inverted pendulum: keep it bounded with the LQI on the true state.
            let gain = design(&p, &horizontal_equilibrium(&p).unwrap(), &DesignSettings::default()).unwrap().k_paper();
            let mut xi = Vector2::<f64>::zeros();
            let mut u_prev = Vector2::zeros();
            let (mut first, mut last, mut friction_err) = (0.0, 0.0, 0.0);
            for k in 0..600 {
                let y = measure::<$t>(&z, &u_prev, &r, &o, p.g());
                let est = obs.correct(&y, &rt);
                assert!(!est.faults.safe_stop() || k == 0, "step {k}: {:?}", est.faults);
                let err: f64 = (0..6).map(|j| (est.x[j].to_f64() - (r.x[j] + z[j])).powi(2)).sum::<f64>().sqrt();
                if k == 1 {
                    first = err;
                }
                last = err;
                friction_err = (est.friction.map(|v| v.to_f64()) - Vector2::new(z[6], z[7])).norm();
                let mut xbar = SVector::<f64, 8>::zeros();
                xbar.fixed_rows_mut::<6>(0).copy_from(&z.fixed_rows::<6>(0));
                xbar.fixed_rows_mut::<2>(6).copy_from(&xi);
                let u_tilde: Vector2<f64> = gain * xbar;
                obs.predict(&(rt.u + u_tilde.map(|v| <$t>::lit(v))));
                xi += sb_control::augment::integral_output::<f64>() * z.fixed_rows::<6>(0) * 0.01;
                z = o.f * z + o.g * u_tilde;
                u_prev = u_tilde;
            }
            assert!(first > 1e-3, "the start was off: {first}");
            assert!(last < $tol * first, "estimate error after 6 s: {last} (start {first})");
            assert!(friction_err < 0.05, "friction torques within 0.05 N·m: {friction_err}");
        }
    };
}

converges_on_the_linear_plant!(converges_on_the_linear_plant_f64, f64, 2e-2);
converges_on_the_linear_plant!(converges_on_the_linear_plant_f32, f32, 2e-2);

#[test]
fn accelerometer_rows_predict_the_nonlinear_reading() {
    let p = Params::<f64>::switchblade();
    let e = sb_model::equilibrium::equilibrium_at_w(&p, 0.1, 150f64.to_radians()).unwrap();
    let (h, hu) = accelerometer_rows(&p, &e).unwrap();
    for scale in [1e-3, 1e-2] {
        let dx = [0.5, -0.3, 1.0, 2.0, -1.0, 1.5].map(|v| v * scale);
        let du = Input::new(2.0 * scale, -scale);
        let mut x = e.state();
        for j in 0..6 {
            x[j] += dx[j];
        }
        let (q, qd) = full_state(&p, &x);
        let pd = projected_dynamics(&p, Mode::NoSlip, &q, &qd, &(e.u + du), FrictionLaw::Off).unwrap();
        let a = chassis_acceleration(&p, &q, &qd, &pd.qdd);
        // What the IMU reads, rotated back with θ* (observer.rs), minus gravity.
        let th = x[2];
        let (ax, ay) = (-th.cos() * a.x + th.sin() * (a.y + p.g()), th.sin() * a.x + th.cos() * (a.y + p.g()));
        let (st, ct) = e.theta.sin_cos();
        let meas = Vector2::new(-ct * ax + st * ay, st * ax + ct * ay - p.g());
        let mut z = SVector::<f64, NZ>::zeros();
        for j in 0..6 {
            z[j] = dx[j];
        }
        let pred = h * z + hu * du;
        let err = (meas - pred).norm();
        // First order: the error shrinks with the square of the excursion.
        assert!(err < 2.0 * scale * scale * 100.0, "scale {scale}: {meas} vs {pred}, error {err}");
        assert!(meas.norm() > 10.0 * err, "the reading is dominated by the linear part");
    }
}

#[test]
fn output_feedback_loop_is_stable_along_the_climb() {
    let p = Params::<f64>::switchblade().to_builder();
    let mut b = p;
    b.sigma_s = 8.0;
    let p: Params<f64> = b.build().unwrap();
    let climb = Climb::new(&p, 150f64.to_radians(), 20).unwrap();
    let (_, designs) = schedule::<f64, 5>(&p, &climb, &DesignSettings::default(), NormRule::None).unwrap();
    for d in &designs {
        let o = observer_design(&p, &d.equilibrium, 0.01, &ObserverSettings::default()).unwrap();
        let rho = output_feedback_radius(&o, &d.k_paper(), 0.01).unwrap();
        assert!(rho < 1.0, "phi* = {}: output-feedback radius {rho}", d.equilibrium.phi);
        assert!(o.spectral_radius.iter().all(|r| *r < 1.0), "{:?}", o.spectral_radius);
    }
    // A controller that is not stabilizing is caught by the same check.
    let e = horizontal_equilibrium(&p).unwrap();
    let o = observer_design(&p, &e, 0.01, &ObserverSettings::default()).unwrap();
    let d = design(&p, &e, &DesignSettings::default()).unwrap();
    assert!(output_feedback_radius(&o, &(-d.k_paper()), 0.01).unwrap() > 1.0);
}

#[test]
fn bad_measurements_are_flagged_and_the_estimate_stays_finite() {
    let (o, r, p) = horizontal_observer();
    let mut obs = Observer::<f64, 1>::new(ObserverSchedule::constant(&o, p.g()));
    let z = SVector::<f64, NZ>::zeros();
    let good = measure::<f64>(&z, &Vector2::zeros(), &r, &o, p.g());
    let e = obs.correct(&good, &r);
    assert!(!e.faults.safe_stop());
    obs.predict(&r.u);
    // One NaN gyro sample: used as missing, flagged, not unsafe.
    let mut bad = good;
    bad.gyro = f64::NAN;
    let e = obs.correct(&bad, &r);
    assert!(e.faults.missing_measurement && !e.faults.safe_stop());
    assert!(e.x.iter().all(|v| v.is_finite()));
    obs.predict(&r.u);
    // Lost for longer than MAX_MISSING_STEPS: unsafe; the estimate still finite and bounded.
    let mut unsafe_seen = false;
    for _ in 0..=sb_control::observer::MAX_MISSING_STEPS + 1 {
        let mut bad = good;
        bad.accel_x = f64::INFINITY;
        let e = obs.correct(&bad, &r);
        unsafe_seen |= e.faults.measurement_lost;
        assert!(e.x.iter().all(|v| v.is_finite() && v.abs() < 10.0), "{:?}", e.x);
        obs.predict(&Input::zeros());
    }
    assert!(unsafe_seen);
    // Good again: no longer unsafe.
    let e = obs.correct(&good, &r);
    assert!(!e.faults.safe_stop(), "{:?}", e.faults);
    // A NaN reference resets and says so.
    let mut nan_ref = r;
    nan_ref.x[0] = f64::NAN;
    let e = obs.correct(&good, &nan_ref);
    assert!(e.faults.non_finite_reference && e.faults.safe_stop());
    // Huge values do not make it non-finite.
    let mut huge = good;
    huge.tread_angle = 1e300;
    let e = obs.correct(&huge, &r);
    assert!(e.x.iter().all(|v| v.is_finite()) || e.faults.diverged);
}

/// `anchor`: the estimate becomes the given state (rates included, which the measurement alone
/// cannot give: a fresh filter starts them at zero), its friction estimate zero; a non-finite
/// anchor is ignored. One period on, the anchored estimate is within 2e-3 of the linear plant,
/// a fresh filter's 20 times further off.
#[test]
fn an_anchor_sets_the_estimate() {
    let (o, r, p) = horizontal_observer();
    let z = SVector::<f64, NZ>::from_column_slice(&[0.02, -0.01, 0.03, 0.1, -0.2, 0.15, 0.0, 0.0]);
    let x = r.x + z.fixed_rows::<6>(0);
    let y = measure::<f64>(&z, &Vector2::zeros(), &r, &o, p.g());
    let mut fresh = Observer::<f64, 1>::new(ObserverSchedule::constant(&o, p.g()));
    let from_sensors = fresh.correct(&y, &r).x;
    assert!((from_sensors[3] - x[3]).abs() > 0.05, "a fresh filter does not know the rates");
    let mut anchored = fresh;
    anchored.anchor(&x, &r);
    let mut bad = x;
    bad[2] = f64::NAN;
    anchored.anchor(&bad, &r);
    // Predict one period and correct with the measurement there: the estimate stays with the
    // plant (the linear model from the anchored state), rates and all.
    let u = r.u;
    anchored.predict(&u);
    let z1 = o.f * z;
    let y1 = measure::<f64>(&z1, &Vector2::zeros(), &r, &o, p.g());
    let e = anchored.correct(&y1, &r);
    fresh.predict(&u);
    let f = fresh.correct(&y1, &r);
    let truth = r.x + z1.fixed_rows::<6>(0);
    let (err, fresh_err) = ((e.x - truth).amax(), (f.x - truth).amax());
    println!("one period on: anchored max error {err:.2e}, fresh {fresh_err:.2e}; friction {:.2e}", e.friction.amax());
    assert!(err < 2e-3 && err < 0.05 * fresh_err, "{err} vs {fresh_err}");
}

/// The friction input from the input matrix (E = B S, what the floor perch's filter uses)
/// agrees with sb-model's own friction input on the edge model, at the horizontal perch and
/// along the climb: eq (3)'s torques enter the same joints as eq (4)'s motors.
#[test]
fn friction_input_is_the_input_matrix_times_s() {
    use sb_control::linearize::{Jacobian, linearize};
    use sb_control::observer_design::friction_from_input;
    use sb_model::reduced::friction_input;
    let p = Params::<f64>::switchblade();
    let climb = Climb::new(&p, 150f64.to_radians(), 8).unwrap();
    let mut points = vec![horizontal_equilibrium(&p).unwrap()];
    points.extend((0..5).map(|i| climb.at(&p, i as f64 / 4.0).unwrap()));
    for eq in points {
        let lin = linearize(&p, &eq, Jacobian::Consistent).unwrap();
        let e = friction_input(&p, &eq.state()).unwrap();
        let from_b = friction_from_input(&p, &lin.b);
        let err = (e - from_b).amax() / e.amax();
        assert!(
            err < 1e-12,
            "alpha {:.1} deg: relative difference {err:e}",
            eq.alpha.to_degrees()
        );
    }
}

/// One filter per support (`sb_control::estimator::PerSupport`): the floor filter runs until
/// the law's support changes; the edge filter then starts from the floor filter's last
/// estimate (rates and all) and is the one corrected and predicted from then on; a fresh
/// filter that has nothing to start from initializes from its next measurement.
#[test]
fn a_change_of_support_starts_the_next_filter_from_the_last_estimate() {
    use sb_control::{Estimator, PerSupport, Support};
    let (o, r, p) = horizontal_observer();
    let z = SVector::<f64, NZ>::from_column_slice(&[0.02, -0.01, 0.03, 0.1, -0.2, 0.15, 0.0, 0.0]);
    let x = r.x + z.fixed_rows::<6>(0);
    let y = measure::<f64>(&z, &Vector2::zeros(), &r, &o, p.g());
    let table = ObserverSchedule::constant(&o, p.g());
    let mut floor = Observer::<f64, 1>::new(table);
    floor.anchor(&x, &r);
    let mut per = PerSupport::new(Observer::<f64, 1>::new(table), floor, Support::Floor);
    let on_floor = Estimator::correct(&mut per, &y, &r);
    assert!(!per.select(Support::Floor, &r));
    assert_eq!((per.active(), per.switches()), (Support::Floor, 0));
    assert!(per.select(Support::Edge, &r));
    assert_eq!((per.active(), per.switches()), (Support::Edge, 1));
    Estimator::predict(&mut per, &r.u);
    let y1 = measure::<f64>(&(o.f * z), &Vector2::zeros(), &r, &o, p.g());
    let on_edge = Estimator::correct(&mut per, &y1, &r);
    // Exactly a filter anchored at the floor's estimate, predicted and corrected.
    let mut by_hand = Observer::<f64, 1>::new(table);
    by_hand.anchor(&on_floor.x, &r);
    by_hand.predict(&r.u);
    assert_eq!(on_edge.x, by_hand.correct(&y1, &r).x);
    // And close to the plant, unlike a filter that starts from the sensors (no rates).
    let mut fresh = Observer::<f64, 1>::new(table);
    fresh.correct(&y, &r);
    fresh.predict(&r.u);
    let truth = r.x + (o.f * z).fixed_rows::<6>(0);
    let (err, fresh_err) = (
        (on_edge.x - truth).amax(),
        (fresh.correct(&y1, &r).x - truth).amax(),
    );
    println!(
        "floor estimate error {:.2e}; one period after the switch {err:.2e} (fresh filter {fresh_err:.2e})",
        (on_floor.x - x).amax()
    );
    assert!(
        err < 0.1 * fresh_err,
        "the edge filter after the switch: error {err} vs {fresh_err}"
    );
    // Nothing to start from: the next filter reads its state from the sensors.
    let mut cold = PerSupport::new(
        Observer::<f64, 1>::new(table),
        Observer::<f64, 1>::new(table),
        Support::Floor,
    );
    cold.select(Support::Edge, &r);
    let at_rest = measure::<f64>(&SVector::zeros(), &Vector2::zeros(), &r, &o, p.g());
    let e = Estimator::correct(&mut cold, &at_rest, &r);
    assert!(
        !e.faults.not_initialised && (e.x - r.x).amax() < 1e-9,
        "{:?} {:?}",
        e.faults,
        e.x - r.x
    );
}
