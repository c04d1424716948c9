//! The host twin of the firmware image, and the checker of its test images' telemetry.
//!
//! - `host replay FRAMES_OUT`: replays the generated stream through the same library code, in
//!   f32 on x86, with the edges going through the same capture queues, and writes what the
//!   image writes: the telemetry frames (one per step, sb-control `telemetry`) to `FRAMES_OUT`
//!   and the summary line to stdout. `scripts/firmware` compares both with the image's, byte
//!   for byte.
//! - `host expect-safe CAPTURE FLAG STEP`: reads a test image's UART capture and checks that
//!   the frames before step `STEP` (where the image injects its fault) carry no fault, that
//!   `FLAG` (a [`FrameFlags::NAMED`] name) is first set at some step ≥ `STEP`, that every frame from then on is the safe command
//!   (u = 0, `safe` set) with `FLAG` still set, and that the capture ends so; prints the step.
//!
//! Run from `examples/firmware-m4`: `cargo run --release --features host --bin host -- …`.

#[path = "../generated/mod.rs"]
mod generated;

use std::process::ExitCode;

use firmware_m4::{FirmwareLoop, Hooks, Line, Output, replay};
use generated::{gains::SETUP, stream::STREAM};
use sb_control::telemetry::{Frame, FrameFlags, FrameScanner};

struct Frames<'a> {
    bytes: Vec<u8>,
    reference: &'a sb_control::Reference<f32>,
}

impl Hooks for Frames<'_> {
    fn after_step(&mut self, k: usize, now: u64, output: &Output<f32>) {
        let k = u32::try_from(k).expect("fewer than 2^32 steps");
        self.bytes.extend_from_slice(&output.frame(k, now, self.reference).encode());
    }
}

fn run_replay(path: &str) -> Result<(), String> {
    let mut fw = FirmwareLoop::<f32>::new(&SETUP).map_err(|e| format!("the generated setup is invalid: {e}"))?;
    let reference = *fw.reference();
    let mut frames = Frames { bytes: Vec::new(), reference: &reference };
    let summary = replay(&mut fw, &STREAM, usize::MAX, &mut frames);
    std::fs::write(path, &frames.bytes).map_err(|e| format!("cannot write {path}: {e}"))?;
    let mut line = Line::default();
    summary.write(&mut line);
    println!("{}", String::from_utf8_lossy(line.as_bytes()));
    Ok(())
}

fn expect_safe(path: &str, flag: &str, step: u32) -> Result<(), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let Some(&(flag_bits, _)) = FrameFlags::NAMED.iter().find(|(_, n)| *n == flag) else {
        return Err(format!("unknown flag {flag}"));
    };
    let mut scanner = FrameScanner::new(&bytes);
    let frames: Vec<Frame> = scanner.by_ref().collect();
    if scanner.skipped() > 0 {
        return Err(format!("{path}: {} bytes are not good frames", scanner.skipped()));
    }
    let Some(first) = frames.iter().position(|f| f.flags.contains(flag_bits)) else {
        return Err(format!("{path}: {flag} never set in {} frames", frames.len()));
    };
    let at = frames[first].k;
    if at < step {
        return Err(format!("{path}: {flag} set at step {at}, before the fault at {step}"));
    }
    if let Some(f) = frames.iter().take_while(|f| f.k < step).find(|f| f.flags.fault()) {
        return Err(format!("{path}: a fault {:#x} at step {}, before the fault was injected at {step}", f.flags.0, f.k));
    }
    for f in &frames[first..] {
        let safe = f.flags.contains(FrameFlags::SAFE) && f.u == [0.0, 0.0];
        if !safe || !f.flags.contains(flag_bits) {
            return Err(format!("{path}: step {} after {flag} is not the flagged safe command (flags {:#x}, u {:?})", f.k, f.flags.0, f.u));
        }
    }
    println!("{flag} at step {at} (fault injected at {step}); safe command with {flag} in all {} frames from there to the end ({} frames)", frames.len() - first, frames.len());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["replay", path] => run_replay(path),
        ["expect-safe", path, flag, step] => match step.parse() {
            Ok(step) => expect_safe(path, flag, step),
            Err(_) => Err(format!("STEP must be a step index, not {step}")),
        },
        _ => {
            eprintln!("usage: host replay FRAMES_OUT | host expect-safe CAPTURE FLAG STEP");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("host: {e}");
            ExitCode::FAILURE
        }
    }
}
