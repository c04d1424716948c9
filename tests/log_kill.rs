//! A run killed mid-write (SIGKILL, no chance to clean up) leaves a log from which every finished
//! chunk is read back; a long run written to a log stays small in memory.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use switchblade::sim::log::{CHUNK_BYTES, read_messages_recovering};

#[test]
fn a_killed_run_leaves_every_finished_chunk() {
    let path = std::env::temp_dir().join(format!("sb-kill-{}.mcap", std::process::id()));
    let mut child = Command::new(env!("CARGO_BIN_EXE_switchblade"))
        .args(["balance", "--duration", "3600", "--quiet", "--out"])
        .arg(&path)
        .stdout(Stdio::null())
        .spawn()
        .expect("the switchblade binary runs");
    // Kill it once a few chunks are on disk (at a moment that depends on the machine's speed).
    let t0 = Instant::now();
    while std::fs::metadata(&path).map_or(0, |m| m.len()) < 3 * CHUNK_BYTES + CHUNK_BYTES / 3 {
        assert!(t0.elapsed() < Duration::from_secs(120), "the log did not grow");
        assert!(child.try_wait().unwrap().is_none(), "the one-hour run ended before it was killed");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("SIGKILL");
    child.wait().unwrap();
    let (msgs, lost) = read_messages_recovering(&path).expect("the killed run's log is readable");
    std::fs::remove_file(&path).ok();
    let lost = lost.expect("a killed run's log is truncated");
    assert!(lost.file_bytes - lost.readable_bytes < CHUNK_BYTES + 64 * 1024, "{lost}");
    // The recovered part is the run from its start, every control instant in order.
    let times: Vec<f64> = msgs
        .iter()
        .filter(|m| m.topic == "/state")
        .map(|m| {
            let t = m.data.split(r#""t":"#).nth(1).and_then(|r| r.split(',').next()).unwrap();
            t.parse::<f64>().unwrap()
        })
        .collect();
    assert!(times.len() > 1000, "only {} instants recovered", times.len());
    for (i, t) in times.iter().enumerate() {
        assert!((t - i as f64 * 0.01).abs() < 1e-9, "instant {i} at t = {t}");
    }
    assert!(msgs.iter().filter(|m| m.topic == "/estimate").count().abs_diff(times.len()) <= 1);
}
