//! Workspace integration tests live in `tests/*.rs` beside this file; this library holds what
//! several of them share.

use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

/// `tests/fixtures/`.
pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures")
}

/// One expectation of a corpus of broken files: the file it is about.
pub trait Expectation: DeserializeOwned {
    /// The file name inside the corpus folder.
    fn file(&self) -> &str;
}

/// Reads `fixtures/EXPECTED` (a RON list) and checks that it names every file of
/// `fixtures/DIR` exactly once, so a file cannot be added without its expectation.
pub fn corpus<E: Expectation>(expected: &str, dir: &str) -> (PathBuf, Vec<E>) {
    let text = std::fs::read_to_string(fixtures().join(expected)).unwrap();
    let expectations: Vec<E> = ron::from_str(&text).unwrap();
    let dir = fixtures().join(dir);
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = expectations.iter().map(|e| e.file().to_owned()).collect();
    listed.sort();
    assert_eq!(
        on_disk,
        listed,
        "every file in {} needs one expectation in {expected}",
        dir.display()
    );
    (dir, expectations)
}
