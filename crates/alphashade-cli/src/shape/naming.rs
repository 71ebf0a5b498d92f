//! Where a run's outputs go: the names from `--name-template`, and the check — before
//! anything is written — that no two paths of the run (inputs, outputs, the summary, the α
//! file) are one file, unless it is a device (every output may write into `/dev/null`).

use std::path::{Path, PathBuf};

use alphashade::io::output::FileIdentity;
use alphashade::Alpha;

use crate::Failure;

/// A parsed `--name-template`.
pub struct Template {
    text: String,
}

/// The placeholders a template may hold.
const PLACEHOLDERS: [&str; 8] = [
    "stem", "input", "parent", "radius", "squared", "alpha", "index", "ext",
];

/// The default name of an output in a directory; of weighted points (whose disks have radii
/// of their own), named by the α's squared value A.
pub const DEFAULT_TEMPLATE: &str = "{stem}_r{radius}.{ext}";
pub const WEIGHTED_TEMPLATE: &str = "{stem}_A{squared}.{ext}";

impl Template {
    /// Checks `text`: known placeholders, no path separator, and what several α
    /// (`{radius}`, `{alpha}` or `{index}`) or several inputs (`{stem}` or `{input}`) need to
    /// give each output a name of its own.
    pub fn new(
        text: &str,
        several_alphas: bool,
        several_inputs: bool,
    ) -> Result<Template, Failure> {
        let bad = |why: &str| Err(Failure::User(format!("--name-template '{text}': {why}")));
        let mut rest = text;
        let mut names = Vec::new();
        while let Some(open) = rest.find('{') {
            let Some(close) = rest[open..].find('}') else {
                return bad("an unclosed '{'");
            };
            let name = &rest[open + 1..open + close];
            if !PLACEHOLDERS.contains(&name) {
                return bad(&format!(
                    "unknown placeholder {{{name}}} ({})",
                    PLACEHOLDERS.join(", ")
                ));
            }
            names.push(name);
            rest = &rest[open + close + 1..];
        }
        if text.contains(['/', '\\']) || text.is_empty() || text == "." || text == ".." {
            return bad("a name in the output directory, without a path separator");
        }
        let has = |wanted: &[&str]| wanted.iter().any(|w| names.contains(w));
        if several_alphas && !has(&["radius", "squared", "alpha", "index"]) {
            return bad("several α need {radius}, {squared}, {alpha} or {index} in the name");
        }
        if several_inputs && !has(&["stem", "input"]) {
            return bad("several inputs need {stem} or {input} in the name");
        }
        Ok(Template { text: text.into() })
    }

    /// Whether the name depends on the α's value (so an automatic α names it only once
    /// it is known).
    pub fn names_the_alpha(&self) -> bool {
        ["{radius}", "{squared}", "{alpha}"]
            .iter()
            .any(|p| self.text.contains(p))
    }

    /// The name of the output of `input` at `alpha` (the `index`th α) in format `ext`.
    pub fn render(
        &self,
        input: &Path,
        alpha: Alpha,
        given: &str,
        index: usize,
        ext: &str,
    ) -> String {
        let stem = match input.as_os_str() == "-" {
            true => "stdin".to_string(),
            false => input
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "points".into()),
        };
        let parent = input
            .parent()
            .and_then(|p| p.canonicalize().ok().or(Some(p.to_path_buf())))
            .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .unwrap_or_else(|| "root".into());
        let whole = input
            .to_string_lossy()
            .trim_start_matches("./")
            .replace(['/', '\\'], "_");
        self.text
            .replace("{stem}", &stem)
            .replace("{input}", &whole)
            .replace("{parent}", &parent)
            .replace("{radius}", &number(alpha.as_radius()))
            .replace("{squared}", &number(alpha.as_squared()))
            .replace("{alpha}", given)
            .replace("{index}", &index.to_string())
            .replace("{ext}", ext)
    }
}

/// A number in a name: its shortest form that reads back as the same double, in plain
/// notation for everyday magnitudes and with an exponent otherwise (`1e-200`, not two
/// hundred zeros).
pub fn number(x: f64) -> String {
    if x == 0.0 || x.is_infinite() || (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// What a path is to the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Input,
    Output,
    Summary,
    Alphas,
}

impl Role {
    fn name(self) -> &'static str {
        match self {
            Role::Input => "the input",
            Role::Output => "an output",
            Role::Summary => "the summary",
            Role::Alphas => "the α file (--alphas-from)",
        }
    }
}

