//! Point readers: delimited text (streaming; see [`InputFormat::Text`]), GeoJSON (Point and MultiPoint
//! features), PLY (ascii and binary little-endian) and LAS/LAZ (feature `las`). Every error names the source and the
//! line (or feature); indices are 0-based over the points in input order. Nothing is read
//! without bound: a line is at most [`MAX_LINE_BYTES`], an input at most [`MAX_POINTS`]
//! points (and what memory holds: running out is an error, not an abort), a GeoJSON
//! document at most [`MAX_GEOJSON_BYTES`].

mod geojson;
#[cfg(feature = "las")]
mod las;
mod ply;
mod text;

use std::io::BufRead;
use std::num::NonZeroUsize;
use std::path::Path;

use crate::error::{Error, Result};
use crate::io::crs::Crs;
use crate::triangulation::check_coordinate;

/// What a streaming reader hands each block of points to, with the record it ends on.
type BlockSink<'a> = dyn FnMut(&[[f64; 2]], usize) -> Result<()> + 'a;

/// What the text reader hands each block to: its points, their weights (empty unless read)
/// and the line it ends on.
type TextBlockSink<'a> = dyn FnMut(&[[f64; 2]], &[f64], usize) -> Result<()> + 'a;

/// The longest line a text or PLY header may have, in bytes.
pub const MAX_LINE_BYTES: usize = 1 << 16;

/// The most points an input may have (point indices are 32-bit).
pub const MAX_POINTS: usize = u32::MAX as usize - 1;

/// The largest GeoJSON document read, in bytes (larger point sets: text or PLY).
pub const MAX_GEOJSON_BYTES: u64 = 4 << 30;

/// How to read: the columns and decimal mark of delimited text, the classes of a LAS file,
/// thinning, and the CRS.
///
/// ```
/// use alphashade_core::io::read::{read_points_with, InputFormat, ReadOptions};
/// let semicolons = "x;y\n0,5;0,7\n";
/// let options = ReadOptions { decimal_comma: true, ..Default::default() };
/// let points = read_points_with(semicolons.as_bytes(), "de.csv", InputFormat::Text, &options).unwrap();
/// assert_eq!(points, vec![[0.5, 0.7]]);
/// let named = ReadOptions { x_column: Some("east".into()), y_column: Some("north".into()), ..Default::default() };
/// let text = "id,north,east\n7,50.1,10.5\n";
/// assert_eq!(read_points_with(text.as_bytes(), "t", InputFormat::Text, &named).unwrap(), vec![[10.5, 50.1]]);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// The header's name of the x column (default: x, lon, long, lng, longitude or easting).
    pub x_column: Option<String>,
    /// The header's name of the y column (default: y, lat, latitude or northing).
    pub y_column: Option<String>,
    /// Numbers are written with a decimal comma (`0,5`): fields must then be separated by
    /// `;`, tabs or white space.
    pub decimal_comma: bool,
    /// LAS/LAZ: only the points of these classification codes (2 ground, 6 building, …).
    /// Refused for the other formats, which have no classes.
    pub classes: Option<Vec<u8>>,
    /// Only every n-th point (the first, the (n+1)-th, …) of those read (and kept by
    /// `classes`).
    pub every: Option<NonZeroUsize>,
    /// The CRS of the points, stated: it replaces what the file says (or that it says
    /// nothing).
    pub crs: Option<Crs>,
    /// Delimited text: read a weight for each point too (see [`WeightColumn`]). Refused for
    /// the other formats.
    pub weights: Option<WeightColumn>,
}

