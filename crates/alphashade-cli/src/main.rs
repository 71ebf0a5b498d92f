//! `alphashade`: α-shapes of point files from the command line (headless batch).
//! Exit codes: 0 success, 1 internal error (a bug), 2 bad input or usage, 3 backend
//! unavailable, 130 stopped by a signal (its temporary files removed).

mod bench;
mod commands;
mod engine;
mod shape;
mod suggest;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// α-shapes and α-filtrations of 2D point sets.
#[derive(Parser, Debug)]
#[command(name = "alphashade", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// Parsed once per process: the size of the largest variant does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
enum Command {
    /// The α-shape at one α: triangles, boundary and singular edges, polygons with holes,
    /// area, perimeter, regions, Betti numbers.
    ///
    /// Not sure which α? `alphashade suggest INPUT` lists the shape's plateaus, or `--auto outline` takes its recommendation. (Regions
    /// are the shape's edge-connected parts and holes its polygons' holes; b0 and b1 count
    /// parts touching at one vertex as one, and the cycles such a touch closes as holes.)
    Shape(shape::ShapeArgs),
    /// Which α? The shape's plateaus, the longest-lived first, and the α of an outline.
    ///
    /// A plateau is an interval of radius over which the regularized shape keeps its
    /// regions and its Betti number b1; each row gives the figures of the shape at its middle (regions,
    /// holes, area, points left out). The longest with one region that takes in half the
    /// points or more is recommended (what `shape --auto outline` takes).
    Suggest(suggest::SuggestArgs),
    /// The whole filtration: critical radii, persistence pairs, optimal α.
    Spectrum(commands::SpectrumArgs),
    /// Area and perimeter of the union of the disks of radius R around the points (exact,
    /// by inclusion–exclusion over the α-complex).
    Disks(commands::DisksArgs),
    /// Per-stage timings on seeded uniform points.
    Bench(bench::BenchArgs),
    /// Writes a seeded point set (uniform, annulus, clusters, letter-a) as text.
    Generate(commands::GenerateArgs),
}

/// A failure, with the exit code it maps to.
#[derive(Debug)]
pub enum Failure {
    /// Bad input or usage: exit 2.
    User(String),
    /// The demanded backend is unavailable: exit 3.
    Backend(String),
    /// A bug: exit 1.
    Internal(String),
}

impl Failure {
    /// What went wrong, without the kind.
    pub fn message(&self) -> &str {
        match self {
            Failure::User(m) | Failure::Backend(m) | Failure::Internal(m) => m,
        }
    }

    /// The same kind (and exit code), another message.
    pub fn with_message(&self, m: String) -> Failure {
        match self {
            Failure::User(_) => Failure::User(m),
            Failure::Backend(_) => Failure::Backend(m),
            Failure::Internal(_) => Failure::Internal(m),
        }
    }
}

impl From<alphashade::Error> for Failure {
    fn from(e: alphashade::Error) -> Self {
        if e.is_user_error() {
            Failure::User(e.to_string())
        } else {
            Failure::Internal(e.to_string())
        }
    }
}

/// Keeps glibc's allocator from giving every large buffer back to the kernel: by default
/// each allocation above a (dynamic) threshold is a fresh `mmap`, so the many buffers of
/// tens of MiB a run makes and drops again (one shape's lists, its file's text) each cost
/// their page faults and zeroing anew. Up to 32 MiB (glibc's ceiling) they stay in the
/// heap and are reused; an arena a core (glibc's default is eight), so that what one
/// thread frees another finds. At 1M points on two cores: sys time −0.13 s, wall 0.96×
/// with 8 α, lower peak too. `GLIBC_TUNABLES`, when set, is the user's choice and left
/// alone.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn tune_allocator() {
    if std::env::var_os("GLIBC_TUNABLES").is_some() {
        return;
    }
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    let arenas = i32::try_from(cores).unwrap_or(i32::MAX).max(2);
    for (parameter, value) in [
        (libc::M_MMAP_THRESHOLD, 32 << 20),
        (libc::M_TRIM_THRESHOLD, 128 << 20),
        (libc::M_ARENA_MAX, arenas),
    ] {
        // SAFETY: mallopt only sets the allocator's parameters (a rejected value is
        // ignored), and it runs first in `main`, before any other thread exists.
        unsafe {
            libc::mallopt(parameter, value);
        }
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn tune_allocator() {}

/// Exit status of a run stopped by SIGINT, SIGTERM or SIGHUP (as a shell reports SIGINT).
const INTERRUPTED: i32 = 130;

fn main() -> ExitCode {
    tune_allocator();
    // A run stopped by a signal removes its temporary files first: it leaves every output
    // as it was or whole. (Without a handler, as when another one is installed, the signal
    // ends the process as it always would.)
    let _ = ctrlc::set_handler(|| {
        alphashade::io::output::remove_temporaries();
        std::process::exit(INTERRUPTED);
    });
    let cli = Cli::parse();
    // Nothing a user types may end in a panic's backtrace: a panic is a bug, reported as one.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("alphashade: internal error (a bug, please report it): {info}");
    }));
    let result = std::panic::catch_unwind(|| match cli.command {
        Command::Shape(args) => shape::shape(args),
        Command::Suggest(args) => suggest::suggest(args),
        Command::Spectrum(args) => commands::spectrum(args),
        Command::Disks(args) => commands::disks(args),
        Command::Bench(args) => bench::run(args),
        Command::Generate(args) => commands::generate(args),
    });
    match result {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(Failure::User(m))) => {
            eprintln!("alphashade: {m}");
            ExitCode::from(2)
        }
        Ok(Err(Failure::Backend(m))) => {
            eprintln!("alphashade: {m}");
            ExitCode::from(3)
        }
        Ok(Err(Failure::Internal(m))) => {
            eprintln!("alphashade: internal error (a bug, please report it): {m}");
            ExitCode::from(1)
        }
        Err(_) => ExitCode::from(1),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn command_line_definition_is_consistent() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
