//! LAS and LAZ point clouds (the `las` crate; LAZ through its pure-Rust `laz`): x and y of
//! every point (z dropped), filtered by classification, thinned, with the CRS of the header
//! (a WKT VLR, or GeoTIFF keys naming an EPSG code).

use std::io::{Read, Seek, SeekFrom};

use super::{PointFile, ReadOptions, MAX_POINTS};
use crate::error::{Error, Result};
use crate::io::crs::Crs;

/// Bytes of raw point records decoded at a time: one chunk of them is all that is held
/// besides the coordinates (a record is at most 64 KiB, whatever the header says).
const CHUNK_BYTES: u64 = 64 << 20;

pub(super) fn read_las<R: Read + Seek + Send + Sync + 'static>(
    reader: R,
    source_name: &str,
    options: &ReadOptions,
) -> Result<PointFile> {
    let mut points = Vec::new();
    let crs = stream_las(reader, source_name, options, &mut |block, record| {
        points.try_reserve(block.len()).map_err(|_| Error::Parse {
            source_name: source_name.into(),
            line: record,
            message: format!("not enough memory for more than {} points", points.len()),
        })?;
        points.extend_from_slice(block);
        Ok(())
    })?;
    Ok(PointFile {
        points,
        crs,
        weights: None,
    })
}

/// Reads a LAS/LAZ file chunk by chunk, handing `sink` the points each chunk keeps (and the
/// record it ends on); returns the CRS.
pub(super) fn stream_las<R: Read + Seek + Send + Sync + 'static>(
    mut reader: R,
    source_name: &str,
    options: &ReadOptions,
    sink: &mut super::BlockSink<'_>,
) -> Result<Option<Crs>> {
    let bad = |e: las::Error| unreadable(source_name, e);
    match oversized_chunk_table(&mut reader) {
        Ok(None) => {}
        Ok(Some(why)) => return Err(bad(las::Error::Io(std::io::Error::other(why)))),
        Err(e) => return Err(bad(e.into())),
    }
    // The LAZ decoder trusts its compressed stream (corrupt data can trip its arithmetic):
    // a panic in it is this file's error, not the process's end.
    let decoded = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        decode(reader, source_name, options, sink)
    }));
    decoded.unwrap_or_else(|_| {
        Err(unreadable(
            source_name,
            "its compressed point data is corrupt",
        ))
    })
}

/// The error of a file the LAS/LAZ readers cannot read, saying why.
fn unreadable(source_name: &str, why: impl std::fmt::Display) -> Error {
    Error::Parse {
        source_name: source_name.into(),
        line: 1,
        message: format!("not a readable LAS/LAZ file: {why}"),
    }
}

fn decode<R: Read + Seek + Send + Sync + 'static>(
    reader: R,
    source_name: &str,
    options: &ReadOptions,
    sink: &mut super::BlockSink<'_>,
) -> Result<Option<Crs>> {
    let bad = |e: las::Error| unreadable(source_name, e);
    let mut las = las::Reader::new(reader).map_err(bad)?;
    let header = las.header().clone();
    let total = header.number_of_points();
    if total > MAX_POINTS as u64 {
        return Err(Error::Parse {
            source_name: source_name.into(),
            line: 1,
            message: format!("{total} points: at most {MAX_POINTS} can be read"),
        });
    }
    let crs = match &options.crs {
        Some(stated) => Some(stated.clone()),
        None => crs_of(&header, source_name)?,
    };
    let every = options.every.map_or(1, |n| n.get());
    let keep_class = |c: u8| options.classes.as_ref().is_none_or(|cs| cs.contains(&c));
    let mut points = Vec::new();
    let mut any = false;
    let mut chunk = las::PointDataBuilder::new().for_header(&header).build();
    let chunk_points = (CHUNK_BYTES / header.point_format().len().max(1) as u64).max(1);
    // `kept`: the points the classes keep (thinning counts them); `record`: the file's.
    let (mut kept, mut record) = (0usize, 0usize);
    loop {
        let read = las.fill_points(chunk_points, &mut chunk).map_err(bad)?;
        if read == 0 {
            break;
        }
        points.clear();
        for ((x, y), class) in chunk.x().zip(chunk.y()).zip(chunk.classification()) {
            record += 1;
            if keep_class(class) {
                if kept.is_multiple_of(every) {
                    points.push(super::checked(source_name, record, x, y)?);
                }
                kept += 1;
            }
        }
        any |= !points.is_empty();
        sink(&points, record)?;
    }
    if let (false, true, Some(classes)) = (any, record > 0, &options.classes) {
        return Err(Error::Parse {
            source_name: source_name.into(),
            line: 1,
            message: format!("none of its {record} points has a class among --class {classes:?}"),
        });
    }
    Ok(crs)
}

