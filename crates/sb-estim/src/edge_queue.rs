//! Encoder edges from the capture interrupt to the control step (issue 17): a lock-free
//! single-producer single-consumer queue (heapless's `spsc::Queue`), with every edge it had to
//! drop counted and reported, never lost silently.
//!
//! The estimators are not interrupt-safe by themselves ([`VelocityEstimator::push_edge`] and
//! `update` take `&mut self`). The split that makes them safe without a critical section:
//!
//! | context | holds | calls | cost |
//! |---|---|---|---|
//! | edge-capture ISR (any priority) | [`EdgeProducer`] | [`EdgeProducer::push`] with the captured tick | O(1): one store, one atomic index (and one atomic add when full) |
//! | 100 Hz control task | [`EdgeConsumer`] and the estimator | [`EdgeConsumer::drain_into`], then `update(now)` | O(edges queued) |
//!
//! Only the ISR writes the queue's tail and only the task its head, so neither waits for the
//! other and neither masks interrupts. The overflow counter takes atomic read-modify-writes
//! (`fetch_add`, `swap`), which ARMv7-M (the Cortex-M4F) has. An edge pushed while the task drains is either taken in
//! this drain or left for the next one (it arrived after `now`'s sample, so that is correct).
//!
//! **Overflow.** A queue of `N` slots holds `N − 1` edges. When it is full, [`EdgeProducer::push`]
//! drops the new edge and counts it; the next [`EdgeConsumer::drain_into`] returns the count
//! ([`Drained::overflowed`]) and clears it. A dropped edge is a lost count and a wrong period, so
//! the caller must treat that step's reading as faulty (flag it, fall back to the safe
//! command). Size `N` for the fastest shaft between two drains: a 5000-line encoder ×4 at
//! 20 rad/s gives ≈ 640 edges in 10 ms.
//!
//! # Example
//! ```
//! use sb_estim::edge_queue::EdgeQueue;
//! use sb_estim::{Channel, Edge, EncoderConfig, Levels, LikeEdge, Polarity, VelocityEstimator};
//! let mut queue: EdgeQueue<8> = EdgeQueue::new();
//! let (mut isr, mut task) = queue.split();
//! let mut est = LikeEdge::<f32>::new(EncoderConfig::new(500, 40_000_000).unwrap(), Levels::default());
//! // In the capture interrupt:
//! assert!(isr.push(Edge::new(Channel::A, Polarity::Rising, 1_000)));
//! assert!(isr.push(Edge::new(Channel::B, Polarity::Rising, 2_000)));
//! // In the control step:
//! let drained = task.drain_into(&mut est);
//! assert_eq!((drained.edges, drained.rejected, drained.overflowed), (2, 0, 0));
//! assert_eq!(est.update(400_000).counts, 2);
//! // Edges faster than the task drains: 7 fit, the rest are counted, not lost silently.
//! for k in 0..10u64 {
//!     let polarity = if k % 4 < 2 { Polarity::Falling } else { Polarity::Rising };
//!     let channel = if k % 2 == 0 { Channel::A } else { Channel::B };
//!     isr.push(Edge::new(channel, polarity, 3_000 + 1_000 * k));
//! }
//! let drained = task.drain_into(&mut est);
//! assert_eq!((drained.edges, drained.overflowed), (7, 3));
//! assert!(drained.faulty());
//! ```

use core::sync::atomic::{AtomicU32, Ordering};

use heapless::spsc::{Consumer, Producer, Queue};

use crate::Real;
use crate::encoder::{Edge, VelocityEstimator};

/// A queue of `N` slots (`N − 1` edges) between the capture ISR and the control task.
pub struct EdgeQueue<const N: usize> {
    queue: Queue<Edge, N>,
    overflow: AtomicU32,
}

impl<const N: usize> Default for EdgeQueue<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> EdgeQueue<N> {
    /// Edges the queue holds before it drops one.
    pub const CAPACITY: usize = N - 1;

