//! Data written on the host by `cargo run --release --features host --bin gen` (see
//! `src/bin/gen/main.rs`): the f32 gains and setup, and the recorded input stream. Included by
//! the firmware (`src/main.rs`) and the host replay (`src/bin/host.rs`), not by the library, so
//! the generator can be built before the files exist.

pub mod gains;
pub mod stream;
