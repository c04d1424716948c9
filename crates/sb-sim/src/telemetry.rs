//! Telemetry captures to MCAP (issue 17): the frames a robot's firmware sends
//! ([`sb_control::telemetry`], one per control step) become the log the simulator writes, so that
//! a bench run and a simulated one are read, plotted and compared with the same tools
//! (`sb.read_log`, `python -m switchblade.figures`, Foxglove).
//!
//! | topic | from the frame | as in a simulated run |
//! |---|---|---|
//! | `/sensors` | IMU sample, encoder counts, rates and edges | same fields |
//! | `/estimate` | x̂ and `fault` (a sensor or timing fault flagged) | same fields |
//! | `/command` | u, u_feedback, u_friction, x*, u* | same fields |
//! | `/mode` | the stiction detectors' mode (the firmware's view: tread stuck → T, chassis stuck → C) at the start and at every change | the plant's true mode |
//! | `/events` | `fault` when a fault flag first appears (detail: its name), `end` (detail: frames, bytes skipped) | `breakaway`, `stick`, `reversal`, `end` |
//! | `/telemetry` | the step index, the flags by name, the dropped edges | (none) |
//!
//! A robot has no `/state` (the true state is what it estimates), no `/scene` and no `/tf`.
//! `log_time` and `t` are the frame's sampling instant, `now / clock_hz`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use sb_control::telemetry::{FRAME_LEN, Frame, FrameFlags, FrameScanner};
use sb_model::Mode;

use crate::log::{LogError, Message, command_json, estimate_json, mode_json, ns, num, sensors_json, write_messages};

/// The capture clock of the firmware (`sb_estim::EncoderConfig` default, 40 MHz) \[Hz\].
pub const DEFAULT_CLOCK_HZ: f64 = 40.0e6;

/// What a decode found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DecodeReport {
    /// Good frames.
    pub frames: usize,
    /// Bytes that were not part of a good frame (garbage, damaged or cut frames).
    pub skipped_bytes: usize,
    /// Candidate frames (a magic with a full frame after it) rejected by their checks.
    pub rejected_frames: usize,
    /// Frames whose step index is not the previous one's + 1 (a frame lost on the link, or a
    /// restart).
    pub gaps: usize,
    /// Messages in the log.
    pub messages: usize,
}

/// The good frames of a capture and what was skipped.
#[must_use]
pub fn frames(bytes: &[u8]) -> (Vec<Frame>, DecodeReport) {
    let mut scanner = FrameScanner::new(bytes);
    let frames: Vec<Frame> = scanner.by_ref().collect();
    let gaps = frames.windows(2).filter(|w| w[1].k != w[0].k.wrapping_add(1)).count();
    let report = DecodeReport { frames: frames.len(), skipped_bytes: scanner.skipped(), rejected_frames: scanner.rejected(), gaps, messages: 0 };
    (frames, report)
}

fn f64s(v: &[f32]) -> Vec<f64> {
    v.iter().map(|&x| f64::from(x)).collect()
}

fn flag_names(flags: FrameFlags) -> Vec<&'static str> {
    FrameFlags::NAMED.iter().filter(|(f, _)| flags.contains(*f)).map(|&(_, n)| n).collect()
}

/// The log's messages for `frames` (sampling instants in ticks of `clock_hz`), in time order.
#[must_use]
pub fn messages(frames: &[Frame], clock_hz: f64, report: &DecodeReport) -> Vec<Message> {
    let mut out = Vec::with_capacity(frames.len() * 4 + 4);
    let push = |out: &mut Vec<Message>, topic: &str, t: f64, data: String| out.push(Message { topic: topic.to_owned(), log_time: ns(t), data });
    let mut mode: Option<Mode> = None;
    let mut seen = FrameFlags::default();
    let mut t_end = 0.0;
    for f in frames {
        let t = f.now as f64 / clock_hz;
        t_end = t;
        let stiction = Mode::from_stiction(f.flags.contains(FrameFlags::TREAD_STUCK), f.flags.contains(FrameFlags::CHASSIS_STUCK));
        if mode != Some(stiction) {
            mode = Some(stiction);
            push(&mut out, "/mode", t, mode_json(t, stiction));
        }
        for &(flag, name) in &FrameFlags::NAMED {
            let new = f.flags.contains(flag) && !seen.contains(flag);
            if new && flag.fault() {
                push(&mut out, "/events", t, format!(r#"{{"t":{t:?},"kind":"fault","mode":"{}","detail":"{name}"}}"#, stiction.name()));
            }
        }
        seen = FrameFlags(seen.0 | f.flags.0);

        let s = sensors_json(
            t,
            f64::from(f.gyro),
            [f64::from(f.accel[0]), f64::from(f.accel[1])],
            [i64::from(f.tread_counts), i64::from(f.motor_counts)],
            [f64::from(f.tread_velocity), f64::from(f.motor_velocity)],
            [u32::from(f.tread_edges), u32::from(f.motor_edges)],
        );
        push(&mut out, "/sensors", t, s);
        push(&mut out, "/estimate", t, estimate_json(t, &f64s(&f.x_hat), f.flags.fault()));
        let parts = [f64s(&f.u), f64s(&f.u_feedback), f64s(&f.u_friction), f64s(&f.x_ref), f64s(&f.u_ref)];
        push(&mut out, "/command", t, command_json(t, [&parts[0], &parts[1], &parts[2], &parts[3], &parts[4]]));

        let names: Vec<String> = flag_names(f.flags).iter().map(|n| format!("\"{n}\"")).collect();
        let mut s = String::from(r#"{"t":"#);
        num(&mut s, t);
        let _ = write!(s, r#","k":{},"flags":[{}],"flag_bits":{},"dropped_edges":{}}}"#, f.k, names.join(","), f.flags.0, f.dropped_edges);
        push(&mut out, "/telemetry", t, s);
    }
    let detail = format!(
        "telemetry: {} frames of {FRAME_LEN} bytes, {} bytes skipped, {} frames rejected, {} gaps in the step index",
        report.frames, report.skipped_bytes, report.rejected_frames, report.gaps
    );
    let last = mode.unwrap_or(Mode::TreadChassis).name();
    push(&mut out, "/events", t_end, format!(r#"{{"t":{t_end:?},"kind":"end","mode":"{last}","detail":"{detail}"}}"#));
    out
}

/// Decodes a capture file into an MCAP log at `out`.
///
/// # Errors
/// [`LogError`] when the capture cannot be read or the log cannot be written.
pub fn capture_to_mcap(capture: &Path, out: &Path, clock_hz: f64) -> Result<DecodeReport, LogError> {
    let bytes = std::fs::read(capture)?;
    let (frames, mut report) = frames(&bytes);
    let msgs = messages(&frames, clock_hz, &report);
    report.messages = msgs.len();
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)?;
    }
    let mut metadata = BTreeMap::new();
    metadata.insert("source".to_owned(), "firmware telemetry".to_owned());
    metadata.insert("capture".to_owned(), capture.display().to_string());
    metadata.insert("frames".to_owned(), report.frames.to_string());
    metadata.insert("skipped_bytes".to_owned(), report.skipped_bytes.to_string());
    metadata.insert("clock_hz".to_owned(), format!("{clock_hz}"));
    let file = BufWriter::new(File::create(out)?);
    let mut file = write_messages(file, &msgs, &metadata)?;
    file.flush()?;
    Ok(report)
}