    /// An empty queue (`const`: it can live in a `static`).
    #[must_use]
    pub const fn new() -> Self {
        Self { queue: Queue::new(), overflow: AtomicU32::new(0) }
    }

    /// The two ends: the producer for the ISR, the consumer for the control task.
    pub fn split(&mut self) -> (EdgeProducer<'_>, EdgeConsumer<'_>) {
        let Self { queue, overflow } = self;
        let overflow: &AtomicU32 = overflow;
        let (producer, consumer) = queue.split();
        (EdgeProducer { producer, overflow }, EdgeConsumer { consumer, overflow })
    }
}

/// The ISR's end of an [`EdgeQueue`].
pub struct EdgeProducer<'a> {
    producer: Producer<'a, Edge>,
    overflow: &'a AtomicU32,
}

impl EdgeProducer<'_> {
    /// Queues one captured edge. `false` when the queue was full: the edge is dropped and
    /// counted.
    #[inline]
    pub fn push(&mut self, edge: Edge) -> bool {
        if self.producer.enqueue(edge).is_ok() {
            return true;
        }
        self.overflow.fetch_add(1, Ordering::AcqRel);
        false
    }
}

/// What one [`EdgeConsumer::drain_into`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Drained {
    /// Edges taken from the queue and given to the estimator.
    pub edges: u32,
    /// Of those, edges the estimator rejected (`EdgeError`: a tick backwards, an impossible
    /// quadrature transition); the estimator's own fault flags say which.
    pub rejected: u32,
    /// Edges the ISR had to drop since the previous drain (a full queue).
    pub overflowed: u32,
}

impl Drained {
    /// Whether the step's reading is suspect: an edge was dropped or rejected.
    #[must_use]
    pub fn faulty(&self) -> bool {
        self.overflowed > 0 || self.rejected > 0
    }
}

/// The control task's end of an [`EdgeQueue`].
pub struct EdgeConsumer<'a> {
    consumer: Consumer<'a, Edge>,
    overflow: &'a AtomicU32,
}

impl EdgeConsumer<'_> {
    /// Gives every queued edge, oldest first, to `estimator`; returns the counts and takes the
    /// overflow count (the edges dropped since the previous drain).
    pub fn drain_into<T: Real, E: VelocityEstimator<T>>(&mut self, estimator: &mut E) -> Drained {
        self.drain_until(estimator, u64::MAX)
    }

    /// Like [`Self::drain_into`], but stops at the first edge captured after `now` \[ticks\]
    /// and leaves it (and every later one) queued for the next step.
    ///
    /// This is the drain a timed loop needs: the step samples at `now`, and an edge whose
    /// interrupt ran after that sample (while the step was running, or between the timer tick
    /// and the drain) belongs to the next period. Its reading is then exactly the edges with
    /// `tick ≤ now`, whatever the interrupts' timing — the property that makes the firmware's
    /// commands equal the host replay's bit for bit (`examples/firmware-m4`).
    pub fn drain_until<T: Real, E: VelocityEstimator<T>>(&mut self, estimator: &mut E, now: u64) -> Drained {
        let mut d = Drained::default();
        while self.consumer.peek().is_some_and(|edge| edge.tick <= now) {
            let Some(edge) = self.consumer.dequeue() else { break };
            d.edges += 1;
            if estimator.push_edge(edge).is_err() {
                d.rejected += 1;
            }
        }
        // Take the count and clear it in one atomic swap: an edge the ISR drops meanwhile is
        // counted in this drain or the next, never in both and never in neither.
        d.overflowed = self.overflow.swap(0, Ordering::AcqRel);
        d
    }

    /// Edges queued now.
    #[must_use]
    pub fn len(&self) -> usize {
        self.consumer.len()
    }

    /// Whether no edge is queued.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.consumer.len() == 0
    }
}
