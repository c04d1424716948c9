//! Must-show 1: on noise-free simulated logs from known parameters, every identified parameter
//! is within 1 % of the truth — from the estimate channel of an ideal-sensor run (what ident
//! reads by default) and from the true /state.

mod common;

use sb_ident::Source;
use sb_ident::excitation::ExciteSettings;

#[test]
fn noise_free_logs_give_every_parameter_within_one_percent() {
    let s = ExciteSettings {
        ideal_sensors: true,
        ..ExciteSettings::default()
    };
    for source in [Source::Estimate, Source::State] {
        let id = common::run(&s, source).expect("identifiable");
        println!("noise-free, {source:?}:\n{}", id.table(Some(&s.params)));
        let (err, name) = common::worst(&id, &s);
        println!(
            "worst error {:.4} % ({name}); condition number {:.1}",
            100.0 * err,
            id.fit.condition_number
        );
        assert!(err < 0.01, "{name} off by {:.3} %", 100.0 * err);
        assert!(id.fit.condition_number.is_finite() && id.fit.condition_number < 1e4);
        // The unbounded fit is already physical here: the bounded one is the same.
        assert_eq!(id.bounded, id.unbounded);
    }
}
