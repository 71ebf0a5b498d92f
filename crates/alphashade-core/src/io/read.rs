//! Point readers: plain text / CSV (streaming), GeoJSON (Point and MultiPoint features) and
//! PLY (ascii and binary little-endian). Every error names the source and the line (or
//! feature); indices are 0-based over the points in input order.

use std::io::{BufRead, Read};
use std::path::Path;

use crate::error::{Error, Result};
use crate::triangulation::check_coordinate;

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
    /// `x y` or `x,y` per line (also `;` and tabs); blank and `#` lines skipped; a
    /// non-numeric first line is a header; extra columns ignored.
    Text,
    /// GeoJSON: Point and MultiPoint geometries, features or collections of them.
    GeoJson,
    /// PLY with a `vertex` element carrying `x` and `y` properties.
    Ply,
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
            _ => InputFormat::Text,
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
            _ => Err(format!(
                "unknown input format '{s}' (expected text, csv, geojson or ply)"
            )),
        }
    }
}

/// Reads the points of a file (`-` is standard input) in `format` (by extension if `None`).
///
/// ```
/// use alphashade_core::io::read::read_points_file;
/// let path = std::env::temp_dir().join(format!("alphashade-doc-{}.csv", std::process::id()));
/// std::fs::write(&path, "0 0\n1 0\n0.5 1\n").unwrap();
/// assert_eq!(read_points_file(&path, None).unwrap(), vec![[0.0, 0.0], [1.0, 0.0], [0.5, 1.0]]);
/// std::fs::remove_file(&path).unwrap();
/// let gone = read_points_file(&path, None).unwrap_err();
/// assert!(matches!(gone, alphashade_core::Error::Io { .. }) && gone.is_user_error());
/// ```
pub fn read_points_file(path: &Path, format: Option<InputFormat>) -> Result<Vec<[f64; 2]>> {
    if path.as_os_str() == "-" {
        let stdin = std::io::stdin();
        return read_points(stdin.lock(), "<stdin>", format.unwrap_or(InputFormat::Text));
    }
    let name = path.display().to_string();
    if path.is_dir() {
        return Err(Error::Usage(format!(
            "{name}: is a directory, not a point file"
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let reader = std::io::BufReader::with_capacity(1 << 20, file);
    read_points(
        reader,
        &name,
        format.unwrap_or_else(|| InputFormat::from_path(path)),
    )
}

/// Reads points from any reader. `source_name` appears in error messages.
///
/// ```
/// use alphashade_core::io::read::{read_points, InputFormat};
/// let text = "x,y\n0,0\n# a comment\n1,0\n\n0.5,1,extra columns are ignored\n";
/// let pts = read_points(text.as_bytes(), "example", InputFormat::Text).unwrap();
/// assert_eq!(pts, vec![[0.0, 0.0], [1.0, 0.0], [0.5, 1.0]]);
/// let err = read_points("0 0\n1 one\n".as_bytes(), "example", InputFormat::Text).unwrap_err();
/// assert_eq!(err.to_string(), "example:2: '1 one' is not a pair of numbers");
/// ```
pub fn read_points<R: BufRead>(
    reader: R,
    source_name: &str,
    format: InputFormat,
) -> Result<Vec<[f64; 2]>> {
    let points = match format {
        InputFormat::Text => read_text(reader, source_name)?,
        InputFormat::GeoJson => read_geojson(reader, source_name)?,
        InputFormat::Ply => read_ply(reader, source_name)?,
    };
    if points.is_empty() {
        return Err(Error::NoPoints {
            source_name: source_name.into(),
        });
    }
    Ok(points)
}

fn parse_error(source_name: &str, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        source_name: source_name.into(),
        line,
        message: message.into(),
    }
}

fn checked(source_name: &str, line: usize, x: f64, y: f64) -> Result<[f64; 2]> {
    check_coordinate(x).map_err(|e| e.at(source_name, line))?;
    check_coordinate(y).map_err(|e| e.at(source_name, line))?;
    // +0.0: -0.0 and 0.0 are one position.
    Ok([x + 0.0, y + 0.0])
}

/// What a line was shown as in a message: at most 60 characters.
fn shown(s: &str) -> String {
    let mut out: String = s.chars().take(60).collect();
    if out.len() < s.len() {
        out.push('…');
    }
    out
}

/// Text is read in blocks of whole lines, a few blocks per core parsed side by side and
/// joined in order, so memory stays bounded (the reader streams) while the number parsing
/// — most of the reading time — uses every core. Errors name the first bad line of the
/// file, as a line-by-line reader would.
fn read_text<R: BufRead>(mut reader: R, source_name: &str) -> Result<Vec<[f64; 2]>> {
    // 1 MiB blocks, four a core at a time: a file of a few megabytes (1e5 points) is
    // already parsed on every core.
    const BLOCK: usize = 1 << 20;
    let in_flight = 4 * crate::parallel::threads();
    let mut points = Vec::new();
    let mut lines_before = 0usize;
    let mut seen_data = false; // a non-comment line: no header after it
    let mut carry: Vec<u8> = Vec::new(); // a line cut by the end of a block
    let mut done = false;
    while !done {
        // Up to `in_flight` blocks, each ending at a line end.
        let mut blocks: Vec<Vec<u8>> = Vec::with_capacity(in_flight);
        while blocks.len() < in_flight && !done {
            let mut block = std::mem::take(&mut carry);
            block.reserve(BLOCK);
            let before = block.len();
            (&mut reader)
                .take(BLOCK as u64)
                .read_to_end(&mut block)
                .map_err(|e| Error::io(source_name, e))?;
            if block.len() == before {
                done = true;
            } else if let Some(end) = block[before..].iter().rposition(|&b| b == b'\n') {
                // Only the bytes just read: the carry has no line end (a line longer than
                // many blocks is scanned once, not once a block).
                carry = block.split_off(before + end + 1);
            } else {
                carry = std::mem::take(&mut block); // one line longer than a block
                continue;
            }
            if !block.is_empty() {
                blocks.push(block);
            }
        }
        if done && !carry.is_empty() {
            blocks.push(std::mem::take(&mut carry));
        }
        for parsed in crate::parallel::map_each(&blocks, |b| parse_text_block(b)) {
            let at = |line: usize| lines_before + line;
            if let Some((line, header)) = &parsed.first_non_number {
                // Only the file's first non-comment line may be a header.
                if seen_data || !is_header(header) {
                    return Err(parse_error(
                        source_name,
                        at(*line),
                        format!("'{}' is not a pair of numbers", shown(header)),
                    ));
                }
            }
            if let Some((line, message)) = parsed.error {
                return Err(match message {
                    BlockError::Parse(message) => parse_error(source_name, at(line), message),
                    BlockError::Coordinate(e) => e.at(source_name, at(line)),
                });
            }
            seen_data |= parsed.first_data_line.is_some() || parsed.first_non_number.is_some();
            points.extend_from_slice(&parsed.points);
            lines_before += parsed.lines;
        }
    }
    Ok(points)
}

/// One block of text lines, parsed.
struct TextBlock {
    points: Vec<[f64; 2]>,
    lines: usize,
    /// The block's first line with data, 1-based within the block.
    first_data_line: Option<usize>,
    /// The first line with fields that are not numbers, if it is the block's first
    /// non-comment line (a header, if it is also the file's): its line and text.
    first_non_number: Option<(usize, String)>,
    /// The first error: its line and what.
    error: Option<(usize, BlockError)>,
}

enum BlockError {
    Parse(String),
    Coordinate(crate::triangulation::CoordinateError),
}

fn parse_text_block(block: &[u8]) -> TextBlock {
    let mut out = TextBlock {
        points: Vec::with_capacity(block.len() / 24),
        lines: 0,
        first_data_line: None,
        first_non_number: None,
        error: None,
    };
    // One UTF-8 check for the whole block; if it fails, the lines before the bad one are
    // parsed (an error among them comes first) and the bad one is reported after them.
    let (text, bad_line_follows) = match std::str::from_utf8(block) {
        Ok(text) => (text, false),
        Err(e) => {
            let cut = block[..e.valid_up_to()]
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |end| end + 1);
            (std::str::from_utf8(&block[..cut]).unwrap_or_default(), true)
        }
    };
    // ASCII text (nearly every point file) is split byte by byte; other text by `char`.
    let fields = if text.is_ascii() {
        first_two_fields_ascii
    } else {
        first_two_fields
    };
    let mut non_comment_lines = 0usize;
    for line in text.split_inclusive('\n') {
        out.lines += 1;
        let line_no = out.lines;
        let fail = |out: &mut TextBlock, e: BlockError| out.error = Some((line_no, e));
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        non_comment_lines += 1;
        let (Some(a), Some(b)) = fields(line) else {
            let message = format!(
                "expected two coordinates 'x y' or 'x,y', got '{}'",
                shown(line)
            );
            fail(&mut out, BlockError::Parse(message));
            return out;
        };
        match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(x), Ok(y)) => {
                let coordinate = check_coordinate(x).and_then(|_| check_coordinate(y));
                if let Err(e) = coordinate {
                    fail(&mut out, BlockError::Coordinate(e));
                    return out;
                }
                out.first_data_line.get_or_insert(line_no);
                // +0.0: -0.0 and 0.0 are one position.
                out.points.push([x + 0.0, y + 0.0]);
            }
            _ if non_comment_lines == 1 => {
                // Maybe the file's header: the caller decides, knowing what came before.
                out.first_non_number = Some((line_no, line.to_string()));
            }
            _ => {
                let message = format!("'{}' is not a pair of numbers", shown(line));
                fail(&mut out, BlockError::Parse(message));
                return out;
            }
        }
    }
    if bad_line_follows {
        out.lines += 1;
        out.error = Some((
            out.lines,
            BlockError::Parse("not UTF-8 text (is this a binary file?)".into()),
        ));
    }
    out
}

