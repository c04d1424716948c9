//! Table II in trend (§IV-D): with the friction compensator the RMS of the tread error and of
//! the tread rate drop by at least 20%, while RMS u₁ changes by less than 20% — with ideal
//! sensors and with the sensor models.

use sb_sim::scenario::{Kind, Scenario, simulate};

#[test]
fn the_compensator_reduces_tread_error_and_rate_without_more_effort() {
    for ideal in [true, false] {
        let row = |a_s: f64| {
            let mut s = Scenario::preset(Kind::Balance);
            s.ideal_sensors = ideal;
            s.compensator.0 = a_s;
            let o = simulate(&s).unwrap();
            assert!(o.run.end.completed());
            o.run.trace.table_two()
        };
        let off = row(0.0);
        let on = row(0.06);
        println!("ideal={ideal} a_S=0: {off:?}\nideal={ideal} a_S=0.06: {on:?}");
        assert!(on.rms_tread_error < 0.8 * off.rms_tread_error);
        assert!(on.rms_tread_rate < 0.8 * off.rms_tread_rate);
        assert!((on.rms_u1 / off.rms_u1 - 1.0).abs() < 0.2);
        // Same order as the paper's simulation row (0.053/0.466/0.159 and 0.038/0.326/0.161).
        for (v, paper) in [(off.rms_tread_error, 0.053), (off.rms_tread_rate, 0.466), (off.rms_u1, 0.159)] {
            assert!(v > paper / 10.0 && v < paper * 10.0, "{v} vs paper {paper}");
        }
    }
}
