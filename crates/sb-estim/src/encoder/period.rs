//! Integer accumulators of period measurements within one control step, and the decay bound.

use super::Direction;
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

    /// The mean of this step's measurements [rad/s], each period spanning `period_rad_hz` =
    /// (period angle [rad]) × (clock [Hz]); `None` when there was none. Periods of one direction
    /// are averaged as periods (the paper's "average the two (or more) time periods"),
    /// v = period_rad·n/Σticks; the directions and the zeros are then averaged weighted by their
    /// number of measurements. Clears the sums. Computed in `T` throughout (no f64 emulation on
    /// an FPU-less-for-f64 MCU).
    pub(crate) fn take_mean<T: Real>(&mut self, period_rad_hz: T) -> Option<T> {
        let sums = core::mem::take(self);
        let total = u64::from(sums.forward_n) + u64::from(sums.backward_n) + u64::from(sums.zeros);
        if total == 0 {
            return None;
        }
        // n·v_group = period_rad·clock·n²/Σticks; Σticks ≥ n ≥ 1 since ticks strictly increase.
        let group = |n: u32, ticks: u64| {
            if n == 0 {
                T::zero()
            } else {
                let n = T::from_ticks(u64::from(n));
                period_rad_hz * n * n / T::from_ticks(ticks.max(1))
            }
        };
        let v = (group(sums.forward_n, sums.forward_ticks) - group(sums.backward_n, sums.backward_ticks))
            / T::from_ticks(total);
        Some(v)
    }
}

/// `previous` limited in magnitude to the largest speed [rad/s] that would not yet have moved the
/// shaft by the distance in `distance_rad_hz` = (distance [rad]) × (clock [Hz]) in the `elapsed`
/// ticks since the reference edge, sign kept (§IV-C-2: "the maximum speed that would not have yet
/// produced an encoder edge").
pub(crate) fn bounded<T: Real>(previous: T, distance_rad_hz: T, elapsed: u64) -> T {
    if elapsed == 0 {
        return previous;
    }
    let bound = distance_rad_hz / T::from_ticks(elapsed);
    if previous.abs() > bound {
        bound.copysign(previous)
    } else {
        previous
    }
}
