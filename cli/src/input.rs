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
