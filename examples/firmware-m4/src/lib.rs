//! # firmware-m4 — the Switchblade firmware loop, shared by the Cortex-M4F image and the host
//!
//! Issue 9: "embed in robot firmware", for real. This library is the firmware's application
//! code, `#![no_std]`, allocation-free and generic over the scalar:
//!
//! - [`FirmwareLoop`] (`firmware_loop.rs`): the two like-edge encoder estimators (tread shaft and
//!   tread-assembly motor, §IV-C-2), the inertial estimator and sensor fusion (§IV-C-1/3) and the
//!   LQI controller with friction compensation (§III, `Controller<T, 5>`).
//!   The capture interrupts queue their edges ([`CaptureQueues`]), [`FirmwareLoop::control_step`]
//!   is the 100 Hz tick. Built from a [`Setup`]: the gains, reference and encoder homing, which the host
//!   designs in f64 (`src/bin/gen`) and writes into `src/generated/gains.rs` as f32 bit patterns.
//! - [`replay`] (`stream.rs`): the host twin of the image's interrupts. It feeds a recorded
//!   input stream ([`Stream`]: edges and IMU samples, `src/generated/stream.rs`) through the
//!   capture queues and the loop, as the timer ISRs of `src/main.rs` do on the MCU. Both sides
//!   emit one telemetry frame per step and the same [`Summary`] line, which `scripts/firmware`
//!   compares byte for byte.
//!
//! `f32` on both sides with nalgebra's `libm-force`: every transcendental comes from the `libm`
//! crate on the host as on the MCU, and the remaining arithmetic is IEEE-754 single precision
//! without contraction (Rust never fuses a·b + c into an FMA on its own), so the commands are
//! bit-identical.
#![no_std]
#![warn(missing_docs)]

mod firmware_loop;
mod stream;

pub use firmware_loop::{CaptureQueues, EncoderId, FirmwareLoop, IMU_TIMEOUT_STEPS, Output, Setup};
pub use stream::{Hooks, Line, QUEUE_SLOTS, SAMPLE_GUARD_TICKS, Stream, StreamEdge, StreamStep, Summary, replay};
