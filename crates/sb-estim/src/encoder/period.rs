//! Integer accumulators of period measurements within one control step, and the decay bound.

use super::{Direction, EncoderConfig};
use crate::Real;

/// Sums of the periods measured during one step, split by direction, plus the number of
/// measurements that straddled a direction change (which read zero, §IV-C-2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct PeriodSums {
    forward_ticks: u64,
    forward_n: u32,
    backward_ticks: u64,
    backward_n: u32,
    zeros: u32,
}

impl PeriodSums {
    /// Adds one period of `ticks` (> 0) travelled in `direction`.
    pub(crate) fn add(&mut self, direction: Direction, ticks: u64) {
        let (sum, n) = match direction {
            Direction::Forward => (&mut self.forward_ticks, &mut self.forward_n),
            Direction::Backward => (&mut self.backward_ticks, &mut self.backward_n),
        };
        *sum = sum.saturating_add(ticks);
        *n = n.saturating_add(1);
    }

    /// Adds one measurement of zero velocity (the interval straddles a direction change).
    pub(crate) fn add_zero(&mut self) {
        self.zeros = self.zeros.saturating_add(1);
    }

    /// The mean of this step's measurements [rad/s], each period spanning `period_rad` \[rad\];
    /// `None` when there was none. Periods of one direction are averaged as periods (the paper's
    /// "average the two (or more) time periods"), v = period_rad·n/Σticks; the directions and the
    /// zeros are then averaged weighted by their number of measurements. Clears the sums.
    pub(crate) fn take_mean<T: Real>(
        &mut self,
        period_rad: f64,
        config: &EncoderConfig,
    ) -> Option<T> {
        let sums = core::mem::take(self);
        let total = sums.forward_n as f64 + sums.backward_n as f64 + sums.zeros as f64;
        if total == 0.0 {
            return None;
        }
        let clock = config.clock_hz() as f64;
        // n·v_group = period_rad·n²·clock/Σticks; Σticks ≥ n ≥ 1 since ticks strictly increase.
        let group = |n: u32, ticks: u64| {
            if n == 0 {
                0.0
            } else {
                period_rad * (n as f64) * (n as f64) * clock / (ticks.max(1) as f64)
            }
        };
        let v = (group(sums.forward_n, sums.forward_ticks)
            - group(sums.backward_n, sums.backward_ticks))
            / total;
        Some(T::lit(v))
    }
}

/// `previous` limited in magnitude to the largest speed [rad/s] that would not yet have moved the
/// shaft by `distance_rad` \[rad\] in the `elapsed` ticks since the reference edge, sign kept
/// (§IV-C-2: "the maximum speed that would not have yet produced an encoder edge").
pub(crate) fn bounded<T: Real>(
    previous: T,
    distance_rad: f64,
    elapsed: u64,
    config: &EncoderConfig,
) -> T {
    if elapsed == 0 {
        return previous;
    }
    let bound = T::lit(distance_rad * config.clock_hz() as f64 / elapsed as f64);
    if previous.abs() > bound {
        bound.copysign(previous)
    } else {
        previous
    }
}
