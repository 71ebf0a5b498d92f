//! The summary of a run: one row per (input, α) — or per input that failed before any α —
//! written as JSON or CSV (`--summary`).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

use alphashade::io::output::write_file_atomically;

use crate::commands::emit;
use crate::Failure;

/// One row of the summary: one (input, α), or one input that failed before any α.
#[derive(serde::Serialize, Default)]
pub struct Run {
    pub input: String,
    /// The α as given: the number typed, in its option's convention.
    pub alpha: Option<String>,
    pub radius: Option<f64>,
    pub squared: Option<f64>,
    pub mode: &'static str,
    pub backend: Option<&'static str>,
    pub output: Option<String>,
    pub triangles: Option<usize>,
    pub area: Option<f64>,
    pub perimeter: Option<f64>,
    pub regions: Option<usize>,
    pub holes: Option<usize>,
    pub b0: Option<usize>,
    pub b1: Option<usize>,
    /// Reading and building the filtration: once per input, the same on each of its rows.
    pub read_ms: Option<f64>,
    pub build_ms: Option<f64>,
    pub shape_ms: Option<f64>,
    /// Formatting and writing the output; a directory's outputs are made durable and
    /// renamed into place after that, by the finisher.
    pub write_ms: Option<f64>,
    pub error: Option<String>,
    #[serde(skip)]
    pub failure: Option<Failure>,
}

pub fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

pub fn write_summary(path: &Path, runs: &[Run], inputs: &[PathBuf]) -> Result<(), Failure> {
    let csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let failed = runs.iter().filter(|r| r.error.is_some()).count();
    let write = |w: &mut dyn Write| -> std::io::Result<()> {
        if csv {
            writeln!(w, "input,alpha,radius,squared,mode,backend,output,triangles,area,perimeter,regions,holes,b0,b1,read_ms,build_ms,shape_ms,write_ms,error")?;
            for r in runs {
                let o = |v: Option<String>| v.unwrap_or_default();
                let f = |v: Option<f64>| o(v.map(|x| format!("{x:?}")));
                let n = |v: Option<usize>| o(v.map(|x| x.to_string()));
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    csv_field(&r.input),
                    o(r.alpha.clone()),
                    f(r.radius),
                    f(r.squared),
                    r.mode,
                    r.backend.unwrap_or(""),
                    csv_field(&o(r.output.clone())),
                    n(r.triangles),
                    f(r.area),
                    f(r.perimeter),
                    n(r.regions),
                    n(r.holes),
                    n(r.b0),
                    n(r.b1),
                    f(r.read_ms),
                    f(r.build_ms),
                    f(r.shape_ms),
                    f(r.write_ms),
                    csv_field(r.error.as_deref().unwrap_or(""))
                )?;
            }
            Ok(())
        } else {
            #[derive(serde::Serialize)]
            struct Summary<'a> {
                /// What regions and holes count beside b0 and b1.
                regions_and_holes: &'static str,
                inputs: usize,
                runs: &'a [Run],
                failed: usize,
            }
            let doc = Summary {
                regions_and_holes: crate::suggest::REGIONS_AND_HOLES,
                inputs: inputs.len(),
                runs,
                failed,
            };
            serde_json::to_writer_pretty(&mut *w, &doc)?;
            w.write_all(b"\n")
        }
    };
    if path.as_os_str() == "-" {
        return emit(&None, &PathBuf::new(), write);
    }
    Ok(write_file_atomically(path, inputs, write)?)
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("a.txt"), "a.txt");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
