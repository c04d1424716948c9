//! The round parts on a face (`sb_model::floor_contact`, issue 16) against finite differences
//! and the bodies' motion:
//! - the normal row is the gap's gradient, and the rate terms are the rows' derivatives along
//!   the motion (central differences over random states);
//! - the belt's slip on the face is the velocity of the sprocket's (or idler's) lowest rim point,
//!   from the centre's motion and the rim turning at φ̇; the contact point's x is the centre's.

use proptest::prelude::*;
use sb_model::Params;
use sb_model::floating_base::FbCoords;
use sb_model::floor_contact::{ChassisWheel, RoundPart, face_contact};

const PARTS: [RoundPart; 3] = [RoundPart::DriveSprocket, RoundPart::Idler, RoundPart::Wheel];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn rows_rate_terms_and_slip(
        z in prop::array::uniform5(-3.0..3.0f64), zd in prop::array::uniform5(-5.0..5.0f64),
        h in -0.2..0.2f64, part in 0..3usize,
    ) {
        let p = Params::<f64>::switchblade();
        let wheel = ChassisWheel { offset: 0.2, radius: 0.03 };
        let part = PARTS[part];
        let (z, zd) = (FbCoords::from(z), FbCoords::from(zd));
        let c = face_contact(&p, &wheel, part, h, &z, &zd);
        let eps = 1e-6;
        for k in 0..5 {
            let mut dz = FbCoords::zeros();
            dz[k] = eps;
            let gp = face_contact(&p, &wheel, part, h, &(z + dz), &zd).gap;
            let gm = face_contact(&p, &wheel, part, h, &(z - dz), &zd).gap;
            prop_assert!(((gp - gm) / (2.0 * eps) - c.normal[k]).abs() < 1e-8, "dg/dz{}", k);
        }
        let dt = 1e-6;
        let cp = face_contact(&p, &wheel, part, h, &(z + zd * dt), &zd);
        let cm = face_contact(&p, &wheel, part, h, &(z - zd * dt), &zd);
        let scale = zd.amax() * zd.amax() + 1.0;
        let jn_dot = (cp.normal - cm.normal).dot(&zd) / (2.0 * dt);
        prop_assert!((jn_dot - c.normal_rate).abs() < 1e-6 * scale);
        // The contact point's x moves with the centre (the lowest point of a circle).
        let x_rate = (cp.x - cm.x) / (2.0 * dt);
        match (c.tangent, cp.tangent, cm.tangent) {
            (Some((jt, rate)), Some((jp, _)), Some((jm, _))) => {
                let jt_dot = (jp - jm).dot(&zd) / (2.0 * dt);
                prop_assert!((jt_dot - rate).abs() < 1e-6 * scale);
                // Rim point at (0, −r) from the centre, the rim turning at φ̇: ẋ_centre − r φ̇.
                let slip = x_rate - p.r() * zd[3];
                prop_assert!((jt.dot(&zd) - slip).abs() < 1e-6 * scale, "slip {} vs {}", jt.dot(&zd), slip);
            }
            (None, None, None) => prop_assert_eq!(part, RoundPart::Wheel),
            _ => prop_assert!(false, "tangent row appears and disappears"),
        }
    }
}

#[test]
fn a_flat_tread_touches_with_both_sprockets() {
    let p = Params::<f64>::switchblade();
    let wheel = ChassisWheel { offset: 0.2, radius: 0.03 };
    // α = 90°: the assembly horizontal, its axis at height r above the face.
    let z = FbCoords::new(0.1, p.r(), core::f64::consts::FRAC_PI_2, 0.0, 0.0);
    let zd = FbCoords::zeros();
    let near = face_contact(&p, &wheel, RoundPart::DriveSprocket, 0.0, &z, &zd);
    let far = face_contact(&p, &wheel, RoundPart::Idler, 0.0, &z, &zd);
    assert!(near.gap.abs() < 1e-15 && far.gap.abs() < 1e-15);
    assert!((far.x - near.x - p.tread_length()).abs() < 1e-15);
}
