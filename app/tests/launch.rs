//! `airbag-workbench` started from a terminal: its help, and what it says when there is no
//! desktop to open its window on (a plain message and a non-zero exit, no panic).

use std::process::{Command, Output};

fn workbench(args: &[&str], env: &[(&str, Option<&str>)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_airbag-workbench"));
    cmd.args(args);
    // No session of the test machine's user is read or written.
    let home = std::env::temp_dir().join(format!("airbag-launch-{}", std::process::id()));
    cmd.env("HOME", &home)
        .env("XDG_DATA_HOME", home.join("data"));
    for (k, v) in env {
        match v {
            Some(v) => cmd.env(k, v),
            None => cmd.env_remove(k),
        };
    }
    cmd.output().unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn help_and_version_print_and_exit() {
    for flag in ["--help", "-h"] {
        let out = workbench(&[flag], &[]);
        assert!(out.status.success());
        let stdout = text(&out.stdout);
        assert!(
            stdout.contains("Usage: airbag-workbench [DESIGN]"),
            "{stdout}"
        );
        assert!(stdout.contains("airbag simulate"), "{stdout}");
        assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
    }
    let out = workbench(&["--version"], &[]);
    assert!(out.status.success());
    assert_eq!(
        text(&out.stdout).trim(),
        format!("airbag-workbench {}", env!("CARGO_PKG_VERSION"))
    );
    let out = workbench(&["--colour"], &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("unknown option --colour"));
}

/// The message of a start without a window: why, what to do, what to use instead; no panic,
/// no backtrace, no windowing library's source file.
fn assert_says_a_desktop_is_needed(out: &Output, why: &str) {
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    for said in [why, "X11 or Wayland", "airbag simulate", "app/web/build.sh"] {
        assert!(stderr.contains(said), "{said}: {stderr}");
    }
    for unsaid in ["panicked", "backtrace", "OsError", ".rs:"] {
        assert!(!stderr.contains(unsaid), "{unsaid}: {stderr}");
    }
}

#[cfg(target_os = "linux")]
#[test]
fn without_a_display_it_says_a_desktop_is_needed() {
    let unset = [
        ("DISPLAY", None),
        ("WAYLAND_DISPLAY", None),
        ("WAYLAND_SOCKET", None),
    ];
    let out = workbench(&[], &unset);
    assert_says_a_desktop_is_needed(&out, "no desktop display is set");
    // A display that is set but not there (a closed SSH tunnel).
    let gone = [
        ("DISPLAY", Some(":1999")),
        ("WAYLAND_DISPLAY", None),
        ("WAYLAND_SOCKET", None),
    ];
    let out = workbench(&["presets/tl-stream.ron"], &gone);
    assert_says_a_desktop_is_needed(&out, "the desktop display :1999 cannot be reached");
}
