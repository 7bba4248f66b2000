//! Prints how long reading a 1-million-triangle binary PLY takes (plain and gzipped), through a scene
//! file as a user would load it: `cargo bench -p cherenkov-scene --bench ply`.

use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// Writes an n x n grid of quads as 2 n^2 triangles with normals and uvs.
fn write_grid(path: &Path, n: u32, gzip: bool) -> usize {
    let nv = (n + 1) * (n + 1);
    let nf = 2 * n * n;
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\ncomment benchmark grid\nelement vertex {nv}\n\
         property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n\
         property float u\nproperty float v\nelement face {nf}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes();
    b.reserve(nv as usize * 32 + nf as usize * 13);
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            let z = (u * 20.0).sin() * (v * 20.0).cos() * 0.05;
            for x in [u, v, z, 0.0, 0.0, 1.0, u, v] {
                b.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            for f in [[a, a + 1, a + n + 2], [a, a + n + 2, a + n + 1]] {
                b.push(3);
                f.iter()
                    .for_each(|x| b.extend_from_slice(&(*x as i32).to_le_bytes()));
            }
        }
    }
    let bytes = if gzip {
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        e.write_all(&b).unwrap();
        e.finish().unwrap()
    } else {
        b
    };
    std::fs::write(path, &bytes).unwrap();
    bytes.len()
}

/// Writes a pbrt text scene with one `trianglemesh` of an n x n grid (2 n^2 triangles).
fn write_text_grid(path: &Path, n: u32) -> usize {
    let mut s = String::from("WorldBegin\nShape \"trianglemesh\"\n  \"point3 P\" [\n");
    for j in 0..=n {
        for i in 0..=n {
            s.push_str(&format!(
                "{} {} 0.0125 ",
                i as f32 / n as f32,
                j as f32 / n as f32
            ));
        }
        s.push('\n');
    }
    s.push_str("]\n  \"integer indices\" [\n");
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            s.push_str(&format!(
                "{} {} {} {} {} {}\n",
                a,
                a + 1,
                a + n + 2,
                a,
                a + n + 2,
                a + n + 1
            ));
        }
    }
    s.push_str("]\n");
    std::fs::write(path, &s).unwrap();
    s.len()
}

fn time_scene(label: &str, scene: &Path, size: usize) {
    let mut times = Vec::new();
    let mut tris = 0;
    for _ in 0..5 {
        let t = Instant::now();
        let s = cherenkov_scene::parse_file(scene).expect("benchmark scene parses");
        times.push(t.elapsed().as_secs_f64());
        tris = s.triangle_count();
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{label}: {tris} triangles, {:.1} MB on disk: best {:.1} ms, median {:.1} ms ({:.1} M triangles/s)",
        size as f64 / 1e6,
        times[0] * 1e3,
        times[2] * 1e3,
        tris as f64 / times[2] / 1e6
    );
}

fn main() {
    let dir = std::env::temp_dir().join(format!("cherenkov-ply-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let n = 708; // 2 * 708^2 = 1,002,528 triangles
    for (name, gzip) in [("grid.ply", false), ("grid.ply.gz", true)] {
        let size = write_grid(&dir.join(name), n, gzip);
        let scene = dir.join(format!("{name}.pbrt"));
        std::fs::write(
            &scene,
            format!("WorldBegin\nShape \"plymesh\" \"string filename\" \"{name}\"\n"),
        )
        .unwrap();
        time_scene(name, &scene, size);
    }
    let text = dir.join("grid-text.pbrt");
    let size = write_text_grid(&text, n);
    time_scene("grid-text.pbrt (trianglemesh)", &text, size);
    std::fs::remove_dir_all(&dir).unwrap();
}
