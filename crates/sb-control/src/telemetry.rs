//! The telemetry frame: one fixed-size binary record per control step, sent by the firmware
//! (a UART, a radio, a USB endpoint) and turned back into a log on the host (issue 17).
//!
//! `no_std`, no allocation, no floating-point arithmetic: [`Frame::encode`] writes
//! [`FRAME_LEN`] bytes into an array, [`Frame::decode`] checks and reads them back, and
//! [`FrameScanner`] finds frames in a captured byte stream, skipping garbage and damaged frames
//! (a link that drops or flips bytes loses those frames only, and says how many bytes it
//! skipped).
//!
//! # Layout (version 1, little-endian, 144 bytes)
//!
//! | offset | bytes | field | units |
//! |---|---|---|---|
//! | 0 | 2 | magic `b"SB"` | |
//! | 2 | 1 | version, [`FRAME_VERSION`] | |
//! | 3 | 1 | length, [`FRAME_LEN`] | bytes |
//! | 4 | 4 | `k`: step index (u32) | |
//! | 8 | 8 | `now`: the step's sampling instant (u64) | capture-clock ticks |
//! | 16 | 4 | `flags` ([`FrameFlags`], u32) | |
//! | 20 | 2 + 2 | tread-shaft, tread-motor edges taken this step (u16 each, saturating) | |
//! | 24 | 2 | edges the capture queues dropped this step (u16, saturating) | |
//! | 26 | 1 | the rate rows the filter used, as a [`Mode`] (0 NS, 1 T, 2 C, 3 TC) | |
//! | 27 | 1 | reserved, 0 | |
//! | 28 | 12 | IMU sample: gyro, accel x, accel y (f32) | rad/s, m/s² |
//! | 40 | 4 + 4 | tread-shaft, tread-motor counts (i32, 4× resolution, wrapping) | counts |
//! | 48 | 4 + 4 | tread-shaft, tread-motor velocity (f32) | rad/s |
//! | 56 | 24 | x̂ = (φ, α, θ, φ̇, α̇, θ̇) (f32) | rad, rad/s |
//! | 80 | 24 | x* (f32) | rad, rad/s |
//! | 104 | 8 | u sent (f32 × 2) | − |
//! | 112 | 8 | u_feedback = K x̄ (f32 × 2) | − |
//! | 120 | 8 | u_friction, eq (20) (f32 × 2) | − |
//! | 128 | 8 | u* (f32 × 2) | − |
//! | 136 | 4 | reserved, 0 | |
//! | 140 | 4 | CRC-32 (IEEE 802.3, the one of zlib and Ethernet) of bytes 0..140 | |
//!
//! Floats are their IEEE-754 bit patterns, so a frame carries the firmware's numbers exactly
//! (NaN included). At 100 Hz a frame stream is 14.4 kB/s: a UART at 230 400 baud or faster.
//!
//! # Example
//! ```
//! use sb_control::telemetry::{FRAME_LEN, Frame, FrameFlags, FrameScanner};
//! let frame = Frame { k: 7, now: 2_800_000, flags: FrameFlags::SAFE, ..Frame::default() };
//! let bytes = frame.encode();
//! assert_eq!(Frame::decode(&bytes), Ok(frame));
//! // A captured stream: garbage, the frame, a frame with a flipped bit, the frame again.
//! let mut stream = vec![0x55, 0xAA];
//! stream.extend_from_slice(&bytes);
//! let mut damaged = bytes;
//! damaged[60] ^= 0x10;
//! stream.extend_from_slice(&damaged);
//! stream.extend_from_slice(&bytes);
//! let mut scanner = FrameScanner::new(&stream);
//! let frames: Vec<Frame> = scanner.by_ref().collect();
//! assert_eq!(frames, vec![frame, frame]);
//! assert_eq!(scanner.skipped(), 2 + FRAME_LEN);
//! ```

use sb_model::Mode;

