//! MCAP logs of a run, readable by any MCAP reader (e.g. Python's `mcap` package).
//!
//! Messages are JSON (`message_encoding = "json"`) with a JSON Schema per channel
//! (`schema encoding = "jsonschema"`), uncompressed. `log_time` is the simulated time in
//! nanoseconds. Channels:
//!
//! | topic | fields | when |
//! |---|---|---|
//! | `/state` | `t` \[s\], `q` (w, φ, α, θ) [m, rad], `qd` [m/s, rad/s], `mode` ("NS", "T", "C", "TC"), `energy` \[J\]; on the floating base `p_S` (x, y) \[m\], the sprocket axis in the edge's frame (q's w is then measured on the edge's run line, on the edge or off it) | every control instant |
//! | `/sensors` | `t`, `gyro` [rad/s], `accel` (x, y) [m/s²], `tread_counts`, `tread_velocity` [rad/s], `motor_counts`, `motor_velocity` [rad/s], `tread_edges`, `motor_edges` | every control instant (modelled sensors) |
//! | `/estimate` | `t`, `x` (φ, α, θ, φ̇, α̇, θ̇), `fault` | every control instant |
//! | `/command` | `t`, `u`, `u_feedback`, `u_friction`, `x_ref`, `u_ref` | every control instant |
//! | `/mode` | `t`, `mode` | at the start and at every mode change |
//! | `/events` | `t`, `kind` ("breakaway", "stick", "reversal", "end"), `mode`, `detail` | at every event and at the end |
//! | `/scene` | `foxglove.SceneUpdate`: the step and the bodies in their frames ([`crate::scene`]) | once, at t = 0 (scenario runs) |
//! | `/tf` | `foxglove.FrameTransforms`: the frames `tread_assembly`, `chassis`, `com` in `world` | every control instant (scenario runs) |
//!
//! [`write_messages`] gives any other topic among the messages its own channel (schema
//! `{"type":"object"}`): sb-ident's excitation logs add `/setup` this way.
//!
//! Non-finite numbers are written as `null` (JSON has no NaN).
//!
//! **Written while the run goes.** [`LogStream`] receives each control instant from the closed
//! loop ([`crate::trace::StepSink`]) and writes it into uncompressed chunks of [`CHUNK_BYTES`];
//! the metadata record and the summary (index) follow at the end. With
//! [`crate::trace::Retention::Latest`] nothing else is kept, so memory stays bounded whatever the
//! duration (a simulated hour: 5.1 MB peak resident against 4.4 MB for 10 s, 388 MB of log). A
//! run killed at any moment leaves every finished chunk: [`read_messages_recovering`] reads the
//! file up to its last complete record and says what it lost ([`Truncation`]), as
//! `mcap recover` does. [`write_run`] writes the same file, byte for byte, after a run.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use sb_model::Mode;

use crate::closed_loop::Run;
use crate::scene::{SCENE_SCHEMA, SCENE_TOPIC, Scene, TF_SCHEMA, TF_TOPIC};
use crate::trace::{EventRecord, Trace};

/// The channels, in the order they are registered.
pub const TOPICS: [&str; 8] = ["/state", "/sensors", "/estimate", "/command", "/mode", "/events", SCENE_TOPIC, TF_TOPIC];

/// A channel's schema name: Foxglove's for the scene channels, else the topic without its slash.
fn schema_name(topic: &str) -> &str {
    match topic {
        SCENE_TOPIC => "foxglove.SceneUpdate",
        TF_TOPIC => "foxglove.FrameTransforms",
        other => other.trim_start_matches('/'),
    }
}

