//! The robot's round parts on a horizontal face (the floor or a step's tread face), in
//! floating-base coordinates (issue 16): the two sprockets with the belt around them, and the
//! chassis's passive wheel.
//!
//! The tread belt is the convex hull of the two sprocket circles (radius r): the drive sprocket
//! at p_S and the idler at p_F = p_S + ℓ d, ℓ = [`Params::tread_length`] = 2 L_T, d = (sin α,
//! cos α). The height of that hull above a face is the smaller of the two circles' heights, so
//! the belt touches a face at a sprocket's lowest point, and two point contacts (one per
//! sprocket) are the whole belt–face contact, including the belt lying flat (both at once).
//! At a sprocket's lowest point the belt is wrapped on the sprocket, so it moves with the rim:
//! the idler turns at φ̇ like the drive sprocket (same radius, same belt), and the slip of the
//! belt on the face along x is v_t = ẋ_centre − r φ̇.
//!
//! For a face at height h, with ẏ the rates:
//!
//! | contact | gap g | normal row J_n | tangent row J_t |
//! |---|---|---|---|
//! | drive sprocket | y − r − h | (0, 1, 0, 0, 0) | (1, 0, 0, −r, 0) |
//! | idler | y + ℓ cos α − r − h | (0, 1, −ℓ sin α, 0, 0) | (1, 0, ℓ cos α, −r, 0) |
//! | chassis wheel | y + L_W cos θ − r_W − h | (0, 1, 0, 0, −L_W sin θ) | none (a free wheel) |
//!
//! and the rate terms J̇ ż: idler −ℓ cos α α̇² (normal), −ℓ sin α α̇² (tangent); wheel
//! −L_W cos θ θ̇²; the drive sprocket's rows are constant. The wheel (at L_W along the chassis
//! from the sprocket axis, radius r_W) is not in Table I; [`ChassisWheel`] holds it.
//! `crates/sb-model/tests/floor_contact.rs` checks rows and rate terms against finite
//! differences and the belt's velocity against the bodies' motion.

use crate::floating_base::FbCoords;
use crate::{Params, Real};

/// The chassis's passive wheel: not in Table I (§II describes the chassis's wheels, not their
/// size or place).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChassisWheel<T: Real> {
    /// Distance of the wheel's axle from the sprocket axis along the chassis, L_W \[m\].
    pub offset: T,
    /// Wheel radius r_W \[m\].
    pub radius: T,
}

/// Which round part touches the face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoundPart {
    /// The drive sprocket, at the sprocket axis p_S.
    DriveSprocket,
    /// The idler at the tread assembly's far end, p_S + ℓ d.
    Idler,
    /// The chassis's passive wheel.
    Wheel,
}

/// One round part against a face: gap, rows and rate terms (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceContact<T: Real> {
    /// Gap g \[m\].
    pub gap: T,
    /// Normal row J_n.
    pub normal: FbCoords<T>,
    /// J̇_n ż \[m/s²\].
    pub normal_rate: T,
    /// Tangent row J_t and J̇_t ż: `None` for the free wheel, which carries no tangential force.
    pub tangent: Option<(FbCoords<T>, T)>,
    /// x of the contact point \[m\] (where on the face it touches).
    pub x: T,
}

/// `part` on the horizontal face at height `h` \[m\], at state (z, ż).
#[must_use]
pub fn face_contact<T: Real>(p: &Params<T>, wheel: &ChassisWheel<T>, part: RoundPart, h: T, z: &FbCoords<T>, zd: &FbCoords<T>) -> FaceContact<T> {
    let (z0, one) = (T::zero(), T::one());
    let r = p.r();
    match part {
        RoundPart::DriveSprocket => FaceContact {
            gap: z[1] - r - h,
            normal: FbCoords::new(z0, one, z0, z0, z0),
            normal_rate: z0,
            tangent: Some((FbCoords::new(one, z0, z0, -r, z0), z0)),
            x: z[0],
        },
        RoundPart::Idler => {
            let l = p.tread_length();
            let (sa, ca) = z[2].sin_cos();
            let ad2 = zd[2] * zd[2];
            FaceContact {
                gap: z[1] + l * ca - r - h,
                normal: FbCoords::new(z0, one, -l * sa, z0, z0),
                normal_rate: -l * ca * ad2,
                tangent: Some((FbCoords::new(one, z0, l * ca, -r, z0), -l * sa * ad2)),
                x: z[0] + l * sa,
            }
        }
        RoundPart::Wheel => {
            let (st, ct) = z[4].sin_cos();
            let lw = wheel.offset;
            FaceContact {
                gap: z[1] + lw * ct - wheel.radius - h,
                normal: FbCoords::new(z0, one, z0, z0, -lw * st),
                normal_rate: -lw * ct * zd[4] * zd[4],
                tangent: None,
                x: z[0] + lw * st,
            }
        }
    }
}
