//! Sensor fusion (§IV-C-3): the sums of relative angles, gear ratios and signs, the φ source,
//! rejection of bad IMU samples, and an end-to-end run with generated encoder edges and the IMU
//! model against a known motion.

use sb_estim::sensor_model::{EdgeGenerator, EncoderImperfections, ImuModel, ImuModelConfig};
use sb_estim::{
    EncoderConfig, EncoderFaults, EncoderReading, FusionConfig, FusionFaults, ImuSample, LikeEdge,
    PhiSource, SensorFusion, VelocityEstimator,
};

fn reading(angle: f64, velocity: f64) -> EncoderReading<f64> {
    EncoderReading {
        counts: 0,
        angle,
        velocity,
        edges: 0,
        faults: EncoderFaults::EMPTY,
    }
}

fn level_imu(theta: f64, thetad: f64) -> ImuSample<f64> {
    ImuSample {
        gyro: thetad,
        accel_x: 9.81 * theta.sin(),
        accel_y: 9.81 * theta.cos(),
    }
}

#[test]
fn sums_relative_angles_through_gear_ratios() {
    let config = FusionConfig {
        gamma_t: 20.0,
        gamma_s: 40.0,
        tread_motor_sign: -1.0,
        ..FusionConfig::default()
    };
    let mut f = SensorFusion::new(config).unwrap();
    let theta = 0.4;
    // α − θ = 0.3 rad seen by the motor as −20·0.3 (sign −1); φ − α = 1.1 on the tread shaft.
    let out = f.update(
        level_imu(theta, 0.0),
        &reading(1.1, 0.5),
        &reading(-6.0, -2.0),
        None,
    );
    assert!(out.is_valid(), "{:?}", out.faults);
    let x = out.x;
    assert!((x[2] - theta).abs() < 1e-12);
    assert!((x[1] - (theta + 0.3)).abs() < 1e-12);
    assert!((x[0] - (theta + 0.3 + 1.1)).abs() < 1e-12);
    assert!((x[4] - 0.1).abs() < 1e-12, "α̇ = θ̇ + 2/20");
    assert!((x[3] - 0.6).abs() < 1e-12, "φ̇ = α̇ + 0.5");
}

#[test]
fn phi_from_sprocket_motor() {
    let config = FusionConfig {
        phi_source: PhiSource::SprocketMotor,
        ..FusionConfig::default()
    };
    let mut f = SensorFusion::new(config).unwrap();
    let out = f.update(
        level_imu(0.0, 0.0),
        &reading(9.0, 9.0),
        &reading(0.0, 0.0),
        Some(&reading(30.0, 60.0)),
    );
    assert!((out.x[0] - 1.0).abs() < 1e-12 && (out.x[3] - 2.0).abs() < 1e-12);
    let out = f.update(
        level_imu(0.0, 0.0),
        &reading(9.0, 9.0),
        &reading(0.0, 0.0),
        None,
    );
    assert!(out.faults.contains(FusionFaults::PHI_SOURCE_MISSING));
    assert!((out.x[0] - 9.0).abs() < 1e-12);
}

#[test]
fn bad_imu_sample_is_flagged_and_theta_holds() {
    let mut f = SensorFusion::new(FusionConfig::<f64>::default()).unwrap();
    let first = f.update(
        ImuSample {
            gyro: f64::NAN,
            accel_x: 0.0,
            accel_y: 9.81,
        },
        &reading(0.0, 0.0),
        &reading(0.0, 0.0),
        None,
    );
    assert!(first.faults.contains(FusionFaults::IMU_NOT_INITIALISED));
    let good = f.update(
        level_imu(0.2, 0.1),
        &reading(0.0, 0.0),
        &reading(0.0, 0.0),
        None,
    );
    assert!(good.is_valid());
    let bad = f.update(
        ImuSample {
            accel_y: f64::NAN,
            ..level_imu(0.2, 0.1)
        },
        &reading(0.0, 0.0),
        &reading(0.0, 0.0),
        None,
    );
    assert!(bad.faults.contains(FusionFaults::IMU_REJECTED) && !bad.is_valid());
    assert_eq!((bad.x[2], bad.x[5]), (good.x[2], good.x[5]));
    assert!(bad.x.iter().all(|v| v.is_finite()));
}

