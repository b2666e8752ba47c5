//! The default dispersed inputs of a design: what a landing dispersion varies when the user
//! has not said, each distribution an assumption stated in its description. The workbench's
//! dispersion window starts from them, and `airbag dispersion --defaults DESIGN` runs them.
//!
//! | input | distribution | why |
//! |---|---|---|
//! | `impact.speed_mps` | normal, σ = 5 % of the design's, truncated at ±3σ | assumption: scatter of the descent speed under the canopy |
//! | `payload.mass_kg` | normal, σ = 5 % of the design's, truncated at ±3σ | assumption: fuel, crew and baggage |
//! | `bags[*].vents[*].discharge` | normal, σ = 0.025, truncated at ±4σ (one value for every vent) | a fabric orifice's discharge coefficient is known to about ±0.05 (the usual scatter of fitted c_D), read as a 2σ band |
//! | `environment.ambient.altitude_m` | uniform, the design's elevation to 1500 m above it | assumption: the landing site's elevation, ISA |
//!
//! An input the design does not have (a drop height instead of a speed, an explicit ambient
//! instead of ISA, a discharge model other than a constant) is left out.

use crate::document::design::Design;
use crate::document::param::{ParamPath, Split};
use crate::study::dispersion::{DispersedParameter, DispersionSpec};
use crate::study::sampling::Distribution;

/// The default dispersed inputs of `design` (see the module's table), in that order.
pub fn default_parameters(design: &Design) -> Vec<DispersedParameter> {
    let mut out = Vec::new();
    let mut add = |path: &str, distribution: Distribution, description: &str| {
        out.push(DispersedParameter {
            path: path.into(),
            distribution,
            split: Split::Each,
            description: description.into(),
        });
    };
    let value = |path: &str| {
        ParamPath::parse(path)
            .ok()
            .and_then(|p| p.values(design).first().copied())
    };
    let tn = |m: f64, s: f64, k: f64| Distribution::TruncatedNormal {
        mean: m,
        std_dev: s,
        lower: m - k * s,
        upper: m + k * s,
    };
    if let Some(v) = value("impact.speed_mps") {
        add(
            "impact.speed_mps",
            tn(v, 0.05 * v, 3.0),
            "Assumption: 5 % scatter of the impact speed, truncated at 3 sigma.",
        );
    }
    if let Some(m) = value("payload.mass_kg") {
        add(
            "payload.mass_kg",
            tn(m, 0.05 * m, 3.0),
            "Assumption: 5 % scatter of the mass, truncated at 3 sigma.",
        );
    }
    if let Some(c) = value("bags[*].vents[*].discharge") {
        add(
            "bags[*].vents[*].discharge",
            tn(c, 0.025, 4.0),
            "c_D known to +-0.05 (the usual scatter of fabric-orifice discharge coefficients) as a 2-sigma band; one value for every vent.",
        );
    }
    if let Some(a) = value("environment.ambient.altitude_m") {
        add(
            "environment.ambient.altitude_m",
            Distribution::Uniform {
                lower: a,
                upper: a + 1500.0,
            },
            "Assumption: landing site 0 to 1500 m above the design's elevation, ISA.",
        );
    }
    out
}

/// A study of `design` over its default inputs, with the spec's other defaults (1000
/// samples, Monte Carlo, seed 1).
pub fn default_spec(design: &Design) -> DispersionSpec {
    DispersionSpec {
        name: format!("{}: default dispersion", design.name),
        description: "The workbench's default dispersed inputs (impact speed, mass, the vents' \
                      discharge coefficient, the landing site's elevation), each an assumption \
                      stated in its description."
            .into(),
        parameters: default_parameters(design),
        ..DispersionSpec::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;
    use crate::study::dispersion::Study;

    #[test]
    fn the_tl_stream_gets_every_default_input_each_a_valid_distribution() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let p = default_parameters(&d);
        let paths: Vec<&str> = p.iter().map(|p| p.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "impact.speed_mps",
                "payload.mass_kg",
                "bags[*].vents[*].discharge",
                "environment.ambient.altitude_m"
            ]
        );
        for p in &p {
            p.distribution.check().unwrap();
            assert!(p.description.len() > 40, "{}", p.path);
        }
        // Centred on the design's own values.
        assert_eq!(p[0].distribution.mean(), d.impact_speed());
        assert_eq!(p[1].distribution.mean(), d.payload.mass_kg);
        // And the study runs.
        let mut spec = default_spec(&d);
        spec.samples = 3;
        let study = Study::new(&d, &spec).unwrap();
        assert_eq!(study.inputs(0).len(), 4);
    }

    #[test]
    fn inputs_a_design_does_not_have_are_left_out() {
        // A drop from a height has no impact speed to disperse.
        let mut d = preset("drop-rig-fixed-vent.ron").unwrap().unwrap();
        d.impact = crate::physics::impact::Impact::DropHeight { height_m: 1.2 };
        let paths: Vec<String> = default_parameters(&d).into_iter().map(|p| p.path).collect();
        assert!(!paths.contains(&"impact.speed_mps".to_owned()), "{paths:?}");
        assert!(paths.contains(&"payload.mass_kg".to_owned()), "{paths:?}");
    }
}
