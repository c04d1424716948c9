//! A recorded input stream and its replay through the firmware loop, with the text output that
//! the firmware and the host compare.

use core::fmt;

use sb_estim::{Channel, Edge, ImuSample, Polarity};

use crate::{EncoderId, FirmwareLoop, Output};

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

/// What a replay does around each tick.
pub trait Hooks {
    /// Called after step k's edges were delivered, right before `control_step`.
    fn before_step(&mut self, k: usize);
    /// Called with step k's output, right after `control_step`.
    fn after_step(&mut self, k: usize, output: &Output<f32>);
}

/// Counts and a hash of a replay's commands: the last output line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Summary {
    /// Steps replayed.
    pub steps: usize,
    /// Steps with at least one command at ±1.
    pub saturated: u32,
    /// Steps where the controller forced u = 0 or did not engage.
    pub stopped: u32,
    /// Steps with a filter fault flag or a tripped watchdog.
    pub sensor_faults: u32,
    /// Edges rejected by the estimators.
    pub rejected_edges: u32,
    /// FNV-1a (32 bit) over the little-endian bits of every command, in order.
    pub fnv1a: u32,
}

impl Summary {
    const FNV_OFFSET: u32 = 0x811c_9dc5;
    const FNV_PRIME: u32 = 0x0100_0193;

    fn add(&mut self, output: &Output<f32>) {
        let c = &output.command;
        self.steps += 1;
        self.saturated += u32::from(c.faults.saturated.iter().any(|&s| s));
        let engaged = c.u_feedback.iter().any(|v| *v != 0.0) || c.u.iter().any(|v| *v != 0.0);
        self.stopped += u32::from(c.faults.safe_stop() || !engaged);
        self.sensor_faults += u32::from(output.observer.any() || output.watchdog);
        for v in c.u.iter() {
            for b in v.to_bits().to_le_bytes() {
                self.fnv1a = (self.fnv1a ^ u32::from(b)).wrapping_mul(Self::FNV_PRIME);
            }
        }
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "summary steps={} saturated={} stopped={} sensor_faults={} rejected_edges={} fnv1a={:08x}",
            self.steps, self.saturated, self.stopped, self.sensor_faults, self.rejected_edges, self.fnv1a
        )
    }
}

/// The output line of step k: index and the two commands as f32 bit patterns,
/// `"{k:4} {u1:08x} {u2:08x}"` (no newline).
///
/// # Errors
/// Whatever the writer returns.
pub fn write_step_line(w: &mut impl fmt::Write, k: usize, output: &Output<f32>) -> fmt::Result {
    let u = &output.command.u;
    write!(w, "{k:4} {:08x} {:08x}", u[0].to_bits(), u[1].to_bits())
}

/// Replays the first `steps` steps of `stream` (all if fewer) through `fw`: for each step the
/// edges up to its tick go to [`FirmwareLoop::on_edge`] in capture order, as the interrupt would
/// deliver them, then [`FirmwareLoop::control_step`] runs with the step's IMU sample.
pub fn replay(fw: &mut FirmwareLoop<f32>, stream: &Stream, steps: usize, hooks: &mut impl Hooks) -> Summary {
    let mut summary = Summary {
        steps: 0,
        saturated: 0,
        stopped: 0,
        sensor_faults: 0,
        rejected_edges: 0,
        fnv1a: Summary::FNV_OFFSET,
    };
    let mut next_edge = 0usize;
    let mut now = 0u64;
    for (k, step) in stream.steps.iter().take(steps).enumerate() {
        let end = (step.edges_end as usize).min(stream.edges.len());
        for e in stream.edges.get(next_edge..end).unwrap_or(&[]) {
            fw.on_edge(e.encoder, e.edge());
        }
        next_edge = next_edge.max(end);
        hooks.before_step(k);
        let output = fw.control_step(step.imu, now);
        hooks.after_step(k, &output);
        summary.add(&output);
        now += stream.ticks_per_step;
    }
    summary.rejected_edges = fw.rejected_edges();
    summary
}
