//! The repository speaks to its readers (CONTRIBUTING.md, "Where a test goes"):
//!
//! - the docs, presets, reference cases and sources carry no tracker numbers, no pointer to the
//!   paper notes outside the repository and, in docs and data, no machine paths; the guides
//!   carry no "what changed on this step" narration;
//! - README.md is a guide of at most [`README_MAX_LINES`] lines;
//! - every relative link (and its `#anchor`) in the guides resolves;
//! - every section a comment, description or guide cites as `docs/model.md, 'Shape laws'`
//!   (or `README, "Architecture"`) is a heading of that file.
//!
//! The forbidden words are assembled at run time so that this file does not match itself.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// Longest README.md allowed (lines): a guide, with detail in `docs/`.
const README_MAX_LINES: usize = 300;

/// The workspace root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Folders that hold no text of the repository's own (build output, test inputs, fuzz data).
const SKIP_DIRS: &[&str] = &[
    ".git",
    "target",
    "fixtures",
    "corpus",
    "artifacts",
    "node_modules",
];

/// Every text file of the repository the checks read: docs, data, sources and scripts.
fn text_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path.is_dir() {
            if !SKIP_DIRS.contains(&name.as_str()) && (name == ".ci" || !name.starts_with('.')) {
                text_files(&path, out);
            }
        } else {
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            let script = path
                .parent()
                .and_then(Path::file_name)
                .is_some_and(|n| n == ".ci");
            if script || ["md", "rs", "ron", "toml", "sh", "py", "html"].contains(&ext) {
                out.push(path);
            }
        }
    }
}

/// `(file relative to the root, its text)` for every text file.
fn corpus() -> Vec<(String, String)> {
    let root = root();
    let mut files = Vec::new();
    text_files(&root, &mut files);
    files.sort();
    files
        .into_iter()
        .filter_map(|p| {
            let text = fs::read_to_string(&p).ok()?;
            let rel = p
                .strip_prefix(&root)
                .ok()?
                .to_string_lossy()
                .replace('\\', "/");
            Some((rel, text))
        })
        .collect()
}

/// 1-based line of byte offset `at` in `text`.
fn line_of(text: &str, at: usize) -> usize {
    text[..at].matches('\n').count() + 1
}

/// Places where the tracker's word (assembled below) is followed by a number: in any case,
/// plural or not, after spaces or a `#`, as a whole word.
fn tracker_numbers(text: &str) -> Vec<usize> {
    let word = ["iss", "ue"].concat();
    let lower = text.to_lowercase();
    let bytes = lower.as_bytes();
    let mut found = Vec::new();
    let mut from = 0;
    while let Some(i) = lower[from..].find(&word) {
        let at = from + i;
        from = at + word.len();
        if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_') {
            continue;
        }
        let mut j = at + word.len();
        if bytes.get(j) == Some(&b's') {
            j += 1;
        }
        let mut gap = false;
        while bytes.get(j).is_some_and(|b| *b == b' ' || *b == b'#') {
            j += 1;
            gap = true;
        }
        if gap && bytes.get(j).is_some_and(u8::is_ascii_digit) {
            found.push(at);
        }
    }
    found
}

#[test]
fn the_tracker_finder_finds_what_it_should() {
    let word = ["Iss", "ue"].concat();
    let hits = |s: String| tracker_numbers(&s).len();
    assert_eq!(hits(format!("({} 11/15)", word)), 1);
    assert_eq!(hits(format!("{}s 11 and 15", word.to_lowercase())), 1);
    assert_eq!(hits(format!("{} #3", word)), 1);
    assert_eq!(hits(format!("t{} 3, {}s with 3 parts", word, word)), 0);
}

