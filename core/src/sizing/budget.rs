//! The weight budget of an airbag system (paper sections 1.13–1.14 and 3): fabric, packed volume
//! and container, inflation by electric ducted fans (EDFs), their power, covers, and the rescue
//! system's share of the maximum take-off mass before and after the airbag is added.
//!
//! Inputs live in the design file as [`Budget`] (`Design::budget`); [`weight_budget`] turns them
//! into a [`BudgetReport`] whose [`Worksheet`] shows every row with its formula, inputs, value,
//! unit, limit and the paper's figure. SI units inside (kg, m, m², m³, s, W, V, A); battery
//! capacity is also given in ampere-hours because cells are sold that way.
//!
//! The paper's arithmetic, re-derived in docs/model.md, 'Inflation and weight arithmetic': with ρ = 1.2 kg/m³,
//! D = 120 mm, P = 9631 W, T = 108 N, `v = P/T = 89 m/s` and `ṁ = ρ·S·v = 1.21 kg/s` (printed
//! 1.1); 150 A for 60 s is 2.5 Ah; 18 cells of 60 g are 1.08 kg; one EDF unit is
//! 0.7 + 1.08 + 0.15 = 1.93 kg (printed 1.95, from the rounded "less than 1.1 kg" pack), four
//! are 7.72 kg (printed 7.8); 37.55 m² of 0.82 mm fabric is 0.031 m³, 0.034 m³ with 10 % for
//! folds; 2.7 kg of fabric on 37.55 m² is ≈ 72 g/m².

pub use crate::document::budget_section::{
    BagFans, Budget, Container, Fabric, Fan, Inflation, Power,
};
use crate::document::design::Design;
use crate::document::validate::{Problem, Problems};
use crate::sizing::worksheet::{Item, Limit, Worksheet};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One bag's inflation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BagFill {
    /// Bag name.
    pub bag: String,
    /// Fan type name.
    pub fan: String,
    /// Number of fans `k`.
    pub fans: u32,
    /// Inflated volume `V` (m³).
    pub volume_m3: f64,
    /// Mass flow of all its fans `k·ṁ_T` (kg/s).
    pub mass_flow_kgps: f64,
    /// Fill time `t = ρ·V/(k·ṁ_T)` (s), Eq. (9).
    pub fill_time_s: f64,
    /// True when `fill_time_s ≤ required_time_s`.
    pub in_time: bool,
}

/// One fan type's flow.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FanFlow {
    /// Fan type name.
    pub fan: String,
    /// Flow speed at the fan `v = P/T` (m/s), Eq. (7).
    pub flow_speed_mps: f64,
    /// Mass flow `ṁ_T = ρ·S·v` (kg/s), Eq. (8).
    pub mass_flow_kgps: f64,
    /// Units of this type in the system.
    pub units: u32,
}

/// The battery pack of one EDF unit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Battery {
    /// Capacity needed `C = I·t_run` (Ah).
    pub capacity_ah: f64,
    /// Cells in series `s = ⌈U/U_cell⌉`.
    pub cells_in_series: u32,
    /// Strings in parallel `p` (1 unless `cell_capacity_ah` asks for more).
    pub strings: u32,
    /// Pack mass `s·p·m_cell` (kg).
    pub mass_kg: f64,
    /// Electrical power `U·I` (W).
    pub power_w: f64,
}

/// The computed budget.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BudgetReport {
    /// Design name.
    pub name: String,
    /// Every row, for display.
    pub sheet: Worksheet,
    /// Fabric area of the bags' shapes `Σ A_bag` (m²).
    pub fabric_area_from_shapes_m2: f64,
    /// Fabric area used `A` (m²): the override when set, else the shapes'.
    pub fabric_area_m2: f64,
    /// True when `fabric_area_override_m2` was used.
    pub fabric_area_overridden: bool,
    /// Fabric mass `m_f` (kg).
    pub fabric_mass_kg: f64,
    /// Fabric volume `V_f = A·t_f` (m³).
    pub fabric_volume_m3: f64,
    /// Packed volume `V_p` (m³).
    pub packed_volume_m3: f64,
    /// Length of the cylinder container (m), when one is set.
    pub cylinder_length_m: Option<f64>,
    /// Thickness of the cover container (m), when one is set.
    pub cover_thickness_m: Option<f64>,
    /// Per fan type.
    pub fans: Vec<FanFlow>,
    /// Per bag.
    pub bags: Vec<BagFill>,
    /// Longest fill time of any bag (s).
    pub fill_time_max_s: f64,
    /// Required inflation time (s).
    pub required_time_s: f64,
    /// Battery pack of one EDF unit.
    pub battery: Battery,
    /// EDF units `N = Σ k`.
    pub fan_units: u32,
    /// Mass of one unit `m_EDF + m_battery + m_ESC` (kg) (the mean, if fan types differ).
    pub unit_mass_kg: f64,
    /// All fans (kg).
    pub fans_mass_kg: f64,
    /// All battery packs (kg).
    pub batteries_mass_kg: f64,
    /// All speed controllers (kg).
    pub controllers_mass_kg: f64,
    /// Fans + batteries + controllers (kg).
    pub inflation_mass_kg: f64,
    /// Covers and installation (kg).
    pub covers_mass_kg: f64,
    /// Airbag system total `m_f + m_inflation + m_c` (kg).
    pub total_mass_kg: f64,
    /// `m_TOW` (kg).
    pub mtow_kg: f64,
    /// Parachute rescue system alone (kg).
    pub parachute_system_mass_kg: f64,
    /// `m_PRS / m_TOW` (–).
    pub mtow_fraction_before: f64,
    /// `(m_PRS + m_total) / m_TOW` (–).
    pub mtow_fraction_after: f64,
}

