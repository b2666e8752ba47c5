//! Exact symmetry reduction: bags that are scaled copies of each other share one pressure
//! history, so they are simulated as one bag and the results are split back afterwards.
//!
//! Two bags are scaled copies when their volumes are proportional at every height —
//! semicylinders of the same radius, horizontal cylinders of the same diameter, prisms (boxes
//! and vertical cylinders) of the same height, tables with the same heights and proportional
//! volumes, identical pillows — their gas is the same, and their vents match one for one (same
//! kind, opening pressures and discharge model) with areas in the same proportion as the
//! volumes. Then `m_i/V_i`, hence pressure, temperature and every vent's regime, are the same
//! in each bag at every instant (the mass-flow and volume equations scale by the same factor),
//! and the sum behaves as one bag of the total size. The TL Stream's three bags are such a set;
//! merging them makes its run about three times cheaper with identical results up to rounding.

use crate::document::design::Design;
use crate::physics::bag::Bag;
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;
use crate::run::results::{BagSummary, BagTrace, Event, Run, VentSummary, VentTrace};

/// Relative tolerance for "proportional" (presets carry 10 significant digits).
const REL: f64 = 1e-6;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= REL * a.abs().max(b.abs())
}

/// The volume ratio `V_b/V_a` if `b` is a scaled copy of `a`'s shape.
fn shape_ratio(a: &Shape, b: &Shape) -> Option<f64> {
    use Shape::*;
    let prism = |s: &Shape| match s {
        Box {
            length_m,
            width_m,
            height_m,
        } => Some((length_m * width_m, *height_m)),
        VerticalCylinder {
            diameter_m,
            height_m,
        } => Some((
            std::f64::consts::PI * diameter_m * diameter_m / 4.0,
            *height_m,
        )),
        _ => None,
    };
    match (a, b) {
        (
            Semicylinder {
                radius_m: ra,
                length_m: la,
            },
            Semicylinder {
                radius_m: rb,
                length_m: lb,
            },
        ) if ra == rb => Some(lb / la),
        (
            HorizontalCylinder {
                diameter_m: da,
                length_m: la,
            },
            HorizontalCylinder {
                diameter_m: db,
                length_m: lb,
            },
        ) if da == db => Some(lb / la),
        (Pillow { .. }, Pillow { .. }) if a == b => Some(1.0),
        (
            Table {
                heights_m: ha,
                volumes_m3: va,
                ..
            },
            Table {
                heights_m: hb,
                volumes_m3: vb,
                ..
            },
        ) if ha == hb && va.len() == vb.len() => {
            let last = *va.last()?;
            let k = vb.last()? / last;
            va.iter()
                .zip(vb)
                .all(|(x, y)| close(x * k, *y))
                .then_some(k)
        }
        _ => {
            let ((ba, ha), (bb, hb)) = (prism(a)?, prism(b)?);
            (ha == hb).then_some(bb / ba)
        }
    }
}

/// True when `b`'s vents are `a`'s scaled by `k` in area.
fn vents_scale(a: &[Vent], b: &[Vent], k: f64) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| match (x, y) {
            (
                Vent::Fixed {
                    area_m2: aa,
                    open_pressure_pa: pa,
                    discharge: da,
                    ..
                },
                Vent::Fixed {
                    area_m2: ab,
                    open_pressure_pa: pb,
                    discharge: db,
                    ..
                },
            ) => pa == pb && da == db && close(aa * k, *ab),
            (
                Vent::Variable {
                    max_area_m2: aa,
                    open_pressure_pa: oa,
                    min_pressure_pa: na,
                    max_pressure_pa: xa,
                    discharge: da,
                    ..
                },
                Vent::Variable {
                    max_area_m2: ab,
                    open_pressure_pa: ob,
                    min_pressure_pa: nb,
                    max_pressure_pa: xb,
                    discharge: db,
                    ..
                },
            ) => oa == ob && na == nb && xa == xb && da == db && close(aa * k, *ab),
            _ => false,
        })
}

/// `a`'s shape scaled in volume by `k`.
fn scaled_shape(s: &Shape, k: f64) -> Shape {
    match s.clone() {
        Shape::Box {
            length_m,
            width_m,
            height_m,
        } => Shape::Box {
            length_m: length_m * k,
            width_m,
            height_m,
        },
        Shape::VerticalCylinder {
            diameter_m,
            height_m,
        } => Shape::VerticalCylinder {
            diameter_m: diameter_m * k.sqrt(),
            height_m,
        },
        Shape::HorizontalCylinder {
            diameter_m,
            length_m,
        } => Shape::HorizontalCylinder {
            diameter_m,
            length_m: length_m * k,
        },
        Shape::Semicylinder { radius_m, length_m } => Shape::Semicylinder {
            radius_m,
            length_m: length_m * k,
        },
        // Pillows merge only when identical; scale them as a table would.
        Shape::Pillow { .. } => s.clone(),
        Shape::Table {
            heights_m,
            volumes_m3,
            fabric_area_m2,
        } => Shape::Table {
            heights_m,
            volumes_m3: volumes_m3.iter().map(|v| v * k).collect(),
            fabric_area_m2: fabric_area_m2 * k,
        },
    }
}