/// Bytes of one frame.
pub const FRAME_LEN: usize = 144;
/// The layout version this module writes and reads.
pub const FRAME_VERSION: u8 = 1;
/// The first two bytes of every frame.
pub const FRAME_MAGIC: [u8; 2] = *b"SB";
/// Offset of the CRC (the bytes before it are covered).
const CRC_AT: usize = FRAME_LEN - 4;

/// The step's status bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct FrameFlags(pub u32);

impl FrameFlags {
    /// The command sent was the safe u = 0.
    pub const SAFE: Self = Self(1 << 0);
    /// u₁ was saturated at ±1.
    pub const SATURATED_U1: Self = Self(1 << 1);
    /// u₂ was saturated at ±1.
    pub const SATURATED_U2: Self = Self(1 << 2);
    /// The filter has not had a good measurement yet.
    pub const NOT_INITIALISED: Self = Self(1 << 3);
    /// A measurement row was NaN or infinite and was replaced by the prediction.
    pub const MISSING_MEASUREMENT: Self = Self(1 << 4);
    /// Rows have been missing for too long (the filter's own limit).
    pub const MEASUREMENT_LOST: Self = Self(1 << 5);
    /// The reference was not finite.
    pub const NON_FINITE_REFERENCE: Self = Self(1 << 6);
    /// The estimate diverged and the filter was reset.
    pub const DIVERGED: Self = Self(1 << 7);
    /// An encoder watchdog tripped: no edges while its motor was driven (latched).
    pub const ENCODER_WATCHDOG: Self = Self(1 << 8);
    /// No new IMU sample for longer than the IMU timeout (latched).
    pub const IMU_TIMEOUT: Self = Self(1 << 9);
    /// A control step overran its period (latched).
    pub const DEADLINE_OVERRUN: Self = Self(1 << 10);
    /// A capture queue dropped an edge (latched: the count is wrong from then on).
    pub const EDGE_OVERFLOW: Self = Self(1 << 11);
    /// An estimator rejected an edge this step.
    pub const EDGE_REJECTED: Self = Self(1 << 12);
    /// The tread stiction detector says stuck.
    pub const TREAD_STUCK: Self = Self(1 << 13);
    /// The chassis stiction detector says stuck.
    pub const CHASSIS_STUCK: Self = Self(1 << 14);
    /// This step had no new IMU sample.
    pub const IMU_STALE: Self = Self(1 << 15);