#[test]
fn no_tracker_numbers_or_outside_pointers_anywhere() {
    let notes = ["shared", "/paper"].concat();
    let notes_file = ["NOTES", ".md"].concat();
    let machine = [
        ["/wo", "rk/"].concat(),
        ["/ho", "me/"].concat(),
        ["/tm", "p/"].concat(),
    ];
    let narration = [
        ["this ", "stop"].concat(),
        ["last ", "stop"].concat(),
        ["stops ", "ago"].concat(),
        ["a stop ", "ago"].concat(),
    ];
    let mut problems = Vec::new();
    for (file, text) in corpus() {
        for at in tracker_numbers(&text) {
            problems.push(format!("{file}:{}: a tracker number", line_of(&text, at)));
        }
        for needle in [&notes, &notes_file] {
            for (at, _) in text.match_indices(needle.as_str()) {
                problems.push(format!(
                    "{file}:{}: `{needle}` is outside the repository (cite docs/model.md)",
                    line_of(&text, at)
                ));
            }
        }
        if file.ends_with(".md") || file.ends_with(".ron") {
            for needle in &machine {
                for (at, _) in text.match_indices(needle.as_str()) {
                    problems.push(format!(
                        "{file}:{}: a machine path `{needle}`",
                        line_of(&text, at)
                    ));
                }
            }
        }
        if file.ends_with(".md") {
            let lower = text.to_lowercase();
            for needle in &narration {
                for (at, _) in lower.match_indices(needle.as_str()) {
                    problems.push(format!(
                        "{file}:{}: \"{needle}\" narrates history (git keeps it)",
                        line_of(&text, at)
                    ));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_readme_is_a_guide() {
    let text = fs::read_to_string(root().join("README.md")).unwrap();
    let lines = text.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines; at most {README_MAX_LINES}: move detail to docs/"
    );
}

/// The text of a Markdown file outside fenced code blocks, with inline code blanked (so that
/// code is never read as a link or a heading), line for line.
fn prose(md: &str) -> String {
    let mut out = String::with_capacity(md.len());
    let mut fenced = false;
    for line in md.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            out.push('\n');
            continue;
        }
        if fenced {
            out.push('\n');
            continue;
        }
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
                out.push(' ');
            } else {
                out.push(if in_code { ' ' } else { c });
            }
        }
        out.push('\n');
    }
    out
}

/// A Markdown file's headings, as written (without the `#`s).
fn headings(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut fenced = false;
    for line in md.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced && line.starts_with('#') {
            let text = line.trim_start_matches('#');
            if text.starts_with(' ') {
                out.push(text.trim().trim_end_matches('#').trim().to_owned());
            }
        }
    }
    out
}

/// GitHub's anchor for a heading: lower case, letters, digits, `-` and `_` kept, spaces to
/// `-`, everything else dropped; a repeated anchor gets `-1`, `-2`, ….
fn anchors(md: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    for h in headings(md) {
        let base: String = h
            .to_lowercase()
            .chars()
            .filter_map(|c| match c {
                ' ' => Some('-'),
                c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
                _ => None,
            })
            .collect();
        let mut slug = base.clone();
        let mut k = 1;
        while seen.contains(&slug) {
            slug = format!("{base}-{k}");
            k += 1;
        }
        seen.insert(slug);
    }
    seen
}

