//! The design's optional `landing` section: the rigid-body landing model (attitude, drift, the
//! bags' positions under the airframe, friction, crew seats and the airframe points that must
//! stay off the ground), with its defaults and validation. `run::model` compiles it and
//! `run::simulation` runs it; without the section the vertical model of the paper runs.
//!
//! Frames (ISO 8855, SI): the **body frame** has its origin at the centre of gravity, `x`
//! forward (nose), `y` to the left (port wing), `z` up through the canopy. The **ground frame**
//! has `z` along the ground's normal and `x` along the aircraft's heading at touch-down. Pitch is
//! positive nose-up, roll positive right wing down, yaw positive nose-left.

use crate::document::problem::{Checker, Problem, fmt_value};
use crate::physics::bag::Bag;
use serde::{Deserialize, Serialize};

/// Largest number of strips a bag may be cut into.
pub const MAX_STRIPS: usize = 256;

/// A landing is at rest while its CG moves slower than this (m/s), 1 cm/s, and it turns
/// slower than [`REST_RATE`], for [`REST_TIME`]: the run then ends, settled
/// ([`Landing::settle_time_s`]). The one definition of rest; a landing cut off by its settling
/// time while still moving faster is flagged in its summary.
pub const REST_SPEED: f64 = 0.01;

/// A landing is at rest while it turns slower than this (rad/s): 0.01 rad/s, 0.573°/s
/// ([`REST_SPEED`]).
pub const REST_RATE: f64 = 0.01;

/// How long a landing must stay at rest ([`REST_SPEED`], [`REST_RATE`]) for the run to end,
/// settled (s): 50 ms.
pub const REST_TIME: f64 = 0.05;

/// The rigid-body landing model's inputs, saved as `landing: Some((...))`. Omitted fields take
/// the defaults below.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Landing {
    /// Where the numbers come from. Default empty.
    pub description: String,
    /// The airframe as a rigid body. Default: [`RigidBody::default`].
    pub body: RigidBody,
    /// Where each bag sits under the body, by bag name; every bag needs one. Default empty.
    pub mounts: Vec<Mount>,
    /// Attitude and motion at the first touch. Default: level, no drift, no rates.
    pub touchdown: Touchdown,
    /// The ground. Default: flat grass.
    pub ground: Ground,
    /// Crew seats whose acceleration is reported. Default empty.
    pub seats: Vec<BodyPoint>,
    /// Airframe points that must stay above the ground (nose, tail, wing tips, propeller tip).
    /// Touching the ground is a strike; after it the point bears on the ground as a stiff
    /// contact. Default empty.
    pub points: Vec<BodyPoint>,
    /// Strips each bag is cut into along its axis (–). Default 16: the TL Stream's drift case
    /// moves by under 1e-3 against a 4× finer cut (docs/landing.md, "Strips").
    pub strips: usize,
    /// How long the landing is followed after the stroke ends, at most (s): pitch, roll,
    /// slide, strikes and tip-over are judged over the stroke and this time. The landing ends
    /// earlier once the body has come to rest (the CG under [`REST_SPEED`], 1 cm/s, and the
    /// rotation under [`REST_RATE`], 0.01 rad/s = 0.573°/s, for [`REST_TIME`], 50 ms) or
    /// tipped past 90°. Default 1.5.
    pub settle_time_s: f64,
    /// The rescue canopy still pulling after touch-down. Default `None`: the canopy is
    /// assumed gone at the first touch (collapsed or released), as the vertical model has it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canopy: Option<CanopyPull>,
}

impl Default for Landing {
    fn default() -> Self {
        Self {
            description: String::new(),
            body: RigidBody::default(),
            mounts: Vec::new(),
            touchdown: Touchdown::default(),
            ground: Ground::default(),
            seats: Vec::new(),
            points: Vec::new(),
            strips: 16,
            settle_time_s: 1.5,
            canopy: None,
        }
    }
}

