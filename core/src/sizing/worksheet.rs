//! Worksheets: computed quantities as rows a person can check by hand — name, formula, inputs,
//! value, unit, limit and the paper's figure — shared by the weight budget
//! ([`crate::sizing::budget`]), the rescue envelope ([`crate::sizing::envelope`]) and the crew-tolerance report
//! ([`crate::sizing::crew`]). A GUI lists [`Worksheet::items`]; the CLI prints [`Worksheet::to_text`].

use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// One input of a row: a symbol of its formula with the value used.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ItemInput {
    /// Symbol as written in the formula, e.g. `ρ_A`.
    pub symbol: String,
    /// What it is, e.g. `fabric areal density`.
    pub name: String,
    /// Value used (SI unless `unit` says otherwise).
    pub value: f64,
    /// Unit of `value`.
    pub unit: String,
}

/// Which side of a limit is acceptable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum LimitKind {
    /// The value must not exceed the limit.
    AtMost,
    /// The value must not fall below the limit.
    AtLeast,
}

/// A limit on a row's value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Limit {
    /// The limit, in the row's unit.
    pub value: f64,
    /// Which side is acceptable.
    pub kind: LimitKind,
    /// Where the limit comes from, e.g. `required inflation time (section 1.10)`.
    pub source: String,
}

impl Limit {
    /// A ceiling.
    pub fn at_most(value: f64, source: impl Into<String>) -> Self {
        Self {
            value,
            kind: LimitKind::AtMost,
            source: source.into(),
        }
    }

    /// A floor.
    pub fn at_least(value: f64, source: impl Into<String>) -> Self {
        Self {
            value,
            kind: LimitKind::AtLeast,
            source: source.into(),
        }
    }

    /// True when `value` breaks the limit. A non-finite value breaks every limit.
    pub fn is_broken_by(&self, value: f64) -> bool {
        if !value.is_finite() {
            return true;
        }
        match self.kind {
            LimitKind::AtMost => value > self.value,
            LimitKind::AtLeast => value < self.value,
        }
    }
}

/// One row of a worksheet.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Item {
    /// Machine key, unique within the worksheet, e.g. `fabric_mass_kg` or `fill_time_s.main`.
    pub key: String,
    /// Group heading, e.g. `Fabric`.
    pub group: String,
    /// Name for people.
    pub name: String,
    /// The formula, in the symbols of `inputs`, e.g. `m_f = A·ρ_A·(1 + k_s)`.
    pub formula: String,
    /// Where the formula comes from (paper equation or reference).
    pub source: String,
    /// The inputs used.
    pub inputs: Vec<ItemInput>,
    /// The computed value.
    pub value: f64,
    /// Unit of `value` (`–` for a pure number).
    pub unit: String,
    /// Limit, if the quantity has one.
    pub limit: Option<Limit>,
    /// True when the value breaks its limit.
    pub over_limit: bool,
    /// The figure the paper prints for this quantity, in the same unit, if it prints one.
    pub paper_value: Option<f64>,
    /// Remarks: how this compares with the paper, and why it differs.
    pub note: String,
}

impl Item {
    /// A row without inputs, limit or paper figure; add them with the builder methods.
    pub fn new(
        key: impl Into<String>,
        group: impl Into<String>,
        name: impl Into<String>,
        formula: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        unit: impl Into<String>,
    ) -> Self {
        Self {
            key: key.into(),
            group: group.into(),
            name: name.into(),
            formula: formula.into(),
            source: source.into(),
            inputs: Vec::new(),
            value,
            unit: unit.into(),
            limit: None,
            over_limit: !value.is_finite(),
            paper_value: None,
            note: String::new(),
        }
    }

    /// Adds an input.
    pub fn input(
        mut self,
        symbol: impl Into<String>,
        name: impl Into<String>,
        value: f64,
        unit: &str,
    ) -> Self {
        self.inputs.push(ItemInput {
            symbol: symbol.into(),
            name: name.into(),
            value,
            unit: unit.into(),
        });
        self
    }

    /// Sets the limit and the over-limit flag.
    pub fn limit(mut self, limit: Option<Limit>) -> Self {
        self.over_limit =
            !self.value.is_finite() || limit.as_ref().is_some_and(|l| l.is_broken_by(self.value));
        self.limit = limit;
        self
    }

