//! The `switchblade` CLI: invalid settings give a clear message and exit code 2; a run writes
//! its log and plots.

mod common;
use common::cli;

#[test]
fn invalid_settings_are_rejected_with_exit_code_2() {
    for (args, needle) in [
        (vec!["hover"], "unrecognized subcommand 'hover'"),
        (vec!["balance", "--duration", "-1"], "duration"),
        (vec!["balance", "--duration", "abc"], "not a number"),
        (vec!["balance", "--param", "m_C=-3"], "m_C"),
        (vec!["balance", "--param", "wheels=4"], "unknown parameter"),
        (vec!["balance", "--b-s", "0"], "b_S"),
        (vec!["climb", "--rise", "0.5"], "rise"),
        (vec!["traverse", "--w-end", "0.25"], "infeasible"),
        (vec!["balance", "--frobnicate"], "unexpected argument '--frobnicate'"),
        (vec!["balance", "--estimator", "magic"], "estimator"),
        (vec!["balance", "--edge-timing", "sometimes"], "expected sampled or exact"),
        (vec!["balance", "--floating-base", "--edge-timing", "exact"], "the floating base samples its encoders"),
        (vec!["climb", "--duration", "2"], "shorter than the move time 20 s"),
    ] {
        let (code, _, err) = cli(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: message '{err}' lacks '{needle}'");
    }
}

#[test]
fn help_usage_and_completions_come_from_clap() {
    let (code, out, _) = cli(&["--help"]);
    assert_eq!(code, 0);
    for command in ["balance", "traverse", "climb", "descend", "estimator-table", "excite", "ident", "completions"] {
        assert!(out.contains(command), "--help lacks {command}: {out}");
    }
    let (code, out, _) = cli(&["climb", "--help"]);
    assert_eq!(code, 0);
    for option in ["--out", "--rise", "--param", "--plant-param", "--estimator", "--rtol", "Robot (Table I defaults)"] {
        assert!(out.contains(option), "climb --help lacks {option}");
    }
    // No command: the help, and exit code 2 (bad usage).
    let (code, _, err) = cli(&[]);
    assert_eq!(code, 2);
    assert!(err.contains("Usage: switchblade <COMMAND>"), "{err}");
    let (code, out, _) = cli(&["completions", "bash"]);
    assert_eq!(code, 0);
    assert!(out.contains("switchblade") && out.contains("climb") && out.contains("--plant-param"));
    let (code, _, err) = cli(&["completions", "tcsh"]);
    assert_eq!(code, 2, "{err}");
    // The identification commands too.
    let (code, out, _) = cli(&["excite", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("Usage: switchblade excite") && out.contains("--supported-duration"), "{out}");
    let (code, out, _) = cli(&["ident", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("Usage: switchblade ident") && out.contains("--differentiator"), "{out}");
}

#[test]
fn a_run_writes_log_and_plots_and_reports_the_table() {
    let dir = std::env::temp_dir().join(format!("sb-cli-{}", std::process::id()));
    let log = dir.join("b.mcap");
    std::fs::create_dir_all(&dir).unwrap();
    let (code, out, err) = cli(&["balance", "--duration", "1", "--ideal-sensors", "--out", log.to_str().unwrap(), "--plots", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("RMS (phi-alpha) err") && out.contains("completed"), "{out}");
    assert!(std::fs::metadata(&log).unwrap().len() > 1000);
    for f in ["state.svg", "command.svg"] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("polyline") && svg.contains("time t [s]"));
        // Tick values on both axes of every panel, and a legend (plotters): far more text than
        // a title and axis labels.
        let texts = svg.matches("<text").count();
        assert!(texts > 30, "{f}: {texts} text elements");
        assert!(svg.contains("0.5") || svg.contains("1.0"), "{f}: tick values");
        assert!(if f == "state.svg" { svg.contains("(φ−α)*") } else { svg.contains("u_F1") }, "{f}: legend");
    }
    // A parameter file is read; a bad one is rejected with its line.
    let params = dir.join("p.toml");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(&params, "[params]\nsigma_S = 8.0\n").unwrap();
    let (code, out, err) = cli(&["climb", "--ideal-sensors", "--params", params.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    // The modelled encoders with exact edge timing climb too.
    let (code, out, err) = cli(&["climb", "--edge-timing", "exact", "--params", params.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    std::fs::write(&params, "[params]\nsigma_S = fast\n").unwrap();
    let (code, _, err) = cli(&["climb", "--params", params.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("line 2"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
    // A fall is reported with exit code 1 (Table I cannot climb, as the paper says, §IV-D): the
    // tread angle reaches 180°, where the model no longer holds (issue 12's fall rule).
    let (code, out, _) = cli(&["climb", "--ideal-sensors", "--quiet"]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("left the model's domain"), "{out}");
}

/// `switchblade telemetry`: the committed firmware capture decodes to 300 frames and an MCAP
/// log that reads back with the simulator's channels; a file with no frame exits 1, a missing
/// file or a bad clock exits 2.
#[test]
fn telemetry_decodes_a_firmware_capture() {
    let dir = std::env::temp_dir().join(format!("sb-telemetry-{}", std::process::id()));
    let out = dir.join("fw.mcap");
    let capture = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/firmware_balance.frames");
    let (code, stdout, err) = cli(&["telemetry", capture, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("300 frames (0 bytes skipped, 0 frames rejected, 0 gaps)"), "{stdout}");
    let msgs = sb_sim::log::read_messages(&out).unwrap();
    for topic in ["/sensors", "/estimate", "/command", "/telemetry"] {
        assert_eq!(msgs.iter().filter(|m| m.topic == topic).count(), 300, "{topic}");
    }
    assert!(!msgs.iter().any(|m| m.topic == "/state"));

    let junk = dir.join("junk.frames");
    std::fs::write(&junk, b"no frames here").unwrap();
    let (code, stdout, _) = cli(&["telemetry", junk.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 1, "{stdout}");
    let (code, _, err) = cli(&["telemetry", dir.join("missing").to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("No such file"), "{err}");
    let (code, _, err) = cli(&["telemetry", capture, "--out", out.to_str().unwrap(), "--clock-hz", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("clock-hz"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `switchblade transfer` (issue 16): the σ_S = 8 robot goes from the floor onto the edge with
/// the modelled sensors and exits 0, its log holding the run (state, the scene, the end); a
/// swing too fast gives up, says why, and exits 1; a tread angle with no perch on the idler or
/// a bad setting exits 2 with the reason.
#[test]
fn transfer_from_the_floor_onto_the_edge() {
    let dir = std::env::temp_dir().join(format!("sb-transfer-{}", std::process::id()));
    let out = dir.join("transfer.mcap");
    let (code, stdout, err) = cli(&["transfer", "--param", "sigma_S=8", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(stdout.contains("phase               Balance") && stdout.contains("stair contact changes 1"), "{stdout}");
    let msgs = sb_sim::log::read_messages(&out).unwrap();
    let states = msgs.iter().filter(|m| m.topic == "/state").count();
    assert_eq!(states, 1401, "14 s at 100 Hz");
    assert!(msgs.iter().any(|m| m.topic == "/scene"));
    let (code, stdout, _) = cli(&["transfer", "--swing", "0.3", "--ideal-sensors"]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("the transfer gave up (Tracking"), "{stdout}");
    let (code, _, err) = cli(&["transfer", "--alpha", "130"]);
    assert_eq!(code, 2);
    assert!(err.contains("no balance on the idler at alpha = 130.0 deg"), "{err}");
    let (code, _, err) = cli(&["transfer", "--lift", "nan"]);
    assert_eq!(code, 2, "{err}");
    // And on up the tread with the modelled sensors at a slow pace, to its end at alpha* 150 deg.
    let (code, stdout, err) = cli(&["transfer", "--param", "sigma_S=8", "--climb", "50"]);
    assert_eq!(code, 0, "{stdout}{err}");
    let pose = stdout.lines().find(|l| l.starts_with("end pose")).unwrap();
    let w: f64 = pose.split_whitespace().nth(3).unwrap().parse().unwrap();
    let alpha: f64 = pose.split_whitespace().nth(6).unwrap().parse().unwrap();
    assert!((w - 0.252).abs() < 0.01 && (alpha - 150.0).abs() < 1.2, "{pose}");
    let (code, _, err) = cli(&["transfer", "--climb", "50", "--duration", "20"]);
    assert_eq!(code, 2);
    assert!(err.contains("shorter than the transfer and the climb"), "{err}");
    // The whole step with ideal sensors: the approach from 2 cm back, the touch seen, the
    // transfer, the climb to the tread's end.
    let (code, stdout, err) = cli(&["transfer", "--param", "sigma_S=8", "--approach", "0.02", "--ideal-sensors", "--climb", "20"]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(stdout.contains("approach            handed over at"), "{stdout}");
    let pose = stdout.lines().find(|l| l.starts_with("end pose")).unwrap();
    let w: f64 = pose.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!((w - 0.252).abs() < 0.01, "{pose}");
    // With the robot's own sensors from 3 cm back some seeds hold (exit 0, the hand-over
    // reported) and some tip in the transfer after the touch (exit 1 with the reason): 29 of
    // seeds 1-50 hold. Which seeds do moves with any change at the integrator's tolerance (seed 1
    // held and seed 2 tipped when this was written), so the test asks for both outcomes among
    // seeds 1-6, each reported as it should be.
    let (mut held, mut tipped) = (0, 0);
    for seed in 1..=6 {
        let seed = seed.to_string();
        let (code, stdout, err) = cli(&["transfer", "--param", "sigma_S=8", "--approach", "0.03", "--seed", &seed]);
        match code {
            0 => {
                assert!(stdout.contains("approach            handed over at"), "seed {seed}: {stdout}");
                held += 1;
            }
            1 => {
                assert!(stdout.contains("tipped past recovery") || stdout.contains("gave up"), "seed {seed}: {stdout}");
                tipped += 1;
            }
            _ => panic!("seed {seed}: exit code {code}: {stdout}{err}"),
        }
    }
    assert!(held >= 1 && tipped >= 1, "held {held}, tipped {tipped} of seeds 1-6");
    let _ = std::fs::remove_dir_all(&dir);
}
