//! The robot and the step as Foxglove's 3D panel draws them: one `foxglove.SceneUpdate` on
//! `/scene` at t = 0 with the bodies in their own frames, and a `foxglove.FrameTransforms` on
//! `/tf` at every control instant that moves those frames (JSON encoding; the JSON schemas
//! below use Foxglove's schema names and field names for the fields written).
//!
//! **Coordinates.** Foxglove's z is up: the model's plane XY (Fig. 2, origin at the centre of
//! the step edge, Y up; see [`sb_model::kinematics`]) is Foxglove's xz plane, y is the depth.
//! A direction at angle β from vertical, (sin β, cos β) in XY, is the x-axis of a frame rotated
//! by β − π/2 about y.
//!
//! **Frames** (children of `world`):
//! - `tread_assembly`: origin at the sprocket axis p_S, x along the tread direction
//!   d = (sin α, cos α), z along the outward normal n = (−cos α, sin α). Drawn in it: the belt
//!   around the two sprockets (a box from x = 0 to the tread length, 2r thick), the two sprockets
//!   (cylinders of radius r), the tread assemblies' centre of mass at x = L_T.
//! - `chassis`: origin at p_S, x along (sin θ, cos θ): a rod to the chassis centre of mass at
//!   x = L_C, and that centre of mass.
//! - `com`: the whole robot's centre of mass (translation only).
//!
//! In `world`: the step, a block whose top face is y = ρ for x ≤ 0 and whose riser is x = ρ
//! for y ≤ 0, the edge cylinder of radius ρ between them, and the lower floor at y = ρ − rise
//! (rise: the scenario's, or [`DEFAULT_RISE`]); for a staircase ([`Scene::with_stairs`]) each
//! further step the same, a run back and a rise up. A floating-base run's frames follow its
//! sprocket axis in the first step's frame (`p_S`), so the robot climbs the drawn stairs.

use core::f64::consts::FRAC_PI_2;
use std::fmt::Write as _;

use sb_model::kinematics::{pose, pose_at};
use sb_model::{Coords, Params};

use crate::log::{num, ns};

/// Topic of the scene.
pub const SCENE_TOPIC: &str = "/scene";
/// Topic of the frame transforms.
pub const TF_TOPIC: &str = "/tf";
/// The step rise drawn when the scenario sets none \[m\]: a common residential step.
pub const DEFAULT_RISE: f64 = 0.178;
/// Depth of the drawn bodies along y (the treads' width, for the picture only) \[m\].
const DEPTH: f64 = 0.12;

/// What the scene needs: the robot's dimensions and the step's rise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene {
    /// The simulated robot's parameters (r, ρ, L_T, L_C, the tread length, the masses).
    pub params: Params<f64>,
    /// Step rise \[m\].
    pub rise: f64,
    /// A staircase: (run \[m\], steps) — the step repeated a run back (−x) and a rise up
    /// (`switchblade stairs --steps N`); `None`: one step.
    pub stairs: Option<(f64, u32)>,
}

