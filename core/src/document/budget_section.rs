//! The design's `budget` section (paper sections 1.13–1.14): the inputs of the weight budget —
//! fabric, container, electric ducted fans and their assignment to bags, power — with their
//! defaults and validation. `sizing::budget` computes the budget from them.

use crate::document::problem::{Checker, Problem, fmt_value};
use crate::physics::bag::Bag;
use serde::{Deserialize, Serialize};

/// Every budget input, saved in the design file as `budget: (...)`. Omitted fields take the
/// defaults below, which are the paper's components for the TL Stream (sections 1.13–1.14, 3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Budget {
    /// Where the numbers come from and what was chosen. Default empty.
    pub description: String,
    /// Maximum take-off mass `m_TOW` (kg). Default `None`: the payload mass (600 kg for the TL
    /// Stream, section 1.9).
    pub mtow_kg: Option<f64>,
    /// Mass of the parachute rescue system alone `m_PRS` (kg). Default 12: the paper's 2 % of
    /// 600 kg (section 3).
    pub parachute_system_mass_kg: f64,
    /// The bag fabric. Default MAKARO/L ([`Fabric::makaro_l`]).
    pub fabric: Fabric,
    /// Total fabric area of all bags (m²), used instead of the shapes' own areas. Default `None`:
    /// `Σ Shape::fabric_area()` (ends and base included). The TL Stream presets set the paper's
    /// 37.55 m² (section 1.13), because their three semicylinders have 41.8 m².
    pub fabric_area_override_m2: Option<f64>,
    /// Extra fabric mass for seams, hems and reinforcements, as a fraction of the bare fabric
    /// mass (–). Default 0: the paper's 2.7 kg is the bare area times the areal density.
    pub seam_mass_allowance: f64,
    /// Extra packed volume for folds and sewing, as a fraction of the fabric volume (–).
    /// Default 0.10 (section 1.13).
    pub fold_volume_allowance: f64,
    /// Where the packed bags go. Default: both of the paper's containers.
    pub container: Container,
    /// Inflation by electric ducted fans. Default: the paper's 120 mm EDF, one per bag.
    pub inflation: Inflation,
    /// The power train of one EDF unit (battery and speed controller). Default: the paper's.
    pub power: Power,
    /// Covers and installation equipment `m_c` (kg). Default 5: the paper's "no more than
    /// 5 kg" (section 3).
    pub covers_mass_kg: f64,
    /// Largest acceptable rescue-system share of `m_TOW` after the airbag is added (–).
    /// Default `Some(0.10)`: "the usual rescue system weight to maximum take-off weight ratio can
    /// be as high as 10 %" (Knacke 1992, quoted in section 3).
    pub max_mtow_fraction: Option<f64>,
    /// Show the paper's TL Stream figures beside the computed ones (sections 1.13–1.14, 3).
    /// Default false; the TL Stream presets set it.
    pub compare_with_paper: bool,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            description: String::new(),
            mtow_kg: None,
            parachute_system_mass_kg: 12.0,
            fabric: Fabric::default(),
            fabric_area_override_m2: None,
            seam_mass_allowance: 0.0,
            fold_volume_allowance: 0.10,
            container: Container::default(),
            inflation: Inflation::default(),
            power: Power::default(),
            covers_mass_kg: 5.0,
            max_mtow_fraction: Some(0.10),
            compare_with_paper: false,
        }
    }
}

/// A bag fabric.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Fabric {
    /// Trade name. Default "MAKARO/L".
    pub name: String,
    /// Thickness `t_f` (m). Default 0.000 82 (0.82 mm, section 1.13).
    pub thickness_m: f64,
    /// Areal density `ρ_A` (kg/m²). Default 0.0719: the paper prints no areal density; 2.7 kg of
    /// fabric on 37.55 m² (section 1.13) is 71.9 g/m² (docs/model.md, 'Inflation and weight arithmetic').
    pub areal_density_kg_m2: f64,
}

impl Default for Fabric {
    fn default() -> Self {
        Self::makaro_l()
    }
}