/// The rescue canopy after touch-down: still inflated in the wind, it drags the aircraft by
/// its risers until it collapses or a riser release cuts it away. `run::model::landing` applies it
/// as the quasi-steady drag of the wind relative to the riser attachment, horizontal only,
/// `F = ½·ρ·(C_D·S)·φ·|w − v_p|·(w − v_p)`, with the canopy's share of its drag area
/// `φ = exp(−t/τ)` after touch-down (0 after a release).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CanopyPull {
    /// Drag area `C_D·S` of the inflated canopy against the horizontal wind (m²). Default 196:
    /// the rescue section's default canopy (245 m² at `C_D0` = 0.8, a 7.0 m/s descent at
    /// 600 kg), taking the descent's drag coefficient for the sideways wind (an assumption;
    /// a round canopy blown over on its side presents less).
    pub drag_area_m2: f64,
    /// Wind speed over the ground (m/s). Default `None`: the touch-down drift speed (the
    /// canopy drifted with the wind, so the aircraft touches down at the wind's speed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_speed_mps: Option<f64>,
    /// Direction the wind blows towards, from the heading towards the left (degrees), the
    /// drift's convention. Default `None`: the drift's direction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_direction_deg: Option<f64>,
    /// Forward position of the riser attachment from the CG (m). Default 0 (an assumption:
    /// rescue systems are fixed to the cabin's main frame, close above the CG).
    pub riser_x_m: f64,
    /// Leftward position of the riser attachment (m). Default 0.
    pub riser_y_m: f64,
    /// Height of the riser attachment above the CG (m). Default 0.6 (an assumption: the top
    /// of the fuselage behind the cabin).
    pub riser_z_m: f64,
    /// Time constant `τ` of the canopy's collapse after touch-down (s). Default 3 (an
    /// assumption: a round canopy that settles over a few seconds once the load is off it;
    /// in a strong wind it keeps flying, so make it long).
    pub collapse_time_s: f64,
    /// Time after touch-down at which a riser release cuts the canopy away (s). Default
    /// `None`: no release.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub release_time_s: Option<f64>,
}

impl Default for CanopyPull {
    fn default() -> Self {
        Self {
            drag_area_m2: 196.0,
            wind_speed_mps: None,
            wind_direction_deg: None,
            riser_x_m: 0.0,
            riser_y_m: 0.0,
            riser_z_m: 0.6,
            collapse_time_s: 3.0,
            release_time_s: None,
        }
    }
}

impl CanopyPull {
    /// The drag constant `k = ½·ρ·C_D·S` (kg/m) of the inflated canopy in air of density
    /// `rho` (kg/m³): the pull is `k·φ·|u|·u` ([`crate::physics::parachute::canopy_pull`]).
    pub fn drag_constant(&self, rho: f64) -> f64 {
        0.5 * rho * self.drag_area_m2
    }

    /// The pull of the fully inflated canopy on a body at rest in the ground wind of the
    /// touch-down `t`, `½·ρ·C_D·S·w²` (N), in air of density `rho` (kg/m³).
    pub fn full_pull_n(&self, t: &Touchdown, rho: f64) -> f64 {
        let (w, _) = self.wind(t);
        crate::physics::parachute::canopy_pull(
            self.drag_constant(rho),
            1.0,
            nalgebra::Vector2::new(w, 0.0),
        )
        .norm()
    }

    /// The wind over the ground `(speed, direction)` (m/s, degrees) for the touch-down `t`.
    pub fn wind(&self, t: &Touchdown) -> (f64, f64) {
        (
            self.wind_speed_mps.unwrap_or(t.drift_speed_mps),
            self.wind_direction_deg.unwrap_or(t.drift_direction_deg),
        )
    }
}

/// The airframe's inertia about its centre of gravity (the mass is the payload's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RigidBody {
    /// Roll moment of inertia `I_xx` about the body `x` axis through the CG (kg·m²).
    /// Default 500: the TL Stream estimate of `presets/tl-stream-level.ron` (Roskam's Cessna
    /// 172 data scaled by mass and by span or length squared).
    pub ixx_kg_m2: f64,
    /// Pitch moment of inertia `I_yy` (kg·m²). Default 670 (as `I_xx`).
    pub iyy_kg_m2: f64,
    /// Yaw moment of inertia `I_zz` (kg·m²). Default 1100 (as `I_xx`).
    pub izz_kg_m2: f64,
    /// Product of inertia `I_xz = ∫x·z dm` (kg·m²). Default 0.
    pub ixz_kg_m2: f64,
}

