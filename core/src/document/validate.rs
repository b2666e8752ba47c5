//! Physical validation of a design: every problem, each with its field path.

use crate::document::design::{Design, FORMAT_VERSION};
use crate::document::landing_section::validate_landing;
use crate::document::problem::{Checker, PathLike};
use crate::physics::atmosphere::Ambient;
use crate::physics::discharge::DischargeModel;
use crate::physics::impact::Impact;
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;

pub use crate::document::problem::{Problem, Problems, fmt_value};

/// Upper bound on any length (m): beyond it, inputs are typos, not airbags.
const MAX_LENGTH_M: f64 = 1.0e3;
/// Upper bound on any pressure (Pa).
const MAX_PRESSURE_PA: f64 = 1.0e8;

impl Design {
    /// Checks the design and returns every problem with its field path.
    pub fn validate(&self) -> Result<(), Problems> {
        let mut c = Checker(Vec::new());
        if self.format_version > FORMAT_VERSION {
            c.push(
                "format_version",
                format!(
                    "version {} is newer than this build reads ({FORMAT_VERSION})",
                    self.format_version
                ),
            );
        } else if self.format_version == 0 {
            c.push("format_version", "must be at least 1");
        }
        if c.positive("payload.mass_kg", self.payload.mass_kg) && self.payload.mass_kg > 1e6 {
            c.push(
                "payload.mass_kg",
                format!(
                    "must be at most 1e6 kg, got {}",
                    fmt_value(self.payload.mass_kg)
                ),
            );
        }
        match self.impact {
            Impact::Velocity { speed_mps } => {
                c.positive_max("impact.speed_mps", speed_mps, 1000.0, "m/s");
            }
            Impact::DropHeight { height_m } => {
                c.positive_max("impact.height_m", height_m, 1e5, "m");
            }
        }
        let g = self.environment.gravity_mps2;
        c.positive_max("environment.gravity_mps2", g, 1000.0, "m/s²");
        match self.environment.ambient {
            Ambient::Isa { altitude_m } => {
                c.range(
                    "environment.ambient.altitude_m",
                    altitude_m,
                    -500.0,
                    11_000.0,
                    "m (the ISA troposphere)",
                );
            }
            Ambient::Explicit {
                pressure_pa,
                temperature_k,
            } => {
                c.positive_max(
                    "environment.ambient.pressure_pa",
                    pressure_pa,
                    MAX_PRESSURE_PA,
                    "Pa",
                );
                c.positive_max(
                    "environment.ambient.temperature_k",
                    temperature_k,
                    5000.0,
                    "K",
                );
            }
        }
        if self.bags.is_empty() {
            c.push("bags", "at least one bag is needed");
        }
        for (i, bag) in self.bags.iter().enumerate() {
            let p = format!("bags[{i}]");
            if bag.name.trim().is_empty() {
                c.push(format!("{p}.name"), "must not be empty");
            } else if self.bags[..i].iter().any(|b| b.name == bag.name) {
                c.push(
                    format!("{p}.name"),
                    format!(
                        "\"{}\" is used by an earlier bag; names must be unique",
                        bag.name
                    ),
                );
            }
            check_shape(&mut c, &format!("{p}.shape"), &bag.shape);
            let gp = format!("{p}.gas");
            c.range((&*gp, "gamma"), bag.gas.gamma, 1.0001, 3.0, "");
            c.positive_max(
                (&*gp, "gas_constant"),
                bag.gas.gas_constant,
                1e5,
                "J/(kg·K)",
            );
            c.range(
                (&*gp, "initial_gauge_pressure_pa"),
                bag.gas.initial_gauge_pressure_pa,
                -0.99 * self.ambient_pressure_or(1e5),
                MAX_PRESSURE_PA,
                "Pa",
            );
            if let Some(t) = bag.gas.initial_temperature_k {
                c.positive_max((&*gp, "initial_temperature_k"), t, 5000.0, "K");
            }
            for (j, vent) in bag.vents.iter().enumerate() {
                let vp = format!("{p}.vents[{j}]");
                if vent.name().trim().is_empty() {
                    c.push(format!("{vp}.name"), "must not be empty");
                } else if bag.vents[..j].iter().any(|v| v.name() == vent.name()) {
                    c.push(
                        format!("{vp}.name"),
                        format!(
                            "\"{}\" is used by an earlier vent of this bag; names must be unique",
                            vent.name()
                        ),
                    );
                }
                check_vent(&mut c, &vp, vent);
            }
            if let Some(f) = &bag.fabric {
                let fp = format!("{p}.fabric");
                c.positive_max(
                    (&*fp, "membrane_stiffness_n_per_m"),
                    f.membrane_stiffness_n_per_m,
                    1e12,
                    "N/m",
                );
                // K = E·t/(r·(5/2 − 2ν)) must stay positive.
                c.range((&*fp, "poisson"), f.poisson, 0.0, 1.0, "");
                match f.radius_m {
                    Some(r) => {
                        c.positive_max((&*fp, "radius_m"), r, 100.0, "m");
                    }
                    None if bag.membrane_radius().is_none() => c.push(
                        format!("{fp}.radius_m"),
                        "a table bag's fabric needs its membrane radius",
                    ),
                    None => {}
                }
            }
        }
        let s = &self.solver;
        c.range("solver.rtol", s.rtol, 1e-13, 1e-2, "");
        if s.max_steps == 0 {
            c.push("solver.max_steps", "must be at least 1");
        }
        c.positive_max("solver.max_time_s", s.max_time_s, 1e4, "s");
        if c.non_negative("solver.bottom_out_height_m", s.bottom_out_height_m) {
            let h0 = self.initial_height();
            if h0 > 0.0 && s.bottom_out_height_m >= h0 {
                c.push(
                    "solver.bottom_out_height_m",
                    format!(
                        "must be below the initial height {} m, got {}",
                        fmt_value(h0),
                        fmt_value(s.bottom_out_height_m)
                    ),
                );
            }
        }
        if let Some(dt) = s.output_interval_s
            && c.positive("solver.output_interval_s", dt)
            && s.max_time_s / dt > 1e6
        {
            c.push(
                "solver.output_interval_s",
                format!(
                    "would give more than a million trace points ({} s)",
                    fmt_value(dt)
                ),
            );
        }
        let k = &self.criteria;
        // At most 10^6 in its unit: a larger limit is a typo, and W_ideal = m·g·n_limit·stroke
        // of a 1e308 g limit overflows to infinity.
        for (path, v, unit) in [
            ("criteria.max_g", k.max_g, "g"),
            ("criteria.max_end_speed_mps", k.max_end_speed_mps, "m/s"),
            ("criteria.max_end_height_m", k.max_end_height_m, "m"),
            (
                "criteria.max_rebound_speed_mps",
                k.max_rebound_speed_mps,
                "m/s",
            ),
            (
                "criteria.max_time_above_threshold_s",
                k.max_time_above_threshold_s,
                "s",
            ),
        ] {
            if let Some(v) = v {
                c.non_negative_max(path, v, 1e6, unit);
            }
        }
        if let Some(v) = k.min_g {
            c.finite("criteria.min_g", v);
        }
        c.finite("criteria.g_threshold", k.g_threshold);
        if k.max_rebound_speed_mps.is_some() && !s.run_past_stop {
            c.push(
                "criteria.max_rebound_speed_mps",
                "needs solver.run_past_stop = true to measure the rebound",
            );
        }
        self.validate_budget(&mut c.0);
        self.validate_rescue(&mut c.0);
        if let Some(l) = &self.landing {
            validate_landing(l, &self.bags, &mut c.0);
            // The landing model's criteria judge rigid-body designs only.
            for (name, v) in [
                ("max_pitch_deg", k.max_pitch_deg),
                ("max_roll_deg", k.max_roll_deg),
                ("max_seat_g", k.max_seat_g),
            ] {
                if let Some(v) = v {
                    c.positive_max(("criteria", name), v, 1e6, "");
                }
            }
        }
        if let Some(v) = k.max_dri
            && !(v.is_finite() && v >= 0.0)
        {
            c.push(
                "criteria.max_dri",
                format!(
                    "must be a finite number, not negative, got {}",
                    fmt_value(v)
                ),
            );
        }
        if c.0.is_empty() {
            Ok(())
        } else {
            Err(Problems(c.0))
        }
    }