impl Fabric {
    /// MAKARO/L as the paper uses it: 0.82 mm (section 1.13) and 71.9 g/m², the areal density
    /// that follows from its 2.7 kg on 37.55 m².
    pub fn makaro_l() -> Self {
        Self {
            name: "MAKARO/L".into(),
            thickness_m: 0.82e-3,
            areal_density_kg_m2: 2.7 / 37.55,
        }
    }

    /// The built-in fabric presets, for menus: `(name, fabric)`. Only fabrics with a sourced
    /// thickness and areal density are listed; enter others by hand.
    pub fn presets() -> Vec<(&'static str, Fabric)> {
        vec![("MAKARO/L (paper, section 1.13)", Self::makaro_l())]
    }
}

/// Container sizing for the packed bags (section 1.13). Each container that is set is sized.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Container {
    /// A cylinder under the fuselage between the landing-gear legs: its inner diameter `d` (m);
    /// its length follows. Default `Some(0.25)` (section 1.13).
    pub cylinder_diameter_m: Option<f64>,
    /// Length available for the cylinder (m); a longer cylinder is flagged. Default `None`.
    pub cylinder_max_length_m: Option<f64>,
    /// A custom cover over the bottom of the fuselage: its area `A_c` (m²); its thickness
    /// follows. Default `Some(1.6)` (section 1.13).
    pub cover_area_m2: Option<f64>,
    /// Thickness available for the cover (m); a thicker cover is flagged. Default `None`.
    pub cover_max_thickness_m: Option<f64>,
}

impl Default for Container {
    fn default() -> Self {
        Self {
            cylinder_diameter_m: Some(0.25),
            cylinder_max_length_m: None,
            cover_area_m2: Some(1.6),
            cover_max_thickness_m: None,
        }
    }
}

/// One electric ducted fan type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Fan {
    /// Name, unique within the budget; bags refer to it. Default "JP Hobby 120 mm".
    pub name: String,
    /// Inner (duct) diameter `D` (m). Default 0.120 (section 1.14).
    pub inner_diameter_m: f64,
    /// Power `P` (W). Default 9631 (manufacturer's figure quoted in section 1.14).
    pub power_w: f64,
    /// Static thrust `T` (N). Default 108 (section 1.14).
    pub thrust_n: f64,
    /// Mass of the fan alone `m_EDF` (kg). Default 0.7 (section 1.14).
    pub mass_kg: f64,
}

impl Default for Fan {
    fn default() -> Self {
        Self {
            name: "JP Hobby 120 mm".into(),
            inner_diameter_m: 0.120,
            power_w: 9631.0,
            thrust_n: 108.0,
            mass_kg: 0.7,
        }
    }
}

/// The fans that fill one bag.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BagFans {
    /// Bag name, as in `bags[..].name`. Default empty.
    pub bag: String,
    /// Fan type name, as in `inflation.fans[..].name`. Default `None`: the first type.
    pub fan: Option<String>,
    /// Number of fans `k` (–). Default 1.
    pub count: u32,
}

impl Default for BagFans {
    fn default() -> Self {
        Self {
            bag: String::new(),
            fan: None,
            count: 1,
        }
    }
}

/// Inflation by electric ducted fans (section 1.14).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Inflation {
    /// The fan types. Default: the paper's 120 mm EDF ([`Fan::default`]).
    pub fans: Vec<Fan>,
    /// Which fans fill which bag. Bags not listed get `default_fans_per_bag` of the first type.
    /// Default empty.
    pub bags: Vec<BagFans>,
    /// Fans for a bag not listed in `bags` (–). Default 1.
    pub default_fans_per_bag: u32,
    /// Time within which every bag must be full `t_req` (s). Default 3 (section 1.10).
    pub required_time_s: f64,
    /// Air density for the fans' mass flow `ρ` (kg/m³). Default `None`: the design's ambient air
    /// (1.225 at ISA sea level). The paper's figures use 1.2 (docs/model.md, 'Inflation and weight arithmetic'). The fill time
    /// does not depend on it (it cancels in Eq. 9).
    pub air_density_kg_m3: Option<f64>,
}