    /// Sets the paper's figure.
    pub fn paper(mut self, value: f64) -> Self {
        self.paper_value = Some(value);
        self
    }

    /// Sets the note.
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }

    /// `value / paper_value − 1`, when the paper prints a non-zero figure.
    pub fn deviation_from_paper(&self) -> Option<f64> {
        self.paper_value
            .filter(|p| *p != 0.0)
            .map(|p| self.value / p - 1.0)
    }
}

/// A titled list of rows with general notes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Worksheet {
    /// Title, e.g. `Weight budget — TL Stream`.
    pub title: String,
    /// The rows, in reading order.
    pub items: Vec<Item>,
    /// Assumptions and remarks that apply to the whole sheet.
    pub notes: Vec<String>,
}

impl Worksheet {
    /// The row with this key.
    pub fn get(&self, key: &str) -> Option<&Item> {
        self.items.iter().find(|i| i.key == key)
    }

    /// The value of the row with this key.
    pub fn value(&self, key: &str) -> Option<f64> {
        self.get(key).map(|i| i.value)
    }

    /// The rows over their limits.
    pub fn over_limit(&self) -> impl Iterator<Item = &Item> {
        self.items.iter().filter(|i| i.over_limit)
    }

    /// The sheet as a plain-text table for terminals: one line per row (value, unit, paper's
    /// figure, limit), then its formula and inputs, then the notes.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{}", self.title);
        let mut group = "";
        for it in &self.items {
            if it.group != group {
                group = &it.group;
                let _ = writeln!(s, "\n  {group}");
            }
            let flag = if it.over_limit { "  OVER LIMIT" } else { "" };
            let paper = it
                .paper_value
                .map(|p| format!("  (paper {} {})", fmt_num(p), it.unit))
                .unwrap_or_default();
            let limit = it
                .limit
                .as_ref()
                .map(|l| {
                    let op = match l.kind {
                        LimitKind::AtMost => "≤",
                        LimitKind::AtLeast => "≥",
                    };
                    format!("  [limit {op} {} {}]", fmt_num(l.value), it.unit)
                })
                .unwrap_or_default();
            let _ = writeln!(
                s,
                "    {:<44} {:>12} {}{paper}{limit}{flag}",
                it.name,
                fmt_num(it.value),
                it.unit
            );
            let inputs: Vec<String> = it
                .inputs
                .iter()
                .map(|i| format!("{} = {} {}", i.symbol, fmt_num(i.value), i.unit))
                .collect();
            let _ = writeln!(s, "        {}   ({})", it.formula, it.source);
            if !inputs.is_empty() {
                let _ = writeln!(s, "        with {}", inputs.join(", "));
            }
            if !it.note.is_empty() {
                let _ = writeln!(s, "        note: {}", it.note);
            }
        }
        if !self.notes.is_empty() {
            let _ = writeln!(s, "\n  Notes");
            for n in &self.notes {
                let _ = writeln!(s, "    - {n}");
            }
        }
        s
    }
}

/// A number with four significant digits, plain notation for everyday magnitudes.
pub fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-4..1e7).contains(&a) {
        return format!("{v:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_flag_the_right_side_and_non_finite_values() {
        let it = Item::new("k", "g", "n", "x = 1", "test", 3.1, "s")
            .limit(Some(Limit::at_most(3.0, "test")));
        assert!(it.over_limit);
        let it = Item::new("k", "g", "n", "x = 1", "test", 3.1, "s")
            .limit(Some(Limit::at_least(3.0, "test")));
        assert!(!it.over_limit);
        let it = Item::new("k", "g", "n", "x = 1", "test", f64::NAN, "s").limit(None);
        assert!(it.over_limit);
    }

    #[test]
    fn numbers_print_with_four_significant_digits() {
        assert_eq!(fmt_num(2.69983), "2.7");
        assert_eq!(fmt_num(0.033876), "0.03388");
        assert_eq!(fmt_num(110.04), "110");
        assert_eq!(fmt_num(9631.0), "9631");
        assert_eq!(fmt_num(-1.5), "-1.5");
        assert_eq!(fmt_num(0.0), "0");
    }
}