/// Why a file's header cannot be what it claims, checked before the `las` and `laz` readers
/// see it (they trust it): a point count whose bytes overflow, and a LAZ chunk table
/// whose count is beyond the file's size (every chunk takes bytes; the decoder reserves
/// memory for all of them). `None` where the readers will say what is wrong themselves.
/// Leaves the reader at the start.
fn oversized_chunk_table<R: Read + Seek>(r: &mut R) -> std::io::Result<Option<String>> {
    let len = r.seek(SeekFrom::End(0))?;
    r.seek(SeekFrom::Start(0))?;
    let header = las::raw::Header::read_from(&mut *r);
    let why = (|| -> std::io::Result<Option<String>> {
        let Ok(header) = header else {
            return Ok(None); // the LAS reader says what is wrong
        };
        // (the count the reader takes: the legacy one, else LAS 1.4's)
        let legacy = u64::from(header.number_of_point_records);
        let records = match header.large_file {
            Some(large) if legacy == 0 => large.number_of_point_records,
            Some(large) if large.number_of_point_records != legacy => {
                return Ok(Some(format!(
                    "its header counts {legacy} points (the legacy count) and {} (LAS 1.4's)",
                    large.number_of_point_records
                )));
            }
            _ => legacy,
        };
        let bytes = records
            .checked_mul(u64::from(header.point_data_record_length))
            .and_then(|b| b.checked_add(u64::from(header.offset_to_point_data)));
        if bytes.is_none() {
            return Ok(Some(format!(
                "its header claims {records} points of {} bytes",
                header.point_data_record_length
            )));
        }
        if header.point_data_record_format & 0x80 == 0 {
            return Ok(None);
        }
        let start = u64::from(header.offset_to_point_data);
        let mut word = [0u8; 8];
        r.seek(SeekFrom::Start(start))?;
        r.read_exact(&mut word)?;
        let mut table = i64::from_le_bytes(word);
        if table <= start as i64 {
            // Written by a writer that could not seek back: the offset is at the end.
            r.seek(SeekFrom::End(-8))?;
            r.read_exact(&mut word)?;
            table = i64::from_le_bytes(word);
        }
        if table <= start as i64 || table as u64 > len.saturating_sub(8) {
            return Ok(None);
        }
        r.seek(SeekFrom::Start(table as u64 + 4))?;
        let mut count = [0u8; 4];
        r.read_exact(&mut count)?;
        let count = u32::from_le_bytes(count);
        Ok((u64::from(count) > len)
            .then(|| format!("its chunk table claims {count} chunks in a file of {len} bytes")))
    })();
    r.seek(SeekFrom::Start(0))?;
    why
}

/// The header's CRS: a WKT VLR, else GeoTIFF keys (a projected or a geographic EPSG code).
fn crs_of(header: &las::Header, source_name: &str) -> Result<Option<Crs>> {
    if let Some(wkt) = header.get_wkt_crs_bytes() {
        let text = String::from_utf8_lossy(wkt);
        let text = text.split('\0').next().unwrap_or("").trim();
        if !text.is_empty() {
            return Crs::parse(text).map(Some).map_err(|e| {
                Error::Usage(format!(
                    "{source_name}: the file's WKT CRS: {e}; state the CRS instead (--crs EPSG:N)"
                ))
            });
        }
    }
    let geotiff = match header.get_geotiff_crs() {
        Ok(Some(keys)) => keys,
        Ok(None) => return Ok(None),
        Err(e) => {
            return Err(Error::Usage(format!(
                "{source_name}: the file's GeoTIFF CRS keys cannot be read ({e}): state the CRS (--crs EPSG:N)"
            )))
        }
    };
    // GTModelTypeGeoKey says which key names the CRS: 1 projected, 2 geographic (absent:
    // the projected one if any). EPSG codes are 1024..=32766; 32767 is "user defined" and
    // the rest reserved or private: nothing to carry.
    let code = match geotiff.get_gt_model_type_geo_key_value() {
        Some(1) => geotiff.get_projected_crs_geo_key_value(),
        Some(2) => geotiff.get_geodetic_crs_geo_key_value(),
        Some(_) => None,
        None => geotiff
            .get_projected_crs_geo_key_value()
            .or_else(|| geotiff.get_geodetic_crs_geo_key_value()),
    };
    Ok(code
        .filter(|c| (1024..=32766).contains(c))
        .map(|c| Crs::Epsg(c.into())))
}
