//! Physical validation of a design: every problem, each with its field path.

use crate::document::design::{Design, FORMAT_VERSION};
use crate::document::landing_section::validate_landing;
use crate::document::problem::Checker;
use crate::physics::atmosphere::Ambient;
use crate::physics::impact::Impact;

pub use crate::document::problem::{Problem, Problems, fmt_value};

use crate::document::bag_checks::{MAX_PRESSURE_PA, check_gas, check_shape, check_vents};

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
            let min_gauge = -0.99 * self.ambient_pressure_or(1e5);
            check_gas(&mut c, &format!("{p}.gas"), &bag.gas, min_gauge);
            check_vents(&mut c, &p, &bag.vents);
            if let Some(inner) = &bag.inner {
                self.check_inner(&mut c, i, inner);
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
        crate::document::chambers::validate_links(self, &mut c);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::bag::Bag;
    use crate::physics::shape::Shape;
    use crate::physics::vent::Vent;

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
