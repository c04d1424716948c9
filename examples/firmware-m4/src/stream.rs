//! A recorded input stream and its replay through the firmware loop, with the text output that
//! the firmware and the host compare.

use sb_estim::edge_queue::EdgeQueue;
use sb_estim::{Channel, Edge, ImuSample, Polarity};

use crate::{CaptureQueues, EncoderId, FirmwareLoop, Output};

/// One recorded encoder edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StreamEdge {
    /// Capture time [ticks of the 40 MHz capture clock].
    pub tick: u64,
    /// Which encoder.
    pub encoder: EncoderId,
    /// Edge kind, [`Edge::kind_index`]: A↑ = 0, B↑ = 1, A↓ = 2, B↓ = 3.
    pub kind: u8,
}

impl StreamEdge {
    /// A recorded edge (`const`, for the generated tables).
    #[must_use]
    pub const fn new(encoder: EncoderId, kind: u8, tick: u64) -> Self {
        Self { tick, encoder, kind }
    }

    /// The edge as the capture unit reports it.
    #[must_use]
    pub const fn edge(&self) -> Edge {
        let (channel, polarity) = match self.kind & 3 {
            0 => (Channel::A, Polarity::Rising),
            1 => (Channel::B, Polarity::Rising),
            2 => (Channel::A, Polarity::Falling),
            _ => (Channel::B, Polarity::Falling),
        };
        Edge::new(channel, polarity, self.tick)
    }
}

/// One recorded control period: the edges captured up to its tick and its IMU sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StreamStep {
    /// One past the index of this step's last edge in [`Stream::edges`] (edges with ticks ≤ this
    /// step's tick and after the previous step's).
    pub edges_end: u32,
    /// The IMU sample read at this step's tick.
    pub imu: ImuSample<f32>,
}

/// A recorded input stream: step k is at tick k·`ticks_per_step`.
#[derive(Clone, Copy, Debug)]
pub struct Stream {
    /// Every edge of both encoders in capture order.
    pub edges: &'static [StreamEdge],
    /// One entry per control period.
    pub steps: &'static [StreamStep],
    /// Capture-clock ticks per control period (400 000: 10 ms at 40 MHz).
    pub ticks_per_step: u64,
}

/// Capture-clock ticks by which the control step's sampling instant precedes its timer tick:
/// 4000 ticks of the 40 MHz capture clock, 100 µs. An edge captured up to the sampling instant
/// has left its interrupt by the time the step drains the queues (the edge ISR takes ~1 µs),
/// so the step's reading does not depend on the interrupts' timing.
pub const SAMPLE_GUARD_TICKS: u64 = 4000;

/// Capacity of each capture queue (slots; one fewer edges). 10 ms of the fastest shaft in the
/// recorded stream plus the guard fit many times over; `examples/firmware-m4/README.md` gives
/// the sizing for a climb.
pub const QUEUE_SLOTS: usize = 128;

/// What a replay does around each tick.
pub trait Hooks {
    /// Called with step k's output and its sampling instant, right after `control_step`.
    fn after_step(&mut self, k: usize, now: u64, output: &Output<f32>);
}

/// Counts and a hash of a run's commands: the summary line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Summary {
    /// Steps run.
    pub steps: u32,
    /// Steps with at least one command at ±1.
    pub saturated: u32,
    /// Steps where the controller forced u = 0 or did not engage.
    pub stopped: u32,
    /// Steps with a filter fault flag or a latched fault.
    pub sensor_faults: u32,
    /// Edges rejected by the estimators.
    pub rejected_edges: u32,
    /// FNV-1a (32 bit) over the little-endian bits of every command, in order.
    pub fnv1a: u32,
}

impl Default for Summary {
    fn default() -> Self {
        Self { steps: 0, saturated: 0, stopped: 0, sensor_faults: 0, rejected_edges: 0, fnv1a: Self::FNV_OFFSET }
    }
}

impl Summary {
    const FNV_OFFSET: u32 = 0x811c_9dc5;
    const FNV_PRIME: u32 = 0x0100_0193;

    /// Adds one step's output.
    pub fn add(&mut self, output: &Output<f32>) {
        let c = &output.command;
        self.steps += 1;
        self.saturated += u32::from(c.faults.saturated.iter().any(|&s| s));
        let engaged = c.u_feedback.iter().any(|v| *v != 0.0) || c.u.iter().any(|v| *v != 0.0);
        self.stopped += u32::from(c.faults.safe_stop() || !engaged);
        self.sensor_faults += u32::from(output.observer.any() || output.latched());
        for v in c.u.iter() {
            for b in v.to_bits().to_le_bytes() {
                self.fnv1a = (self.fnv1a ^ u32::from(b)).wrapping_mul(Self::FNV_PRIME);
            }
        }
    }