    /// Every flag, with its name, in bit order.
    pub const NAMED: [(Self, &'static str); 16] = [
        (Self::SAFE, "safe"),
        (Self::SATURATED_U1, "saturated_u1"),
        (Self::SATURATED_U2, "saturated_u2"),
        (Self::NOT_INITIALISED, "not_initialised"),
        (Self::MISSING_MEASUREMENT, "missing_measurement"),
        (Self::MEASUREMENT_LOST, "measurement_lost"),
        (Self::NON_FINITE_REFERENCE, "non_finite_reference"),
        (Self::DIVERGED, "diverged"),
        (Self::ENCODER_WATCHDOG, "encoder_watchdog"),
        (Self::IMU_TIMEOUT, "imu_timeout"),
        (Self::DEADLINE_OVERRUN, "deadline_overrun"),
        (Self::EDGE_OVERFLOW, "edge_overflow"),
        (Self::EDGE_REJECTED, "edge_rejected"),
        (Self::TREAD_STUCK, "tread_stuck"),
        (Self::CHASSIS_STUCK, "chassis_stuck"),
        (Self::IMU_STALE, "imu_stale"),
    ];

    /// Whether every bit of `other` is set.
    #[must_use]
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// `self` with `other`'s bits set when `on`.
    #[must_use]
    pub const fn with(self, other: Self, on: bool) -> Self {
        if on { Self(self.0 | other.0) } else { self }
    }

    /// Whether a sensor or timing fault is flagged (anything but `SAFE`, saturation, the
    /// stiction detectors and a stale IMU sample, which are states, not faults).
    #[must_use]
    pub const fn fault(self) -> bool {
        let states = Self::SAFE.0 | Self::SATURATED_U1.0 | Self::SATURATED_U2.0 | Self::TREAD_STUCK.0 | Self::CHASSIS_STUCK.0 | Self::IMU_STALE.0;
        self.0 & !states != 0
    }
}

/// One control step as the firmware reports it. Every number is what the loop used, in f32.
/// (`Default`: zeros, no flags, mode NS.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Step index since start-up.
    pub k: u32,
    /// The step's sampling instant \[capture-clock ticks\].
    pub now: u64,
    /// Status bits.
    pub flags: FrameFlags,
    /// Tread-shaft edges taken this step.
    pub tread_edges: u16,
    /// Tread-motor edges taken this step.
    pub motor_edges: u16,
    /// Edges the capture queues dropped this step.
    pub dropped_edges: u16,
    /// The rate rows the filter used, as a mode (NS: both rates measured).
    pub mode: Mode,
    /// Gyro rate \[rad/s\].
    pub gyro: f32,
    /// Accelerometer (x, y) \[m/s²\].
    pub accel: [f32; 2],
    /// Tread-shaft position \[counts\].
    pub tread_counts: i32,
    /// Tread-motor position \[counts\].
    pub motor_counts: i32,
    /// Tread-shaft velocity estimate \[rad/s\].
    pub tread_velocity: f32,
    /// Tread-motor velocity estimate \[rad/s\].
    pub motor_velocity: f32,
    /// The filter's estimate x̂ = (φ, α, θ, φ̇, α̇, θ̇) [rad, rad/s].
    pub x_hat: [f32; 6],
    /// The reference state x* [rad, rad/s].
    pub x_ref: [f32; 6],
    /// The command sent.
    pub u: [f32; 2],
    /// Its feedback part K x̄.
    pub u_feedback: [f32; 2],
    /// Its friction compensation (eq 20).
    pub u_friction: [f32; 2],
    /// The feedforward u*.
    pub u_ref: [f32; 2],
}

impl Default for Frame {
    fn default() -> Self {
        Self {
            k: 0,
            now: 0,
            flags: FrameFlags::default(),
            tread_edges: 0,
            motor_edges: 0,
            dropped_edges: 0,
            mode: Mode::NoSlip,
            gyro: 0.0,
            accel: [0.0; 2],
            tread_counts: 0,
            motor_counts: 0,
            tread_velocity: 0.0,
            motor_velocity: 0.0,
            x_hat: [0.0; 6],
            x_ref: [0.0; 6],
            u: [0.0; 2],
            u_feedback: [0.0; 2],
            u_friction: [0.0; 2],
            u_ref: [0.0; 2],
        }
    }
}

/// Why bytes are not a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// Fewer than [`FRAME_LEN`] bytes.
    Truncated {
        /// Bytes available.
        len: usize,
    },
    /// The first two bytes are not [`FRAME_MAGIC`].
    BadMagic,
    /// A layout version this build does not read.
    BadVersion(u8),
    /// The length byte is not [`FRAME_LEN`].
    BadLength(u8),
    /// The CRC does not match the bytes (a damaged frame).
    BadCrc {
        /// CRC of the bytes received.
        computed: u32,
        /// CRC the frame carries.
        stored: u32,
    },
    /// The mode byte is not 0..=3.
    BadMode(u8),
}

impl core::fmt::Display for FrameError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Truncated { len } => write!(f, "telemetry frame truncated: {len} of {FRAME_LEN} bytes"),
            Self::BadMagic => write!(f, "not a telemetry frame (magic is not \"SB\")"),
            Self::BadVersion(v) => write!(f, "telemetry frame version {v} (this build reads {FRAME_VERSION})"),
            Self::BadLength(n) => write!(f, "telemetry frame length byte {n} (expected {FRAME_LEN})"),
            Self::BadCrc { computed, stored } => {
                write!(f, "telemetry frame damaged: CRC-32 {computed:08x}, frame says {stored:08x}")
            }
            Self::BadMode(m) => write!(f, "telemetry frame mode byte {m} (expected 0..=3)"),
        }
    }
}

impl core::error::Error for FrameError {}