/// Where a point's weight is in delimited text, and whether it is written as a radius.
///
/// The column: the one named [`name`](Self::name) in the header; else one named `w` or
/// `weight` (with [`radius`](Self::radius): `r` or `radius`); else the one left when a
/// header or line has three fields (the third without a header). A weight is any finite
/// number, negative ones included; a radius is `≥ 0` and gives the weight `r²` (rounded to
/// the nearest double). NaN or an infinity is an error naming the line.
///
/// ```
/// use alphashade_core::io::read::{read_with, InputFormat, ReadOptions, WeightColumn};
/// let weights = ReadOptions { weights: Some(WeightColumn::default()), ..Default::default() };
/// let file = read_with("0 0 1.5\n1 0 -2\n".as_bytes(), "w.txt", InputFormat::Text, &weights).unwrap();
/// assert_eq!(file.weights, Some(vec![1.5, -2.0]));
/// let radii = ReadOptions { weights: Some(WeightColumn { radius: true, name: None }), ..Default::default() };
/// let file = read_with("id,radius,x,y\n7,3,0,0\n".as_bytes(), "r.csv", InputFormat::Text, &radii).unwrap();
/// assert_eq!((file.points, file.weights), (vec![[0.0, 0.0]], Some(vec![9.0])));
/// let bad = read_with("0 0 1\n1 0 nan\n".as_bytes(), "w.txt", InputFormat::Text, &weights).unwrap_err();
/// assert_eq!(bad.to_string(), "w.txt:2: weight NaN is not a finite number");
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct WeightColumn {
    /// The header's name of the column (default: `w`/`weight`, or `r`/`radius`).
    pub name: Option<String>,
    /// The column holds radii `r ≥ 0`: the weight is `r²`.
    pub radius: bool,
}

/// The points of a file and the CRS it came with.
#[derive(Debug, Clone, PartialEq)]
pub struct PointFile {
    /// The coordinates, in input order.
    pub points: Vec<[f64; 2]>,
    /// The file's CRS (a GeoJSON `crs` member, a LAS header's), or the one stated in the
    /// [`ReadOptions`]; `None` when neither says.
    pub crs: Option<Crs>,
    /// Each point's weight, when [`ReadOptions::weights`] asked for them.
    pub weights: Option<Vec<f64>>,
}

/// Why a field is no coordinate.
enum Refused {
    /// Not a number: why, to be said with the line.
    NotANumber(String),
    /// A number, but out of the coordinates' range: the whole message.
    OutOfRange(String),
}

/// A coordinate as written: a number whose decimal rounds to 0 (`1e-400`) is refused as out
/// of range like any other too small for the exact predicates, not read as 0.
fn parse_coordinate(field: &str) -> std::result::Result<f64, Refused> {
    let value: f64 = field
        .parse()
        .map_err(|_| Refused::NotANumber(format!("'{}' is not a number", shown(field))))?;
    if value != 0.0 {
        return Ok(value);
    }
    let mantissa = field
        .trim_start_matches(['+', '-'])
        .split(['e', 'E'])
        .next()
        .unwrap_or("");
    if mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b)) {
        return Err(Refused::OutOfRange(format!(
            "coordinate {} is out of range: exact predicates need 0 or a magnitude between \
             2^-142 (about 1.8e-43) and 2^201 (about 3.2e60); scale the data into that range",
            shown(field)
        )));
    }
    Ok(value)
}

/// Input formats.
///
/// ```
/// use alphashade_core::io::read::{read_points, InputFormat};
/// assert_eq!("csv".parse::<InputFormat>(), Ok(InputFormat::Text));
/// let ply = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nend_header\n1 2\n3 4\n";
/// assert_eq!(read_points(ply.as_bytes(), "p", InputFormat::Ply).unwrap(), vec![[1.0, 2.0], [3.0, 4.0]]);
/// let geojson = r#"{"type": "MultiPoint", "coordinates": [[5, 6], [7, 8]]}"#;
/// assert_eq!(read_points(geojson.as_bytes(), "g", InputFormat::GeoJson).unwrap().len(), 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputFormat {
    /// Delimited text: `x y` or `x,y` per line (or `;`, tabs), blank and `#` lines
    /// skipped. The first other line decides the layout for the whole file: its delimiter
    /// (`;`, else a tab, else `,`, else white space); whether it is a header (every field a
    /// name), and so which columns are x and y — by name from a header (`x`/`y`,
    /// `lon`/`lat`, `long`/`lat`, `lng`/`lat`, `longitude`/`latitude`,
    /// `easting`/`northing`, any case, or those [`ReadOptions`] names; two unnamed columns
    /// in order), else the first two. Every data line then has as many fields as that
    /// line. A decimal comma is read only when [`ReadOptions::decimal_comma`] says so. Line
    /// ends may be LF, CRLF or CR alone; a UTF-8 byte-order mark is skipped, UTF-16 refused.
    Text,
    /// GeoJSON: Point and MultiPoint geometries, features or collections of them.
    GeoJson,
    /// PLY with a `vertex` element carrying `x` and `y` properties.
    Ply,
    /// LAS 1.0–1.4 or LAZ (compressed LAS): x and y of every point, with the header's CRS
    /// (feature `las`).
    Las,
}

