//! GeoPackage (OGC 12-128, version 1.3), feature `gpkg`: a SQLite database built in
//! memory and serialized into the output, so it streams like every other format.
//!
//! Layers: `regions`, a POLYGON per region with `region`, `alpha_radius`, `alpha_squared`,
//! `mode`, `area`, `perimeter` and `holes`; in GENERAL mode also `singular_edges` (a
//! LINESTRING per edge, with its two input indices) and `singular_vertices` (a POINT per
//! vertex, with its input index). The CRS is the document's: its EPSG code and WKT where
//! known, a WKT of its own under a srs_id of 100000, or the undefined Cartesian system (-1).

use std::io::Write;

use rusqlite::{params, Connection};

use super::crs::Crs;
use super::document::ShapeDocument;
use super::features;
use crate::classification::Mode;

/// `PRAGMA application_id`: "GPKG" in ASCII.
const APPLICATION_ID: u32 = 0x4750_4B47;
/// `PRAGMA user_version` of GeoPackage 1.3.0.
const USER_VERSION: u32 = 10300;
/// The srs_id of a CRS known only by its WKT: GeoPackage leaves ids above 32767 to users,
/// and GDAL starts its own at 100000.
const OWN_SRS_ID: i64 = 100_000;

/// The tables every GeoPackage has, with the three spatial reference systems it must list
/// (the WGS 84 row's definition is bound as the first parameter).
const SCHEMA: &str = "
CREATE TABLE gpkg_spatial_ref_sys (
  srs_name TEXT NOT NULL,
  srs_id INTEGER NOT NULL PRIMARY KEY,
  organization TEXT NOT NULL,
  organization_coordsys_id INTEGER NOT NULL,
  definition TEXT NOT NULL,
  description TEXT
);
CREATE TABLE gpkg_contents (
  table_name TEXT NOT NULL PRIMARY KEY,
  data_type TEXT NOT NULL,
  identifier TEXT UNIQUE,
  description TEXT DEFAULT '',
  last_change DATETIME NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
  min_x DOUBLE, min_y DOUBLE, max_x DOUBLE, max_y DOUBLE,
  srs_id INTEGER,
  CONSTRAINT fk_gc_r_srs_id FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys(srs_id)
);
CREATE TABLE gpkg_geometry_columns (
  table_name TEXT NOT NULL,
  column_name TEXT NOT NULL,
  geometry_type_name TEXT NOT NULL,
  srs_id INTEGER NOT NULL,
  z TINYINT NOT NULL,
  m TINYINT NOT NULL,
  CONSTRAINT pk_geom_cols PRIMARY KEY (table_name, column_name),
  CONSTRAINT uk_gc_table_name UNIQUE (table_name),
  CONSTRAINT fk_gc_tn FOREIGN KEY (table_name) REFERENCES gpkg_contents(table_name),
  CONSTRAINT fk_gc_srs FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys(srs_id)
);
INSERT INTO gpkg_spatial_ref_sys VALUES
  ('Undefined Cartesian SRS', -1, 'NONE', -1, 'undefined', 'undefined Cartesian coordinate reference system'),
  ('Undefined geographic SRS', 0, 'NONE', 0, 'undefined', 'undefined geographic coordinate reference system');
";

pub(super) fn write_gpkg<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    out: &mut W,
) -> std::io::Result<()> {
    let bytes = build(doc).map_err(std::io::Error::other)?;
    out.write_all(&bytes)
}

