//! Entry points of the scene-crate targets: each takes arbitrary bytes, and may only return (a
//! panic is a bug).

use std::path::Path;

/// The scene parser on bytes as text (invalid UTF-8 replaced); relative includes and meshes resolve
/// in a directory that does not exist. Returns whether the text parsed.
pub fn scene_parser(data: &[u8]) -> bool {
    let text = String::from_utf8_lossy(data);
    cherenkov_scene::parse_str(&text, "fuzz.pbrt", Path::new("/nonexistent/cherenkov-fuzz")).is_ok()
}

/// The PLY reader (ASCII, binary, gzipped); a mesh it returns has indices inside its vertices.
/// Returns whether the bytes parsed.
pub fn ply(data: &[u8]) -> bool {
    match cherenkov_scene::parse_ply_bytes(data, "fuzz.ply") {
        Ok(mesh) => {
            let n = mesh.positions.len();
            assert!(
                mesh.indices.iter().all(|&i| (i as usize) < n),
                "a mesh index is outside the {n} vertices"
            );
            assert!(
                mesh.indices.len() % 3 == 0,
                "indices are not whole triangles"
            );
            assert!(
                mesh.normals.as_ref().is_none_or(|v| v.len() == n),
                "normals per vertex"
            );
            assert!(
                mesh.uvs.as_ref().is_none_or(|v| v.len() == n),
                "uvs per vertex"
            );
            true
        }
        Err(_) => false,
    }
}