/// The paths of a run, checked against each other by [`FileIdentity`].
#[derive(Default)]
pub struct Paths {
    known: Vec<(Role, PathBuf, FileIdentity, String)>,
}

impl Paths {
    /// Adds `path` in `role` (`what`: how a message names it, e.g. which input and α an
    /// output is of), or the error naming the path it is the same file as.
    pub fn add(&mut self, role: Role, path: &Path, what: String) -> Result<(), Failure> {
        let identity = FileIdentity::of(path)?;
        for (other_role, other, other_identity, other_what) in &self.known {
            if *other_identity != identity || identity.is_special() {
                continue;
            }
            let advice = match (role, *other_role) {
                (Role::Output, Role::Output) => {
                    " (inputs with the same name from several folders? add {parent} or {input} \
                     to --name-template)"
                }
                _ => "",
            };
            return Err(Failure::User(format!(
                "{} ({what}) and {} ({other_what}) are one file: {}{advice}",
                role.name(),
                other_role.name(),
                if path == other {
                    path.display().to_string()
                } else {
                    format!("{} is {}", path.display(), other.display())
                }
            )));
        }
        self.known.push((role, path.to_path_buf(), identity, what));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn templates_are_checked() {
        assert!(Template::new("{stem}_r{radius}.{ext}", true, true).is_ok());
        assert!(Template::new("{input}_{alpha}.{ext}", true, true).is_ok());
        assert!(Template::new("{stem}.{ext}", true, false).is_err());
        assert!(Template::new("{radius}.{ext}", false, true).is_err());
        assert!(Template::new("{parent}_{radius}.{ext}", false, true).is_err());
        assert!(Template::new("../{stem}", false, false).is_err());
        assert!(Template::new("{stem}_{size}", false, false).is_err());
        assert!(Template::new("{stem", false, false).is_err());
    }

    #[test]
    fn names_keep_every_alpha_apart() {
        let t = Template::new("{stem}_r{radius}_{index}.{ext}", true, false).unwrap();
        let a = Alpha::radius(0.25).unwrap();
        assert_eq!(
            t.render(Path::new("pts.txt"), a, "0.25", 3, "svg"),
            "pts_r0.25_3.svg"
        );
        let t = Template::new("r{radius}", true, false).unwrap();
        let name = |r: f64| t.render(Path::new("p.txt"), Alpha::radius(r).unwrap(), "", 0, "json");
        assert_eq!(name(1e-200), "r1e-200");
        assert_ne!(name(1e-200), name(2e-200));
        assert_eq!(name(1e200), "r1e200");
        assert_eq!(name(30.0), "r30");
        assert_eq!(name(f64::INFINITY), "rinf");
        let t = Template::new("{parent}_{input}", false, true).unwrap();
        let a = Alpha::radius(1.0).unwrap();
        assert_eq!(
            t.render(Path::new("a/b/c.txt"), a, "1", 0, "json"),
            "b_a_b_c.txt"
        );
    }

    #[test]
    fn one_file_in_two_roles_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.txt");
        std::fs::write(&input, "0 0\n").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink(&input, &link).unwrap();
        let mut paths = Paths::default();
        paths.add(Role::Input, &input, "in".into()).unwrap();
        let e = paths.add(Role::Output, &link, "out".into()).unwrap_err();
        assert!(
            e.message()
                .contains("an output (out) and the input (in) are one file"),
            "{}",
            e.message()
        );
        let e = paths.add(Role::Input, &link, "again".into()).unwrap_err();
        assert!(
            e.message().contains("the input (again) and the input (in)"),
            "{}",
            e.message()
        );
        // A device is shared by every output.
        paths
            .add(Role::Output, Path::new("/dev/null"), "o1".into())
            .unwrap();
        paths
            .add(Role::Summary, Path::new("/dev/null"), "s".into())
            .unwrap();
        // Two new files by two spellings.
        let new = dir.path().join("new.json");
        paths.add(Role::Output, &new, "first".into()).unwrap();
        let again = dir.path().join(".").join("new.json");
        let e = paths
            .add(Role::Output, &again, "second".into())
            .unwrap_err();
        assert!(e.message().contains("{parent}"), "{}", e.message());
    }
}
