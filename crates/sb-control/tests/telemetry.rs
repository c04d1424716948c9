//! The telemetry frame: the CRC is the standard CRC-32 (its published check value), frames
//! round-trip bit for bit (NaN payloads and extreme values included), every single-bit error is
//! caught, and the scanner recovers every intact frame from a stream with garbage, damaged and
//! cut frames in it.
use sb_control::telemetry::{FRAME_LEN, Frame, FrameError, FrameFlags, FrameScanner, crc32};
use sb_model::Mode;

/// xorshift64*: a deterministic source of test patterns.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn f32(&mut self) -> f32 {
        // Any bit pattern: NaNs with payloads, infinities, subnormals.
        f32::from_bits(self.next() as u32)
    }
    fn f32s<const N: usize>(&mut self) -> [f32; N] {
        core::array::from_fn(|_| self.f32())
    }
}

fn random_frame(r: &mut Rng) -> Frame {
    Frame {
        k: r.next() as u32,
        now: r.next(),
        flags: FrameFlags(r.next() as u32),
        tread_edges: r.next() as u16,
        motor_edges: r.next() as u16,
        dropped_edges: r.next() as u16,
        mode: Mode::ALL[(r.next() % 4) as usize],
        gyro: r.f32(),
        accel: r.f32s(),
        tread_counts: r.next() as i32,
        motor_counts: r.next() as i32,
        tread_velocity: r.f32(),
        motor_velocity: r.f32(),
        x_hat: r.f32s(),
        x_ref: r.f32s(),
        u: r.f32s(),
        u_feedback: r.f32s(),
        u_friction: r.f32s(),
        u_ref: r.f32s(),
    }
}

/// Frames compared by their bytes (NaN ≠ NaN as floats, but its bits must survive).
fn same(a: &Frame, b: &Frame) -> bool {
    a.encode() == b.encode()
}

#[test]
fn crc_is_the_standard_crc32() {
    // The check value of CRC-32/ISO-HDLC (the catalogue's "check" over "123456789").
    assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    assert_eq!(crc32(b""), 0);
    // zlib.crc32(b"The quick brown fox jumps over the lazy dog") (also Python's binascii).
    assert_eq!(crc32(b"The quick brown fox jumps over the lazy dog"), 0x414F_A339);
}

#[test]
fn frames_round_trip_bit_for_bit() {
    let mut r = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..2000 {
        let f = random_frame(&mut r);
        let bytes = f.encode();
        assert_eq!(bytes.len(), FRAME_LEN);
        assert_eq!(&bytes[..4], &[b'S', b'B', 1, FRAME_LEN as u8]);
        let back = Frame::decode(&bytes).unwrap();
        assert!(same(&f, &back), "{f:?} -> {back:?}");
        assert_eq!(back.k, f.k);
        assert_eq!(back.now, f.now);
        assert_eq!(back.u[1].to_bits(), f.u[1].to_bits());
    }
}

#[test]
fn every_single_bit_error_is_caught() {
    let mut r = Rng(7);
    let f = random_frame(&mut r);
    let bytes = f.encode();
    for bit in 0..FRAME_LEN * 8 {
        let mut b = bytes;
        b[bit / 8] ^= 1 << (bit % 8);
        assert!(Frame::decode(&b).is_err(), "bit {bit} flipped and still decoded");
    }
    assert_eq!(Frame::decode(&bytes[..FRAME_LEN - 1]), Err(FrameError::Truncated { len: FRAME_LEN - 1 }));
    let mut v2 = bytes;
    v2[2] = 2;
    assert_eq!(Frame::decode(&v2), Err(FrameError::BadVersion(2)));
}

#[test]
fn the_scanner_keeps_every_intact_frame() {
    let mut r = Rng(42);
    let mut stream = Vec::new();
    let mut expected = Vec::new();
    let mut garbage = 0;
    for i in 0..300 {
        let f = random_frame(&mut r);
        let bytes = f.encode();
        match i % 10 {
            // Garbage between frames, with a fake magic in it.
            3 => {
                let junk = [0x53, 0x42, 0x00, 0x17, 0x53];
                stream.extend_from_slice(&junk);
                garbage += junk.len();
                stream.extend_from_slice(&bytes);
                expected.push(f);
            }
            // A damaged frame: one byte changed.
            5 => {
                let mut b = bytes;
                b[(r.next() % FRAME_LEN as u64) as usize] ^= 0x40;
                stream.extend_from_slice(&b);
                garbage += FRAME_LEN;
            }
            // A frame cut short by a dropped link (the rest of it never arrives).
            7 => {
                let cut = 1 + (r.next() % (FRAME_LEN as u64 - 2)) as usize;
                stream.extend_from_slice(&bytes[..cut]);
                garbage += cut;
            }
            _ => {
                stream.extend_from_slice(&bytes);
                expected.push(f);
            }
        }
    }
    let mut scanner = FrameScanner::new(&stream);
    let got: Vec<Frame> = scanner.by_ref().collect();
    assert_eq!(got.len(), expected.len());
    assert!(got.iter().zip(&expected).all(|(a, b)| same(a, b)));
    assert_eq!(scanner.skipped(), garbage);
}
