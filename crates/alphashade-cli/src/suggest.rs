//! `alphashade suggest`: which α? The regularized shape's plateaus, the longest-lived
//! first, each with the figures of its shape, and the α of an outline with the reason.

use std::io::Write;
use std::path::PathBuf;

use alphashade::{Alpha, AlphaShape, Mode, Plateau, Shape};
use clap::{Args, ValueEnum};

use crate::commands::{emit, InputArgs};
use crate::Failure;

/// `alphashade suggest`.
#[derive(Args, Debug)]
pub struct SuggestArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// text (default: a table), json or csv.
    #[arg(long, value_enum, default_value = "text")]
    pub format: SuggestFormat,
    /// How many plateaus to list.
    #[arg(long, default_value_t = 8, value_name = "N")]
    pub limit: usize,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// How the table is written.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SuggestFormat {
    /// A table for the terminal.
    Text,
    /// One JSON document.
    Json,
    /// One row a plateau, with a header.
    Csv,
}

/// A plateau and the shape at its middle.
struct Row {
    plateau: Plateau,
    alpha: Alpha,
    regions: usize,
    holes: usize,
    area: f64,
    left_out: usize,
}

/// What regions and holes count, where b0 and b1 are beside them.
pub const REGIONS_AND_HOLES: &str = "regions are the shape's edge-connected parts and holes its \
polygons' holes; the Betti numbers b0 and b1 count parts that touch at a single vertex as one \
and the cycles such a touch closes as holes";

pub fn suggest(args: SuggestArgs) -> Result<(), Failure> {
    let input = args.input.read()?;
    if input.weights.is_some() {
        // Its plateaus are intervals of one radius: weighted disks have one each.
        return Err(Failure::User(
            "suggest ranks the plateaus of unweighted shapes over the radius; for weighted \
             points, `alphashade spectrum --weights` lists every value A and the optimal ones"
                .into(),
        ));
    }
    let points = input.points;
    let family = AlphaShape::new(&points)?;
    let plateaus = family.plateaus();
    let unique = family.triangulation().unique_points();
    let counts = (family.triangulation().input_points(), unique);
    // The longest `limit` (millions of plateaus at 10⁶ points: selected, then sorted).
    let mut ranked: Vec<(f64, Plateau)> = plateaus
        .iter()
        .filter(|p| p.to_radius.is_finite() && p.is_substantial(unique))
        .map(|p| (-p.lifetime(), *p))
        .collect();
    if ranked.len() > args.limit && args.limit > 0 {
        ranked.select_nth_unstable_by(args.limit - 1, |a, b| a.0.total_cmp(&b.0));
    }
    ranked.truncate(args.limit);
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    let ranked: Vec<Plateau> = ranked.into_iter().map(|(_, p)| p).collect();
    let alphas: Vec<Alpha> = ranked.iter().map(Plateau::middle).collect();
    let batch = family.batch(&alphas);
    let rows: Vec<Row> = ranked
        .iter()
        .zip(&alphas)
        .map(|(p, &alpha)| row(*p, alpha, &batch.at(alpha, Mode::Regularized), counts))
        .collect();
    let recommended = Plateau::outline(&plateaus, unique).map(|p| {
        let alpha = p.middle();
        row(p, alpha, &family.at(alpha, Mode::Regularized), counts)
    });
    emit(&args.output, &args.input.input, |w| match args.format {
        SuggestFormat::Text => text(w, &args.input.input, points.len(), &rows, &recommended),
        SuggestFormat::Json => json(w, &rows, &recommended),
        SuggestFormat::Csv => csv(w, &rows),
    })
}

fn row(
    plateau: Plateau,
    alpha: Alpha,
    shape: &Shape,
    (input_points, unique_points): (usize, usize),
) -> Row {
    // Triangles name their corners by input index (a duplicate by its first copy).
    let mut on_a_triangle = vec![false; input_points];
    for &v in shape.triangles.iter().flatten() {
        on_a_triangle[v as usize] = true;
    }
    let covered = on_a_triangle.iter().filter(|&&c| c).count();
    Row {
        plateau,
        alpha,
        regions: shape.regions,
        holes: shape.holes,
        area: shape.area,
        left_out: unique_points - covered,
    }
}

