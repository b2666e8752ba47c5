//! What `airbag-workbench` does before it opens its window: its command line (a design file,
//! `--help`, `--version`) and, when no window can be opened, a message that says why and
//! what to use instead, rather than the windowing library's error.

use std::ffi::OsString;
use std::path::PathBuf;

/// What the command line asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum Launch {
    /// Open the window, on this design file if one is given (else on the last session).
    Window(Option<PathBuf>),
    /// Print [`usage`] and exit.
    Help,
    /// Print the version and exit.
    Version,
    /// A command line that makes no sense: print this and [`usage`], exit 2.
    Wrong(String),
}

/// Reads the arguments after the program's name.
pub fn parse(args: impl IntoIterator<Item = OsString>) -> Launch {
    let mut design = None;
    let mut only_files = false;
    for arg in args {
        match arg.to_str() {
            Some("-h" | "--help") if !only_files => return Launch::Help,
            Some("-V" | "--version") if !only_files => return Launch::Version,
            Some("--") if !only_files => only_files = true,
            Some(flag) if flag.starts_with('-') && flag.len() > 1 && !only_files => {
                return Launch::Wrong(format!("unknown option {flag}"));
            }
            _ => {
                if design.is_some() {
                    return Launch::Wrong(format!(
                        "one design file at most (also given: {})",
                        PathBuf::from(arg).display()
                    ));
                }
                design = Some(PathBuf::from(arg));
            }
        }
    }
    Launch::Window(design)
}

/// The `--help` text.
pub fn usage() -> String {
    format!(
        "Airbag Workbench {} — interactive design of impact-attenuation airbags

Usage: airbag-workbench [DESIGN]

Opens the workbench window on DESIGN (a .ron or .json design file), or on the last session,
or on the default design the first time.

Options:
  -h, --help     Print this help
  -V, --version  Print the version

{}",
        env!("CARGO_PKG_VERSION"),
        ELSEWHERE
    )
}

/// Where the same work can be done without a desktop.
const ELSEWHERE: &str = "Without a desktop:
  airbag simulate DESIGN.ron   the same simulations, sweeps and studies on the command line
                               (`airbag --help`)
  app/web/build.sh             (in the source) builds the workbench for a web browser;
                               `airbag share DESIGN.ron` prints a link that opens a design
                               there
";

/// The display variables a desktop session sets on Linux and the BSDs (X11, Wayland).
const DISPLAY_VARIABLES: [&str; 3] = ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"];

/// Why no window can be opened before trying, if it is plain: on Linux and the BSDs, a session
/// without a desktop sets none of [`DISPLAY_VARIABLES`]. `var` reads the environment.
pub fn missing_display(var: impl Fn(&str) -> Option<OsString>) -> Option<String> {
    if !cfg!(all(
        unix,
        not(target_os = "macos"),
        not(target_os = "ios"),
        not(target_os = "android")
    )) {
        return None;
    }
    let set = DISPLAY_VARIABLES
        .iter()
        .any(|v| var(v).is_some_and(|x| !x.is_empty()));
    (!set).then(|| "no desktop display is set (neither DISPLAY nor WAYLAND_DISPLAY)".to_owned())
}

/// The message for a window that could not be opened, `reason` saying why.
pub fn no_window(reason: &str) -> String {
    format!(
        "airbag-workbench: cannot open the workbench window: {reason}.
The workbench is a desktop application: run it in an X11 or Wayland session (from a remote
machine: `ssh -X`; for a virtual display: `xvfb-run airbag-workbench`).

{ELSEWHERE}"
    )
}

/// Why the window did not open, from eframe's error, in a person's words: the windowing
/// library's error names a source file and line, which help no one starting the program.
pub fn start_error(e: &eframe::Error) -> String {
    match e {
        eframe::Error::WinitEventLoop(_) => {
            let detail = e.to_string();
            // "… os error at FILE:LINE: WHY": keep WHY.
            let why = detail
                .rsplit_once(": ")
                .map_or(detail.as_str(), |(_, why)| why);
            match std::env::var("DISPLAY") {
                Ok(d) if !d.is_empty() => {
                    format!("the desktop display {d} cannot be reached ({why})")
                }
                _ => format!("no desktop display can be reached ({why})"),
            }
        }
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(a: &[&str]) -> Launch {
        parse(a.iter().map(OsString::from))
    }

    #[test]
    fn the_command_line_opens_a_design_or_asks_for_help() {
        assert_eq!(args(&[]), Launch::Window(None));
        assert_eq!(
            args(&["presets/tl-stream.ron"]),
            Launch::Window(Some("presets/tl-stream.ron".into()))
        );
        for help in ["-h", "--help"] {
            assert_eq!(args(&[help]), Launch::Help);
            assert_eq!(args(&["a.ron", help]), Launch::Help);
        }
        assert_eq!(args(&["--version"]), Launch::Version);
        assert_eq!(args(&["-V"]), Launch::Version);
        assert!(matches!(args(&["--open"]), Launch::Wrong(m) if m.contains("--open")));
        assert!(matches!(args(&["a.ron", "b.ron"]), Launch::Wrong(m) if m.contains("b.ron")));
        // A file named like an option after `--`, and `-` (stdin is no design here: the
        // window says it cannot open it).
        assert_eq!(
            args(&["--", "--help"]),
            Launch::Window(Some("--help".into()))
        );
        assert_eq!(args(&["-"]), Launch::Window(Some("-".into())));
        let usage = usage();
        assert!(usage.contains("Usage: airbag-workbench [DESIGN]"));
        assert!(usage.contains("airbag simulate"));
    }

    #[test]
    fn no_display_says_so_and_points_elsewhere() {
        let none = |_: &str| None;
        let x11 = |v: &str| (v == "DISPLAY").then(|| OsString::from(":0"));
        let empty = |_: &str| Some(OsString::new());
        if cfg!(target_os = "linux") {
            let reason = missing_display(none).unwrap();
            assert!(reason.contains("DISPLAY"));
            assert!(missing_display(empty).is_some(), "empty is not set");
            assert_eq!(missing_display(x11), None);
            let text = no_window(&reason);
            for needed in ["X11 or Wayland", "airbag simulate", "app/web/build.sh"] {
                assert!(text.contains(needed), "{needed}: {text}");
            }
        }
    }
}
