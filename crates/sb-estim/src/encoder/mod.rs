//! Quadrature-encoder position and velocity (§IV-C-2).
//!
//! Every estimator takes the same input — [`Edge`]s (channel A/B, rising/falling, a tick of a
//! fast clock) pushed one by one, e.g. from an edge-capture interrupt — and gives the same output
//! once per control step, an [`EncoderReading`]: counts (4× resolution), radians, rad/s and fault
//! flags. So the simulator can swap them behind [`VelocityEstimator`] or [`AnyVelocityEstimator`].
//!
//! | estimator | velocity from | file |
//! |---|---|---|
//! | [`LikeEdge`] | full periods between like edges (A↑→A↑, B↓→B↓, ...), the paper's method | `like_edge.rs` |
//! | [`AnyEdge`] | sub-periods between consecutive edges of any type | `any_edge.rs` |
//! | [`CountsPerStep`] | Δcounts / step | `counts_per_step.rs` |
//! | [`MtMethod`] | Δcounts / time between the last edges of two steps (M/T) | `mt_method.rs` |
//! | [`Pll`] | a type-2 tracking loop on the count angle (k_p = 2·bw, k_i = bw²) | `pll.rs` |
//!
//! **No edge buffer.** Each estimator folds an edge into O(1) integer accumulators inside
//! [`VelocityEstimator::push_edge`] (no floating point, no loops), so there is no queue between
//! the interrupt and the control step that could overflow: a 5000-CPR encoder at 4× gives 200
//! edges per 10 ms step at one revolution per second. Position is decoded at push time, so it is
//! exact whatever the step does.
//!
//! **Sharing with an interrupt.** `push_edge` and `update` both take `&mut self`; put the
//! estimator in a critical-section mutex (e.g. `critical_section::Mutex<RefCell<_>>`); both
//! calls are short and allocation-free.
//!
//! **Faults.** A timestamp going backwards, a repeated timestamp, or an edge the quadrature state
//! does not allow (a skipped state) is rejected by `push_edge` with an [`EdgeError`], dropped
//! without touching the state, and flagged in the next reading's [`EncoderFaults`].

mod any_edge;
mod counts_per_step;
mod like_edge;
mod mt_method;
mod period;
mod pll;
mod quadrature;

pub use any_edge::AnyEdge;
pub use counts_per_step::CountsPerStep;
pub use like_edge::LikeEdge;
pub use mt_method::MtMethod;
pub use pll::Pll;
pub use quadrature::{DecodedEdge, QuadratureDecoder};

use core::fmt;

use crate::Real;
use crate::error::ConfigError;
use crate::flags::flag_set;

/// Encoder channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Channel A (leads B by 90° electrical in the forward direction).
    A,
    /// Channel B.
    B,
}

/// Edge polarity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Polarity {
    /// Low → high.
    Rising,
    /// High → low.
    Falling,
}

/// One encoder edge as captured by the fast clock.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Edge {
    /// Which channel changed.
    pub channel: Channel,
    /// Which way it changed.
    pub polarity: Polarity,
    /// Capture time [ticks of the clock of [`EncoderConfig::clock_hz`]].
    pub tick: u64,
}

impl Edge {
    /// An edge.
    #[must_use]
    pub const fn new(channel: Channel, polarity: Polarity, tick: u64) -> Self {
        Self {
            channel,
            polarity,
            tick,
        }
    }

    /// Index of the edge kind in 0..4: A↑ = 0, B↑ = 1, A↓ = 2, B↓ = 3 (the forward order).
    #[must_use]
    pub const fn kind_index(&self) -> usize {
        match (self.channel, self.polarity) {
            (Channel::A, Polarity::Rising) => 0,
            (Channel::B, Polarity::Rising) => 1,
            (Channel::A, Polarity::Falling) => 2,
            (Channel::B, Polarity::Falling) => 3,
        }
    }
}

/// The levels of the two channels (the quadrature state).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Levels {
    /// Channel A is high.
    pub a: bool,
    /// Channel B is high.
    pub b: bool,
}