/// The GeoPackage's bytes.
fn build(doc: &ShapeDocument<'_>) -> rusqlite::Result<Vec<u8>> {
    let mut db = Connection::open_in_memory()?;
    db.execute_batch(&format!(
        "PRAGMA application_id = {APPLICATION_ID}; PRAGMA user_version = {USER_VERSION};"
    ))?;
    let tx = db.transaction()?;
    tx.execute_batch(SCHEMA)?;
    let wgs84 = Crs::Epsg(4326).wkt().unwrap_or_default().into_owned();
    tx.execute(
        "INSERT INTO gpkg_spatial_ref_sys VALUES ('WGS 84 geodetic', 4326, 'EPSG', 4326, ?1, \
         'longitude/latitude coordinates in decimal degrees on the WGS 84 spheroid')",
        [wgs84],
    )?;
    let srs_id = spatial_ref_sys(&tx, doc.crs)?;
    let s = doc.shape;
    let alpha = format!(
        "the α-shape at {}, {} mode",
        doc.alpha_words(),
        s.mode.name()
    );
    let layer = Layer::create(
        &tx,
        "regions",
        "POLYGON",
        "region INTEGER NOT NULL, alpha_radius DOUBLE, alpha_squared DOUBLE NOT NULL, \
         mode TEXT NOT NULL, area DOUBLE NOT NULL, perimeter DOUBLE NOT NULL, holes INTEGER NOT NULL",
        &format!("regions of {alpha}"),
        srs_id,
    )?;
    let mut insert = tx.prepare(
        "INSERT INTO regions (geom, region, alpha_radius, alpha_squared, mode, area, perimeter, holes) \
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
    )?;
    let mut extent = None;
    for (index, region) in features::regions(doc).iter().enumerate() {
        let rings: Vec<&geo_types::LineString<f64>> = std::iter::once(region.polygon.exterior())
            .chain(region.polygon.interiors())
            .collect();
        let mut wkb = wkb_header(WKB_POLYGON);
        put_u32(&mut wkb, rings.len());
        for ring in &rings {
            put_coords(&mut wkb, &ring.0);
        }
        let envelope = envelope(&region.polygon.exterior().0);
        extent = union(extent, envelope);
        insert.execute(params![
            geometry(srs_id, envelope, &wkb),
            index as i64,
            doc.alpha_radius(),
            s.alpha.as_squared(),
            s.mode.name(),
            region.area,
            region.perimeter,
            region.holes as i64
        ])?;
    }
    drop(insert);
    layer.set_extent(&tx, extent)?;
    if s.mode == Mode::General {
        let layer = Layer::create(
            &tx,
            "singular_edges",
            "LINESTRING",
            "point_a INTEGER NOT NULL, point_b INTEGER NOT NULL",
            &format!("singular edges of {alpha}"),
            srs_id,
        )?;
        let mut insert =
            tx.prepare("INSERT INTO singular_edges (geom, point_a, point_b) VALUES (?1, ?2, ?3)")?;
        let mut extent = None;
        for (line, edge) in features::singular_edges(s, doc.points)
            .iter()
            .zip(&s.singular_edges)
        {
            let mut wkb = wkb_header(WKB_LINESTRING);
            put_coords(&mut wkb, &line.0);
            let envelope = envelope(&line.0);
            extent = union(extent, envelope);
            insert.execute(params![geometry(srs_id, envelope, &wkb), edge[0], edge[1]])?;
        }
        drop(insert);
        layer.set_extent(&tx, extent)?;
        let layer = Layer::create(
            &tx,
            "singular_vertices",
            "POINT",
            "point INTEGER NOT NULL",
            &format!("singular vertices of {alpha}"),
            srs_id,
        )?;
        let mut insert =
            tx.prepare("INSERT INTO singular_vertices (geom, point) VALUES (?1, ?2)")?;
        let mut extent = None;
        for (point, &index) in features::singular_vertices(s, doc.points)
            .iter()
            .zip(&s.singular_vertices)
        {
            let mut wkb = wkb_header(WKB_POINT);
            wkb.extend_from_slice(&point.x().to_le_bytes());
            wkb.extend_from_slice(&point.y().to_le_bytes());
            extent = union(extent, envelope(&[point.0]));
            // A point's envelope is the point: GeoPackage leaves it out.
            insert.execute(params![geometry(srs_id, None, &wkb), index])?;
        }
        drop(insert);
        layer.set_extent(&tx, extent)?;
    }
    tx.commit()?;
    Ok(db.serialize(rusqlite::MAIN_DB)?.to_vec())
}

/// The srs_id of the document's CRS, its row added where the GeoPackage lacks it.
fn spatial_ref_sys(db: &Connection, crs: Option<&Crs>) -> rusqlite::Result<i64> {
    let Some(crs) = crs else {
        return Ok(-1);
    };
    let definition = crs
        .wkt()
        .map_or_else(|| "undefined".to_string(), |w| w.into_owned());
    let name = crs.title();
    // (GeoPackage's srs_id, like its geometries' header, is a 32-bit integer.)
    let (srs_id, organization) = match crs.epsg().and_then(|c| i32::try_from(c).ok()) {
        Some(code) => (i64::from(code), "EPSG"),
        None => (OWN_SRS_ID, "NONE"),
    };
    db.execute(
        "INSERT OR IGNORE INTO gpkg_spatial_ref_sys VALUES (?1, ?2, ?3, ?4, ?5, NULL)",
        params![name, srs_id, organization, srs_id, definition],
    )?;
    Ok(srs_id)
}