/// Fields are separated by commas, semicolons or white space.
fn is_separator(c: char) -> bool {
    c == ',' || c == ';' || c.is_whitespace()
}

/// The first two fields of a line.
fn first_two_fields(line: &str) -> (Option<&str>, Option<&str>) {
    let mut fields = line.split(is_separator).filter(|f| !f.is_empty());
    (fields.next(), fields.next())
}

/// [`first_two_fields`] of an ASCII line, byte by byte (the `char` splitter was most of
/// the reading time). ASCII white space as `char::is_whitespace` has it: with `\x0B`.
fn first_two_fields_ascii(line: &str) -> (Option<&str>, Option<&str>) {
    const SEPARATORS: [bool; 256] = {
        let mut table = [false; 256];
        let mut i = 0;
        while i < 256 {
            table[i] = matches!(
                i as u8,
                b',' | b';' | b' ' | b'\t' | b'\n' | 0x0B | 0x0C | b'\r'
            );
            i += 1;
        }
        table
    };
    let bytes = line.as_bytes();
    let separator = |b: u8| SEPARATORS[b as usize];
    let mut fields = [None, None];
    let mut i = 0;
    for field in &mut fields {
        while i < bytes.len() && separator(bytes[i]) {
            i += 1;
        }
        let start = i;
        while i < bytes.len() && !separator(bytes[i]) {
            i += 1;
        }
        if start < i {
            *field = Some(&line[start..i]);
        }
    }
    (fields[0], fields[1])
}