impl Default for Inflation {
    fn default() -> Self {
        Self {
            fans: vec![Fan::default()],
            bags: Vec::new(),
            default_fans_per_bag: 1,
            required_time_s: 3.0,
            air_density_kg_m3: None,
        }
    }
}

/// The power train of one EDF unit: its own battery pack and speed controller (section 1.14).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Power {
    /// Pack voltage `U` (V). Default 75, the middle of the paper's 72–78 V (section 1.14).
    pub voltage_v: f64,
    /// Current drawn by one EDF `I` (A). Default 150 (section 1.14).
    pub current_a: f64,
    /// Run time the pack must supply `t_run` (s). Default 60 (section 1.14).
    pub run_time_s: f64,
    /// Voltage of one cell `U_cell` (V). Default 4.2, a fully charged Li-po cell: the paper's 18
    /// cells for 72–78 V imply it. At the nominal 3.7 V a 75 V pack needs 21 cells.
    pub cell_voltage_v: f64,
    /// Capacity of one cell `C_cell` (Ah). Default `None`: each cell has the capacity needed,
    /// as the paper assumes ("one cell … with the capacity needed"), so one string. When set,
    /// strings are added in parallel until the pack holds the capacity.
    pub cell_capacity_ah: Option<f64>,
    /// Mass of one cell `m_cell` (kg). Default 0.060 (section 1.14).
    pub cell_mass_kg: f64,
    /// Mass of one speed controller `m_ESC` (kg). Default 0.15 (section 1.14).
    pub controller_mass_kg: f64,
    /// Current rating of the speed controller (A). Default `Some(200)` (section 1.14).
    pub controller_max_current_a: Option<f64>,
}

impl Default for Power {
    fn default() -> Self {
        Self {
            voltage_v: 75.0,
            current_a: 150.0,
            run_time_s: 60.0,
            cell_voltage_v: 4.2,
            cell_capacity_ah: None,
            cell_mass_kg: 0.060,
            controller_mass_kg: 0.15,
            controller_max_current_a: Some(200.0),
        }
    }
}

