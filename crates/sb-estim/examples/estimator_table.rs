//! Prints the encoder-velocity comparison table of issue 4 (pasted into `src/lib.rs` and
//! `README.md`): RMS error at constant speed, RMS error and lag with a 20 %, 0.5 Hz speed
//! modulation, for every estimator, three speeds and encoder imperfections on/off.
//!
//! Run: `cargo run -p sb-estim --example estimator_table` (motor shaft, 360 CPR), or with the
//! argument `tread` for the 5000-CPR tread-shaft encoder at speeds giving the same edges per step.

use sb_estim::comparison::{Scenario, Stats, run};
use sb_estim::sensor_model::EncoderImperfections;
use sb_estim::{AnyVelocityEstimator, EncoderConfig, EstimatorKind};

fn stats(scenario: &Scenario, kind: EstimatorKind) -> Stats {
    run::<f64, _>(scenario, |levels| {
        AnyVelocityEstimator::new(kind, scenario.encoder, levels)
    })
    .expect("valid scenario")
}

fn main() {
    let tread = std::env::args().nth(1).as_deref() == Some("tread");
    let (encoder, speeds) = if tread {
        (
            EncoderConfig::tread_shaft(),
            [0.2 * 0.072, 2.0 * 0.072, 20.0 * 0.072],
        )
    } else {
        (EncoderConfig::motor_shaft(), [0.2, 2.0, 20.0])
    };
    let cases = [
        ("ideal", EncoderImperfections::IDEAL),
        ("10 %/10°", EncoderImperfections::TEN_PERCENT_TEN_DEGREES),
    ];
    println!(
        "Encoder {} CPR, {} MHz clock, h = 10 ms, 10 s runs (first 1 s excluded), f64.",
        encoder.cpr(),
        encoder.clock_hz() / 1_000_000
    );
    println!();
    println!(
        "| v₀ [rad/s] | edges/step | encoder | estimator | RMS err, constant v [% of v₀] | RMS err, modulated [% of v₀] | lag [ms] |"
    );
    println!("|---:|---:|---|---|---:|---:|---:|");
    for &speed in &speeds {
        for (label, imperfections) in cases {
            let modulated = Scenario::new(encoder, imperfections, speed);
            let constant = modulated.constant_speed();
            for kind in EstimatorKind::ALL {
                let c = stats(&constant, kind);
                let m = stats(&modulated, kind);
                println!(
                    "| {speed} | {:.2} | {label} | {} | {} | {:.3} | {:.1} |",
                    modulated.edges_per_step(),
                    kind.name(),
                    fmt_pct(c.rms_relative),
                    100.0 * m.rms_relative,
                    1e3 * m.lag.unwrap_or(f64::NAN),
                );
            }
        }
    }
}

/// Percent with enough digits to show the like-edge estimator's near-exact values.
fn fmt_pct(x: f64) -> String {
    let p = 100.0 * x;
    if p != 0.0 && p.abs() < 0.01 {
        format!("{p:.1e}")
    } else {
        format!("{p:.3}")
    }
}