/// A header names its columns: no field of it parses as a number.
fn is_header(line: &str) -> bool {
    line.split(is_separator)
        .filter(|f| !f.is_empty())
        .all(|f| f.parse::<f64>().is_err() && f.chars().any(|c| c.is_alphabetic()))
}

fn read_geojson<R: Read>(mut reader: R, source_name: &str) -> Result<Vec<[f64; 2]>> {
    let mut text = String::new();
    reader
        .read_to_string(&mut text)
        .map_err(|e| parse_error(source_name, 1, format!("cannot read GeoJSON: {e}")))?;
    let gj: geojson::GeoJson = text
        .parse()
        .map_err(|e| parse_error(source_name, 1, format!("invalid GeoJSON: {e}")))?;
    let mut points = Vec::new();
    let push_geometry = |g: &geojson::Geometry,
                         item: usize,
                         points: &mut Vec<[f64; 2]>|
     -> Result<()> {
        let position = |p: &Vec<f64>, points: &mut Vec<[f64; 2]>| -> Result<()> {
            if p.len() < 2 {
                return Err(parse_error(
                    source_name,
                    item,
                    "a position needs two coordinates",
                ));
            }
            points.push(checked(source_name, item, p[0], p[1])?);
            Ok(())
        };
        match &g.value {
            geojson::Value::Point(p) => position(p, points),
            geojson::Value::MultiPoint(ps) => ps.iter().try_for_each(|p| position(p, points)),
            other => Err(parse_error(
                source_name,
                item,
                format!(
                    "feature {item}: geometry type {} is not supported (expected Point or MultiPoint)",
                    other.type_name()
                ),
            )),
        }
    };
    match &gj {
        geojson::GeoJson::Geometry(g) => push_geometry(g, 1, &mut points)?,
        geojson::GeoJson::Feature(f) => {
            if let Some(g) = &f.geometry {
                push_geometry(g, 1, &mut points)?;
            }
        }
        geojson::GeoJson::FeatureCollection(fc) => {
            for (i, f) in fc.features.iter().enumerate() {
                if let Some(g) = &f.geometry {
                    push_geometry(g, i + 1, &mut points)?;
                }
            }
        }
    }
    Ok(points)
}

