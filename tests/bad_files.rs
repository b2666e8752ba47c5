//! The broken designs in `tests/fixtures/bad/` each give their expected error.

use airbag_core::document::io::{self, LoadError};
use airbag_integration_tests::{Expectation, corpus, fixtures};
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Deserialize)]
enum Kind {
    Parse,
    Invalid,
}

#[derive(Debug, Deserialize)]
struct Expected {
    file: String,
    kind: Kind,
    fragment: String,
    line: Option<usize>,
    path: Option<String>,
}

impl Expectation for Expected {
    fn file(&self) -> &str {
        &self.file
    }
}

#[test]
fn every_bad_file_gives_its_expected_error() {
    let (dir, expected) = corpus::<Expected>("bad-expected.ron", "bad");
    assert!(
        expected.len() >= 30,
        "the corpus shrank to {}",
        expected.len()
    );
    let mut failures = Vec::new();
    for e in &expected {
        if let Err(msg) = check(&dir, e) {
            failures.push(msg);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn check(dir: &Path, e: &Expected) -> Result<(), String> {
    let fail = |m: String| Err(format!("{}: {m}", e.file));
    {
        let path = dir.join(&e.file);
        match (&e.kind, io::load_design(&path)) {
            (Kind::Parse, Err(LoadError::Parse(p))) => {
                if !p.message.contains(&e.fragment) {
                    return fail(format!("message lacks {:?}: {p}", e.fragment));
                }
                if e.line.is_some_and(|l| l != p.line) {
                    return fail(format!("expected line {:?}: {p}", e.line));
                }
                if !p.to_string().contains(&e.file) {
                    return fail(format!("error must name the file: {p}"));
                }
            }
            (Kind::Invalid, Ok(design)) => {
                let Err(problems) = design.validate() else {
                    return fail("validated".into());
                };
                let want = e.path.as_deref().unwrap_or_default();
                let Some(p) = problems.at(want) else {
                    return fail(format!("no problem at {want}: {problems}"));
                };
                if !p.message.contains(&e.fragment) {
                    return fail(format!("message lacks {:?}: {p}", e.fragment));
                }
                // And simulating it is refused, never a panic.
                if airbag_core::simulate(&design).is_ok() {
                    return fail("simulated".into());
                }
            }
            (kind, other) => return fail(format!("expected {kind:?}, got {other:?}")),
        }
    }
    Ok(())
}

#[test]
fn a_byte_order_mark_is_accepted() {
    // Saved by a Windows editor: the BOM is skipped, and only the mass is wrong.
    let d = io::load_design(&fixtures().join("bad/utf8-bom-negative-mass.ron")).unwrap();
    assert_eq!(d.name, "saved by Notepad");
    let problems = d.validate().unwrap_err();
    assert_eq!(problems.0.len(), 1, "{problems}");
}
