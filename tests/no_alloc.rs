//! The firmware path allocates nothing: a counting global allocator sees zero allocations over
//! 1 000 steps of encoder estimators + fusion + gain-scheduled controller (f32 and f64), of the
//! same with the Kalman filter (its correction and prediction), and over the model's projected
//! dynamics.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

#[path = "../benches/common.rs"]
mod common;
use common::{FirmwareLoop, imu};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Counting is on for this thread only: the test harness's other threads (output capture,
    /// timers) allocate on their own schedule.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn firmware_step_and_model_never_allocate() {
    let mut f64_loop = FirmwareLoop::<f64>::new();
    let mut f32_loop = FirmwareLoop::<f32>::new();
    let (s64, s32) = (imu::<f64>(-0.19), imu::<f32>(-0.19));
    let p = switchblade::model::Params::<f64>::switchblade();
    let q = nalgebra::Vector4::new(0.11, -0.3, 1.5, 1.7);
    let qd = nalgebra::Vector4::new(0.02, 0.4, -0.1, 0.3);
    let u = nalgebra::Vector2::new(0.1, -0.2);
    let mut queue: switchblade::estim::edge_queue::EdgeQueue<64> = switchblade::estim::edge_queue::EdgeQueue::new();
    let (mut isr, mut task) = queue.split();
    let mut like_edge = switchblade::estim::LikeEdge::<f32>::new(
        switchblade::estim::EncoderConfig::new(500, 40_000_000).unwrap(),
        switchblade::estim::Levels::default(),
    );
    COUNTING.with(|c| c.set(true));
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut sink = 0.0f64;
    for i in 0..1000u64 {
        f64_loop.push_edges(i % 7);
        f32_loop.push_edges(i % 5);
        sink += f64_loop.step(s64)[0] + f64::from(f32_loop.step(s32)[1]);
        sink += f64_loop.step_kalman(s64)[0] + f64::from(f32_loop.step_kalman(s32)[1]);
        // The ISR -> task edge queue: push (some overflowing) and drain.
        for k in 0..(i % 90) {
            let (channel, polarity) = [
                (switchblade::estim::Channel::A, switchblade::estim::Polarity::Rising),
                (switchblade::estim::Channel::B, switchblade::estim::Polarity::Rising),
                (switchblade::estim::Channel::A, switchblade::estim::Polarity::Falling),
                (switchblade::estim::Channel::B, switchblade::estim::Polarity::Falling),
            ][(k % 4) as usize];
            isr.push(switchblade::estim::Edge::new(channel, polarity, i * 10_000 + k));
        }
        sink += f64::from(task.drain_into(&mut like_edge).overflowed);
        for mode in switchblade::model::Mode::ALL {
            let d = switchblade::model::projected_dynamics(&p, mode, &q, &qd, &u, switchblade::model::friction::FrictionLaw::Coulomb);
            sink += d.map_or(0.0, |d| d.qdd[0]);
        }
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(false));
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "{} allocations in the firmware path", after - before);
}
