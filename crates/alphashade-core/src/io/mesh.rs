//! A [`Mesh`] as Wavefront OBJ or ascii PLY (z = 0): its vertices and triangles, numbered
//! as the mesh numbers them.

use std::io::Write;

use crate::mesh::Mesh;

/// Writes `mesh` as OBJ, after a comment line `comment`.
///
/// ```
/// use alphashade_core::{io::mesh::write_obj, Alpha, AlphaShape, MeshOptions};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let mesh = AlphaShape::new(&points).unwrap().mesh(Alpha::radius(1.0).unwrap(), &MeshOptions::default()).unwrap();
/// let mut obj = Vec::new();
/// write_obj(&mesh, "a square", &mut obj).unwrap();
/// let obj = String::from_utf8(obj).unwrap();
/// assert!(obj.starts_with("# a square\n"));
/// assert_eq!(obj.lines().filter(|l| l.starts_with("v ")).count(), 4);
/// assert_eq!(obj.lines().filter(|l| l.starts_with("f ")).count(), 2);
/// ```
pub fn write_obj<W: Write + ?Sized>(
    mesh: &Mesh,
    comment: &str,
    out: &mut W,
) -> std::io::Result<()> {
    writeln!(out, "# {comment}")?;
    for p in &mesh.vertices {
        writeln!(out, "v {} {} 0", p[0], p[1])?;
    }
    for [a, b, c] in mesh.triangles() {
        writeln!(out, "f {} {} {}", a + 1, b + 1, c + 1)?;
    }
    Ok(())
}

/// Writes `mesh` as ascii PLY, with `comment` in its header.
///
/// ```
/// use alphashade_core::{io::mesh::write_ply, Alpha, AlphaShape, MeshOptions};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let mesh = AlphaShape::new(&points).unwrap().mesh(Alpha::radius(1.0).unwrap(), &MeshOptions::default()).unwrap();
/// let mut ply = Vec::new();
/// write_ply(&mesh, "a square", &mut ply).unwrap();
/// let ply = String::from_utf8(ply).unwrap();
/// assert!(ply.contains("element vertex 4\n") && ply.contains("element face 2\n"));
/// ```
pub fn write_ply<W: Write + ?Sized>(
    mesh: &Mesh,
    comment: &str,
    out: &mut W,
) -> std::io::Result<()> {
    writeln!(out, "ply\nformat ascii 1.0\ncomment {comment}")?;
    writeln!(
        out,
        "element vertex {}\nproperty double x\nproperty double y\nproperty double z",
        mesh.vertices.len()
    )?;
    writeln!(
        out,
        "element face {}\nproperty list uchar uint vertex_indices\nend_header",
        mesh.triangle_count()
    )?;
    for p in &mesh.vertices {
        writeln!(out, "{} {} 0", p[0], p[1])?;
    }
    for [a, b, c] in mesh.triangles() {
        writeln!(out, "3 {a} {b} {c}")?;
    }
    Ok(())
}