/// One group of scaled-copy bags.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// `(original bag index, share of the group's volume)`.
    pub members: Vec<(usize, f64)>,
}

/// A design with its scaled-copy bags merged, and how to split the results back.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    /// The reduced design: one bag per group.
    pub design: Design,
    /// The groups, in the reduced design's bag order.
    pub groups: Vec<Group>,
}

/// Merges scaled-copy bags. `None` when no two bags merge (nothing to gain).
pub fn reduce(d: &Design) -> Option<Reduction> {
    // Bags under a rigid body sit at different places: none stands for another.
    if d.landing.is_some() {
        return None;
    }
    // Inner bags and links tie chambers to each other: none stands for another.
    if d.has_chambers() {
        return None;
    }
    let mut groups: Vec<(usize, Vec<(usize, f64)>)> = Vec::new();
    'bags: for (i, b) in d.bags.iter().enumerate() {
        for (first, members) in groups.iter_mut() {
            let a: &Bag = &d.bags[*first];
            if a.gas != b.gas || a.fabric != b.fabric {
                continue;
            }
            // Mixed pillow kinds (and pillows, unless identical) do not scale.
            if matches!(a.shape, Shape::Pillow { .. }) && a.shape != b.shape {
                continue;
            }
            if let Some(k) = shape_ratio(&a.shape, &b.shape)
                && k.is_finite()
                && k > 0.0
                && vents_scale(&a.vents, &b.vents, k)
            {
                members.push((i, k));
                continue 'bags;
            }
        }
        groups.push((i, vec![(i, 1.0)]));
    }
    if groups.len() == d.bags.len() {
        return None;
    }
    let mut design = d.clone();
    design.bags = groups
        .iter()
        .map(|(first, members)| {
            let total: f64 = members.iter().map(|(_, k)| k).sum();
            let a = &d.bags[*first];
            Bag {
                name: a.name.clone(),
                shape: scaled_shape(&a.shape, total),
                gas: a.gas.clone(),
                // Same fabric and radius: the compliance scales with the volume, as it must.
                fabric: a.fabric.clone(),
                inner: None,
                vents: a
                    .vents
                    .iter()
                    .map(|v| {
                        let mut v = v.clone();
                        match &mut v {
                            Vent::Fixed { area_m2, .. } => *area_m2 *= total,
                            Vent::Variable { max_area_m2, .. } => *max_area_m2 *= total,
                            // Never merged (vents_scale), so `total` is 1 here.
                            Vent::Hinged { .. } => {}
                        }
                        v
                    })
                    .collect(),
            }
        })
        .collect();
    let groups = groups
        .into_iter()
        .map(|(_, members)| {
            let total: f64 = members.iter().map(|(_, k)| k).sum();
            Group {
                members: members.into_iter().map(|(i, k)| (i, k / total)).collect(),
            }
        })
        .collect();
    Some(Reduction { design, groups })
}

fn scale(v: &[f64], f: f64) -> Vec<f64> {
    v.iter().map(|x| x * f).collect()
}

