//! The sweep's CSV: one row per grid point, the same from the workbench's export and from
//! `airbag sweep --csv`.
//!
//! ```text
//! index,PATH…,status,objective,work_j [J],work_ratio [–],peak_g [g],…,oscillating,passes,valid,error
//! 0,3000,1000,…,ran,49595.3,49595.3,0.516,27.93,…,false,false,false,
//! 7,3000,1000,…,invalid,,,,,,,,,,,false,"bags[0].vents[1].min_pressure_pa: …"
//! ```
//!
//! `index` is the grid index (last parameter fastest); then each varied parameter by its path;
//! `status` is `ran`, `invalid` (the design failed validation) or `failed` (the run failed);
//! `objective` the spec's objective's value; then the kept outputs ([`OUTPUTS`]) as
//! `key [unit]` of the output table; the flags; and the validation or run error. Numbers are
//! written in Rust's shortest round-trip form; a field with a comma, a quote or a line break is
//! quoted (RFC 4180).

use crate::study::sweep::{OUTPUTS, Outcome, SweepRow};
use std::fmt::Write as _;

/// A CSV field: as is, or quoted with its quotes doubled when it needs it.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// The header line (with its line break) for a sweep over `paths`.
pub fn header(paths: &[String]) -> String {
    let mut h = String::from("index");
    for p in paths {
        let _ = write!(h, ",{}", field(p));
    }
    h.push_str(",status,objective");
    for o in OUTPUTS {
        let _ = write!(h, ",{} [{}]", o.key, o.unit);
    }
    h.push_str(",oscillating,passes,valid,error\n");
    h
}

/// Appends row `r` (with its line break).
pub fn write_row(out: &mut String, r: &SweepRow) {
    let _ = write!(out, "{}", r.index);
    for v in &r.values {
        let _ = write!(out, ",{v}");
    }
    match &r.outcome {
        Outcome::Ran(m) => {
            let _ = write!(out, ",ran,{}", m.objective);
            for v in m.values {
                let _ = write!(out, ",{v}");
            }
            let _ = writeln!(out, ",{},{},{},", m.oscillating, m.passes, m.valid);
        }
        Outcome::Invalid(e) | Outcome::Failed(e) => {
            let status = if matches!(r.outcome, Outcome::Invalid(_)) {
                "invalid"
            } else {
                "failed"
            };
            let _ = write!(out, ",{status},");
            for _ in OUTPUTS {
                out.push(',');
            }
            // Not run: no flags but `valid`, which is false; the error always quoted.
            let _ = writeln!(out, ",,,false,\"{}\"", e.replace('"', "\"\""));
        }
    }
}

/// The whole CSV of `rows` (in the order given) of a sweep over `paths`.
pub fn to_csv<'a>(paths: &[String], rows: impl IntoIterator<Item = &'a SweepRow>) -> String {
    let mut out = header(paths);
    for r in rows {
        write_row(&mut out, r);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::sweep::Metrics;

    #[test]
    fn every_line_has_the_header_s_columns() {
        let ran = SweepRow {
            index: 3,
            values: vec![1.5, 2.0],
            outcome: Outcome::Ran(Metrics {
                values: [1.0, 0.5, 12.0, 9000.0, 0.05, -1.0, 0.0],
                oscillating: false,
                passes: true,
                valid: true,
                objective: 1.0,
                score: 1.0,
            }),
        };
        let bad = SweepRow {
            index: 4,
            values: vec![1.5, 3.0],
            outcome: Outcome::Invalid("x: must be \"positive\", got -1".into()),
        };
        let paths = vec!["payload.mass_kg".to_owned(), "bags[a,b].x".to_owned()];
        let text = to_csv(&paths, [&ran, &bad]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "index,payload.mass_kg,\"bags[a,b].x\",status,objective,work_j [J],work_ratio [–],\
             peak_g [g],peak_pressure_pa [Pa],end_height_m [m],end_velocity_mps [m/s],\
             time_above_threshold_s [s],oscillating,passes,valid,error"
        );
        assert_eq!(
            lines[1],
            "3,1.5,2,ran,1,1,0.5,12,9000,0.05,-1,0,false,true,true,"
        );
        assert_eq!(
            lines[2],
            "4,1.5,3,invalid,,,,,,,,,,,false,\"x: must be \"\"positive\"\", got -1\""
        );
        // The quoted header field holds a comma: every line has the same number of fields.
        let fields = |l: &str| l.split(',').count();
        assert_eq!(fields(lines[1]), fields(lines[0]) - 1);
        assert_eq!(
            fields(lines[2]),
            fields(lines[1]) + 1,
            "its error holds a comma"
        );
    }
}
