//! What a sweep or an optimiser ranks designs by and bounds them with: a *measure* of a design.
//!
//! A measure is named by a key: any output of a run in the output table
//! ([`crate::run::outputs`], e.g. `peak_g`, `seat_peak_g`, `least_clearance_m`,
//! `checks[max_g].value`), or one of the study's measures of the design beyond one run:
//!
//! - [`ENVELOPE_MIN_SPEED`] `envelope.min_speed_mps`: the landing envelope's smallest limiting
//!   drift speed over its directions (m/s), [`LandingEnvelope::worst`] of the envelope search
//!   of [`crate::study::landing_envelope`] run on the design (0 when it fails without drift);
//! - [`BUDGET_MTOW_FRACTION`] `budget.mtow_fraction`: the rescue system's share of `m_TOW` with
//!   the airbag added, `(m_PRS + m_total)/m_TOW` (–) of the weight budget
//!   ([`crate::sizing::budget`], the paper's section 3; "up to 10 %" after Knacke 1992);
//! - [`BUDGET_MASS`] `budget.total_mass_kg`: the airbag system's mass `m_total` (kg) of the
//!   same budget.
//!
//! A [`Constraint`] bounds a measure from above, below or both (`seat_peak_g <= 15`,
//! `least_clearance_m >= 0.05`); its [`Constraint::violation`] is 0 when it holds.

use crate::document::design::Design;
use crate::run::outputs::{self, KeyError, Query};
use crate::run::results::Summary;
use crate::study::landing_envelope::LandingEnvelope;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The key of the landing envelope's smallest limiting drift speed (m/s).
pub const ENVELOPE_MIN_SPEED: &str = "envelope.min_speed_mps";
/// The key of the weight budget's rescue-system share of `m_TOW` after the airbag (–).
pub const BUDGET_MTOW_FRACTION: &str = "budget.mtow_fraction";
/// The key of the weight budget's airbag system mass (kg).
pub const BUDGET_MASS: &str = "budget.total_mass_kg";

/// The study's own measures, with their units and what they are (for pickers and help).
pub const STUDY_MEASURES: [(&str, &str, &str); 3] = [
    (
        ENVELOPE_MIN_SPEED,
        "m/s",
        "the landing envelope's smallest limiting drift speed over its directions",
    ),
    (
        BUDGET_MTOW_FRACTION,
        "–",
        "the rescue system's share of MTOW with the airbag added (weight budget)",
    ),
    (
        BUDGET_MASS,
        "kg",
        "the airbag system's mass (weight budget)",
    ),
];

/// A parsed measure.
#[derive(Clone, Debug)]
pub enum Measure {
    /// An output of the design's run.
    Output(Query),
    /// [`ENVELOPE_MIN_SPEED`].
    EnvelopeMinSpeed,
    /// [`BUDGET_MTOW_FRACTION`].
    BudgetMtowFraction,
    /// [`BUDGET_MASS`].
    BudgetMass,
}

/// A measure a study cannot use on its design.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum MeasureError {
    /// The key names nothing.
    #[error(
        "`{key}` is neither an output (`airbag outputs` lists them) nor a study measure ({ENVELOPE_MIN_SPEED}, {BUDGET_MTOW_FRACTION}, {BUDGET_MASS})"
    )]
    Unknown {
        /// The key.
        key: String,
        /// Why the output table refused it.
        source: KeyError,
    },
    /// A landing output or the envelope, on a design of the vertical model.
    #[error(
        "`{key}` needs the rigid-body landing model, and the design has no landing section (a vertical-only design)"
    )]
    NeedsLanding {
        /// The key.
        key: String,
    },
    /// The airframe clearance of a body without airframe points.
    #[error("`{key}` needs airframe points (landing.points), and the design has none")]
    NeedsPoints {
        /// The key.
        key: String,
    },
    /// An output computed from the trace, which a study's runs do not keep.
    #[error("`{key}` is computed from the trace, which the runs of a sweep do not keep")]
    NeedsTrace {
        /// The key.
        key: String,
    },
}

