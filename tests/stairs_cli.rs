//! `switchblade stairs` (issue 16): one step of the staircase from the command line, its exit
//! codes and its log.

mod common;

use common::cli;

/// The σ_S = 8 robot with ideal sensors climbs from 2 cm short of the touch to the top face's
/// perch and exits 0; the log holds the run (the state at 100 Hz for its whole duration, the
/// scene) and, in its metadata, each phase's entry in order. With the paper's normal force
/// the swing tips and the sequence stops (exit 1, the reason logged). Three steps, one after
/// the other, all done (exit 0; each re-homes φ at its touch). `--seeds 1-2`: the completion
/// table, one seed done and one not (exit 1). The Table I robot is refused by
/// the planner's verdict before anything is flown (exit 1, the margin named); steps other than
/// 1 to 20, a stair it cannot span and a bad number exit 2.
#[test]
fn stairs_one_step_its_exit_codes_and_its_log() {
    let dir = std::env::temp_dir().join(format!("sb-stairs-{}", std::process::id()));
    let out = dir.join("stairs.mcap");
    let (code, stdout, err) = cli(&["stairs", "--param", "sigma_S=8", "--ideal-sensors", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(stdout.contains("hand-overs          climb <-> arc 1, arc <-> top 1"), "{stdout}");
    let msgs = sb_sim::log::read_messages(&out).unwrap();
    let states: Vec<_> = msgs.iter().filter(|m| m.topic == "/state").collect();
    let span = (states.last().unwrap().log_time - states[0].log_time) as f64 * 1e-9;
    assert!(states.len() > 4000 && (span * 100.0 - (states.len() - 1) as f64).abs() < 1.5, "{} states over {span} s", states.len());
    assert!(msgs.iter().any(|m| m.topic == "/scene"));
    let meta = read_metadata(&out);
    let entered: Vec<f64> = ["drive", "swing", "unload", "climb", "arc", "top"]
        .iter()
        .enumerate()
        .map(|(k, n)| meta.get(&format!("phase.{k}.{n}_s")).unwrap_or_else(|| panic!("phase {k} {n} in {meta:?}")).parse().unwrap())
        .collect();
    assert!(entered.windows(2).all(|w| w[0] < w[1]), "{entered:?}");
    assert!(entered[5] < span, "{entered:?} within {span} s");
    assert_eq!(meta.get("scenario").map(String::as_str), Some("stairs"));

    // The paper's normal force m g / sin α, ten times the static one at the touch: the swing
    // tips, the sequence stops in phase 1 with its reason, logged, exit 1.
    let failed = dir.join("failed.mcap");
    let (code, stdout, err) = cli(&["stairs", "--param", "sigma_S=8", "--ideal-sensors", "--paper-normal-force", "--out", failed.to_str().unwrap()]);
    assert_eq!(code, 1, "{stdout}{err}");
    assert!(stdout.contains("sequence            Safe(Tracking { phase: 1"), "{stdout}");
    let meta = read_metadata(&failed);
    assert!(meta["end"].starts_with("the sequence stopped (Tracking { phase: 1"), "{meta:?}");
    assert!(!meta.contains_key("phase.3.climb_s"), "{meta:?}");
    let (code, _, err) = cli(&["stairs", "--static-normal-force", "--paper-normal-force"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = cli(&["stairs", "--ideal-sensors"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("cannot climb this stair: worst torque margin -"), "{err}");
    let (code, _, err) = cli(&["stairs", "--steps", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("steps must be 1 to 20"), "{err}");
    // Three steps, each from where the last left the robot (issue 16, `floating::steps`): all
    // three on their top faces, exit 0.
    let three = dir.join("three.mcap");
    let (code, stdout, err) = cli(&["stairs", "--param", "sigma_S=8", "--ideal-sensors", "--steps", "3", "--out", three.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(stdout.contains("steps completed     3 of 3") && stdout.contains("step 3              on the top face"), "{stdout}");
    // The scene draws the three steps: three edge cylinders and the two sprockets (one step: 1 + 2).
    let scene_cylinders = |path: &std::path::Path| sb_sim::log::read_messages(path).unwrap().iter().find(|m| m.topic == "/scene").unwrap().data.matches("\"bottom_scale\"").count();
    assert_eq!((scene_cylinders(&out), scene_cylinders(&three)), (3, 5));
    let meta = read_metadata(&three);
    assert!(meta.contains_key("step.3.phase.5.top_s") && meta["completed_steps"] == "3", "{meta:?}");
    // The completion table over seeds (`--seeds 2`: seeds 1 and 2): a row a seed, the rate the
    // rows add up to, exit 0 only if both complete; a reversed range, more than 10,000 seeds or
    // seeds with ideal sensors exit 2.
    let (code, stdout, err) = cli(&["stairs", "--param", "sigma_S=8", "--seeds", "2"]);
    let row = |seed: &str| stdout.lines().find(|l| l.split_whitespace().next() == Some(seed)).unwrap_or_else(|| panic!("no row {seed}: {stdout}")).to_string();
    let done = ["1", "2"].iter().filter(|s| row(s).contains(" 1/1 ")).count();
    assert!(["1", "2"].iter().all(|s| row(s).contains(" 1/1 ") || row(s).contains(" 0/1 ")), "{stdout}");
    assert!(stdout.contains(&format!("completed           {done} of 2 (step 1 {done} of 2)")), "{stdout}");
    assert_eq!(code, if done == 2 { 0 } else { 1 }, "{stdout}{err}");
    // A log that cannot be written: said, exit 2, before the flight.
    let (code, _, err) = cli(&["stairs", "--param", "sigma_S=8", "--ideal-sensors", "--out", "/proc/no-such-dir/x.mcap"]);
    assert!(code == 2 && err.contains("cannot write /proc/no-such-dir/x.mcap"), "{code} {err}");
    assert_eq!(cli(&["stairs", "--seeds", "3-1"]).0, 2);
    assert_eq!(cli(&["stairs", "--seeds", "1-10001"]).0, 2);
    assert_eq!(cli(&["stairs", "--seeds", "2", "--ideal-sensors"]).0, 2);
    let (code, _, err) = cli(&["stairs", "--param", "sigma_S=8", "--rise", "0.5"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = cli(&["stairs", "--approach", "nan"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = cli(&["stairs", "--param", "sigma_S=8", "--climb", "1e300"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("control instants in memory"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The MCAP file's metadata records, merged (an independent reader: the mcap crate).
fn read_metadata(path: &std::path::Path) -> std::collections::BTreeMap<String, String> {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::read::Summary::read(&bytes).unwrap().expect("a summary section");
    let mut out = std::collections::BTreeMap::new();
    for index in &summary.metadata_indexes {
        let m = mcap::read::metadata(&bytes, index).unwrap();
        out.extend(m.metadata);
    }
    out
}
