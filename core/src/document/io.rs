//! Reading and writing designs as RON or JSON, with located errors and atomic saves.

use crate::document::design::Design;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A design file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Rusty Object Notation (`.ron`), the native format.
    Ron,
    /// JSON (`.json`).
    Json,
}

impl Format {
    /// The format for a path: `.json` is JSON, anything else RON.
    pub fn from_path(path: &Path) -> Self {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("json") => Format::Json,
            _ => Format::Ron,
        }
    }
}

/// A file that could not be parsed, located to line and column.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{}:{line}:{column}: {message}", source_name.as_deref().unwrap_or("<input>"))]
pub struct ParseError {
    /// The file (or `None` for text without a file).
    pub source_name: Option<String>,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong, naming the field where there is one.
    pub message: String,
}

/// Why a design could not be loaded.
#[derive(Debug, Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The text is not a valid design document.
    #[error(transparent)]
    Parse(#[from] ParseError),
}

/// Why a design could not be saved. The previous file, if any, is untouched.
#[derive(Debug, Error)]
#[error("cannot save {}: {source}", path.display())]
pub struct SaveError {
    /// The file.
    pub path: PathBuf,
    /// The cause.
    pub source: std::io::Error,
}

/// Parses any serde type from RON or JSON text; errors carry line and column.
pub fn parse<T: DeserializeOwned>(
    text: &str,
    format: Format,
    source_name: Option<&str>,
) -> Result<T, ParseError> {
    let source_name = source_name.map(str::to_owned);
    // A UTF-8 byte-order mark (Windows editors write one) is not part of the document.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(ParseError {
            source_name,
            line: 1,
            column: 1,
            message: "the file is empty: there is no document in it".into(),
        });
    }
    match format {
        Format::Ron => {
            ron::Options::default()
                .from_str(text)
                .map_err(|e: ron::error::SpannedError| {
                    let (line, column) = (e.span.start.line, e.span.start.col);
                    let mut message = e.code.to_string();
                    if at_end(text, line, column) {
                        message.push_str(" (at the end of the text: the file looks truncated)");
                    }
                    ParseError {
                        source_name,
                        line,
                        column,
                        message,
                    }
                })
        }
        Format::Json => serde_json::from_str(text).map_err(|e| ParseError {
            source_name,
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        }),
    }
}

/// Just the format version of a document, read before the rest so that a file from a newer
/// build is refused as such rather than for the fields this build does not know.
#[derive(serde::Deserialize)]
struct VersionProbe {
    #[serde(default)]
    format_version: u32,
}

/// True when 1-based `(line, column)` is at or past the last non-blank character of `text`.
fn at_end(text: &str, line: usize, column: usize) -> bool {
    let trimmed = text.trim_end();
    let last_line = trimmed.lines().count().max(1);
    let last_col = trimmed.lines().last().map_or(0, |l| l.chars().count());
    (line, column) >= (last_line, last_col)
}

/// Parses a design from text. A document whose `format_version` is newer than
/// [`crate::document::design::FORMAT_VERSION`] is refused with that reason.
pub fn parse_design(
    text: &str,
    format: Format,
    source_name: Option<&str>,
) -> Result<Design, ParseError> {
    if let Ok(VersionProbe { format_version: v }) = parse::<VersionProbe>(text, format, source_name)
        && v > crate::document::design::FORMAT_VERSION
    {
        return Err(ParseError {
            source_name: source_name.map(str::to_owned),
            line: 1,
            column: 1,
            message: format!(
                "format_version {v} is newer than this build reads ({}); open it with a newer airbag workbench",
                crate::document::design::FORMAT_VERSION
            ),
        });
    }
    parse(text, format, source_name)
}

/// Loads a design from a `.ron` or `.json` file (not validated: call [`Design::validate`]).
pub fn load_design(path: &Path) -> Result<Design, LoadError> {
    let text = read_text(path)?;
    Ok(parse_design(
        &text,
        Format::from_path(path),
        Some(&path.display().to_string()),
    )?)
}

/// Reads a text file. Bytes that are not UTF-8 (a binary file, or text in a legacy encoding)
/// are a [`ParseError`] located at the first bad byte, not an I/O error.
pub fn read_text(path: &Path) -> Result<String, LoadError> {
    let bytes = std::fs::read(path).map_err(|source| LoadError::Io {
        path: path.to_owned(),
        source,
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        // Safe: `good` is the valid UTF-8 prefix.
        let prefix = std::str::from_utf8(good).unwrap_or_default();
        let line = prefix.matches('\n').count() + 1;
        let column = prefix.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        LoadError::Parse(ParseError {
            source_name: Some(path.display().to_string()),
            line,
            column,
            message: format!(
                "not UTF-8 text (a binary file, or another text encoding?): invalid byte 0x{:02x} at byte offset {}",
                e.as_bytes()[good.len()],
                good.len()
            ),
        })
    })
}

