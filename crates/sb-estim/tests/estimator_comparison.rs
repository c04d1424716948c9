//! The comparison claims of issue 4, on encoder edges generated from a continuous angle
//! ([`sb_estim::comparison`], the same code that prints the table in the crate docs):
//!
//! - with 10 % duty-cycle and 10° phase error, the like-edge RMS error is ≥ 10× smaller than the
//!   any-edge one (constant speed at all three speeds; with speed modulation at the "few" and
//!   "many" speeds — at under one edge per step the like-edge lag of half a period costs, see the
//!   table);
//! - at under one edge per step, like-edge beats counts-per-step by ≥ 20×;
//! - every estimator runs both scenarios without a fault flag.

use sb_estim::comparison::{Scenario, Stats, run};
use sb_estim::sensor_model::EncoderImperfections;
use sb_estim::{AnyVelocityEstimator, EncoderConfig, EstimatorKind};

const SPEEDS: [f64; 3] = [0.2, 2.0, 20.0]; // 0.46, 4.6, 46 edges per 10 ms step at 360 CPR

fn stats(scenario: &Scenario, kind: EstimatorKind) -> Stats {
    let s = run::<f64, _>(scenario, |levels| {
        AnyVelocityEstimator::new(kind, scenario.encoder, levels)
    })
    .unwrap();
    assert!(!s.faults, "{kind:?} flagged a fault");
    assert!(s.rms_error.is_finite());
    s
}

fn scenario(speed: f64, imperfections: EncoderImperfections) -> Scenario {
    Scenario {
        duration: 6.0,
        ..Scenario::new(EncoderConfig::motor_shaft(), imperfections, speed)
    }
}

#[test]
fn edges_per_step_span_the_three_regimes() {
    let e: Vec<f64> = SPEEDS
        .iter()
        .map(|&v| scenario(v, EncoderImperfections::IDEAL).edges_per_step())
        .collect();
    assert!(
        e[0] < 1.0 && (2.0..10.0).contains(&e[1]) && e[2] > 20.0,
        "{e:?}"
    );
}

#[test]
fn like_edge_is_ten_times_better_than_any_edge_with_imperfect_encoder() {
    for &speed in &SPEEDS {
        let constant =
            scenario(speed, EncoderImperfections::TEN_PERCENT_TEN_DEGREES).constant_speed();
        let like = stats(&constant, EstimatorKind::LikeEdge).rms_error;
        let any = stats(&constant, EstimatorKind::AnyEdge).rms_error;
        assert!(
            10.0 * like <= any,
            "constant v = {speed}: like-edge {like:e}, any-edge {any:e}"
        );
    }
    for &speed in &SPEEDS[1..] {
        let modulated = scenario(speed, EncoderImperfections::TEN_PERCENT_TEN_DEGREES);
        let like = stats(&modulated, EstimatorKind::LikeEdge).rms_error;
        let any = stats(&modulated, EstimatorKind::AnyEdge).rms_error;
        assert!(
            10.0 * like <= any,
            "modulated v = {speed}: like-edge {like:e}, any-edge {any:e}"
        );
    }
}

#[test]
fn like_edge_is_near_exact_at_constant_speed_from_generated_edges() {
    // Only the 25 ns capture-clock quantization remains (relative 1/period in ticks).
    for imperfections in [
        EncoderImperfections::IDEAL,
        EncoderImperfections::TEN_PERCENT_TEN_DEGREES,
    ] {
        for &speed in &SPEEDS {
            let s = stats(
                &scenario(speed, imperfections).constant_speed(),
                EstimatorKind::LikeEdge,
            );
            assert!(s.rms_relative < 1e-6, "v = {speed}: {}", s.rms_relative);
        }
    }
}

#[test]
fn like_edge_beats_counts_per_step_at_low_speed() {
    for imperfections in [
        EncoderImperfections::IDEAL,
        EncoderImperfections::TEN_PERCENT_TEN_DEGREES,
    ] {
        for s in [
            scenario(SPEEDS[0], imperfections),
            scenario(SPEEDS[0], imperfections).constant_speed(),
        ] {
            let like = stats(&s, EstimatorKind::LikeEdge).rms_error;
            let counts = stats(&s, EstimatorKind::CountsPerStep).rms_error;
            assert!(
                20.0 * like <= counts,
                "like-edge {like:e}, counts/step {counts:e}"
            );
        }
    }
}

#[test]
fn lag_of_like_edge_is_about_half_a_period_at_low_speed() {
    // §IV-C-2: "Measuring the period ... only yields the average speed over the interval of the
    // last encoder pulse cycle. As speed decreases, this measurement delay increases."
    let s = scenario(SPEEDS[0], EncoderImperfections::IDEAL);
    let period = s.encoder.cycle_rad() / s.mean_speed;
    let lag = stats(&s, EstimatorKind::LikeEdge).lag.unwrap();
    assert!(
        lag > 0.4 * period && lag < 0.4 * period + s.h + 0.25 * period,
        "lag {lag}, period {period}"
    );
}

#[test]
fn every_estimator_tracks_at_high_speed() {
    let s = scenario(SPEEDS[2], EncoderImperfections::IDEAL);
    for kind in EstimatorKind::ALL {
        let st = stats(&s, kind);
        assert!(st.rms_relative < 0.02, "{kind:?}: {}", st.rms_relative);
    }
}

#[test]
fn f32_like_edge_matches_f64() {
    let s = scenario(SPEEDS[1], EncoderImperfections::TEN_PERCENT_TEN_DEGREES);
    let make32 =
        |levels| AnyVelocityEstimator::<f32>::new(EstimatorKind::LikeEdge, s.encoder, levels);
    let s32 = run::<f32, _>(&s, make32).unwrap();
    let s64 = stats(&s, EstimatorKind::LikeEdge);
    assert!(
        (s32.rms_error - s64.rms_error).abs() < 1e-6 * s.mean_speed,
        "{} vs {}",
        s32.rms_error,
        s64.rms_error
    );
}