#[test]
fn encoder_faults_are_passed_on() {
    let mut f = SensorFusion::new(FusionConfig::<f32>::default()).unwrap();
    let mut r = EncoderReading {
        counts: 0,
        angle: 0.0f32,
        velocity: 0.0,
        edges: 0,
        faults: EncoderFaults::INVALID_TRANSITION,
    };
    let imu = ImuSample {
        gyro: 0.0f32,
        accel_x: 0.0,
        accel_y: 9.81,
    };
    let out = f.update(imu, &r, &reading32(), Some(&r));
    assert!(
        out.faults
            .contains(FusionFaults::TREAD_SHAFT_ENCODER | FusionFaults::SPROCKET_MOTOR_ENCODER)
    );
    assert!(!out.faults.contains(FusionFaults::TREAD_MOTOR_ENCODER));
    r.faults = EncoderFaults::EMPTY;
    assert!(f.update(imu, &r, &reading32(), Some(&r)).is_valid());
}

fn reading32() -> EncoderReading<f32> {
    EncoderReading {
        counts: 0,
        angle: 0.0,
        velocity: 0.0,
        edges: 0,
        faults: EncoderFaults::EMPTY,
    }
}

#[test]
fn end_to_end_constant_rates() {
    // The robot turns at constant relative rates: θ̇ = 0.05, α − θ grows at 0.2, φ − α at 0.8 rad/s.
    let (thetad, alpha_rel_d, phi_rel_d) = (0.05, 0.2, 0.8);
    let theta0 = 0.3;
    let config = FusionConfig::<f64>::default();
    let mut fusion = SensorFusion::new(config).unwrap();
    let tread_cfg = EncoderConfig::tread_shaft();
    let motor_cfg = EncoderConfig::motor_shaft();
    let imperfect = EncoderImperfections::TEN_PERCENT_TEN_DEGREES;
    let mut tread_gen =
        EdgeGenerator::new(tread_cfg.cpr(), tread_cfg.clock_hz(), imperfect).unwrap();
    let mut motor_gen =
        EdgeGenerator::new(motor_cfg.cpr(), motor_cfg.clock_hz(), imperfect).unwrap();
    let mut tread = LikeEdge::<f64>::new(tread_cfg, tread_gen.start(0.0, 0.0));
    let mut motor = LikeEdge::<f64>::new(motor_cfg, motor_gen.start(0.0, 0.0));
    let mut imu = ImuModel::new(ImuModelConfig::default(), 7);
    let h = 0.01;
    let mut last = None;
    for k in 1..=2000u64 {
        for j in 1..=20 {
            let t = (k - 1) as f64 * h + j as f64 * h / 20.0;
            tread_gen.advance(t, phi_rel_d * t, |e| tread.push_edge(e).unwrap());
            motor_gen.advance(t, config.gamma_t * alpha_rel_d * t, |e| {
                motor.push_edge(e).unwrap()
            });
        }
        let t = k as f64 * h;
        let now = k * 400_000;
        let theta = theta0 + thetad * t;
        let sample = imu.sample(theta, thetad, (0.0, 0.0));
        let out = fusion.update(sample, &tread.update(now), &motor.update(now), None);
        assert!(out.x.iter().all(|v| v.is_finite()));
        last = Some((t, out));
    }
    let (t, out) = last.unwrap();
    let theta = theta0 + thetad * t;
    let truth = [
        theta + (alpha_rel_d + phi_rel_d) * t,
        theta + alpha_rel_d * t,
        theta,
        thetad + alpha_rel_d + phi_rel_d,
        thetad + alpha_rel_d,
        thetad,
    ];
    let tol = [0.01, 0.01, 0.01, 0.02, 0.02, 0.02];
    for i in 0..6 {
        assert!(
            (out.x[i] - truth[i]).abs() < tol[i],
            "x[{i}] = {} vs {}",
            out.x[i],
            truth[i]
        );
    }
    assert!(out.is_valid(), "{:?}", out.faults);
}
