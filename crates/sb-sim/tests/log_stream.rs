//! Logs written during the run (`LogStream`): byte for byte the log written after it, with any
//! retention; a file cut short gives back every complete chunk and says what it lost; a run too
//! long to keep in memory is refused before it starts.

use sb_sim::log::{CHUNK_BYTES, read_messages, read_messages_recovering, write_run};
use sb_sim::scenario::{Kind, MAX_TRACE_BYTES, Recording, Scenario, bytes_per_instant, simulate, simulate_recorded};
use sb_sim::trace::Retention;

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("sb-stream-{}-{name}.mcap", std::process::id()))
}

#[test]
fn the_streamed_log_is_the_log_written_after_the_run() {
    for ideal in [false, true] {
        let mut s = Scenario::preset(Kind::Balance);
        s.duration = 3.0;
        s.ideal_sensors = ideal;
        let (streamed, latest, after) = (temp(&format!("s{ideal}")), temp(&format!("l{ideal}")), temp(&format!("a{ideal}")));
        let all = simulate_recorded(&s, &mut |_| {}, Recording { log: Some(&streamed), retention: Retention::All }).unwrap();
        let n = write_run(&after, &all.run, &all.run.end.to_string(), &all.metadata()).unwrap();
        assert_eq!(all.logged, Some(n));
        assert_eq!(std::fs::read(&streamed).unwrap(), std::fs::read(&after).unwrap(), "ideal = {ideal}");
        // Keeping only the latest instant changes neither the file nor the summaries.
        let bounded = simulate_recorded(&s, &mut |_| {}, Recording { log: Some(&latest), retention: Retention::Latest }).unwrap();
        assert_eq!(std::fs::read(&latest).unwrap(), std::fs::read(&after).unwrap());
        let (a, b) = (&all.run.trace, &bounded.run.trace);
        assert_eq!(b.t.len(), 1);
        assert_eq!(a.t.len(), 301);
        assert_eq!((b.instants(), b.table_two(), b.peak_u()), (a.instants(), a.table_two(), a.peak_u()));
        assert_eq!(bounded.summary(), all.summary());
        for p in [streamed, latest, after] {
            std::fs::remove_file(p).ok();
        }
    }
}

#[test]
fn a_log_cut_short_gives_back_every_complete_chunk() {
    let mut s = Scenario::preset(Kind::Balance);
    s.duration = 40.0;
    let path = temp("cut");
    let o = simulate_recorded(&s, &mut |_| {}, Recording { log: Some(&path), retention: Retention::Latest }).unwrap();
    let full = read_messages(&path).unwrap();
    assert_eq!(Some(full.len()), o.logged);
    let (again, lost) = read_messages_recovering(&path).unwrap();
    assert_eq!((again.len(), lost), (full.len(), None), "a complete file reads whole");
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.len() as u64 > 3 * CHUNK_BYTES, "{} bytes: too few chunks for the test", bytes.len());
    let mut recovered_before = 0;
    for cut in [bytes.len() / 5, bytes.len() / 2, bytes.len() * 4 / 5, bytes.len() - 100] {
        std::fs::write(&path, &bytes[..cut]).unwrap();
        let (msgs, lost) = read_messages_recovering(&path).unwrap();
        let lost = lost.expect("a cut file is reported as truncated");
        assert_eq!(lost.file_bytes, cut as u64);
        // All but the unfinished chunk: what is lost is less than a chunk and its index.
        assert!(lost.file_bytes - lost.readable_bytes < CHUNK_BYTES + 64 * 1024, "{lost}");
        // What is recovered is the start of the log, in order, and grows with the cut.
        assert!(!msgs.is_empty() && msgs.len() > recovered_before);
        assert_eq!(&full[..msgs.len()], &msgs[..]);
        recovered_before = msgs.len();
        assert!(lost.to_string().contains("truncated log"));
        assert!(read_messages(&path).is_err(), "the strict reader refuses a cut file");
    }
    // Not an MCAP file at all: an error, not an empty recovery.
    std::fs::write(&path, b"not an mcap file").unwrap();
    assert!(read_messages_recovering(&path).is_err());
    std::fs::remove_file(&path).ok();
}

#[test]
fn a_run_too_long_to_keep_in_memory_is_refused_before_it_starts() {
    let mut s = Scenario::preset(Kind::Balance);
    for duration in [1e7, 1e12] {
        s.duration = duration;
        let t0 = std::time::Instant::now();
        let e = simulate(&s).unwrap_err();
        assert!(t0.elapsed().as_secs_f64() < 1.0, "refused only after {:?}", t0.elapsed());
        assert!(e.contains("GiB") && e.contains("keep_in_memory=False") && e.contains("--out"), "{e}");
    }
    // Just under the bound is accepted (not run here): the check is the bytes a trace takes.
    let instants = MAX_TRACE_BYTES / bytes_per_instant();
    assert!(instants > 1_000_000, "the bound allows only {instants} instants");
}

/// The bound's bytes an instant count every column a trace keeps, the floating base's sprocket
/// axis too: a kept floating-base trace's columns, summed, are within it.
#[test]
fn the_trace_size_counts_every_column() {
    use std::mem::size_of_val;
    let mut s = Scenario::preset(Kind::Balance);
    s.duration = 0.05;
    s.floating_base = true;
    let o = simulate(&s).unwrap();
    let tr = &o.run.trace;
    let n = tr.t.len();
    assert!(n > 1 && tr.sprocket.len() == n && tr.sensors.len() == n, "{n} {} {}", tr.sprocket.len(), tr.sensors.len());
    let kept = size_of_val(&tr.t[0]) + size_of_val(&tr.energy[0]) + size_of_val(&tr.q[0]) + size_of_val(&tr.qd[0]) + size_of_val(&tr.mode[0]) + size_of_val(&tr.x_hat[0]) + size_of_val(&tr.x_ref[0])
        + size_of_val(&tr.u_ref[0]) + size_of_val(&tr.u[0]) + size_of_val(&tr.u_feedback[0]) + size_of_val(&tr.u_friction[0]) + size_of_val(&tr.friction_hat[0]) + size_of_val(&tr.sprocket[0])
        + size_of_val(&tr.fault[0]) + size_of_val(&tr.watchdog[0]) + size_of_val(&tr.sensors[0]) + size_of_val(&tr.stuck[0]);
    assert!(kept <= bytes_per_instant(), "{kept} B an instant kept, {} counted", bytes_per_instant());
}
