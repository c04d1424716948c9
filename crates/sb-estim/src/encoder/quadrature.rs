//! Quadrature (Gray-code) decoding with 4× resolution and input validation, shared by every
//! estimator.
//!
//! Forward is A leading B: (A, B) = 00 → 10 → 11 → 01 → 00, so an A edge is forward when the new
//! A differs from B, and a B edge is forward when the new B equals A. Each accepted edge moves
//! the count by ±1 (4 counts per cycle). An edge is only possible when its channel is currently
//! at the opposite level; anything else is a skipped state and is rejected.

use super::{
    Channel, Direction, Edge, EdgeError, EncoderConfig, EncoderFaults, EncoderReading, Levels,
    Polarity,
};
use crate::Real;

/// An accepted, decoded edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DecodedEdge {
    /// Capture tick \[ticks\].
    pub tick: u64,
    /// Edge kind in 0..4, see [`Edge::kind_index`].
    pub kind: usize,
    /// Direction of this transition.
    pub direction: Direction,
    /// Count after the edge \[counts\].
    pub count: i64,
    /// Number of direction changes so far (this edge included), wrapping; two edges with the same
    /// value have no direction change between them.
    pub reversals: u32,
    /// Whether this edge's direction differs from the previous edge's.
    pub reversed: bool,
    /// Ticks since the previous accepted edge (`None` for the first edge).
    pub since_previous: Option<u64>,
}

impl DecodedEdge {
    /// Position of the edge's physical boundary in half counts: an edge crossed forward lies
    /// half a count below the count it leads to, one crossed backward half a count above.
    #[must_use]
    pub const fn boundary_half_counts(&self) -> i64 {
        2 * self.count - self.direction.sign()
    }
}

/// Timing of one control step, from [`QuadratureDecoder::begin_update`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepClock {
    /// `now`, raised to the last edge's tick if it was earlier \[ticks\].
    pub now: u64,
    /// Ticks since the previous update; `None` at the first update or when time did not advance.
    pub elapsed: Option<u64>,
    /// Faults since the previous update (taken from the decoder).
    pub faults: EncoderFaults,
    /// Edges accepted since the previous update.
    pub edges: u32,
}

/// Decoder state: levels, count, last edge, pending faults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QuadratureDecoder {
    levels: Levels,
    count: i64,
    last: Option<DecodedEdge>,
    reversals: u32,
    pending: EncoderFaults,
    edges: u32,
    last_update: Option<u64>,
}

impl QuadratureDecoder {
    /// A decoder with the channels initially at `levels`, count 0.
    #[must_use]
    pub const fn new(levels: Levels) -> Self {
        Self {
            levels,
            count: 0,
            last: None,
            reversals: 0,
            pending: EncoderFaults::EMPTY,
            edges: 0,
            last_update: None,
        }
    }

    /// Current count \[counts\].
    #[must_use]
    pub const fn count(&self) -> i64 {
        self.count
    }

    /// Current channel levels.
    #[must_use]
    pub const fn levels(&self) -> Levels {
        self.levels
    }

    /// The last accepted edge.
    #[must_use]
    pub const fn last(&self) -> Option<DecodedEdge> {
        self.last
    }

    /// Validates and decodes one edge; a rejected edge leaves the state as it was (except for the
    /// pending fault flag).
    ///
    /// # Errors
    /// [`EdgeError`] for a tick not after the previous edge's, or an impossible transition.
    pub fn accept(&mut self, edge: Edge) -> Result<DecodedEdge, EdgeError> {
        let result = self.decode(edge);
        match result {
            Ok(decoded) => {
                self.levels = match edge.channel {
                    Channel::A => Levels {
                        a: edge.polarity == Polarity::Rising,
                        ..self.levels
                    },
                    Channel::B => Levels {
                        b: edge.polarity == Polarity::Rising,
                        ..self.levels
                    },
                };
                self.count = decoded.count;
                self.reversals = decoded.reversals;
                self.last = Some(decoded);
                self.edges = self.edges.saturating_add(1);
            }
            Err(EdgeError::TimestampBackwards { .. }) => {
                self.pending |= EncoderFaults::TIMESTAMP_BACKWARDS
            }
            Err(EdgeError::RepeatedTimestamp { .. }) => {
                self.pending |= EncoderFaults::REPEATED_TIMESTAMP
            }
            Err(EdgeError::InvalidTransition { .. }) => {
                self.pending |= EncoderFaults::INVALID_TRANSITION
            }
        }
        result
    }

