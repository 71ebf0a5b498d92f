//! Delimited text: `x y` point clouds, CSV with or without a header, semicolon and tab files.
//!
//! The first line that is not blank or a `#` comment decides the layout for the whole file:
//! its delimiter (`;`, else a tab, else `,`, else white space), whether it is a header (every
//! field a name), and so which columns are x and y — by name from a header (`x`/`y`,
//! `lon`/`lat`, `long`/`lat`, `lng`/`lat`, `longitude`/`latitude`, `easting`/`northing`, any
//! case; `--x`/`--y` name others), else the first two. Every data line must then have as
//! many fields as that line: a ragged file, a thousands separator or a decimal comma in a
//! comma-separated file cannot pass unnoticed. A decimal comma (`0,5` in a `;` file) is read
//! only when asked for ([`ReadOptions::decimal_comma`]); otherwise it is an error that says
//! so. Line ends may be LF, CRLF or CR alone; a UTF-8 byte-order mark is skipped, UTF-16 is
//! refused by name.
//!
//! The text is read in blocks of whole lines, a few blocks per core parsed side by side and
//! joined in order, so memory stays bounded (the reader streams) while the number parsing
//! — most of the reading time — uses every core. Errors name the first bad line of the
//! file, as a line-by-line reader would.

use std::io::{BufRead, Read};

use super::{
    parse_error, shown, skip_byte_order_mark, PointFile, ReadOptions, Refused, MAX_LINE_BYTES,
    MAX_POINTS,
};
use crate::error::{Error, Result};
use crate::triangulation::check_coordinate;

/// How the data lines of a file are laid out.
#[derive(Debug, Clone)]
struct Layout {
    delimiter: Delimiter,
    /// The columns of x and y.
    x: usize,
    y: usize,
    /// Fields a data line has, and the line that said so (a header, or the first data line).
    fields: usize,
    fields_from: usize,
    decimal_comma: bool,
    /// The column of the weights, if asked for, and whether it holds radii.
    weight: Option<usize>,
    radius: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Delimiter {
    /// Runs of white space.
    Whitespace,
    Char(u8),
}

impl Delimiter {
    /// The delimiter a file's first line uses.
    fn of(line: &str) -> Delimiter {
        for d in [b';', b'\t', b','] {
            if line.as_bytes().contains(&d) {
                return Delimiter::Char(d);
            }
        }
        Delimiter::Whitespace
    }

    fn name(self) -> &'static str {
        match self {
            Delimiter::Whitespace => "white space",
            Delimiter::Char(b';') => "';'",
            Delimiter::Char(b'\t') => "tabs",
            Delimiter::Char(_) => "','",
        }
    }
}

/// The fields of a line (trimmed; quotes removed, a quoted field may hold the delimiter).
fn fields(line: &str, delimiter: Delimiter) -> std::result::Result<Vec<String>, String> {
    match delimiter {
        Delimiter::Whitespace => Ok(line.split_whitespace().map(str::to_string).collect()),
        Delimiter::Char(d) if line.contains('"') => {
            let mut reader = csv::ReaderBuilder::new()
                .delimiter(d)
                .has_headers(false)
                .flexible(true)
                .from_reader(line.as_bytes());
            let mut record = csv::StringRecord::new();
            match reader.read_record(&mut record) {
                Ok(true) => Ok(record.iter().map(|f| f.trim().to_string()).collect()),
                Ok(false) => Ok(Vec::new()),
                Err(e) => Err(format!("'{}': {e}", shown(line))),
            }
        }
        Delimiter::Char(d) => Ok(line
            .split(d as char)
            .map(|f| f.trim().to_string())
            .collect()),
    }
}

/// The fields of a data line, borrowed where no quote needs removing.
fn split_fields<'a>(line: &'a str, delimiter: Delimiter, out: &mut Vec<&'a str>) {
    out.clear();
    match delimiter {
        Delimiter::Whitespace => out.extend(line.split_ascii_whitespace()),
        Delimiter::Char(d) => out.extend(line.split(d as char).map(str::trim)),
    }
}

