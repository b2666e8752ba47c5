//! The parameter table: every editable numeric parameter of a design, once, with its label,
//! symbol, unit, slider range and scale, tooltip, source and the field it reaches.
//!
//! The editor, the sweep's parameter picker, parameter paths ([`crate::document::param`]),
//! the CLI's `--set` and `docs/parameters.md` all read it. An entry reaches its field through
//! [`Access`]: a field that exists only in some variants (a box's width, a lid's `p_A-min`, an
//! impact given as a speed) has an accessor that returns `None` for the others. A path field
//! may have several entries when its label or range depends on the variant (a cylinder's
//! diameter is its height, a pillow's is not): the first entry whose accessor reaches the
//! field is the one that applies.

use crate::document::design::{Criteria, Design};
use crate::document::landing_section::{BodyPoint, Landing, Mount};
use crate::physics::atmosphere::Ambient;
use crate::physics::bag::Bag;
use crate::physics::discharge::DischargeModel;
use crate::physics::impact::Impact;
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;
use serde::Deserialize;
use std::sync::LazyLock;

/// Where a parameter lives, which sets how its path is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// Once per design: the path is the field, e.g. `payload.mass_kg`.
    Global,
    /// Once per bag: `bags[B].FIELD`.
    Bag,
    /// Once per vent: `bags[B].vents[V].FIELD`.
    Vent,
    /// Once per bag mount of a rigid-body design: `landing.mounts[B].FIELD`, `B` the mount's
    /// index in `landing.mounts`, its bag's name or `*`.
    Mount,
    /// Once per crew seat of a rigid-body design: `landing.seats[S].FIELD`, `S` the seat's
    /// index, its name or `*`.
    Seat,
    /// Once per airframe point of a rigid-body design: `landing.points[P].FIELD`, `P` the
    /// point's index, its name or `*`.
    Point,
}

/// How the editor's slider moves over the range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum Scale {
    /// Evenly.
    Linear,
    /// By decades, for values spanning several.
    Logarithmic,
    /// By decades, whole numbers only.
    LogarithmicInteger,
}

/// A field an entry reaches, as [`Slot::set`] and the editor write it.
#[derive(Debug)]
pub enum Slot<'a> {
    /// A number.
    Value(&'a mut f64),
    /// An optional number; `None` is off.
    Optional(&'a mut Option<f64>),
    /// A count, shown and set as a whole number.
    Count(&'a mut usize),
}

impl Slot<'_> {
    /// The current value; `None` when an optional field is off.
    pub fn value(&self) -> Option<f64> {
        match self {
            Slot::Value(v) => Some(**v),
            Slot::Optional(v) => **v,
            Slot::Count(n) => Some(**n as f64),
        }
    }

    /// Sets the field to `v`: an optional field is switched on; a count takes `v` rounded,
    /// held to 0–10¹² (a non-finite `v` gives 0, which validation then reports).
    pub fn set(&mut self, v: f64) {
        match self {
            Slot::Value(x) => **x = v,
            Slot::Optional(x) => **x = Some(v),
            Slot::Count(n) => {
                **n = if v.is_finite() {
                    v.round().clamp(0.0, 1e12) as usize
                } else {
                    0
                };
            }
        }
    }
}

/// How an entry reaches its field; `None` where the design, bag or vent has no such field.
#[derive(Clone, Copy)]
pub enum Access {
    /// A field of the design.
    Design(for<'a> fn(&'a mut Design) -> Option<Slot<'a>>),
    /// A field of the criteria (also edited in a sweep's criteria override).
    Criteria(for<'a> fn(&'a mut Criteria) -> Option<Slot<'a>>),
    /// A field of each bag.
    Bag(for<'a> fn(&'a mut Bag) -> Option<Slot<'a>>),
    /// A field of each vent.
    Vent(for<'a> fn(&'a mut Vent) -> Option<Slot<'a>>),
    /// A criterion of the rigid-body landing model: reached in a design only when it has a
    /// landing section, in a sweep's criteria override always.
    LandingCriteria(for<'a> fn(&'a mut Criteria) -> Option<Slot<'a>>),
    /// A field of each bag mount of the landing section.
    Mount(for<'a> fn(&'a mut Mount) -> Option<Slot<'a>>),
    /// A field of a crew seat.
    Seat(for<'a> fn(&'a mut BodyPoint) -> Option<Slot<'a>>),
    /// A field of an airframe point.
    Point(for<'a> fn(&'a mut BodyPoint) -> Option<Slot<'a>>),
}

impl std::fmt::Debug for Access {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Access::Design(_) => "Design(..)",
            Access::Criteria(_) => "Criteria(..)",
            Access::Bag(_) => "Bag(..)",
            Access::Vent(_) => "Vent(..)",
            Access::LandingCriteria(_) => "LandingCriteria(..)",
            Access::Mount(_) => "Mount(..)",
            Access::Seat(_) => "Seat(..)",
            Access::Point(_) => "Point(..)",
        })
    }
}

/// One parameter: the field it reaches, in code; its description in `catalog.ron`.
#[derive(Debug)]
pub struct Entry {
    /// Its name in this module (`PAYLOAD_MASS`), the `key` of its description.
    pub key: &'static str,
    /// The field as a path names it: `payload.mass_kg` (global), `shape.length_m` (bag),
    /// `area_m2` (vent).
    pub field: &'static str,
    /// How it is reached (and so its [`Scope`]).
    pub access: Access,
}

