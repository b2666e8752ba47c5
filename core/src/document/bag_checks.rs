//! The checks of a bag's parts (shape, gas, vents, discharge laws), shared by the bags' and
//! the inner bags' validation (`validate.rs`, `chambers.rs`).

use crate::document::problem::{Checker, PathLike, fmt_value};
use crate::physics::discharge::DischargeModel;
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;

/// Upper bound on any length (m): beyond it, inputs are typos, not airbags.
const MAX_LENGTH_M: f64 = 1.0e3;
/// Upper bound on any pressure (Pa).
pub(crate) const MAX_PRESSURE_PA: f64 = 1.0e8;
/// A bag's or an inner bag's gas at `p` (`….gas`): `γ`, `R`, the initial gauge pressure from
/// `min_gauge` (Pa) up, the initial temperature.
pub(crate) fn check_gas(c: &mut Checker, gp: &str, gas: &crate::physics::gas::Gas, min_gauge: f64) {
    c.range((gp, "gamma"), gas.gamma, 1.0001, 3.0, "");
    c.positive_max((gp, "gas_constant"), gas.gas_constant, 1e5, "J/(kg·K)");
    c.range(
        (gp, "initial_gauge_pressure_pa"),
        gas.initial_gauge_pressure_pa,
        min_gauge,
        MAX_PRESSURE_PA,
        "Pa",
    );
    if let Some(t) = gas.initial_temperature_k {
        c.positive_max((gp, "initial_temperature_k"), t, 5000.0, "K");
    }
}

/// The vents of the bag or inner bag at `p` (`….vents[j]`): names unique, each vent's fields.
pub(crate) fn check_vents(c: &mut Checker, p: &str, vents: &[Vent]) {
    for (j, vent) in vents.iter().enumerate() {
        let vp = format!("{p}.vents[{j}]");
        if vent.name().trim().is_empty() {
            c.push(format!("{vp}.name"), "must not be empty");
        } else if vents[..j].iter().any(|v| v.name() == vent.name()) {
            c.push(
                format!("{vp}.name"),
                format!(
                    "\"{}\" is used by an earlier vent of this bag; names must be unique",
                    vent.name()
                ),
            );
        }
        check_vent(c, &vp, vent);
    }
}

fn check_len(c: &mut Checker, path: impl PathLike, v: f64) -> bool {
    c.positive_max(path, v, MAX_LENGTH_M, "m")
}

pub(crate) fn check_shape(c: &mut Checker, p: &str, shape: &Shape) {
    match shape {
        Shape::Box {
            length_m,
            width_m,
            height_m,
        } => {
            check_len(c, (p, "length_m"), *length_m);
            check_len(c, (p, "width_m"), *width_m);
            check_len(c, (p, "height_m"), *height_m);
        }
        Shape::VerticalCylinder {
            diameter_m,
            height_m,
        } => {
            check_len(c, (p, "diameter_m"), *diameter_m);
            check_len(c, (p, "height_m"), *height_m);
        }
        Shape::HorizontalCylinder {
            diameter_m,
            length_m,
        } => {
            check_len(c, (p, "diameter_m"), *diameter_m);
            check_len(c, (p, "length_m"), *length_m);
        }
        Shape::Semicylinder { radius_m, length_m } => {
            check_len(c, (p, "radius_m"), *radius_m);
            check_len(c, (p, "length_m"), *length_m);
        }
        Shape::Pillow {
            diameter_m,
            height_m,
        } => {
            let ok = check_len(c, (p, "diameter_m"), *diameter_m)
                & check_len(c, (p, "height_m"), *height_m);
            // dV/dh = π·a² + π·h²·(8 − π²)/16 must stay positive down to h = 0 and at h0;
            // with a(h0) = (D − h0)/2 that needs a(h0) > 0.342·h0, i.e. D > 1.684·h0.
            if ok && *diameter_m <= 1.684 * height_m {
                c.push(
                    format!("{p}.diameter_m"),
                    format!(
                        "must exceed 1.684 × height ({} m) so the pillow still pushes at full height, got {}",
                        fmt_value(1.684 * height_m),
                        fmt_value(*diameter_m)
                    ),
                );
            }
        }
        Shape::Table {
            heights_m,
            volumes_m3,
            fabric_area_m2,
        } => {
            if heights_m.len() < 2 {
                c.push(
                    format!("{p}.heights_m"),
                    format!("needs at least 2 points, got {}", heights_m.len()),
                );
            }
            if heights_m.len() != volumes_m3.len() {
                c.push(
                    format!("{p}.volumes_m3"),
                    format!(
                        "has {} values but heights_m has {}",
                        volumes_m3.len(),
                        heights_m.len()
                    ),
                );
            }
            for (i, h) in heights_m.iter().enumerate() {
                let path = format!("{p}.heights_m[{i}]");
                if c.non_negative_max(&path, *h, MAX_LENGTH_M, "m")
                    && i > 0
                    && *h <= heights_m[i - 1]
                {
                    c.push(
                        path,
                        format!(
                            "heights must increase, got {} after {}",
                            fmt_value(*h),
                            fmt_value(heights_m[i - 1])
                        ),
                    );
                }
            }
            for (i, v) in volumes_m3.iter().enumerate() {
                let path = format!("{p}.volumes_m3[{i}]");
                if c.non_negative(&path, *v) && i > 0 && *v < volumes_m3[i - 1] {
                    c.push(
                        path,
                        format!(
                            "volumes must not decrease, got {} after {}",
                            fmt_value(*v),
                            fmt_value(volumes_m3[i - 1])
                        ),
                    );
                }
            }
            if let Some(v) = volumes_m3.last()
                && *v <= 0.0
            {
                c.push(
                    format!("{p}.volumes_m3"),
                    "the inflated (last) volume must be positive",
                );
            }
            // A bag (nearly) empty above the ground cannot be simulated: the model floors the
            // volume at 1e-6 of the inflated one, so its gas would be squeezed to nothing
            // without resisting (the invariant tests found a sealed table bag empty below
            // 0.55 m whose gas work came out 1400 times the work on the payload).
            if let Some(&v_last) = volumes_m3.last()
                && v_last > 0.0
            {
                for (i, (h, v)) in heights_m.iter().zip(volumes_m3).enumerate() {
                    if *h > 0.0 && *v < 1e-6 * v_last {
                        c.push(
                            format!("{p}.volumes_m3[{i}]"),
                            format!(
                                "must be positive above the ground (at least 1e-6 of the inflated volume), got {} at {} m",
                                fmt_value(*v),
                                fmt_value(*h)
                            ),
                        );
                    }
                }
            }
            c.positive((p, "fabric_area_m2"), *fabric_area_m2);
        }
    }
}