/// Splits a run of the reduced design back into the original design's bags.
pub fn expand(original: &Design, red: &Reduction, mut run: Run) -> Run {
    let n = original.bags.len();
    // Per original bag: (group, share).
    let mut of = vec![(0, 1.0); n];
    for (g, group) in red.groups.iter().enumerate() {
        for &(i, f) in &group.members {
            of[i] = (g, f);
        }
    }
    let trace_bags = std::mem::take(&mut run.trace.bags);
    if !trace_bags.is_empty() {
        run.trace.bags = (0..n)
            .map(|i| {
                let (g, f) = of[i];
                let t = &trace_bags[g];
                BagTrace {
                    name: original.bags[i].name.clone(),
                    gauge_pressure_pa: t.gauge_pressure_pa.clone(),
                    volume_m3: scale(&t.volume_m3, f),
                    gas_mass_kg: scale(&t.gas_mass_kg, f),
                    temperature_k: t.temperature_k.clone(),
                    mass_flow_kgps: scale(&t.mass_flow_kgps, f),
                    vents: t
                        .vents
                        .iter()
                        .zip(&original.bags[i].vents)
                        .map(|(v, ov)| VentTrace {
                            name: ov.name().to_owned(),
                            area_m2: scale(&v.area_m2, f),
                            mass_flow_kgps: scale(&v.mass_flow_kgps, f),
                            regime: v.regime.clone(),
                            lid_angle_deg: v.lid_angle_deg.clone(),
                        })
                        .collect(),
                }
            })
            .collect();
    }
    let s = &mut run.summary;
    let bags = std::mem::take(&mut s.bags);
    s.bags = (0..n)
        .map(|i| {
            let (g, f) = of[i];
            let b = &bags[g];
            BagSummary {
                name: original.bags[i].name.clone(),
                peak_pressure_pa: b.peak_pressure_pa,
                peak_pressure_time_s: b.peak_pressure_time_s,
                initial_gas_mass_kg: b.initial_gas_mass_kg * f,
                vented_mass_kg: b.vented_mass_kg * f,
                vents: b
                    .vents
                    .iter()
                    .zip(&original.bags[i].vents)
                    .map(|(v, ov)| VentSummary {
                        name: ov.name().to_owned(),
                        vented_mass_kg: v.vented_mass_kg * f,
                        ..v.clone()
                    })
                    .collect(),
            }
        })
        .collect();
    s.peak_pressure_bag = red
        .groups
        .get(s.peak_pressure_bag)
        .and_then(|g| g.members.first())
        .map_or(0, |m| m.0);
    // Counts over vents: each member's vents did what the group's did.
    s.lid_reopenings = red
        .groups
        .iter()
        .zip(&bags)
        .map(|(g, b)| {
            g.members.len() as u32 * b.vents.iter().map(|v| v.lid_reopenings).sum::<u32>()
        })
        .sum();
    let events = std::mem::take(&mut run.events);
    for e in events {
        match e.bag {
            Some(g) => {
                for &(i, _) in &red.groups[g].members {
                    run.events.push(Event {
                        bag: Some(i),
                        ..e.clone()
                    });
                }
            }
            None => run.events.push(e),
        }
    }
    run.summary.stats.events = run.events.len();
    run
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;
    use crate::run::simulation::simulate_unreduced;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-12)
    }

    #[test]
    fn the_tl_streams_three_bags_merge_into_one() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let r = reduce(&d).unwrap();
        assert_eq!(r.design.bags.len(), 1);
        assert_eq!(r.groups[0].members.len(), 3);
        assert!(rel(r.design.total_volume(), d.total_volume()) < 1e-12);
    }

    #[test]
    fn merged_and_unmerged_runs_agree() {
        for name in ["tl-stream-2509.ron", "tl-stream-2524.ron"] {
            let mut d = preset(name).unwrap().unwrap();
            d.solver.rtol = 1e-9;
            let merged = crate::simulate(&d).unwrap();
            let full = simulate_unreduced(&d).unwrap();
            let (a, b) = (&merged.summary, &full.summary);
            assert!(rel(a.peak_g, b.peak_g) < 1e-6, "{name}");
            assert!(rel(a.peak_pressure_pa, b.peak_pressure_pa) < 1e-6);
            assert!(rel(a.work_j, b.work_j) < 1e-7);
            assert!(rel(a.end_velocity_mps, b.end_velocity_mps) < 1e-5);
            assert_eq!(a.end_reason, b.end_reason);
            assert_eq!(a.bags.len(), b.bags.len());
            for (x, y) in a.bags.iter().zip(&b.bags) {
                assert_eq!(x.name, y.name);
                assert!(rel(x.vented_mass_kg, y.vented_mass_kg) < 1e-5, "{}", x.name);
                for (vx, vy) in x.vents.iter().zip(&y.vents) {
                    assert_eq!(vx.lid_closings, vy.lid_closings);
                    assert!((vx.burst_time_s.unwrap() - vy.burst_time_s.unwrap()).abs() < 1e-6);
                }
            }
            assert_eq!(a.lid_reopenings, b.lid_reopenings);
            assert_eq!(merged.trace.bags.len(), full.trace.bags.len());
            assert_eq!(merged.trace.bags[1].vents.len(), 2);
        }
    }

    #[test]
    fn different_bags_do_not_merge() {
        let mut d = preset("tl-stream.ron").unwrap().unwrap();
        if let Vent::Fixed { area_m2, .. } = &mut d.bags[2].vents[0] {
            *area_m2 *= 1.5;
        }
        let r = reduce(&d).unwrap();
        assert_eq!(
            r.design.bags.len(),
            2,
            "main and left merge, right does not"
        );
        d.bags[1].gas.initial_gauge_pressure_pa = 100.0;
        assert!(reduce(&d).is_none());
    }
}
