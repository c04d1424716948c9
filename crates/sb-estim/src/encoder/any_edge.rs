//! Velocity from the sub-period between consecutive edges of any type: the common "1/T" method
//! with 4× decoding, which the paper warns against (§IV-C-2).
//!
//! Each edge after an edge in the same direction gives one sub-period, assumed to be a quarter
//! cycle 2π/(4·CPR); an edge after a direction change gives zero. The estimate is the most
//! recent sub-period of the step: averaging every sub-period of a step would telescope into
//! (Δcounts)/(t_last − t_last of the previous step), which is exactly [`MtMethod`](super::MtMethod).
//! Without new edges the previous estimate is limited to the quarter-cycle bound
//! (2π/(4·CPR))/(now − t_last).

use super::period::bounded;
use super::{
    Direction, Edge, EdgeError, EncoderConfig, EncoderReading, Levels, QuadratureDecoder,
    VelocityEstimator,
};
use crate::Real;

/// Any-edge (sub-period) velocity estimator, see the module doc.
#[derive(Clone, Debug)]
pub struct AnyEdge<T> {
    config: EncoderConfig,
    decoder: QuadratureDecoder,
    /// The latest sub-period of this step: `Some(None)` for a direction change (zero).
    latest: Option<Option<(Direction, u64)>>,
    velocity: T,
}

impl<T: Real> AnyEdge<T> {
    /// A fresh estimator (count 0, velocity 0) with the channels initially at `levels`.
    #[must_use]
    pub fn new(config: EncoderConfig, levels: Levels) -> Self {
        Self {
            config,
            decoder: QuadratureDecoder::new(levels),
            latest: None,
            velocity: T::zero(),
        }
    }
}

impl<T: Real> VelocityEstimator<T> for AnyEdge<T> {
    fn push_edge(&mut self, edge: Edge) -> Result<(), EdgeError> {
        let e = self.decoder.accept(edge)?;
        if let Some(ticks) = e.since_previous {
            self.latest = Some((!e.reversed).then_some((e.direction, ticks)));
        }
        Ok(())
    }

    fn update(&mut self, now: u64) -> EncoderReading<T> {
        let step = self.decoder.begin_update(now);
        let quarter: T = self.config.rad_hz(1);
        let mut v = match self.latest.take() {
            Some(Some((direction, ticks))) => T::from_counts(direction.sign()) * quarter / T::from_ticks(ticks.max(1)),
            Some(None) => T::zero(),
            None => self.velocity,
        };
        if let Some(last) = self.decoder.last() {
            v = bounded(v, quarter, step.now.saturating_sub(last.tick));
        }
        self.velocity = v;
        self.decoder.reading(&self.config, v, &step)
    }

    fn config(&self) -> &EncoderConfig {
        &self.config
    }
}