/// Direction of rotation decoded from the quadrature (Gray-code) transition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// A leads B: states 00 → 10 → 11 → 01 → 00 (A, B); counts increase.
    Forward,
    /// B leads A; counts decrease.
    Backward,
}

impl Direction {
    /// +1 or −1.
    #[must_use]
    pub const fn sign(self) -> i64 {
        match self {
            Self::Forward => 1,
            Self::Backward => -1,
        }
    }
}

/// Why [`VelocityEstimator::push_edge`] rejected an edge. The edge is dropped and the state is
/// untouched; the matching [`EncoderFaults`] flag is set in the next reading.
///
/// **Handling:** occasional rejections are harmless for velocity; an [`Self::InvalidTransition`]
/// means an edge was missed, so the position is off by a count or more — re-home if it repeats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeError {
    /// The tick is before the previous accepted edge's tick (clock wrap, reordering).
    TimestampBackwards {
        /// The rejected edge's tick.
        tick: u64,
        /// The previous accepted edge's tick.
        last: u64,
    },
    /// The tick equals the previous accepted edge's tick (two edges in one clock period cannot
    /// be ordered, so the second is dropped).
    RepeatedTimestamp {
        /// The rejected edge's tick.
        tick: u64,
    },
    /// The edge is impossible from the current state (e.g. A rising while A is high): an edge
    /// was missed, or the input is noise.
    InvalidTransition {
        /// The rejected edge.
        edge: Edge,
        /// The quadrature state it was rejected in.
        levels: Levels,
    },
}

impl fmt::Display for EdgeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TimestampBackwards { tick, last } => {
                write!(f, "edge tick {tick} is before the previous edge at {last}")
            }
            Self::RepeatedTimestamp { tick } => write!(f, "two edges at tick {tick}"),
            Self::InvalidTransition { edge, levels } => write!(
                f,
                "{:?} {:?} edge impossible in state A={} B={} (skipped state)",
                edge.channel, edge.polarity, levels.a as u8, levels.b as u8
            ),
        }
    }
}

impl core::error::Error for EdgeError {}

flag_set! {
    /// Faults seen since the previous reading (empty when all is well).
    EncoderFaults {
        /// An edge with a tick before the previous edge was dropped.
        TIMESTAMP_BACKWARDS = 0;
        /// An edge with the same tick as the previous edge was dropped.
        REPEATED_TIMESTAMP = 1;
        /// An edge impossible from the quadrature state was dropped (counts may be off).
        INVALID_TRANSITION = 2;
        /// `update(now)` was called with `now` before the last accepted edge; `now` was taken as
        /// that edge's tick.
        UPDATE_BEFORE_EDGE = 3;
        /// `update(now)` was called with `now` not after the previous update; time-based
        /// quantities held their previous values.
        UPDATE_TIME_BACKWARDS = 4;
    }
}

/// Encoder resolution and capture clock.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EncoderConfig {
    cpr: u32,
    clock_hz: u64,
}

impl EncoderConfig {
    /// Default capture clock \[Hz\]: the sbRIO-9602 FPGA's 40 MHz (§IV-B).
    pub const FPGA_CLOCK_HZ: u64 = 40_000_000;

    /// `cpr` cycles (lines) per revolution, `clock_hz` capture-clock frequency \[Hz\].
    ///
    /// # Errors
    /// [`ConfigError::NotPositive`] when either is 0.
    pub const fn new(cpr: u32, clock_hz: u64) -> Result<Self, ConfigError> {
        if cpr == 0 {
            return Err(ConfigError::NotPositive { name: "cpr" });
        }
        if clock_hz == 0 {
            return Err(ConfigError::NotPositive { name: "clock_hz" });
        }
        Ok(Self { cpr, clock_hz })
    }

    /// The motor-shaft encoders: 360 CPR (§IV-A), 40 MHz clock.
    #[must_use]
    pub const fn motor_shaft() -> Self {
        Self {
            cpr: 360,
            clock_hz: Self::FPGA_CLOCK_HZ,
        }
    }

    /// The tread-shaft encoder: 5000 CPR (§IV-A), 40 MHz clock.
    #[must_use]
    pub const fn tread_shaft() -> Self {
        Self {
            cpr: 5000,
            clock_hz: Self::FPGA_CLOCK_HZ,
        }
    }