impl Default for RigidBody {
    fn default() -> Self {
        Self {
            ixx_kg_m2: 500.0,
            iyy_kg_m2: 670.0,
            izz_kg_m2: 1100.0,
            ixz_kg_m2: 0.0,
        }
    }
}

/// Where one bag is attached: the centre of its top (the line along which it presses on the
/// body) in the body frame, and the direction of its axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Mount {
    /// The bag's name. Default empty.
    pub bag: String,
    /// Forward position of the bag's centre from the CG (m). Default 0.
    pub x_m: f64,
    /// Leftward position (m). Default 0.
    pub y_m: f64,
    /// Height of the bag's top (the attachment plane) above the CG, negative below (m).
    /// Default −0.3.
    pub z_m: f64,
    /// Direction of the bag's axis in the body's `x`–`y` plane, from `x` towards `y`
    /// (degrees): 0 along the fuselage, 90 across it. Default 0.
    pub axis_deg: f64,
}

impl Default for Mount {
    fn default() -> Self {
        Self {
            bag: String::new(),
            x_m: 0.0,
            y_m: 0.0,
            z_m: -0.3,
            axis_deg: 0.0,
        }
    }
}

/// A named point fixed to the body (a seat, the nose, a wing tip), in the body frame (m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BodyPoint {
    /// Name, e.g. "pilot" or "left wing tip". Default empty.
    pub name: String,
    /// Forward of the CG (m). Default 0.
    pub x_m: f64,
    /// Left of the CG (m). Default 0.
    pub y_m: f64,
    /// Above the CG (m). Default 0.
    pub z_m: f64,
}

impl Default for BodyPoint {
    fn default() -> Self {
        Self {
            name: String::new(),
            x_m: 0.0,
            y_m: 0.0,
            z_m: 0.0,
        }
    }
}

/// The motion at the first touch. The vertical speed is the design's impact speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Touchdown {
    /// Horizontal drift speed over the ground (m/s): the wind carries the canopy. Default 0.
    pub drift_speed_mps: f64,
    /// Direction of the drift from the nose towards the left wing (degrees): 0 nose-first, 90
    /// moving to the left, 180 tail-first. Default 0.
    pub drift_direction_deg: f64,
    /// Pitch, nose-up positive (degrees). Default 0.
    pub pitch_deg: f64,
    /// Roll (bank), right wing down positive (degrees). Default 0.
    pub roll_deg: f64,
    /// Pitch rate, nose-up positive (degrees/s). Default 0.
    pub pitch_rate_dps: f64,
    /// Roll rate, right wing going down positive (degrees/s). Default 0.
    pub roll_rate_dps: f64,
    /// Yaw rate, nose going left positive (degrees/s). Default 0.
    pub yaw_rate_dps: f64,
    /// CG height above the ground at the first instant (m), to start from a given state (a
    /// body already resting on its bags, or on its airframe points). The bags hold the gas of
    /// their initial gauge pressure at the inflated volume, compressed isentropically to
    /// where they start. Default `None`: the lowest bag strip just touches.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cg_height_m: Option<f64>,
    /// Vertical CG speed at the first instant, up positive (m/s). Default `None`: the design's
    /// impact speed, downward.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vertical_speed_mps: Option<f64>,
}

impl Default for Touchdown {
    fn default() -> Self {
        Self {
            drift_speed_mps: 0.0,
            drift_direction_deg: 0.0,
            pitch_deg: 0.0,
            roll_deg: 0.0,
            pitch_rate_dps: 0.0,
            roll_rate_dps: 0.0,
            yaw_rate_dps: 0.0,
            cg_height_m: None,
            vertical_speed_mps: None,
        }
    }
}

