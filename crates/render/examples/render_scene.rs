//! The renderer as a library: parse a scene, build it, take its own settings with a few overrides,
//! render, write. `cargo run --release -p cherenkov-render --example render_scene -- SCENE OUT.exr`
use cherenkov_render::scene::RenderScene;
use cherenkov_render::settings::{render, Overrides, RenderSettings};
use std::path::Path;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let (scene_path, out) = match args.as_slice() {
        [_, s, o] => (s, o),
        _ => return Err("usage: render_scene SCENE.pbrt OUT.exr|OUT.png".into()),
    };
    let desc = cherenkov_scene::parse_file(Path::new(scene_path)).map_err(|e| e.to_string())?;
    let scene = RenderScene::build(&desc)?;
    let overrides = Overrides {
        seed: Some(7),
        ..Default::default()
    };
    let settings = RenderSettings::from_scene(&desc, &overrides)?;
    let (film, _stats) = render(&scene, &settings, &|_| {}, &|| false)?;
    cherenkov_film::write_image(Path::new(out), &film.image(0.0), 0.0, &[])
}