/// The guides whose links must resolve.
fn guides() -> Vec<PathBuf> {
    let root = root();
    let mut out: Vec<PathBuf> = [
        "README.md",
        "CONTRIBUTING.md",
        "CHANGELOG.md",
        "app/README.md",
        "reference/README.md",
        "fuzz/README.md",
    ]
    .iter()
    .map(|f| root.join(f))
    .filter(|p| p.exists())
    .collect();
    let mut docs: Vec<PathBuf> = fs::read_dir(root.join("docs"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    out.extend(docs);
    out
}

#[test]
fn every_relative_link_resolves() {
    let root = root();
    let mut problems = Vec::new();
    let mut checked = 0;
    for guide in guides() {
        let text = fs::read_to_string(&guide).unwrap();
        let body = prose(&text);
        let rel = guide.strip_prefix(&root).unwrap().display().to_string();
        for (at, _) in body.match_indices("](") {
            let rest = &body[at + 2..];
            let Some(end) = rest.find(')') else { continue };
            let target = rest[..end].trim();
            let target = target.split_whitespace().next().unwrap_or("");
            if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            let line = line_of(&body, at);
            let (path, anchor) = target.split_once('#').unwrap_or((target, ""));
            let file = if path.is_empty() {
                guide.clone()
            } else {
                guide.parent().unwrap().join(path)
            };
            if !file.exists() {
                problems.push(format!("{rel}:{line}: `{target}`: no such file"));
                continue;
            }
            if !anchor.is_empty() {
                if file.extension().is_some_and(|e| e == "md") {
                    let target_md = fs::read_to_string(&file).unwrap();
                    if !anchors(&target_md).contains(anchor) {
                        problems.push(format!("{rel}:{line}: `{target}`: no such heading"));
                    }
                } else {
                    problems.push(format!(
                        "{rel}:{line}: `{target}`: an anchor into a non-Markdown file"
                    ));
                }
            }
        }
    }
    assert!(
        checked > 50,
        "only {checked} links found: is the parser broken?"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Every `FILE, 'Section'` citation in `text`, with FILE `docs/NAME.md` or `README`
/// (optionally in backticks, the quotes single or double, escaped or not): `(offset, file,
/// section)`.
fn citations(text: &str) -> Vec<(usize, String, String)> {
    let mut out = Vec::new();
    for prefix in ["docs/", "README"] {
        for (at, _) in text.match_indices(prefix) {
            let rest = &text[at..];
            let file_len = if prefix == "README" {
                if rest.starts_with("README.md") { 9 } else { 6 }
            } else {
                match rest.find(".md") {
                    Some(i)
                        if rest[5..i]
                            .chars()
                            .all(|c| c.is_ascii_lowercase() || c == '-') =>
                    {
                        i + 3
                    }
                    _ => continue,
                }
            };
            let file = if prefix == "README" {
                "README.md".to_owned()
            } else {
                rest[..file_len].to_owned()
            };
            let mut tail = &rest[file_len..];
            tail = tail.strip_prefix('`').unwrap_or(tail);
            let Some(tail) = tail.strip_prefix(", ") else {
                continue;
            };
            let tail = tail.strip_prefix('\\').unwrap_or(tail);
            let Some(quote) = tail.chars().next().filter(|c| *c == '\'' || *c == '"') else {
                continue;
            };
            let inner = &tail[1..];
            let Some(end) = inner.find(quote) else {
                continue;
            };
            let section = inner[..end].trim_end_matches('\\').to_owned();
            if section.is_empty() || section.contains('\n') {
                continue;
            }
            out.push((at, file, section));
        }
    }
    out
}

#[test]
fn the_citation_finder_reads_both_quotes() {
    let found = citations(
        "(docs/model.md, 'Shape laws'); `docs/model.md`, \"Vents\"; README, \"Architecture\"; \
         docs/validation.md, \\\"Hinged lid\\\"; README.md and docs/ alone",
    );
    let sections: Vec<&str> = found.iter().map(|(_, _, s)| s.as_str()).collect();
    assert_eq!(
        sections,
        ["Shape laws", "Vents", "Hinged lid", "Architecture"]
    );
}

#[test]
fn every_cited_section_exists() {
    let root = root();
    let mut problems = Vec::new();
    let mut checked = 0;
    for (file, text) in corpus() {
        for (at, cited, section) in citations(&text) {
            checked += 1;
            let Ok(target) = fs::read_to_string(root.join(&cited)) else {
                problems.push(format!(
                    "{file}:{}: cites {cited}, which does not exist",
                    line_of(&text, at)
                ));
                continue;
            };
            if !headings(&target).contains(&section) {
                problems.push(format!(
                    "{file}:{}: cites {cited}, '{section}', which is not a heading there",
                    line_of(&text, at)
                ));
            }
        }
    }
    assert!(
        checked > 20,
        "only {checked} citations found: is the finder broken?"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
