//! Reading a design given on the command line.

use crate::failure::Failure;
use airbag_core::Design;
use airbag_core::document::io::{self, Format, LoadError};
use std::io::Read;
use std::path::Path;

/// Reads a design from a file (format by extension) or RON from stdin (`-`).
pub fn read_design(file: &str) -> Result<Design, Failure> {
    let parsed = if file == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .map_err(|e| Failure::usage(format!("cannot read stdin: {e}")))?;
        io::parse_design(&text, Format::Ron, Some("<stdin>")).map_err(LoadError::from)
    } else {
        io::load_design(Path::new(file))
    };
    parsed.map_err(|e| Failure::usage(e.to_string()))
}

/// Reads and validates the base design a sidecar spec (a sweep or a dispersion study) names,
/// relative to the spec file; `what` names the spec in the error ("sweep", "study").
pub fn read_base_design(
    spec_file: &Path,
    design: Option<&str>,
    what: &str,
) -> Result<Design, Failure> {
    let Some(design) = design else {
        return Err(Failure::usage(format!(
            "{}: the {what} names no base design (design: Some(\"file.ron\"))",
            spec_file.display()
        )));
    };
    let path = spec_file.parent().unwrap_or(Path::new(".")).join(design);
    let base = read_design(&path.display().to_string())?;
    if let Err(p) = base.validate() {
        return Err(Failure::invalid(
            p.0.iter()
                .map(|p| format!("{}: {p}", path.display()))
                .collect(),
        ));
    }
    Ok(base)
}