    fn ambient_pressure_or(&self, fallback: f64) -> f64 {
        let (p, _) = self.environment.ambient.conditions();
        if p.is_finite() && p > 0.0 {
            p
        } else {
            fallback
        }
    }
}

fn check_len(c: &mut Checker, path: impl PathLike, v: f64) -> bool {
    c.positive_max(path, v, MAX_LENGTH_M, "m")
}

fn check_shape(c: &mut Checker, p: &str, shape: &Shape) {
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

fn check_cd(c: &mut Checker, path: String, m: &DischargeModel) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::bag::Bag;

    #[test]
    fn values_in_messages_are_compact() {
        for (x, want) in [
            (600.0, "600"),
            (-5.0, "-5"),
            (0.0125, "0.0125"),
            (12.3456789, "12.3457"),
            (123456.7, "123457"),
            (0.001, "0.001"),
            (0.0009999, "9.999e-4"),
            (2.5e-7, "2.5e-7"),
            (1e6, "1e6"),
            (999999.7, "1e6"),
            (1234567.0, "1.23457e6"),
            (1e308, "1e308"),
            (-1.7976931348623157e308, "-1.79769e308"),
            (5e-324, "4.94066e-324"),
            (0.0, "0"),
            (-0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "infinity"),
            (f64::NEG_INFINITY, "-infinity"),
        ] {
            assert_eq!(fmt_value(x), want, "{x:e}");
        }
    }

    #[test]
    fn a_criterion_limit_beyond_a_million_is_refused() {
        // Seen by the input fuzz test: max_g 1e308 made W_ideal infinite.
        let mut d = crate::document::presets::default_design();
        d.criteria.max_g = Some(1e308);
        let p = d.validate().unwrap_err();
        assert_eq!(
            p.at("criteria.max_g").map(|p| p.message.as_str()),
            Some("must be between 0 and 1e6 g, got 1e308")
        );
        d.criteria.max_g = Some(1e6);
        assert!(d.validate().is_ok());
    }

    #[test]
    fn a_huge_value_is_reported_in_a_few_characters() {
        let mut d = crate::document::presets::default_design();
        d.payload.mass_kg = 1e308;
        d.bags[0].shape = Shape::Box {
            length_m: 1e300,
            width_m: 1.0,
            height_m: 1.0,
        };
        let p = d.validate().unwrap_err();
        for problem in &p.0 {
            assert!(problem.message.len() < 120, "{problem}");
        }
        assert_eq!(
            p.at("payload.mass_kg").unwrap().message,
            "must be at most 1e6 kg, got 1e308"
        );
        assert!(
            p.at("bags[0].shape.length_m")
                .unwrap()
                .message
                .ends_with("got 1e300")
        );
    }

    #[test]
    fn default_design_is_valid() {
        Design::default().validate().unwrap();
    }

    #[test]
    fn every_problem_is_reported_with_its_path() {
        let mut d = Design::default();
        d.payload.mass_kg = -1.0;
        d.impact = Impact::Velocity {
            speed_mps: f64::NAN,
        };
        d.bags[0]
            .vents
            .push(Vent::variable("lid", 0.0, 0.0, 9000.0, 8000.0));
        d.bags.push(Bag::default());
        d.solver.bottom_out_height_m = 5.0;
        let e = d.validate().unwrap_err();
        for path in [
            "payload.mass_kg",
            "impact.speed_mps",
            "bags[0].vents[0].max_area_m2",
            "bags[0].vents[0].min_pressure_pa",
            "bags[1].name",
            "solver.bottom_out_height_m",
        ] {
            assert!(e.at(path).is_some(), "missing {path} in {e}");
        }
    }
}
