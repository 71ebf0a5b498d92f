//! PLY input: a `vertex` element with `x` and `y` properties, ascii or binary little-endian.

use std::io::BufRead;

use super::{checked, parse_error, shown, MAX_LINE_BYTES, MAX_POINTS};
use crate::error::{Error, Result};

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

pub(super) fn read_ply<R: BufRead>(mut reader: R, source_name: &str) -> Result<Vec<[f64; 2]>> {
    let mut line = String::new();
    let mut line_no = 0usize;
    let next_line = |reader: &mut R, line: &mut String, line_no: &mut usize| -> Result<bool> {
        line.clear();
        *line_no += 1;
        let mut raw = Vec::new();
        let n = std::io::Read::take(&mut *reader, MAX_LINE_BYTES as u64 + 1)
            .read_until(b'\n', &mut raw)
            .map_err(|e| Error::io(source_name, e))?;
        if raw.len() > MAX_LINE_BYTES {
            return Err(parse_error(
                source_name,
                *line_no,
                format!("a PLY header line longer than {MAX_LINE_BYTES} bytes"),
            ));
        }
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
    if count > MAX_POINTS {
        return Err(parse_error(
            source_name,
            line_no,
            format!("the PLY header counts {count} vertices, more than the {MAX_POINTS} an input may have"),
        ));
    }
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
    // Grown as the vertices come (a header may count more than the file holds); memory
    // running out is an error, not an abort.
    let mut points: Vec<[f64; 2]> = Vec::new();
    let push = |points: &mut Vec<[f64; 2]>, p: [f64; 2], v: usize| -> Result<()> {
        if points.len() == points.capacity() {
            let more = points.len().clamp(1 << 12, 1 << 24).min(count - v);
            points.try_reserve_exact(more).map_err(|_| {
                parse_error(
                    source_name,
                    v + 1,
                    format!("not enough memory for {count} points"),
                )
            })?;
        }
        points.push(p);
        Ok(())
    };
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
            push(&mut points, checked(source_name, v + 1, x, y)?, v)?;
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
            push(
                &mut points,
                checked(source_name, line_no, get(ix)?, get(iy)?)?,
                v,
            )?;
        }
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::super::{read_points, InputFormat};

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
        // A header counting more vertices than the file holds, and a header without end.
        let lying = "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nend_header\n1 2\n";
        let e = read_points(lying.as_bytes(), "p", InputFormat::Ply)
            .unwrap_err()
            .to_string();
        assert!(e.contains("ends after 1 of 4000000000"), "{e}");
        let endless =
            std::io::BufReader::new(std::io::Read::chain(&b"ply\n"[..], std::io::repeat(b'x')));
        let e = read_points(endless, "p", InputFormat::Ply)
            .unwrap_err()
            .to_string();
        assert!(e.contains("longer than"), "{e}");
        let e = read_points(
            lying.replace("4000000000", "99999999999").as_bytes(),
            "p",
            InputFormat::Ply,
        );
        assert!(e.unwrap_err().to_string().contains("more than the"));
    }
}