/// The ground: a plane, possibly sloped, with Coulomb friction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Ground {
    /// Coulomb friction coefficient of bag fabric and airframe on the ground (–). Default 0.5:
    /// an assumption for coated fabric on short grass, between the 0.3–0.4 of PVC-coated
    /// fabric on wet grass and the 0.6–0.7 on dry soil or concrete (typical values for
    /// polymer-coated textiles; measure for your fabric).
    pub friction: f64,
    /// Speed below which friction is regularised, `F = μ·N·v/√(v² + v_ε²)` (m/s). Default 0.05.
    pub friction_speed_mps: f64,
    /// Slope of the ground (degrees). Default 0.
    pub slope_deg: f64,
    /// Direction in which the ground falls, from the heading towards the left (degrees).
    /// Default 0.
    pub downhill_deg: f64,
    /// Stiffness of an airframe point (or a flattened bag) bearing on the ground (N/m).
    /// Default 1e6 (an assumption: a composite skin on firm soil, 6 mm under the TL Stream's
    /// weight).
    pub contact_stiffness_n_per_m: f64,
    /// Damping ratio of that contact against the whole body's mass (–). Default 0.3.
    pub contact_damping_ratio: f64,
}

impl Default for Ground {
    fn default() -> Self {
        Self {
            friction: 0.5,
            friction_speed_mps: 0.05,
            slope_deg: 0.0,
            downhill_deg: 0.0,
            contact_stiffness_n_per_m: 1e6,
            contact_damping_ratio: 0.3,
        }
    }
}

impl Landing {
    /// A landing section for a payload of `mass_kg` on `bags` with every bag mounted side by
    /// side across the fuselage 0.3 m below the CG, axes along it, and inertia from the mass
    /// as a uniform 6 × 9 × 1.5 m box (`I = m·(b² + c²)/12`): a start for editing, not data.
    /// [`crate::document::design::Design`] has it for its own bags as `Landing::for_design`.
    pub fn for_bags(mass_kg: f64, bags: &[Bag]) -> Self {
        let m = mass_kg;
        let widths: Vec<f64> = bags.iter().map(|b| bag_width(&b.shape)).collect();
        let total: f64 = widths.iter().sum();
        let mut y = total / 2.0;
        let mounts = bags
            .iter()
            .zip(&widths)
            .map(|(b, w)| {
                let m = Mount {
                    bag: b.name.clone(),
                    y_m: y - w / 2.0,
                    ..Mount::default()
                };
                y -= w;
                m
            })
            .collect();
        let (lx, ly, lz) = (6.0, 9.0, 1.5);
        Self {
            body: RigidBody {
                ixx_kg_m2: m * (ly * ly + lz * lz) / 12.0,
                iyy_kg_m2: m * (lx * lx + lz * lz) / 12.0,
                izz_kg_m2: m * (lx * lx + ly * ly) / 12.0,
                ixz_kg_m2: 0.0,
            },
            mounts,
            seats: vec![BodyPoint {
                name: "pilot".into(),
                z_m: 0.2,
                ..BodyPoint::default()
            }],
            ..Self::default()
        }
    }

    /// The mount of the bag named `name`.
    pub fn mount(&self, name: &str) -> Option<&Mount> {
        self.mounts.iter().find(|m| m.bag == name)
    }
}

/// Length of a bag along its axis (m): the box's length, the cylinders' and the semicylinder's
/// axial length, the vertical cylinder's and the pillow's diameter; a table bag counts as a
/// square of its inflated volume over its height.
pub fn bag_length(s: &crate::physics::shape::Shape) -> f64 {
    use crate::physics::shape::Shape;
    match s {
        Shape::Box { length_m, .. } => *length_m,
        Shape::VerticalCylinder { diameter_m, .. } | Shape::Pillow { diameter_m, .. } => {
            *diameter_m
        }
        Shape::HorizontalCylinder { length_m, .. } | Shape::Semicylinder { length_m, .. } => {
            *length_m
        }
        Shape::Table { .. } => (s.initial_volume() / s.initial_height().max(1e-9)).sqrt(),
    }
}

/// Width of a bag across its axis (m), for drawing and default placement: the box's width, the
/// cylinders' diameters, the semicylinder's `2·R`; a table bag as [`bag_length`].
pub fn bag_width(s: &crate::physics::shape::Shape) -> f64 {
    use crate::physics::shape::Shape;
    match s {
        Shape::Box { width_m, .. } => *width_m,
        Shape::VerticalCylinder { diameter_m, .. }
        | Shape::Pillow { diameter_m, .. }
        | Shape::HorizontalCylinder { diameter_m, .. } => *diameter_m,
        Shape::Semicylinder { radius_m, .. } => 2.0 * radius_m,
        Shape::Table { .. } => bag_length(s),
    }
}