/// CRC-32/ISO-HDLC (reflected, polynomial 0x04C11DB7, init and final XOR 0xFFFFFFFF): zlib's
/// `crc32`, Ethernet's FCS. Four bits at a time from a 16-entry table (64 bytes of `.rodata`).
#[must_use]
pub fn crc32(bytes: &[u8]) -> u32 {
    const TABLE: [u32; 16] = {
        let mut t = [0u32; 16];
        let mut i = 0;
        while i < 16 {
            let mut c = i as u32;
            let mut b = 0;
            while b < 4 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
                b += 1;
            }
            t[i] = c;
            i += 1;
        }
        t
    };
    let mut crc = !0u32;
    for &byte in bytes {
        crc ^= u32::from(byte);
        crc = TABLE[(crc & 15) as usize] ^ (crc >> 4);
        crc = TABLE[(crc & 15) as usize] ^ (crc >> 4);
    }
    !crc
}

fn mode_index(mode: Mode) -> u8 {
    match mode {
        Mode::NoSlip => 0,
        Mode::Tread => 1,
        Mode::Chassis => 2,
        Mode::TreadChassis => 3,
    }
}

/// A little-endian writer over the frame's bytes.
struct Put<'a> {
    buf: &'a mut [u8; FRAME_LEN],
    at: usize,
}

impl Put<'_> {
    fn bytes<const N: usize>(&mut self, b: [u8; N]) {
        self.buf[self.at..self.at + N].copy_from_slice(&b);
        self.at += N;
    }
    fn f32s<const N: usize>(&mut self, v: &[f32; N]) {
        for x in v {
            self.bytes(x.to_bits().to_le_bytes());
        }
    }
}

/// A little-endian reader over the frame's bytes.
struct Get<'a> {
    buf: &'a [u8],
    at: usize,
}

impl Get<'_> {
    fn bytes<const N: usize>(&mut self) -> [u8; N] {
        let mut b = [0u8; N];
        b.copy_from_slice(&self.buf[self.at..self.at + N]);
        self.at += N;
        b
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.bytes())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.bytes())
    }
    fn f32(&mut self) -> f32 {
        f32::from_bits(self.u32())
    }
    fn f32s<const N: usize>(&mut self) -> [f32; N] {
        core::array::from_fn(|_| self.f32())
    }
}

impl Frame {
    /// The frame's bytes, CRC included.
    #[must_use]
    pub fn encode(&self) -> [u8; FRAME_LEN] {
        let mut buf = [0u8; FRAME_LEN];
        let mut p = Put { buf: &mut buf, at: 0 };
        p.bytes(FRAME_MAGIC);
        p.bytes([FRAME_VERSION, FRAME_LEN as u8]);
        p.bytes(self.k.to_le_bytes());
        p.bytes(self.now.to_le_bytes());
        p.bytes(self.flags.0.to_le_bytes());
        p.bytes(self.tread_edges.to_le_bytes());
        p.bytes(self.motor_edges.to_le_bytes());
        p.bytes(self.dropped_edges.to_le_bytes());
        p.bytes([mode_index(self.mode), 0]);
        p.f32s(&[self.gyro, self.accel[0], self.accel[1]]);
        p.bytes(self.tread_counts.to_le_bytes());
        p.bytes(self.motor_counts.to_le_bytes());
        p.f32s(&[self.tread_velocity, self.motor_velocity]);
        p.f32s(&self.x_hat);
        p.f32s(&self.x_ref);
        p.f32s(&self.u);
        p.f32s(&self.u_feedback);
        p.f32s(&self.u_friction);
        p.f32s(&self.u_ref);
        debug_assert_eq!(p.at, CRC_AT - 4);
        let crc = crc32(&buf[..CRC_AT]);
        buf[CRC_AT..].copy_from_slice(&crc.to_le_bytes());
        buf
    }

