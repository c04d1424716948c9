//! `switchblade excite ... && switchblade ident ...` end to end: a short excitation run, the
//! identified table, a parameter file that `--params` reads back, and the errors.

mod common;
use common::cli;

#[test]
fn excite_then_ident_writes_a_parameter_file_every_command_reads() {
    let dir = std::env::temp_dir().join(format!("sb-ident-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("run.mcap");
    let params = dir.join("params.toml");
    let (log_s, params_s) = (log.to_str().unwrap(), params.to_str().unwrap());
    let (code, out, err) = cli(&["excite", "--ideal-sensors", "--supported-duration", "3", "--edge-duration", "4", "--out", log_s]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("supported") && out.contains("edge") && out.contains("messages"), "{out}");
    let (code, out, err) = cli(&["ident", log_s, "--out", params_s]);
    assert_eq!(code, 0, "{out}{err}");
    println!("{out}");
    for name in ["sigma_S", "zeta_T", "J_SM", "J_C", "mu_k", "c_T", "± 2σ", "condition number"] {
        assert!(out.contains(name), "table lacks {name}: {out}");
    }
    let text = std::fs::read_to_string(&params).unwrap();
    assert!(text.contains("[params]") && text.contains("[two_sigma]"), "{text}");
    // Noise-free: the file holds Table I to 1 %.
    let b = switchblade::sim::params_file::read(&params, switchblade::model::ParamsBuilder::default()).unwrap();
    let table_one = switchblade::model::ParamsBuilder::default();
    for name in ["sigma_S", "zeta_S", "sigma_T", "zeta_T", "J_SM", "J_TM", "J_C", "J_T", "J_S", "mu_k", "c_T"] {
        let (v, t) = (b.get(name).unwrap(), table_one.get(name).unwrap());
        assert!((v - t).abs() < 0.01 * t, "{name}: {v} vs {t}");
    }
    // Every command accepts it.
    let (code, out, err) = cli(&["balance", "--duration", "0.5", "--ideal-sensors", "--quiet", "--params", params_s]);
    assert_eq!(code, 0, "{out}{err}");
    // Too little excitation: exit code 1 and the parameters named.
    let (code, _, _) = cli(&["excite", "--ideal-sensors", "--constant", "0.3,0.2", "--supported-duration", "2", "--out", log_s]);
    assert_eq!(code, 0);
    let (code, _, err) = cli(&["ident", log_s]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("too little excitation") && err.contains("J_T") && err.contains("mu_k"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn help_mentions_the_identification_commands_and_bad_arguments_exit_2() {
    let (code, out, _) = cli(&["--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("balance") && out.contains("switchblade excite") && out.contains("switchblade ident"), "{out}");
    for (args, needle) in [
        (vec!["ident"], "no log"),
        (vec!["ident", "missing.mcap"], "missing.mcap"),
        (vec!["ident", "x.mcap", "--fix", "m_C"], "not an identified parameter"),
        (vec!["excite"], "--out"),
        (vec!["excite", "--out", "x.mcap", "--edge-duration", "-1"], "edge-duration"),
    ] {
        let (code, _, err) = cli(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
    }
}
