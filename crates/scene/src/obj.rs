//! Wavefront OBJ meshes for `Shape "objmesh" "string filename" "x.obj"`: every object and group of the
//! file becomes one triangle mesh (polygons are triangulated; OBJ materials are not used).

use crate::description::Mesh;
use std::path::Path;

/// Reads an OBJ file into one mesh.
pub(crate) fn read_obj(path: &Path) -> Result<Mesh, String> {
    if !path.is_file() {
        return Err(format!(
            "expected a readable OBJ file, found {} (no such file)",
            path.display()
        ));
    }
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _) = tobj::load_obj(path, &opts).map_err(|e| {
        format!(
            "expected a valid OBJ file, found {} unreadable ({e})",
            path.display()
        )
    })?;
    let mut m = Mesh::default();
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    let (mut all_n, mut all_uv) = (true, true);
    for model in &models {
        let t = &model.mesh;
        let base = m.positions.len() as u32;
        let n = t.positions.len() / 3;
        m.positions
            .extend(t.positions.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        m.indices.extend(t.indices.iter().map(|&i| i + base));
        all_n &= t.normals.len() == n * 3;
        all_uv &= t.texcoords.len() == n * 2;
        normals.extend(t.normals.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        uvs.extend(t.texcoords.chunks_exact(2).map(|c| [c[0], c[1]]));
    }
    m.normals = (all_n && !normals.is_empty()).then_some(normals);
    m.uvs = (all_uv && !uvs.is_empty()).then_some(uvs);
    Ok(m)
}