fn time(s: &mut String, t: f64) {
    let ns = ns(t);
    let _ = write!(s, r#"{{"sec":{},"nsec":{}}}"#, ns / 1_000_000_000, ns % 1_000_000_000);
}

fn vec3(s: &mut String, v: [f64; 3]) {
    s.push_str(r#"{"x":"#);
    num(s, v[0]);
    s.push_str(r#","y":"#);
    num(s, v[1]);
    s.push_str(r#","z":"#);
    num(s, v[2]);
    s.push('}');
}

/// The quaternion of a rotation by `angle` about y.
fn about_y(s: &mut String, angle: f64) {
    let (sin, cos) = (0.5 * angle).sin_cos();
    s.push_str(r#"{"x":0.0,"y":"#);
    num(s, sin);
    s.push_str(r#","z":0.0,"w":"#);
    num(s, cos);
    s.push('}');
}

/// A pose at `position` without rotation.
fn pose_json(s: &mut String, position: [f64; 3]) {
    s.push_str(r#"{"position":"#);
    vec3(s, position);
    s.push_str(r#","orientation":"#);
    about_y(s, 0.0);
    s.push('}');
}

fn color(s: &mut String, rgba: [f64; 4]) {
    let _ = write!(s, r#"{{"r":{:?},"g":{:?},"b":{:?},"a":{:?}}}"#, rgba[0], rgba[1], rgba[2], rgba[3]);
}

/// A box or sphere, axis-aligned in its frame: (centre, size, colour).
type Shape = ([f64; 3], [f64; 3], [f64; 4]);

fn shapes(s: &mut String, key: &str, list: &[Shape]) {
    let _ = write!(s, r#","{key}":["#);
    for (i, (centre, size, rgba)) in list.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str(r#"{"pose":"#);
        pose_json(s, *centre);
        s.push_str(r#","size":"#);
        vec3(s, *size);
        s.push_str(r#","color":"#);
        color(s, *rgba);
        s.push('}');
    }
    s.push(']');
}

/// A cylinder's axis is its z; the wheels and the edge lie along y (the depth), so each is
/// rotated by π/2 about x: (centre, diameter, colour).
type Wheel = ([f64; 3], f64, [f64; 4]);

fn wheels(s: &mut String, list: &[Wheel]) {
    s.push_str(r#","cylinders":["#);
    let half = core::f64::consts::FRAC_1_SQRT_2;
    for (i, (centre, diameter, rgba)) in list.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str(r#"{"pose":{"position":"#);
        vec3(s, *centre);
        s.push_str(r#","orientation":{"x":"#);
        num(s, half);
        s.push_str(r#","y":0.0,"z":0.0,"w":"#);
        num(s, half);
        s.push_str(r#"}},"size":"#);
        vec3(s, [*diameter, *diameter, DEPTH]);
        s.push_str(r#","bottom_scale":1.0,"top_scale":1.0,"color":"#);
        color(s, *rgba);
        s.push('}');
    }
    s.push(']');
}

/// One `foxglove.SceneEntity` (every array field present, as Foxglove writes them).
fn entity(s: &mut String, id: &str, frame: &str, locked: bool, cubes: &[Shape], spheres: &[Shape], cylinders: &[Wheel]) {
    s.push_str(r#"{"timestamp":"#);
    time(s, 0.0);
    let _ = write!(
        s,
        r#","frame_id":"{frame}","id":"{id}","lifetime":{{"sec":0,"nsec":0}},"frame_locked":{locked},"metadata":[],"arrows":[]"#
    );
    shapes(s, "cubes", cubes);
    shapes(s, "spheres", spheres);
    wheels(s, cylinders);
    s.push_str(r#","lines":[],"triangles":[],"texts":[],"models":[]}"#);
}

const STEP: [f64; 4] = [0.55, 0.55, 0.6, 1.0];
const TREAD: [f64; 4] = [0.15, 0.15, 0.15, 0.9];
const SPROCKET: [f64; 4] = [0.8, 0.55, 0.1, 1.0];
const CHASSIS: [f64; 4] = [0.1, 0.35, 0.8, 1.0];
const COM: [f64; 4] = [0.9, 0.1, 0.1, 1.0];

impl Scene {
    /// The scene of a robot with parameters `params` on a step of `rise` (default
    /// [`DEFAULT_RISE`]).
    #[must_use]
    pub fn new(params: Params<f64>, rise: Option<f64>) -> Self {
        Self { params, rise: rise.filter(|r| r.is_finite() && *r > 0.0).unwrap_or(DEFAULT_RISE), stairs: None }
    }

    /// The same scene with `steps` steps of run `run` \[m\] (one for `steps` ≤ 1).
    #[must_use]
    pub fn with_stairs(self, run: f64, steps: u32) -> Self {
        Self { stairs: (steps > 1 && run.is_finite() && run > 0.0).then_some((run, steps)), ..self }
    }

    /// The `/scene` message (at t = 0): the step in `world`, the bodies in their frames.
    #[must_use]
    pub fn scene_update(&self) -> String {
        let p = &self.params;
        let (rho, r, len) = (p.rho(), p.r(), p.tread_length());
        let floor = rho - self.rise;
        let mut s = String::from(r#"{"deletions":[],"entities":["#);
        // The step: the block under the top face, the block behind the riser, the edge, the
        // lower floor.
        let top = ([-0.3, 0.0, 0.5 * (rho + floor)], [0.6, 0.6, rho - floor], STEP);
        let riser = ([0.5 * rho, 0.0, 0.5 * floor], [rho, 0.6, -floor.min(0.0)], STEP);
        let lower = ([rho + 0.5, 0.0, floor - 0.005], [1.0, 0.6, 0.01], STEP);
        let mut blocks = vec![top, riser, lower];
        let mut edges = vec![([0.0, 0.0, 0.0], 2.0 * rho, STEP)];
        let (run, steps) = self.stairs.unwrap_or((0.0, 1));
        for k in 1..steps {
            // Step k: its edge a run back and a rise up per step, the block under its top face
            // down to the lower floor, the block behind its riser.
            let (cx, cy) = (-f64::from(k) * run, f64::from(k) * self.rise);
            blocks.push(([cx - 0.3, 0.0, 0.5 * (cy + rho + floor)], [0.6, 0.6, cy + rho - floor], STEP));
            blocks.push(([cx + 0.5 * rho, 0.0, cy + 0.5 * floor], [rho, 0.6, -floor.min(0.0)], STEP));
            edges.push(([cx, 0.0, cy], 2.0 * rho, STEP));
        }
        entity(&mut s, "step", "world", false, &blocks, &[], &edges);
        s.push(',');
        // Tread assembly: belt box, sprockets at both ends, centre of mass.
        let belt = ([0.5 * len, 0.0, 0.0], [len, DEPTH, 2.0 * r], TREAD);
        let tread_com = ([p.l_t(), 0.0, 0.0], [0.03, 0.03, 0.03], COM);
        entity(
            &mut s,
            "tread_assembly",
            "tread_assembly",
            true,
            &[belt],
            &[tread_com],
            &[([0.0, 0.0, 0.0], 2.0 * r, SPROCKET), ([len, 0.0, 0.0], 2.0 * r, SPROCKET)],
        );
        s.push(',');
        // Chassis: a rod to its centre of mass.
        let rod = ([0.5 * p.l_c(), 0.0, 0.0], [p.l_c(), 0.02, 0.02], CHASSIS);
        let chassis_com = ([p.l_c(), 0.0, 0.0], [0.05, 0.05, 0.05], CHASSIS);
        entity(&mut s, "chassis", "chassis", true, &[rod], &[chassis_com], &[]);
        s.push(',');
        entity(&mut s, "com", "com", true, &[], &[([0.0, 0.0, 0.0], [0.04, 0.04, 0.04], COM)], &[]);
        s.push_str("]}");
        s
    }

    /// The `/tf` message at time t for configuration q = (w, φ, α, θ), the sprocket axis at
    /// `sprocket` where the plant gives it (the floating base, on the edge or off it), else where
    /// q puts it on the edge.
    #[must_use]
    pub fn frame_transforms(&self, t: f64, q: &[f64; 4], sprocket: Option<&[f64; 2]>) -> String {
        let pose = match sprocket {
            Some(s) => pose_at(&self.params, nalgebra::Vector2::new(s[0], s[1]), q[2], q[3]),
            None => pose(&self.params, &Coords::from(*q)),
        };
        let at = |v: nalgebra::Vector2<f64>| [v.x, 0.0, v.y];
        let mut s = String::from(r#"{"transforms":["#);
        let frames = [
            ("tread_assembly", at(pose.sprocket), q[2] - FRAC_PI_2),
            ("chassis", at(pose.sprocket), q[3] - FRAC_PI_2),
            ("com", at(pose.com), 0.0),
        ];
        for (i, (child, translation, angle)) in frames.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            s.push_str(r#"{"timestamp":"#);
            time(&mut s, t);
            let _ = write!(s, r#","parent_frame_id":"world","child_frame_id":"{child}","translation":"#);
            vec3(&mut s, *translation);
            s.push_str(r#","rotation":"#);
            about_y(&mut s, *angle);
            s.push('}');
        }
        s.push_str("]}");
        s
    }
}

/// The JSON schema of `/scene` (`foxglove.SceneUpdate`): Foxglove's fields, as written here.
pub const SCENE_SCHEMA: &str = concat!(
    r##"{"title":"foxglove.SceneUpdate","type":"object","$defs":{"##,
    r##""time":{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}},"required":["sec","nsec"]},"##,
    r##""vector3":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}},"required":["x","y","z"]},"##,
    r##""quaternion":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}},"required":["x","y","z","w"]},"##,
    r##""pose":{"type":"object","properties":{"position":{"$ref":"#/$defs/vector3"},"orientation":{"$ref":"#/$defs/quaternion"}},"required":["position","orientation"]},"##,
    r##""color":{"type":"object","properties":{"r":{"type":"number","minimum":0,"maximum":1},"g":{"type":"number","minimum":0,"maximum":1},"b":{"type":"number","minimum":0,"maximum":1},"a":{"type":"number","minimum":0,"maximum":1}},"required":["r","g","b","a"]},"##,
    r##""shape":{"type":"object","properties":{"pose":{"$ref":"#/$defs/pose"},"size":{"$ref":"#/$defs/vector3"},"color":{"$ref":"#/$defs/color"}},"required":["pose","size","color"]},"##,
    r##""cylinder":{"type":"object","properties":{"pose":{"$ref":"#/$defs/pose"},"size":{"$ref":"#/$defs/vector3"},"bottom_scale":{"type":"number"},"top_scale":{"type":"number"},"color":{"$ref":"#/$defs/color"}},"required":["pose","size","bottom_scale","top_scale","color"]},"##,
    r##""entity":{"type":"object","properties":{"timestamp":{"$ref":"#/$defs/time"},"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":{"$ref":"#/$defs/time"},"frame_locked":{"type":"boolean"},"metadata":{"type":"array"},"arrows":{"type":"array"},"##,
    r##""cubes":{"type":"array","items":{"$ref":"#/$defs/shape"}},"spheres":{"type":"array","items":{"$ref":"#/$defs/shape"}},"cylinders":{"type":"array","items":{"$ref":"#/$defs/cylinder"}},"##,
    r##""lines":{"type":"array"},"triangles":{"type":"array"},"texts":{"type":"array"},"models":{"type":"array"}},"##,
    r##""required":["timestamp","frame_id","id","lifetime","frame_locked","metadata","arrows","cubes","spheres","cylinders","lines","triangles","texts","models"]}},"##,
    r##""properties":{"deletions":{"type":"array"},"entities":{"type":"array","items":{"$ref":"#/$defs/entity"}}},"required":["deletions","entities"]}"##
);

/// The JSON schema of `/tf` (`foxglove.FrameTransforms`): Foxglove's fields.
pub const TF_SCHEMA: &str = concat!(
    r##"{"title":"foxglove.FrameTransforms","type":"object","properties":{"transforms":{"type":"array","items":{"type":"object","properties":{"##,
    r##""timestamp":{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}},"required":["sec","nsec"]},"##,
    r##""parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"##,
    r##""translation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}},"required":["x","y","z"]},"##,
    r##""rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}},"required":["x","y","z","w"]}},"##,
    r##""required":["timestamp","parent_frame_id","child_frame_id","translation","rotation"]}}},"required":["transforms"]}"##
);
