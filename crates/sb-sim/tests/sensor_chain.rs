//! The sensor chain's fast paths give what its plain ones give, bit for bit (issue 13): a step's
//! encoder grid sampled in one call (`Sampler::sample_step`) against the point-by-point samples
//! of the whole interpolated state, and the observer's measurement without the paper's fusion
//! (`measure_for_observer`) against `measure`'s.

use nalgebra::SVector;
use sb_model::Coords;
use sb_sim::hybrid::Sampler;
use sb_sim::integrator::{Dopri5, Tolerances};
use sb_sim::plant::DIM;
use sb_sim::sensors::{ChassisMotion, SensorChain, SensorSettings};

/// The angles of a robot rocking on the edge: φ, α and θ oscillate at different rates (a few
/// rad/s, so both encoders cross many boundaries in a step and stand still between swings).
fn rocking(t: f64, _y: &SVector<f64, DIM>) -> SVector<f64, DIM> {
    let mut d = SVector::<f64, DIM>::zeros();
    d[1] = 3.0 * (7.0 * t).cos();
    d[2] = 0.4 * (3.0 * t).sin();
    d[3] = -0.8 * (5.0 * t).cos() + 0.1;
    d
}

/// A value's every field as printed (the shortest round-trip form of each float, so equal text
/// is equal bits, but for NaN payloads: every NaN prints as NaN).
fn bits(v: &impl std::fmt::Debug) -> String {
    format!("{v:?}")
}

fn start() -> (SVector<f64, DIM>, Coords<f64>) {
    let q0 = Coords::new(0.1, 0.0, 2.5, 0.2);
    let mut y0 = SVector::<f64, DIM>::zeros();
    y0.fixed_rows_mut::<4>(0).copy_from(&q0);
    (y0, q0)
}

#[test]
fn a_step_sampled_in_one_call_feeds_the_encoders_as_sampling_point_by_point() {
    let (y0, q0) = start();
    let settings = SensorSettings::default();
    let dt = settings.edge_sample_dt;
    let mut fast = SensorChain::new(settings, 0.0, &q0).unwrap();
    let mut plain = fast.clone();
    let mut f = rocking;
    let tol = Tolerances { rtol: 1e-9, atol: 1e-12, ..Tolerances::default() };
    let mut stepper = Dopri5::new(&mut f, 0.0, &y0, 2.0, &tol, None).unwrap();
    let (mut edges, mut steps) = (0u64, 0);
    while !stepper.is_finished() {
        let t_from = stepper.t();
        let dense = *stepper.step(&mut f).unwrap();
        let t_to = stepper.t();
        let k_first = (t_from / dt).floor() + 1.0;
        fast.sample_step(&dense, k_first, dt, t_to);
        let mut k = k_first;
        while k * dt <= t_to {
            let t = k * dt;
            plain.sample(t, &dense.eval(t).fixed_rows::<4>(0).into_owned());
            k += 1.0;
        }
        steps += 1;
        // Read both chains now and then: the counts, edges and velocities agree exactly.
        if steps % 5 == 0 {
            let (q, qd) = (dense.eval(t_to).fixed_rows::<4>(0).into_owned(), rocking(t_to, &y0).fixed_rows::<4>(1).into_owned());
            let qd = Coords::new(0.0, qd[0], qd[1], qd[2]);
            let (m_fast, r_fast) = fast.measure_for_observer(t_to, &q, &qd, ChassisMotion::at(q[3], (0.0, 0.0)));
            let (m_plain, r_plain) = plain.measure_for_observer(t_to, &q, &qd, ChassisMotion::at(q[3], (0.0, 0.0)));
            assert_eq!(bits(&r_fast), bits(&r_plain), "readings at t = {t_to}");
            assert_eq!(bits(&m_fast), bits(&m_plain), "measurement at t = {t_to}");
            edges += u64::from(r_fast.tread_shaft.edges + r_fast.tread_motor.edges);
        }
    }
    assert_eq!(fast.edge_errors(), 0);
    assert_eq!(plain.edge_errors(), 0);
    // The comparison saw real traffic: thousands of edges over tens of steps.
    assert!(edges > 1000 && steps > 20, "{edges} edges in {steps} steps");
}

