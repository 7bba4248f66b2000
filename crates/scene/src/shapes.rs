//! Shapes: analytic `sphere disk cylinder`, and every mesh-like shape (`trianglemesh bilinearmesh
//! loopsubdiv plymesh objmesh`) turned into a checked triangle [`Mesh`].

use crate::description::*;
use crate::error::SceneError;
use crate::params::Params;
use crate::parser::Tables;
use crate::values::float_tex_opt;
use crate::{obj, ply, subdiv};
use std::path::Path;
use std::sync::Arc;

/// Largest number of triangles loop subdivision may produce.
const MAX_SUBDIV_TRIANGLES: usize = 1 << 22;

fn f32s3(v: Vec<[f64; 3]>) -> Vec<[f32; 3]> {
    v.into_iter().map(|p| p.map(|x| x as f32)).collect()
}

/// Checks a mesh's indices and attribute counts. Index errors are fatal; attribute counts that do not
/// match the vertices drop the attribute with a warning (as pbrt does).
pub(crate) fn check_mesh(
    mut m: Mesh,
    what: &str,
    loc: &Loc,
    w: &mut Vec<Warning>,
) -> Result<Mesh, SceneError> {
    let n = m.positions.len();
    if !m.indices.len().is_multiple_of(3) {
        return Err(SceneError::new(
            loc.clone(),
            format!(
                "expected a multiple of 3 indices for {what}, found {}",
                m.indices.len()
            ),
        ));
    }
    if let Some((i, &bad)) = m.indices.iter().enumerate().find(|(_, &v)| v as usize >= n) {
        return Err(SceneError::new(
            loc.clone(),
            format!("expected vertex indices below {n} for {what}, found {bad} (index number {i})"),
        ));
    }
    if m.normals.as_ref().is_some_and(|v| v.len() != n) {
        w.push(Warning {
            loc: loc.clone(),
            message: format!(
                "{what}: {} normals for {n} vertices; the normals are dropped",
                m.normals.as_ref().map_or(0, Vec::len)
            ),
        });
        m.normals = None;
    }
    if m.uvs.as_ref().is_some_and(|v| v.len() != n) {
        w.push(Warning {
            loc: loc.clone(),
            message: format!(
                "{what}: {} uvs for {n} vertices; the uvs are dropped",
                m.uvs.as_ref().map_or(0, Vec::len)
            ),
        });
        m.uvs = None;
    }
    Ok(m)
}

fn indices(
    p: &mut Params,
    n_per_face: usize,
    n_vertices: usize,
    what: &str,
    loc: &Loc,
    w: &mut Vec<Warning>,
) -> Result<Vec<u32>, SceneError> {
    let loc = p.loc("indices").unwrap_or_else(|| loc.clone());
    match p.ints("indices", w) {
        Some(v) => {
            if !v.len().is_multiple_of(n_per_face) {
                return Err(SceneError::new(
                    loc,
                    format!(
                        "expected a multiple of {n_per_face} indices for {what}, found {}",
                        v.len()
                    ),
                ));
            }
            v.iter()
                .map(|&i| {
                    u32::try_from(i).ok().filter(|&u| (u as usize) < n_vertices).ok_or_else(|| {
                        SceneError::new(loc.clone(), format!("expected vertex indices in 0..{n_vertices} for {what}, found {i}"))
                    })
                })
                .collect()
        }
        None if n_vertices == n_per_face => Ok((0..n_per_face as u32).collect()),
        None => Err(SceneError::new(
            loc,
            format!(
                "expected \"integer indices\" for {what} with {n_vertices} vertices, found none"
            ),
        )),
    }
}

fn positions(
    p: &mut Params,
    what: &str,
    loc: &Loc,
    w: &mut Vec<Warning>,
) -> Result<Vec<[f64; 3]>, SceneError> {
    p.vec3s("P", w).ok_or_else(|| {
        SceneError::new(
            loc.clone(),
            format!("expected vertex positions \"point3 P\" for {what}, found none"),
        )
    })
}

fn uvs(p: &mut Params, w: &mut Vec<Warning>) -> Option<Vec<[f32; 2]>> {
    let v = if p.peek("uv").is_some() {
        p.vec2s("uv", w)
    } else {
        p.vec2s("st", w)
    };
    v.map(|v| v.into_iter().map(|t| [t[0] as f32, t[1] as f32]).collect())
}

fn file_mesh(
    p: &mut Params,
    ty: &str,
    loc: &Loc,
    base: &Path,
    t: &mut Tables,
    w: &mut Vec<Warning>,
) -> Result<Option<Arc<Mesh>>, SceneError> {
    let floc = p.loc("filename").unwrap_or_else(|| loc.clone());
    let Some(name) = p.string("filename", w) else {
        return Err(SceneError::new(
            loc.clone(),
            format!("expected \"string filename\" for Shape \"{ty}\", found none"),
        ));
    };
    let path = base.join(&name);
    if let Some(m) = t.mesh_cache.get(&path) {
        return Ok(Some(m.clone()));
    }
    let m = if ty == "plymesh" {
        ply::read_ply(&path).map_err(|e| e.at(&path, &floc))?
    } else {
        obj::read_obj(&path).map_err(|m| SceneError::new(floc.clone(), m))?
    };
    let m = Arc::new(check_mesh(m, &format!("{}", path.display()), &floc, w)?);
    t.mesh_cache.insert(path, m.clone());
    Ok(Some(m))
}

