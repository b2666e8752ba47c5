//! The layers of `core/src` and `app/src` import one way, down (README, "Architecture").
//!
//! Each top-level folder of a crate's `src` is a layer; a `crate::LAYER` reference in a file of
//! another layer (outside its `#[cfg(test)]` part, doc links included)
//! must go to a layer below it. Layers on the same level do not use each
//! other.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// `(layer, level)`: a layer may use layers of a lower level only.
const CORE: &[(&str, u32)] = &[
    ("physics", 0),
    ("solver", 0),
    ("document", 1),
    ("run", 2),
    ("sizing", 3),
    ("study", 3),
    ("validation", 3),
];

/// The app's layers; the shell (`app.rs`, `menu.rs`, ... at the root) sits above them all.
const APP: &[(&str, u32)] = &[("state", 0), ("widgets", 1), ("tools", 2)];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The `crate::NAME` roots a source text refers to before its tests.
fn references(src: &str) -> BTreeSet<String> {
    let code = src.split("#[cfg(test)]").next().unwrap_or("");
    let mut found = BTreeSet::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        let before = rest[..i].chars().next_back();
        rest = &rest[i + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        if rest.starts_with('{') {
            // `use crate::{a::x, b::y}`: every root in the group.
            let group = &rest[1..rest.find('}').unwrap_or(rest.len())];
            for item in group.split(',') {
                let name: String = item
                    .trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !name.is_empty() {
                    found.insert(name);
                }
            }
        } else {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            found.insert(name);
        }
    }
    found
}

/// Every reference that goes sideways or up: `(file, layer it uses)`.
fn violations(src_dir: &Path, layers: &[(&str, u32)], shell_level: Option<u32>) -> Vec<String> {
    let level: BTreeMap<&str, u32> = layers.iter().copied().collect();
    let mut files = Vec::new();
    rust_files(src_dir, &mut files);
    let mut bad = Vec::new();
    for file in files {
        let rel = file.strip_prefix(src_dir).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let own = match level.get(top.as_ref()) {
            Some(&l) => l,
            // A file at the root: `lib.rs` and the app's shell may use every layer.
            None => match shell_level {
                Some(l) => l,
                None => continue,
            },
        };
        let own_layer = top.trim_end_matches(".rs");
        let src = fs::read_to_string(&file).unwrap();
        for name in references(&src) {
            if name == own_layer {
                continue;
            }
            if let Some(&l) = level.get(name.as_str())
                && l >= own
            {
                bad.push(format!("{} uses crate::{name}", rel.display()));
            }
        }
    }
    bad
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn core_layers_import_one_way_down() {
    let bad = violations(&root().join("core/src"), CORE, None);
    assert!(
        bad.is_empty(),
        "imports against the layers:\n{}",
        bad.join("\n")
    );
}

#[test]
fn app_layers_import_one_way_down() {
    let bad = violations(&root().join("app/src"), APP, Some(u32::MAX));
    assert!(
        bad.is_empty(),
        "imports against the layers:\n{}",
        bad.join("\n")
    );
}

#[test]
fn every_folder_is_a_known_layer() {
    // A new folder must be given its place in the table above (and in the README).
    for (src, layers) in [("core/src", CORE), ("app/src", APP)] {
        for entry in fs::read_dir(root().join(src)).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                let name = path.file_name().unwrap().to_string_lossy().into_owned();
                assert!(
                    layers.iter().any(|(l, _)| *l == name),
                    "{src}/{name} is not in the layer table of tests/layers.rs"
                );
            }
        }
    }
}

#[test]
fn the_check_catches_an_upward_import() {
    // The checker itself: a physics file naming the run layer is a violation.
    let dir = std::env::temp_dir().join(format!("airbag-layers-{}", std::process::id()));
    fs::create_dir_all(dir.join("physics")).unwrap();
    fs::create_dir_all(dir.join("run")).unwrap();
    fs::write(
        dir.join("physics/gas.rs"),
        "use crate::run::simulation::Run;\n",
    )
    .unwrap();
    fs::write(
        dir.join("run/model.rs"),
        "use crate::{physics::gas, solver::x};\n",
    )
    .unwrap();
    let bad = violations(&dir, CORE, None);
    fs::remove_dir_all(&dir).unwrap();
    assert_eq!(
        bad,
        vec![format!(
            "{} uses crate::run",
            Path::new("physics/gas.rs").display()
        )]
    );
}
