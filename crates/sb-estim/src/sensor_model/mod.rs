//! Sensor models for simulation (§IV-C-3: "we mimic the output of the sensors by manipulating the
//! state vector"): an encoder edge generator with duty-cycle and phase errors, a MEMS gyro and
//! accelerometer with white noise, and the seeded PRNG they use. All `no_std` and in `f64`
//! (simulation side); convert the outputs to the firmware scalar where needed.

mod encoder_gen;
mod imu;
mod rng;

pub use encoder_gen::{EdgeGenerator, EncoderImperfections};
pub use imu::{ImuModel, ImuModelConfig};
pub use rng::Rng;
