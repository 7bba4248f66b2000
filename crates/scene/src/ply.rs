//! PLY meshes: ASCII and binary (both byte orders), optionally gzipped (`.ply.gz`); positions, normals,
//! uvs, triangles and quads (larger polygons are fanned). A header that promises more data than the file
//! holds is an error found before anything is allocated.

use crate::description::{Loc, Mesh};
use crate::error::SceneError;
use std::io::Read;
use std::path::Path;

/// Largest decompressed `.ply.gz` accepted.
const MAX_GZ_BYTES: u64 = 8 << 30;

/// A PLY problem with the header line it concerns (0 for the data section).
#[derive(Debug)]
pub(crate) struct PlyError {
    line: u32,
    message: String,
}

impl PlyError {
    fn new(line: u32, message: impl Into<String>) -> Self {
        PlyError {
            line,
            message: message.into(),
        }
    }

    /// The error as a [`SceneError`] in the PLY file, naming the shape that referenced it.
    /// Problems with the file as a whole (missing, unreadable) are reported where it was named.
    pub fn at(self, path: &Path, from: &Loc) -> SceneError {
        if self.line == 0 && !from.file.is_empty() {
            let msg = if self.message.contains(&*path.to_string_lossy()) {
                self.message
            } else {
                format!("in {}: {}", path.display(), self.message)
            };
            return SceneError::new(from.clone(), msg);
        }
        SceneError::new(
            Loc {
                file: path.display().to_string().into(),
                line: self.line.max(1),
                col: 1,
            },
            format!("{} (PLY file named at {from})", self.message),
        )
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    fn parse(s: &str) -> Option<Ty> {
        Some(match s {
            "char" | "int8" => Ty::I8,
            "uchar" | "uint8" => Ty::U8,
            "short" | "int16" => Ty::I16,
            "ushort" | "uint16" => Ty::U16,
            "int" | "int32" => Ty::I32,
            "uint" | "uint32" => Ty::U32,
            "float" | "float32" => Ty::F32,
            "double" | "float64" => Ty::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Ty::I8 | Ty::U8 => 1,
            Ty::I16 | Ty::U16 => 2,
            Ty::I32 | Ty::U32 | Ty::F32 => 4,
            Ty::F64 => 8,
        }
    }
}

#[derive(Debug)]
enum Prop {
    Scalar(Ty),
    List(Ty, Ty),
}

#[derive(Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<(String, Prop)>,
}

#[derive(Clone, Copy, PartialEq)]
enum Format {
    Ascii,
    Le,
    Be,
}

/// Reads a `.ply` or `.ply.gz` file.
pub(crate) fn read_ply(path: &Path) -> Result<Mesh, PlyError> {
    let meta = std::fs::metadata(path).map_err(|e| {
        PlyError::new(
            0,
            format!(
                "expected a readable PLY file, found {} ({e})",
                path.display()
            ),
        )
    })?;
    if !meta.is_file() {
        return Err(PlyError::new(
            0,
            format!("expected a regular file, found {}", path.display()),
        ));
    }
    let raw = std::fs::read(path)
        .map_err(|e| PlyError::new(0, format!("cannot read {}: {e}", path.display())))?;
    parse_bytes(&raw)
}

/// Parses PLY bytes, decompressing them first if they are gzipped.
pub(crate) fn parse_bytes(raw: &[u8]) -> Result<Mesh, PlyError> {
    let bytes = if raw.starts_with(&[0x1f, 0x8b]) {
        let mut out = Vec::new();
        flate2::read::MultiGzDecoder::new(raw)
            .take(MAX_GZ_BYTES + 1)
            .read_to_end(&mut out)
            .map_err(|e| {
                PlyError::new(
                    0,
                    format!("expected gzip data, found a broken stream ({e})"),
                )
            })?;
        if out.len() as u64 > MAX_GZ_BYTES {
            return Err(PlyError::new(
                0,
                format!("expected at most {MAX_GZ_BYTES} bytes after decompression, found more"),
            ));
        }
        std::borrow::Cow::Owned(out)
    } else {
        std::borrow::Cow::Borrowed(raw)
    };
    parse_ply(&bytes)
}

fn header(bytes: &[u8]) -> Result<(Format, Vec<Element>, usize, u32), PlyError> {
    let mut pos = 0;
    let mut line_no = 0u32;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(end) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(PlyError::new(
                line_no + 1,
                "expected 'end_header', found the end of the file",
            ));
        };
        let line = String::from_utf8_lossy(&bytes[pos..pos + end]);
        let line = line.trim_end_matches('\r');
        pos += end + 1;
        line_no += 1;
        let words: Vec<&str> = line.split_whitespace().collect();
        if line_no == 1 {
            if words != ["ply"] {
                return Err(PlyError::new(1, format!("expected 'ply', found '{line}'")));
            }
            continue;
        }
        match words.as_slice() {
            [] => {}
            ["comment", ..] | ["obj_info", ..] => {}
            ["format", f, _] => {
                format = Some(match *f {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::Le,
                    "binary_big_endian" => Format::Be,
                    _ => return Err(PlyError::new(line_no, format!("expected ascii, binary_little_endian or binary_big_endian, found '{f}'"))),
                });
            }
            ["element", name, count] => {
                let count = count.parse::<u64>().map_err(|_| {
                    PlyError::new(
                        line_no,
                        format!("expected an element count, found '{count}'"),
                    )
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                });
            }
            ["property", "list", ct, it, name] => {
                let (Some(c), Some(i)) = (Ty::parse(ct), Ty::parse(it)) else {
                    return Err(PlyError::new(
                        line_no,
                        format!("expected PLY property types, found '{ct} {it}'"),
                    ));
                };
                if matches!(c, Ty::F32 | Ty::F64) {
                    return Err(PlyError::new(
                        line_no,
                        format!("expected an integer list count type, found '{ct}'"),
                    ));
                }
                let Some(e) = elements.last_mut() else {
                    return Err(PlyError::new(
                        line_no,
                        "expected 'element' before 'property', found 'property'",
                    ));
                };
                e.props.push((name.to_string(), Prop::List(c, i)));
            }
            ["property", ty, name] => {
                let t = Ty::parse(ty).ok_or_else(|| {
                    PlyError::new(
                        line_no,
                        format!("expected a PLY property type, found '{ty}'"),
                    )
                })?;
                let Some(e) = elements.last_mut() else {
                    return Err(PlyError::new(
                        line_no,
                        "expected 'element' before 'property', found 'property'",
                    ));
                };
                e.props.push((name.to_string(), Prop::Scalar(t)));
            }
            ["end_header"] => break,
            _ => {
                return Err(PlyError::new(
                    line_no,
                    format!("expected a PLY header line, found '{line}'"),
                ))
            }
        }
    }
    let format = format.ok_or_else(|| {
        PlyError::new(
            line_no,
            "expected a 'format' line in the header, found none",
        )
    })?;
    Ok((format, elements, pos, line_no))
}

