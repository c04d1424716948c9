//! Must-show 3: too little excitation (constant commands) is a clear error naming the
//! unidentifiable parameters, not garbage.

mod common;

use sb_ident::excitation::{ExciteSettings, Signal};
use sb_ident::{IdentError, Source};

#[test]
fn constant_commands_name_the_unidentifiable_parameters() {
    let s = ExciteSettings {
        ideal_sensors: true,
        rig_u: [Signal::Constant(0.3), Signal::Constant(0.2)],
        edge_duration: 0.0,
        ..ExciteSettings::default()
    };
    let err = common::run(&s, Source::Estimate)
        .expect_err("constant commands cannot identify everything");
    let text = err.to_string();
    println!("{text}");
    let IdentError::Unidentifiable {
        unexcited,
        combinations,
        ..
    } = &err
    else {
        panic!("{err:?}")
    };
    // Never on the edge: no tread-assembly motion, no loaded treads.
    assert!(
        unexcited.contains(&"J_T") && unexcited.contains(&"mu_k"),
        "{unexcited:?}"
    );
    // A constant u₂ with a chassis sliding one way: σ_T and c_T only as a sum; α̇ = 0: J_C + J_TM.
    assert!(
        combinations
            .iter()
            .any(|(_, c)| c.contains("sigma_T") && c.contains("c_T")),
        "{combinations:?}"
    );
    assert!(
        combinations
            .iter()
            .any(|(_, c)| c.contains("J_TM") && c.contains("J_C")),
        "{combinations:?}"
    );
    assert!(text.contains("too little excitation"));
}

#[test]
fn either_setup_alone_is_rank_deficient_and_says_why() {
    let s = ExciteSettings {
        ideal_sensors: true,
        edge_duration: 0.0,
        ..ExciteSettings::default()
    };
    let err = common::run(&s, Source::Estimate).expect_err("fixture only");
    println!("fixture only: {err}");
    assert!(err.to_string().contains("J_T") && err.to_string().contains("mu_k"));
}