/// Builds the shapes of `Shape "ty" ...` (empty, with a warning, for unsupported types).
pub(crate) fn build(
    ty: &str,
    p: &mut Params,
    loc: &Loc,
    base: &Path,
    t: &mut Tables,
    w: &mut Vec<Warning>,
) -> Result<Vec<ShapeKind>, SceneError> {
    let what = format!("Shape \"{ty}\"");
    let positive = |v: f64| v > 0.0 && v.is_finite();
    let phimax = |p: &mut Params, w: &mut Vec<Warning>| {
        p.float_where("phimax", 360.0, "in (0, 360]", |v| v > 0.0 && v <= 360.0, w)
            .map(|v| v as f32)
    };
    let kind = match ty {
        "sphere" => {
            let radius = p.float_where("radius", 1.0, "positive", positive, w)? as f32;
            ShapeKind::Sphere {
                radius,
                zmin: p.f32_or("zmin", -radius, w),
                zmax: p.f32_or("zmax", radius, w),
                phimax: phimax(p, w)?,
            }
        }
        "disk" => {
            let radius = p.float_where("radius", 1.0, "positive", positive, w)?;
            ShapeKind::Disk {
                height: p.f32_or("height", 0.0, w),
                radius: radius as f32,
                inner_radius: p.float_where(
                    "innerradius",
                    0.0,
                    &format!("in [0, radius {radius})"),
                    |v| v >= 0.0 && v < radius,
                    w,
                )? as f32,
                phimax: phimax(p, w)?,
            }
        }
        "cylinder" => ShapeKind::Cylinder {
            radius: p.float_where("radius", 1.0, "positive", positive, w)? as f32,
            zmin: p.f32_or("zmin", -1.0, w),
            zmax: p.f32_or("zmax", 1.0, w),
            phimax: phimax(p, w)?,
        },
        "trianglemesh" => {
            let pos = positions(p, &what, loc, w)?;
            let idx = indices(p, 3, pos.len(), &what, loc, w)?;
            let normals = p.vec3s("N", w).map(f32s3);
            let uvs = uvs(p, w);
            p.ignore(&["S", "faceIndices"]);
            let m = Mesh {
                positions: f32s3(pos),
                indices: idx,
                normals,
                uvs,
            };
            ShapeKind::Mesh(Arc::new(check_mesh(m, &what, loc, w)?))
        }
        "bilinearmesh" => {
            let pos = positions(p, &what, loc, w)?;
            let quads = indices(p, 4, pos.len(), &what, loc, w)?;
            let normals = p.vec3s("N", w).map(f32s3);
            let uvs = uvs(p, w);
            p.ignore(&["faceIndices"]);
            // A bilinear patch (p00 p10 p01 p11) becomes the triangles (p00 p10 p11) and (p00 p11 p01).
            let mut tri = Vec::with_capacity(quads.len() / 4 * 6);
            for q in quads.chunks_exact(4) {
                tri.extend_from_slice(&[q[0], q[1], q[3], q[0], q[3], q[2]]);
            }
            let m = Mesh {
                positions: f32s3(pos),
                indices: tri,
                normals,
                uvs,
            };
            ShapeKind::Mesh(Arc::new(check_mesh(m, &what, loc, w)?))
        }
        "loopsubdiv" => {
            let pos = positions(p, &what, loc, w)?;
            let idx = indices(p, 3, pos.len(), &what, loc, w)?;
            let name = if p.peek("levels").is_some() {
                "levels"
            } else {
                "nlevels"
            };
            let mut levels = p.int_in(name, 3, 0, i64::from(u32::MAX), w)? as u32;
            let mut n = idx.len() / 3;
            for l in 0..levels {
                if n.saturating_mul(4) > MAX_SUBDIV_TRIANGLES {
                    w.push(Warning {
                        loc: loc.clone(),
                        message: format!("loopsubdiv: {levels} levels would exceed {MAX_SUBDIV_TRIANGLES} triangles; {l} levels are used instead"),
                    });
                    levels = l;
                    break;
                }
                n *= 4;
            }
            let m = subdiv::loop_subdivide(&pos, &idx, levels);
            ShapeKind::Mesh(Arc::new(check_mesh(m, &what, loc, w)?))
        }
        "plymesh" | "objmesh" => {
            for n in ["displacement", "edgelength"] {
                if let Some(l) = p.loc(n) {
                    p.ignore(&[n]);
                    w.push(Warning { loc: l, message: format!("plymesh \"{n}\" (displacement) is not supported; the mesh is used undisplaced") });
                }
            }
            match file_mesh(p, ty, loc, base, t, w)? {
                Some(m) => ShapeKind::Mesh(m),
                None => return Ok(Vec::new()),
            }
        }
        _ => {
            w.push(Warning {
                loc: loc.clone(),
                message: format!("unsupported shape \"{ty}\"; it is left out of the scene"),
            });
            p.ignore_all();
            return Ok(Vec::new());
        }
    };
    Ok(vec![kind])
}

/// The shape's `alpha` cut-out, `None` when opaque.
pub(crate) fn alpha(p: &mut Params, t: &Tables, w: &mut Vec<Warning>) -> Option<FloatTex> {
    p.ignore(&["shadowalpha"]);
    match float_tex_opt(p, "alpha", t, w) {
        Some(FloatTex::Value(v)) if v >= 1.0 => None,
        other => other,
    }
}
