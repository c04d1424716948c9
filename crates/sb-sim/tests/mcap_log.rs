//! MCAP logs: every message written is read back, in order, with its channel and payload.

use sb_sim::log::{TOPICS, messages, read_messages, write_run};
use sb_sim::scenario::{Kind, Scenario, simulate};

#[test]
fn every_message_round_trips_in_order() {
    let mut s = Scenario::preset(Kind::Balance);
    s.duration = 2.0;
    let o = simulate(&s).unwrap();
    let written = messages(&o.run, "completed");
    let path = std::env::temp_dir().join(format!("sb-sim-roundtrip-{}.mcap", std::process::id()));
    let n = write_run(&path, &o.run, "completed", &o.metadata()).unwrap();
    assert_eq!(n, written.len());
    let read = read_messages(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(read, written);
    // One state, sensor, estimate and command message per control instant.
    for topic in ["/state", "/sensors", "/estimate", "/command"] {
        assert_eq!(read.iter().filter(|m| m.topic == topic).count(), o.run.trace.t.len(), "{topic}");
    }
    assert!(read.iter().all(|m| TOPICS.contains(&m.topic.as_str())));
    // Log times never go backwards.
    assert!(read.windows(2).all(|w| w[0].log_time <= w[1].log_time));
    assert!(read.last().unwrap().data.contains("\"kind\":\"end\""));
}