    /// Reads a frame from the first [`FRAME_LEN`] bytes of `bytes`.
    ///
    /// # Errors
    /// [`FrameError`]: too short, wrong magic, version or length byte, a CRC mismatch (checked
    /// before any field is read), a mode byte out of range.
    pub fn decode(bytes: &[u8]) -> Result<Self, FrameError> {
        let Some(buf) = bytes.get(..FRAME_LEN) else { return Err(FrameError::Truncated { len: bytes.len() }) };
        if buf[..2] != FRAME_MAGIC {
            return Err(FrameError::BadMagic);
        }
        if buf[2] != FRAME_VERSION {
            return Err(FrameError::BadVersion(buf[2]));
        }
        if usize::from(buf[3]) != FRAME_LEN {
            return Err(FrameError::BadLength(buf[3]));
        }
        let computed = crc32(&buf[..CRC_AT]);
        let stored = u32::from_le_bytes([buf[CRC_AT], buf[CRC_AT + 1], buf[CRC_AT + 2], buf[CRC_AT + 3]]);
        if computed != stored {
            return Err(FrameError::BadCrc { computed, stored });
        }
        let mode = match buf[26] {
            0 => Mode::NoSlip,
            1 => Mode::Tread,
            2 => Mode::Chassis,
            3 => Mode::TreadChassis,
            m => return Err(FrameError::BadMode(m)),
        };
        let mut g = Get { buf, at: 4 };
        let k = g.u32();
        let now = u64::from_le_bytes(g.bytes());
        let flags = FrameFlags(g.u32());
        let (tread_edges, motor_edges, dropped_edges) = (g.u16(), g.u16(), g.u16());
        g.at = 28;
        let [gyro, ax, ay] = g.f32s();
        let tread_counts = g.u32() as i32;
        let motor_counts = g.u32() as i32;
        let [tread_velocity, motor_velocity] = g.f32s();
        Ok(Self {
            k,
            now,
            flags,
            tread_edges,
            motor_edges,
            dropped_edges,
            mode,
            gyro,
            accel: [ax, ay],
            tread_counts,
            motor_counts,
            tread_velocity,
            motor_velocity,
            x_hat: g.f32s(),
            x_ref: g.f32s(),
            u: g.f32s(),
            u_feedback: g.f32s(),
            u_friction: g.f32s(),
            u_ref: g.f32s(),
        })
    }
}

/// The frames of a captured byte stream, in order. Where the bytes at the cursor are not a good
/// frame (garbage, a damaged or cut frame), the scanner moves to the next `b"SB"` and counts the
/// bytes it passed over ([`FrameScanner::skipped`]).
#[derive(Clone, Debug)]
pub struct FrameScanner<'a> {
    bytes: &'a [u8],
    at: usize,
    skipped: usize,
    rejected: usize,
}

impl<'a> FrameScanner<'a> {
    /// A scanner at the start of `bytes`.
    #[must_use]
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0, skipped: 0, rejected: 0 }
    }

    /// Bytes passed over so far that were not part of a good frame.
    #[must_use]
    pub fn skipped(&self) -> usize {
        self.skipped
    }

    /// Candidate frames (a magic with a full frame after it) rejected so far.
    #[must_use]
    pub fn rejected(&self) -> usize {
        self.rejected
    }
}

impl Iterator for FrameScanner<'_> {
    type Item = Frame;

    fn next(&mut self) -> Option<Frame> {
        while self.at < self.bytes.len() {
            let rest = &self.bytes[self.at..];
            if rest.len() >= FRAME_LEN && rest[..2] == FRAME_MAGIC {
                if let Ok(frame) = Frame::decode(rest) {
                    self.at += FRAME_LEN;
                    return Some(frame);
                }
                self.rejected += 1;
            } else if rest.len() < FRAME_LEN {
                // A cut frame or trailing garbage at the end of the capture.
                self.skipped += rest.len();
                self.at = self.bytes.len();
                return None;
            }
            // Resynchronise on the next magic after this byte.
            let next = rest[1..].windows(2).position(|w| w == FRAME_MAGIC).map_or(rest.len(), |i| i + 1);
            self.skipped += next;
            self.at += next;
        }
        None
    }
}
