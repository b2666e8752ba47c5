//! A design in a link: the URL fragment `#d=` + a format version + the design's RON text,
//! deflated (raw DEFLATE, RFC 1951, by `miniz_oxide`) and written in URL-safe base64 without
//! padding (RFC 4648 §5). The fragment never reaches a web server, so a shared design stays
//! between the people who share it.
//!
//! Decoding is for text from anyone: every failure is a [`ShareError`], never a panic, and the
//! inflated text is capped at [`MAX_INFLATED`] bytes so that a crafted link (a "zip bomb")
//! cannot exhaust memory.

use crate::document::design::Design;
use crate::document::io::{Format, ParseError, parse_design};
use base64::Engine as _;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use thiserror::Error;

/// The fragment key that starts a design: `#d=`.
pub const KEY: &str = "d=";

/// The format version written after [`KEY`]; a link of another version is refused.
pub const VERSION: char = '1';

/// Most bytes the inflated design text may have (1 MiB; the presets are 2–4 kB).
pub const MAX_INFLATED: usize = 1 << 20;

/// Most characters of link text read at all (a link longer than this is refused unread).
pub const MAX_LINK: usize = 4 * MAX_INFLATED;

/// The address a link starts with when no other is given: where the README serves the web
/// build (`python3 -m http.server -d target/web 8080 --bind 127.0.0.1`).
pub const DEFAULT_BASE: &str = "http://127.0.0.1:8080/";

/// The DEFLATE level used (miniz's best).
const LEVEL: u8 = 10;

/// Why a link did not give a design.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum ShareError {
    /// The text has no `#d=` (or `d=`) part.
    #[error("not a design link: it has no \"#d=\" part")]
    NotALink,
    /// The link is longer than [`MAX_LINK`].
    #[error("the link is too long ({0} characters; at most {MAX_LINK})")]
    TooLong(usize),
    /// The link is of a format version this build does not read.
    #[error("the link is of format version {0:?}; this build reads version {VERSION}")]
    Version(String),
    /// The payload is not URL-safe base64 (cut short or edited?).
    #[error("the link is damaged (not URL-safe base64: {0})")]
    Base64(String),
    /// The payload does not inflate (cut short or edited?).
    #[error("the link is damaged (the compressed design does not unpack: {0})")]
    Inflate(String),
    /// The design text would be larger than [`MAX_INFLATED`].
    #[error("the design in the link is larger than {MAX_INFLATED} bytes unpacked")]
    TooLarge,
    /// The inflated bytes are not UTF-8 text.
    #[error("the design in the link is not UTF-8 text")]
    NotText,
    /// The text is not a design document.
    #[error("{0}")]
    Parse(#[from] ParseError),
}

/// The design's RON text as a link carries it (compact RON: no indentation to deflate).
pub fn design_text(design: &Design) -> String {
    ron::ser::to_string(design).expect("RON serialisation of plain data cannot fail")
}

/// The fragment of a link to `design`, without the `#`: `d=1` + base64url(deflate(RON)).
pub fn fragment(design: &Design) -> String {
    let packed = miniz_oxide::deflate::compress_to_vec(design_text(design).as_bytes(), LEVEL);
    format!("{KEY}{VERSION}{}", URL_SAFE_NO_PAD.encode(packed))
}

/// A link to `design` under `base` (a page address; any fragment of it is replaced).
pub fn link(base: &str, design: &Design) -> String {
    let base = base.split('#').next().unwrap_or_default();
    format!("{base}#{}", fragment(design))
}

/// The payload of a link: what follows `d=` in its fragment (a whole link, a fragment with or
/// without `#`, or surrounding whitespace are all accepted).
fn payload(text: &str) -> Result<&str, ShareError> {
    let text = text.trim();
    let fragment = match text.split_once('#') {
        Some((_, f)) => f,
        None => text,
    };
    // The design is the fragment's `d=` parameter (other `&`-separated keys are ignored).
    fragment
        .split('&')
        .find_map(|part| part.strip_prefix(KEY))
        .ok_or(ShareError::NotALink)
}

/// True when `text` looks like a design link (has a `d=` in its fragment); it may still fail
/// to decode.
pub fn is_link(text: &str) -> bool {
    text.len() <= MAX_LINK && payload(text).is_ok()
}

/// The design text (RON) in a link, inflated with the [`MAX_INFLATED`] cap.
pub fn decode_text(text: &str) -> Result<String, ShareError> {
    if text.len() > MAX_LINK {
        return Err(ShareError::TooLong(text.len()));
    }
    let payload = payload(text)?;
    let mut chars = payload.chars();
    match chars.next() {
        Some(VERSION) => {}
        Some(c) if c.is_ascii_alphanumeric() => return Err(ShareError::Version(c.to_string())),
        _ => return Err(ShareError::Version(String::new())),
    }
    let body = chars.as_str();
    // Links pasted from mail or chat may be wrapped or carry a trailing padding.
    let body: String = body
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .trim_end_matches('=')
        .to_owned();
    let packed = URL_SAFE_NO_PAD
        .decode(body.as_bytes())
        .map_err(|e| ShareError::Base64(e.to_string()))?;
    let bytes =
        miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_INFLATED).map_err(|e| {
            match e.status {
                miniz_oxide::inflate::TINFLStatus::HasMoreOutput => ShareError::TooLarge,
                status => ShareError::Inflate(format!("{status:?}")),
            }
        })?;
    String::from_utf8(bytes).map_err(|_| ShareError::NotText)
}