#[test]
fn the_observer_measurement_is_the_same_without_the_paper_fusion() {
    let (y0, q0) = start();
    let mut with_fusion = SensorChain::new(SensorSettings::default(), 0.0, &q0).unwrap();
    let mut without = with_fusion.clone();
    let h = 0.01;
    // φ, α, θ of `rocking` integrated in closed form.
    let path = |t: f64| {
        Coords::new(0.1, 3.0 / 7.0 * (7.0 * t).sin(), 2.5 + 0.4 / 3.0 * (1.0 - (3.0 * t).cos()), 0.2 - 0.16 * (5.0 * t).sin() + 0.1 * t)
    };
    let mut paper_estimates = 0;
    for k in 1..=300 {
        let t = k as f64 * h;
        // The encoder grid between control instants, then the instant itself.
        for s in 1..20 {
            let ts = t - h + s as f64 * h / 20.0;
            with_fusion.sample(ts, &path(ts));
            without.sample(ts, &path(ts));
        }
        let d = rocking(t, &y0);
        let qd = Coords::new(0.0, d[1], d[2], d[3]);
        let accel = (0.3 * t.sin(), 0.1 * t.cos());
        let sensed = with_fusion.measure(t, &path(t), &qd, ChassisMotion::at(path(t)[3], accel));
        let (m, readings) = without.measure_for_observer(t, &path(t), &qd, ChassisMotion::at(path(t)[3], accel));
        assert_eq!(bits(&readings), bits(&sensed.readings), "readings at t = {t}");
        assert_eq!(bits(&m), bits(&sensed.measurement), "measurement at t = {t}");
        paper_estimates += usize::from(sensed.x.iter().all(|v| v.is_finite()));
    }
    // The paper's chain did run on the one side (its x̂ exists once its IMU filter started).
    assert!(paper_estimates > 100, "{paper_estimates} paper estimates");
}

/// Edge times of the exact timing (`sb_sim::edge_timing`) against a 1 µs sampled reference on
/// the same trajectory, and those of the 0.5 ms sampling (the loop's default before exact timing): the same
/// edges, the exact ones on the reference's tick (25 ns) or one off, the 0.5 ms ones further.
#[test]
fn exact_edge_timing_is_the_fine_sampling_limit() {
    use sb_estim::Edge;
    use sb_estim::sensor_model::{EdgeGenerator, EncoderImperfections};
    use sb_sim::edge_timing::{ShaftCurve, feed_exact};
    let (y0, _) = start();
    let mut f = rocking;
    let tol = Tolerances { rtol: 1e-10, atol: 1e-13, ..Tolerances::default() };
    let generator = || {
        let mut g = EdgeGenerator::new(5000, 40_000_000, EncoderImperfections::TEN_PERCENT_TEN_DEGREES).unwrap();
        g.start(0.0, 0.0);
        g
    };
    let (mut exact, mut coarse, mut fine) = (generator(), generator(), generator());
    let (mut e_exact, mut e_coarse, mut e_fine) = (Vec::<Edge>::new(), Vec::<Edge>::new(), Vec::<Edge>::new());
    let c = [0.0, 1.0, -1.0, 0.0];
    let angle = |y: &SVector<f64, DIM>| y[1] - y[2];
    let mut stepper = Dopri5::new(&mut f, 0.0, &y0, 2.0, &tol, None).unwrap();
    while !stepper.is_finished() {
        let t_from = stepper.t();
        let dense = *stepper.step(&mut f).unwrap();
        let t_to = stepper.t();
        let curve = ShaftCurve::new(&dense, &c, 1.0, angle(&y0)).unwrap();
        // The coordinate-difference constructor the sensor chain uses is this curve (equal
        // coefficients, compared with ==).
        assert_eq!(ShaftCurve::difference(&dense, 1, 2, 1.0, angle(&y0)), Some(curve));
        let motor = ShaftCurve::new(&dense, &[0.0, 0.0, 1.0, -1.0], 3.7, 0.25).unwrap();
        assert_eq!(ShaftCurve::difference(&dense, 2, 3, 3.7, 0.25), Some(motor));
        feed_exact(&mut exact, &curve, curve.theta(t_from), curve.theta(t_to), 1e-9, |e| e_exact.push(e));
        for (g, out, dt) in [(&mut coarse, &mut e_coarse, 5e-4), (&mut fine, &mut e_fine, 1e-6)] {
            let mut k = (t_from / dt).floor() + 1.0;
            while k * dt <= t_to {
                let t = k * dt;
                g.advance(t, angle(&dense.eval(t)) - angle(&y0), |e| out.push(e));
                k += 1.0;
            }
        }
    }
    let worst = |a: &[Edge], b: &[Edge]| {
        assert_eq!(a.len(), b.len(), "edge counts");
        a.iter().zip(b).map(|(x, y)| {
            assert_eq!((x.channel, x.polarity), (y.channel, y.polarity));
            x.tick.abs_diff(y.tick)
        }).max().unwrap()
    };
    let (d_exact, d_coarse) = (worst(&e_exact, &e_fine), worst(&e_coarse, &e_fine));
    println!("{} edges; against 1 us sampling: exact within {d_exact} ticks, 0.5 ms sampling within {d_coarse} ticks (25 ns)", e_fine.len());
    assert!(e_fine.len() > 2000, "{} edges", e_fine.len());
    assert!(d_exact <= 1, "exact timing {d_exact} ticks off");
    assert!(d_coarse > 10 * d_exact.max(1), "the 0.5 ms sampling is only {d_coarse} ticks off");
}

