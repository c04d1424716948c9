//! The estimator comparison of issue 4: one encoder driven along a known speed profile through
//! [`EdgeGenerator`], one estimator updated every control step, error statistics against the true
//! speed. Streaming, allocation-free; used by `examples/estimator_table.rs` and the tests.
//!
//! Profile: v(t) = v₀·(1 + m·sin 2πf t), angle θ(t) = θ₀ + v₀t + v₀m(1 − cos 2πf t)/(2πf), with
//! θ₀ = 0.123 cycle so that no edge sits at t = 0. With m = 0 the speed is constant.
//!
//! - **RMS error**: √mean (v̂_k − v(t_k))² over the steps after the warm-up [rad/s].
//! - **Lag**: the delay τ that best explains the error as v̂(t) ≈ v(t − τ), fitted by least
//!   squares on the first-order model v̂ − v ≈ −τ·v̇: τ = −Σ(v̂−v)·v̇ / Σv̇² \[s\]. Only defined with
//!   modulation (m > 0). Zero-mean noise does not bias it.

// core has no inherent f64 math; with std linked (unit tests) the import is unused.
#[allow(unused_imports)]
use nalgebra::ComplexField;

use crate::encoder::{EncoderConfig, Levels, VelocityEstimator};
use crate::sensor_model::{EdgeGenerator, EncoderImperfections};
use crate::{ConfigError, Real};

/// One comparison run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// Encoder resolution and capture clock.
    pub encoder: EncoderConfig,
    /// Duty cycles and phase of the simulated encoder.
    pub imperfections: EncoderImperfections,
    /// Control step h \[s\]. Default 0.01.
    pub h: f64,
    /// Mean shaft speed v₀ [rad/s].
    pub mean_speed: f64,
    /// Relative speed modulation m [-]. Default 0.2.
    pub modulation: f64,
    /// Modulation frequency f \[Hz\]. Default 0.5.
    pub modulation_hz: f64,
    /// Simulated time \[s\]. Default 10.
    pub duration: f64,
    /// Initial time excluded from the statistics \[s\]. Default 1.
    pub warmup: f64,
    /// Angle samples per control step fed to the edge generator. Default 100.
    pub samples_per_step: u32,
}

impl Scenario {
    /// Defaults above at mean speed `mean_speed` [rad/s].
    #[must_use]
    pub fn new(
        encoder: EncoderConfig,
        imperfections: EncoderImperfections,
        mean_speed: f64,
    ) -> Self {
        Self {
            encoder,
            imperfections,
            h: 0.01,
            mean_speed,
            modulation: 0.2,
            modulation_hz: 0.5,
            duration: 10.0,
            warmup: 1.0,
            samples_per_step: 100,
        }
    }

    /// The same scenario at constant speed (m = 0).
    #[must_use]
    pub fn constant_speed(self) -> Self {
        Self {
            modulation: 0.0,
            ..self
        }
    }

    fn omega(&self) -> f64 {
        core::f64::consts::TAU * self.modulation_hz
    }

    /// True shaft angle θ(t) \[rad\].
    #[must_use]
    pub fn angle(&self, t: f64) -> f64 {
        let theta0 = 0.123 * self.encoder.cycle_rad();
        let w = self.omega();
        let modulated = if w > 0.0 {
            self.modulation * (1.0 - (w * t).cos()) / w
        } else {
            0.0
        };
        theta0 + self.mean_speed * (t + modulated)
    }

    /// True shaft speed v(t) [rad/s].
    #[must_use]
    pub fn speed(&self, t: f64) -> f64 {
        self.mean_speed * (1.0 + self.modulation * (self.omega() * t).sin())
    }

    /// True shaft acceleration v̇(t) [rad/s²].
    #[must_use]
    pub fn acceleration(&self, t: f64) -> f64 {
        self.mean_speed * self.modulation * self.omega() * (self.omega() * t).cos()
    }

    /// Mean edges per control step at v₀ [-].
    #[must_use]
    pub fn edges_per_step(&self) -> f64 {
        self.mean_speed.abs() * self.h * 4.0 / self.encoder.cycle_rad()
    }
}

/// Error statistics of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// RMS of v̂ − v [rad/s].
    pub rms_error: f64,
    /// RMS error relative to |v₀| [-].
    pub rms_relative: f64,
    /// Largest |v̂ − v| [rad/s].
    pub max_error: f64,
    /// Fitted lag τ \[s\]; `None` without modulation.
    pub lag: Option<f64>,
    /// Steps in the statistics.
    pub steps: u32,
    /// `true` if any reading carried a fault flag or any edge was rejected.
    pub faults: bool,
}

/// Runs `scenario` with the estimator built by `make` from the encoder's initial levels.
///
/// # Errors
/// [`ConfigError`] when the scenario's encoder imperfections are invalid.
pub fn run<T: Real, V: VelocityEstimator<T>>(
    scenario: &Scenario,
    make: impl FnOnce(Levels) -> V,
) -> Result<Stats, ConfigError> {
    let s = scenario;
    let clock = s.encoder.clock_hz();
    let mut generator = EdgeGenerator::new(s.encoder.cpr(), clock, s.imperfections)?;
    let mut estimator = make(generator.start(0.0, s.angle(0.0)));
    let step_ticks = (s.h * clock as f64).round() as u64;
    let steps = (s.duration / s.h).round() as u64;
    let samples = u64::from(s.samples_per_step.max(1));
    let (mut sum_e2, mut sum_ea, mut sum_a2, mut max_error, mut n, mut faults) =
        (0.0, 0.0, 0.0, 0.0_f64, 0_u32, false);
    for k in 1..=steps {
        for j in 1..=samples {
            let t = ((k - 1) * step_ticks) as f64 / clock as f64 + s.h * j as f64 / samples as f64;
            generator.advance(t, s.angle(t), |edge| {
                faults |= estimator.push_edge(edge).is_err()
            });
        }
        let now = k * step_ticks;
        let reading = estimator.update(now);
        faults |= !reading.faults.is_empty();
        let t = now as f64 / clock as f64;
        if t > s.warmup {
            let e = reading.velocity.to_f64() - s.speed(t);
            let a = s.acceleration(t);
            sum_e2 += e * e;
            sum_ea += e * a;
            sum_a2 += a * a;
            max_error = max_error.max(e.abs());
            n += 1;
        }
    }
    let rms_error = (sum_e2 / f64::from(n.max(1))).sqrt();
    Ok(Stats {
        rms_error,
        rms_relative: rms_error / s.mean_speed.abs(),
        max_error,
        lag: (sum_a2 > 0.0).then(|| -sum_ea / sum_a2),
        steps: n,
        faults,
    })
}
