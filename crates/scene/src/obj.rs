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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_and_malformed_files() {
        let dir = std::env::temp_dir().join(format!("cherenkov-obj-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("q.obj");
        std::fs::write(
            &p,
            "o a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n",
        )
        .unwrap();
        let m = read_obj(&p).unwrap();
        assert_eq!(m.indices.len(), 6);
        assert!(m.normals.is_some() && m.uvs.is_none());
        for bad in [
            "f 1 2 99\n",
            "v 0 0\nf 1 1 1\n",
            "v x y z\n",
            "f\n",
            "vt 0\nf 1/5 1/5 1/5\n",
            "v 0 0 0\nf 0 -5 1\n",
        ] {
            std::fs::write(&p, bad).unwrap();
            let _ = read_obj(&p);
        }
        assert!(read_obj(&dir.join("none.obj")).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
