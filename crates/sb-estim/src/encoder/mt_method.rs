//! The M/T method: the net displacement between the last edges of two control steps over the
//! time between those edges (Ohmae et al.'s combined frequency/period method).
//!
//! Displacement is measured between the edges' physical boundaries (in half counts, see
//! [`DecodedEdge::boundary_half_counts`](super::DecodedEdge::boundary_half_counts)), so a window
//! containing a reversal reads its true net displacement. A step without edges keeps the window
//! open and limits the previous estimate to the quarter-cycle bound (2π/(4·CPR))/(now − t_last).

use super::period::bounded;
use super::{
    Edge, EdgeError, EncoderConfig, EncoderReading, Levels, QuadratureDecoder, VelocityEstimator,
};
use crate::Real;

/// M/T velocity estimator, see the module doc.
#[derive(Clone, Debug)]
pub struct MtMethod<T> {
    config: EncoderConfig,
    decoder: QuadratureDecoder,
    /// (tick, boundary in half counts) of the last edge at the previous window end.
    window_start: Option<(u64, i64)>,
    velocity: T,
}

impl<T: Real> MtMethod<T> {
    /// A fresh estimator (count 0, velocity 0) with the channels initially at `levels`.
    #[must_use]
    pub fn new(config: EncoderConfig, levels: Levels) -> Self {
        Self {
            config,
            decoder: QuadratureDecoder::new(levels),
            window_start: None,
            velocity: T::zero(),
        }
    }
}

impl<T: Real> VelocityEstimator<T> for MtMethod<T> {
    fn push_edge(&mut self, edge: Edge) -> Result<(), EdgeError> {
        self.decoder.accept(edge).map(|_| ())
    }

    fn update(&mut self, now: u64) -> EncoderReading<T> {
        let step = self.decoder.begin_update(now);
        if let Some(last) = self.decoder.last() {
            let end = (last.tick, last.boundary_half_counts());
            match self.window_start {
                Some((tick, half)) if last.tick > tick => {
                    let half_counts = end.1.wrapping_sub(half) as f64;
                    let seconds = (last.tick - tick) as f64 / self.config.clock_hz() as f64;
                    self.velocity = T::lit(half_counts * 0.5 * self.config.count_rad() / seconds);
                    self.window_start = Some(end);
                }
                Some(_) => {}
                None => self.window_start = Some(end),
            }
            self.velocity = bounded(self.velocity, self.config.rad_hz(1), step.now.saturating_sub(last.tick));
        }
        self.decoder.reading(&self.config, self.velocity, &step)
    }

    fn config(&self) -> &EncoderConfig {
        &self.config
    }
}