/// What a parameter is: label, unit, range, tooltip, source. Read from `catalog.ron`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Info {
    /// The [`Entry::key`] it describes.
    pub key: String,
    /// The editor's visible label.
    pub label: String,
    /// The editor's accessible name (after `bag: ` or `bag/vent: ` for bag and vent fields).
    pub name: String,
    /// The symbol, as the paper or docs/model.md writes it ("" when none).
    #[serde(default)]
    pub symbol: String,
    /// SI unit ("" for a pure number).
    #[serde(default)]
    pub unit: String,
    /// Which variant it exists in ("" when always).
    #[serde(default)]
    pub when: String,
    /// Lower end of the slider (typed values may leave it).
    pub min: f64,
    /// Upper end of the slider.
    pub max: f64,
    /// How the slider moves.
    pub scale: Scale,
    /// Decimals of the number field (`None`: as many as needed, up to six).
    #[serde(default)]
    pub decimals: Option<usize>,
    /// For an optional field, the value it takes when switched on.
    #[serde(default)]
    pub on: Option<f64>,
    /// What it is and how it moves the result.
    pub tooltip: String,
    /// Where its default, range or meaning comes from.
    pub source: String,
}

/// The descriptions, parsed once. Empty if the file does not parse (a test sees to it that it
/// does, and that every entry has one).
static INFO: LazyLock<Vec<Info>> =
    LazyLock::new(|| ron::from_str(include_str!("catalog.ron")).unwrap_or_default());

/// What an entry without a description shows (never, while the tests pass).
static MISSING: Info = Info {
    key: String::new(),
    label: String::new(),
    name: String::new(),
    symbol: String::new(),
    unit: String::new(),
    when: String::new(),
    min: 0.0,
    max: 1.0,
    scale: Scale::Linear,
    decimals: None,
    on: None,
    tooltip: String::new(),
    source: String::new(),
};

impl Entry {
    /// An entry named `key` for `field`, reached through `access`.
    pub const fn new(key: &'static str, field: &'static str, access: Access) -> Self {
        Self { key, field, access }
    }

    /// Its description.
    pub fn info(&self) -> &'static Info {
        INFO.iter().find(|i| i.key == self.key).unwrap_or(&MISSING)
    }

    /// Where it lives.
    pub fn scope(&self) -> Scope {
        match self.access {
            Access::Design(_) | Access::Criteria(_) | Access::LandingCriteria(_) => Scope::Global,
            Access::Bag(_) => Scope::Bag,
            Access::Vent(_) => Scope::Vent,
            Access::Mount(_) => Scope::Mount,
            Access::Seat(_) => Scope::Seat,
            Access::Point(_) => Scope::Point,
        }
    }

    /// True for the entries of the rigid-body landing model: they reach nothing in a design
    /// without a landing section.
    pub fn landing_only(&self) -> bool {
        matches!(
            self.access,
            Access::LandingCriteria(_) | Access::Mount(_) | Access::Seat(_) | Access::Point(_)
        ) || self.field.starts_with("landing.")
    }

    /// The field of a global entry in `d`.
    pub fn design_slot<'a>(&self, d: &'a mut Design) -> Option<Slot<'a>> {
        match self.access {
            Access::Design(f) => f(d),
            Access::Criteria(f) => f(&mut d.criteria),
            Access::LandingCriteria(f) => match d.landing {
                Some(_) => f(&mut d.criteria),
                None => None,
            },
            Access::Bag(_)
            | Access::Vent(_)
            | Access::Mount(_)
            | Access::Seat(_)
            | Access::Point(_) => None,
        }
    }

    /// The field of a criteria entry in `c`.
    pub fn criteria_slot<'a>(&self, c: &'a mut Criteria) -> Option<Slot<'a>> {
        match self.access {
            Access::Criteria(f) | Access::LandingCriteria(f) => f(c),
            _ => None,
        }
    }

    /// The field of a bag entry in `b`.
    pub fn bag_slot<'a>(&self, b: &'a mut Bag) -> Option<Slot<'a>> {
        match self.access {
            Access::Bag(f) => f(b),
            _ => None,
        }
    }

    /// The field of a vent entry in `v`.
    pub fn vent_slot<'a>(&self, v: &'a mut Vent) -> Option<Slot<'a>> {
        match self.access {
            Access::Vent(f) => f(v),
            _ => None,
        }
    }

    /// The field of a mount entry in `m`.
    pub fn mount_slot<'a>(&self, m: &'a mut Mount) -> Option<Slot<'a>> {
        match self.access {
            Access::Mount(f) => f(m),
            _ => None,
        }
    }

    /// The field of a seat or airframe-point entry in `p`.
    pub fn point_slot<'a>(&self, p: &'a mut BodyPoint) -> Option<Slot<'a>> {
        match self.access {
            Access::Seat(f) | Access::Point(f) => f(p),
            _ => None,
        }
    }

    /// The path of this field under `prefix` (`""`, `bags[0]`, `bags[0].vents[1]` or
    /// `landing.mounts[0]`).
    pub fn path_in(&self, prefix: &str) -> String {
        if prefix.is_empty() {
            self.field.to_owned()
        } else {
            format!("{prefix}.{}", self.field)
        }
    }

    /// The path with placeholders for the bag and vent, as the docs write it.
    pub fn generic_path(&self) -> String {
        match self.scope() {
            Scope::Global => self.path_in(""),
            Scope::Bag => self.path_in("bags[B]"),
            Scope::Vent => self.path_in("bags[B].vents[V]"),
            Scope::Mount => self.path_in("landing.mounts[B]"),
            Scope::Seat => self.path_in("landing.seats[S]"),
            Scope::Point => self.path_in("landing.points[P]"),
        }
    }
}

