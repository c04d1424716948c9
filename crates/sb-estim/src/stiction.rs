//! Stiction detection from encoder timing (issue 12; the paper's conclusion asks for "an
//! estimator that can detect when the treads are in stiction").
//!
//! Pulse timing cannot measure a speed of zero (§IV-C-2), but its silence can: an encoder whose
//! quantum is Δ \[rad\] that produces no edge for a window of n control periods is turning slower
//! than Δ / (n h), the slowest speed the window can tell from rest. [`StictionDetector`] declares
//! the relative motion stopped after `quiet_steps` periods without an edge, and moving again at
//! the first edge. With the defaults (n = 2, h = 10 ms) the tread-shaft encoder
//! (Δ = 2π/20000 rad) calls anything below 0.016 rad/s of φ̇ − α̇ stopped (1 mm/s of tread), and
//! the tread-assembly motor encoder (Δ = 2π/(1440 γ_T) rad of α − θ with γ_T = 30) anything below
//! 0.007 rad/s of α̇ − θ̇.
//!
//! [`EncoderWatchdog`] is the other side of the same silence: an encoder that stays silent for
//! `silent_steps` periods while its motor is driven beyond what stiction can hold is taken as
//! broken (cable, supply), and latched, so that the loop sends its safe command.

use crate::error::{ConfigError, positive};

/// Steps of silence after which the relative motion counts as stopped. Default 2.
pub const DEFAULT_QUIET_STEPS: u32 = 2;

/// Declares stiction after `quiet_steps` control periods without an encoder edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StictionDetector {
    quiet_steps: u32,
    quiet: u32,
}

impl Default for StictionDetector {
    fn default() -> Self {
        Self { quiet_steps: DEFAULT_QUIET_STEPS, quiet: 0 }
    }
}

impl StictionDetector {
    /// A detector with a window of `quiet_steps` periods.
    ///
    /// # Errors
    /// [`ConfigError::NotPositive`] for a window of 0.
    pub fn new(quiet_steps: u32) -> Result<Self, ConfigError> {
        if quiet_steps == 0 {
            return Err(ConfigError::NotPositive { name: "quiet_steps" });
        }
        Ok(Self { quiet_steps, quiet: 0 })
    }

    /// Once per control step with the number of edges the encoder gave since the previous step
    /// ([`crate::EncoderReading::edges`]); returns whether the motion counts as stopped.
    pub fn update(&mut self, edges: u32) -> bool {
        self.quiet = if edges > 0 { 0 } else { self.quiet.saturating_add(1) };
        self.stuck()
    }

    /// Whether the motion counts as stopped (at the last update).
    #[must_use]
    pub fn stuck(&self) -> bool {
        self.quiet >= self.quiet_steps
    }

    /// Consecutive control periods without an edge.
    #[must_use]
    pub fn quiet_steps(&self) -> u32 {
        self.quiet
    }
}

/// Latches a fault when an encoder gives no edge for `silent_steps` consecutive periods while
/// its motor is driven (the caller says when: e.g. |u − u*| above a threshold).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EncoderWatchdog {
    silent_steps: u32,
    count: u32,
    tripped: bool,
}

/// Default watchdog window: 20 periods (0.2 s at 100 Hz). A balancing robot whose tread encoder
/// dies tips ~0.65 s later (`crates/sb-sim/tests/estimator.rs`: the watchdog trips at 0.43 s and
/// the motors are off before the fall). Whether a silent encoder is a fault depends on what
/// "driven" means: sb-sim's loop and the firmware take a command beyond twice the stiction the
/// contact can hold, and with that no completed run of the estimator table (680 runs) trips it.
/// (With a fixed |u − u*| ≥ 0.3 instead, the treads held by stiction at the end of the descent
/// tripped it in 3 to 4 of 40 descents at 0.5 s, and in all 40 at 0.2 s.)
pub const DEFAULT_SILENT_STEPS: u32 = 20;

impl Default for EncoderWatchdog {
    fn default() -> Self {
        Self { silent_steps: DEFAULT_SILENT_STEPS, count: 0, tripped: false }
    }
}

impl EncoderWatchdog {
    /// A watchdog with a window of `silent_steps` periods.
    ///
    /// # Errors
    /// [`ConfigError::NotPositive`] for a window of 0.
    pub fn new(silent_steps: u32) -> Result<Self, ConfigError> {
        positive(silent_steps as f32, "silent_steps")?;
        Ok(Self { silent_steps, count: 0, tripped: false })
    }

    /// Once per control step: the encoder's edges this step and whether its motor was driven
    /// over the step. Returns whether the watchdog has tripped (latched until [`Self::reset`]).
    pub fn update(&mut self, edges: u32, driven: bool) -> bool {
        self.count = if edges == 0 && driven { self.count.saturating_add(1) } else { 0 };
        if self.count >= self.silent_steps {
            self.tripped = true;
        }
        self.tripped
    }

    /// Whether it has tripped.
    #[must_use]
    pub fn tripped(&self) -> bool {
        self.tripped
    }

    /// Clears the latch (after the cause is fixed).
    pub fn reset(&mut self) {
        self.count = 0;
        self.tripped = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stuck_after_the_window_and_free_at_the_first_edge() {
        let mut d = StictionDetector::new(2).unwrap();
        assert!(!d.update(3));
        assert!(!d.update(0), "one quiet period is within the window");
        assert!(d.update(0));
        assert!(d.update(0));
        assert!(!d.update(1), "an edge ends it at once");
        assert!(StictionDetector::new(0).is_err());
    }

    #[test]
    fn watchdog_latches_only_on_silence_while_driven() {
        let mut w = EncoderWatchdog::new(3).unwrap();
        // Silent but not driven (genuine stiction at rest), or driven with edges: never.
        for _ in 0..10 {
            assert!(!w.update(0, false));
            assert!(!w.update(5, true));
        }
        assert!(!w.update(0, true));
        assert!(!w.update(0, true));
        assert!(w.update(0, true), "third driven silent period");
        assert!(w.update(7, false), "latched");
        w.reset();
        assert!(!w.tripped());
        assert!(EncoderWatchdog::new(0).is_err());
    }
}
