//! Addressing numeric design parameters by path, e.g. `bags[main].vents[lid].open_pressure_pa`.
//!
//! A path names a field the way the design file nests it. A bag or vent is selected by index
//! (`bags[0]`), by name (`bags[main]`) or all at once (`bags[*]`); a path that selects several
//! fields sets them all. The discharge coefficient of a vent with a constant `c_D` is
//! `...vents[lid].discharge`.

use crate::document::design::Design;
use crate::physics::discharge::DischargeModel;
use crate::physics::impact::Impact;
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;
use serde::{Deserialize, Serialize};
use std::fmt;
use thiserror::Error;

/// A path that does not name a numeric field of the design.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("parameter path `{path}`: {reason}")]
pub struct PathError {
    /// The path as written.
    pub path: String,
    /// What is wrong.
    pub reason: String,
}

/// How a bag or vent is selected.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Selector {
    /// By position.
    Index(usize),
    /// By name.
    Name(String),
    /// All of them.
    All,
}

impl Selector {
    fn parse(s: &str) -> Self {
        if s == "*" {
            Selector::All
        } else if let Ok(i) = s.parse() {
            Selector::Index(i)
        } else {
            Selector::Name(s.to_owned())
        }
    }

    fn matches(&self, i: usize, name: &str) -> bool {
        match self {
            Selector::Index(k) => *k == i,
            Selector::Name(n) => n == name,
            Selector::All => true,
        }
    }
}

impl fmt::Display for Selector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Selector::Index(i) => write!(f, "{i}"),
            Selector::Name(n) => write!(f, "{n}"),
            Selector::All => write!(f, "*"),
        }
    }
}

/// A parsed parameter path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ParamPath {
    /// A top-level field: `payload.mass_kg`, `impact.speed_mps`, `impact.height_m`,
    /// `environment.gravity_mps2`, `solver.*`, `criteria.*`.
    Global(String),
    /// `bags[B].shape.FIELD` or `bags[B].gas.FIELD`.
    Bag {
        /// Which bags.
        bag: Selector,
        /// `shape.FIELD` or `gas.FIELD`.
        field: String,
    },
    /// `bags[B].vents[V].FIELD`.
    Vent {
        /// Which bags.
        bag: Selector,
        /// Which vents of those bags.
        vent: Selector,
        /// The vent field.
        field: String,
    },
}

/// Splits `name[sel]` into `(name, Some(sel))`.
fn indexed(seg: &str) -> Option<(&str, &str)> {
    let open = seg.find('[')?;
    let inner = seg[open + 1..].strip_suffix(']')?;
    Some((&seg[..open], inner))
}

impl ParamPath {
    /// Parses and checks a path against the field names this module knows.
    pub fn parse(path: &str) -> Result<Self, PathError> {
        let err = |reason: &str| PathError {
            path: path.to_owned(),
            reason: reason.to_owned(),
        };
        let segs: Vec<&str> = path.split('.').collect();
        let parsed = match segs.as_slice() {
            [first, rest @ ..] if first.starts_with("bags[") => {
                let (_, b) = indexed(first).ok_or_else(|| err("expected bags[SELECTOR]"))?;
                let bag = Selector::parse(b);
                match rest {
                    [group @ ("shape" | "gas"), field] => ParamPath::Bag {
                        bag,
                        field: format!("{group}.{field}"),
                    },
                    [v, field] if v.starts_with("vents[") => {
                        let (_, vs) = indexed(v).ok_or_else(|| err("expected vents[SELECTOR]"))?;
                        ParamPath::Vent {
                            bag,
                            vent: Selector::parse(vs),
                            field: (*field).to_owned(),
                        }
                    }
                    _ => {
                        return Err(err(
                            "expected bags[B].shape.F, bags[B].gas.F or bags[B].vents[V].F",
                        ));
                    }
                }
            }
            _ => ParamPath::Global(path.to_owned()),
        };
        let known: &[&str] = match &parsed {
            ParamPath::Global(_) => GLOBAL_FIELDS,
            ParamPath::Bag { .. } => BAG_FIELDS,
            ParamPath::Vent { .. } => VENT_FIELDS,
        };
        let name = match &parsed {
            ParamPath::Global(f)
            | ParamPath::Bag { field: f, .. }
            | ParamPath::Vent { field: f, .. } => f,
        };
        if !known.contains(&name.as_str()) {
            return Err(err(&format!(
                "unknown field `{name}`; known: {}",
                known.join(", ")
            )));
        }
        Ok(parsed)
    }
}