impl InputFormat {
    /// The format a file name's extension suggests (text when unknown).
    ///
    /// ```
    /// use alphashade_core::io::read::InputFormat;
    /// use std::path::Path;
    /// assert_eq!(InputFormat::from_path(Path::new("towns.GeoJSON")), InputFormat::GeoJson);
    /// assert_eq!(InputFormat::from_path(Path::new("scan.ply")), InputFormat::Ply);
    /// assert_eq!(InputFormat::from_path(Path::new("points.csv")), InputFormat::Text);
    /// ```
    pub fn from_path(path: &Path) -> InputFormat {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("geojson") | Some("json") => InputFormat::GeoJson,
            Some("ply") => InputFormat::Ply,
            Some("las") | Some("laz") => InputFormat::Las,
            _ => InputFormat::Text,
        }
    }

    /// Its name, as `--input-format` takes it.
    pub fn name(self) -> &'static str {
        match self {
            InputFormat::Text => "text",
            InputFormat::GeoJson => "geojson",
            InputFormat::Ply => "ply",
            InputFormat::Las => "las",
        }
    }
}

impl std::str::FromStr for InputFormat {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "text" | "txt" | "csv" | "xy" => Ok(InputFormat::Text),
            "geojson" | "json" => Ok(InputFormat::GeoJson),
            "ply" => Ok(InputFormat::Ply),
            "las" | "laz" => Ok(InputFormat::Las),
            _ => Err(format!(
                "unknown input format '{s}' (expected text, csv, geojson, ply, las or laz)"
            )),
        }
    }
}

/// Reads the points of a file (`-` is standard input), its format from the extension (from
/// the first bytes on standard input), with the default [`ReadOptions`].
///
/// ```
/// use alphashade_core::io::read::read_points_file;
/// let path = std::env::temp_dir().join(format!("alphashade-doc-{}.csv", std::process::id()));
/// std::fs::write(&path, "0 0\n1 0\n0.5 1\n").unwrap();
/// assert_eq!(read_points_file(&path).unwrap(), vec![[0.0, 0.0], [1.0, 0.0], [0.5, 1.0]]);
/// std::fs::remove_file(&path).unwrap();
/// let gone = read_points_file(&path).unwrap_err();
/// assert!(matches!(gone, alphashade_core::Error::Io { .. }) && gone.is_user_error());
/// ```
pub fn read_points_file(path: impl AsRef<Path>) -> Result<Vec<[f64; 2]>> {
    read_points_file_with(path.as_ref(), None, &ReadOptions::default())
}

/// [`read_points_file`] in a given format (`None`: from the extension, or the first bytes of
/// standard input) with `options`.
///
/// ```
/// use alphashade_core::io::read::{read_points_file_with, ReadOptions};
/// let path = std::env::temp_dir().join(format!("alphashade-doc-lonlat-{}.csv", std::process::id()));
/// std::fs::write(&path, "id,lon,lat\n7,10.5,50.1\n8,10.7,50.3\n").unwrap();
/// let points = read_points_file_with(&path, None, &ReadOptions::default()).unwrap();
/// assert_eq!(points, vec![[10.5, 50.1], [10.7, 50.3]]); // by name: lon, lat
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn read_points_file_with(
    path: &Path,
    format: Option<InputFormat>,
    options: &ReadOptions,
) -> Result<Vec<[f64; 2]>> {
    Ok(read_file(path, format, options)?.points)
}