/// The names a header gives x and y, in order of preference.
const NAME_PAIRS: [(&str, &str); 6] = [
    ("x", "y"),
    ("lon", "lat"),
    ("long", "lat"),
    ("lng", "lat"),
    ("longitude", "latitude"),
    ("easting", "northing"),
];

/// A header field: a name, not a number written some way.
fn is_name(field: &str) -> bool {
    !field.is_empty()
        && field.parse::<f64>().is_err()
        && field.chars().any(char::is_alphabetic)
        && !looks_like_separated_number(field)
}

/// `0,5`, `1,234` or `1,234.5`: a number with a decimal comma or thousands separators.
fn looks_like_separated_number(field: &str) -> bool {
    let digits = field.trim_start_matches(['+', '-']);
    let mut parts = digits.split(',');
    let first = parts.next().unwrap_or("");
    let rest: Vec<&str> = parts.collect();
    !rest.is_empty()
        && !first.is_empty()
        && first.bytes().all(|b| b.is_ascii_digit())
        && rest.iter().all(|p| {
            !p.is_empty()
                && p.bytes()
                    .all(|b| b.is_ascii_digit() || b == b'.' || b == b'e')
        })
}

impl Layout {
    /// The layout the file's first line (`line`, the `line_no`th) sets, and whether that
    /// line is a header (and so no data).
    fn of(
        line: &str,
        line_no: usize,
        options: &ReadOptions,
    ) -> std::result::Result<(Layout, bool), String> {
        let delimiter = Delimiter::of(line);
        if options.decimal_comma && delimiter == Delimiter::Char(b',') {
            return Err(
                "--decimal-comma: the fields are separated by ',' too; a decimal comma needs ';' or tabs between fields"
                    .into(),
            );
        }
        let names = fields(line, delimiter)?;
        let is_header = names.iter().any(|f| !f.is_empty())
            && names.iter().filter(|f| !f.is_empty()).all(|f| is_name(f));
        let mut layout = Layout {
            delimiter,
            x: 0,
            y: 1,
            fields: names.len(),
            fields_from: line_no,
            decimal_comma: options.decimal_comma,
            weight: None,
            radius: options.weights.as_ref().is_some_and(|w| w.radius),
        };
        let listed = || {
            names
                .iter()
                .map(|n| format!("'{}'", shown(n)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if names.len() < 2 {
            return Err(format!(
                "expected two coordinates 'x y' or 'x,y', got '{}'",
                shown(line)
            ));
        }
        if !is_header {
            if options.x_column.is_some() || options.y_column.is_some() {
                return Err(format!(
                    "--x/--y name columns, but the first line '{}' is no header",
                    shown(line)
                ));
            }
            if let Some(asked) = &options.weights {
                if asked.name.is_some() {
                    return Err(format!(
                        "--weight-column names a column, but the first line '{}' is no header",
                        shown(line)
                    ));
                }
                if names.len() < 3 {
                    return Err(format!(
                        "{}: the weight is the third field, but '{}' has {}",
                        layout.weight_flag(),
                        shown(line),
                        names.len()
                    ));
                }
                layout.weight = Some(2);
            }
            return Ok((layout, false));
        }
        let find = |wanted: &str| {
            names
                .iter()
                .position(|n| n.trim_matches('"').eq_ignore_ascii_case(wanted.trim()))
        };
        let chosen = match (&options.x_column, &options.y_column) {
            (None, None) => NAME_PAIRS
                .iter()
                .find_map(|(x, y)| Some((find(x)?, find(y)?)))
                .or((names.len() == 2).then_some((0, 1))),
            (x, y) => {
                let column = |given: &Option<String>, default: &str| {
                    let name = given.as_deref().unwrap_or(default);
                    find(name).ok_or_else(|| {
                        format!(
                            "no column '{}' in the header (columns: {})",
                            shown(name),
                            listed()
                        )
                    })
                };
                Some((column(x, "x")?, column(y, "y")?))
            }
        };
        match chosen {
            Some((x, y)) if x != y => {
                layout.x = x;
                layout.y = y;
                if let Some(asked) = &options.weights {
                    layout.weight = Some(layout.weight_column(&names, asked, listed())?);
                }
                Ok((layout, true))
            }
            _ => Err(format!(
                "the header's columns {} do not say which are x and y: name them x and y \
                 (or lon/lat, easting/northing), or pass --x NAME --y NAME",
                listed()
            )),
        }
    }

    /// `--weights` or `--radii`, as the messages name it.
    fn weight_flag(&self) -> &'static str {
        if self.radius {
            "--radii"
        } else {
            "--weights"
        }
    }

    /// The header's column of the weights (x and y already found): by name, else the one
    /// left of three.
    fn weight_column(
        &self,
        names: &[String],
        asked: &super::WeightColumn,
        listed: String,
    ) -> std::result::Result<usize, String> {
        let find = |wanted: &str| {
            names
                .iter()
                .position(|n| n.trim_matches('"').eq_ignore_ascii_case(wanted.trim()))
        };
        if let Some(name) = &asked.name {
            return match find(name) {
                Some(c) if c != self.x && c != self.y => Ok(c),
                Some(_) => Err(format!(
                    "--weight-column '{}' is the x or y column",
                    shown(name)
                )),
                None => Err(format!(
                    "no column '{}' in the header (columns: {listed})",
                    shown(name)
                )),
            };
        }
        let defaults: &[&str] = if self.radius {
            &["r", "radius"]
        } else {
            &["w", "weight"]
        };
        let named = defaults.iter().find_map(|d| find(d));
        if let Some(c) = named.filter(|&c| c == self.x || c == self.y) {
            return Err(format!(
                "{}: the column '{}' is the x or y column: name the weight's with \
                 --weight-column NAME",
                self.weight_flag(),
                shown(&names[c])
            ));
        }
        let left = (names.len() == 3).then(|| 3 - self.x - self.y);
        named.or(left).ok_or_else(|| {
            format!(
                "{}: the header's columns {listed} name no {} column: name it with \
                 --weight-column NAME",
                self.weight_flag(),
                defaults.join(" or ")
            )
        })
    }

    /// `field` with its decimal comma made a point, when the file has them.
    fn decimal<'f>(&self, field: &'f str) -> std::borrow::Cow<'f, str> {
        if self.decimal_comma && field.contains(',') {
            field.replacen(',', ".", 1).into()
        } else {
            field.into()
        }
    }

