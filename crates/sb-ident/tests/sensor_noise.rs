//! Must-show 2: from what the robot logs with the sensor models (encoder quantization, IMU
//! noise, estimator lag) every parameter is within 10 % of the truth, and the bounded fit never
//! returns a negative inertia or friction — also for a robot whose true chassis friction and
//! sprocket-motor inertia are near zero, where the unbounded fit does go negative.

mod common;

use sb_ident::Source;
use sb_ident::Unknown;
use sb_ident::excitation::ExciteSettings;
use sb_ident::unknowns::Bound;

#[test]
fn modelled_sensors_give_every_parameter_within_ten_percent() {
    for seed in 1..=5 {
        let s = ExciteSettings {
            seed,
            ..ExciteSettings::default()
        };
        let id = common::run(&s, Source::Estimate).expect("identifiable");
        println!(
            "modelled sensors, seed {seed}:\n{}",
            id.table(Some(&s.params))
        );
        let (err, name) = common::worst(&id, &s);
        println!(
            "seed {seed}: worst error {:.2} % ({name}); condition number {:.1}",
            100.0 * err,
            id.fit.condition_number
        );
        assert!(
            err < 0.10,
            "seed {seed}: {name} off by {:.2} %",
            100.0 * err
        );
        assert!(id.bounded.iter().all(|&v| v >= 0.0));
    }
}

#[test]
fn the_bounded_fit_stays_physical_where_the_unbounded_one_does_not() {
    // A robot with (almost) no chassis friction and a tiny sprocket-motor inertia: their
    // unbounded estimates scatter around zero.
    // Each unbounded c_T is a draw of width ~1e-2 around ~1e-3, negative about a third of the
    // time: 10 seeds make a case without any negative (which would not test the bounds) unlikely
    // (4 seeds were not enough: a 1-ulp change in the simulator's sine gave none).
    let mut negative_unbounded = 0;
    for seed in 1..=10 {
        let mut s = ExciteSettings {
            seed,
            ..ExciteSettings::default()
        };
        s.params.c_t = 0.0;
        s.params.c_s = 0.0;
        s.params.j_sm = 1e-6;
        let id = common::run(&s, Source::Estimate).expect("identifiable");
        let negatives: Vec<&str> = Unknown::ALL
            .iter()
            .filter(|u| id.unbounded[u.index()] < 0.0)
            .map(|u| u.name())
            .collect();
        println!(
            "seed {seed}: unbounded negative: {negatives:?}\n{}",
            id.table(Some(&s.params))
        );
        negative_unbounded += negatives.len();
        for u in Unknown::ALL {
            let v = id.bounded[u.index()];
            match u.bound() {
                Bound::Positive => assert!(v > 0.0, "seed {seed}: bounded {} = {v}", u.name()),
                Bound::NonNegative => assert!(v >= 0.0, "seed {seed}: bounded {} = {v}", u.name()),
            }
        }
        // The file it would write validates.
        id.builder()
            .build::<f64>()
            .expect("bounded estimates are valid parameters");
    }
    println!("unbounded negatives over 10 seeds: {negative_unbounded}");
    assert!(
        negative_unbounded > 0,
        "the case did not exercise the bounds"
    );
}