/// Any serde value as text in the given format (pretty RON, or pretty JSON).
pub fn to_string<T: Serialize>(value: &T, format: Format) -> String {
    match format {
        Format::Ron => ron::ser::to_string_pretty(
            value,
            ron::ser::PrettyConfig::new()
                .struct_names(false)
                .indentor("    ")
                .depth_limit(12),
        )
        .expect("RON serialisation of plain data cannot fail"),
        Format::Json => serde_json::to_string_pretty(value)
            .expect("JSON serialisation of plain data cannot fail"),
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder is written,
/// flushed to disk and renamed over the target, so a failure at any point (a read-only
/// folder, a full disk, a folder that vanished) leaves the previous file byte-identical and
/// removes the temporary file. The error says which step failed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SaveError> {
    write_atomic_with(path, bytes, &mut RealFs)
}

/// The file-system steps of a save, replaceable so that tests can inject failures a test
/// running as root could not otherwise provoke (permission bits do not stop root).
pub(crate) trait SaveFs {
    /// Creates the temporary file; it must not exist yet.
    fn create(&mut self, tmp: &Path) -> std::io::Result<std::fs::File> {
        std::fs::File::create_new(tmp)
    }
    /// Writes the whole document.
    fn write(&mut self, f: &mut std::fs::File, bytes: &[u8]) -> std::io::Result<()> {
        f.write_all(bytes)
    }
    /// Flushes the file's data to the disk.
    fn sync(&mut self, f: &std::fs::File) -> std::io::Result<()> {
        f.sync_all()
    }
    /// Renames the temporary file over the target.
    fn rename(&mut self, tmp: &Path, path: &Path) -> std::io::Result<()> {
        std::fs::rename(tmp, path)
    }
}

/// The real file system.
pub(crate) struct RealFs;

impl SaveFs for RealFs {}

/// Distinguishes the temporary files of saves in one process (the pid alone collides when two
/// saves of the same file overlap, e.g. an autosave thread and a user's save).
static SAVE_COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// A fresh temporary-file name beside `path`: `.NAME.tmp-PID-N`.
fn temp_path(dir: &Path, name: &str) -> PathBuf {
    let n = SAVE_COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()))
}

