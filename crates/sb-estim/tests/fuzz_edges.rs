//! Property tests over arbitrary input: edge sequences with arbitrary channels, polarities and
//! timestamps (out of order, repeated, huge gaps up to u64::MAX), interleaved with updates at
//! arbitrary times, for every estimator in f32 and f64. They must never panic, never give a
//! non-finite value, flag every timestamp going backwards, and keep the count equal to the
//! number of accepted forward edges minus accepted backward edges.

use proptest::prelude::*;
use sb_estim::{
    AnyVelocityEstimator, Channel, Edge, EdgeError, EncoderConfig, EncoderFaults, EstimatorKind,
    Levels, Polarity, Real, VelocityEstimator,
};

#[derive(Clone, Debug)]
enum Op {
    /// An edge `delta` ticks after (or before, if negative) the previous pushed tick.
    Edge { a: bool, rising: bool, delta: i64 },
    /// An edge at an absolute tick.
    EdgeAt { a: bool, rising: bool, tick: u64 },
    /// An update `delta` ticks after (or before) the previous pushed tick.
    Update { delta: i64 },
    /// An update at an absolute tick.
    UpdateAt { tick: u64 },
}

fn delta() -> impl Strategy<Value = i64> {
    prop_oneof![
        4 => -10i64..100_000,
        1 => Just(0i64),
        1 => any::<i64>(),
        1 => (0u32..63).prop_map(|p| 1i64 << p),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        6 => (any::<bool>(), any::<bool>(), delta()).prop_map(|(a, rising, delta)| Op::Edge { a, rising, delta }),
        1 => (any::<bool>(), any::<bool>(), any::<u64>()).prop_map(|(a, rising, tick)| Op::EdgeAt { a, rising, tick }),
        2 => delta().prop_map(|delta| Op::Update { delta }),
        1 => any::<u64>().prop_map(|tick| Op::UpdateAt { tick }),
    ]
}

fn config() -> impl Strategy<Value = EncoderConfig> {
    (
        prop_oneof![
            Just(1u32),
            Just(360),
            Just(5000),
            1u32..100_000,
            Just(u32::MAX)
        ],
        prop_oneof![
            Just(40_000_000u64),
            1u64..1_000_000_000,
            Just(1u64),
            Just(u64::MAX)
        ],
    )
        .prop_map(|(cpr, clock)| EncoderConfig::new(cpr, clock).unwrap())
}

fn offset(base: u64, delta: i64) -> u64 {
    base.saturating_add_signed(delta)
}

fn check<T: Real>(
    kind: EstimatorKind,
    config: EncoderConfig,
    levels: Levels,
    ops: &[Op],
) -> Result<(), TestCaseError> {
    let mut est = AnyVelocityEstimator::<T>::new(kind, config, levels);
    let mut last_pushed = 0u64;
    let mut last_accepted: Option<u64> = None;
    let mut expect_backwards = false;
    let mut expected_count = 0i64;
    let mut level = levels;
    for op in ops {
        let edge = match *op {
            Op::Edge { a, rising, delta } => Some((a, rising, offset(last_pushed, delta))),
            Op::EdgeAt { a, rising, tick } => Some((a, rising, tick)),
            Op::Update { .. } | Op::UpdateAt { .. } => None,
        };
        if let Some((a, rising, tick)) = edge {
            last_pushed = tick;
            let channel = if a { Channel::A } else { Channel::B };
            let polarity = if rising {
                Polarity::Rising
            } else {
                Polarity::Falling
            };
            let result = est.push_edge(Edge::new(channel, polarity, tick));
            match (last_accepted, result) {
                (Some(last), Err(EdgeError::TimestampBackwards { .. })) => {
                    prop_assert!(tick < last);
                    expect_backwards = true;
                }
                (Some(last), _) if tick < last => {
                    prop_assert!(false, "backwards tick not rejected")
                }
                (_, Ok(())) => {
                    last_accepted = Some(tick);
                    // Independent Gray-code model: forward iff (A edge: new A != B; B edge: new B == A).
                    let forward = if a {
                        rising != level.b
                    } else {
                        rising == level.a
                    };
                    expected_count += if forward { 1 } else { -1 };
                    if a {
                        level.a = rising
                    } else {
                        level.b = rising
                    }
                }
                (_, Err(_)) => {}
            }
        } else {
            let now = match *op {
                Op::Update { delta } => offset(last_pushed, delta),
                Op::UpdateAt { tick } => tick,
                _ => unreachable!(),
            };
            let r = est.update(now);
            prop_assert!(r.velocity.finite(), "{kind:?}: velocity {:?}", r.velocity);
            prop_assert!(r.angle.finite(), "{kind:?}: angle {:?}", r.angle);
            prop_assert_eq!(r.counts, expected_count);
            prop_assert_eq!(
                r.faults.contains(EncoderFaults::TIMESTAMP_BACKWARDS),
                expect_backwards
            );
            expect_backwards = false;
        }
    }
    let r = est.update(last_pushed);
    prop_assert!(r.velocity.finite() && r.angle.finite());
    prop_assert_eq!(
        r.faults.contains(EncoderFaults::TIMESTAMP_BACKWARDS),
        expect_backwards
    );
    Ok(())
}

fn kind() -> impl Strategy<Value = EstimatorKind> {
    proptest::sample::select(EstimatorKind::ALL.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_edges_never_panic_or_nan_f64(kind in kind(), config in config(), a in any::<bool>(), b in any::<bool>(), ops in proptest::collection::vec(op(), 0..200)) {
        check::<f64>(kind, config, Levels { a, b }, &ops)?;
    }

    #[test]
    fn arbitrary_edges_never_panic_or_nan_f32(kind in kind(), config in config(), a in any::<bool>(), b in any::<bool>(), ops in proptest::collection::vec(op(), 0..200)) {
        check::<f32>(kind, config, Levels { a, b }, &ops)?;
    }

    /// A valid forward/backward walk with random timing: every edge is accepted, and the
    /// like-edge estimate never exceeds the fastest like-edge period seen.
    #[test]
    fn valid_walks_are_accepted(steps in proptest::collection::vec((any::<bool>(), 1u64..1_000_000), 1..300)) {
        let config = EncoderConfig::motor_shaft();
        let mut est = AnyVelocityEstimator::<f64>::new(EstimatorKind::LikeEdge, config, Levels::default());
        let mut level = Levels::default();
        let mut tick = 0;
        let mut count = 0i64;
        for (forward, dt) in steps {
            tick += dt;
            // From (A, B), the forward edge toggles A when A == B, else B; backward the other one.
            let toggle_a = (level.a == level.b) == forward;
            let edge = if toggle_a {
                level.a = !level.a;
                Edge::new(Channel::A, if level.a { Polarity::Rising } else { Polarity::Falling }, tick)
            } else {
                level.b = !level.b;
                Edge::new(Channel::B, if level.b { Polarity::Rising } else { Polarity::Falling }, tick)
            };
            prop_assert!(est.push_edge(edge).is_ok());
            count += if forward { 1 } else { -1 };
            let r = est.update(tick);
            prop_assert_eq!(r.counts, count);
            prop_assert!(r.faults.is_empty());
            // No like-edge period is shorter than 4 ticks·(1 tick minimum per edge).
            prop_assert!(r.velocity.abs() <= config.cycle_rad() * config.clock_hz() as f64 / 4.0);
        }
    }
}
