//! MCAP logs of a run, readable by any MCAP reader (e.g. Python's `mcap` package).
//!
//! Messages are JSON (`message_encoding = "json"`) with a JSON Schema per channel
//! (`schema encoding = "jsonschema"`), uncompressed. `log_time` is the simulated time in
//! nanoseconds. Channels:
//!
//! | topic | fields | when |
//! |---|---|---|
//! | `/state` | `t` \[s\], `q` (w, φ, α, θ) [m, rad], `qd` [m/s, rad/s], `mode` ("NS", "T", "C", "TC"), `energy` \[J\] | every control instant |
//! | `/sensors` | `t`, `gyro` [rad/s], `accel` (x, y) [m/s²], `tread_counts`, `tread_velocity` [rad/s], `motor_counts`, `motor_velocity` [rad/s], `tread_edges`, `motor_edges` | every control instant (modelled sensors) |
//! | `/estimate` | `t`, `x` (φ, α, θ, φ̇, α̇, θ̇), `fault` | every control instant |
//! | `/command` | `t`, `u`, `u_feedback`, `u_friction`, `x_ref`, `u_ref` | every control instant |
//! | `/mode` | `t`, `mode` | at the start and at every mode change |
//! | `/events` | `t`, `kind` ("breakaway", "stick", "reversal", "end"), `mode`, `detail` | at every event and at the end |
//!
//! [`write_messages`] gives any other topic among the messages its own channel (schema
//! `{"type":"object"}`): sb-ident's excitation logs add `/setup` this way.
//!
//! Non-finite numbers are written as `null` (JSON has no NaN).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use crate::closed_loop::Run;

/// The channels, in the order they are registered.
pub const TOPICS: [&str; 6] = ["/state", "/sensors", "/estimate", "/command", "/mode", "/events"];

fn schema(topic: &str) -> &'static str {
    match topic {
        "/state" => r#"{"type":"object","properties":{"t":{"type":"number"},"q":{"type":"array","items":{"type":"number"},"minItems":4,"maxItems":4},"qd":{"type":"array","items":{"type":"number"},"minItems":4,"maxItems":4},"mode":{"type":"string","enum":["NS","T","C","TC"]},"energy":{"type":"number"}},"required":["t","q","qd","mode","energy"]}"#,
        "/sensors" => r#"{"type":"object","properties":{"t":{"type":"number"},"gyro":{"type":"number"},"accel":{"type":"array","items":{"type":"number"}},"tread_counts":{"type":"integer"},"tread_velocity":{"type":"number"},"motor_counts":{"type":"integer"},"motor_velocity":{"type":"number"},"tread_edges":{"type":"integer"},"motor_edges":{"type":"integer"}},"required":["t"]}"#,
        "/estimate" => r#"{"type":"object","properties":{"t":{"type":"number"},"x":{"type":"array","items":{"type":["number","null"]},"minItems":6,"maxItems":6},"fault":{"type":"boolean"}},"required":["t","x","fault"]}"#,
        "/command" => r#"{"type":"object","properties":{"t":{"type":"number"},"u":{"type":"array","items":{"type":"number"}},"u_feedback":{"type":"array","items":{"type":"number"}},"u_friction":{"type":"array","items":{"type":"number"}},"x_ref":{"type":"array","items":{"type":"number"}},"u_ref":{"type":"array","items":{"type":"number"}}},"required":["t","u"]}"#,
        "/mode" => r#"{"type":"object","properties":{"t":{"type":"number"},"mode":{"type":"string"}},"required":["t","mode"]}"#,
        _ => r#"{"type":"object","properties":{"t":{"type":"number"},"kind":{"type":"string"},"mode":{"type":"string"},"detail":{"type":"string"}},"required":["t","kind"]}"#,
    }
}

/// A log could not be written or read.
#[derive(Debug)]
pub enum LogError {
    /// File system error.
    Io(std::io::Error),
    /// MCAP encoding/decoding error.
    Mcap(mcap::McapError),
}

impl core::fmt::Display for LogError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Io(e) => write!(f, "log file error: {e}"),
            Self::Mcap(e) => write!(f, "MCAP error: {e}"),
        }
    }
}