    /// Cycles per revolution (4× this many counts per revolution).
    #[must_use]
    pub const fn cpr(&self) -> u32 {
        self.cpr
    }

    /// Capture-clock frequency \[Hz\].
    #[must_use]
    pub const fn clock_hz(&self) -> u64 {
        self.clock_hz
    }

    /// One cycle, 2π/CPR \[rad\].
    #[must_use]
    pub fn cycle_rad(&self) -> f64 {
        core::f64::consts::TAU / self.cpr as f64
    }

    /// One count (4× decoding), 2π/(4·CPR) \[rad\].
    #[must_use]
    pub fn count_rad(&self) -> f64 {
        self.cycle_rad() / 4.0
    }

    /// `counts` counts in radians times the clock frequency [rad·Hz], as `T`: a distance over a
    /// tick count gives a speed.
    #[must_use]
    pub fn rad_hz<T: Real>(&self, counts: u64) -> T {
        T::lit(core::f64::consts::TAU) * T::from_ticks(counts) * T::from_ticks(self.clock_hz) / T::from_ticks(4 * u64::from(self.cpr))
    }

    /// Shaft angle of `counts` \[rad\] = counts·2π/(4·CPR), computed in `T`.
    #[must_use]
    pub fn counts_to_rad<T: Real>(&self, counts: i64) -> T {
        // In T: 2π/(4·CPR) per count, with no f64 arithmetic for f32 (the MCU emulates f64).
        T::from_counts(counts) * T::lit(core::f64::consts::TAU) / T::from_ticks(4 * u64::from(self.cpr))
    }

    /// `ticks` of the capture clock in seconds (computed in f64, then rounded to `T`).
    #[must_use]
    pub fn ticks_to_seconds<T: Real>(&self, ticks: u64) -> T {
        T::from_ticks(ticks) / T::from_ticks(self.clock_hz)
    }
}

impl Default for EncoderConfig {
    fn default() -> Self {
        Self::motor_shaft()
    }
}

/// One control step's output of a [`VelocityEstimator`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderReading<T> {
    /// Position \[counts\], 4× resolution, since construction.
    pub counts: i64,
    /// Position \[rad\] = counts·2π/(4·CPR). In `f32` the resolution degrades beyond ~10⁴ rad.
    pub angle: T,
    /// Velocity estimate [rad/s]; never NaN.
    pub velocity: T,
    /// Edges accepted since the previous reading.
    pub edges: u32,
    /// Faults since the previous reading.
    pub faults: EncoderFaults,
}

/// The common interface of the encoder estimators (§IV-C-2).
pub trait VelocityEstimator<T: Real> {
    /// Feeds one edge (from the capture interrupt). O(1), no floating point.
    ///
    /// # Errors
    /// [`EdgeError`] when the edge is dropped; see its variants.
    fn push_edge(&mut self, edge: Edge) -> Result<(), EdgeError>;

    /// Once per control step: the reading at capture-clock time `now` \[ticks\].
    fn update(&mut self, now: u64) -> EncoderReading<T>;

    /// The encoder configuration.
    fn config(&self) -> &EncoderConfig;
}

/// Which estimator [`AnyVelocityEstimator::new`] builds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EstimatorKind {
    /// [`LikeEdge`], the paper's method.
    LikeEdge,
    /// [`AnyEdge`].
    AnyEdge,
    /// [`CountsPerStep`].
    CountsPerStep,
    /// [`MtMethod`].
    MtMethod,
    /// [`Pll`] with [`Pll::DEFAULT_BANDWIDTH`].
    Pll,
}

impl EstimatorKind {
    /// All kinds, the paper's first.
    pub const ALL: [Self; 5] = [
        Self::LikeEdge,
        Self::AnyEdge,
        Self::CountsPerStep,
        Self::MtMethod,
        Self::Pll,
    ];

    /// A short name for tables.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::LikeEdge => "like-edge",
            Self::AnyEdge => "any-edge",
            Self::CountsPerStep => "counts/step",
            Self::MtMethod => "M/T",
            Self::Pll => "PLL",
        }
    }
}