/// A source of property values: binary (either order) or ASCII.
struct Data<'a> {
    bytes: &'a [u8],
    pos: usize,
    format: Format,
}

impl Data<'_> {
    #[inline]
    fn scalar(&mut self, t: Ty) -> Option<f64> {
        if self.format == Format::Ascii {
            return self.ascii();
        }
        let n = t.size();
        let b = self.bytes.get(self.pos..self.pos + n)?;
        self.pos += n;
        let le = self.format == Format::Le;
        macro_rules! get {
            ($t:ty, $n:literal) => {{
                let a: [u8; $n] = b.try_into().ok()?;
                if le {
                    <$t>::from_le_bytes(a)
                } else {
                    <$t>::from_be_bytes(a)
                }
            }};
        }
        Some(match t {
            Ty::I8 => b[0] as i8 as f64,
            Ty::U8 => b[0] as f64,
            Ty::I16 => get!(i16, 2) as f64,
            Ty::U16 => get!(u16, 2) as f64,
            Ty::I32 => get!(i32, 4) as f64,
            Ty::U32 => get!(u32, 4) as f64,
            Ty::F32 => get!(f32, 4) as f64,
            Ty::F64 => get!(f64, 8),
        })
    }

    fn ascii(&mut self) -> Option<f64> {
        let b = self.bytes;
        while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < b.len() && !b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        std::str::from_utf8(&b[start..self.pos])
            .ok()?
            .parse::<f64>()
            .ok()
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }
}