impl std::error::Error for LogError {}

impl From<std::io::Error> for LogError {
    fn from(e: std::io::Error) -> Self {
        Self::Io(e)
    }
}

impl From<mcap::McapError> for LogError {
    fn from(e: mcap::McapError) -> Self {
        Self::Mcap(e)
    }
}

fn num(out: &mut String, v: f64) {
    if v.is_finite() {
        // Debug formatting of f64 is the shortest string that round-trips.
        let _ = write!(out, "{v:?}");
    } else {
        out.push_str("null");
    }
}

fn arr(out: &mut String, v: &[f64]) {
    out.push('[');
    for (i, x) in v.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        num(out, *x);
    }
    out.push(']');
}

fn json_string(out: &mut String, s: &str) {
    out.push('"');
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// One message as written or read: topic, log time \[ns\], JSON text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Message {
    /// Channel topic.
    pub topic: String,
    /// Log time \[ns\].
    pub log_time: u64,
    /// JSON payload.
    pub data: String,
}

fn ns(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

/// The messages of a run, in log-time order (per instant: state, sensors, estimate, command,
/// then mode/events at that time).
#[must_use]
pub fn messages(run: &Run, end_detail: &str) -> Vec<Message> {
    let tr = &run.trace;
    let mut out = Vec::with_capacity(tr.t.len() * 4 + tr.events.len() * 2 + 4);
    let mut events = tr.events.iter().peekable();
    let push = |out: &mut Vec<Message>, topic: &str, t: f64, data: String| {
        out.push(Message { topic: topic.to_owned(), log_time: ns(t), data });
    };
    if let Some(m) = tr.mode.first() {
        push(&mut out, "/mode", 0.0, format!(r#"{{"t":0.0,"mode":"{}"}}"#, m.name()));
    }
    for i in 0..tr.t.len() {
        let t = tr.t[i];
        // Events strictly before this instant come first.
        while let Some(e) = events.next_if(|e| e.t < t) {
            let mut s = String::from(r#"{"t":"#);
            num(&mut s, e.t);
            let _ = write!(s, r#","kind":"{}","mode":"{}"}}"#, e.kind.name(), e.mode.name());
            push(&mut out, "/events", e.t, s);
            push(&mut out, "/mode", e.t, format!(r#"{{"t":{:?},"mode":"{}"}}"#, e.t, e.mode.name()));
        }
        let mut s = String::from(r#"{"t":"#);
        num(&mut s, t);
        s.push_str(r#","q":"#);
        arr(&mut s, &tr.q[i]);
        s.push_str(r#","qd":"#);
        arr(&mut s, &tr.qd[i]);
        let _ = write!(s, r#","mode":"{}","energy":"#, tr.mode[i].name());
        num(&mut s, tr.energy[i]);
        s.push('}');
        push(&mut out, "/state", t, s);
        if let Some(r) = tr.sensors.get(i) {
            let mut s = String::from(r#"{"t":"#);
            num(&mut s, t);
            s.push_str(r#","gyro":"#);
            num(&mut s, r.imu.gyro);
            s.push_str(r#","accel":"#);
            arr(&mut s, &[r.imu.accel_x, r.imu.accel_y]);
            let _ = write!(s, r#","tread_counts":{},"tread_velocity":"#, r.tread_shaft.counts);
            num(&mut s, r.tread_shaft.velocity);
            let _ = write!(s, r#","motor_counts":{},"motor_velocity":"#, r.tread_motor.counts);
            num(&mut s, r.tread_motor.velocity);
            let _ = write!(s, r#","tread_edges":{},"motor_edges":{}}}"#, r.tread_shaft.edges, r.tread_motor.edges);
            push(&mut out, "/sensors", t, s);
        }
        let mut s = String::from(r#"{"t":"#);
        num(&mut s, t);
        s.push_str(r#","x":"#);
        arr(&mut s, &tr.x_hat[i]);
        let _ = write!(s, r#","fault":{}}}"#, tr.fault[i]);
        push(&mut out, "/estimate", t, s);
        let mut s = String::from(r#"{"t":"#);
        num(&mut s, t);
        for (name, v) in [("u", &tr.u[i][..]), ("u_feedback", &tr.u_feedback[i][..]), ("u_friction", &tr.u_friction[i][..]), ("x_ref", &tr.x_ref[i][..]), ("u_ref", &tr.u_ref[i][..])] {
            let _ = write!(s, r#","{name}":"#);
            arr(&mut s, v);
        }
        s.push('}');
        push(&mut out, "/command", t, s);
    }
    for e in events {
        let mut s = String::from(r#"{"t":"#);
        num(&mut s, e.t);
        let _ = write!(s, r#","kind":"{}","mode":"{}"}}"#, e.kind.name(), e.mode.name());
        push(&mut out, "/events", e.t, s);
        push(&mut out, "/mode", e.t, format!(r#"{{"t":{:?},"mode":"{}"}}"#, e.t, e.mode.name()));
    }
    let t_end = tr.t.last().copied().unwrap_or(0.0);
    let mut s = String::from(r#"{"t":"#);
    num(&mut s, t_end);
    s.push_str(r#","kind":"end","detail":"#);
    json_string(&mut s, end_detail);
    s.push('}');
    push(&mut out, "/events", t_end, s);
    out
}

/// Writes messages to an MCAP stream, with `metadata` (e.g. the scenario settings) as one
/// metadata record named "switchblade".
///
/// # Errors
/// [`LogError`] from the writer.
pub fn write_messages<W: Write + Seek>(w: W, msgs: &[Message], metadata: &BTreeMap<String, String>) -> Result<W, LogError> {
    let mut writer = mcap::WriteOptions::new().compression(None).profile("").library("switchblade").create(w)?;
    let mut ids = BTreeMap::new();
    for topic in TOPICS {
        let schema_id = writer.add_schema(&topic[1..], "jsonschema", schema(topic).as_bytes())?;
        let channel = writer.add_channel(schema_id, topic, "json", &BTreeMap::new())?;
        ids.insert(topic, channel);
    }
    // Topics beyond TOPICS (e.g. sb-ident's `/setup`) get a channel with a plain object schema.
    for m in msgs {
        if !ids.contains_key(m.topic.as_str()) {
            let schema_id = writer.add_schema(m.topic.trim_start_matches('/'), "jsonschema", br#"{"type":"object"}"#)?;
            let channel = writer.add_channel(schema_id, &m.topic, "json", &BTreeMap::new())?;
            ids.insert(m.topic.as_str(), channel);
        }
    }
    writer.write_metadata(&mcap::records::Metadata { name: "switchblade".into(), metadata: metadata.clone() })?;
    let mut sequence = 0u32;
    for m in msgs {
        let Some(&channel_id) = ids.get(m.topic.as_str()) else { continue };
        sequence += 1;
        let header = mcap::records::MessageHeader { channel_id, sequence, log_time: m.log_time, publish_time: m.log_time };
        writer.write_to_known_channel(&header, m.data.as_bytes())?;
    }
    writer.finish()?;
    Ok(writer.into_inner())
}

/// Writes a run's log to `path`.
///
/// # Errors
/// [`LogError`] for file or encoding errors.
pub fn write_run(path: &Path, run: &Run, end_detail: &str, metadata: &BTreeMap<String, String>) -> Result<usize, LogError> {
    let msgs = messages(run, end_detail);
    let file = BufWriter::new(File::create(path)?);
    let mut file = write_messages(file, &msgs, metadata)?;
    file.flush()?;
    Ok(msgs.len())
}

/// Reads every message of an MCAP file in file order.
///
/// # Errors
/// [`LogError`] for file or decoding errors.
pub fn read_messages(path: &Path) -> Result<Vec<Message>, LogError> {
    let bytes = std::fs::read(path)?;
    let mut out = Vec::new();
    for m in mcap::MessageStream::new(&bytes)? {
        let m = m?;
        out.push(Message {
            topic: m.channel.topic.clone(),
            log_time: m.log_time,
            data: String::from_utf8_lossy(&m.data).into_owned(),
        });
    }
    Ok(out)
}