/// Upper bound on any body dimension (m).
const MAX_SIZE_M: f64 = 1.0e3;

/// Checks a design's landing section `l` against its `bags` (`landing.…`);
/// [`crate::document::design::Design::validate`] calls it, and checks the landing's criteria.
pub fn validate_landing(l: &Landing, bags: &[Bag], out: &mut Vec<Problem>) {
    let mut c = Checker(Vec::new());
    let b = &l.body;
    let ok = c.positive_max("landing.body.ixx_kg_m2", b.ixx_kg_m2, 1e9, "kg·m²")
        & c.positive_max("landing.body.iyy_kg_m2", b.iyy_kg_m2, 1e9, "kg·m²")
        & c.positive_max("landing.body.izz_kg_m2", b.izz_kg_m2, 1e9, "kg·m²")
        & c.range("landing.body.ixz_kg_m2", b.ixz_kg_m2, -1e9, 1e9, "kg·m²");
    if ok {
        // A physical inertia tensor: positive definite and the triangle inequalities.
        let (a, bb, cc) = (b.ixx_kg_m2, b.iyy_kg_m2, b.izz_kg_m2);
        if a + bb < cc || bb + cc < a || a + cc < bb {
            c.push(
                "landing.body",
                format!(
                    "the moments of inertia must satisfy the triangle inequality (each at most the sum of the other two), got I_xx {}, I_yy {}, I_zz {}",
                    fmt_value(a),
                    fmt_value(bb),
                    fmt_value(cc)
                ),
            );
        } else if a * cc - b.ixz_kg_m2 * b.ixz_kg_m2 <= 0.0 {
            c.push(
                "landing.body.ixz_kg_m2",
                format!(
                    "makes the inertia tensor singular: I_xz² must be below I_xx·I_zz, got {}",
                    fmt_value(b.ixz_kg_m2)
                ),
            );
        }
    }
    for (i, m) in l.mounts.iter().enumerate() {
        let p = format!("landing.mounts[{i}]");
        if !bags.iter().any(|bag| bag.name == m.bag) {
            c.push(
                format!("{p}.bag"),
                format!("names no bag of the design: \"{}\"", m.bag),
            );
        } else if l.mounts[..i].iter().any(|o| o.bag == m.bag) {
            c.push(
                format!("{p}.bag"),
                format!("bag \"{}\" is mounted twice", m.bag),
            );
        }
        c.range((p.as_str(), "x_m"), m.x_m, -MAX_SIZE_M, MAX_SIZE_M, "m");
        c.range((p.as_str(), "y_m"), m.y_m, -MAX_SIZE_M, MAX_SIZE_M, "m");
        c.range((p.as_str(), "z_m"), m.z_m, -MAX_SIZE_M, MAX_SIZE_M, "m");
        c.range((p.as_str(), "axis_deg"), m.axis_deg, -360.0, 360.0, "°");
    }
    for (i, bag) in bags.iter().enumerate() {
        if l.mount(&bag.name).is_none() {
            c.push(
                "landing.mounts",
                format!("bag {i} (\"{}\") has no mount", bag.name),
            );
        }
    }
    for (list, pts) in [("seats", &l.seats), ("points", &l.points)] {
        for (i, p) in pts.iter().enumerate() {
            let path = format!("landing.{list}[{i}]");
            c.range((path.as_str(), "x_m"), p.x_m, -MAX_SIZE_M, MAX_SIZE_M, "m");
            c.range((path.as_str(), "y_m"), p.y_m, -MAX_SIZE_M, MAX_SIZE_M, "m");
            c.range((path.as_str(), "z_m"), p.z_m, -MAX_SIZE_M, MAX_SIZE_M, "m");
        }
    }
    let t = &l.touchdown;
    c.non_negative_max(
        "landing.touchdown.drift_speed_mps",
        t.drift_speed_mps,
        100.0,
        "m/s",
    );
    c.range(
        "landing.touchdown.drift_direction_deg",
        t.drift_direction_deg,
        -360.0,
        360.0,
        "°",
    );
    c.range("landing.touchdown.pitch_deg", t.pitch_deg, -45.0, 45.0, "°");
    c.range("landing.touchdown.roll_deg", t.roll_deg, -45.0, 45.0, "°");
    for (name, v) in [
        ("pitch_rate_dps", t.pitch_rate_dps),
        ("roll_rate_dps", t.roll_rate_dps),
        ("yaw_rate_dps", t.yaw_rate_dps),
    ] {
        c.range(("landing.touchdown", name), v, -1000.0, 1000.0, "°/s");
    }
    if let Some(h) = t.cg_height_m {
        c.range(
            "landing.touchdown.cg_height_m",
            h,
            -MAX_SIZE_M,
            MAX_SIZE_M,
            "m",
        );
    }
    if let Some(v) = t.vertical_speed_mps {
        c.range(
            "landing.touchdown.vertical_speed_mps",
            v,
            -1000.0,
            1000.0,
            "m/s",
        );
    }
    let g = &l.ground;
    c.non_negative_max("landing.ground.friction", g.friction, 5.0, "");
    c.positive_max(
        "landing.ground.friction_speed_mps",
        g.friction_speed_mps,
        10.0,
        "m/s",
    );
    c.range("landing.ground.slope_deg", g.slope_deg, 0.0, 45.0, "°");
    c.range(
        "landing.ground.downhill_deg",
        g.downhill_deg,
        -360.0,
        360.0,
        "°",
    );
    c.positive_max(
        "landing.ground.contact_stiffness_n_per_m",
        g.contact_stiffness_n_per_m,
        1e10,
        "N/m",
    );
    c.non_negative_max(
        "landing.ground.contact_damping_ratio",
        g.contact_damping_ratio,
        10.0,
        "",
    );
    if l.strips == 0 || l.strips > MAX_STRIPS {
        c.push(
            "landing.strips",
            format!("must be between 1 and {MAX_STRIPS}, got {}", l.strips),
        );
    }
    c.positive_max("landing.settle_time_s", l.settle_time_s, 60.0, "s");
    if let Some(cp) = &l.canopy {
        c.non_negative_max("landing.canopy.drag_area_m2", cp.drag_area_m2, 1e4, "m²");
        if let Some(w) = cp.wind_speed_mps {
            c.non_negative_max("landing.canopy.wind_speed_mps", w, 100.0, "m/s");
        }
        if let Some(a) = cp.wind_direction_deg {
            c.range("landing.canopy.wind_direction_deg", a, -360.0, 360.0, "°");
        }
        for (name, v) in [
            ("riser_x_m", cp.riser_x_m),
            ("riser_y_m", cp.riser_y_m),
            ("riser_z_m", cp.riser_z_m),
        ] {
            c.range(("landing.canopy", name), v, -MAX_SIZE_M, MAX_SIZE_M, "m");
        }
        c.positive_max(
            "landing.canopy.collapse_time_s",
            cp.collapse_time_s,
            1e6,
            "s",
        );
        if let Some(t) = cp.release_time_s {
            c.non_negative_max("landing.canopy.release_time_s", t, 1e4, "s");
        }
    }
    out.extend(c.0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::design::Design;

    #[test]
    fn default_section_for_the_default_design_validates() {
        let mut d = Design::default();
        d.landing = Some(Landing::for_design(&d));
        d.validate().unwrap();
    }

    #[test]
    fn every_problem_is_listed_with_its_path() {
        let mut d = Design::default();
        let mut l = Landing::for_design(&d);
        l.body.ixx_kg_m2 = -1.0;
        l.mounts[0].bag = "nope".into();
        l.touchdown.pitch_deg = f64::NAN;
        l.ground.friction = -0.1;
        l.strips = 0;
        d.landing = Some(l);
        let e = d.validate().unwrap_err();
        for path in [
            "landing.body.ixx_kg_m2",
            "landing.mounts[0].bag",
            "landing.mounts",
            "landing.touchdown.pitch_deg",
            "landing.ground.friction",
            "landing.strips",
        ] {
            assert!(e.at(path).is_some(), "{path}: {e}");
        }
    }

    #[test]
    fn an_unphysical_inertia_is_refused() {
        let mut d = Design::default();
        let mut l = Landing::for_design(&d);
        l.body.izz_kg_m2 = 10.0 * (l.body.ixx_kg_m2 + l.body.iyy_kg_m2);
        d.landing = Some(l);
        assert!(d.validate().unwrap_err().at("landing.body").is_some());
    }
}
