//! `airbag params`: the parameter table; and `simulate --set PATH=VALUE`, which writes into a
//! design through the same table's paths.

use crate::failure::Failure;
use airbag_core::Design;
use airbag_core::document::catalog::{self, Scale};
use airbag_core::document::param::{ParamPath, Split, set};

/// Applies each `PATH=VALUE` to `design`, in order, every selected field getting the value.
/// A malformed argument, an unknown path, a path that selects nothing or a value that is not a
/// finite number is a usage error naming the argument.
pub fn apply_sets(design: &mut Design, sets: &[String]) -> Result<(), Failure> {
    for arg in sets {
        let bad = |why: String| Failure::usage(format!("--set {arg}: {why}"));
        let (path, value) = arg
            .split_once('=')
            .ok_or_else(|| bad("expected PATH=VALUE".into()))?;
        let (path, value) = (path.trim(), value.trim());
        let parsed = ParamPath::parse(path).map_err(|e| bad(e.to_string()))?;
        let v: f64 = value
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad(format!("`{value}` is not a finite number")))?;
        if set(design, &parsed, v, Split::Each) == 0 {
            if parsed.is_landing() && design.landing.is_none() {
                return Err(bad(format!(
                    "`{path}` is a parameter of the rigid-body landing model and this design \
                     has no `landing` section (it uses the vertical model); open a design with \
                     one, e.g. the preset tl-stream-drift.ron"
                )));
            }
            if path.starts_with("landing.canopy.")
                && design.landing.as_ref().is_some_and(|l| l.canopy.is_none())
            {
                return Err(bad(format!(
                    "`{path}` is a parameter of the canopy's pull after touch-down and this                      design's landing section has no `canopy` (add `canopy: Some(())` to it for                      the defaults, or open the preset tl-stream-canopy-drag.ron)"
                )));
            }
            return Err(bad(format!(
                "`{path}` selects no field of this design (no such bag or vent, or a field of \
                 another variant; `airbag params` lists the paths)"
            )));
        }
    }
    Ok(())
}

/// Prints the table: aligned text, or the Markdown of `docs/parameters.md`.
pub fn run(markdown: bool) -> Result<(), Failure> {
    if markdown {
        print!("{}", catalog::markdown());
        return Ok(());
    }
    for e in catalog::TABLE {
        let i = e.info();
        let scale = match i.scale {
            Scale::Linear => "",
            Scale::Logarithmic => " log",
            Scale::LogarithmicInteger => " log, whole",
        };
        let unit = if i.unit.is_empty() { "–" } else { &i.unit };
        let on =
            i.on.map_or(String::new(), |v| format!(", optional (on at {v})"));
        let when = if i.when.is_empty() {
            String::new()
        } else {
            format!(" [{}]", i.when)
        };
        println!(
            "{:<42} {:<22} {:<9} {:?} – {:?}{scale}{on}{when}",
            e.generic_path(),
            i.label,
            unit,
            i.min,
            i.max
        );
    }
    Ok(())
}
