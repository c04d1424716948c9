//! Velocity from the counts per control step, v = Δcounts·2π/(4·CPR)/Δt (§IV-C-2: "unacceptable
//! discretization noise when the speed is low"). Δt is the measured time between updates, not the
//! nominal h, so loop jitter does not enter.

use super::{
    Edge, EdgeError, EncoderConfig, EncoderReading, Levels, QuadratureDecoder, VelocityEstimator,
};
use crate::Real;

/// Counts-per-step velocity estimator, see the module doc.
#[derive(Clone, Debug)]
pub struct CountsPerStep<T> {
    config: EncoderConfig,
    decoder: QuadratureDecoder,
    count_at_update: i64,
    velocity: T,
}

impl<T: Real> CountsPerStep<T> {
    /// A fresh estimator (count 0, velocity 0) with the channels initially at `levels`.
    #[must_use]
    pub fn new(config: EncoderConfig, levels: Levels) -> Self {
        Self {
            config,
            decoder: QuadratureDecoder::new(levels),
            count_at_update: 0,
            velocity: T::zero(),
        }
    }
}

impl<T: Real> VelocityEstimator<T> for CountsPerStep<T> {
    fn push_edge(&mut self, edge: Edge) -> Result<(), EdgeError> {
        self.decoder.accept(edge).map(|_| ())
    }

    fn update(&mut self, now: u64) -> EncoderReading<T> {
        let step = self.decoder.begin_update(now);
        let count = self.decoder.count();
        // Without a valid interval (first update, time not advancing) the estimate holds and the
        // counts carry over to the next interval.
        if let Some(elapsed) = step.elapsed {
            let delta = count.wrapping_sub(self.count_at_update) as f64;
            self.velocity = T::lit(
                delta * self.config.count_rad() * self.config.clock_hz() as f64 / elapsed as f64,
            );
            self.count_at_update = count;
        } else if step.faults.is_empty() {
            self.count_at_update = count;
        }
        self.decoder.reading(&self.config, self.velocity, &step)
    }

    fn config(&self) -> &EncoderConfig {
        &self.config
    }
}