    /// The weight in `field` (a radius squared with `--radii`), or why it is none.
    fn weight(&self, field: &str) -> std::result::Result<f64, BlockError> {
        let text = self.decimal(field);
        let text = text.as_ref();
        let what = if self.radius { "radius" } else { "weight" };
        let value: f64 = text
            .parse()
            .map_err(|_| BlockError::Parse(format!("{what} '{}' is not a number", shown(field))))?;
        if !value.is_finite() {
            return Err(BlockError::Weight(value));
        }
        let mantissa = text.trim_start_matches(['+', '-']).split(['e', 'E']).next();
        if value == 0.0 && mantissa.is_some_and(|m| m.bytes().any(|b| (b'1'..=b'9').contains(&b))) {
            return Err(BlockError::Parse(format!(
                "{what} {} is too small for a double: it would be read as 0",
                shown(field)
            )));
        }
        if !self.radius {
            return Ok(value + 0.0);
        }
        if value < 0.0 {
            return Err(BlockError::Parse(format!(
                "radius {} is negative (a negative weight is given with --weights)",
                shown(field)
            )));
        }
        let squared = value * value;
        if squared.is_infinite() {
            return Err(BlockError::Parse(format!(
                "radius {}: its square is beyond the doubles",
                shown(field)
            )));
        }
        Ok(squared)
    }

    /// The coordinate in `field`, or why it is none.
    fn number(&self, field: &str) -> std::result::Result<f64, Refused> {
        match super::parse_coordinate(&self.decimal(field)) {
            Err(Refused::NotANumber(_))
                if !self.decimal_comma && looks_like_separated_number(field) =>
            {
                Err(Refused::NotANumber(format!(
                    "'{}' has a comma in it: a decimal comma (pass --decimal-comma) or a \
                     thousands separator (remove it)?",
                    shown(field)
                )))
            }
            other => other,
        }
    }
}

