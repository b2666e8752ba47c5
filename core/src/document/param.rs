//! Addressing numeric design parameters by path, e.g. `bags[main].vents[lid].open_pressure_pa`.
//!
//! A path names a field the way the design file nests it. A bag or vent is selected by index
//! (`bags[0]`), by name (`bags[main]`) or all at once (`bags[*]`); a path that selects several
//! fields sets them all. The discharge coefficient of a vent with a constant `c_D` is
//! `...vents[lid].discharge`. A rigid-body design's bag mounts are `landing.mounts[M].FIELD`,
//! `M` the mount's index in `landing.mounts`, its bag's name or `*`
//! (`landing.mounts[main].x_m`); the landing section's other numbers are plain paths
//! (`landing.touchdown.drift_speed_mps`) and select nothing in a design without one. The
//! fields a path may name are those of [`crate::document::catalog`].

use crate::document::catalog::{self, Entry, Scope, Slot};
use crate::document::design::Design;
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
    /// A top-level field: `payload.mass_kg`, `impact.speed_mps`, `environment.*`, `solver.*`,
    /// `criteria.*` (the global fields of [`catalog::TABLE`]).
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
    /// `bags[B].inner.vents[V].FIELD`: a vent of a bag's inner bag.
    InnerVent {
        /// Which bags (their inner bags' vents).
        bag: Selector,
        /// Which vents of those inner bags.
        vent: Selector,
        /// The vent field.
        field: String,
    },
    /// `links[L].FIELD`: a link between chambers.
    Link {
        /// Which links (by index or name).
        link: Selector,
        /// The link field.
        field: String,
    },
    /// `landing.mounts[M].FIELD`: the mount of a bag in the landing section.
    Mount {
        /// Which mounts (by index in `landing.mounts` or by bag name).
        mount: Selector,
        /// The mount field.
        field: String,
    },
    /// `landing.seats[S].FIELD`: a crew seat of the landing section.
    Seat {
        /// Which seats (by index or name).
        seat: Selector,
        /// The seat field.
        field: String,
    },
    /// `landing.points[P].FIELD`: an airframe point of the landing section.
    Point {
        /// Which points (by index or name).
        point: Selector,
        /// The point field.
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
    /// Parses and checks a path against the field names of [`catalog::TABLE`].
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
                    [group @ ("shape" | "gas" | "fabric"), field] => ParamPath::Bag {
                        bag,
                        field: format!("{group}.{field}"),
                    },
                    ["inner", group @ ("shape" | "gas"), field] => ParamPath::Bag {
                        bag,
                        field: format!("inner.{group}.{field}"),
                    },
                    ["inner", v, field] if v.starts_with("vents[") => {
                        let (_, vs) = indexed(v).ok_or_else(|| err("expected vents[SELECTOR]"))?;
                        ParamPath::InnerVent {
                            bag,
                            vent: Selector::parse(vs),
                            field: (*field).to_owned(),
                        }
                    }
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
                            "expected bags[B].shape.F, bags[B].gas.F, bags[B].fabric.F, bags[B].vents[V].F, bags[B].inner.shape.F, bags[B].inner.gas.F or bags[B].inner.vents[V].F",
                        ));
                    }
                }
            }
            [first, rest @ ..] if first.starts_with("links[") => {
                let (_, l) = indexed(first).ok_or_else(|| err("expected links[SELECTOR]"))?;
                match rest {
                    [field] => ParamPath::Link {
                        link: Selector::parse(l),
                        field: (*field).to_owned(),
                    },
                    _ => return Err(err("expected links[L].F")),
                }
            }
            ["landing", m, rest @ ..] if m.starts_with("mounts[") => {
                let (_, ms) = indexed(m).ok_or_else(|| err("expected mounts[SELECTOR]"))?;
                match rest {
                    [field] => ParamPath::Mount {
                        mount: Selector::parse(ms),
                        field: (*field).to_owned(),
                    },
                    _ => return Err(err("expected landing.mounts[M].F")),
                }
            }
            ["landing", p, rest @ ..] if p.starts_with("seats[") || p.starts_with("points[") => {
                let (list, sel) = indexed(p)
                    .ok_or_else(|| err("expected seats[SELECTOR] or points[SELECTOR]"))?;
                let [field] = rest else {
                    return Err(err("expected landing.seats[S].F or landing.points[P].F"));
                };
                let (sel, field) = (Selector::parse(sel), (*field).to_owned());
                if list == "seats" {
                    ParamPath::Seat { seat: sel, field }
                } else {
                    ParamPath::Point { point: sel, field }
                }
            }
            _ => ParamPath::Global(path.to_owned()),
        };
        let known = catalog::fields(match &parsed {
            ParamPath::Global(_) => Scope::Global,
            ParamPath::Bag { .. } => Scope::Bag,
            ParamPath::Vent { .. } | ParamPath::InnerVent { .. } => Scope::Vent,
            ParamPath::Link { .. } => Scope::Link,
            ParamPath::Mount { .. } => Scope::Mount,
            ParamPath::Seat { .. } => Scope::Seat,
            ParamPath::Point { .. } => Scope::Point,
        });
        let name = match &parsed {
            ParamPath::Global(f)
            | ParamPath::Bag { field: f, .. }
            | ParamPath::Vent { field: f, .. }
            | ParamPath::InnerVent { field: f, .. }
            | ParamPath::Link { field: f, .. }
            | ParamPath::Mount { field: f, .. }
            | ParamPath::Seat { field: f, .. }
            | ParamPath::Point { field: f, .. } => f,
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

/// The first entry of `scope` named `field` that reaches a field through `reach`, with it.
fn first_reaching<'a, T: ?Sized>(
    scope: Scope,
    field: &str,
    item: &'a mut T,
    reach: impl for<'b> Fn(&'static Entry, &'b mut T) -> Option<Slot<'b>>,
) -> Option<(&'static Entry, Slot<'a>)> {
    // Two passes: the first probes (and drops) each entry's borrow, the second keeps one.
    let entry = catalog::of_scope(scope, field)
        .filter(|e| e.field == field)
        .find(|e| reach(e, item).is_some())?;
    // The probe just succeeded on the same item, so this is `Some`.
    let slot = reach(entry, item)?;
    Some((entry, slot))
}