/// Checks the design's `budget` section and appends every problem with its field path
/// (`budget.…`). [`Design::validate`] calls it.
pub fn validate_budget(b: &Budget, bags: &[Bag], out: &mut Vec<Problem>) {
    let mut ck = Checker(std::mem::take(out));
    if let Some(m) = b.mtow_kg {
        ck.positive("budget.mtow_kg", m);
    }
    ck.non_negative(
        "budget.parachute_system_mass_kg",
        b.parachute_system_mass_kg,
    );
    if b.fabric.thickness_m > 0.0 {
        ck.range(
            "budget.fabric.thickness_m",
            b.fabric.thickness_m,
            0.0,
            0.1,
            "m",
        );
    } else {
        ck.positive("budget.fabric.thickness_m", b.fabric.thickness_m);
    }
    if b.fabric.areal_density_kg_m2 > 0.0 {
        ck.range(
            "budget.fabric.areal_density_kg_m2",
            b.fabric.areal_density_kg_m2,
            0.0,
            100.0,
            "kg/m²",
        );
    } else {
        ck.positive(
            "budget.fabric.areal_density_kg_m2",
            b.fabric.areal_density_kg_m2,
        );
    }
    if let Some(a) = b.fabric_area_override_m2 {
        ck.positive("budget.fabric_area_override_m2", a);
    }
    ck.range(
        "budget.seam_mass_allowance",
        b.seam_mass_allowance,
        0.0,
        10.0,
        "",
    );
    ck.range(
        "budget.fold_volume_allowance",
        b.fold_volume_allowance,
        0.0,
        10.0,
        "",
    );
    let c = &b.container;
    for (path, v) in [
        (
            "budget.container.cylinder_diameter_m",
            c.cylinder_diameter_m,
        ),
        (
            "budget.container.cylinder_max_length_m",
            c.cylinder_max_length_m,
        ),
        ("budget.container.cover_area_m2", c.cover_area_m2),
        (
            "budget.container.cover_max_thickness_m",
            c.cover_max_thickness_m,
        ),
    ] {
        if let Some(v) = v {
            ck.positive(path, v);
        }
    }
    ck.non_negative("budget.covers_mass_kg", b.covers_mass_kg);
    if let Some(f) = b.max_mtow_fraction {
        ck.positive("budget.max_mtow_fraction", f);
    }
    let inf = &b.inflation;
    if inf.fans.is_empty() {
        ck.push("budget.inflation.fans", "at least one fan type is needed");
    }
    for (i, f) in inf.fans.iter().enumerate() {
        let p = format!("budget.inflation.fans[{i}]");
        if f.name.trim().is_empty() {
            ck.push(format!("{p}.name"), "must not be empty");
        } else if inf.fans[..i].iter().any(|g| g.name == f.name) {
            ck.push(
                format!("{p}.name"),
                format!(
                    "\"{}\" is used by an earlier fan type; names must be unique",
                    f.name
                ),
            );
        }
        ck.positive(&format!("{p}.inner_diameter_m"), f.inner_diameter_m);
        ck.positive(&format!("{p}.power_w"), f.power_w);
        ck.positive(&format!("{p}.thrust_n"), f.thrust_n);
        ck.non_negative(&format!("{p}.mass_kg"), f.mass_kg);
    }
    for (i, a) in inf.bags.iter().enumerate() {
        let p = format!("budget.inflation.bags[{i}]");
        if !bags.iter().any(|bag| bag.name == a.bag) {
            let names: Vec<&str> = bags.iter().map(|bag| bag.name.as_str()).collect();
            ck.push(
                format!("{p}.bag"),
                format!("no bag named \"{}\" (bags: {})", a.bag, names.join(", ")),
            );
        } else if inf.bags[..i].iter().any(|x| x.bag == a.bag) {
            ck.push(
                format!("{p}.bag"),
                format!("bag \"{}\" is listed twice", a.bag),
            );
        }
        if let Some(name) = &a.fan
            && !inf.fans.iter().any(|f| &f.name == name)
        {
            ck.push(format!("{p}.fan"), format!("no fan type named \"{name}\""));
        }
        if a.count == 0 {
            ck.push(format!("{p}.count"), "must be at least 1");
        }
    }
    if inf.default_fans_per_bag == 0
        && bags
            .iter()
            .any(|bag| !inf.bags.iter().any(|a| a.bag == bag.name))
    {
        ck.push(
            "budget.inflation.default_fans_per_bag",
            "must be at least 1 while some bag is not listed in inflation.bags",
        );
    }
    ck.positive("budget.inflation.required_time_s", inf.required_time_s);
    if let Some(r) = inf.air_density_kg_m3 {
        ck.positive("budget.inflation.air_density_kg_m3", r);
    }
    let p = &b.power;
    ck.positive("budget.power.voltage_v", p.voltage_v);
    ck.positive("budget.power.current_a", p.current_a);
    ck.positive("budget.power.run_time_s", p.run_time_s);
    ck.positive("budget.power.cell_voltage_v", p.cell_voltage_v);
    if p.voltage_v.is_finite()
        && p.cell_voltage_v.is_finite()
        && p.cell_voltage_v > 0.0
        && p.voltage_v / p.cell_voltage_v > 1e4
    {
        ck.push(
            "budget.power.voltage_v",
            format!(
                "needs more than 10 000 cells in series ({} V / {} V)",
                fmt_value(p.voltage_v),
                fmt_value(p.cell_voltage_v)
            ),
        );
    }
    if let Some(cc) = p.cell_capacity_ah {
        ck.positive("budget.power.cell_capacity_ah", cc);
    }
    ck.non_negative("budget.power.cell_mass_kg", p.cell_mass_kg);
    ck.non_negative("budget.power.controller_mass_kg", p.controller_mass_kg);
    if let Some(r) = p.controller_max_current_a {
        ck.positive("budget.power.controller_max_current_a", r);
    }
    *out = ck.0;
}
