//! Shared by the identification tests: run an excitation, identify from its messages.
#![allow(dead_code)]

use sb_ident::excitation::{ExciteSettings, excite};
use sb_ident::recording::{Setup, Source, from_messages};
use sb_ident::{IdentError, IdentSettings, Identification, Unknown, identify};

/// Excites with `s` and identifies from `source`.
pub fn run(s: &ExciteSettings, source: Source) -> Result<Identification, IdentError> {
    let ex = excite(s).expect("excitation runs");
    let p = s.params.build().unwrap();
    let segments = from_messages(&ex.messages(), source, &p, Setup::Edge);
    identify(&segments, &s.params, &IdentSettings::default())
}

/// Largest |relative error| of the bounded estimates against the truth, with its parameter.
pub fn worst(id: &Identification, s: &ExciteSettings) -> (f64, &'static str) {
    Unknown::ALL
        .iter()
        .map(|u| {
            let t = u.get(&s.params);
            ((id.bounded[u.index()] - t).abs() / t.abs(), u.name())
        })
        .fold((0.0, ""), |a, b| if b.0 > a.0 { b } else { a })
}