/// A feature table registered in the GeoPackage's contents and geometry columns.
struct Layer {
    name: &'static str,
}

impl Layer {
    fn create(
        db: &Connection,
        name: &'static str,
        geometry_type: &str,
        columns: &str,
        description: &str,
        srs_id: i64,
    ) -> rusqlite::Result<Layer> {
        db.execute_batch(&format!(
            "CREATE TABLE {name} (fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, geom {geometry_type}, {columns})"
        ))?;
        db.execute(
            "INSERT INTO gpkg_contents (table_name, data_type, identifier, description, srs_id) \
             VALUES (?1, 'features', ?1, ?2, ?3)",
            params![name, description, srs_id],
        )?;
        db.execute(
            "INSERT INTO gpkg_geometry_columns VALUES (?1, 'geom', ?2, ?3, 0, 0)",
            params![name, geometry_type, srs_id],
        )?;
        Ok(Layer { name })
    }

    /// Records the layer's bounding box (left empty for an empty layer).
    fn set_extent(&self, db: &Connection, extent: Option<[f64; 4]>) -> rusqlite::Result<()> {
        if let Some([min_x, min_y, max_x, max_y]) = extent {
            db.execute(
                "UPDATE gpkg_contents SET min_x = ?2, min_y = ?3, max_x = ?4, max_y = ?5 WHERE table_name = ?1",
                params![self.name, min_x, min_y, max_x, max_y],
            )?;
        }
        Ok(())
    }
}

const WKB_POINT: u32 = 1;
const WKB_LINESTRING: u32 = 2;
const WKB_POLYGON: u32 = 3;

/// A little-endian WKB geometry's first bytes.
fn wkb_header(geometry_type: u32) -> Vec<u8> {
    let mut wkb = vec![1];
    wkb.extend_from_slice(&geometry_type.to_le_bytes());
    wkb
}

fn put_u32(wkb: &mut Vec<u8>, n: usize) {
    // A ring or a part count past u32 cannot come from a shape of u32-indexed points.
    wkb.extend_from_slice(&u32::try_from(n).unwrap_or(u32::MAX).to_le_bytes());
}

fn put_coords(wkb: &mut Vec<u8>, coords: &[geo_types::Coord<f64>]) {
    put_u32(wkb, coords.len());
    for c in coords {
        wkb.extend_from_slice(&c.x.to_le_bytes());
        wkb.extend_from_slice(&c.y.to_le_bytes());
    }
}

/// `[min_x, min_y, max_x, max_y]` of some coordinates.
fn envelope(coords: &[geo_types::Coord<f64>]) -> Option<[f64; 4]> {
    coords
        .iter()
        .fold(None, |b, c| union(b, Some([c.x, c.y, c.x, c.y])))
}

fn union(a: Option<[f64; 4]>, b: Option<[f64; 4]>) -> Option<[f64; 4]> {
    match (a, b) {
        (Some(a), Some(b)) => Some([
            a[0].min(b[0]),
            a[1].min(b[1]),
            a[2].max(b[2]),
            a[3].max(b[3]),
        ]),
        (a, b) => a.or(b),
    }
}

/// A GeoPackage geometry blob: the "GP" header (version 0, little-endian, the envelope
/// where given as min x, max x, min y, max y), then the WKB.
fn geometry(srs_id: i64, envelope: Option<[f64; 4]>, wkb: &[u8]) -> Vec<u8> {
    let mut blob = vec![
        b'G',
        b'P',
        0,
        1 | if envelope.is_some() { 1 << 1 } else { 0 },
    ];
    // srs_ids are those above: -1, an EPSG code or OWN_SRS_ID, all within i32.
    blob.extend_from_slice(&(srs_id as i32).to_le_bytes());
    if let Some([min_x, min_y, max_x, max_y]) = envelope {
        for v in [min_x, max_x, min_y, max_y] {
            blob.extend_from_slice(&v.to_le_bytes());
        }
    }
    blob.extend_from_slice(wkb);
    blob
}