pub(crate) fn check_cd(c: &mut Checker, path: String, m: &DischargeModel) {
    if let DischargeModel::Constant(cd) = m {
        c.positive_max(&path, *cd, 1.0, "");
    }
}

fn check_vent(c: &mut Checker, p: &str, vent: &Vent) {
    match vent {
        Vent::Fixed {
            area_m2,
            open_pressure_pa,
            discharge,
            ..
        } => {
            c.positive_max((p, "area_m2"), *area_m2, 1e4, "m²");
            c.non_negative_max(
                (p, "open_pressure_pa"),
                *open_pressure_pa,
                MAX_PRESSURE_PA,
                "Pa",
            );
            check_cd(c, format!("{p}.discharge"), discharge);
        }
        Vent::Variable {
            max_area_m2,
            open_pressure_pa,
            min_pressure_pa,
            max_pressure_pa,
            discharge,
            ..
        } => {
            c.positive_max((p, "max_area_m2"), *max_area_m2, 1e4, "m²");
            for (name, v) in [
                ("open_pressure_pa", open_pressure_pa),
                ("min_pressure_pa", min_pressure_pa),
                ("max_pressure_pa", max_pressure_pa),
            ] {
                let path = format!("{p}.{name}");
                c.non_negative_max(&path, *v, MAX_PRESSURE_PA, "Pa");
            }
            if min_pressure_pa.is_finite()
                && max_pressure_pa.is_finite()
                && min_pressure_pa >= max_pressure_pa
            {
                c.push(
                    format!("{p}.min_pressure_pa"),
                    format!(
                        "p_A-min ({} Pa) must be below p_A-max ({} Pa)",
                        fmt_value(*min_pressure_pa),
                        fmt_value(*max_pressure_pa)
                    ),
                );
            }
            check_cd(c, format!("{p}.discharge"), discharge);
        }
        Vent::Hinged {
            area_m2,
            length_m,
            mass_kg,
            stiffness_nm_per_rad,
            crack_pressure_pa,
            open_pressure_pa,
            damping_ratio,
            max_angle_deg,
            restitution,
            area_law,
            discharge,
            ..
        } => {
            c.positive_max((p, "area_m2"), *area_m2, 1e4, "m²");
            c.positive_max((p, "length_m"), *length_m, 100.0, "m");
            c.positive_max((p, "mass_kg"), *mass_kg, 1e4, "kg");
            c.positive_max(
                (p, "stiffness_nm_per_rad"),
                *stiffness_nm_per_rad,
                1e9,
                "N·m/rad",
            );
            c.non_negative_max(
                (p, "crack_pressure_pa"),
                *crack_pressure_pa,
                MAX_PRESSURE_PA,
                "Pa",
            );
            c.non_negative_max(
                (p, "open_pressure_pa"),
                *open_pressure_pa,
                MAX_PRESSURE_PA,
                "Pa",
            );
            c.non_negative_max((p, "damping_ratio"), *damping_ratio, 100.0, "");
            if c.positive((p, "max_angle_deg"), *max_angle_deg) {
                c.range((p, "max_angle_deg"), *max_angle_deg, 0.0, 180.0, "°");
            }
            c.range((p, "restitution"), *restitution, 0.0, 0.99, "");
            if let crate::physics::hinged_lid::LidAreaLaw::Proportional { full_open_deg } = area_law
            {
                let path = format!("{p}.area_law.full_open_deg");
                if c.positive(&path, *full_open_deg) {
                    c.range(&path, *full_open_deg, 0.0, 180.0, "°");
                }
            }
            check_cd(c, format!("{p}.discharge"), discharge);
        }
    }
}
