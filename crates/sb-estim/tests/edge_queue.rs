//! The ISR -> task edge queue: edges arrive in order and give the estimator exactly what direct
//! calls give it; a full queue drops and counts, never silently; and with a real producer thread
//! racing the consumer, every edge is either delivered in order or counted as dropped.
use sb_estim::edge_queue::EdgeQueue;
use sb_estim::{Channel, Edge, EncoderConfig, Levels, LikeEdge, Polarity, VelocityEstimator};

const CYCLE: [(Channel, Polarity); 4] =
    [(Channel::A, Polarity::Rising), (Channel::B, Polarity::Rising), (Channel::A, Polarity::Falling), (Channel::B, Polarity::Falling)];

/// The k-th edge (k ≥ 1) of a forward-turning shaft, `dt` ticks apart.
fn edge(k: u64, dt: u64) -> Edge {
    let (c, p) = CYCLE[((k - 1) % 4) as usize];
    Edge::new(c, p, k * dt)
}

fn estimator() -> LikeEdge<f64> {
    LikeEdge::new(EncoderConfig::new(500, 40_000_000).unwrap(), Levels::default())
}

#[test]
fn queued_edges_give_the_same_readings_as_direct_calls() {
    let mut queue: EdgeQueue<64> = EdgeQueue::new();
    let (mut isr, mut task) = queue.split();
    let (mut direct, mut queued) = (estimator(), estimator());
    let mut k = 1;
    for step in 1..=100u64 {
        let now = step * 400_000;
        // A speed that varies step to step: 5 to 40 edges a step, all fit in 63 slots.
        let dt = 10_000 + 70_000 * (step % 7);
        while k * dt <= now && k * dt > (step - 1) * 400_000 {
            direct.push_edge(edge(k, dt)).ok();
            assert!(isr.push(edge(k, dt)));
            k += 1;
        }
        let d = task.drain_into(&mut queued);
        assert_eq!(d.overflowed, 0);
        assert_eq!(direct.update(now), queued.update(now), "step {step}");
    }
}

#[test]
fn a_full_queue_drops_and_counts_and_recovers() {
    let mut queue: EdgeQueue<16> = EdgeQueue::new();
    assert_eq!(EdgeQueue::<16>::CAPACITY, 15);
    let (mut isr, mut task) = queue.split();
    let mut est = estimator();
    let accepted = (1..=40).filter(|&k| isr.push(edge(k, 1_000))).count();
    assert_eq!(accepted, 15);
    let d = task.drain_into(&mut est);
    assert_eq!((d.edges, d.overflowed), (15, 25));
    assert!(d.faulty());
    // Cleared by the drain; the next steps are clean again.
    assert!(isr.push(edge(41, 1_000)));
    let d = task.drain_into(&mut est);
    assert_eq!((d.edges, d.overflowed), (1, 0));
    assert!(task.is_empty());
}

#[test]
fn a_racing_producer_loses_nothing_uncounted() {
    const EDGES: u64 = 200_000;
    let mut queue: EdgeQueue<128> = EdgeQueue::new();
    let (mut isr, mut task) = queue.split();
    let (delivered, dropped) = std::thread::scope(|s| {
        s.spawn(move || {
            for k in 1..=EDGES {
                isr.push(Edge::new(Channel::A, Polarity::Rising, k));
                if k % 1024 == 0 {
                    std::thread::yield_now();
                }
            }
        });
        // The consumer: a recording "estimator" that checks the order.
        struct Recorder {
            last: u64,
            n: u64,
            config: EncoderConfig,
        }
        impl VelocityEstimator<f64> for Recorder {
            fn push_edge(&mut self, e: Edge) -> Result<(), sb_estim::EdgeError> {
                assert!(e.tick > self.last, "out of order: {} after {}", e.tick, self.last);
                self.last = e.tick;
                self.n += 1;
                Ok(())
            }
            fn update(&mut self, _now: u64) -> sb_estim::EncoderReading<f64> {
                unreachable!()
            }
            fn config(&self) -> &EncoderConfig {
                &self.config
            }
        }
        let mut r = Recorder { last: 0, n: 0, config: EncoderConfig::new(1, 1).unwrap() };
        let mut dropped = 0u64;
        // Until every edge is accounted for: delivered, or counted as dropped (an over-count
        // would end the loop early and fail the assertion below).
        while r.n + dropped < EDGES {
            dropped += u64::from(task.drain_into(&mut r).overflowed);
        }
        (r.n, dropped)
    });
    assert_eq!(delivered + dropped, EDGES, "delivered {delivered}, dropped {dropped}");
    assert!(delivered > 0);
}

/// A timed loop's drain: the ISR runs ahead of the step (edges up to 1.5 periods after `now` are
/// already queued), and `drain_until(now)` still gives the estimator exactly the edges with
/// `tick ≤ now`, so its readings equal direct calls made with that set; the later edges wait.
#[test]
fn drain_until_takes_exactly_the_edges_up_to_now() {
    let mut queue: EdgeQueue<128> = EdgeQueue::new();
    let (mut isr, mut task) = queue.split();
    let (mut direct, mut queued) = (estimator(), estimator());
    let dt = 23_456;
    let (mut pushed, mut delivered) = (1u64, 1u64);
    for step in 1..=60u64 {
        let now = step * 400_000;
        while pushed * dt <= now + 600_000 {
            assert!(isr.push(edge(pushed, dt)));
            pushed += 1;
        }
        while delivered * dt <= now {
            direct.push_edge(edge(delivered, dt)).unwrap();
            delivered += 1;
        }
        let d = task.drain_until(&mut queued, now);
        assert_eq!((d.overflowed, d.rejected), (0, 0));
        let reading = direct.update(now);
        assert_eq!(d.edges, reading.edges, "step {step}");
        // What stays queued is exactly the edges after `now`.
        assert_eq!(task.len() as u64, pushed - delivered, "step {step}");
        assert_eq!(queued.update(now), reading, "step {step}");
    }
}