fn schema(topic: &str) -> &'static str {
    match topic {
        SCENE_TOPIC => SCENE_SCHEMA,
        TF_TOPIC => TF_SCHEMA,
        "/state" => r#"{"type":"object","properties":{"t":{"type":"number"},"q":{"type":"array","items":{"type":"number"},"minItems":4,"maxItems":4},"qd":{"type":"array","items":{"type":"number"},"minItems":4,"maxItems":4},"mode":{"type":"string","enum":["NS","T","C","TC"]},"energy":{"type":"number"},"p_S":{"type":"array","items":{"type":"number"},"minItems":2,"maxItems":2}},"required":["t","q","qd","mode","energy"]}"#,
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

/// A number as the logs write it: the shortest round-trip text, `null` when not finite.
pub(crate) fn num(out: &mut String, v: f64) {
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

/// Simulated time \[s\] as log time \[ns\].
pub(crate) fn ns(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

fn push(out: &mut Vec<Message>, topic: &str, t: f64, data: String) {
    out.push(Message { topic: topic.to_owned(), log_time: ns(t), data });
}

/// The messages that open a log: the `/mode` at t = 0 and, with a scene, the `/scene`.
fn start_messages(mode: Mode, scene: Option<&Scene>, out: &mut Vec<Message>) {
    push(out, "/mode", 0.0, mode_json(0.0, mode));
    if let Some(scene) = scene {
        push(out, SCENE_TOPIC, 0.0, scene.scene_update());
    }
}

/// An event's `/events` and `/mode` messages.
fn event_messages(e: &EventRecord, out: &mut Vec<Message>) {
    let mut s = String::from(r#"{"t":"#);
    num(&mut s, e.t);
    let _ = write!(s, r#","kind":"{}","mode":"{}"}}"#, e.kind.name(), e.mode.name());
    push(out, "/events", e.t, s);
    push(out, "/mode", e.t, mode_json(e.t, e.mode));
}

/// A `/mode` message's JSON.
pub(crate) fn mode_json(t: f64, mode: Mode) -> String {
    format!(r#"{{"t":{t:?},"mode":"{}"}}"#, mode.name())
}

/// A `/sensors` message's JSON: the IMU sample and the two encoders' (tread shaft, tread motor)
/// counts, velocities [rad/s] and edges since the previous instant.
pub(crate) fn sensors_json(t: f64, gyro: f64, accel: [f64; 2], counts: [i64; 2], velocity: [f64; 2], edges: [u32; 2]) -> String {
    let mut s = String::from(r#"{"t":"#);
    num(&mut s, t);
    s.push_str(r#","gyro":"#);
    num(&mut s, gyro);
    s.push_str(r#","accel":"#);
    arr(&mut s, &accel);
    let _ = write!(s, r#","tread_counts":{},"tread_velocity":"#, counts[0]);
    num(&mut s, velocity[0]);
    let _ = write!(s, r#","motor_counts":{},"motor_velocity":"#, counts[1]);
    num(&mut s, velocity[1]);
    let _ = write!(s, r#","tread_edges":{},"motor_edges":{}}}"#, edges[0], edges[1]);
    s
}

/// An `/estimate` message's JSON.
pub(crate) fn estimate_json(t: f64, x: &[f64], fault: bool) -> String {
    let mut s = String::from(r#"{"t":"#);
    num(&mut s, t);
    s.push_str(r#","x":"#);
    arr(&mut s, x);
    let _ = write!(s, r#","fault":{fault}}}"#);
    s
}

/// A `/command` message's JSON from u, u_feedback, u_friction, x_ref, u_ref.
pub(crate) fn command_json(t: f64, [u, u_feedback, u_friction, x_ref, u_ref]: [&[f64]; 5]) -> String {
    let mut s = String::from(r#"{"t":"#);
    num(&mut s, t);
    for (name, v) in [("u", u), ("u_feedback", u_feedback), ("u_friction", u_friction), ("x_ref", x_ref), ("u_ref", u_ref)] {
        let _ = write!(s, r#","{name}":"#);
        arr(&mut s, v);
    }
    s.push('}');
    s
}

/// Instant `i` of the trace's arrays: `/state`, `/sensors` (modelled sensors), `/estimate`,
/// `/command`, and with a scene `/tf`.
fn instant_messages(tr: &Trace, i: usize, scene: Option<&Scene>, out: &mut Vec<Message>) {
    let t = tr.t[i];
    let mut s = String::from(r#"{"t":"#);
    num(&mut s, t);
    s.push_str(r#","q":"#);
    arr(&mut s, &tr.q[i]);
    s.push_str(r#","qd":"#);
    arr(&mut s, &tr.qd[i]);
    let _ = write!(s, r#","mode":"{}","energy":"#, tr.mode[i].name());
    num(&mut s, tr.energy[i]);
    if let Some(p) = tr.sprocket.get(i) {
        s.push_str(r#","p_S":"#);
        arr(&mut s, p);
    }
    s.push('}');
    push(out, "/state", t, s);
    if let Some(r) = tr.sensors.get(i) {
        let (ts, tm) = (&r.tread_shaft, &r.tread_motor);
        let s = sensors_json(t, r.imu.gyro, [r.imu.accel_x, r.imu.accel_y], [ts.counts, tm.counts], [ts.velocity, tm.velocity], [ts.edges, tm.edges]);
        push(out, "/sensors", t, s);
    }
    push(out, "/estimate", t, estimate_json(t, &tr.x_hat[i], tr.fault[i]));
    let parts = [&tr.u[i][..], &tr.u_feedback[i][..], &tr.u_friction[i][..], &tr.x_ref[i][..], &tr.u_ref[i][..]];
    push(out, "/command", t, command_json(t, parts));
    if let Some(scene) = scene {
        push(out, TF_TOPIC, t, scene.frame_transforms(t, &tr.q[i], tr.sprocket.get(i)));
    }
}

/// The closing `/events` message: kind "end" with the run's end reason.
fn end_messages(t_end: f64, end_detail: &str, out: &mut Vec<Message>) {
    let mut s = String::from(r#"{"t":"#);
    num(&mut s, t_end);
    s.push_str(r#","kind":"end","detail":"#);
    json_string(&mut s, end_detail);
    s.push('}');
    push(out, "/events", t_end, s);
}

/// The messages of a run, in log-time order (per instant: state, sensors, estimate, command,
/// then mode/events at that time). The same messages as [`LogStream`] writes during the run.
#[must_use]
pub fn messages(run: &Run, end_detail: &str) -> Vec<Message> {
    let tr = &run.trace;
    let mut out = Vec::with_capacity(tr.t.len() * 4 + tr.events.len() * 2 + 4);
    let mut events = tr.events.iter().peekable();
    let scene = run.scene.as_ref();
    if let Some(m) = tr.mode.first() {
        start_messages(*m, scene, &mut out);
    }
    for i in 0..tr.t.len() {
        // Events strictly before this instant come first.
        while let Some(e) = events.next_if(|e| e.t < tr.t[i]) {
            event_messages(e, &mut out);
        }
        instant_messages(tr, i, scene, &mut out);
    }
    for e in events {
        event_messages(e, &mut out);
    }
    end_messages(tr.t.last().copied().unwrap_or(0.0), end_detail, &mut out);
    out
}

/// The MCAP writer settings of every log: uncompressed chunks of `CHUNK_BYTES`, so that a file
/// cut short (a killed run) keeps every finished chunk.
fn writer_options() -> mcap::WriteOptions {
    mcap::WriteOptions::new().compression(None).profile("").library("switchblade").chunk_size(Some(CHUNK_BYTES))
}

/// Size of a log's chunks \[bytes\]: about 10 s of a modelled-sensor run, the most a killed run
/// loses.
pub const CHUNK_BYTES: u64 = 768 * 1024;

/// Writes `m` on its channel with the next sequence number; `false` (nothing written) when its
/// topic has no channel.
fn write_message<W: Write + Seek>(
    writer: &mut mcap::Writer<W>,
    ids: &BTreeMap<String, u16>,
    sequence: &mut u32,
    m: &Message,
) -> Result<bool, LogError> {
    let Some(&channel_id) = ids.get(m.topic.as_str()) else { return Ok(false) };
    *sequence += 1;
    let header = mcap::records::MessageHeader { channel_id, sequence: *sequence, log_time: m.log_time, publish_time: m.log_time };
    writer.write_to_known_channel(&header, m.data.as_bytes())?;
    Ok(true)
}

/// The metadata record "switchblade" after the messages, then the summary and the footer.
fn close<W: Write + Seek>(writer: &mut mcap::Writer<W>, metadata: &BTreeMap<String, String>) -> Result<(), LogError> {
    writer.write_metadata(&mcap::records::Metadata { name: "switchblade".into(), metadata: metadata.clone() })?;
    writer.finish()?;
    Ok(())
}

/// Registers the channels of [`TOPICS`] and returns their ids.
fn add_channels<W: Write + Seek>(writer: &mut mcap::Writer<W>) -> Result<BTreeMap<String, u16>, LogError> {
    let mut ids = BTreeMap::new();
    for topic in TOPICS {
        let schema_id = writer.add_schema(schema_name(topic), "jsonschema", schema(topic).as_bytes())?;
        let channel = writer.add_channel(schema_id, topic, "json", &BTreeMap::new())?;
        ids.insert(topic.to_owned(), channel);
    }
    Ok(ids)
}

/// A log written while the run goes ([`crate::trace::StepSink`]): each instant's messages go
/// to the file as it is recorded, in [`CHUNK_BYTES`] chunks, so memory stays bounded (with
/// [`crate::trace::Retention::Latest`]) and a run killed at any moment leaves every finished
/// chunk readable ([`read_messages_recovering`]). [`LogStream::finish`] writes the remaining
/// events, the end event, the metadata and the summary. The file is byte for byte the one
/// [`write_run`] writes after the run.
pub struct LogStream {
    writer: mcap::Writer<File>,
    scene: Option<Scene>,
    ids: BTreeMap<String, u16>,
    sequence: u32,
    events_written: usize,
    started: bool,
    buffer: Vec<Message>,
    written: usize,
}

impl LogStream {
    /// [`LogStream::create`] when there is a path, with the error said with it; `None` without.
    ///
    /// # Errors
    /// "cannot write PATH: why" when the file cannot be created or written.
    pub fn create_at(path: Option<&Path>, scene: Option<Scene>) -> Result<Option<Self>, String> {
        path.map(|path| Self::create(path, scene).map_err(|e| format!("cannot write {}: {e}", path.display()))).transpose()
    }

    /// Creates the file (and its parent directories) and writes the header and the channels;
    /// with a scene, the run is drawn on `/scene` and `/tf` (the run's [`Run::scene`] must be the
    /// same for [`write_run`] to write the same file).
    ///
    /// # Errors
    /// [`LogError`] when the file cannot be created or written.
    pub fn create(path: &Path, scene: Option<Scene>) -> Result<Self, LogError> {
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent)?;
        }
        let mut writer = writer_options().create(File::create(path)?)?;
        let ids = add_channels(&mut writer)?;
        Ok(Self { writer, scene, ids, sequence: 0, events_written: 0, started: false, buffer: Vec::new(), written: 0 })
    }

    fn flush_buffer(&mut self) -> Result<(), LogError> {
        for m in self.buffer.drain(..) {
            if write_message(&mut self.writer, &self.ids, &mut self.sequence, &m)? {
                self.written += 1;
            }
        }
        Ok(())
    }

    /// Writes the latest instant of `trace` and the events before it.
    ///
    /// # Errors
    /// [`LogError`] from the writer.
    pub fn write_instant(&mut self, trace: &Trace, events: &[EventRecord]) -> Result<(), LogError> {
        let (Some(&t), Some(&mode)) = (trace.t.last(), trace.mode.last()) else { return Ok(()) };
        if !self.started {
            start_messages(mode, self.scene.as_ref(), &mut self.buffer);
            self.started = true;
        }
        for e in events[self.events_written.min(events.len())..].iter().take_while(|e| e.t < t) {
            event_messages(e, &mut self.buffer);
            self.events_written += 1;
        }
        instant_messages(trace, trace.t.len() - 1, self.scene.as_ref(), &mut self.buffer);
        self.flush_buffer()
    }

    /// Writes the events not yet written, the end event, the metadata record "switchblade"
    /// and the summary, and closes the file. Returns the number of messages written.
    ///
    /// # Errors
    /// [`LogError`] from the writer.
    pub fn finish(mut self, trace: &Trace, events: &[EventRecord], end_detail: &str, metadata: &BTreeMap<String, String>) -> Result<usize, LogError> {
        if !self.started {
            if let Some(&m) = trace.mode.first() {
                start_messages(m, self.scene.as_ref(), &mut self.buffer);
            }
        }
        for e in &events[self.events_written.min(events.len())..] {
            event_messages(e, &mut self.buffer);
        }
        end_messages(trace.t.last().copied().unwrap_or(0.0), end_detail, &mut self.buffer);
        self.flush_buffer()?;
        close(&mut self.writer, metadata)?;
        self.writer.into_inner().sync_all()?;
        Ok(self.written)
    }
}

impl crate::trace::StepSink for LogStream {
    fn instant(&mut self, trace: &Trace, events: &[EventRecord]) -> Result<(), String> {
        self.write_instant(trace, events).map_err(|e| e.to_string())
    }
}

/// Writes messages to an MCAP stream, with `metadata` (e.g. the scenario settings) as one
/// metadata record named "switchblade" after them.
///
/// # Errors
/// [`LogError`] from the writer.
pub fn write_messages<W: Write + Seek>(w: W, msgs: &[Message], metadata: &BTreeMap<String, String>) -> Result<W, LogError> {
    let mut writer = writer_options().create(w)?;
    let mut ids = add_channels(&mut writer)?;
    // Topics beyond TOPICS (e.g. sb-ident's `/setup`) get a channel with a plain object schema.
    for m in msgs {
        if !ids.contains_key(m.topic.as_str()) {
            let schema_id = writer.add_schema(m.topic.trim_start_matches('/'), "jsonschema", br#"{"type":"object"}"#)?;
            let channel = writer.add_channel(schema_id, &m.topic, "json", &BTreeMap::new())?;
            ids.insert(m.topic.clone(), channel);
        }
    }
    let mut sequence = 0u32;
    for m in msgs {
        write_message(&mut writer, &ids, &mut sequence, m)?;
    }
    close(&mut writer, metadata)?;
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

/// What a log cut short (a killed run, a robot that lost power) lost: everything after the
/// last complete record, typically the chunk being filled.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Truncation {
    /// Size of the file \[bytes\].
    pub file_bytes: u64,
    /// Bytes up to the end of the last complete record, all of it read \[bytes\].
    pub readable_bytes: u64,
}

impl core::fmt::Display for Truncation {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "truncated log: read the first {} of {} bytes; the last {} bytes (an unfinished chunk, the summary and the footer) are lost",
            self.readable_bytes,
            self.file_bytes,
            self.file_bytes - self.readable_bytes
        )
    }
}

/// The MCAP magic that opens and closes a file.
const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// End of the last complete record of an MCAP file's framing (op u8, length u64 LE, body), or
/// `None` when the file is complete (it ends with the closing magic right after a record).
fn complete_prefix(bytes: &[u8]) -> Option<usize> {
    let mut pos = MAGIC.len();
    loop {
        if bytes.len() - pos == MAGIC.len() && &bytes[pos..] == MAGIC {
            return None;
        }
        let Some(head) = bytes.get(pos..pos + 9) else { return Some(pos) };
        let len = u64::from_le_bytes(head[1..9].try_into().unwrap_or([0xff; 8]));
        match usize::try_from(len).ok().and_then(|l| (pos + 9).checked_add(l)) {
            Some(end) if end <= bytes.len() => pos = end,
            _ => return Some(pos),
        }
    }
}

fn stream_messages(bytes: &[u8], options: enumset::EnumSet<mcap::read::Options>) -> Result<Vec<Message>, LogError> {
    let mut out = Vec::new();
    for m in mcap::MessageStream::new_with_options(bytes, options)? {
        let m = m?;
        out.push(Message { topic: m.channel.topic.clone(), log_time: m.log_time, data: String::from_utf8_lossy(&m.data).into_owned() });
    }
    Ok(out)
}

/// [`read_messages`], recovering a file cut short: the messages of every complete record (all
/// finished chunks), and what was lost. A complete file gives `None` for the truncation.
///
/// # Errors
/// [`LogError`] when the file cannot be read, does not start as an MCAP file, or is corrupt
/// before its end.
///
/// # Example
/// A run's log read back whole, then the same file cut short as a killed run leaves it: every
/// finished chunk's messages come back, with what was lost.
/// ```
/// use sb_sim::log::read_messages_recovering;
/// use sb_sim::scenario::{Kind, Recording, Scenario, simulate_recorded};
/// use sb_sim::trace::Retention;
/// let path = std::env::temp_dir().join(format!("sb-doc-recover-{}.mcap", std::process::id()));
/// let mut s = Scenario::preset(Kind::Balance);
/// s.duration = 30.0;
/// simulate_recorded(&s, &mut |_| {}, Recording { log: Some(&path), retention: Retention::Latest }).unwrap();
/// let (whole, lost) = read_messages_recovering(&path).unwrap();
/// assert!(lost.is_none());
/// let states = |m: &[sb_sim::log::Message]| m.iter().filter(|m| m.topic == "/state").count();
/// assert_eq!(states(&whole), 3001);
/// // Cut the file in the middle of its last chunk.
/// let bytes = std::fs::read(&path).unwrap();
/// std::fs::write(&path, &bytes[..bytes.len() * 3 / 4]).unwrap();
/// let (part, lost) = read_messages_recovering(&path).unwrap();
/// let lost = lost.unwrap();
/// assert!(lost.readable_bytes < lost.file_bytes);
/// assert!(states(&part) > 1000 && states(&part) < 3001, "{}", states(&part));
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn read_messages_recovering(path: &Path) -> Result<(Vec<Message>, Option<Truncation>), LogError> {
    let bytes = std::fs::read(path)?;
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        // Let the reader name the problem.
        return stream_messages(&bytes, enumset::EnumSet::empty()).map(|m| (m, None));
    }
    match complete_prefix(&bytes) {
        None => stream_messages(&bytes, enumset::EnumSet::empty()).map(|m| (m, None)),
        Some(end) => {
            let msgs = stream_messages(&bytes[..end], mcap::read::Options::IgnoreEndMagic.into())?;
            Ok((msgs, Some(Truncation { file_bytes: bytes.len() as u64, readable_bytes: end as u64 })))
        }
    }
}