fn min_record_size(e: &Element, format: Format) -> usize {
    e.props
        .iter()
        .map(|(_, p)| match (format, p) {
            (Format::Ascii, _) => 2,
            (_, Prop::Scalar(t)) => t.size(),
            (_, Prop::List(c, _)) => c.size(),
        })
        .sum::<usize>()
        .max(1)
}

fn parse_ply(bytes: &[u8]) -> Result<Mesh, PlyError> {
    let (format, elements, start, header_lines) = header(bytes)?;
    let mut d = Data {
        bytes,
        pos: start,
        format,
    };
    let mut mesh = Mesh::default();
    let mut have_vertices = false;
    let data_line = header_lines + 1;
    for e in &elements {
        let min = min_record_size(e, format);
        let fits = (e.count as u128) * (min as u128) <= d.remaining() as u128;
        if !fits {
            return Err(PlyError::new(
                data_line,
                format!(
                    "expected room for {} '{}' records (at least {min} bytes each), found only {} bytes of data",
                    e.count,
                    e.name,
                    d.remaining()
                ),
            ));
        }
        let count = e.count as usize;
        let find = |names: &[&str]| {
            e.props
                .iter()
                .position(|(n, p)| names.contains(&n.as_str()) && matches!(p, Prop::Scalar(_)))
        };
        if e.name == "vertex" && !have_vertices {
            have_vertices = true;
            let xyz = [find(&["x"]), find(&["y"]), find(&["z"])];
            let nrm = [find(&["nx"]), find(&["ny"]), find(&["nz"])];
            let uv = [
                find(&["u", "s", "texture_u", "texture_s"]),
                find(&["v", "t", "texture_v", "texture_t"]),
            ];
            if xyz.iter().any(Option::is_none) {
                return Err(PlyError::new(
                    data_line,
                    "expected vertex properties x, y and z, found them missing",
                ));
            }
            let has_n = nrm.iter().all(Option::is_some);
            let has_uv = uv.iter().all(Option::is_some);
            mesh.positions.reserve_exact(count);
            let mut normals = Vec::with_capacity(if has_n { count } else { 0 });
            let mut uvs = Vec::with_capacity(if has_uv { count } else { 0 });
            let mut vals = vec![0.0f64; e.props.len()];
            // The common case, binary records of floats only, is read without per-value dispatch.
            let all_f32 = format != Format::Ascii
                && e.props
                    .iter()
                    .all(|(_, p)| matches!(p, Prop::Scalar(Ty::F32)));
            let le = format == Format::Le;
            let stride = 4 * vals.len();
            for r in 0..count {
                if all_f32 {
                    let rec = d
                        .bytes
                        .get(d.pos..d.pos + stride)
                        .ok_or_else(|| truncated(data_line, "vertex", r, count))?;
                    for (v, c) in vals.iter_mut().zip(rec.chunks_exact(4)) {
                        let a = [c[0], c[1], c[2], c[3]];
                        *v = if le {
                            f32::from_le_bytes(a)
                        } else {
                            f32::from_be_bytes(a)
                        } as f64;
                    }
                    d.pos += stride;
                } else {
                    for (k, (_, p)) in e.props.iter().enumerate() {
                        vals[k] = match p {
                            Prop::Scalar(t) => d.scalar(*t),
                            Prop::List(c, i) => skip_list(&mut d, *c, *i).map(|_| 0.0),
                        }
                        .ok_or_else(|| truncated(data_line, "vertex", r, count))?;
                    }
                }
                let g = |i: Option<usize>| vals[i.unwrap_or(0)] as f32;
                mesh.positions.push([g(xyz[0]), g(xyz[1]), g(xyz[2])]);
                if has_n {
                    normals.push([g(nrm[0]), g(nrm[1]), g(nrm[2])]);
                }
                if has_uv {
                    uvs.push([g(uv[0]), g(uv[1])]);
                }
            }
            mesh.normals = has_n.then_some(normals);
            mesh.uvs = has_uv.then_some(uvs);
        } else if e.name == "face" {
            let idx_prop = e.props.iter().position(|(n, p)| {
                matches!(n.as_str(), "vertex_indices" | "vertex_index")
                    && matches!(p, Prop::List(..))
            });
            let Some(idx_prop) = idx_prop else {
                return Err(PlyError::new(
                    data_line,
                    "expected a face property list 'vertex_indices', found none",
                ));
            };
            mesh.indices.reserve(count.saturating_mul(3));
            let nv = mesh.positions.len() as f64;
            let mut poly: Vec<u32> = Vec::with_capacity(8);
            let int_faces = match e.props.as_slice() {
                [(_, Prop::List(Ty::U8, t @ (Ty::I32 | Ty::U32)))] if format != Format::Ascii => {
                    Some(*t)
                }
                _ => None,
            };
            if let Some(t) = int_faces {
                // The common case, faces of one uchar-counted int list, read without per-value dispatch.
                let le = format == Format::Le;
                let nvu = mesh.positions.len() as u64;
                for r in 0..count {
                    let trunc = || truncated(data_line, "face", r, count);
                    let n = *d.bytes.get(d.pos).ok_or_else(trunc)? as usize;
                    let rec = d
                        .bytes
                        .get(d.pos + 1..d.pos + 1 + 4 * n)
                        .ok_or_else(trunc)?;
                    poly.clear();
                    for c in rec.chunks_exact(4) {
                        let a = [c[0], c[1], c[2], c[3]];
                        let v = if le {
                            u32::from_le_bytes(a)
                        } else {
                            u32::from_be_bytes(a)
                        };
                        if v as u64 >= nvu {
                            let shown = if t == Ty::I32 {
                                (v as i32).to_string()
                            } else {
                                v.to_string()
                            };
                            return Err(PlyError::new(
                                data_line,
                                format!("expected vertex indices below {nvu} in face {r}, found {shown}"),
                            ));
                        }
                        poly.push(v);
                    }
                    d.pos += 1 + 4 * n;
                    for j in 1..poly.len().saturating_sub(1) {
                        mesh.indices
                            .extend_from_slice(&[poly[0], poly[j], poly[j + 1]]);
                    }
                }
                continue;
            }
            for r in 0..count {
                for (k, (_, p)) in e.props.iter().enumerate() {
                    match p {
                        Prop::List(c, i) if k == idx_prop => {
                            let n = d
                                .scalar(*c)
                                .ok_or_else(|| truncated(data_line, "face", r, count))?;
                            if !(0.0..=1.0e6).contains(&n) || n.fract() != 0.0 {
                                return Err(PlyError::new(
                                    data_line,
                                    format!("expected a polygon size for face {r}, found {n}"),
                                ));
                            }
                            poly.clear();
                            for _ in 0..n as usize {
                                let v = d
                                    .scalar(*i)
                                    .ok_or_else(|| truncated(data_line, "face", r, count))?;
                                if !(v >= 0.0 && v < nv) || v.fract() != 0.0 {
                                    return Err(PlyError::new(
                                        data_line,
                                        format!("expected vertex indices below {nv} in face {r}, found {v}"),
                                    ));
                                }
                                poly.push(v as u32);
                            }
                            for j in 1..poly.len().saturating_sub(1) {
                                mesh.indices
                                    .extend_from_slice(&[poly[0], poly[j], poly[j + 1]]);
                            }
                        }
                        Prop::List(c, i) => {
                            skip_list(&mut d, *c, *i)
                                .ok_or_else(|| truncated(data_line, "face", r, count))?;
                        }
                        Prop::Scalar(t) => {
                            d.scalar(*t)
                                .ok_or_else(|| truncated(data_line, "face", r, count))?;
                        }
                    }
                }
            }
        } else {
            for r in 0..count {
                for (_, p) in &e.props {
                    match p {
                        Prop::Scalar(t) => d.scalar(*t).map(|_| ()),
                        Prop::List(c, i) => skip_list(&mut d, *c, *i),
                    }
                    .ok_or_else(|| truncated(data_line, &e.name, r, count))?;
                }
            }
        }
    }
    if !have_vertices {
        return Err(PlyError::new(
            data_line,
            "expected a 'vertex' element, found none",
        ));
    }
    Ok(mesh)
}