/// Top-level numeric fields.
pub const GLOBAL_FIELDS: &[&str] = &[
    "payload.mass_kg",
    "impact.speed_mps",
    "impact.height_m",
    "environment.gravity_mps2",
    "solver.rtol",
    "solver.max_time_s",
    "solver.bottom_out_height_m",
    "criteria.max_g",
    "criteria.max_end_speed_mps",
    "criteria.max_end_height_m",
    "criteria.g_threshold",
];

/// Per-bag numeric fields (shape fields exist only for the shape kinds that have them).
pub const BAG_FIELDS: &[&str] = &[
    "shape.length_m",
    "shape.width_m",
    "shape.height_m",
    "shape.diameter_m",
    "shape.radius_m",
    "gas.gamma",
    "gas.gas_constant",
    "gas.initial_gauge_pressure_pa",
];

/// Per-vent numeric fields (`area_m2` for fixed vents, the lid fields for variable ones).
pub const VENT_FIELDS: &[&str] = &[
    "area_m2",
    "open_pressure_pa",
    "max_area_m2",
    "min_pressure_pa",
    "max_pressure_pa",
    "discharge",
];

fn global_mut<'a>(d: &'a mut Design, field: &str) -> Option<&'a mut f64> {
    Some(match field {
        "payload.mass_kg" => &mut d.payload.mass_kg,
        "impact.speed_mps" => match &mut d.impact {
            Impact::Velocity { speed_mps } => speed_mps,
            Impact::DropHeight { .. } => return None,
        },
        "impact.height_m" => match &mut d.impact {
            Impact::DropHeight { height_m } => height_m,
            Impact::Velocity { .. } => return None,
        },
        "environment.gravity_mps2" => &mut d.environment.gravity_mps2,
        "solver.rtol" => &mut d.solver.rtol,
        "solver.max_time_s" => &mut d.solver.max_time_s,
        "solver.bottom_out_height_m" => &mut d.solver.bottom_out_height_m,
        "criteria.max_g" => d.criteria.max_g.as_mut()?,
        "criteria.max_end_speed_mps" => d.criteria.max_end_speed_mps.as_mut()?,
        "criteria.max_end_height_m" => d.criteria.max_end_height_m.as_mut()?,
        "criteria.g_threshold" => &mut d.criteria.g_threshold,
        _ => return None,
    })
}

fn shape_mut<'a>(s: &'a mut Shape, field: &str) -> Option<&'a mut f64> {
    match (s, field) {
        (Shape::Box { length_m, .. }, "length_m")
        | (Shape::HorizontalCylinder { length_m, .. }, "length_m")
        | (Shape::Semicylinder { length_m, .. }, "length_m") => Some(length_m),
        (Shape::Box { width_m, .. }, "width_m") => Some(width_m),
        (Shape::Box { height_m, .. }, "height_m")
        | (Shape::VerticalCylinder { height_m, .. }, "height_m")
        | (Shape::Pillow { height_m, .. }, "height_m") => Some(height_m),
        (Shape::VerticalCylinder { diameter_m, .. }, "diameter_m")
        | (Shape::HorizontalCylinder { diameter_m, .. }, "diameter_m")
        | (Shape::Pillow { diameter_m, .. }, "diameter_m") => Some(diameter_m),
        (Shape::Semicylinder { radius_m, .. }, "radius_m") => Some(radius_m),
        _ => None,
    }
}

fn vent_mut<'a>(v: &'a mut Vent, field: &str) -> Option<&'a mut f64> {
    match (v, field) {
        (Vent::Fixed { area_m2, .. }, "area_m2") => Some(area_m2),
        (
            Vent::Fixed {
                open_pressure_pa, ..
            }
            | Vent::Variable {
                open_pressure_pa, ..
            },
            "open_pressure_pa",
        ) => Some(open_pressure_pa),
        (Vent::Variable { max_area_m2, .. }, "max_area_m2") => Some(max_area_m2),
        (
            Vent::Variable {
                min_pressure_pa, ..
            },
            "min_pressure_pa",
        ) => Some(min_pressure_pa),
        (
            Vent::Variable {
                max_pressure_pa, ..
            },
            "max_pressure_pa",
        ) => Some(max_pressure_pa),
        (Vent::Fixed { discharge, .. } | Vent::Variable { discharge, .. }, "discharge") => {
            match discharge {
                DischargeModel::Constant(c) => Some(c),
                _ => None,
            }
        }
        _ => None,
    }
}