    fn decode(&self, edge: Edge) -> Result<DecodedEdge, EdgeError> {
        let since_previous = match self.last {
            Some(last) if edge.tick < last.tick => {
                return Err(EdgeError::TimestampBackwards {
                    tick: edge.tick,
                    last: last.tick,
                });
            }
            Some(last) if edge.tick == last.tick => {
                return Err(EdgeError::RepeatedTimestamp { tick: edge.tick });
            }
            Some(last) => Some(edge.tick - last.tick),
            None => None,
        };
        let rising = edge.polarity == Polarity::Rising;
        let (current, other) = match edge.channel {
            Channel::A => (self.levels.a, self.levels.b),
            Channel::B => (self.levels.b, self.levels.a),
        };
        if current == rising {
            return Err(EdgeError::InvalidTransition {
                edge,
                levels: self.levels,
            });
        }
        let forward = match edge.channel {
            Channel::A => rising != other,
            Channel::B => rising == other,
        };
        let direction = if forward {
            Direction::Forward
        } else {
            Direction::Backward
        };
        let reversed = self.last.is_some_and(|last| last.direction != direction);
        let reversals = if reversed {
            self.reversals.wrapping_add(1)
        } else {
            self.reversals
        };
        Ok(DecodedEdge {
            tick: edge.tick,
            kind: edge.kind_index(),
            direction,
            count: self.count.wrapping_add(direction.sign()),
            reversals,
            reversed,
            since_previous,
        })
    }

    /// Starts a control step at `now` \[ticks\]: takes the pending faults, checks `now` against the
    /// last edge and the previous update, and resets the per-step edge count.
    pub fn begin_update(&mut self, now: u64) -> StepClock {
        let mut faults = self.pending;
        self.pending = EncoderFaults::EMPTY;
        let mut now_eff = now;
        match self.last {
            Some(last) if last.tick > now => {
                faults |= EncoderFaults::UPDATE_BEFORE_EDGE;
                now_eff = last.tick;
            }
            _ => {}
        }
        let elapsed = match self.last_update {
            Some(prev) if now_eff > prev => Some(now_eff - prev),
            Some(_) => {
                faults |= EncoderFaults::UPDATE_TIME_BACKWARDS;
                None
            }
            None => None,
        };
        self.last_update = Some(self.last_update.map_or(now_eff, |prev| prev.max(now_eff)));
        let edges = self.edges;
        self.edges = 0;
        StepClock {
            now: now_eff,
            elapsed,
            faults,
            edges,
        }
    }

    /// The reading for this step with velocity `velocity` [rad/s] (a non-finite value reads 0).
    #[must_use]
    pub fn reading<T: Real>(
        &self,
        config: &EncoderConfig,
        velocity: T,
        step: &StepClock,
    ) -> EncoderReading<T> {
        EncoderReading {
            counts: self.count,
            angle: config.counts_to_rad(self.count),
            velocity: if velocity.finite() {
                velocity
            } else {
                T::zero()
            },
            edges: step.edges,
            faults: step.faults,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Channel::{A, B};
    use Polarity::{Falling, Rising};

    #[test]
    fn forward_cycle_counts_up() {
        let mut d = QuadratureDecoder::new(Levels::default());
        let seq = [(A, Rising), (B, Rising), (A, Falling), (B, Falling)];
        for (i, &(c, p)) in seq.iter().enumerate() {
            let e = d.accept(Edge::new(c, p, 10 * (i as u64 + 1))).unwrap();
            assert_eq!(e.direction, Direction::Forward);
            assert_eq!(e.count, i as i64 + 1);
        }
        assert_eq!(d.levels(), Levels::default());
    }

    #[test]
    fn backward_cycle_counts_down() {
        let mut d = QuadratureDecoder::new(Levels::default());
        let seq = [(B, Rising), (A, Rising), (B, Falling), (A, Falling)];
        for (i, &(c, p)) in seq.iter().enumerate() {
            let e = d.accept(Edge::new(c, p, 10 * (i as u64 + 1))).unwrap();
            assert_eq!(e.direction, Direction::Backward);
        }
        assert_eq!(d.count(), -4);
    }

    #[test]
    fn rejects_without_touching_state() {
        let mut d = QuadratureDecoder::new(Levels::default());
        d.accept(Edge::new(A, Rising, 100)).unwrap();
        let before = d;
        assert!(matches!(
            d.accept(Edge::new(A, Rising, 200)),
            Err(EdgeError::InvalidTransition { .. })
        ));
        assert!(matches!(
            d.accept(Edge::new(B, Rising, 50)),
            Err(EdgeError::TimestampBackwards { .. })
        ));
        assert!(matches!(
            d.accept(Edge::new(B, Rising, 100)),
            Err(EdgeError::RepeatedTimestamp { .. })
        ));
        assert_eq!(
            (d.count(), d.levels(), d.last()),
            (before.count(), before.levels(), before.last())
        );
        let step = d.begin_update(300);
        assert!(step.faults.contains(
            EncoderFaults::INVALID_TRANSITION
                | EncoderFaults::TIMESTAMP_BACKWARDS
                | EncoderFaults::REPEATED_TIMESTAMP
        ));
        assert!(d.begin_update(400).faults.is_empty());
    }

    #[test]
    fn reversal_is_marked() {
        let mut d = QuadratureDecoder::new(Levels::default());
        let a = d.accept(Edge::new(A, Rising, 1)).unwrap();
        let b = d.accept(Edge::new(A, Falling, 2)).unwrap();
        assert!(!a.reversed && b.reversed);
        assert_eq!(b.direction, Direction::Backward);
        assert_eq!(d.count(), 0);
        assert_eq!(a.boundary_half_counts(), b.boundary_half_counts());
    }
}