/// [`write_atomic`] through the given file-system steps.
pub(crate) fn write_atomic_with(
    path: &Path,
    bytes: &[u8],
    fs: &mut impl SaveFs,
) -> Result<(), SaveError> {
    let err = |source| SaveError {
        path: path.to_owned(),
        source,
    };
    // Says which step failed, keeping the error kind for callers that match on it.
    let during = |what: String| {
        move |e: std::io::Error| std::io::Error::new(e.kind(), format!("{what}: {e}"))
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "design".into());
    // A stale temporary file of a crashed process with the same pid can hold a name: skip it.
    let (tmp, mut f) = {
        let mut attempt = 0;
        loop {
            let tmp = temp_path(&dir, &name);
            match fs.create(&tmp) {
                Ok(f) => break (tmp, f),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 16 => {
                    attempt += 1;
                }
                Err(e) => {
                    return Err(err(during(format!(
                        "cannot create a temporary file in {}",
                        dir.display()
                    ))(e)));
                }
            }
        }
    };
    let result = (|| {
        let shown = tmp.display().to_string();
        fs.write(&mut f, bytes)
            .map_err(during(format!("writing {shown}")))?;
        fs.sync(&f)
            .map_err(during(format!("flushing {shown} to disk")))?;
        // Closed before the rename (on wasm32, with no file system, the handle has no Drop).
        #[allow(clippy::drop_non_drop)]
        drop(f);
        fs.rename(&tmp, path)
            .map_err(during(format!("renaming {shown} over the file")))
    })();
    if let Err(e) = result {
        // Never leave the half-written temporary file behind.
        let _ = std::fs::remove_file(&tmp);
        return Err(err(e));
    }
    // Best effort: make the rename itself durable (a directory fsync; not on every platform).
    if let Ok(d) = std::fs::File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Saves a design as RON or JSON (by the path's extension), atomically.
pub fn save_design(path: &Path, design: &Design) -> Result<(), SaveError> {
    write_atomic(path, to_string(design, Format::from_path(path)).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_field_is_named_with_the_known_ones_and_located() {
        let e = parse_design(
            "(\n  name: \"x\",\n  colour: 3,\n)",
            Format::Ron,
            Some("a.ron"),
        )
        .unwrap_err();
        assert_eq!(e.line, 3, "{e}");
        assert!(e.message.contains("colour"), "{e}");
        assert!(e.message.contains("payload"), "{e}");
        assert!(e.to_string().starts_with("a.ron:3:"), "{e}");
    }

    #[test]
    fn omitted_fields_take_defaults() {
        let d = parse_design("(name: \"bare\")", Format::Ron, None).unwrap();
        assert_eq!(d.name, "bare");
        assert_eq!(d.payload, Design::default().payload);
    }

    #[test]
    fn ron_and_json_round_trip() {
        let d = Design::default();
        for f in [Format::Ron, Format::Json] {
            let back = parse_design(&to_string(&d, f), f, None).unwrap();
            assert_eq!(back, d);
        }
    }

    /// A fresh empty folder under the system temp dir.
    fn scratch(tag: &str) -> PathBuf {
        let n = SAVE_COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let d = std::env::temp_dir().join(format!("airbag-io-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// A folder with `design.ron` holding the previous version.
    fn with_previous(tag: &str) -> (PathBuf, PathBuf, Vec<u8>) {
        let dir = scratch(tag);
        let path = dir.join("design.ron");
        let before = to_string(&Design::default(), Format::Ron).into_bytes();
        std::fs::write(&path, &before).unwrap();
        (dir, path, before)
    }

    fn new_version() -> Vec<u8> {
        let d = Design {
            name: "edited for an hour".into(),
            ..Design::default()
        };
        to_string(&d, Format::Ron).into_bytes()
    }

    /// Writes half the document, then the disk is full.
    struct FullMidway;
    impl SaveFs for FullMidway {
        fn write(&mut self, f: &mut std::fs::File, bytes: &[u8]) -> std::io::Result<()> {
            f.write_all(&bytes[..bytes.len() / 2])?;
            Err(std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                "no space left on device (injected)",
            ))
        }
    }

    /// Opens `/dev/full` as the temporary file: the kernel's own ENOSPC on write or flush.
    struct DevFull;
    impl SaveFs for DevFull {
        fn create(&mut self, _tmp: &Path) -> std::io::Result<std::fs::File> {
            std::fs::OpenOptions::new().write(true).open("/dev/full")
        }
    }

    /// The folder refuses new files, as a read-only folder does for a non-root user.
    struct ReadOnlyFolder;
    impl SaveFs for ReadOnlyFolder {
        fn create(&mut self, _tmp: &Path) -> std::io::Result<std::fs::File> {
            Err(std::io::Error::new(
                std::io::ErrorKind::PermissionDenied,
                "permission denied (injected read-only folder)",
            ))
        }
    }

    /// The rename fails after the temporary file was written and flushed.
    struct RenameFails;
    impl SaveFs for RenameFails {
        fn rename(&mut self, _tmp: &Path, _path: &Path) -> std::io::Result<()> {
            Err(std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "the folder vanished (injected)",
            ))
        }
    }

    fn assert_failed_cleanly(
        r: Result<(), SaveError>,
        dir: &Path,
        path: &Path,
        before: &[u8],
        words: &str,
    ) {
        let e = r.expect_err("the save must fail");
        let msg = e.to_string();
        assert!(msg.contains(&path.display().to_string()), "{msg}");
        assert!(msg.contains(words), "{msg}");
        assert_eq!(
            std::fs::read(path).unwrap(),
            before,
            "previous file changed"
        );
        assert_eq!(
            names(dir),
            vec!["design.ron".to_owned()],
            "temporary file left"
        );
    }

    #[test]
    fn a_write_failure_midway_leaves_the_previous_file_and_no_temporary() {
        let (dir, path, before) = with_previous("midway");
        let r = write_atomic_with(&path, &new_version(), &mut FullMidway);
        assert_failed_cleanly(r, &dir, &path, &before, "writing");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_full_disk_leaves_the_previous_file() {
        if !Path::new("/dev/full").exists() {
            return;
        }
        let (dir, path, before) = with_previous("devfull");
        let r = write_atomic_with(&path, &new_version(), &mut DevFull);
        let e = r.as_ref().expect_err("/dev/full accepts nothing");
        assert_eq!(e.source.kind(), std::io::ErrorKind::StorageFull, "{e}");
        assert_failed_cleanly(r, &dir, &path, &before, "");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_rename_leaves_the_previous_file_and_no_temporary() {
        let (dir, path, before) = with_previous("rename");
        let r = write_atomic_with(&path, &new_version(), &mut RenameFails);
        assert_failed_cleanly(r, &dir, &path, &before, "renaming");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_read_only_folder_gives_a_clear_error_and_keeps_the_file() {
        use std::os::unix::fs::PermissionsExt;
        let (dir, path, before) = with_previous("readonly");
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).unwrap();
        // Root (as in CI) ignores permission bits: then the refusal is injected instead.
        let probe = dir.join("probe");
        let privileged = std::fs::write(&probe, b"").is_ok();
        let _ = std::fs::remove_file(&probe);
        let r = if privileged {
            write_atomic_with(&path, &new_version(), &mut ReadOnlyFolder)
        } else {
            write_atomic(&path, &new_version())
        };
        let kind = r.as_ref().err().map(|e| e.source.kind());
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
        assert_eq!(kind, Some(std::io::ErrorKind::PermissionDenied));
        assert_failed_cleanly(r, &dir, &path, &before, "cannot create a temporary file");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn saving_into_a_vanished_folder_is_a_clear_error() {
        let dir = scratch("vanished");
        let path = dir.join("design.ron");
        std::fs::remove_dir_all(&dir).unwrap();
        let e = save_design(&path, &Design::default()).unwrap_err();
        assert_eq!(e.source.kind(), std::io::ErrorKind::NotFound, "{e}");
        assert!(e.to_string().contains("design.ron"), "{e}");
        assert!(!dir.exists());
    }

    #[test]
    fn saving_over_a_file_that_vanished_recreates_it() {
        let (dir, path, _) = with_previous("gone");
        std::fs::remove_file(&path).unwrap();
        write_atomic(&path, &new_version()).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), new_version());
        assert_eq!(names(&dir), vec!["design.ron".to_owned()]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn temporary_names_never_repeat_in_one_process() {
        let dir = Path::new("/x");
        let a = temp_path(dir, "d.ron");
        let b = temp_path(dir, "d.ron");
        assert_ne!(a, b);
        assert!(
            a.to_string_lossy()
                .contains(&std::process::id().to_string())
        );
    }

    #[test]
    fn concurrent_saves_of_one_file_never_mix_or_leave_temporaries() {
        let (dir, path, _) = with_previous("concurrent");
        let texts: Vec<Vec<u8>> = (0..8)
            .map(|k| {
                let d = Design {
                    name: format!("version {k}"),
                    ..Design::default()
                };
                to_string(&d, Format::Ron).into_bytes()
            })
            .collect();
        std::thread::scope(|s| {
            for t in &texts {
                let path = &path;
                s.spawn(move || {
                    for _ in 0..5 {
                        write_atomic(path, t).unwrap();
                    }
                });
            }
        });
        let after = std::fs::read(&path).unwrap();
        assert!(texts.contains(&after), "the file is a mix of saves");
        assert_eq!(names(&dir), vec!["design.ron".to_owned()]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The first temporary name is taken (a stale file of a crashed process with this pid).
    struct FirstNameTaken(Vec<PathBuf>);
    impl SaveFs for FirstNameTaken {
        fn create(&mut self, tmp: &Path) -> std::io::Result<std::fs::File> {
            self.0.push(tmp.to_owned());
            if self.0.len() == 1 {
                return Err(std::io::ErrorKind::AlreadyExists.into());
            }
            std::fs::File::create_new(tmp)
        }
    }

    #[test]
    fn a_taken_temporary_name_is_skipped() {
        let (dir, path, _) = with_previous("stale");
        let mut fs = FirstNameTaken(Vec::new());
        write_atomic_with(&path, &new_version(), &mut fs).unwrap();
        assert_eq!(fs.0.len(), 2);
        assert_ne!(fs.0[0], fs.0[1]);
        assert_eq!(std::fs::read(&path).unwrap(), new_version());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_byte_order_mark_is_accepted_and_an_empty_text_refused() {
        let d = parse_design("\u{feff}(name: \"bom\")", Format::Ron, None).unwrap();
        assert_eq!(d.name, "bom");
        let d = parse_design("\u{feff}{\"name\": \"bom\"}", Format::Json, None).unwrap();
        assert_eq!(d.name, "bom");
        for f in [Format::Ron, Format::Json] {
            let e = parse_design(" \n\t\n", f, None).unwrap_err();
            assert!(e.message.contains("empty"), "{e}");
        }
    }

    #[test]
    fn a_binary_file_is_a_located_parse_error() {
        let dir = scratch("binary");
        let path = dir.join("b.ron");
        std::fs::write(&path, b"(name: \"x\",\n  bags: \xff\xfe)").unwrap();
        match load_design(&path) {
            Err(LoadError::Parse(e)) => {
                assert_eq!((e.line, e.column), (2, 9), "{e}");
                assert!(
                    e.message.contains("not UTF-8") && e.message.contains("0xff"),
                    "{e}"
                );
            }
            other => panic!("{other:?}"),
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn json_errors_are_located() {
        let e = parse_design("{\n \"name\": 3\n}", Format::Json, None).unwrap_err();
        assert_eq!(e.line, 2);
    }
}
