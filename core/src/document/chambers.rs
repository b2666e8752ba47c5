//! A design's chambers: each bag's main chamber, then the inner bags in bag order, as the run
//! numbers them; finding a link's sides; validating inner bags and links with field paths.

use crate::document::bag_checks::{MAX_PRESSURE_PA, check_cd, check_gas, check_shape, check_vents};
use crate::document::design::Design;
use crate::document::problem::{Checker, fmt_value};
use crate::physics::chamber::{ChamberRef, InnerBag};

/// Why a rigid-body design refuses chambers.
pub const VERTICAL_ONLY: &str = "inner bags and links are in the vertical model only for now";

/// Heights at which an inner bag's volume is held below its bag's: this many, evenly spaced
/// up to the inner bag's inflated height.
const VOLUME_SAMPLES: usize = 32;

impl Design {
    /// Number of chambers: one per bag and one per inner bag.
    pub fn chamber_count(&self) -> usize {
        self.bags.len() + self.bags.iter().filter(|b| b.inner.is_some()).count()
    }

    /// The run's index of a chamber: bag `i`'s main chamber is `i`; the inner bags follow the
    /// bags, in bag order. `None` when no bag has that name, or it has no inner bag.
    pub fn chamber_index(&self, r: &ChamberRef) -> Option<usize> {
        let i = self.bags.iter().position(|b| b.name == r.bag)?;
        if !r.inner {
            return Some(i);
        }
        self.bags[i].inner.as_ref()?;
        let before = self.bags[..i].iter().filter(|b| b.inner.is_some()).count();
        Some(self.bags.len() + before)
    }

    /// For each inner bag in chamber order, the index of the bag it sits in.
    pub fn inner_owners(&self) -> impl Iterator<Item = usize> + '_ {
        self.bags
            .iter()
            .enumerate()
            .filter(|(_, b)| b.inner.is_some())
            .map(|(i, _)| i)
    }

    /// Checks bag `i`'s inner bag (`bags[i].inner.…`).
    pub(crate) fn check_inner(&self, c: &mut Checker, i: usize, inner: &InnerBag) {
        let p = format!("bags[{i}].inner");
        let outer = &self.bags[i];
        if self.landing.is_some() {
            c.push(p.clone(), VERTICAL_ONLY);
        }
        if inner.name.trim().is_empty() {
            c.push(format!("{p}.name"), "must not be empty");
        } else if self.bags.iter().any(|b| b.name == inner.name)
            || self.bags[..i]
                .iter()
                .filter_map(|b| b.inner.as_ref())
                .any(|n| n.name == inner.name)
        {
            c.push(
                format!("{p}.name"),
                format!(
                    "\"{}\" is used by a bag or an earlier inner bag; names must be unique",
                    inner.name
                ),
            );
        }
        let errors = c.0.len();
        check_shape(c, &format!("{p}.shape"), &inner.shape);
        check_gas(c, &format!("{p}.gas"), &inner.gas, 0.0);
        check_vents(c, &p, &inner.vents);
        if c.0.len() > errors {
            return;
        }
        let (h_in, h_out) = (inner.shape.initial_height(), outer.shape.initial_height());
        // NaN fails too: only a height strictly below its bag's passes.
        if h_in.partial_cmp(&h_out) != Some(std::cmp::Ordering::Less) {
            c.push(
                format!("{p}.shape"),
                format!(
                    "the inner bag's height {} m must be below its bag's {} m",
                    fmt_value(h_in),
                    fmt_value(h_out)
                ),
            );
            return;
        }
        // The outer chamber keeps a volume at every height the inner bag bears at.
        for k in 1..=VOLUME_SAMPLES {
            let h = h_in * k as f64 / VOLUME_SAMPLES as f64;
            let (vi, vo) = (
                inner.shape.state(h).volume_m3,
                outer.shape.state(h).volume_m3,
            );
            if vi.partial_cmp(&vo) != Some(std::cmp::Ordering::Less) {
                c.push(
                    format!("{p}.shape"),
                    format!(
                        "the inner bag's volume {} m³ at height {} m fills its bag's {} m³; \
                         it must fit inside",
                        fmt_value(vi),
                        fmt_value(h),
                        fmt_value(vo)
                    ),
                );
                return;
            }
        }
    }
}

/// Checks the design's links (`links[k].…`), appending every problem.
pub(crate) fn validate_links(d: &Design, c: &mut Checker) {
    if !d.links.is_empty() && d.landing.is_some() {
        c.push("links", VERTICAL_ONLY);
    }
    for (k, link) in d.links.iter().enumerate() {
        let p = format!("links[{k}]");
        if link.name.trim().is_empty() {
            c.push(format!("{p}.name"), "must not be empty");
        } else if d.links[..k].iter().any(|l| l.name == link.name) {
            c.push(
                format!("{p}.name"),
                format!(
                    "\"{}\" is used by an earlier link; names must be unique",
                    link.name
                ),
            );
        }
        let mut sides = [None, None];
        for (s, (side, r)) in [("a", &link.a), ("b", &link.b)].into_iter().enumerate() {
            let sp = format!("{p}.{side}");
            match d.bags.iter().find(|b| b.name == r.bag) {
                None => c.push(
                    format!("{sp}.bag"),
                    format!("no bag is named \"{}\"", r.bag),
                ),
                Some(b) if r.inner && b.inner.is_none() => c.push(
                    format!("{sp}.inner"),
                    format!("bag \"{}\" has no inner bag", r.bag),
                ),
                Some(b) => {
                    let (gas, fabric) = match (&b.inner, r.inner) {
                        (Some(n), true) => (&n.gas, false),
                        _ => (&b.gas, b.fabric.is_some()),
                    };
                    if fabric {
                        c.push(
                            format!("{sp}.bag"),
                            format!(
                                "bag \"{}\" has a compliant fabric; a linked chamber must be \
                                 inextensible for now",
                                r.bag
                            ),
                        );
                    }
                    sides[s] = Some(gas);
                }
            }
        }
        if link.a == link.b {
            c.push(
                format!("{p}.b"),
                format!("links chamber {} to itself", link.a),
            );
        }
        if let [Some(ga), Some(gb)] = sides
            && (ga.gamma != gb.gamma || ga.gas_constant != gb.gas_constant)
        {
            c.push(
                format!("{p}.b"),
                format!(
                    "the two sides hold different gases (γ {} and {}, R {} and {} J/(kg·K)); \
                     a link needs the same gas on both sides",
                    fmt_value(ga.gamma),
                    fmt_value(gb.gamma),
                    fmt_value(ga.gas_constant),
                    fmt_value(gb.gas_constant)
                ),
            );
        }
        c.positive_max((&*p, "area_m2"), link.area_m2, 1e3, "m²");
        check_cd(c, format!("{p}.discharge"), &link.discharge);
        if let Some(b) = link.burst_pressure_pa {
            c.non_negative_max((&*p, "burst_pressure_pa"), b, MAX_PRESSURE_PA, "Pa");
        }
    }
}