impl BudgetReport {
    /// The report as one JSON object: every field above (`sheet` as `items` and `notes`), plus
    /// `fill_time_s` as an object from bag name to fill time (s) and `over_limit` listing the
    /// keys of the rows over their limits.
    pub fn to_json(&self) -> serde_json::Value {
        let mut v = serde_json::to_value(self).unwrap_or_default();
        if let Some(o) = v.as_object_mut() {
            let fill: serde_json::Map<String, serde_json::Value> = self
                .bags
                .iter()
                .map(|b| (b.bag.clone(), serde_json::json!(b.fill_time_s)))
                .collect();
            o.insert("fill_time_s".into(), fill.into());
            o.insert(
                "inflation_mass_breakdown_kg".into(),
                serde_json::json!({
                    "fans": self.fans_mass_kg,
                    "batteries": self.batteries_mass_kg,
                    "controllers": self.controllers_mass_kg,
                }),
            );
            let over: Vec<&str> = self.sheet.over_limit().map(|i| i.key.as_str()).collect();
            o.insert("over_limit".into(), serde_json::json!(over));
            if let Some(sheet) = o.remove("sheet") {
                o.insert("items".into(), sheet["items"].clone());
                o.insert("notes".into(), sheet["notes"].clone());
            }
        }
        v
    }
}

/// Flow speed at an ideal propulsor `v = P/T` (m/s), from Froude's momentum theory, Eq. (7):
/// `power_w` in W, `thrust_n` in N.
pub fn flow_speed(power_w: f64, thrust_n: f64) -> f64 {
    power_w / thrust_n
}

/// Theoretical mass flow through a fan `ṁ_T = ρ·S·P/T` (kg/s), Eq. (8), `S = π·D²/4` the duct
/// area: `rho` in kg/m³, `diameter_m` in m, `power_w` in W, `thrust_n` in N.
pub fn fan_mass_flow(rho: f64, diameter_m: f64, power_w: f64, thrust_n: f64) -> f64 {
    rho * PI * diameter_m * diameter_m / 4.0 * flow_speed(power_w, thrust_n)
}

/// Time to fill volume `V` (m³) with `k` fans of mass flow `ṁ_T` (kg/s) each, to density `ρ`
/// (kg/m³): `t = ρ·V/(k·ṁ_T)` (s), Eq. (9). Infinite when there is no flow.
pub fn fill_time(rho: f64, volume_m3: f64, fans: u32, mass_flow_kgps: f64) -> f64 {
    let q = f64::from(fans) * mass_flow_kgps;
    if q > 0.0 {
        rho * volume_m3 / q
    } else {
        f64::INFINITY
    }
}

/// Battery capacity to supply `current_a` (A) for `run_time_s` (s): `C = I·t/3600` (Ah).
pub fn battery_capacity_ah(current_a: f64, run_time_s: f64) -> f64 {
    current_a * run_time_s / 3600.0
}

/// Cells in series to reach `voltage_v` (V) with cells of `cell_voltage_v` (V):
/// `s = ⌈U/U_cell⌉` (–). 0 for non-positive inputs.
pub fn cells_in_series(voltage_v: f64, cell_voltage_v: f64) -> u32 {
    ceil_count(voltage_v / cell_voltage_v)
}

/// `⌈x⌉` as a count, with a small tolerance so that 18.000000001 is 18; 0 for non-finite or
/// non-positive `x`, saturating at `u32::MAX`.
fn ceil_count(x: f64) -> u32 {
    if !x.is_finite() || x <= 0.0 {
        return 0;
    }
    let c = (x - 1e-9).ceil();
    if c >= f64::from(u32::MAX) {
        u32::MAX
    } else {
        c.max(1.0) as u32
    }
}

/// Ambient air density `ρ = p/(R·T)` (kg/m³) of the design's environment (ideal gas, dry air).
pub fn ambient_density(d: &Design) -> f64 {
    d.environment.ambient.density_kg_m3()
}

/// Computes the weight budget of a design. The design is validated first (its own checks and
/// [`Design::validate_budget`]); every problem is returned rather than a wrong number.
pub fn weight_budget(d: &Design) -> Result<BudgetReport, Problems> {
    let mut problems = match d.validate() {
        Ok(()) => Vec::new(),
        Err(p) => p.0,
    };
    d.validate_budget(&mut problems);
    dedup_problems(&mut problems);
    if !problems.is_empty() {
        return Err(Problems(problems));
    }
    Ok(compute(d))
}