impl Measure {
    /// The SI unit of its value (`–` for a pure number or a fraction).
    pub fn unit(&self) -> &'static str {
        match self {
            Measure::Output(q) => q.output.unit,
            Measure::EnvelopeMinSpeed => "m/s",
            Measure::BudgetMtowFraction => "–",
            Measure::BudgetMass => "kg",
        }
    }

    /// Reads a key (see the module docs).
    pub fn parse(key: &str) -> Result<Self, MeasureError> {
        Ok(match key.trim() {
            ENVELOPE_MIN_SPEED => Measure::EnvelopeMinSpeed,
            BUDGET_MTOW_FRACTION => Measure::BudgetMtowFraction,
            BUDGET_MASS => Measure::BudgetMass,
            k => Measure::Output(outputs::parse(k).map_err(|source| MeasureError::Unknown {
                key: key.to_owned(),
                source,
            })?),
        })
    }

    /// [`Self::parse`], and checks that `design` can have a value of it: landing outputs and
    /// the envelope need a landing section, the clearance airframe points; outputs of the
    /// trace are refused.
    pub fn for_design(key: &str, design: &Design) -> Result<Self, MeasureError> {
        let m = Self::parse(key)?;
        let err = |f: fn(String) -> MeasureError| Err(f(key.trim().to_owned()));
        match &m {
            Measure::EnvelopeMinSpeed if design.landing.is_none() => {
                return err(|key| MeasureError::NeedsLanding { key });
            }
            Measure::Output(q) => {
                let o = q.output;
                if o.needs_trace() {
                    return err(|key| MeasureError::NeedsTrace { key });
                }
                if o.landing_only() && design.landing.is_none() {
                    return err(|key| MeasureError::NeedsLanding { key });
                }
                let clearance = [
                    outputs::LEAST_CLEARANCE.key,
                    outputs::LEAST_CLEARANCE_TIME.key,
                ];
                if clearance.contains(&o.key)
                    && design.landing.as_ref().is_some_and(|l| l.points.is_empty())
                {
                    return err(|key| MeasureError::NeedsPoints { key });
                }
            }
            _ => {}
        }
        Ok(m)
    }

    /// True for the envelope's measure (it runs the envelope search on each design).
    pub fn needs_envelope(&self) -> bool {
        matches!(self, Measure::EnvelopeMinSpeed)
    }

    /// True for the weight budget's measures.
    pub fn needs_budget(&self) -> bool {
        matches!(self, Measure::BudgetMtowFraction | Measure::BudgetMass)
    }

    /// The measure's value from what a study computed of a design: its run's summary, its
    /// envelope and its budget's `(mtow_fraction, total_mass_kg)` when they were asked for.
    /// `None` where the design has no such value (a strike time without a strike).
    pub fn value(
        &self,
        s: &Summary,
        envelope: Option<&LandingEnvelope>,
        budget: Option<(f64, f64)>,
    ) -> Option<f64> {
        match self {
            Measure::Output(q) => q.value(s, None),
            Measure::EnvelopeMinSpeed => Some(min_limiting_speed(envelope?)),
            Measure::BudgetMtowFraction => budget.map(|b| b.0),
            Measure::BudgetMass => budget.map(|b| b.1),
        }
    }
}

/// The envelope's smallest limiting drift speed over its directions (m/s): the passing speed
/// of [`LandingEnvelope::worst`], 0 when a direction fails without drift (or there is none).
pub fn min_limiting_speed(envelope: &LandingEnvelope) -> f64 {
    envelope
        .worst()
        .and_then(|d| d.max_speed_mps)
        .unwrap_or(0.0)
}

/// A bound on a measure: `min ≤ value ≤ max` (either may be absent). Saved as RON,
/// e.g. `(measure: "seat_peak_g", max: Some(15.0))`; written on the command line as
/// `seat_peak_g<=15` or `least_clearance_m>=0.05`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraint {
    /// The measure's key (see the module docs).
    pub measure: String,
    /// Least value allowed, in the measure's SI unit. Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Largest value allowed, in the measure's SI unit. Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

/// A constraint written wrongly on the command line.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("constraint `{text}`: {reason} (write KEY<=VALUE or KEY>=VALUE, e.g. seat_peak_g<=15)")]
pub struct ConstraintSyntax {
    /// What was written.
    pub text: String,
    /// Why it is wrong.
    pub reason: String,
}

