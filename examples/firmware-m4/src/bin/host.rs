//! The host side of issue 9: replays the generated stream through the same library code as the
//! firmware, in f32 on x86, and prints the same lines (one per step, then the summary) to stdout.
//!
//! Run: `cargo run --release --features host --bin host` (from `examples/firmware-m4`).

#[path = "../generated/mod.rs"]
mod generated;

use firmware_m4::{FirmwareLoop, Hooks, Output, replay, write_step_line};
use generated::{gains::SETUP, stream::STREAM};

struct Stdout(String);

impl Hooks for Stdout {
    fn before_step(&mut self, _: usize) {}

    fn after_step(&mut self, k: usize, output: &Output<f32>) {
        write_step_line(&mut self.0, k, output).expect("writing to a String");
        self.0.push('\n');
    }
}

fn main() {
    let mut fw = FirmwareLoop::<f32>::new(&SETUP).expect("the generated setup is valid");
    let mut out = Stdout(String::new());
    let summary = replay(&mut fw, &STREAM, usize::MAX, &mut out);
    print!("{}", out.0);
    println!("{summary}");
}
