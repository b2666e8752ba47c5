//! The broken sweep specs in `tests/fixtures/bad-sweeps/` each give their expected error, and
//! none panics.

use airbag_core::document::io::{self, Format};
use airbag_core::study::sweep::{Grid, SweepSpec};
use airbag_integration_tests::{Expectation, corpus};
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Deserialize)]
enum Kind {
    Parse,
    NoDesign,
    Design,
    Grid,
}

#[derive(Debug, Deserialize)]
struct Expected {
    file: String,
    kind: Kind,
    fragment: String,
    line: Option<usize>,
}

impl Expectation for Expected {
    fn file(&self) -> &str {
        &self.file
    }
}

#[test]
fn every_bad_sweep_gives_its_expected_error() {
    let (dir, expected) = corpus::<Expected>("bad-sweeps-expected.ron", "bad-sweeps");
    let failures: Vec<String> = expected
        .iter()
        .filter_map(|e| check(&dir, e).err().map(|m| format!("{}: {m}", e.file)))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// What went wrong with one spec, as (kind, message, line).
fn outcome(dir: &Path, file: &str) -> (&'static str, String, Option<usize>) {
    let path = dir.join(file);
    let text = match io::read_text(&path) {
        Ok(t) => t,
        Err(e) => return ("Io", e.to_string(), None),
    };
    let name = path.display().to_string();
    let spec: SweepSpec = match io::parse(&text, Format::from_path(&path), Some(&name)) {
        Ok(s) => s,
        Err(e) => {
            let line = e.line;
            return ("Parse", e.to_string(), Some(line));
        }
    };
    let Some(rel) = &spec.design else {
        return ("NoDesign", String::new(), None);
    };
    let base = match io::load_design(&dir.join(rel)) {
        Ok(d) => d,
        Err(e) => return ("Design", e.to_string(), None),
    };
    if let Err(p) = base.validate() {
        return ("Design", p.to_string(), None);
    }
    match Grid::new(&base, &spec) {
        Err(e) => ("Grid", e.to_string(), None),
        Ok(g) => ("Ran", format!("a grid of {} points", g.len()), None),
    }
}

fn check(dir: &Path, e: &Expected) -> Result<(), String> {
    let (kind, message, line) = outcome(dir, &e.file);
    if kind != format!("{:?}", e.kind) {
        return Err(format!("expected {:?}, got {kind}: {message}", e.kind));
    }
    if !message.contains(&e.fragment) {
        return Err(format!("message lacks {:?}: {message}", e.fragment));
    }
    if e.line.is_some() && e.line != line {
        return Err(format!(
            "expected line {:?}, got {line:?}: {message}",
            e.line
        ));
    }
    if matches!(e.kind, Kind::Parse) && !message.contains(&e.file) {
        return Err(format!("a parse error must name the file: {message}"));
    }
    Ok(())
}
