//! # sb-estim — state estimation for the Switchblade robot
//!
//! Section IV-C (*Sensing and Estimation*) of *Stair Climbing via Successive Perching* (Morozovsky &
//! Bewley): the reduced state x = (φ, α, θ, φ̇, α̇, θ̇) from a single-axis MEMS gyro, a two-axis MEMS
//! accelerometer and quadrature encoders. `#![no_std]`, allocation-free, generic over `f32`/`f64`
//! ([`Real`]); encoder timestamps are integer ticks of a fast capture clock (default 40 MHz, the
//! sbRIO FPGA), so no precision is lost before an interval is formed.
//!
//! Module map (one concept a file):
//! - [`LowPass`] (`lowpass.rs`): first-order discrete low-pass, backward Euler, μ = h/(1/ω_c + h).
//! - [`ComplementaryFilter`] (`complementary.rs`): θ from accelerometer angle and gyro, §IV-C-1,
//!   μ_GHP = (1/ω_c)/(1/ω_c + h), μ_ALP = h/(1/ω_c + h), ω_c = 0.5 rad/s, h = 0.01 s.
//! - [`InertialEstimator`] (`inertial.rs`): θ̇ = gyro through 60 rad/s low-pass, θ from the
//!   complementary filter, IMU-sample validation (NaN, range, free fall).
//! - [`encoder`]: edges in (interrupt), one [`EncoderReading`] per control step out (counts, rad,
//!   rad/s, faults), behind [`VelocityEstimator`]: [`LikeEdge`] (the paper's method, §IV-C-2),
//!   [`AnyEdge`], [`CountsPerStep`], [`MtMethod`], [`Pll`]; [`AnyVelocityEstimator`] to swap them.
//! - [`fusion`]: [`SensorFusion`], x from the encoders' relative angles and {θ, θ̇} (§IV-C-3).
//! - [`edge_queue`]: the lock-free queue that carries edges from the capture interrupt to the
//!   control step, overflow counted (heapless's SPSC queue).
//! - [`sensor_model`]: edge generator with duty-cycle and phase errors, MEMS IMU with white noise,
//!   seeded PRNG — for simulation.
//! - [`StictionDetector`], [`EncoderWatchdog`] (`stiction.rs`): stiction from encoder silence, and
//!   a latched fault for an encoder that stays silent while its motor is driven (issue 12).
//! - [`comparison`]: the estimator comparison below (used by the example and the tests).
//!
//! # Example
//!
//! ```
//! use sb_estim::{Channel, Edge, EncoderConfig, Levels, LikeEdge, Polarity, VelocityEstimator};
//!
//! let mut enc = LikeEdge::<f32>::new(EncoderConfig::motor_shaft(), Levels::default());
//! // From the capture interrupt: one edge every 100 000 ticks (2.5 ms at 40 MHz), forward.
//! let kinds = [(Channel::A, Polarity::Rising), (Channel::B, Polarity::Rising),
//!              (Channel::A, Polarity::Falling), (Channel::B, Polarity::Falling)];
//! for i in 0..12u64 {
//!     let (channel, polarity) = kinds[(i % 4) as usize];
//!     enc.push_edge(Edge::new(channel, polarity, 100_000 * (i + 1))).unwrap();
//! }
//! // From the 100 Hz loop: one like-edge period is 400 000 ticks = 10 ms per 1/360 rev.
//! let r = enc.update(1_250_000);
//! assert_eq!(r.counts, 12);
//! assert!((r.velocity - core::f32::consts::TAU / 360.0 / 0.01).abs() < 1e-4);
//! ```
//!
//! ## Encoder velocity: the comparison (issue 4)
//!
//! Produced by `cargo run -p sb-estim --example estimator_table` (360-CPR motor-shaft encoder,
//! 40 MHz clock, h = 10 ms; 10 s runs, the first second excluded). "10 %/10°" is channel A high 55 %
//! and channel B high 45 % of the cycle (10 % of the nominal 50 %, opposite signs) with B↑ 100° after
//! A↑ ([`sensor_model::EncoderImperfections::TEN_PERCENT_TEN_DEGREES`]). "Constant v" is v₀ exactly;
//! "modulated" is v₀(1 + 0.2 sin 2π·0.5 t). Lag is the least-squares delay τ in v̂(t) ≈ v(t − τ)
//! (see [`comparison`]). The same table for the 5000-CPR tread encoder at speeds giving the same
//! edges per step (`... --example estimator_table tread`) is identical to the printed digits: the
//! results depend on edges per step, not on CPR.
//!
//! | v₀ [rad/s] | edges/step | encoder | estimator | RMS err, constant v [% of v₀] | RMS err, modulated [% of v₀] | lag \[ms\] |
//! |---:|---:|---|---|---:|---:|---:|
//! | 0.2 | 0.46 | ideal | like-edge | 1.4e-5 | 2.476 | 54.8 |
//! | 0.2 | 0.46 | ideal | any-edge | 5.5e-5 | 1.033 | 22.2 |
//! | 0.2 | 0.46 | ideal | counts/step | 108.694 | 107.649 | 5.4 |
//! | 0.2 | 0.46 | ideal | M/T | 5.5e-5 | 1.033 | 22.2 |
//! | 0.2 | 0.46 | ideal | PLL | 88.527 | 88.783 | -4.2 |
//! | 0.2 | 0.46 | 10 %/10° | like-edge | 1.4e-5 | 2.496 | 55.2 |
//! | 0.2 | 0.46 | 10 %/10° | any-edge | 19.671 | 19.533 | 21.0 |
//! | 0.2 | 0.46 | 10 %/10° | counts/step | 108.694 | 107.644 | 2.7 |
//! | 0.2 | 0.46 | 10 %/10° | M/T | 19.671 | 19.533 | 21.0 |
//! | 0.2 | 0.46 | 10 %/10° | PLL | 92.594 | 90.996 | -7.1 |
//! | 2 | 4.58 | ideal | like-edge | 4.9e-5 | 0.419 | 9.4 |
//! | 2 | 4.58 | ideal | any-edge | 5.7e-4 | 0.102 | 2.2 |
//! | 2 | 4.58 | ideal | counts/step | 10.752 | 9.094 | 4.5 |
//! | 2 | 4.58 | ideal | M/T | 1.0e-4 | 0.271 | 6.1 |
//! | 2 | 4.58 | ideal | PLL | 8.986 | 7.941 | -5.2 |
//! | 2 | 4.58 | 10 %/10° | like-edge | 3.2e-5 | 0.419 | 9.4 |
//! | 2 | 4.58 | 10 %/10° | any-edge | 19.652 | 19.583 | -1.2 |
//! | 2 | 4.58 | 10 %/10° | counts/step | 10.752 | 9.385 | 4.4 |
//! | 2 | 4.58 | 10 %/10° | M/T | 2.996 | 3.055 | 4.5 |
//! | 2 | 4.58 | 10 %/10° | PLL | 8.983 | 8.252 | -5.3 |
//! | 20 | 45.84 | ideal | like-edge | 3.5e-5 | 0.242 | 5.4 |
//! | 20 | 45.84 | ideal | any-edge | 5.5e-3 | 0.012 | 0.2 |
//! | 20 | 45.84 | ideal | counts/step | 0.806 | 0.888 | 5.0 |
//! | 20 | 45.84 | ideal | M/T | 1.0e-4 | 0.227 | 5.1 |
//! | 20 | 45.84 | ideal | PLL | 0.761 | 0.787 | -4.7 |
//! | 20 | 45.84 | 10 %/10° | like-edge | 4.1e-5 | 0.242 | 5.4 |
//! | 20 | 45.84 | 10 %/10° | any-edge | 19.650 | 19.839 | -3.9 |
//! | 20 | 45.84 | 10 %/10° | counts/step | 0.905 | 0.968 | 5.0 |
//! | 20 | 45.84 | 10 %/10° | M/T | 1.474 | 1.517 | 3.6 |
//! | 20 | 45.84 | 10 %/10° | PLL | 0.823 | 0.861 | -4.8 |
//!
//! Reading the table:
//! - **Like-edge is exact at constant speed whatever the asymmetry** (≤ 5·10⁻⁷ relative; only the
//!   25 ns capture quantization remains; with whole-tick periods it is exact to 1e-9, see
//!   `tests/like_edge_accuracy.rs`). With 10 %/10° imperfections its RMS error is 5·10⁵–1.4·10⁶× below
//!   any-edge at constant speed, and 47× and 82× below at 4.6 and 46 edges/step with modulation.
//!   At 0.46 edges/step with modulation the ratio is only 7.8×: a like-edge period is four
//!   sub-periods long, so the estimate lags by about half a cycle (55 ms at 0.2 rad/s here) — the
//!   paper's "as speed decreases, this measurement delay increases". The ≥ 10× claim is asserted
//!   at constant speed for all three speeds and with modulation for the upper two
//!   (`tests/estimator_comparison.rs`).
//! - **Any-edge** (last sub-period) is the best estimator on a perfect encoder (lag ~0 at high
//!   speed) and ~20 % RMS noise on a real one, independent of speed.
//! - **Counts per step**: 109 % RMS at under one edge per step (each step reads 0 or 1 count);
//!   like-edge beats it by ≥ 20× there (asserted; measured 43× modulated, ~10⁷× constant).
//! - **M/T** averages away most of the asymmetry at many edges per step (1.5 %) but not at few.
//! - **PLL** (bw = 40 rad/s, k_p = 2·bw, k_i = bw²) works on the quantized count angle, so at low
//!   edge rates it carries the count noise (89–93 % at 0.46 edges/step); lower bandwidth trades that
//!   for lag. Its fitted lag is slightly negative (about −h/2); not investigated further.
//!
//! ## Behaviour worth knowing
//! - Like-edge decay bound: with no new edge, |v| ≤ (2π/CPR)/(now − t_oldest), t_oldest the oldest
//!   of the four most recent like-edge ticks (the full-cycle bound; never below the true speed at
//!   constant speed, see [`encoder`]'s `like_edge.rs`).
//! - A direction change gives zero: a like-edge period straddling a reversal reads 0.
//! - Timestamps backwards, repeated, or impossible quadrature transitions are rejected by
//!   `push_edge` and flagged in the next reading; the state is untouched.
//! - Complementary filter: unit DC gain from the accelerometer; |H| = 0.706 at ω_c for both paths
//!   (discrete; 1/√2 = 0.707 continuous). A constant gyro bias b does not drift θ but leaves an
//!   offset b/ω_c with the paper's first-order filter; the optional integral bias estimate
//!   ([`ComplementaryFilter::with_bias_gain`], default off) removes it.
//! - The 60 rad/s gyro low-pass is backward Euler at ωh = 0.6, so its gain at 60 rad/s is 0.626, not
//!   0.707 (tested against the discrete transfer function).
//!
//! ## Assumptions (not in the paper)
//! - Gearbox ratios γ_T = γ_S = 30 ([`FusionConfig`]); encoder signs +1, offsets 0.
//! - Accelerometer axes: a_x = g sin θ, a_y = g cos θ at rest; check the sign of θ against sb-model.
//! - IMU defaults: ADXRS613-class gyro (0.04 °/s/√Hz, ±150 °/s), ADXL203-class accelerometer
//!   (110 µg/√Hz, ±1.7 g); per-sample σ = density·√B with B = 50 Hz (Nyquist at 100 Hz).
//! - Capture: an edge is stamped with the first clock tick at or after it; two edges on the same
//!   tick cannot be ordered and the second is dropped (flagged).
#![no_std]
#![warn(missing_docs)]

pub mod comparison;
mod complementary;
pub mod encoder;
mod error;
mod flags;
pub mod fusion;
mod inertial;
mod lowpass;
mod real;
pub mod edge_queue;
pub mod sensor_model;
mod stiction;

pub use complementary::{ComplementaryFilter, wrap_pi};
pub use encoder::{
    AnyEdge, AnyVelocityEstimator, Channel, CountsPerStep, Direction, Edge, EdgeError,
    EncoderConfig, EncoderFaults, EncoderReading, EstimatorKind, Levels, LikeEdge, MtMethod, Pll,
    Polarity, VelocityEstimator,
};
pub use error::ConfigError;
pub use fusion::{FusedState, FusionConfig, FusionFaults, PhiSource, SensorFusion};
pub use inertial::{ImuFaults, ImuSample, InertialConfig, InertialEstimate, InertialEstimator};
pub use lowpass::LowPass;
pub use real::Real;
pub use stiction::{DEFAULT_QUIET_STEPS, DEFAULT_SILENT_STEPS, EncoderWatchdog, StictionDetector};

#[cfg(feature = "mono-check")]
pub mod mono;
