//! Prints what a scene holds: `cargo run -p cherenkov-scene --example scene_counts -- FILE...`.

fn main() {
    for a in std::env::args().skip(1) {
        let t = std::time::Instant::now();
        match cherenkov_scene::parse_file(std::path::Path::new(&a)) {
            Ok(s) => {
                let area = s.shapes.iter().filter(|x| x.area_light.is_some()).count();
                println!(
                    "{a}: {} shapes, {} triangles, {} materials, {} textures, {} lights, {} area-light shapes, {} warnings, {:.1} ms",
                    s.shapes.len(),
                    s.triangle_count(),
                    s.materials.len(),
                    s.textures.len(),
                    s.lights.len(),
                    area,
                    s.warnings.len(),
                    t.elapsed().as_secs_f64() * 1e3
                );
                for w in &s.warnings {
                    println!("  warning: {}: {}", w.loc, w.message);
                }
            }
            Err(e) => println!("{a}: ERROR {e}"),
        }
    }
}