impl Layout {
    /// The point on a data line with these `fields` and its weight (0 when none is read),
    /// or what is wrong with them.
    fn point(
        &self,
        line: &str,
        fields: &[&str],
    ) -> std::result::Result<([f64; 2], f64), BlockError> {
        if line.contains('\0') {
            return Err(BlockError::Parse(
                "a NUL byte: binary data, not text".into(),
            ));
        }
        if line.len() > MAX_LINE_BYTES {
            return Err(BlockError::Parse(format!(
                "a line longer than {MAX_LINE_BYTES} bytes (is this a binary file?)"
            )));
        }
        if fields.len() != self.fields {
            return Err(BlockError::Parse(format!(
                "'{}' has {} field(s) separated by {}, line {} has {}: a ragged file, a \
                 thousands separator or a decimal comma?",
                shown(line),
                fields.len(),
                self.delimiter.name(),
                self.fields_from,
                self.fields
            )));
        }
        match (self.number(fields[self.x]), self.number(fields[self.y])) {
            (Ok(x), Ok(y)) => {
                check_coordinate(x)
                    .and_then(|_| check_coordinate(y))
                    .map_err(BlockError::Coordinate)?;
                let weight = match self.weight {
                    Some(column) => self.weight(fields[column])?,
                    None => 0.0,
                };
                // +0.0: -0.0 and 0.0 are one position.
                Ok(([x + 0.0, y + 0.0], weight))
            }
            (Err(Refused::OutOfRange(e)), _) | (_, Err(Refused::OutOfRange(e))) => {
                Err(BlockError::Parse(e))
            }
            (Err(Refused::NotANumber(e)), _) | (_, Err(Refused::NotANumber(e))) => Err(
                BlockError::Parse(if fields.iter().all(|f| is_name(f) || f.is_empty()) {
                    format!(
                        "'{}' is not a pair of numbers (a header is only a header on the first line)",
                        shown(line)
                    )
                } else {
                    format!("'{}' is not a pair of numbers: {e}", shown(line))
                }),
            ),
        }
    }
}

/// One block of text lines, parsed.
struct TextBlock {
    points: Vec<[f64; 2]>,
    /// The points' weights, when the layout reads them.
    weights: Vec<f64>,
    lines: usize,
    /// The first error: its line (1-based within the block) and what.
    error: Option<(usize, BlockError)>,
}

enum BlockError {
    Parse(String),
    /// A weight that is NaN or infinite.
    Weight(f64),
    Coordinate(crate::triangulation::CoordinateError),
}

/// The lines of `text`: ended by LF, CRLF or a CR alone.
fn lines(text: &str) -> impl Iterator<Item = &str> {
    text.split_inclusive('\n').flat_map(|piece| {
        let body = piece.strip_suffix('\n').unwrap_or(piece);
        let body = body.strip_suffix('\r').unwrap_or(body);
        // A CR inside is a line end of its own (classic Mac text).
        body.split('\r')
    })
}

/// The longest prefix of `block` that is UTF-8 and ends at a line end, and whether bytes
/// that are not UTF-8 follow it.
fn valid_lines(block: &[u8]) -> (&str, bool) {
    match std::str::from_utf8(block) {
        Ok(text) => (text, false),
        Err(e) => {
            let cut = block[..e.valid_up_to()]
                .iter()
                .rposition(|&b| b == b'\n' || b == b'\r')
                .map_or(0, |end| end + 1);
            (std::str::from_utf8(&block[..cut]).unwrap_or_default(), true)
        }
    }
}