/// Drops repeated problems, keeping the first of each: `Design::validate` may already run the
/// section checks that the budget and envelope run again.
pub(crate) fn dedup_problems(problems: &mut Vec<Problem>) {
    let mut seen: Vec<Problem> = Vec::new();
    problems.retain(|p| {
        if seen.contains(p) {
            false
        } else {
            seen.push(p.clone());
            true
        }
    });
}

/// The fan type a bag uses and how many, by the budget's assignments.
fn assignment<'a>(b: &'a Budget, bag: &str) -> (Option<&'a Fan>, u32) {
    let inf = &b.inflation;
    match inf.bags.iter().find(|a| a.bag == bag) {
        Some(a) => {
            let fan = match &a.fan {
                Some(name) => inf.fans.iter().find(|f| &f.name == name),
                None => inf.fans.first(),
            };
            (fan, a.count)
        }
        None => (inf.fans.first(), inf.default_fans_per_bag),
    }
}

fn compute(d: &Design) -> BudgetReport {
    let b = &d.budget;
    let mut items = Vec::new();
    let mut notes = Vec::new();

    // Fabric (section 1.13).
    let area_shapes = d.total_fabric_area();
    let area = b.fabric_area_override_m2.unwrap_or(area_shapes);
    let mut it = Item::new(
        "fabric_area_m2",
        "Fabric",
        "fabric area",
        if b.fabric_area_override_m2.is_some() {
            "A = A_override"
        } else {
            "A = Σ A_bag (shape areas, ends and base included)"
        },
        "section 1.13; shape.rs Shape::fabric_area",
        area,
        "m²",
    )
    .paper(37.55);
    for bag in &d.bags {
        it = it.input(
            format!("A_{}", bag.name),
            format!("fabric area of bag {} from its shape", bag.name),
            bag.shape.fabric_area(),
            "m²",
        );
    }
    if let Some(o) = b.fabric_area_override_m2 {
        it = it
            .input("A_override", "fabric_area_override_m2", o, "m²")
            .note(format!(
                "overridden: the shapes give {:.2} m²; the override is used for every fabric row",
                area_shapes
            ));
    }
    items.push(it);
    let fab = &b.fabric;
    let fabric_mass = area * fab.areal_density_kg_m2 * (1.0 + b.seam_mass_allowance);
    items.push(
        Item::new(
            "fabric_mass_kg",
            "Fabric",
            format!("fabric mass ({})", fab.name),
            "m_f = A·ρ_A·(1 + k_s)",
            "section 1.13; ρ_A from docs/model.md, 'Inflation and weight arithmetic'",
            fabric_mass,
            "kg",
        )
        .input("A", "fabric area", area, "m²")
        .input("ρ_A", "areal density", fab.areal_density_kg_m2, "kg/m²")
        .input("k_s", "seam mass allowance", b.seam_mass_allowance, "–")
        .paper(2.7)
        .note("the paper prints \"less than 2.7 kg\" and no areal density; 2.7 kg / 37.55 m² = 71.9 g/m²"),
    );
    let fabric_volume = area * fab.thickness_m;
    items.push(
        Item::new(
            "fabric_volume_m3",
            "Fabric",
            "fabric volume",
            "V_f = A·t_f",
            "section 1.13",
            fabric_volume,
            "m³",
        )
        .input("A", "fabric area", area, "m²")
        .input("t_f", "fabric thickness", fab.thickness_m, "m")
        .paper(0.031),
    );
    let packed = fabric_volume * (1.0 + b.fold_volume_allowance);
    items.push(
        Item::new(
            "packed_volume_m3",
            "Fabric",
            "packed volume",
            "V_p = V_f·(1 + k_fold)",
            "section 1.13",
            packed,
            "m³",
        )
        .input("V_f", "fabric volume", fabric_volume, "m³")
        .input(
            "k_fold",
            "fold and sewing allowance",
            b.fold_volume_allowance,
            "–",
        )
        .paper(0.034),
    );
    let c = &b.container;
    let cylinder_length = c.cylinder_diameter_m.map(|dc| {
        let l = packed / (PI * dc * dc / 4.0);
        items.push(
            Item::new(
                "cylinder_length_m",
                "Container",
                "cylinder length between the gear legs",
                "L = V_p/(π·d²/4)",
                "section 1.13",
                l,
                "m",
            )
            .input("V_p", "packed volume", packed, "m³")
            .input("d", "cylinder diameter", dc, "m")
            .limit(
                c.cylinder_max_length_m
                    .map(|m| Limit::at_most(m, "container.cylinder_max_length_m")),
            )
            .paper(0.7)
            .note("the paper says a 0.25 m × 0.7 m cylinder is sufficient (0.0344 m³)"),
        );
        l
    });
    let cover_thickness = c.cover_area_m2.map(|ac| {
        let t = packed / ac;
        items.push(
            Item::new(
                "cover_thickness_m",
                "Container",
                "fuselage cover thickness",
                "t_c = V_p/A_c",
                "section 1.13",
                t,
                "m",
            )
            .input("V_p", "packed volume", packed, "m³")
            .input("A_c", "cover area", ac, "m²")
            .limit(
                c.cover_max_thickness_m
                    .map(|m| Limit::at_most(m, "container.cover_max_thickness_m")),
            )
            .paper(0.020)
            .note("the paper rounds to 20 mm; 0.034 m³ on 1.6 m² is 21 mm"),
        );
        t
    });

    // Inflation (section 1.14).
    let inf = &b.inflation;
    let rho = inf.air_density_kg_m3.unwrap_or_else(|| ambient_density(d));
    let mut fans = Vec::new();
    for f in &inf.fans {
        let v = flow_speed(f.power_w, f.thrust_n);
        let mdot = fan_mass_flow(rho, f.inner_diameter_m, f.power_w, f.thrust_n);
        items.push(
            Item::new(
                format!("flow_speed_mps.{}", f.name),
                "Inflation",
                format!("flow speed at the fan ({})", f.name),
                "v = P/T",
                "Eq. (7), Froude's ideal propulsor",
                v,
                "m/s",
            )
            .input("P", "fan power", f.power_w, "W")
            .input("T", "fan thrust", f.thrust_n, "N")
            .note("not printed by the paper; docs/model.md, 'Inflation and weight arithmetic': 89 m/s"),
        );
        items.push(
            Item::new(
                format!("fan_mass_flow_kgps.{}", f.name),
                "Inflation",
                format!("mass flow of one fan ({})", f.name),
                "ṁ_T = ρ·S·v, S = π·D²/4",
                "Eq. (8)",
                mdot,
                "kg/s",
            )
            .input("ρ", "air density", rho, "kg/m³")
            .input("D", "inner diameter", f.inner_diameter_m, "m")
            .input("v", "flow speed", v, "m/s")
            .paper(1.1)
            .note("printed 1.1 kg/s; ρ·S·v with ρ = 1.2 kg/m³ is 1.21 kg/s (docs/model.md, 'Inflation and weight arithmetic')"),
        );
        fans.push(FanFlow {
            fan: f.name.clone(),
            flow_speed_mps: v,
            mass_flow_kgps: mdot,
            units: 0,
        });
    }
    let mut bags = Vec::new();
    let mut fans_mass = 0.0;
    let mut fan_units = 0u32;
    for bag in &d.bags {
        let (fan, k) = assignment(b, &bag.name);
        let Some(fan) = fan else { continue };
        let mdot = fan_mass_flow(rho, fan.inner_diameter_m, fan.power_w, fan.thrust_n);
        let volume = bag.shape.initial_volume();
        let t = fill_time(rho, volume, k, mdot);
        fan_units = fan_units.saturating_add(k);
        fans_mass += f64::from(k) * fan.mass_kg;
        if let Some(ff) = fans.iter_mut().find(|ff| ff.fan == fan.name) {
            ff.units = ff.units.saturating_add(k);
        }
        let paper = match bag.name.as_str() {
            "main" => Some(1.5),
            "left-wing" | "right-wing" => Some(3.0),
            _ => None,
        };
        let mut it = Item::new(
            format!("fill_time_s.{}", bag.name),
            "Inflation",
            format!("fill time of bag {} ({} × {})", bag.name, k, fan.name),
            "t = ρ·V/(k·ṁ_T)",
            "Eq. (9)",
            t,
            "s",
        )
        .input("ρ", "air density", rho, "kg/m³")
        .input("V", "inflated volume", volume, "m³")
        .input("k", "fans", f64::from(k), "–")
        .input("ṁ_T", "mass flow of one fan", mdot, "kg/s")
        .limit(Some(Limit::at_most(
            inf.required_time_s,
            "inflation.required_time_s (section 1.10: fully inflated in 3 s)",
        )));
        if let Some(p) = paper {
            // ρ cancels in Eq. (9): t = V/(k·S·P/T), so the paper's time implies a volume.
            let implied = p * f64::from(k) * mdot / rho;
            it = it.paper(p).note(format!(
                "the paper prints {p} s without the bag volume; at this flow {p} s fills \
                 {implied:.2} m³, and this bag holds {volume:.2} m³"
            ));
        }
        items.push(it);
        bags.push(BagFill {
            bag: bag.name.clone(),
            fan: fan.name.clone(),
            fans: k,
            volume_m3: volume,
            mass_flow_kgps: f64::from(k) * mdot,
            fill_time_s: t,
            in_time: t <= inf.required_time_s,
        });
    }
    let fill_max = bags.iter().map(|b| b.fill_time_s).fold(0.0, f64::max);

    // Power, per EDF unit (section 1.14).
    let p = &b.power;
    let capacity = battery_capacity_ah(p.current_a, p.run_time_s);
    items.push(
        Item::new(
            "battery_capacity_ah",
            "Power (one EDF unit)",
            "battery capacity",
            "C = I·t_run",
            "section 1.14",
            capacity,
            "Ah",
        )
        .input("I", "current", p.current_a, "A")
        .input("t_run", "run time", p.run_time_s, "s")
        .paper(2.5),
    );
    let series = cells_in_series(p.voltage_v, p.cell_voltage_v);
    items.push(
        Item::new(
            "cells_in_series",
            "Power (one EDF unit)",
            "cells in series",
            "s = ⌈U/U_cell⌉",
            "section 1.14",
            f64::from(series),
            "–",
        )
        .input("U", "pack voltage", p.voltage_v, "V")
        .input("U_cell", "cell voltage", p.cell_voltage_v, "V")
        .paper(18.0)
        .note("18 cells for 72–78 V means ≈ 4.2 V per cell (fully charged); at the nominal 3.7 V a 75 V pack needs 21"),
    );
    let strings = p
        .cell_capacity_ah
        .map_or(1, |cc| ceil_count(capacity / cc).max(1));
    if let Some(cc) = p.cell_capacity_ah {
        items.push(
            Item::new(
                "battery_strings",
                "Power (one EDF unit)",
                "strings in parallel",
                "p = ⌈C/C_cell⌉",
                "section 1.14",
                f64::from(strings),
                "–",
            )
            .input("C", "capacity needed", capacity, "Ah")
            .input("C_cell", "cell capacity", cc, "Ah"),
        );
    }
    let battery_mass = f64::from(series) * f64::from(strings) * p.cell_mass_kg;
    items.push(
        Item::new(
            "battery_mass_kg",
            "Power (one EDF unit)",
            "battery pack mass",
            "m_b = s·p·m_cell",
            "section 1.14",
            battery_mass,
            "kg",
        )
        .input("s", "cells in series", f64::from(series), "–")
        .input("p", "strings in parallel", f64::from(strings), "–")
        .input("m_cell", "cell mass", p.cell_mass_kg, "kg")
        .paper(1.1)
        .note("the paper: \"a pack of 18 cells weighs less than 1.1 kg\"; 18 × 60 g = 1.08 kg"),
    );
    let electrical = p.voltage_v * p.current_a;
    let fan_power_max = inf.fans.iter().map(|f| f.power_w).fold(0.0, f64::max);
    items.push(
        Item::new(
            "battery_power_w",
            "Power (one EDF unit)",
            "electrical power of the pack",
            "P_el = U·I",
            "section 1.14",
            electrical,
            "W",
        )
        .input("U", "pack voltage", p.voltage_v, "V")
        .input("I", "current", p.current_a, "A")
        .limit(Some(Limit::at_least(
            fan_power_max,
            "the largest fan power P (it must be supplied)",
        ))),
    );
    if let Some(rating) = p.controller_max_current_a {
        items.push(
            Item::new(
                "controller_current_a",
                "Power (one EDF unit)",
                "current through the speed controller",
                "I",
                "section 1.14",
                p.current_a,
                "A",
            )
            .input("I", "current", p.current_a, "A")
            .limit(Some(Limit::at_most(
                rating,
                "power.controller_max_current_a (200 A, section 1.14)",
            ))),
        );
    }
    let units_f = f64::from(fan_units);
    let batteries_mass = units_f * battery_mass;
    let controllers_mass = units_f * p.controller_mass_kg;
    let unit_mass = if fan_units > 0 {
        (fans_mass + batteries_mass + controllers_mass) / units_f
    } else {
        0.0
    };
    items.push(
        Item::new(
            "unit_mass_kg",
            "Power (one EDF unit)",
            "mass of one EDF unit",
            "m_u = m_EDF + m_b + m_ESC",
            "section 1.14",
            unit_mass,
            "kg",
        )
        .input(
            "m_EDF",
            "fan mass (mean over the units)",
            if fan_units > 0 {
                fans_mass / units_f
            } else {
                0.0
            },
            "kg",
        )
        .input("m_b", "battery pack mass", battery_mass, "kg")
        .input("m_ESC", "speed controller mass", p.controller_mass_kg, "kg")
        .paper(1.95)
        .note(
            "0.7 + 1.08 + 0.15 = 1.93 kg; the paper's 1.95 kg uses the pack rounded up to 1.1 kg",
        ),
    );
    items.push(
        Item::new(
            "fan_units",
            "Inflation system",
            "EDF units",
            "N = Σ k",
            "section 1.14",
            units_f,
            "–",
        )
        .paper(4.0),
    );
    items.push(
        Item::new(
            "fans_mass_kg",
            "Inflation system",
            "fans",
            "Σ k·m_EDF",
            "section 1.14",
            fans_mass,
            "kg",
        )
        .input("N", "EDF units", units_f, "–"),
    );
    items.push(
        Item::new(
            "batteries_mass_kg",
            "Inflation system",
            "battery packs",
            "N·m_b",
            "section 1.14",
            batteries_mass,
            "kg",
        )
        .input("N", "EDF units", units_f, "–")
        .input("m_b", "battery pack mass", battery_mass, "kg"),
    );
    items.push(
        Item::new(
            "controllers_mass_kg",
            "Inflation system",
            "speed controllers",
            "N·m_ESC",
            "section 1.14",
            controllers_mass,
            "kg",
        )
        .input("N", "EDF units", units_f, "–")
        .input("m_ESC", "speed controller mass", p.controller_mass_kg, "kg"),
    );
    let inflation_mass = fans_mass + batteries_mass + controllers_mass;
    items.push(
        Item::new(
            "inflation_mass_kg",
            "Inflation system",
            "inflation system (fans, batteries, controllers)",
            "m_i = Σ k·m_EDF + N·(m_b + m_ESC)",
            "sections 1.14, 3",
            inflation_mass,
            "kg",
        )
        .input("N", "EDF units", units_f, "–")
        .paper(7.8)
        .note("4 × 1.93 = 7.72 kg; the paper's 7.8 kg is 4 × its rounded 1.95 kg"),
    );

    // Totals (section 3).
    items.push(
        Item::new(
            "covers_mass_kg",
            "Totals",
            "covers and installation",
            "m_c (input)",
            "section 3",
            b.covers_mass_kg,
            "kg",
        )
        .paper(5.0),
    );
    let total = fabric_mass + inflation_mass + b.covers_mass_kg;
    items.push(
        Item::new(
            "total_mass_kg",
            "Totals",
            "airbag system mass",
            "m_sys = m_f + m_i + m_c",
            "section 3",
            total,
            "kg",
        )
        .input("m_f", "fabric", fabric_mass, "kg")
        .input("m_i", "inflation system", inflation_mass, "kg")
        .input("m_c", "covers and installation", b.covers_mass_kg, "kg")
        .paper(15.0)
        .note("the paper says \"no more than 15 kg\", but its own parts add to 2.7 + 7.8 + 5 = 15.5 kg"),
    );
    let mtow = b.mtow_kg.unwrap_or(d.payload.mass_kg);
    let before = b.parachute_system_mass_kg / mtow;
    let after = (b.parachute_system_mass_kg + total) / mtow;
    let frac_limit = b.max_mtow_fraction.map(|f| {
        Limit::at_most(
            f,
            "budget.max_mtow_fraction (Knacke 1992: up to 10 %, section 3)",
        )
    });
    items.push(
        Item::new(
            "mtow_fraction_before",
            "Totals",
            "rescue system / MTOW, parachute alone",
            "m_PRS/m_TOW",
            "section 3",
            before,
            "–",
        )
        .input(
            "m_PRS",
            "parachute rescue system",
            b.parachute_system_mass_kg,
            "kg",
        )
        .input("m_TOW", "maximum take-off mass", mtow, "kg")
        .limit(frac_limit.clone())
        .paper(0.02),
    );
    items.push(
        Item::new(
            "mtow_fraction_after",
            "Totals",
            "rescue system / MTOW, with the airbag",
            "(m_PRS + m_sys)/m_TOW",
            "section 3",
            after,
            "–",
        )
        .input("m_PRS", "parachute rescue system", b.parachute_system_mass_kg, "kg")
        .input("m_sys", "airbag system", total, "kg")
        .input("m_TOW", "maximum take-off mass", mtow, "kg")
        .limit(frac_limit)
        .paper(0.047)
        .note(
            "the paper prints 2 % → 4.7 %; 2 % + 15 kg/600 kg is 4.5 %, 2 % + 15.5 kg/600 kg is 4.58 %: \
             4.7 % needs a 16.2 kg system (or 15 kg on a 555 kg aircraft)",
        ),
    );

    if !b.compare_with_paper {
        // The paper's figures are the TL Stream's: shown only when asked for.
        for it in &mut items {
            it.paper_value = None;
            if it.key != "fabric_area_m2" {
                it.note.clear();
            }
        }
    }
    if b.fabric_area_override_m2.is_some() {
        notes.push(format!(
            "Fabric area overridden to {area:.2} m² (the bags' shapes give {area_shapes:.2} m²)."
        ));
    }
    notes.push(
        "Fill times follow the paper's Froude estimate (Eqs. 7–9): static thrust and power, no back \
         pressure from the filling bag, no duct losses; they are lower bounds."
            .into(),
    );
    notes.push(format!(
        "Each EDF unit carries its own battery and speed controller sized for {} s at {} A (section 1.14).",
        p.run_time_s, p.current_a
    ));
    if !b.description.is_empty() {
        notes.push(b.description.clone());
    }
    BudgetReport {
        name: d.name.clone(),
        sheet: Worksheet {
            title: format!("Weight budget — {}", d.name),
            items,
            notes,
        },
        fabric_area_from_shapes_m2: area_shapes,
        fabric_area_m2: area,
        fabric_area_overridden: b.fabric_area_override_m2.is_some(),
        fabric_mass_kg: fabric_mass,
        fabric_volume_m3: fabric_volume,
        packed_volume_m3: packed,
        cylinder_length_m: cylinder_length,
        cover_thickness_m: cover_thickness,
        fans,
        bags,
        fill_time_max_s: fill_max,
        required_time_s: inf.required_time_s,
        battery: Battery {
            capacity_ah: capacity,
            cells_in_series: series,
            strings,
            mass_kg: battery_mass,
            power_w: electrical,
        },
        fan_units,
        unit_mass_kg: unit_mass,
        fans_mass_kg: fans_mass,
        batteries_mass_kg: batteries_mass,
        controllers_mass_kg: controllers_mass,
        inflation_mass_kg: inflation_mass,
        covers_mass_kg: b.covers_mass_kg,
        total_mass_kg: total,
        mtow_kg: mtow,
        parachute_system_mass_kg: b.parachute_system_mass_kg,
        mtow_fraction_before: before,
        mtow_fraction_after: after,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    fn tl_stream() -> Design {
        preset("tl-stream.ron").unwrap().unwrap()
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn paper_arithmetic_of_note_9() {
        // v = P/T = 89 m/s, ṁ = ρ·S·v = 1.21 kg/s at ρ = 1.2 (Eqs. 7–8).
        assert!(close(flow_speed(9631.0, 108.0), 89.18, 0.01));
        assert!(close(fan_mass_flow(1.2, 0.12, 9631.0, 108.0), 1.2103, 1e-3));
        // 150 A for 60 s is 2.5 Ah; 75 V of 4.2 V cells is 18 in series.
        assert!(close(battery_capacity_ah(150.0, 60.0), 2.5, 1e-12));
        assert_eq!(cells_in_series(75.0, 4.2), 18);
        assert_eq!(cells_in_series(72.0, 4.2), 18);
        assert_eq!(cells_in_series(75.6, 4.2), 18);
        assert_eq!(cells_in_series(75.0, 3.7), 21);
        assert_eq!(cells_in_series(-1.0, 3.7), 0);
        assert_eq!(cells_in_series(1.0, 0.0), 0);
        // Eq. (9): ρ cancels.
        let t12 = fill_time(1.2, 3.0, 1, fan_mass_flow(1.2, 0.12, 9631.0, 108.0));
        let t10 = fill_time(1.0, 3.0, 1, fan_mass_flow(1.0, 0.12, 9631.0, 108.0));
        assert!(close(t12, t10, 1e-12));
        assert_eq!(fill_time(1.2, 3.0, 0, 1.0), f64::INFINITY);
    }

    #[test]
    fn tl_stream_preset_reproduces_the_paper_with_the_area_override() {
        let d = tl_stream();
        assert_eq!(d.budget.fabric_area_override_m2, Some(37.55));
        let r = weight_budget(&d).unwrap();
        assert!(r.fabric_area_overridden);
        assert!(close(r.fabric_area_m2, 37.55, 1e-12));
        assert!(
            close(r.fabric_area_from_shapes_m2, 41.845, 0.001),
            "{}",
            r.fabric_area_from_shapes_m2
        );
        assert!(close(r.fabric_mass_kg, 2.70, 0.005), "{}", r.fabric_mass_kg);
        assert!(
            close(r.fabric_volume_m3, 0.031, 0.0005),
            "{}",
            r.fabric_volume_m3
        );
        assert!(
            close(r.packed_volume_m3, 0.034, 0.0005),
            "{}",
            r.packed_volume_m3
        );
        assert!(close(r.cylinder_length_m.unwrap(), 0.69, 0.01));
        assert!(close(r.cover_thickness_m.unwrap(), 0.0212, 0.0005));
        // Fans: 2 for the main bag, 1 per wing bag.
        assert_eq!(r.fan_units, 4);
        let f = &r.fans[0];
        assert!(close(f.flow_speed_mps, 89.18, 0.01));
        assert!(close(f.mass_flow_kgps, 1.21, 0.005), "{}", f.mass_flow_kgps);
        assert_eq!(r.battery.cells_in_series, 18);
        assert!(close(r.battery.capacity_ah, 2.5, 1e-12));
        assert!(close(r.battery.mass_kg, 1.08, 1e-9));
        assert!(close(r.unit_mass_kg, 1.93, 1e-9));
        assert!(close(r.unit_mass_kg, 1.95, 0.025));
        assert!(close(r.inflation_mass_kg, 7.72, 1e-9));
        assert!(close(r.inflation_mass_kg, 7.8, 0.1));
        assert!(close(r.covers_mass_kg, 5.0, 1e-12));
        assert!(close(r.total_mass_kg, 15.42, 0.01), "{}", r.total_mass_kg);
        assert!(close(r.total_mass_kg, 15.0, 0.5));
        assert!(close(r.mtow_fraction_before, 0.02, 1e-12));
        assert!(
            (0.045..=0.047).contains(&r.mtow_fraction_after),
            "{}",
            r.mtow_fraction_after
        );
        // Fill times: ρ cancels; main 4.23 m³ with 2 fans, wings 3.00 m³ with 1.
        let main = r.bags.iter().find(|b| b.bag == "main").unwrap();
        let wing = r.bags.iter().find(|b| b.bag == "left-wing").unwrap();
        assert_eq!((main.fans, wing.fans), (2, 1));
        assert!(close(main.fill_time_s, 2.10, 0.01), "{}", main.fill_time_s);
        assert!(close(wing.fill_time_s, 2.97, 0.01), "{}", wing.fill_time_s);
        assert!(r.bags.iter().all(|b| b.in_time));
        assert!(
            r.sheet.over_limit().next().is_none(),
            "{:?}",
            r.sheet.over_limit().collect::<Vec<_>>()
        );
    }

    #[test]
    fn without_the_override_the_shapes_area_is_used() {
        let mut d = tl_stream();
        d.budget.fabric_area_override_m2 = None;
        let r = weight_budget(&d).unwrap();
        assert!(!r.fabric_area_overridden);
        assert!(close(r.fabric_area_m2, r.fabric_area_from_shapes_m2, 1e-12));
        assert!(close(r.fabric_area_m2, 41.845, 0.001));
        assert!(
            close(r.fabric_mass_kg, 41.845 * 0.0719, 0.001),
            "{}",
            r.fabric_mass_kg
        );
        assert!(r.packed_volume_m3 > 0.037);
    }

    #[test]
    fn one_fan_for_the_main_bag_is_too_slow_and_flagged() {
        let mut d = tl_stream();
        d.budget.inflation.bags.retain(|a| a.bag != "main");
        let r = weight_budget(&d).unwrap();
        let main = r.bags.iter().find(|b| b.bag == "main").unwrap();
        assert_eq!(main.fans, 1);
        assert!(!main.in_time);
        assert!(r.sheet.get("fill_time_s.main").unwrap().over_limit);
        assert_eq!(r.fan_units, 3);
    }

    #[test]
    fn json_has_the_documented_keys() {
        let r = weight_budget(&tl_stream()).unwrap();
        let v = r.to_json();
        for k in [
            "fabric_mass_kg",
            "inflation_mass_kg",
            "covers_mass_kg",
            "total_mass_kg",
            "mtow_fraction_before",
            "mtow_fraction_after",
            "fill_time_s",
            "items",
            "over_limit",
        ] {
            assert!(v.get(k).is_some(), "missing {k}");
        }
        assert!(v["fill_time_s"]["main"].as_f64().unwrap() > 2.0);
        assert!(
            v["inflation_mass_breakdown_kg"]["batteries"]
                .as_f64()
                .unwrap()
                > 4.0
        );
    }

    #[test]
    fn bad_inputs_are_problems_not_panics() {
        let mut d = tl_stream();
        d.budget.fabric.thickness_m = f64::NAN;
        d.budget.inflation.bags[0].bag = "tail".into();
        d.budget.inflation.bags[1].fan = Some("nope".into());
        d.budget.inflation.bags[2].count = 0;
        d.budget.power.cell_voltage_v = 0.0;
        d.budget.inflation.fans[0].thrust_n = -1.0;
        let e = weight_budget(&d).unwrap_err();
        for path in [
            "budget.fabric.thickness_m",
            "budget.inflation.bags[0].bag",
            "budget.inflation.bags[1].fan",
            "budget.inflation.bags[2].count",
            "budget.power.cell_voltage_v",
            "budget.inflation.fans[0].thrust_n",
        ] {
            assert!(e.at(path).is_some(), "missing {path} in {e}");
        }
        // No fans at all: still a problem, not a panic.
        let mut d = tl_stream();
        d.budget.inflation.fans.clear();
        assert!(
            weight_budget(&d)
                .unwrap_err()
                .at("budget.inflation.fans")
                .is_some()
        );
    }

    #[test]
    fn repeated_problems_are_reported_once() {
        let mut d = tl_stream();
        d.budget.covers_mass_kg = -1.0;
        let mut p = Vec::new();
        d.validate_budget(&mut p);
        d.validate_budget(&mut p);
        assert_eq!(p.len(), 2);
        dedup_problems(&mut p);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].path, "budget.covers_mass_kg");
    }

    #[test]
    fn default_design_budget_is_valid_and_finite() {
        let d = Design::default();
        let r = weight_budget(&d).unwrap();
        assert!(r.total_mass_kg.is_finite() && r.total_mass_kg > 0.0);
        assert_eq!(r.fan_units, 1);
        let text = r.sheet.to_text();
        assert!(text.contains("fabric mass"));
    }

    #[test]
    fn parallel_strings_when_a_cell_is_too_small() {
        let mut d = tl_stream();
        d.budget.power.cell_capacity_ah = Some(1.0);
        let r = weight_budget(&d).unwrap();
        assert_eq!(r.battery.strings, 3);
        assert!(close(r.battery.mass_kg, 3.0 * 1.08, 1e-9));
    }
}