/// The sensor chain with exact timing (`SensorSettings::edge_timing`) against the same chain
/// sampling every 1 µs, on the rocking trajectory with both encoders' imperfections: the same
/// counts and edges at every reading (the shafts' curves, their gains and power-up offsets are
/// the chain's), velocities within 1e-3.
#[test]
fn the_chain_with_exact_timing_reads_as_a_fine_sampling_does() {
    use sb_estim::sensor_model::EncoderImperfections;
    use sb_sim::edge_timing::EdgeTiming;
    let (y0, q0) = start();
    let base = SensorSettings { imperfections: EncoderImperfections::TEN_PERCENT_TEN_DEGREES, ..SensorSettings::default() };
    let mut exact = SensorChain::new(SensorSettings { edge_timing: EdgeTiming::Exact, ..base }, 0.0, &q0).unwrap();
    let dt = 1e-6;
    let mut fine = SensorChain::new(SensorSettings { edge_sample_dt: dt, edge_timing: EdgeTiming::Sampled, ..base }, 0.0, &q0).unwrap();
    assert!(exact.exact() && !fine.exact());
    let mut f = rocking;
    let tol = Tolerances { rtol: 1e-10, atol: 1e-13, ..Tolerances::default() };
    let mut stepper = Dopri5::new(&mut f, 0.0, &y0, 2.0, &tol, None).unwrap();
    let (mut edges, mut steps) = ([0u64; 2], 0);
    while !stepper.is_finished() {
        let t_from = stepper.t();
        let dense = *stepper.step(&mut f).unwrap();
        let t_to = stepper.t();
        exact.sample_exact(&dense, t_from, t_to);
        fine.sample_step(&dense, (t_from / dt).floor() + 1.0, dt, t_to);
        steps += 1;
        if steps % 3 == 0 {
            let q = dense.eval(t_to).fixed_rows::<4>(0).into_owned();
            let d = rocking(t_to, &y0);
            let qd = Coords::new(0.0, d[1], d[2], d[3]);
            let (_, a) = exact.measure_for_observer(t_to, &q, &qd, ChassisMotion::at(q[3], (0.0, 0.0)));
            let (_, b) = fine.measure_for_observer(t_to, &q, &qd, ChassisMotion::at(q[3], (0.0, 0.0)));
            for (x, y, i) in [(a.tread_shaft, b.tread_shaft, 0), (a.tread_motor, b.tread_motor, 1)] {
                assert_eq!((x.counts, x.edges), (y.counts, y.edges), "encoder {i} at t = {t_to}");
                assert!((x.velocity - y.velocity).abs() <= 1e-3 * y.velocity.abs().max(1e-3), "encoder {i} velocity at t = {t_to}: {} vs {}", x.velocity, y.velocity);
                edges[i] += u64::from(x.edges);
            }
        }
    }
    assert_eq!((exact.edge_errors(), fine.edge_errors()), (0, 0));
    // Both encoders saw traffic.
    assert!(edges[0] > 1000 && edges[1] > 1000, "edges {edges:?}");
}