/// Parses the lines of `block` after its first `skip` (a header and what came before it).
fn parse_text_block(block: &[u8], layout: &Layout, skip: usize) -> TextBlock {
    let mut out = TextBlock {
        points: Vec::with_capacity(block.len() / 24),
        weights: Vec::new(),
        lines: 0,
        error: None,
    };
    // One UTF-8 check for the whole block; if it fails, the lines before the bad one are
    // parsed (an error among them comes first) and the bad one is reported after them.
    let (text, bad_line_follows) = valid_lines(block);
    // What few files have, looked for once a block: then on each line.
    let bytes = text.as_bytes();
    let (quotes, nul) = (bytes.contains(&b'"'), bytes.contains(&0));
    let mut scratch: Vec<&str> = Vec::with_capacity(layout.fields.max(2));
    let mut plain = (!bytes.contains(&b'\r')).then(|| text.lines());
    let mut general = plain.is_none().then(|| lines(text));
    let mut next = || match (&mut plain, &mut general) {
        (Some(l), _) => l.next(),
        (_, Some(l)) => l.next(),
        _ => None,
    };
    while let Some(line) = next() {
        out.lines += 1;
        let line_no = out.lines;
        if line_no <= skip {
            continue;
        }
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if nul && line.contains('\0') {
            out.error = Some((
                line_no,
                BlockError::Parse("a NUL byte: binary data, not text".into()),
            ));
            return out;
        }
        let point = if quotes && line.contains('"') {
            match fields(line, layout.delimiter) {
                Ok(owned) => {
                    let borrowed: Vec<&str> = owned.iter().map(String::as_str).collect();
                    layout.point(line, &borrowed)
                }
                Err(e) => Err(BlockError::Parse(e)),
            }
        } else {
            split_fields(line, layout.delimiter, &mut scratch);
            layout.point(line, &scratch)
        };
        match point {
            Ok((p, w)) => {
                out.points.push(p);
                if layout.weight.is_some() {
                    out.weights.push(w);
                }
            }
            Err(e) => {
                out.error = Some((line_no, e));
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

/// Where the last line of `bytes[from..]` ends (after LF, or after a CR that is not the last
/// byte: one at the end may be half of a CRLF). Only the bytes after the last LF are looked
/// at for a CR.
fn last_line_end(bytes: &[u8], from: usize) -> Option<usize> {
    let tail = &bytes[from..];
    let lf = tail.iter().rposition(|&b| b == b'\n');
    let after = lf.map_or(0, |i| i + 1);
    let cr = tail[after..tail.len().saturating_sub(1).max(after)]
        .iter()
        .rposition(|&b| b == b'\r')
        .map(|i| after + i);
    lf.max(cr).map(|i| from + i + 1)
}

pub(super) fn read_text<R: BufRead>(
    reader: R,
    source_name: &str,
    options: &ReadOptions,
) -> Result<PointFile> {
    let mut points: Vec<[f64; 2]> = Vec::new();
    let mut weights: Vec<f64> = Vec::new();
    stream_text(
        reader,
        source_name,
        options,
        &mut |block, block_weights, line| {
            points.try_reserve(block.len()).map_err(|_| {
                parse_error(
                    source_name,
                    line,
                    format!("not enough memory for more than {} points", points.len()),
                )
            })?;
            points.extend_from_slice(block);
            weights
                .try_reserve(block_weights.len())
                .map_err(|_| parse_error(source_name, line, "not enough memory for the weights"))?;
            weights.extend_from_slice(block_weights);
            Ok(())
        },
    )?;
    Ok(PointFile {
        points,
        crs: None,
        weights: options.weights.is_some().then_some(weights),
    })
}

/// Reads delimited text block by block, handing `sink` each block's points in order, their
/// weights (empty unless the options read them) and the line the block ends on.
pub(super) fn stream_text<R: BufRead>(
    mut reader: R,
    source_name: &str,
    options: &ReadOptions,
    sink: &mut super::TextBlockSink<'_>,
) -> Result<()> {
    // 1 MiB blocks, four a core at a time: a file of a few megabytes (1e5 points) is
    // already parsed on every core.
    const BLOCK: usize = 1 << 20;
    let in_flight = 4 * crate::parallel::threads();
    let mut total = 0usize;
    let mut lines_before = 0usize;
    let mut layout: Option<Layout> = None;
    let mut carry: Vec<u8> = Vec::new(); // a line cut by the end of a block
    let mut first = true;
    let mut done = false;
    let mut overlong = false;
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
            if first {
                skip_byte_order_mark(&mut block, source_name)?;
                first = false;
            }
            let before = before.min(block.len());
            if block.len() == before {
                done = true;
            } else if let Some(end) = last_line_end(&block, before) {
                // Only the bytes just read: the carry has no line end.
                carry = block.split_off(end);
            } else {
                carry = std::mem::take(&mut block); // a line longer than a block
                if carry.len() > MAX_LINE_BYTES {
                    overlong = true;
                    done = true;
                }
                continue;
            }
            if carry.len() > MAX_LINE_BYTES {
                overlong = true;
                done = true;
            }
            if !block.is_empty() {
                blocks.push(block);
            }
        }
        if done && !carry.is_empty() && !overlong {
            blocks.push(std::mem::take(&mut carry));
        }
        // The layout from the first block with a line that is not blank or a comment (the
        // blocks before it hold nothing else).
        let mut skip = vec![0usize; blocks.len()];
        if layout.is_none() {
            for (k, block) in blocks.iter().enumerate() {
                match layout_of(block, lines_before, source_name, options)? {
                    Some((l, header)) => {
                        layout = Some(l);
                        skip[k] = header;
                        break;
                    }
                    None => skip[k] = usize::MAX,
                }
            }
        }
        let Some(layout) = layout.as_ref() else {
            lines_before += blocks
                .iter()
                .map(|b| lines(&String::from_utf8_lossy(b)).count())
                .sum::<usize>();
            continue;
        };
        let blocks: Vec<(Vec<u8>, usize)> = blocks.into_iter().zip(skip).collect();
        for parsed in
            crate::parallel::map_each(&blocks, |(b, skip)| parse_text_block(b, layout, *skip))
        {
            let at = |line: usize| lines_before + line;
            if let Some((line, message)) = parsed.error {
                return Err(match message {
                    BlockError::Parse(message) => parse_error(source_name, at(line), message),
                    BlockError::Coordinate(e) => e.at(source_name, at(line)),
                    BlockError::Weight(value) => Error::NonFiniteWeight {
                        source_name: source_name.into(),
                        line: at(line),
                        value,
                    },
                });
            }
            total += parsed.points.len();
            if total > MAX_POINTS {
                return Err(parse_error(
                    source_name,
                    at(parsed.lines),
                    format!("more than {MAX_POINTS} points: more than one triangulation holds"),
                ));
            }
            sink(&parsed.points, &parsed.weights, at(parsed.lines))?;
            lines_before += parsed.lines;
        }
    }
    if overlong {
        return Err(parse_error(
            source_name,
            lines_before + 1,
            format!(
                "a line longer than {MAX_LINE_BYTES} bytes (is this a binary file, or text \
                 without line ends?)"
            ),
        ));
    }
    Ok(())
}

/// The layout from the first line of `block` that is not blank or a comment (the block's
/// lines follow `lines_before` of the file), and how many of the block's lines to skip (a
/// header and what comes before it); `None` when there is no such line.
fn layout_of(
    block: &[u8],
    lines_before: usize,
    source_name: &str,
    options: &ReadOptions,
) -> Result<Option<(Layout, usize)>> {
    let (text, bad_bytes_follow) = valid_lines(block);
    for (k, line) in lines(text).enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let at = lines_before + k + 1;
        let (layout, is_header) =
            Layout::of(line, at, options).map_err(|m| parse_error(source_name, at, m))?;
        return Ok(Some((layout, if is_header { k + 1 } else { 0 })));
    }
    // Bytes that are not text before any line: the parse reports them where they are.
    Ok(bad_bytes_follow.then(|| {
        let layout = Layout {
            delimiter: Delimiter::Whitespace,
            x: 0,
            y: 1,
            fields: 2,
            fields_from: lines_before + 1,
            decimal_comma: false,
            weight: None,
            radius: false,
        };
        (layout, 0)
    }))
}

#[cfg(test)]
mod tests {
    use super::super::{read_points, read_points_with, InputFormat, ReadOptions};
    use crate::error::Result;

    fn text(s: &str) -> Result<Vec<[f64; 2]>> {
        read_points(s.as_bytes(), "t", InputFormat::Text)
    }

    fn error(s: &str) -> String {
        text(s).unwrap_err().to_string()
    }

    fn with(s: &str, options: ReadOptions) -> Result<Vec<[f64; 2]>> {
        read_points_with(s.as_bytes(), "t", InputFormat::Text, &options)
    }

    #[test]
    fn text_forms() {
        let square = vec![[1.0, 2.0], [3.0, 4.0]];
        for form in [
            "1 2\n3 4\n",
            "1\t2\n3\t4\n",
            "1,2\n3,4\n",
            "1, 2\n3, 4\n",
            "1;2\n3;4\n",
            "1 2\r\n3 4\r\n",
            "1 2\r3 4\r",
            "1 2\n3 4",
            "# c\n\n1 2\n# d\n3 4\n",
            "\u{feff}1 2\n3 4\n",
            "\"1\",\"2\"\n\"3\",\"4\"\n",
        ] {
            assert_eq!(text(form).unwrap(), square, "{form:?}");
        }
        assert_eq!(text("x y z\n1 2 3\n").unwrap(), vec![[1.0, 2.0]]);
        assert!(text("-0 0\n").unwrap()[0][0].is_sign_positive());
    }

    /// CR-only line ends (classic Mac text) give every line, with the right line numbers.
    #[test]
    fn carriage_returns_alone_end_lines() {
        let mac = "0 0\r1 0\r0 1\r0.5 oops\r";
        assert_eq!(text(&mac[..12]).unwrap().len(), 3);
        assert!(error(mac).starts_with("t:4:"), "{}", error(mac));
        let big: String = (0..300_000).map(|i| format!("{i} {i}\r")).collect();
        assert_eq!(text(&big).unwrap().len(), 300_000);
    }

    /// A header names the columns: pandas' index column, `id,lon,lat`, `--x/--y`.
    #[test]
    fn columns_by_name() {
        let pandas = ",x,y\n0,0.5,0.5\n1,0.1,0.9\n";
        assert_eq!(text(pandas).unwrap(), vec![[0.5, 0.5], [0.1, 0.9]]);
        assert_eq!(
            text("id,lon,lat\n7,10.5,50.1\n").unwrap(),
            vec![[10.5, 50.1]]
        );
        assert_eq!(text("Northing;Easting\n5;3\n").unwrap(), vec![[3.0, 5.0]]);
        assert_eq!(
            text("LATITUDE\tLONGITUDE\n1\t2\n").unwrap(),
            vec![[2.0, 1.0]]
        );
        assert_eq!(text("\"x\",\"y\"\n1,2\n").unwrap(), vec![[1.0, 2.0]]);
        assert_eq!(text("px py\n1 2\n").unwrap(), vec![[1.0, 2.0]]); // two columns: in order
        let e = error("a,b,c\n1,2,3\n");
        assert!(
            e.starts_with("t:1:") && e.contains("'a', 'b', 'c'") && e.contains("--x"),
            "{e}"
        );
        let named = ReadOptions {
            x_column: Some("B".into()),
            y_column: Some("c".into()),
            ..Default::default()
        };
        assert_eq!(
            with("a,b,c\n1,2,3\n", named.clone()).unwrap(),
            vec![[2.0, 3.0]]
        );
        let e = with("a,d\n1,2\n", named.clone()).unwrap_err().to_string();
        assert!(e.contains("no column 'B'") && e.contains("'a', 'd'"), "{e}");
        assert!(with("1,2\n", named)
            .unwrap_err()
            .to_string()
            .contains("no header"));
        // Quoted fields may hold the delimiter.
        let quoted = "name,x,y\n\"Paris, France\",2.35,48.86\n";
        assert_eq!(text(quoted).unwrap(), vec![[2.35, 48.86]]);
    }

    /// A decimal comma is read only when asked; a thousands separator never.
    #[test]
    fn commas_in_numbers_are_never_guessed() {
        let de = "x;y\n0,5;0,7\n0,1;0,2\n";
        let e = error(de);
        assert!(
            e.starts_with("t:2:") && e.contains("--decimal-comma"),
            "{e}"
        );
        let comma = ReadOptions {
            decimal_comma: true,
            ..Default::default()
        };
        assert_eq!(
            with(de, comma.clone()).unwrap(),
            vec![[0.5, 0.7], [0.1, 0.2]]
        );
        assert!(with("1,5\n", comma)
            .unwrap_err()
            .to_string()
            .contains("needs ';' or tabs"));
        // Thousands separators in a comma file: the fields do not line up.
        let e = error("x,y\n1,234.5,6,789.0\n");
        assert!(
            e.starts_with("t:2:") && e.contains("4 field(s)") && e.contains("thousands"),
            "{e}"
        );
        let e = error("12.5,3.0\n1,234.5,6.0\n");
        assert!(e.starts_with("t:2:") && e.contains("thousands"), "{e}");
        let e = error("x;y\n1,234.5;6.5\n");
        assert!(e.starts_with("t:2:") && e.contains("thousands"), "{e}");
    }

    /// Files longer than a block: lines cut at block ends, errors and headers located in
    /// the file, not the block.
    #[test]
    fn text_in_many_blocks() {
        let lines = 700_000; // ~10 MB: three blocks
        let mut body = String::from("# made by a test\nx y\n");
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
        let e = error(&bad);
        assert!(
            e.starts_with("t:600003: '600000 three' is not a pair of numbers"),
            "{e}"
        );
        // A header is only a header first.
        let late = body.replacen("500000 250000\n", "x y\n", 1);
        assert!(error(&late).starts_with("t:500003: 'x y' is not a pair of numbers"));
        // The first error in the file wins over a later one in another block.
        let two = bad.replacen("10 5\n", "10 nan\n", 1);
        assert!(error(&two).starts_with("t:13:"), "{}", error(&two));
        // Comments filling whole blocks before the first line of data.
        let comments = "# a long comment\n".repeat(200_000) + "1 2\n3 4\n";
        assert_eq!(text(&comments).unwrap(), vec![[1.0, 2.0], [3.0, 4.0]]);
        let e = error(&(comments + "5 x\n"));
        assert!(e.starts_with("t:200003:"), "{e}");
    }

    /// Nothing is read without bound: a long line, text without line ends, an endless
    /// stream of zeros.
    #[test]
    fn reading_is_bounded() {
        let long = format!("0 0\n{}\n0 0\n", "9".repeat(super::MAX_LINE_BYTES + 1));
        let e = error(&long);
        assert!(e.starts_with("t:2:") && e.contains("longer than"), "{e}");
        let endless = std::io::BufReader::new(std::io::repeat(0));
        let e = read_points(endless, "/dev/zero", InputFormat::Text)
            .unwrap_err()
            .to_string();
        assert!(e.contains("longer than"), "{e}");
        let e = error("0 0\n1 \u{0}\n");
        assert!(e.starts_with("t:2:") && e.contains("NUL"), "{e}");
    }

    /// What is wrong with a line can be seen: invisible characters escaped, encodings named.
    #[test]
    fn messages_show_what_is_wrong() {
        let e = error("1 2\n3\u{200b} 4\n");
        assert!(e.contains("3\\u{200b}"), "{e}");
        let e = read_points(&b"\xff\xfe1\x002\x00"[..], "w", InputFormat::Text).unwrap_err();
        assert!(e.to_string().contains("UTF-16"), "{e}");
        let e = read_points(&b"1 2\n3 4\n5 \xff\n7 8\n"[..], "b", InputFormat::Text).unwrap_err();
        assert!(
            e.to_string().starts_with("b:3:") && e.to_string().contains("UTF-8"),
            "{e}"
        );
        let e = read_points(&b"1 2\n3 x\n5 \xff\n"[..], "b", InputFormat::Text).unwrap_err();
        assert!(e.to_string().starts_with("b:2:"), "{e}");
        let e = read_points(&b"\xfe\n1 2\n"[..], "b", InputFormat::Text).unwrap_err();
        assert!(e.to_string().starts_with("b:1:"), "{e}");
    }

    #[test]
    fn text_errors_name_the_line() {
        let e = error("1 2\n3 x\n");
        assert!(e.contains("t:2:"), "{e}");
        let e = error("1 2\nnan 4\n");
        assert!(e.contains("t:2:") && e.contains("not a finite"), "{e}");
        let e = error("1 2\n3\n");
        assert!(e.contains("t:2:"), "{e}");
        assert!(error("").contains("no points"));
        assert!(text("x y\n").is_err());
        assert!(text("1 2\nx y\n").is_err());
        assert!(text("1 2\ninf 3\n").is_err());
    }
}