/// The points of a file (`-` is standard input) and its CRS: [`read_points_file_with`]
/// with what the file says of its coordinates.
///
/// ```
/// use alphashade_core::io::read::{read_file, ReadOptions};
/// use alphashade_core::io::Crs;
/// let path = std::env::temp_dir().join(format!("alphashade-doc-crs-{}.geojson", std::process::id()));
/// let named = r#"{"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}},
///   "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [500000, 5500000]}}]}"#;
/// std::fs::write(&path, named).unwrap();
/// let file = read_file(&path, None, &ReadOptions::default()).unwrap();
/// assert_eq!((file.points, file.crs), (vec![[500000.0, 5500000.0]], Some(Crs::Epsg(25832))));
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn read_file(
    path: &Path,
    format: Option<InputFormat>,
    options: &ReadOptions,
) -> Result<PointFile> {
    if path.as_os_str() == "-" {
        let mut stdin = std::io::stdin().lock();
        let format = match format {
            Some(f) => f,
            None => sniff(&mut stdin).map_err(|e| Error::io(path, e))?,
        };
        return read_with(stdin, "<stdin>", format, options);
    }
    let name = path.display().to_string();
    if path.is_dir() {
        return Err(Error::Usage(format!(
            "{name}: is a directory, not a point file"
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let format = format.unwrap_or_else(|| InputFormat::from_path(path));
    #[cfg(feature = "las")]
    if format == InputFormat::Las {
        refuse_weights(&name, format, options)?;
        let reader = std::io::BufReader::with_capacity(1 << 20, file);
        return finish(
            las::read_las(reader, &name, options)?,
            &name,
            format,
            options,
        );
    }
    let reader = std::io::BufReader::with_capacity(1 << 20, file);
    read_with(reader, &name, format, options)
}

/// Reads the points of a file block by block without holding them all: `sink` is handed
/// each block in input order (kept by the classes, thinned as [`ReadOptions`] say), and the
/// file's CRS (or the stated one) is returned. Delimited text and LAS/LAZ stream; GeoJSON
/// and PLY are read whole and handed over as one block. Weights are refused (they need the
/// points they belong to), and so is standard input; no points at all is an error, as for
/// [`read_file`].
///
/// ```
/// use alphashade_core::io::read::{read_blocks, ReadOptions};
/// let path = std::env::temp_dir().join(format!("alphashade-doc-blocks-{}.csv", std::process::id()));
/// std::fs::write(&path, "x,y\n0,0\n1,0\n0.5,1\n").unwrap();
/// let (mut count, mut sum) = (0, 0.0);
/// read_blocks(&path, None, &ReadOptions::default(), &mut |block| {
///     count += block.len();
///     sum += block.iter().map(|p| p[0]).sum::<f64>();
///     Ok(())
/// })
/// .unwrap();
/// assert_eq!((count, sum), (3, 1.5));
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn read_blocks(
    path: &Path,
    format: Option<InputFormat>,
    options: &ReadOptions,
    sink: &mut dyn FnMut(&[[f64; 2]]) -> Result<()>,
) -> Result<Option<Crs>> {
    let name = path.display().to_string();
    if path.as_os_str() == "-" {
        return Err(Error::Usage(
            "standard input cannot be read block by block twice: give a file".into(),
        ));
    }
    if options.weights.is_some() {
        return Err(Error::Usage(format!(
            "{name}: weights are not read block by block"
        )));
    }
    let format = format.unwrap_or_else(|| InputFormat::from_path(path));
    if options.classes.is_some() && format != InputFormat::Las {
        return Err(Error::Usage(format!(
            "{name}: classes (--class) are LAS/LAZ point classifications: this input is {}",
            format.name()
        )));
    }
    if path.is_dir() {
        return Err(Error::Usage(format!(
            "{name}: is a directory, not a point file"
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let reader = std::io::BufReader::with_capacity(1 << 20, file);
    let mut any = false;
    let crs = match format {
        InputFormat::Text => {
            // Thinning counts the points of the whole file, across blocks.
            let (every, mut seen) = (options.every.map_or(1, |n| n.get()), 0usize);
            let mut kept = Vec::new();
            text::stream_text(reader, &name, options, &mut |block, _, _| {
                kept.clear();
                let first = (every - seen % every) % every;
                kept.extend(block.iter().skip(first).step_by(every));
                seen += block.len();
                any |= !kept.is_empty();
                match kept.is_empty() {
                    true => Ok(()),
                    false => sink(&kept),
                }
            })?;
            None
        }
        #[cfg(feature = "las")]
        InputFormat::Las => las::stream_las(reader, &name, options, &mut |block, _| {
            any |= !block.is_empty();
            match block.is_empty() {
                true => Ok(()),
                false => sink(block),
            }
        })?,
        _ => {
            let file = read_with(reader, &name, format, options)?;
            sink(&file.points)?;
            return Ok(file.crs);
        }
    };
    if !any {
        return Err(Error::NoPoints { source_name: name });
    }
    Ok(options.crs.clone().or(crs))
}

/// The format of a stream without a name, from its first bytes: JSON (GeoJSON) opens with
/// `{`, PLY with `ply`, LAS and LAZ with `LASF`; anything else is text. Nothing is consumed.
///
/// ```
/// use alphashade_core::io::read::{sniff, InputFormat};
/// assert_eq!(sniff(&mut &b"  {\"type\": \"Point\"}"[..]).unwrap(), InputFormat::GeoJson);
/// assert_eq!(sniff(&mut &b"ply\nformat ascii 1.0\n"[..]).unwrap(), InputFormat::Ply);
/// assert_eq!(sniff(&mut &b"0 0\n1 1\n"[..]).unwrap(), InputFormat::Text);
/// ```
pub fn sniff<R: BufRead>(reader: &mut R) -> std::io::Result<InputFormat> {
    let head = reader.fill_buf()?;
    let start = head.strip_prefix(b"\xef\xbb\xbf").unwrap_or(head); // a BOM
    let first = start.iter().position(|b| !b.is_ascii_whitespace());
    Ok(match first.map(|i| &start[i..]) {
        Some(rest) if rest.starts_with(b"{") => InputFormat::GeoJson,
        Some(rest) if rest.starts_with(b"ply") => InputFormat::Ply,
        _ if head.starts_with(b"LASF") => InputFormat::Las,
        _ => InputFormat::Text,
    })
}

/// Reads points from any reader. `source_name` appears in error messages.
///
/// ```
/// use alphashade_core::io::read::{read_points, InputFormat};
/// let text = "x,y,z\n0,0,7\n# a comment\n1,0,8\n\n0.5,1,9\n"; // columns by name
/// let pts = read_points(text.as_bytes(), "example", InputFormat::Text).unwrap();
/// assert_eq!(pts, vec![[0.0, 0.0], [1.0, 0.0], [0.5, 1.0]]);
/// let err = read_points("0 0\n1 one\n".as_bytes(), "example", InputFormat::Text).unwrap_err();
/// assert_eq!(err.to_string(), "example:2: '1 one' is not a pair of numbers: 'one' is not a number");
/// ```
pub fn read_points<R: BufRead>(
    reader: R,
    source_name: &str,
    format: InputFormat,
) -> Result<Vec<[f64; 2]>> {
    read_points_with(reader, source_name, format, &ReadOptions::default())
}

/// [`read_points`] with `options` (see [`ReadOptions`]).
pub fn read_points_with<R: BufRead>(
    reader: R,
    source_name: &str,
    format: InputFormat,
    options: &ReadOptions,
) -> Result<Vec<[f64; 2]>> {
    Ok(read_with(reader, source_name, format, options)?.points)
}

/// The points and the CRS of a stream (a LAS stream is read into memory first: its
/// reader seeks).
pub fn read_with<R: BufRead>(
    mut reader: R,
    source_name: &str,
    format: InputFormat,
    options: &ReadOptions,
) -> Result<PointFile> {
    if options.classes.is_some() && format != InputFormat::Las {
        return Err(Error::Usage(format!(
            "{source_name}: classes (--class) are LAS/LAZ point classifications: this input is {}",
            format.name()
        )));
    }
    refuse_weights(source_name, format, options)?;
    let file = match format {
        InputFormat::Text => text::read_text(reader, source_name, options)?,
        InputFormat::GeoJson => geojson::read_geojson(reader, source_name, options.crs.is_some())?,
        InputFormat::Ply => PointFile {
            points: ply::read_ply(reader, source_name)?,
            crs: None,
            weights: None,
        },
        #[cfg(feature = "las")]
        InputFormat::Las => {
            let mut bytes = Vec::new();
            reader
                .read_to_end(&mut bytes)
                .map_err(|e| Error::io(source_name, e))?;
            las::read_las(std::io::Cursor::new(bytes), source_name, options)?
        }
        #[cfg(not(feature = "las"))]
        InputFormat::Las => {
            let _ = &mut reader;
            return Err(Error::Usage(format!(
                "{source_name}: LAS/LAZ input needs alphashade's `las` feature"
            )));
        }
    };
    finish(file, source_name, format, options)
}

/// Weights are a column of delimited text: asked of another format, an error.
fn refuse_weights(source_name: &str, format: InputFormat, options: &ReadOptions) -> Result<()> {
    if options.weights.is_some() && format != InputFormat::Text {
        return Err(Error::Usage(format!(
            "{source_name}: weights (--weights, --radii) are read from a column of delimited \
             text: this input is {}",
            format.name()
        )));
    }
    Ok(())
}

/// What every format does after reading: thinning (LAS thins as it reads), the stated CRS,
/// and no empty point sets.
fn finish(
    mut file: PointFile,
    source_name: &str,
    format: InputFormat,
    options: &ReadOptions,
) -> Result<PointFile> {
    if let (Some(n), false) = (options.every, format == InputFormat::Las) {
        file.points = file.points.into_iter().step_by(n.get()).collect();
        if let Some(weights) = file.weights.take() {
            file.weights = Some(weights.into_iter().step_by(n.get()).collect());
        }
    }
    if options.crs.is_some() {
        file.crs = options.crs.clone();
    }
    if file.points.is_empty() {
        return Err(Error::NoPoints {
            source_name: source_name.into(),
        });
    }
    Ok(file)
}

pub(super) fn parse_error(source_name: &str, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        source_name: source_name.into(),
        line,
        message: message.into(),
    }
}

pub(super) fn checked(source_name: &str, line: usize, x: f64, y: f64) -> Result<[f64; 2]> {
    check_coordinate(x).map_err(|e| e.at(source_name, line))?;
    check_coordinate(y).map_err(|e| e.at(source_name, line))?;
    // +0.0: -0.0 and 0.0 are one position.
    Ok([x + 0.0, y + 0.0])
}

/// What a line was shown as in a message: at most 60 characters.
/// What comes first in a file: a UTF-16 byte-order mark is refused, a UTF-8 one skipped.
pub(super) fn skip_byte_order_mark(first: &mut Vec<u8>, source_name: &str) -> Result<()> {
    if first.starts_with(&[0xEF, 0xBB, 0xBF]) {
        first.drain(..3);
    } else if first.starts_with(&[0xFF, 0xFE]) || first.starts_with(&[0xFE, 0xFF]) {
        return Err(parse_error(
            source_name,
            1,
            "UTF-16 text (it starts with a UTF-16 byte-order mark): save it as UTF-8, e.g. \
             iconv -f UTF-16 -t UTF-8",
        ));
    }
    Ok(())
}

/// Text as a message shows it: at most 60 characters (then `…`), control and invisible
/// characters (a BOM, a zero-width space, a no-break space, …) escaped as `\u{…}`, so
/// what is wrong with a line can be seen.
///
/// ```
/// use alphashade_core::io::read::shown;
/// assert_eq!(shown("1,5"), "1,5");
/// assert_eq!(shown("\u{feff}0\t1\u{a0}"), "\\u{feff}0\\u{9}1\\u{a0}");
/// assert_eq!(shown(&"9".repeat(70)).chars().count(), 61);
/// ```
pub fn shown(s: &str) -> String {
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i == 60 {
            out.push('…');
            break;
        }
        if is_invisible(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    out
}

/// Control characters and the ones that print as nothing or as a plain space.
fn is_invisible(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{a0}' | '\u{ad}' | '\u{200b}'..='\u{200f}' | '\u{2028}'..='\u{202f}'
                | '\u{2060}'..='\u{2064}' | '\u{feff}' | '\u{fffd}'
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1e-400 is refused as 1e-300 is, not read as 0.
    #[test]
    fn underflowing_coordinates_are_out_of_range() {
        let read = |t: &str| {
            read_points(t.as_bytes(), "u", InputFormat::Text)
                .unwrap_err()
                .to_string()
        };
        for tiny in ["1e-300", "1e-400", "-2.5e-999"] {
            let e = read(&format!("0 0\n1 0\n0 {tiny}\n"));
            assert!(
                e.starts_with("u:3: coordinate") && e.contains("out of range"),
                "{tiny}: {e}"
            );
        }
        assert_eq!(
            read_points("0 0e-400\n".as_bytes(), "u", InputFormat::Text).unwrap(),
            vec![[0.0, 0.0]]
        );
    }
}
