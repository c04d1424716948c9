//! Params: Table I as data, and every kind of invalid value rejected with its own error.

use sb_model::params::TABLE_I_TOTAL_MASS;
use sb_model::{ParamError, Params, ParamsBuilder};

#[test]
fn table_one_parts_add_up_to_the_printed_total_mass() {
    let p = Params::<f64>::switchblade();
    assert!((p.m() - TABLE_I_TOTAL_MASS).abs() < 1e-12, "m = {}", p.m());
}

#[test]
fn table_one_values_are_the_printed_ones() {
    let p = Params::<f64>::switchblade();
    let printed = [
        (p.m_c(), 3.662),
        (p.m_t(), 1.828),
        (p.m_s(), 0.090),
        (p.l_c(), 0.122),
        (p.l_t(), 0.126),
        (p.r(), 0.066),
        (p.rho(), 0.011),
        (p.mu_k(), 0.216),
        (p.c_t(), 2.261),
        (p.sigma_s(), 4.127),
        (p.zeta_s(), 0.187),
        (p.sigma_t(), 31.595),
        (p.zeta_t(), 13.478),
        (p.j_sm(), 0.002),
        (p.j_tm(), 0.645),
        (p.j_c(), 0.065),
        (p.j_t(), 0.022),
        (p.j_s(), 0.001),
    ];
    for (got, want) in printed {
        assert_eq!(got, want);
    }
    assert_eq!(p.tread_length(), 2.0 * p.l_t());
}

fn build_with(name: &str, value: f64) -> Result<Params<f64>, ParamError> {
    let mut b = ParamsBuilder::default();
    b.set(name, value)?;
    b.build()
}

#[test]
fn each_kind_of_bad_value_gets_its_own_error() {
    assert!(matches!(build_with("m_C", -1.0), Err(ParamError::NonPositiveMass { name: "m_C", .. })));
    assert!(matches!(build_with("m_S", 0.0), Err(ParamError::NonPositiveMass { name: "m_S", .. })));
    assert!(matches!(build_with("L_T", 0.0), Err(ParamError::NonPositiveLength { name: "L_T", .. })));
    assert!(matches!(build_with("r", -0.1), Err(ParamError::NonPositiveLength { name: "r", .. })));
    assert!(matches!(build_with("J_C", 0.0), Err(ParamError::NonPositiveInertia { name: "J_C", .. })));
    assert!(matches!(build_with("sigma_T", -3.0), Err(ParamError::NonPositiveStallTorque { name: "sigma_T", .. })));
    assert!(matches!(build_with("rho", -0.001), Err(ParamError::NegativeEdgeRadius { .. })));
    assert!(matches!(build_with("mu_k", -0.2), Err(ParamError::NegativeFriction { name: "mu_k", .. })));
    assert!(matches!(build_with("c_T", -1.0), Err(ParamError::NegativeFriction { name: "c_T", .. })));
    assert!(matches!(build_with("zeta_S", -1.0), Err(ParamError::NegativeDamping { name: "zeta_S", .. })));
    assert!(matches!(build_with("g", 0.0), Err(ParamError::NonPositiveGravity { .. })));
    assert!(matches!(build_with("J_T", f64::NAN), Err(ParamError::NotFinite { name: "J_T", .. })));
    assert!(matches!(build_with("L_C", f64::INFINITY), Err(ParamError::NotFinite { name: "L_C", .. })));
    assert_eq!(build_with("no_such_thing", 1.0), Err(ParamError::UnknownName));
}

#[test]
fn zero_is_allowed_where_physical() {
    for name in ["rho", "mu_k", "c_T", "zeta_S", "zeta_T"] {
        assert!(build_with(name, 0.0).is_ok(), "{name} = 0 should be accepted");
    }
}

#[test]
fn values_too_large_for_f32_are_rejected_in_f32_only() {
    let mut b = ParamsBuilder::default();
    b.set("J_TM", 1e300).unwrap();
    assert!(b.build::<f64>().is_ok());
    assert!(matches!(b.build::<f32>(), Err(ParamError::NotFinite { name: "J_TM", .. })));
}

#[test]
fn every_name_round_trips_and_messages_name_the_parameter() {
    let b = ParamsBuilder::default();
    for name in ParamsBuilder::NAMES {
        assert!(b.get(name).is_some(), "{name}");
    }
    let err = build_with("m_T", -2.0).unwrap_err();
    let msg = format!("{err}");
    assert!(msg.contains("m_T") && msg.contains("-2"), "{msg}");
    let p = Params::<f64>::switchblade();
    assert_eq!(p.cast::<f32>().unwrap().cast::<f64>().unwrap().m_c(), f64::from(3.662f32));
}