impl std::str::FromStr for Constraint {
    type Err = ConstraintSyntax;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let bad = |reason: &str| ConstraintSyntax {
            text: text.to_owned(),
            reason: reason.to_owned(),
        };
        let (key, value, upper) = if let Some((k, v)) = text.split_once("<=") {
            (k, v, true)
        } else if let Some((k, v)) = text.split_once(">=") {
            (k, v, false)
        } else {
            return Err(bad("no `<=` or `>=`"));
        };
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("no measure before the comparison"));
        }
        let v: f64 = value
            .trim()
            .parse()
            .map_err(|_| bad(&format!("`{}` is not a number", value.trim())))?;
        if !v.is_finite() {
            return Err(bad("the bound is not a finite number"));
        }
        Ok(Constraint {
            measure: key.to_owned(),
            min: (!upper).then_some(v),
            max: upper.then_some(v),
        })
    }
}

impl std::fmt::Display for Constraint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.min, self.max) {
            (Some(lo), Some(hi)) => write!(f, "{lo} <= {} <= {hi}", self.measure),
            (Some(lo), None) => write!(f, "{} >= {lo}", self.measure),
            (None, Some(hi)) => write!(f, "{} <= {hi}", self.measure),
            (None, None) => write!(f, "{} (unbounded)", self.measure),
        }
    }
}

impl Constraint {
    /// How far `value` is outside the bounds, relative to the bound it breaks (–): 0 when it
    /// holds, `(value − max)/|max|` above, `(min − value)/|min|` below (a bound of 0 scales by
    /// 1 of the measure's unit). Infinite for a value that is not a number.
    pub fn violation(&self, value: f64) -> f64 {
        if value.is_nan() {
            return f64::INFINITY;
        }
        let scale = |b: f64| if b == 0.0 { 1.0 } else { b.abs() };
        let above = self.max.map_or(0.0, |m| ((value - m) / scale(m)).max(0.0));
        let below = self.min.map_or(0.0, |m| ((m - value) / scale(m)).max(0.0));
        above + below
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    #[test]
    fn constraints_parse_print_and_measure_their_violation() {
        let c: Constraint = "seat_peak_g<=15".parse().unwrap();
        assert_eq!(c.max, Some(15.0));
        assert_eq!(c.to_string(), "seat_peak_g <= 15");
        assert_eq!(c.violation(14.0), 0.0);
        assert!((c.violation(18.0) - 0.2).abs() < 1e-15);
        let c: Constraint = " least_clearance_m >= 0 ".parse().unwrap();
        assert_eq!(
            (c.measure.as_str(), c.min),
            ("least_clearance_m", Some(0.0))
        );
        assert_eq!(c.violation(-0.02), 0.02);
        assert_eq!(c.violation(f64::NAN), f64::INFINITY);
        assert!("peak_g=15".parse::<Constraint>().is_err());
        assert!("peak_g<=fast".parse::<Constraint>().is_err());
        assert!("<=3".parse::<Constraint>().is_err());
    }

    #[test]
    fn a_measure_a_design_cannot_have_is_a_typed_error() {
        let vertical = preset("tl-stream.ron").unwrap().unwrap();
        let landing = preset("tl-stream-drift.ron").unwrap().unwrap();
        for key in ["least_clearance_m", ENVELOPE_MIN_SPEED, "seat_peak_g"] {
            assert!(
                matches!(
                    Measure::for_design(key, &vertical),
                    Err(MeasureError::NeedsLanding { .. })
                ),
                "{key}"
            );
            assert!(Measure::for_design(key, &landing).is_ok(), "{key}");
        }
        let mut bare = landing.clone();
        bare.landing.as_mut().unwrap().points.clear();
        assert!(matches!(
            Measure::for_design("least_clearance_m", &bare),
            Err(MeasureError::NeedsPoints { .. })
        ));
        assert!(matches!(
            Measure::for_design("dri", &landing),
            Err(MeasureError::NeedsTrace { .. })
        ));
        assert!(matches!(
            Measure::for_design("no_such_thing", &landing),
            Err(MeasureError::Unknown { .. })
        ));
        assert!(Measure::for_design(BUDGET_MTOW_FRACTION, &vertical).is_ok());
        assert!(Measure::for_design("peak_g", &vertical).is_ok());
    }
}