#[derive(Clone, Copy)]
enum PlyType {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl PlyType {
    fn parse(s: &str) -> Option<PlyType> {
        Some(match s {
            "char" | "int8" => PlyType::I8,
            "uchar" | "uint8" => PlyType::U8,
            "short" | "int16" => PlyType::I16,
            "ushort" | "uint16" => PlyType::U16,
            "int" | "int32" => PlyType::I32,
            "uint" | "uint32" => PlyType::U32,
            "float" | "float32" => PlyType::F32,
            "double" | "float64" => PlyType::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            PlyType::I8 | PlyType::U8 => 1,
            PlyType::I16 | PlyType::U16 => 2,
            PlyType::I32 | PlyType::U32 | PlyType::F32 => 4,
            PlyType::F64 => 8,
        }
    }
    fn read_le(self, b: &[u8]) -> f64 {
        match self {
            PlyType::I8 => b[0] as i8 as f64,
            PlyType::U8 => b[0] as f64,
            PlyType::I16 => i16::from_le_bytes([b[0], b[1]]) as f64,
            PlyType::U16 => u16::from_le_bytes([b[0], b[1]]) as f64,
            PlyType::I32 => i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            PlyType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            PlyType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            PlyType::F64 => f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]),
        }
    }
}

fn read_ply<R: BufRead>(mut reader: R, source_name: &str) -> Result<Vec<[f64; 2]>> {
    let mut line = String::new();
    let mut line_no = 0usize;
    let next_line = |reader: &mut R, line: &mut String, line_no: &mut usize| -> Result<bool> {
        line.clear();
        *line_no += 1;
        let mut raw = Vec::new();
        let n = reader
            .read_until(b'\n', &mut raw)
            .map_err(|e| Error::io(source_name, e))?;
        *line = String::from_utf8(raw)
            .map_err(|_| parse_error(source_name, *line_no, "PLY header is not text"))?;
        Ok(n > 0)
    };
    if !next_line(&mut reader, &mut line, &mut line_no)? || line.trim() != "ply" {
        return Err(parse_error(
            source_name,
            1,
            "not a PLY file (first line must be 'ply')",
        ));
    }
    let mut binary = false;
    let mut vertex_count: Option<usize> = None;
    let mut in_vertex = false;
    let mut vertex_first = true;
    let mut props: Vec<(String, PlyType)> = Vec::new();
    loop {
        if !next_line(&mut reader, &mut line, &mut line_no)? {
            return Err(parse_error(
                source_name,
                line_no,
                "PLY header has no end_header",
            ));
        }
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["format", "ascii", _] => binary = false,
            ["format", "binary_little_endian", _] => binary = true,
            ["format", f, _] => {
                return Err(parse_error(
                    source_name,
                    line_no,
                    format!("PLY format '{f}' is not supported (ascii or binary_little_endian)"),
                ))
            }
            ["element", name, count] => {
                in_vertex = *name == "vertex";
                if in_vertex {
                    vertex_count = Some(count.parse().map_err(|_| {
                        parse_error(source_name, line_no, format!("bad vertex count '{count}'"))
                    })?);
                } else if vertex_count.is_none() {
                    vertex_first = false;
                }
            }
            ["property", "list", ..] if in_vertex => {
                return Err(parse_error(
                    source_name,
                    line_no,
                    "list properties on vertices are not supported",
                ))
            }
            ["property", ty, name] if in_vertex => {
                let ty = PlyType::parse(ty).ok_or_else(|| {
                    parse_error(source_name, line_no, format!("unknown PLY type '{ty}'"))
                })?;
                props.push((name.to_string(), ty));
            }
            ["end_header"] => break,
            _ => {}
        }
    }
    let count = vertex_count
        .ok_or_else(|| parse_error(source_name, line_no, "PLY has no vertex element"))?;
    if !vertex_first {
        return Err(parse_error(
            source_name,
            line_no,
            "the vertex element must come first",
        ));
    }
    let col = |n: &str| props.iter().position(|(p, _)| p == n);
    let (Some(ix), Some(iy)) = (col("x"), col("y")) else {
        return Err(parse_error(
            source_name,
            line_no,
            "PLY vertices need x and y properties",
        ));
    };
    let mut points = Vec::with_capacity(count.min(1 << 24));
    if binary {
        let stride: usize = props.iter().map(|p| p.1.size()).sum();
        let offset = |i: usize| props[..i].iter().map(|p| p.1.size()).sum::<usize>();
        let (ox, oy) = (offset(ix), offset(iy));
        let mut rec = vec![0u8; stride];
        for v in 0..count {
            reader.read_exact(&mut rec).map_err(|_| {
                parse_error(
                    source_name,
                    line_no + 1,
                    format!("PLY ends after {v} of {count} vertices"),
                )
            })?;
            let x = props[ix].1.read_le(&rec[ox..]);
            let y = props[iy].1.read_le(&rec[oy..]);
            points.push(checked(source_name, v + 1, x, y)?);
        }
    } else {
        for v in 0..count {
            if !next_line(&mut reader, &mut line, &mut line_no)? {
                return Err(parse_error(
                    source_name,
                    line_no,
                    format!("PLY ends after {v} of {count} vertices"),
                ));
            }
            let fields: Vec<&str> = line.split_whitespace().collect();
            let get = |i: usize| -> Result<f64> {
                fields
                    .get(i)
                    .and_then(|f| f.parse::<f64>().ok())
                    .ok_or_else(|| {
                        parse_error(
                            source_name,
                            line_no,
                            format!("'{}' is not a PLY vertex", shown(line.trim())),
                        )
                    })
            };
            points.push(checked(source_name, line_no, get(ix)?, get(iy)?)?);
        }
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(s: &str) -> Result<Vec<[f64; 2]>> {
        read_points(s.as_bytes(), "t", InputFormat::Text)
    }

    #[test]
    fn text_forms() {
        assert_eq!(text("1 2\n3\t4\r\n5,6\n7;8\n").unwrap().len(), 4);
        assert_eq!(text("x y z\n1 2 3\n").unwrap(), vec![[1.0, 2.0]]);
        assert_eq!(text("# c\n\n -0 0\n").unwrap(), vec![[0.0, 0.0]]);
        assert!(text("-0 0\n").unwrap()[0][0].is_sign_positive());
    }

    /// Files longer than a block: lines cut at block ends, errors and headers located in
    /// the file, not the block.
    #[test]
    fn text_in_many_blocks() {
        let lines = 700_000; // ~10 MB: three blocks
        let mut body = String::from("# made by a test\nx,y\n");
        for i in 0..lines {
            body.push_str(&format!("{} {}\n", i, i as f64 * 0.5));
        }
        let all = text(&body).unwrap();
        assert_eq!(all.len(), lines);
        assert!(all
            .iter()
            .enumerate()
            .all(|(i, p)| *p == [i as f64, i as f64 * 0.5]));
        // No final newline.
        assert_eq!(text(body.trim_end()).unwrap().len(), lines);
        // An error deep in a later block names its line in the file.
        let bad = body.replacen("600000 300000\n", "600000 three\n", 1);
        let e = text(&bad).unwrap_err().to_string();
        assert_eq!(
            e, "t:600003: '600000 three' is not a pair of numbers",
            "{e}"
        );
        // A header is only a header first.
        let late = body.replacen("500000 250000\n", "x,y\n", 1);
        assert_eq!(
            text(&late).unwrap_err().to_string(),
            "t:500003: 'x,y' is not a pair of numbers"
        );
        // The first error in the file wins over a later one in another block.
        let two = bad.replacen("10 5\n", "10 nan\n", 1);
        let e = text(&two).unwrap_err().to_string();
        assert!(e.starts_with("t:13:"), "{e}");
        // A line longer than a block.
        let long = format!("{}\n0 0\n", "9".repeat(5 << 20));
        assert!(text(&long).unwrap_err().to_string().starts_with("t:1:"));
    }

    /// The ASCII splitter and the `char` one agree, separators and white space alike
    /// (`\x0B` and `\x0C` are white space to `char::is_whitespace`).
    #[test]
    fn ascii_fields_equal_char_fields() {
        for line in [
            "1 2",
            "1,2",
            "1;2",
            "1\t2",
            "1\x0B2",
            "1\x0C2",
            " ,;1,,;2;3",
            "1",
            "",
            ",;",
            "1 ,",
            "a b c",
            "1e5\r\n-2",
            "x,y,z",
        ] {
            assert_eq!(
                first_two_fields_ascii(line),
                first_two_fields(line),
                "{line:?}"
            );
        }
        // Non-ASCII white space separates on the `char` path (a block with it takes that path).
        assert_eq!(
            text("1\u{a0}2\n3\u{3000}4\n").unwrap(),
            vec![[1.0, 2.0], [3.0, 4.0]]
        );
    }

    /// Bytes that are not UTF-8 are reported on their line, after the lines before them
    /// (an error among those first).
    #[test]
    fn non_utf8_named_on_its_line() {
        let e = read_points(&b"1 2\n3 4\n5 \xff\n7 8\n"[..], "b", InputFormat::Text).unwrap_err();
        assert!(e.to_string().starts_with("b:3:"), "{e}");
        assert!(e.to_string().contains("UTF-8"), "{e}");
        let e = read_points(&b"1 2\n3 x\n5 \xff\n"[..], "b", InputFormat::Text).unwrap_err();
        assert!(e.to_string().starts_with("b:2:"), "{e}");
        let e = read_points(&b"\xfe\n1 2\n"[..], "b", InputFormat::Text).unwrap_err();
        assert!(e.to_string().starts_with("b:1:"), "{e}");
    }

    #[test]
    fn text_errors_name_the_line() {
        let e = text("1 2\n3 x\n").unwrap_err().to_string();
        assert!(e.contains("t:2:"), "{e}");
        let e = text("1 2\nnan 4\n").unwrap_err().to_string();
        assert!(e.contains("t:2:") && e.contains("not a finite"), "{e}");
        let e = text("1 2\n3\n").unwrap_err().to_string();
        assert!(e.contains("t:2:"), "{e}");
        assert!(text("").unwrap_err().to_string().contains("no points"));
        assert!(text("x y\n").is_err());
        let e =
            read_points(&[0x31, 0x20, 0xff, 0xfe, 0x0a][..], "b", InputFormat::Text).unwrap_err();
        assert!(e.to_string().contains("b:1:"));
        // A header only on the first line.
        assert!(text("1 2\nx y\n").is_err());
        assert!(text("1 2\ninf 3\n").is_err());
    }

    #[test]
    fn geojson_points() {
        let gj = r#"{"type":"FeatureCollection","features":[
            {"type":"Feature","geometry":{"type":"Point","coordinates":[1,2]},"properties":{}},
            {"type":"Feature","geometry":{"type":"MultiPoint","coordinates":[[3,4],[5,6]]},"properties":{}}]}"#;
        let p = read_points(gj.as_bytes(), "g", InputFormat::GeoJson).unwrap();
        assert_eq!(p, vec![[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]);
        let bad = r#"{"type":"FeatureCollection","features":[
            {"type":"Feature","geometry":{"type":"LineString","coordinates":[[1,2],[3,4]]},"properties":{}}]}"#;
        let e = read_points(bad.as_bytes(), "g", InputFormat::GeoJson)
            .unwrap_err()
            .to_string();
        assert!(e.contains("LineString"), "{e}");
        assert!(read_points("{".as_bytes(), "g", InputFormat::GeoJson).is_err());
    }

    #[test]
    fn ply_ascii_and_binary() {
        let a = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5 6\n";
        assert_eq!(
            read_points(a.as_bytes(), "p", InputFormat::Ply).unwrap(),
            vec![[1.0, 2.0], [4.0, 5.0]]
        );
        let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\nend_header\n".to_vec();
        for v in [1.5f64, 2.5, 3.5, 4.5] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        assert_eq!(
            read_points(&b[..], "p", InputFormat::Ply).unwrap(),
            vec![[1.5, 2.5], [3.5, 4.5]]
        );
        assert!(read_points(&b[..b.len() - 3], "p", InputFormat::Ply).is_err());
    }
}