/// Any of the five estimators behind one type, for run-time selection without `dyn`.
#[derive(Clone, Debug)]
pub enum AnyVelocityEstimator<T> {
    /// See [`LikeEdge`].
    LikeEdge(LikeEdge<T>),
    /// See [`AnyEdge`].
    AnyEdge(AnyEdge<T>),
    /// See [`CountsPerStep`].
    CountsPerStep(CountsPerStep<T>),
    /// See [`MtMethod`].
    MtMethod(MtMethod<T>),
    /// See [`Pll`].
    Pll(Pll<T>),
}

impl<T: Real> AnyVelocityEstimator<T> {
    /// A fresh estimator of `kind` with the channels initially at `levels`.
    ///
    /// # Example
    /// Every estimator on a shaft turning at a constant 20 rad/s (a 500-line encoder, the
    /// FPGA's 40 MHz capture clock, edges fed as the capture interrupt would, one reading per
    /// 10 ms control step):
    /// ```
    /// use sb_estim::{AnyVelocityEstimator, Channel, Edge, EncoderConfig, EstimatorKind, Levels, Polarity, VelocityEstimator};
    /// let config = EncoderConfig::new(500, EncoderConfig::FPGA_CLOCK_HZ).unwrap();
    /// let omega = 20.0; // rad/s
    /// // A quarter cycle of the disc (2π / 500 / 4 rad) in capture ticks.
    /// let quarter = core::f64::consts::TAU / 2000.0 / omega * 40e6;
    /// let cycle = [(Channel::A, Polarity::Rising), (Channel::B, Polarity::Rising),
    ///              (Channel::A, Polarity::Falling), (Channel::B, Polarity::Falling)];
    /// for kind in EstimatorKind::ALL {
    ///     let mut est = AnyVelocityEstimator::<f64>::new(kind, config, Levels::default());
    ///     let mut n = 1u64;
    ///     let mut reading = None;
    ///     for step in 1..=50u64 {
    ///         let now = step * 400_000; // 10 ms
    ///         while (n as f64 * quarter) as u64 <= now {
    ///             let (channel, polarity) = cycle[((n - 1) % 4) as usize];
    ///             est.push_edge(Edge::new(channel, polarity, (n as f64 * quarter) as u64)).unwrap();
    ///             n += 1;
    ///         }
    ///         reading = Some(est.update(now));
    ///     }
    ///     let r = reading.unwrap();
    ///     assert!((r.velocity - omega).abs() < 0.02 * omega, "{}: {}", kind.name(), r.velocity);
    ///     assert!((r.angle - omega * 0.5).abs() < 0.01, "{}: angle {}", kind.name(), r.angle);
    /// }
    /// ```
    #[must_use]
    pub fn new(kind: EstimatorKind, config: EncoderConfig, levels: Levels) -> Self {
        match kind {
            EstimatorKind::LikeEdge => Self::LikeEdge(LikeEdge::new(config, levels)),
            EstimatorKind::AnyEdge => Self::AnyEdge(AnyEdge::new(config, levels)),
            EstimatorKind::CountsPerStep => Self::CountsPerStep(CountsPerStep::new(config, levels)),
            EstimatorKind::MtMethod => Self::MtMethod(MtMethod::new(config, levels)),
            EstimatorKind::Pll => Self::Pll(Pll::with_default_bandwidth(config, levels)),
        }
    }
}

macro_rules! dispatch {
    ($self:ident, $e:ident => $body:expr) => {
        match $self {
            Self::LikeEdge($e) => $body,
            Self::AnyEdge($e) => $body,
            Self::CountsPerStep($e) => $body,
            Self::MtMethod($e) => $body,
            Self::Pll($e) => $body,
        }
    };
}

impl<T: Real> VelocityEstimator<T> for AnyVelocityEstimator<T> {
    fn push_edge(&mut self, edge: Edge) -> Result<(), EdgeError> {
        dispatch!(self, e => e.push_edge(edge))
    }

    fn update(&mut self, now: u64) -> EncoderReading<T> {
        dispatch!(self, e => e.update(now))
    }

    fn config(&self) -> &EncoderConfig {
        dispatch!(self, e => e.config())
    }
}
