//! What is wrong with a design, and how validation collects it: a [`Problem`] is a field path
//! with a message that quotes the offending value ([`fmt_value`]); the [`Checker`] runs the
//! common checks (finite, positive, in a range) and records a problem for each that fails.
//! The design's validation and each section's use it.

use std::fmt;

/// One thing wrong with a design.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Field path, e.g. `bags[0].vents[1].min_pressure_pa`.
    pub path: String,
    /// What is wrong, with the offending value.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// Every problem found in a design (never empty when returned as an error).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problems(pub Vec<Problem>);

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} problem(s) in the design:", self.0.len())?;
        for p in &self.0 {
            write!(f, "\n  {p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Problems {}

impl Problems {
    /// The problem at exactly this path, if any.
    pub fn at(&self, path: &str) -> Option<&Problem> {
        self.0.iter().find(|p| p.path == path)
    }
}

/// A number in a message for people, compact whatever its size: up to six significant digits,
/// plain for ordinary magnitudes (`600`, `0.0125`, `-5`), scientific at or above 1e6 and
/// below 1e-3 (`1e308`, `2.5e-7`; Rust's `{}` prints 1e308 as 309 digits), and `NaN`,
/// `infinity`, `-infinity` in words. Every problem and error message that quotes a value
/// uses it.
pub fn fmt_value(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "infinity" } else { "-infinity" }.into();
    }
    if x == 0.0 {
        return "0".into();
    }
    // Rounded to six significant digits first, so that the rounded value's exponent decides
    // (999999.7 is 1e6, not 1000000).
    let sci = format!("{x:.5e}");
    let (mantissa, exponent) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    if !(-3..6).contains(&exponent) {
        return format!("{}e{exponent}", trim_zeros(mantissa));
    }
    let decimals = (5 - exponent).max(0) as usize;
    trim_zeros(&format!("{x:.decimals$}")).to_owned()
}

/// `1.50000` → `1.5`, `2.000` → `2`; a number without a decimal point is left alone.
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// A field path, rendered only when a problem is reported (validation runs once per
/// simulation, and a sweep runs thousands).
pub(crate) trait PathLike: Copy {
    /// The rendered path.
    fn render(self) -> String;
}

impl PathLike for &str {
    fn render(self) -> String {
        self.to_owned()
    }
}

impl PathLike for &String {
    fn render(self) -> String {
        self.clone()
    }
}

/// `(prefix, leaf)` renders as `prefix.leaf`.
impl PathLike for (&str, &str) {
    fn render(self) -> String {
        format!("{}.{}", self.0, self.1)
    }
}

/// Collects problems; each check records one with its path and returns whether it passed.
pub(crate) struct Checker(pub(crate) Vec<Problem>);

impl Checker {
    pub(crate) fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.0.push(Problem {
            path: path.into(),
            message: message.into(),
        });
    }

    /// Finite and strictly positive.
    pub(crate) fn positive(&mut self, path: impl PathLike, v: f64) -> bool {
        if !v.is_finite() {
            self.push(
                path.render(),
                format!("must be a finite number, got {}", fmt_value(v)),
            );
            false
        } else if v <= 0.0 {
            self.push(
                path.render(),
                format!("must be positive, got {}", fmt_value(v)),
            );
            false
        } else {
            true
        }
    }

    /// Finite, positive and at most `hi`.
    pub(crate) fn positive_max(
        &mut self,
        path: impl PathLike,
        v: f64,
        hi: f64,
        unit: &str,
    ) -> bool {
        self.positive(path, v) && self.range(path, v, 0.0, hi, unit)
    }

    /// Finite, not negative and at most `hi`.
    pub(crate) fn non_negative_max(
        &mut self,
        path: impl PathLike,
        v: f64,
        hi: f64,
        unit: &str,
    ) -> bool {
        self.non_negative(path, v) && self.range(path, v, 0.0, hi, unit)
    }

    /// Finite and not negative.
    pub(crate) fn non_negative(&mut self, path: impl PathLike, v: f64) -> bool {
        if !v.is_finite() {
            self.push(
                path.render(),
                format!("must be a finite number, got {}", fmt_value(v)),
            );
            false
        } else if v < 0.0 {
            self.push(
                path.render(),
                format!("must not be negative, got {}", fmt_value(v)),
            );
            false
        } else {
            true
        }
    }

    pub(crate) fn finite(&mut self, path: impl PathLike, v: f64) -> bool {
        if v.is_finite() {
            true
        } else {
            self.push(
                path.render(),
                format!("must be a finite number, got {}", fmt_value(v)),
            );
            false
        }
    }

    /// Finite and within `[lo, hi]`.
    pub(crate) fn range(
        &mut self,
        path: impl PathLike,
        v: f64,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> bool {
        if !self.finite(path, v) {
            return false;
        }
        if v < lo || v > hi {
            // A pure number has no unit to print: "between 0 and 5, got 7".
            let unit = match unit {
                "" | "–" | "-" => String::new(),
                u => format!(" {u}"),
            };
            self.push(
                path.render(),
                format!(
                    "must be between {} and {}{unit}, got {}",
                    fmt_value(lo),
                    fmt_value(hi),
                    fmt_value(v)
                ),
            );
            return false;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_names_its_unit_and_a_pure_number_none() {
        let mut c = Checker(Vec::new());
        assert!(!c.range("landing.ground.friction", 7.0, 0.0, 5.0, ""));
        assert!(!c.range("x_m", 2000.0, -1000.0, 1000.0, "m"));
        assert!(!c.range("criteria.max_dri", 40.0, 0.0, 30.0, "–"));
        assert!(c.range("y", 1.0, 0.0, 5.0, ""));
        let messages: Vec<String> = c.0.iter().map(ToString::to_string).collect();
        assert_eq!(
            messages,
            [
                "landing.ground.friction: must be between 0 and 5, got 7",
                "x_m: must be between -1000 and 1000 m, got 2000",
                "criteria.max_dri: must be between 0 and 30, got 40",
            ]
        );
    }
}