/// The design in a link (parsed, not validated: call [`Design::validate`]).
pub fn decode(text: &str) -> Result<Design, ShareError> {
    let ron = decode_text(text)?;
    Ok(parse_design(&ron, Format::Ron, Some("link"))?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::{PRESETS, preset};

    fn packed(bytes: &[u8]) -> String {
        let z = miniz_oxide::deflate::compress_to_vec(bytes, 6);
        format!("#d={VERSION}{}", URL_SAFE_NO_PAD.encode(z))
    }

    #[test]
    fn every_preset_comes_back_from_its_link() {
        for (name, _) in PRESETS {
            let design = preset(name).unwrap().unwrap();
            let url = link("https://example.org/airbag/index.html#old", &design);
            assert!(url.starts_with("https://example.org/airbag/index.html#d=1"));
            assert!(is_link(&url));
            assert_eq!(decode(&url).unwrap(), design, "{name}");
            // The fragment alone, with or without '#', wrapped and padded.
            let f = fragment(&design);
            assert_eq!(decode(&f).unwrap(), design);
            let wrapped = format!("  #{}\n{}== ", &f[..40], &f[40..]);
            assert_eq!(decode(&wrapped).unwrap(), design);
            // A preset is 1–3 kB of link text; a landing preset, with its rigid-body section,
            // about 1 kB more than 1 kB per bag (three bags 3.5 kB, four 4.3 kB).
            let budget = match design.landing {
                Some(_) => 1000 + 1000 * design.bags.len(),
                None => 3000,
            };
            assert!(f.len() < budget, "{name}: {} characters", f.len());
            println!(
                "{name}: RON {} B, fragment {} characters",
                design_text(&design).len(),
                f.len() + 1
            );
        }
    }

    #[test]
    fn other_fragment_keys_are_ignored() {
        let d = Design::default();
        let url = format!("http://x/#lesson=2&{}", fragment(&d));
        assert_eq!(decode(&url).unwrap(), d);
    }

    #[test]
    fn bad_links_are_errors() {
        assert_eq!(decode("http://x/"), Err(ShareError::NotALink));
        assert_eq!(decode(""), Err(ShareError::NotALink));
        assert!(!is_link("http://x/#e=1"));
        assert_eq!(decode("#d="), Err(ShareError::Version(String::new())));
        assert_eq!(decode("#d=2abc"), Err(ShareError::Version("2".into())));
        assert!(matches!(decode("#d=1@@@"), Err(ShareError::Base64(_))));
        assert!(matches!(decode("#d=1A"), Err(ShareError::Base64(_))));
        assert!(matches!(decode("#d=1AAAA"), Err(ShareError::Inflate(_))));
        // Cut short: the deflate stream ends early.
        let f = fragment(&Design::default());
        let cut = &f[..f.len() / 2];
        assert!(matches!(
            decode(cut),
            Err(ShareError::Inflate(_) | ShareError::Base64(_))
        ));
        // Valid deflate of something that is not a design, or not text.
        assert!(matches!(
            decode(&packed(b"(name: 3)")),
            Err(ShareError::Parse(_))
        ));
        assert_eq!(decode(&packed(&[0xff, 0xfe, 0])), Err(ShareError::NotText));
        assert!(matches!(decode(&packed(b"")), Err(ShareError::Parse(_))));
        let long = "#d=1".to_owned() + &"A".repeat(MAX_LINK);
        assert!(matches!(decode(&long), Err(ShareError::TooLong(_))));
    }

    #[test]
    fn a_bomb_is_refused_at_the_cap() {
        // 64 MiB of spaces deflate to about 64 kB: refused after 1 MiB of output.
        let bomb = vec![b' '; 64 << 20];
        let link = packed(&bomb);
        assert!(link.len() < 200_000, "{}", link.len());
        assert_eq!(decode(&link), Err(ShareError::TooLarge));
        // Just under the cap inflates (and fails as a design, not as a bomb).
        let under = vec![b' '; MAX_INFLATED];
        assert!(matches!(decode(&packed(&under)), Err(ShareError::Parse(_))));
    }

    #[test]
    fn a_newer_design_format_is_refused_by_name() {
        let text =
            design_text(&Design::default()).replacen("format_version:", "format_version:999,x:", 1);
        let z = miniz_oxide::deflate::compress_to_vec(text.as_bytes(), 6);
        let err = decode(&format!("#d=1{}", URL_SAFE_NO_PAD.encode(z))).unwrap_err();
        assert!(err.to_string().contains("newer"), "{err}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        #[test]
        fn the_decoder_never_panics_on_text(s in "\\PC{0,400}") {
            let _ = decode(&s);
            let _ = decode(&format!("#d=1{s}"));
        }

        #[test]
        fn the_decoder_never_panics_on_flipped_bytes(at in 0usize..4000, bit in 0u8..6) {
            let f = fragment(&Design::default());
            let mut b = f.into_bytes();
            let i = 4 + at % (b.len() - 4);
            const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
            let k = ALPHABET.iter().position(|c| *c == b[i]).unwrap_or(0);
            b[i] = ALPHABET[(k ^ (1 << bit)) % 64];
            let _ = decode(&String::from_utf8(b).unwrap());
        }
    }
}