/// Why the recommended α was chosen.
fn reason(r: &Row) -> String {
    if r.plateau.to_radius.is_finite() {
        format!(
            "the middle of the longest plateau with one region (radii {} to {}, a span of {:.2}×)",
            r.plateau.from_radius,
            r.plateau.to_radius,
            r.plateau.to_radius / r.plateau.from_radius
        )
    } else {
        format!(
            "no plateau short of the convex hull has one region: the hull, from radius {}",
            r.plateau.from_radius
        )
    }
}

fn text(
    w: &mut dyn Write,
    input: &std::path::Path,
    points: usize,
    rows: &[Row],
    recommended: &Option<Row>,
) -> std::io::Result<()> {
    writeln!(
        w,
        "Plateaus of the regularized shape of {} ({points} points), longest first, among those \
         that take in at least half the points",
        input.display()
    )?;
    writeln!(
        w,
        "(a plateau: radii over which the regions and b1 stay the same; span = to / from; the\n\
         figures are the shape's at the radius in the last column)\n"
    )?;
    writeln!(
        w,
        "{:>14} {:>14} {:>8} {:>8} {:>6} {:>14} {:>9} {:>14}",
        "radius from", "radius to", "span", "regions", "holes", "area", "left out", "α (radius)"
    )?;
    for r in rows {
        writeln!(
            w,
            "{:>14.6e} {:>14.6e} {:>7.2}× {:>8} {:>6} {:>14.6e} {:>9} {:>14.6e}",
            r.plateau.from_radius,
            r.plateau.to_radius,
            r.plateau.to_radius / r.plateau.from_radius,
            r.regions,
            r.holes,
            r.area,
            r.left_out,
            r.alpha.as_radius()
        )?;
    }
    match recommended {
        Some(r) => {
            writeln!(
                w,
                "\nRecommended: --alpha {} — {}: {}, {}, area {}, {} left out.",
                r.alpha.as_radius(),
                reason(r),
                counted(r.regions, "region"),
                counted(r.holes, "hole"),
                r.area,
                counted(r.left_out, "point")
            )?;
            writeln!(w, "The same α as {}.", conventions(r.alpha))?;
        }
        None => writeln!(w, "\nNo α gives a shape: the points have no triangle.")?,
    }
    writeln!(w, "({REGIONS_AND_HOLES}.)")
}

/// `1 region`, `2 regions`.
pub fn counted(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// The α in the four conventions, as the options that take them.
pub fn conventions(alpha: Alpha) -> String {
    format!(
        "--alpha {} = --alpha-squared {} = --alpha-inverse {} = --alpha-inverse-squared {}",
        alpha.as_radius(),
        alpha.as_squared(),
        alpha.as_inverse(),
        alpha.as_inverse_squared()
    )
}

#[derive(serde::Serialize)]
struct RowDocument {
    from_radius: f64,
    /// `null`: the last plateau, the convex hull.
    to_radius: Option<f64>,
    radius: f64,
    regions: usize,
    holes: usize,
    b1: usize,
    area: f64,
    points_left_out: usize,
}

impl From<&Row> for RowDocument {
    fn from(r: &Row) -> Self {
        RowDocument {
            from_radius: r.plateau.from_radius,
            to_radius: r
                .plateau
                .to_radius
                .is_finite()
                .then_some(r.plateau.to_radius),
            radius: r.alpha.as_radius(),
            regions: r.regions,
            holes: r.holes,
            b1: r.plateau.b1,
            area: r.area,
            points_left_out: r.left_out,
        }
    }
}

fn json(w: &mut dyn Write, rows: &[Row], recommended: &Option<Row>) -> std::io::Result<()> {
    let recommended = recommended.as_ref().map(|r| {
        serde_json::json!({
            "radius": r.alpha.as_radius(),
            "squared": r.alpha.as_squared(),
            "inverse": r.alpha.as_inverse(),
            "inverse_squared": r.alpha.as_inverse_squared(),
            "reason": reason(r),
            "plateau": RowDocument::from(r),
        })
    });
    let doc = serde_json::json!({
        "plateaus": rows.iter().map(RowDocument::from).collect::<Vec<_>>(),
        "recommended": recommended,
    });
    serde_json::to_writer(&mut *w, &doc)?;
    w.write_all(b"\n")
}

fn csv(w: &mut dyn Write, rows: &[Row]) -> std::io::Result<()> {
    writeln!(
        w,
        "from_radius,to_radius,radius,regions,holes,area,points_left_out"
    )?;
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{}",
            r.plateau.from_radius,
            r.plateau.to_radius,
            r.alpha.as_radius(),
            r.regions,
            r.holes,
            r.area,
            r.left_out
        )?;
    }
    Ok(())
}
