//! The WGSL sources as the GPU gets them: a kernel's file names what it shares with
//! `#import NAME` lines — the precision tier's prelude (`real`), the class codes, the workgroup scan — each replaced by that snippet's text
//! (once, however often it is asked for). One mechanism for every shader of the project, the
//! app's included; what comes out is validated by naga in the tests.

use std::borrow::Cow;

use crate::context::Precision;

/// The snippets every shader may import, by name: `precision` is the tier's prelude
/// (`shared/real_f64.wgsl` or `shared/real_f32.wgsl`).
///
/// ```
/// let names: Vec<&str> = alphashade_gpu::wgsl::SHARED.iter().map(|s| s.0).collect();
/// assert_eq!(names, ["classes", "scan"]);
/// ```
pub const SHARED: [(&str, &str); 2] = [
    ("classes", include_str!("../shaders/shared/classes.wgsl")),
    ("scan", include_str!("../shaders/shared/scan.wgsl")),
];

const REAL_F64: &str = include_str!("../shaders/shared/real_f64.wgsl");
const REAL_F32: &str = include_str!("../shaders/shared/real_f32.wgsl");

/// `source` with its `#import` lines replaced, for `precision`; `extra` are more snippets
/// a host's shaders share (the app's canvas). An unknown name is kept as a line naga
/// reports, with the name in it.
///
/// ```
/// use alphashade_gpu::{classify, wgsl::compose, Precision};
/// let f64 = compose(classify::SOURCE, Precision::F64, &[]);
/// assert!(f64.contains("alias real = f64;") && !f64.contains("#import"));
/// let f32 = compose(classify::SOURCE, Precision::F32, &[]);
/// assert!(f32.contains("alias real = f32;"));
/// let own = compose("#import part\n#import classes\n#import part\n", Precision::F64, &[("part", "const P = 1u;\n")]);
/// assert_eq!(own.matches("const P = 1u;").count(), 1); // once
/// assert!(own.contains("const INTERIOR = 3u;"));
/// ```
pub fn compose(source: &str, precision: Precision, extra: &[(&str, &str)]) -> String {
    let mut out = String::with_capacity(source.len() + 2048);
    let mut seen: Vec<String> = Vec::new();
    include(source, precision, extra, &mut seen, &mut out);
    out
}

fn snippet<'a>(
    name: &str,
    precision: Precision,
    extra: &[(&'a str, &'a str)],
) -> Option<Cow<'a, str>> {
    if name == "precision" {
        return Some(Cow::Borrowed(match precision {
            Precision::F64 => REAL_F64,
            Precision::F32 => REAL_F32,
        }));
    }
    SHARED
        .iter()
        .chain(extra)
        .find(|(n, _)| *n == name)
        .map(|(_, text)| Cow::Borrowed(*text))
}

fn include(
    source: &str,
    precision: Precision,
    extra: &[(&str, &str)],
    seen: &mut Vec<String>,
    out: &mut String,
) {
    for line in source.lines() {
        let Some(name) = line.trim().strip_prefix("#import ") else {
            out.push_str(line);
            out.push('\n');
            continue;
        };
        let name = name.trim();
        if seen.iter().any(|s| s == name) {
            continue;
        }
        seen.push(name.to_string());
        match snippet(name, precision, extra) {
            Some(text) => include(&text, precision, extra, seen, out),
            None => {
                out.push_str(&format!("unknown_import_{name}\n"));
            }
        }
    }
}
