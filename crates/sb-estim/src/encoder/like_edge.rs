//! The paper's encoder velocity: full periods between like edges (§IV-C-2).
//!
//! Real encoders have unequal high and low times and an A–B phase that is not 90° (and differs
//! between rising and falling edges), so the time between consecutive edges of *different* kinds
//! varies at constant speed. The 360° period from an edge to the next edge of the *same* kind
//! (A↑→A↑, B↑→B↑, A↓→A↓, B↓→B↓) does not: it is one cycle of the disc, 2π/CPR, whatever the
//! asymmetry. Keeping the four kinds apart keeps the 4× update rate without the asymmetry.
//!
//! Per edge e of kind k, with m the previous edge of kind k (tick t_m):
//! - a direction change between m and e: the measurement is **zero** (the net displacement over
//!   the interval is zero; the speed in between cannot be known);
//! - otherwise a period t_e − t_m of exactly one cycle in that direction. (Within one direction
//!   the decoded edges follow the Gray cycle A↑ B↑ A↓ B↓, so consecutive like edges are always
//!   4 counts apart; a lost edge shows up to the decoder as a direction change or an impossible
//!   transition, never as a longer period, so a lost edge cannot halve the estimate.)
//!
//! Per control step:
//! - with measurements: their mean (periods of one direction averaged as periods, see
//!   `PeriodSums`), v = dir·(2π/CPR)·n/Σ period;
//! - without: the previous estimate;
//! - in both cases the magnitude is then limited to the **decay bound**
//!   `|v| ≤ (2π/CPR) / (now − t_oldest)`, t_oldest the oldest of the four most recent like-edge
//!   ticks. Reason: a shaft turning at a constant |v| ≥ that bound since t_oldest would by now have
//!   completed a full cycle and produced the next edge of that kind. It uses full cycles, not the
//!   quarter cycle to the next edge of any kind, because a quarter cycle is exactly what the
//!   encoder's asymmetry makes uncertain (a 55 % duty cycle gives sub-periods of 0.18–0.28 cycle):
//!   a quarter-cycle bound would clip a correct estimate between edges. At constant speed the
//!   bound is never below the true speed, so it does not disturb an exact estimate; once the shaft
//!   stops it decays like 1/t.

use super::period::{PeriodSums, bounded};
use super::{
    Edge, EdgeError, EncoderConfig, EncoderReading, Levels, QuadratureDecoder, VelocityEstimator,
};
use crate::Real;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct LikeMark {
    tick: u64,
    reversals: u32,
}

/// Like-edge period velocity estimator (§IV-C-2), see the module doc.
#[derive(Clone, Debug)]
pub struct LikeEdge<T> {
    config: EncoderConfig,
    decoder: QuadratureDecoder,
    marks: [Option<LikeMark>; 4],
    sums: PeriodSums,
    velocity: T,
}

impl<T: Real> LikeEdge<T> {
    /// A fresh estimator (count 0, velocity 0) with the channels initially at `levels`.
    #[must_use]
    pub fn new(config: EncoderConfig, levels: Levels) -> Self {
        Self {
            config,
            decoder: QuadratureDecoder::new(levels),
            marks: [None; 4],
            sums: PeriodSums::default(),
            velocity: T::zero(),
        }
    }
}

impl<T: Real> VelocityEstimator<T> for LikeEdge<T> {
    fn push_edge(&mut self, edge: Edge) -> Result<(), EdgeError> {
        let e = self.decoder.accept(edge)?;
        let mark = LikeMark {
            tick: e.tick,
            reversals: e.reversals,
        };
        if let Some(slot) = self.marks.get_mut(e.kind) {
            if let Some(m) = *slot {
                if m.reversals == e.reversals {
                    self.sums.add(e.direction, e.tick - m.tick);
                } else {
                    self.sums.add_zero();
                }
            }
            *slot = Some(mark);
        }
        Ok(())
    }

    fn update(&mut self, now: u64) -> EncoderReading<T> {
        let step = self.decoder.begin_update(now);
        // One full cycle (4 counts) times the clock, in T.
        let cycle_hz: T = self.config.rad_hz(4);
        let mut v = self.sums.take_mean(cycle_hz).unwrap_or(self.velocity);
        if let Some(oldest) = self.marks.iter().flatten().map(|m| m.tick).min() {
            v = bounded(v, cycle_hz, step.now.saturating_sub(oldest));
        }
        self.velocity = v;
        self.decoder.reading(&self.config, v, &step)
    }

    fn config(&self) -> &EncoderConfig {
        &self.config
    }
}