impl ParamPath {
    /// Every field the path selects in `d`, in design order, each with the table entry that
    /// applies to it. Empty when none matches.
    pub fn slots<'a>(&self, d: &'a mut Design) -> Vec<(&'static Entry, Slot<'a>)> {
        match self {
            ParamPath::Global(f) => first_reaching(Scope::Global, f, d, |e, d| e.design_slot(d))
                .into_iter()
                .collect(),
            ParamPath::Bag { bag, field } => d
                .bags
                .iter_mut()
                .enumerate()
                .filter(|(i, b)| bag.matches(*i, &b.name))
                .filter_map(|(_, b)| first_reaching(Scope::Bag, field, b, |e, b| e.bag_slot(b)))
                .collect(),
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
                        .filter_map(|(_, v)| {
                            first_reaching(Scope::Vent, field, v, |e, v| e.vent_slot(v))
                        })
                })
                .collect(),
            ParamPath::InnerVent { bag, vent, field } => d
                .bags
                .iter_mut()
                .enumerate()
                .filter(|(i, b)| bag.matches(*i, &b.name))
                .filter_map(|(_, b)| b.inner.as_mut())
                .flat_map(|n| {
                    n.vents
                        .iter_mut()
                        .enumerate()
                        .filter(|(j, v)| vent.matches(*j, v.name()))
                        .filter_map(|(_, v)| {
                            first_reaching(Scope::Vent, field, v, |e, v| e.vent_slot(v))
                        })
                })
                .collect(),
            ParamPath::Link { link, field } => d
                .links
                .iter_mut()
                .enumerate()
                .filter(|(i, l)| link.matches(*i, &l.name))
                .filter_map(|(_, l)| first_reaching(Scope::Link, field, l, |e, l| e.link_slot(l)))
                .collect(),
            ParamPath::Mount { mount, field } => d
                .landing
                .iter_mut()
                .flat_map(|l| l.mounts.iter_mut().enumerate())
                .filter(|(i, m)| mount.matches(*i, &m.bag))
                .filter_map(|(_, m)| first_reaching(Scope::Mount, field, m, |e, m| e.mount_slot(m)))
                .collect(),
            ParamPath::Seat { seat, field } => d
                .landing
                .iter_mut()
                .flat_map(|l| l.seats.iter_mut().enumerate())
                .filter(|(i, p)| seat.matches(*i, &p.name))
                .filter_map(|(_, p)| first_reaching(Scope::Seat, field, p, |e, p| e.point_slot(p)))
                .collect(),
            ParamPath::Point { point, field } => d
                .landing
                .iter_mut()
                .flat_map(|l| l.points.iter_mut().enumerate())
                .filter(|(i, p)| point.matches(*i, &p.name))
                .filter_map(|(_, p)| first_reaching(Scope::Point, field, p, |e, p| e.point_slot(p)))
                .collect(),
        }
    }

    /// True when the path names a field of the rigid-body landing model (the landing section
    /// or its criteria), which a design without a landing section does not have.
    pub fn is_landing(&self) -> bool {
        match self {
            ParamPath::Mount { .. } | ParamPath::Seat { .. } | ParamPath::Point { .. } => true,
            ParamPath::Global(f) => catalog::of_scope(Scope::Global, f)
                .any(|e| e.field == f.as_str() && e.landing_only()),
            _ => false,
        }
    }

    /// The values the path selects in `d` (an optional field that is off has none).
    pub fn values(&self, d: &Design) -> Vec<f64> {
        let mut copy = d.clone();
        self.slots(&mut copy)
            .into_iter()
            .filter_map(|(_, s)| s.value())
            .collect()
    }

    /// The table entries of the fields the path selects in `d` (optional fields that are off
    /// included), in design order.
    pub fn entries(&self, d: &Design) -> Vec<&'static Entry> {
        let mut copy = d.clone();
        self.slots(&mut copy).into_iter().map(|(e, _)| e).collect()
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
/// An optional field that is off is switched on (at its share of `value`, counting its
/// current value as 0).
pub fn set(d: &mut Design, path: &ParamPath, value: f64, split: Split) -> usize {
    let mut slots = path.slots(d);
    let n = slots.len();
    match split {
        Split::Each => slots.iter_mut().for_each(|(_, s)| s.set(value)),
        Split::Proportional => {
            let current: Vec<f64> = slots
                .iter()
                .map(|(_, s)| s.value().unwrap_or(0.0))
                .collect();
            let total: f64 = current.iter().sum();
            for ((_, s), c) in slots.iter_mut().zip(current) {
                s.set(if total != 0.0 {
                    value * c / total
                } else {
                    value / n as f64
                });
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
    fn optional_counts_and_variant_fields_are_settable_by_path() {
        let mut d = preset("tl-stream.ron").unwrap().unwrap();
        let dri = ParamPath::parse("criteria.max_dri").unwrap();
        assert_eq!(d.criteria.max_dri, None);
        assert!(
            dri.values(&d).is_empty(),
            "an optional field that is off has no value"
        );
        assert_eq!(set(&mut d, &dri, 17.7, Split::Each), 1);
        assert_eq!(d.criteria.max_dri, Some(17.7));
        let steps = ParamPath::parse("solver.max_steps").unwrap();
        set(&mut d, &steps, 2500.4, Split::Each);
        assert_eq!(d.solver.max_steps, 2500);
        let alt = ParamPath::parse("environment.ambient.altitude_m").unwrap();
        set(&mut d, &alt, 800.0, Split::Each);
        assert_eq!(alt.values(&d), vec![800.0]);
        let p_atm = ParamPath::parse("environment.ambient.pressure_pa").unwrap();
        assert_eq!(
            set(&mut d, &p_atm, 9e4, Split::Each),
            0,
            "ISA has no explicit pressure"
        );
        let t0 = ParamPath::parse("bags[*].gas.initial_temperature_k").unwrap();
        assert_eq!(set(&mut d, &t0, 300.0, Split::Each), 3);
        assert!(
            d.bags
                .iter()
                .all(|b| b.gas.initial_temperature_k == Some(300.0))
        );
        let e = ParamPath::parse("bags[0].shape.radius_m")
            .unwrap()
            .entries(&d);
        assert_eq!(e[0].info().label, "Radius R = h0");
    }

    #[test]
    fn landing_paths_select_only_in_rigid_body_designs() {
        let mut d = preset("tl-stream-drift.ron").unwrap().unwrap();
        let v = ParamPath::parse("landing.touchdown.drift_speed_mps").unwrap();
        assert!(v.is_landing());
        assert_eq!(v.values(&d), vec![5.0]);
        assert_eq!(set(&mut d, &v, 7.5, Split::Each), 1);
        assert_eq!(d.landing.as_ref().unwrap().touchdown.drift_speed_mps, 7.5);
        let x = ParamPath::parse("landing.mounts[left-wing].y_m").unwrap();
        assert_eq!(x.values(&d), vec![2.3]);
        let all = ParamPath::parse("landing.mounts[*].x_m").unwrap();
        assert_eq!(set(&mut d, &all, 0.25, Split::Each), 3);
        let by_index = ParamPath::parse("landing.mounts[2].x_m").unwrap();
        assert_eq!(by_index.values(&d), vec![0.25]);
        let strips = ParamPath::parse("landing.strips").unwrap();
        set(&mut d, &strips, 8.2, Split::Each);
        assert_eq!(d.landing.as_ref().unwrap().strips, 8);
        let pitch = ParamPath::parse("criteria.max_pitch_deg").unwrap();
        assert!(pitch.is_landing());
        assert_eq!(pitch.values(&d), vec![30.0]);
        d.validate().unwrap();
        // A vertical design has none of them: nothing is set, nothing panics.
        let mut vertical = preset("tl-stream.ron").unwrap().unwrap();
        let before = vertical.clone();
        for p in [&v, &x, &all, &strips, &pitch] {
            assert_eq!(set(&mut vertical, p, 1.0, Split::Each), 0);
            assert!(p.values(&vertical).is_empty());
        }
        assert_eq!(vertical, before);
        assert!(!ParamPath::parse("payload.mass_kg").unwrap().is_landing());
        assert!(ParamPath::parse("landing.mounts[0].colour").is_err());
        assert!(ParamPath::parse("landing.mounts[0]").is_err());
        assert!(ParamPath::parse("landing.touchdown.frobs").is_err());
    }

    #[test]
    fn inner_bag_and_link_paths_reach_their_fields() {
        use crate::physics::chamber::{ChamberRef, InnerBag, Link};
        let mut d = preset("tl-stream.ron").unwrap().unwrap();
        let plain = d.clone();
        let h = ParamPath::parse("bags[*].inner.shape.height_m").unwrap();
        assert_eq!(set(&mut d, &h, 0.2, Split::Each), 0, "no inner bags yet");
        assert_eq!(d, plain);
        d.bags[0].inner = Some(InnerBag {
            vents: vec![crate::physics::vent::Vent::fixed("relief", 0.01, 3e4)],
            ..InnerBag::default()
        });
        d.links.push(Link {
            name: "choke".into(),
            a: ChamberRef::main(&d.bags[0].name.clone()),
            b: ChamberRef::inner(&d.bags[0].name.clone()),
            ..Link::default()
        });
        assert_eq!(set(&mut d, &h, 0.2, Split::Each), 1);
        assert_eq!(
            d.bags[0].inner.as_ref().unwrap().shape.initial_height(),
            0.2
        );
        let p0 = ParamPath::parse("bags[0].inner.gas.initial_gauge_pressure_pa").unwrap();
        set(&mut d, &p0, 8000.0, Split::Each);
        assert_eq!(p0.values(&d), vec![8000.0]);
        let relief = ParamPath::parse("bags[0].inner.vents[relief].open_pressure_pa").unwrap();
        assert_eq!(relief.values(&d), vec![3e4]);
        let area = ParamPath::parse("links[choke].area_m2").unwrap();
        set(&mut d, &area, 0.02, Split::Each);
        assert_eq!(d.links[0].area_m2, 0.02);
        let burst = ParamPath::parse("links[*].burst_pressure_pa").unwrap();
        assert!(burst.values(&d).is_empty(), "off: open from the start");
        set(&mut d, &burst, 500.0, Split::Each);
        assert_eq!(d.links[0].burst_pressure_pa, Some(500.0));
        d.validate().unwrap();
        assert!(ParamPath::parse("links[0].colour").is_err());
        assert!(ParamPath::parse("bags[0].inner.frobs.x").is_err());
    }

    #[test]
    fn unknown_paths_name_the_known_fields() {
        let e = ParamPath::parse("bags[0].vents[lid].colour").unwrap_err();
        assert!(e.reason.contains("open_pressure_pa"), "{e}");
        assert!(ParamPath::parse("payload.weight").is_err());
        let e = ParamPath::parse("solver.frobs").unwrap_err();
        assert!(e.reason.contains("solver.output_interval_s"), "{e}");
        assert!(ParamPath::parse("bags[0].frobs").is_err());
    }
}