/// An [`Access`] to a number that exists in some variants of an enum: `$place` is the enum in
/// the item `$x`, the patterns (joined by `|`) bind `$field` in the variants that have it.
macro_rules! variant {
    ($scope:ident, |$x:ident| $place:expr, $($pat:pat_param)|+ => $field:ident) => {
        Access::$scope(|$x| match $place {
            $($pat)|+ => Some(Slot::Value($field)),
            _ => None,
        })
    };
}

/// An [`Access`] to a number of the design's landing section, `None` without one.
macro_rules! landing {
    (|$l:ident| $place:expr) => {
        Access::Design(|d| {
            d.landing
                .as_mut()
                .map(|$l: &mut Landing| Slot::Value(&mut $place))
        })
    };
}

/// An entry of the landing section's canopy (rigid-body designs with a canopy pull).
macro_rules! canopy {
    (|$c:ident| $slot:expr) => {
        Access::Design(|d| {
            d.landing
                .as_mut()
                .and_then(|l| l.canopy.as_mut())
                .map(|$c: &mut crate::document::landing_section::CanopyPull| $slot)
        })
    };
}

/// Defines each entry as a `pub static` named by its key, and [`TABLE`] listing them in order.
macro_rules! entries {
    ($($(#[$doc:meta])* $key:ident $field:literal => $access:expr;)+) => {
        $($(#[$doc])* pub static $key: Entry = Entry::new(stringify!($key), $field, $access);)+

        /// Every entry, in editor order.
        pub static TABLE: &[&Entry] = &[$(&$key),+];
    };
}

// One line each: the key (its description's in `catalog.ron`), the field, the access.
entries! {
    /// The mass decelerated by the bags.
    PAYLOAD_MASS "payload.mass_kg" => Access::Design(|d| Some(Slot::Value(&mut d.payload.mass_kg)));
    /// The impact speed, when the impact is given as a speed.
    IMPACT_SPEED "impact.speed_mps" => variant!(Design, |d| &mut d.impact, Impact::Velocity { speed_mps } => speed_mps);
    /// The free-fall height, when the impact is given as a drop height.
    DROP_HEIGHT "impact.height_m" => variant!(Design, |d| &mut d.impact, Impact::DropHeight { height_m } => height_m);
    /// The landing site's altitude in the ISA.
    ALTITUDE "environment.ambient.altitude_m" => variant!(Design, |d| &mut d.environment.ambient, Ambient::Isa { altitude_m } => altitude_m);
    /// The ambient pressure, when the ambient is explicit.
    AMBIENT_PRESSURE "environment.ambient.pressure_pa" => variant!(Design, |d| &mut d.environment.ambient, Ambient::Explicit { pressure_pa, .. } => pressure_pa);
    /// The ambient temperature, when the ambient is explicit.
    AMBIENT_TEMPERATURE "environment.ambient.temperature_k" => variant!(Design, |d| &mut d.environment.ambient, Ambient::Explicit { temperature_k, .. } => temperature_k);
    /// Gravitational acceleration.
    GRAVITY "environment.gravity_mps2" => Access::Design(|d| Some(Slot::Value(&mut d.environment.gravity_mps2)));
    /// The integrator's relative tolerance.
    RTOL "solver.rtol" => Access::Design(|d| Some(Slot::Value(&mut d.solver.rtol)));
    /// The cap on integrator steps.
    MAX_STEPS "solver.max_steps" => Access::Design(|d| Some(Slot::Count(&mut d.solver.max_steps)));
    /// The simulated-time limit.
    MAX_TIME "solver.max_time_s" => Access::Design(|d| Some(Slot::Value(&mut d.solver.max_time_s)));
    /// The bottom-out height.
    BOTTOM_OUT "solver.bottom_out_height_m" => Access::Design(|d| Some(Slot::Value(&mut d.solver.bottom_out_height_m)));
    /// The spacing of the recorded trace.
    OUTPUT_INTERVAL "solver.output_interval_s" => Access::Design(|d| Some(Slot::Optional(&mut d.solver.output_interval_s)));
    /// The peak-deceleration limit.
    MAX_G "criteria.max_g" => Access::Criteria(|c| Some(Slot::Optional(&mut c.max_g)));
    /// The end-of-stroke speed limit.
    MAX_END_SPEED "criteria.max_end_speed_mps" => Access::Criteria(|c| Some(Slot::Optional(&mut c.max_end_speed_mps)));
    /// The end-of-stroke height limit.
    MAX_END_HEIGHT "criteria.max_end_height_m" => Access::Criteria(|c| Some(Slot::Optional(&mut c.max_end_height_m)));
    /// The rebound-speed limit.
    MAX_REBOUND "criteria.max_rebound_speed_mps" => Access::Criteria(|c| Some(Slot::Optional(&mut c.max_rebound_speed_mps)));
    /// The lowest-acceleration limit.
    MIN_G "criteria.min_g" => Access::Criteria(|c| Some(Slot::Optional(&mut c.min_g)));
    /// The g level of "time above threshold".
    G_THRESHOLD "criteria.g_threshold" => Access::Criteria(|c| Some(Slot::Value(&mut c.g_threshold)));
    /// The limit on time above the g threshold.
    MAX_TIME_ABOVE "criteria.max_time_above_threshold_s" => Access::Criteria(|c| Some(Slot::Optional(&mut c.max_time_above_threshold_s)));
    /// The Dynamic Response Index limit.
    MAX_DRI "criteria.max_dri" => Access::Criteria(|c| Some(Slot::Optional(&mut c.max_dri)));
    /// The landing's pitch limit (rigid-body designs).
    MAX_PITCH "criteria.max_pitch_deg" => Access::LandingCriteria(|c| Some(Slot::Optional(&mut c.max_pitch_deg)));
    /// The landing's roll limit (rigid-body designs).
    MAX_ROLL "criteria.max_roll_deg" => Access::LandingCriteria(|c| Some(Slot::Optional(&mut c.max_roll_deg)));
    /// The crew seats' peak-g limit (rigid-body designs).
    MAX_SEAT_G "criteria.max_seat_g" => Access::LandingCriteria(|c| Some(Slot::Optional(&mut c.max_seat_g)));
    /// Horizontal drift speed at touch-down.
    DRIFT_SPEED "landing.touchdown.drift_speed_mps" => landing!(|l| l.touchdown.drift_speed_mps);
    /// Direction of the drift in the body frame.
    DRIFT_DIRECTION "landing.touchdown.drift_direction_deg" => landing!(|l| l.touchdown.drift_direction_deg);
    /// Pitch at touch-down.
    TOUCHDOWN_PITCH "landing.touchdown.pitch_deg" => landing!(|l| l.touchdown.pitch_deg);
    /// Roll at touch-down.
    TOUCHDOWN_ROLL "landing.touchdown.roll_deg" => landing!(|l| l.touchdown.roll_deg);
    /// Pitch rate at touch-down.
    PITCH_RATE "landing.touchdown.pitch_rate_dps" => landing!(|l| l.touchdown.pitch_rate_dps);
    /// Roll rate at touch-down.
    ROLL_RATE "landing.touchdown.roll_rate_dps" => landing!(|l| l.touchdown.roll_rate_dps);
    /// Yaw rate at touch-down.
    YAW_RATE "landing.touchdown.yaw_rate_dps" => landing!(|l| l.touchdown.yaw_rate_dps);
    /// CG height at the first instant, when given.
    START_HEIGHT "landing.touchdown.cg_height_m" => Access::Design(|d| d.landing.as_mut().map(|l| Slot::Optional(&mut l.touchdown.cg_height_m)));
    /// Vertical CG speed at the first instant, when given.
    START_VERTICAL_SPEED "landing.touchdown.vertical_speed_mps" => Access::Design(|d| d.landing.as_mut().map(|l| Slot::Optional(&mut l.touchdown.vertical_speed_mps)));
    /// Roll moment of inertia.
    IXX "landing.body.ixx_kg_m2" => landing!(|l| l.body.ixx_kg_m2);
    /// Pitch moment of inertia.
    IYY "landing.body.iyy_kg_m2" => landing!(|l| l.body.iyy_kg_m2);
    /// Yaw moment of inertia.
    IZZ "landing.body.izz_kg_m2" => landing!(|l| l.body.izz_kg_m2);
    /// Product of inertia.
    IXZ "landing.body.ixz_kg_m2" => landing!(|l| l.body.ixz_kg_m2);
    /// Coulomb friction coefficient on the ground.
    FRICTION "landing.ground.friction" => landing!(|l| l.ground.friction);
    /// Regularisation speed of the friction.
    FRICTION_SPEED "landing.ground.friction_speed_mps" => landing!(|l| l.ground.friction_speed_mps);
    /// Slope of the ground.
    SLOPE "landing.ground.slope_deg" => landing!(|l| l.ground.slope_deg);
    /// Direction in which the ground falls.
    DOWNHILL "landing.ground.downhill_deg" => landing!(|l| l.ground.downhill_deg);
    /// Stiffness of an airframe point's ground contact.
    CONTACT_STIFFNESS "landing.ground.contact_stiffness_n_per_m" => landing!(|l| l.ground.contact_stiffness_n_per_m);
    /// Damping ratio of an airframe point's ground contact.
    CONTACT_DAMPING "landing.ground.contact_damping_ratio" => landing!(|l| l.ground.contact_damping_ratio);
    /// Strips each bag is cut into.
    STRIPS "landing.strips" => Access::Design(|d| d.landing.as_mut().map(|l| Slot::Count(&mut l.strips)));
    /// How long the landing is followed after the stroke.
    SETTLE_TIME "landing.settle_time_s" => landing!(|l| l.settle_time_s);
    /// The canopy's drag area after touch-down.
    CANOPY_DRAG_AREA "landing.canopy.drag_area_m2" => canopy!(|c| Slot::Value(&mut c.drag_area_m2));
    /// The ground wind pulling the canopy, when not the drift's speed.
    CANOPY_WIND_SPEED "landing.canopy.wind_speed_mps" => canopy!(|c| Slot::Optional(&mut c.wind_speed_mps));
    /// The ground wind's direction, when not the drift's.
    CANOPY_WIND_DIRECTION "landing.canopy.wind_direction_deg" => canopy!(|c| Slot::Optional(&mut c.wind_direction_deg));
    /// Forward position of the riser attachment.
    CANOPY_RISER_X "landing.canopy.riser_x_m" => canopy!(|c| Slot::Value(&mut c.riser_x_m));
    /// Leftward position of the riser attachment.
    CANOPY_RISER_Y "landing.canopy.riser_y_m" => canopy!(|c| Slot::Value(&mut c.riser_y_m));
    /// Height of the riser attachment above the CG.
    CANOPY_RISER_Z "landing.canopy.riser_z_m" => canopy!(|c| Slot::Value(&mut c.riser_z_m));
    /// Time constant of the canopy's collapse.
    CANOPY_COLLAPSE "landing.canopy.collapse_time_s" => canopy!(|c| Slot::Value(&mut c.collapse_time_s));
    /// Time of the riser release, when one fires.
    CANOPY_RELEASE "landing.canopy.release_time_s" => canopy!(|c| Slot::Optional(&mut c.release_time_s));
    /// A box's footprint length.
    BOX_LENGTH "shape.length_m" => variant!(Bag, |b| &mut b.shape, Shape::Box { length_m, .. } => length_m);
    /// A box's footprint width.
    BOX_WIDTH "shape.width_m" => variant!(Bag, |b| &mut b.shape, Shape::Box { width_m, .. } => width_m);
    /// A vertical cylinder's diameter.
    VERTICAL_DIAMETER "shape.diameter_m" => variant!(Bag, |b| &mut b.shape, Shape::VerticalCylinder { diameter_m, .. } => diameter_m);
    /// A horizontal cylinder's diameter, its initial height.
    HORIZONTAL_DIAMETER "shape.diameter_m" => variant!(Bag, |b| &mut b.shape, Shape::HorizontalCylinder { diameter_m, .. } => diameter_m);
    /// A semicylinder's radius, its initial height.
    SEMI_RADIUS "shape.radius_m" => variant!(Bag, |b| &mut b.shape, Shape::Semicylinder { radius_m, .. } => radius_m);
    /// A pillow's outer diameter.
    PILLOW_DIAMETER "shape.diameter_m" => variant!(Bag, |b| &mut b.shape, Shape::Pillow { diameter_m, .. } => diameter_m);
    /// The inflated height of a box, vertical cylinder or pillow.
    HEIGHT "shape.height_m" => variant!(Bag, |b| &mut b.shape, Shape::Box { height_m, .. } | Shape::VerticalCylinder { height_m, .. } | Shape::Pillow { height_m, .. } => height_m);
    /// The axial length of a horizontal cylinder or semicylinder.
    AXIAL_LENGTH "shape.length_m" => variant!(Bag, |b| &mut b.shape, Shape::HorizontalCylinder { length_m, .. } | Shape::Semicylinder { length_m, .. } => length_m);
    /// A tabulated bag's fabric area.
    FABRIC_AREA "shape.fabric_area_m2" => variant!(Bag, |b| &mut b.shape, Shape::Table { fabric_area_m2, .. } => fabric_area_m2);
    /// The ratio of specific heats of a bag's gas.
    GAMMA "gas.gamma" => Access::Bag(|b| Some(Slot::Value(&mut b.gas.gamma)));
    /// The specific gas constant of a bag's gas.
    GAS_CONSTANT "gas.gas_constant" => Access::Bag(|b| Some(Slot::Value(&mut b.gas.gas_constant)));
    /// A bag's gauge pressure at touch-down.
    INITIAL_GAUGE "gas.initial_gauge_pressure_pa" => Access::Bag(|b| Some(Slot::Value(&mut b.gas.initial_gauge_pressure_pa)));
    /// A bag's gas temperature at touch-down.
    INITIAL_TEMPERATURE "gas.initial_temperature_k" => Access::Bag(|b| Some(Slot::Optional(&mut b.gas.initial_temperature_k)));
    /// A compliant fabric's membrane stiffness.
    FABRIC_STIFFNESS "fabric.membrane_stiffness_n_per_m" => Access::Bag(|b| b.fabric.as_mut().map(|f| Slot::Value(&mut f.membrane_stiffness_n_per_m)));
    /// A compliant fabric's Poisson's ratio.
    FABRIC_POISSON "fabric.poisson" => Access::Bag(|b| b.fabric.as_mut().map(|f| Slot::Value(&mut f.poisson)));
    /// A compliant fabric's membrane radius (off: the shape's).
    FABRIC_RADIUS "fabric.radius_m" => Access::Bag(|b| b.fabric.as_mut().map(|f| Slot::Optional(&mut f.radius_m)));
    /// A fixed vent's area.
    FIXED_AREA "area_m2" => variant!(Vent, |v| v, Vent::Fixed { area_m2, .. } => area_m2);
    /// A fixed vent's burst pressure.
    FIXED_BURST "open_pressure_pa" => variant!(Vent, |v| v, Vent::Fixed { open_pressure_pa, .. } => open_pressure_pa);
    /// A lid's fully open area.
    LID_MAX_AREA "max_area_m2" => variant!(Vent, |v| v, Vent::Variable { max_area_m2, .. } => max_area_m2);
    /// A lid's membrane burst pressure.
    LID_OPEN "open_pressure_pa" => variant!(Vent, |v| v, Vent::Variable { open_pressure_pa, .. } => open_pressure_pa);
    /// The pressure at or below which a lid is shut.
    LID_MIN "min_pressure_pa" => variant!(Vent, |v| v, Vent::Variable { min_pressure_pa, .. } => min_pressure_pa);
    /// The pressure at or above which a lid is fully open.
    LID_MAX "max_pressure_pa" => variant!(Vent, |v| v, Vent::Variable { max_pressure_pa, .. } => max_pressure_pa);
    /// A hinged lid's orifice (and flap) area.
    HINGE_AREA "area_m2" => variant!(Vent, |v| v, Vent::Hinged { area_m2, .. } => area_m2);
    /// A hinged lid's membrane burst pressure.
    HINGE_OPEN "open_pressure_pa" => variant!(Vent, |v| v, Vent::Hinged { open_pressure_pa, .. } => open_pressure_pa);
    /// A hinged lid's length from hinge to free edge.
    HINGE_LENGTH "length_m" => variant!(Vent, |v| v, Vent::Hinged { length_m, .. } => length_m);
    /// A hinged lid's flap mass.
    HINGE_MASS "mass_kg" => variant!(Vent, |v| v, Vent::Hinged { mass_kg, .. } => mass_kg);
    /// A hinged lid's torsion spring stiffness.
    HINGE_STIFFNESS "stiffness_nm_per_rad" => variant!(Vent, |v| v, Vent::Hinged { stiffness_nm_per_rad, .. } => stiffness_nm_per_rad);
    /// A hinged lid's crack pressure (its spring's preload).
    HINGE_CRACK "crack_pressure_pa" => variant!(Vent, |v| v, Vent::Hinged { crack_pressure_pa, .. } => crack_pressure_pa);
    /// A hinged lid's damping ratio.
    HINGE_DAMPING "damping_ratio" => variant!(Vent, |v| v, Vent::Hinged { damping_ratio, .. } => damping_ratio);
    /// A hinged lid's opening limit.
    HINGE_MAX_ANGLE "max_angle_deg" => variant!(Vent, |v| v, Vent::Hinged { max_angle_deg, .. } => max_angle_deg);
    /// A hinged lid's restitution at its stops.
    HINGE_RESTITUTION "restitution" => variant!(Vent, |v| v, Vent::Hinged { restitution, .. } => restitution);
    /// A vent's constant discharge coefficient.
    DISCHARGE "discharge" => Access::Vent(constant_discharge);
    /// A crew seat's forward position.
    SEAT_X "x_m" => Access::Seat(|p| Some(Slot::Value(&mut p.x_m)));
    /// A crew seat's leftward position.
    SEAT_Y "y_m" => Access::Seat(|p| Some(Slot::Value(&mut p.y_m)));
    /// A crew seat's height above the CG.
    SEAT_Z "z_m" => Access::Seat(|p| Some(Slot::Value(&mut p.z_m)));
    /// An airframe point's forward position.
    POINT_X "x_m" => Access::Point(|p| Some(Slot::Value(&mut p.x_m)));
    /// An airframe point's leftward position.
    POINT_Y "y_m" => Access::Point(|p| Some(Slot::Value(&mut p.y_m)));
    /// An airframe point's height above the CG.
    POINT_Z "z_m" => Access::Point(|p| Some(Slot::Value(&mut p.z_m)));
    /// A bag mount's forward position.
    MOUNT_X "x_m" => Access::Mount(|m| Some(Slot::Value(&mut m.x_m)));
    /// A bag mount's leftward position.
    MOUNT_Y "y_m" => Access::Mount(|m| Some(Slot::Value(&mut m.y_m)));
    /// A bag mount's height above the CG.
    MOUNT_Z "z_m" => Access::Mount(|m| Some(Slot::Value(&mut m.z_m)));
    /// A bag mount's axis direction.
    MOUNT_AXIS "axis_deg" => Access::Mount(|m| Some(Slot::Value(&mut m.axis_deg)));
}

/// The field names of `scope`, each once, in table order: what a path may name.
pub fn fields(scope: Scope) -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for e in TABLE.iter().filter(|e| e.scope() == scope) {
        if !out.contains(&e.field) {
            out.push(e.field);
        }
    }
    out
}

/// The entries of `scope` whose field starts with `prefix` (e.g. `criteria.`, `shape.`; `""`
/// for all), in table order.
pub fn of_scope(scope: Scope, prefix: &str) -> impl Iterator<Item = &'static Entry> + '_ {
    TABLE
        .iter()
        .copied()
        .filter(move |e| e.scope() == scope && e.field.starts_with(prefix))
}

/// The table as Markdown: what `docs/parameters.md` holds (`airbag params --markdown`).
pub fn markdown() -> String {
    let cell = |s: &str| {
        s.replace('|', "\\|")
            .replace("\n\n", " ")
            .replace('\n', " ")
    };
    let mut out = String::from(
        "# Design parameters\n\n\
         Generated from the parameter table (`core/src/document/catalog.rs` and `catalog.ron`) \
         by `airbag params --markdown > docs/parameters.md`; do not edit (a test fails when \
         this file and the table differ).\n\n\
         Every numeric parameter the editor shows, the sweep can vary and `airbag simulate \
         --set PATH=VALUE` can set. In a path, `B` is a bag and `V` a vent, each by index, by \
         name or `*` for all (`bags[main].vents[lid].open_pressure_pa`); in \
         `landing.mounts[B]` the mount of a bag, by its index in `landing.mounts`, its bag's \
         name or `*`. Entries that exist when \"rigid-body landing\" need the design's \
         `landing` section (the editor's \"Rigid-body landing\" box). The range is the \
         editor's slider; typed values may leave it and are checked by validation. An optional \
         parameter is off until set; *on* is the value the editor switches it on at, and \
         `--set` switches it on at the given value.\n\n\
         | path | exists when | label | symbol | unit | slider | on | meaning | source |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for e in TABLE {
        let i = e.info();
        let scale = match i.scale {
            Scale::Linear => "",
            Scale::Logarithmic => ", log",
            Scale::LogarithmicInteger => ", log, whole",
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {:?} – {:?}{} | {} | {} | {} |\n",
            e.generic_path(),
            cell(&i.when),
            cell(&i.label),
            cell(&i.symbol),
            if i.unit.is_empty() { "–" } else { &i.unit },
            i.min,
            i.max,
            scale,
            i.on.map_or(String::new(), |v| v.to_string()),
            cell(&i.tooltip),
            cell(&i.source),
        ));
    }
    out
}

/// The value of a vent's discharge coefficient when its model is a constant.
fn constant_discharge(v: &mut Vent) -> Option<Slot<'_>> {
    match v {
        Vent::Fixed { discharge, .. }
        | Vent::Variable { discharge, .. }
        | Vent::Hinged { discharge, .. } => match discharge {
            DischargeModel::Constant(c) => Some(Slot::Value(c)),
            _ => None,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::param::ParamPath;
    use crate::document::presets::default_design;

    /// A design holding every variant's fields at least once: one bag of each shape, a fixed
    /// and a variable vent with constant c_D on each, every optional field on.
    fn every_variant(impact: Impact, ambient: Ambient) -> Design {
        let mut d = default_design();
        d.impact = impact;
        d.environment.ambient = ambient;
        let template = d.bags[0].clone();
        d.bags = Shape::kinds()
            .into_iter()
            .map(|(name, shape)| {
                let mut b = template.clone();
                b.name = name.to_owned();
                b.shape = shape;
                let lid = Vent::variable("l", 0.2, 3e3, 2e3, 4e3);
                let flap = lid
                    .hinged_like(0.3, 0.2, 0.5, 40.0)
                    .expect("a variable vent");
                b.vents = vec![Vent::fixed("f", 0.1, 1000.0), lid, flap];
                b.fabric = Some(crate::physics::fabric::Fabric {
                    membrane_stiffness_n_per_m: 1e5,
                    poisson: 0.3,
                    radius_m: Some(0.4),
                });
                *b.vents[2].name_mut() = "h".into();
                for v in &mut b.vents {
                    match v {
                        Vent::Fixed { discharge, .. }
                        | Vent::Variable { discharge, .. }
                        | Vent::Hinged { discharge, .. } => {
                            *discharge = DischargeModel::Constant(0.7);
                        }
                    }
                }
                b
            })
            .collect();
        let mut landing = Landing::for_design(&d);
        landing.mounts.iter_mut().for_each(|m| m.x_m = 0.1);
        landing.canopy = Some(Default::default());
        landing
            .points
            .push(crate::document::landing_section::BodyPoint {
                name: "tail".into(),
                x_m: -4.0,
                z_m: 0.3,
                ..Default::default()
            });
        d.landing = Some(landing);
        d
    }

    #[test]
    fn every_entry_resolves_on_a_design_that_has_its_field() {
        let designs = [
            every_variant(
                Impact::Velocity { speed_mps: 12.0 },
                Ambient::Isa { altitude_m: 0.0 },
            ),
            every_variant(
                Impact::DropHeight { height_m: 2.0 },
                Ambient::Explicit {
                    pressure_pa: 1e5,
                    temperature_k: 290.0,
                },
            ),
        ];
        for e in TABLE {
            let prefix = match e.scope() {
                Scope::Global => "",
                Scope::Bag => "bags[*]",
                Scope::Vent => "bags[*].vents[*]",
                Scope::Mount => "landing.mounts[*]",
                Scope::Seat => "landing.seats[*]",
                Scope::Point => "landing.points[*]",
            };
            let path = ParamPath::parse(&e.path_in(prefix))
                .unwrap_or_else(|err| panic!("{}: {err}", e.field));
            let mut applies = false;
            for d in &designs {
                let mut d = d.clone();
                let n = crate::document::param::set(
                    &mut d,
                    &path,
                    0.5 * (e.info().min + e.info().max),
                    crate::document::param::Split::Each,
                );
                let resolved = path.entries(&d);
                assert_eq!(resolved.len(), n, "{}", e.field);
                // No earlier entry of the same field hides this one.
                applies |= resolved.iter().any(|r| std::ptr::eq(*r, *e));
            }
            assert!(
                applies,
                "{} ({}) applies nowhere",
                e.generic_path(),
                e.info().label
            );
            let own = designs.iter().any(|d| {
                let mut d = d.clone();
                match e.scope() {
                    Scope::Global => e.design_slot(&mut d).is_some(),
                    Scope::Bag => d.bags.iter_mut().any(|b| e.bag_slot(b).is_some()),
                    Scope::Vent => d
                        .bags
                        .iter_mut()
                        .flat_map(|b| b.vents.iter_mut())
                        .any(|v| e.vent_slot(v).is_some()),
                    Scope::Mount => d
                        .landing
                        .iter_mut()
                        .flat_map(|l| l.mounts.iter_mut())
                        .any(|m| e.mount_slot(m).is_some()),
                    Scope::Seat => d
                        .landing
                        .iter_mut()
                        .flat_map(|l| l.seats.iter_mut())
                        .any(|p| e.point_slot(p).is_some()),
                    Scope::Point => d
                        .landing
                        .iter_mut()
                        .flat_map(|l| l.points.iter_mut())
                        .any(|p| e.point_slot(p).is_some()),
                }
            });
            assert!(own, "{}'s accessor reaches nothing", e.key);
        }
    }

    #[test]
    fn every_entry_has_one_complete_description_in_table_order() {
        let parsed: Vec<Info> = ron::from_str(include_str!("catalog.ron")).unwrap();
        let keys: Vec<&str> = parsed.iter().map(|i| i.key.as_str()).collect();
        let table: Vec<&str> = TABLE.iter().map(|e| e.key).collect();
        assert_eq!(
            keys, table,
            "catalog.ron and TABLE list the same entries in one order"
        );
        for e in TABLE {
            let i = e.info();
            assert_eq!(i.key, e.key);
            assert!(i.min < i.max, "{}", e.key);
            assert!(!i.label.is_empty() && !i.name.is_empty(), "{}", e.key);
            assert!(!i.tooltip.is_empty() && !i.source.is_empty(), "{}", e.key);
            if let Some(on) = i.on {
                assert!((i.min..=i.max).contains(&on), "{}", e.key);
            }
        }
        // Names within a scope are unique per variant, so accessible names are unique.
        for (k, a) in TABLE.iter().enumerate() {
            for b in &TABLE[k + 1..] {
                let (x, y) = (a.info(), b.info());
                let clash = a.scope() == b.scope() && x.name == y.name && x.when == y.when;
                assert!(!clash, "{} and {} share the name {}", a.key, b.key, x.name);
            }
        }
    }

    #[test]
    fn optional_entries_are_the_optional_fields() {
        let mut d = default_design();
        for e in of_scope(Scope::Global, "") {
            if let Some(slot) = e.design_slot(&mut d) {
                assert_eq!(
                    matches!(slot, Slot::Optional(_)),
                    e.info().on.is_some(),
                    "{}",
                    e.field
                );
            }
        }
        let mut gas = default_design().bags[0].clone();
        let slot = INITIAL_TEMPERATURE.bag_slot(&mut gas);
        assert!(matches!(slot, Some(Slot::Optional(_))));
    }

    #[test]
    fn markdown_has_a_row_per_entry_and_escapes_bars() {
        let md = markdown();
        let rows = md.lines().filter(|l| l.starts_with("| `")).count();
        assert_eq!(rows, TABLE.len());
        assert!(md.contains("\\|v_end\\| limit"));
        assert!(md.contains("| `bags[B].vents[V].area_m2` | fixed vent | Area A_fix |"));
    }

    #[test]
    fn landing_entries_reach_nothing_without_a_landing_section() {
        let mut vertical = default_design();
        let mut rigid = vertical.clone();
        rigid.landing = Some(Landing {
            canopy: Some(Default::default()),
            ..Landing::for_design(&rigid)
        });
        for e in TABLE.iter().filter(|e| e.landing_only()) {
            match e.scope() {
                Scope::Global => {
                    assert!(e.design_slot(&mut vertical).is_none(), "{}", e.key);
                    assert!(e.design_slot(&mut rigid).is_some(), "{}", e.key);
                }
                Scope::Mount => {
                    let l = rigid.landing.as_mut().unwrap();
                    assert!(e.mount_slot(&mut l.mounts[0]).is_some(), "{}", e.key);
                }
                Scope::Seat | Scope::Point => {
                    let l = rigid.landing.as_mut().unwrap();
                    assert!(e.point_slot(&mut l.seats[0]).is_some(), "{}", e.key);
                }
                _ => panic!("{} is landing-only in another scope", e.key),
            }
            assert_eq!(e.info().when, "rigid-body landing", "{}", e.key);
        }
        // A sweep's criteria override may still hold the landing limits.
        assert!(MAX_PITCH.criteria_slot(&mut vertical.criteria).is_some());
    }

    #[test]
    fn a_count_slot_rounds_and_holds_its_range() {
        let mut n = 5usize;
        Slot::Count(&mut n).set(1234.6);
        assert_eq!(n, 1235);
        Slot::Count(&mut n).set(-3.0);
        assert_eq!(n, 0);
        Slot::Count(&mut n).set(f64::NAN);
        assert_eq!(n, 0);
    }
}