    /// The summary line (no newline), written without `core::fmt` so that the firmware image
    /// carries no formatting machinery:
    /// `summary steps=… saturated=… stopped=… sensor_faults=… rejected_edges=… fnv1a=<8 hex>`.
    pub fn write(&self, line: &mut Line) {
        line.text("summary steps=");
        line.dec(self.steps);
        line.text(" saturated=");
        line.dec(self.saturated);
        line.text(" stopped=");
        line.dec(self.stopped);
        line.text(" sensor_faults=");
        line.dec(self.sensor_faults);
        line.text(" rejected_edges=");
        line.dec(self.rejected_edges);
        line.text(" fnv1a=");
        line.hex(self.fnv1a);
    }
}

/// A fixed buffer of one text line, with decimal and hex integers (no `core::fmt`). Bytes past
/// its capacity are dropped and counted in [`Line::overflowed`].
pub struct Line {
    buf: [u8; 256],
    len: usize,
    overflowed: usize,
}

impl Default for Line {
    fn default() -> Self {
        Self { buf: [0; 256], len: 0, overflowed: 0 }
    }
}

impl Line {
    /// Appends raw bytes. (Never inlined: the image writes two lines, and inlining this loop at
    /// every call unrolls each string into byte stores, ~3 KB of `.text`.)
    #[inline(never)]
    pub fn bytes(&mut self, b: &[u8]) {
        for &c in b {
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = c;
                self.len += 1;
            } else {
                self.overflowed += 1;
            }
        }
    }
    /// Appends text.
    pub fn text(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
    /// Appends `v` in decimal.
    #[inline(never)]
    pub fn dec(&mut self, v: u32) {
        let mut digits = [0u8; 10];
        let (mut v, mut n) = (v, 0);
        loop {
            digits[n] = b'0' + (v % 10) as u8;
            n += 1;
            v /= 10;
            if v == 0 {
                break;
            }
        }
        digits[..n].reverse();
        self.bytes(&digits[..n]);
    }
    /// Appends `v` as eight lower-case hex digits.
    #[inline(never)]
    pub fn hex(&mut self, v: u32) {
        let digits: [u8; 8] = core::array::from_fn(|i| b"0123456789abcdef"[((v >> (28 - 4 * i)) & 15) as usize]);
        self.bytes(&digits);
    }
    /// The line so far.
    #[must_use]
    pub fn as_bytes(&self) -> &[u8] {
        &self.buf[..self.len]
    }
    /// Bytes that did not fit.
    #[must_use]
    pub fn overflowed(&self) -> usize {
        self.overflowed
    }
}

/// Replays the first `steps` steps of `stream` (all if fewer) through `fw` the way the
/// interrupts deliver them on the robot: before step k's tick the capture ISR has queued every
/// edge captured up to the tick (the sampling instant k·`ticks_per_step` plus
/// [`SAMPLE_GUARD_TICKS`]), then [`FirmwareLoop::control_step`] takes those up to the sampling
/// instant and leaves the rest queued. The firmware image runs the same steps from timer
/// interrupts (`src/main.rs`); this is its host twin, and the commands agree bit for bit.
pub fn replay(fw: &mut FirmwareLoop<f32>, stream: &Stream, steps: usize, hooks: &mut impl Hooks) -> Summary {
    let mut tread_queue: EdgeQueue<QUEUE_SLOTS> = EdgeQueue::new();
    let mut motor_queue: EdgeQueue<QUEUE_SLOTS> = EdgeQueue::new();
    let (mut tread_isr, tread_task) = tread_queue.split();
    let (mut motor_isr, motor_task) = motor_queue.split();
    let mut queues = CaptureQueues { tread_shaft: tread_task, tread_motor: motor_task };
    let mut summary = Summary::default();
    let mut next_edge = 0usize;
    for (k, step) in stream.steps.iter().take(steps).enumerate() {
        let now = k as u64 * stream.ticks_per_step;
        while let Some(e) = stream.edges.get(next_edge).filter(|e| e.tick <= now + SAMPLE_GUARD_TICKS) {
            match e.encoder {
                EncoderId::TreadShaft => tread_isr.push(e.edge()),
                EncoderId::TreadMotor => motor_isr.push(e.edge()),
            };
            next_edge += 1;
        }
        let output = fw.control_step(&mut queues, Some(step.imu), now);
        hooks.after_step(k, now, &output);
        summary.add(&output);
    }
    summary.rejected_edges = fw.rejected_edges();
    summary
}