impl ParamPath {
    /// Every field the path selects in `d`, in design order. Empty when none matches.
    pub fn fields_mut<'a>(&self, d: &'a mut Design) -> Vec<&'a mut f64> {
        match self {
            ParamPath::Global(f) => global_mut(d, f).into_iter().collect(),
            ParamPath::Bag { bag, field } => {
                let (group, name) = field.split_once('.').unwrap_or(("", field));
                d.bags
                    .iter_mut()
                    .enumerate()
                    .filter(|(i, b)| bag.matches(*i, &b.name))
                    .filter_map(|(_, b)| match group {
                        "shape" => shape_mut(&mut b.shape, name),
                        _ => match name {
                            "gamma" => Some(&mut b.gas.gamma),
                            "gas_constant" => Some(&mut b.gas.gas_constant),
                            "initial_gauge_pressure_pa" => {
                                Some(&mut b.gas.initial_gauge_pressure_pa)
                            }
                            _ => None,
                        },
                    })
                    .collect()
            }
            ParamPath::Vent { bag, vent, field } => d
                .bags
                .iter_mut()
                .enumerate()
                .filter(|(i, b)| bag.matches(*i, &b.name))
                .flat_map(|(_, b)| {
                    b.vents
                        .iter_mut()
                        .enumerate()
                        .filter(|(j, v)| vent.matches(*j, v.name()))
                        .filter_map(|(_, v)| vent_mut(v, field))
                })
                .collect(),
        }
    }

    /// The values the path selects in `d`.
    pub fn values(&self, d: &Design) -> Vec<f64> {
        let mut copy = d.clone();
        self.fields_mut(&mut copy).into_iter().map(|v| *v).collect()
    }
}

/// How a value is written to several selected fields.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Split {
    /// Every field gets the value. Default.
    #[default]
    Each,
    /// The value is a total, shared between the fields in proportion to their current values
    /// (e.g. a system vent area split between bags by volume).
    Proportional,
}

/// Sets the fields `path` selects in `d` to `value` (see [`Split`]); returns how many were set.
pub fn set(d: &mut Design, path: &ParamPath, value: f64, split: Split) -> usize {
    let mut fields = path.fields_mut(d);
    let n = fields.len();
    match split {
        Split::Each => fields.iter_mut().for_each(|f| **f = value),
        Split::Proportional => {
            let total: f64 = fields.iter().map(|f| **f).sum();
            for f in fields.iter_mut() {
                **f = if total != 0.0 {
                    value * **f / total
                } else {
                    value / n as f64
                };
            }
        }
    }
    n
}

/// The value a path has in `d` as a sweep sees it: the sum for [`Split::Proportional`], the
/// first field for [`Split::Each`].
pub fn get(d: &Design, path: &ParamPath, split: Split) -> Option<f64> {
    let v = path.values(d);
    match split {
        Split::Each => v.first().copied(),
        Split::Proportional => (!v.is_empty()).then(|| v.iter().sum()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    #[test]
    fn paths_select_by_index_name_and_wildcard() {
        let mut d = preset("tl-stream-2524.ron").unwrap().unwrap();
        let p = ParamPath::parse("bags[main].vents[lid].open_pressure_pa").unwrap();
        assert_eq!(p.values(&d), vec![12000.0]);
        let all = ParamPath::parse("bags[*].vents[lid].min_pressure_pa").unwrap();
        assert_eq!(set(&mut d, &all, 5000.0, Split::Each), 3);
        assert_eq!(all.values(&d), vec![5000.0; 3]);
        let area = ParamPath::parse("bags[*].vents[burst].area_m2").unwrap();
        let before = area.values(&d);
        set(&mut d, &area, 0.30, Split::Proportional);
        let after = area.values(&d);
        assert!((after.iter().sum::<f64>() - 0.30).abs() < 1e-12);
        assert!((after[0] / after[1] - before[0] / before[1]).abs() < 1e-12);
        let m = ParamPath::parse("payload.mass_kg").unwrap();
        set(&mut d, &m, 500.0, Split::Each);
        assert_eq!(d.payload.mass_kg, 500.0);
        let r = ParamPath::parse("bags[0].shape.radius_m").unwrap();
        assert_eq!(r.values(&d), vec![1.1]);
    }

    #[test]
    fn unknown_paths_name_the_known_fields() {
        let e = ParamPath::parse("bags[0].vents[lid].colour").unwrap_err();
        assert!(e.reason.contains("open_pressure_pa"), "{e}");
        assert!(ParamPath::parse("payload.weight").is_err());
        assert!(ParamPath::parse("bags[0].frobs").is_err());
    }
}