fn skip_list(d: &mut Data, c: Ty, i: Ty) -> Option<()> {
    let n = d.scalar(c)?;
    if !(0.0..=1.0e9).contains(&n) {
        return None;
    }
    for _ in 0..n as usize {
        d.scalar(i)?;
    }
    Some(())
}

fn truncated(line: u32, what: &str, r: usize, count: usize) -> PlyError {
    PlyError::new(line, format!("expected {count} '{what}' records, found the data ending (or unreadable) at record {r}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary(le: bool, faces: &[&[u32]]) -> Vec<u8> {
        let order = if le {
            "binary_little_endian"
        } else {
            "binary_big_endian"
        };
        let mut b = format!(
            "ply\nformat {order} 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
             property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\n\
             element face {}\nproperty list uchar int vertex_indices\nend_header\n",
            faces.len()
        )
        .into_bytes();
        for i in 0..4 {
            for v in [i as f32, 0.0, 1.0, 0.0, 0.0, 1.0, 0.5, 0.25] {
                b.extend_from_slice(&if le { v.to_le_bytes() } else { v.to_be_bytes() });
            }
        }
        for f in faces {
            b.push(f.len() as u8);
            for &i in *f {
                b.extend_from_slice(&if le {
                    (i as i32).to_le_bytes()
                } else {
                    (i as i32).to_be_bytes()
                });
            }
        }
        b
    }

    #[test]
    fn binary_both_byte_orders_with_quads() {
        for le in [true, false] {
            let m = parse_ply(&binary(le, &[&[0, 1, 2], &[0, 1, 2, 3]])).unwrap();
            assert_eq!(m.positions.len(), 4);
            assert_eq!(m.positions[3], [3.0, 0.0, 1.0]);
            assert_eq!(m.indices, vec![0, 1, 2, 0, 1, 2, 0, 2, 3]);
            assert_eq!(m.normals.as_ref().unwrap()[0], [0.0, 0.0, 1.0]);
            assert_eq!(m.uvs.as_ref().unwrap()[1], [0.5, 0.25]);
        }
    }

    #[test]
    fn ascii_with_extra_elements() {
        let src = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n\
                   element edge 1\nproperty int a\nproperty int b\nelement face 1\nproperty list uchar uint vertex_index\n\
                   end_header\n0 0 0\n1 0 0\n0 1 0\n0 1\n3 0 1 2\n";
        let m = parse_ply(src.as_bytes()).unwrap();
        assert_eq!(m.indices, vec![0, 1, 2]);
        assert!(m.normals.is_none());
    }

    #[test]
    fn lying_headers_and_bad_indices_are_errors() {
        let mut b = binary(true, &[&[0, 1, 2]]);
        let s =
            String::from_utf8_lossy(&b).replace("element vertex 4", "element vertex 4000000000000");
        b = s.into_bytes();
        let e = parse_ply(&b).unwrap_err();
        assert!(e.message.contains("expected room"), "{}", e.message);
        let b = binary(true, &[&[0, 1, 9]]);
        assert!(parse_ply(&b).unwrap_err().message.contains("below 4"));
        let b = binary(true, &[&[0, 1, 2]]);
        assert!(parse_ply(&b[..b.len() - 2])
            .unwrap_err()
            .message
            .contains("ending"));
        assert!(parse_ply(b"ply\nformat ascii 1.0\n")
            .unwrap_err()
            .message
            .contains("end_header"));
        assert!(parse_ply(b"obj\n").is_err());
        assert!(parse_ply(b"ply\nformat ascii 1.0\nproperty float x\nend_header\n").is_err());
    }

    #[test]
    fn gzipped_files_are_read() {
        use flate2::write::GzEncoder;
        use std::io::Write;
        let dir = std::env::temp_dir().join(format!("cherenkov-ply-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.ply.gz");
        let mut enc = GzEncoder::new(Vec::new(), flate2::Compression::fast());
        enc.write_all(&binary(true, &[&[0, 1, 2]])).unwrap();
        std::fs::write(&path, enc.finish().unwrap()).unwrap();
        let m = read_ply(&path).unwrap();
        assert_eq!(m.indices.len(), 3);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
