//! The built-in presets, compiled in from the repository's `presets/` folder.

use crate::document::design::Design;
use crate::document::io::{Format, ParseError, parse_design};

/// `(file name, RON text)` of every built-in preset; the first is the default design.
pub const PRESETS: &[(&str, &str)] = &[
    (
        "tl-stream.ron",
        include_str!("../../../presets/tl-stream.ron"),
    ),
    (
        "tl-stream-2524.ron",
        include_str!("../../../presets/tl-stream-2524.ron"),
    ),
    (
        "tl-stream-2104.ron",
        include_str!("../../../presets/tl-stream-2104.ron"),
    ),
    (
        "tl-stream-2581.ron",
        include_str!("../../../presets/tl-stream-2581.ron"),
    ),
    (
        "tl-stream-2509.ron",
        include_str!("../../../presets/tl-stream-2509.ron"),
    ),
    (
        "tl-stream-2509-dynamic-lid.ron",
        include_str!("../../../presets/tl-stream-2509-dynamic-lid.ron"),
    ),
    (
        "tl-stream-level.ron",
        include_str!("../../../presets/tl-stream-level.ron"),
    ),
    (
        "tl-stream-drift.ron",
        include_str!("../../../presets/tl-stream-drift.ron"),
    ),
    (
        "tl-stream-crosswind.ron",
        include_str!("../../../presets/tl-stream-crosswind.ron"),
    ),
    (
        "tl-stream-canopy-drag.ron",
        include_str!("../../../presets/tl-stream-canopy-drag.ron"),
    ),
    (
        "lee-1991-box.ron",
        include_str!("../../../presets/lee-1991-box.ron"),
    ),
    (
        "drop-rig-fixed-vent.ron",
        include_str!("../../../presets/drop-rig-fixed-vent.ron"),
    ),
    (
        "drop-rig-variable-vent.ron",
        include_str!("../../../presets/drop-rig-variable-vent.ron"),
    ),
    (
        "drop-rig-dynamic-lid.ron",
        include_str!("../../../presets/drop-rig-dynamic-lid.ron"),
    ),
];

/// The built-in presets with a rigid-body landing section, in [`PRESETS`] order.
pub const RIGID_BODY_PRESETS: [&str; 4] = [
    "tl-stream-level.ron",
    "tl-stream-drift.ron",
    "tl-stream-crosswind.ron",
    "tl-stream-canopy-drag.ron",
];

/// Parses a built-in preset by file name.
pub fn preset(name: &str) -> Option<Result<Design, ParseError>> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, text)| parse_design(text, Format::Ron, Some(n)))
}

/// The default design the workbench opens: `tl-stream.ron`.
pub fn default_design() -> Design {
    preset(PRESETS[0].0)
        .and_then(Result::ok)
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`RIGID_BODY_PRESETS`] is exactly the presets with a landing section.
    #[test]
    fn rigid_body_presets_are_those_with_a_landing() {
        let with: Vec<&str> = PRESETS
            .iter()
            .filter(|(n, _)| preset(n).unwrap().unwrap().landing.is_some())
            .map(|(n, _)| *n)
            .collect();
        assert_eq!(with, RIGID_BODY_PRESETS);
    }
}
