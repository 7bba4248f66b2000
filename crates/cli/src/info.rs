//! `cherenkov info SCENE`: parses a scene, builds it as a render would, and prints what it holds
//! (shapes, triangles, materials, lights, camera, film, integrator settings and every warning), so a
//! file can be checked before a long render. A scene that cannot be read or built (a malformed file,
//! a Cherenkov light with an unknown particle) prints `file:line:col: ...` and exits non-zero;
//! `--strict` makes every warning such an error.

use cherenkov_scene::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `cherenkov info`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scene file (pbrt-v3 or pbrt-v4 syntax).
    pub scene: PathBuf,
    /// Print at most this many warnings (all are counted).
    #[arg(long, default_value_t = 50)]
    pub max_warnings: usize,
    /// Treat every warning as an error: exit non-zero if there is any.
    #[arg(long)]
    pub strict: bool,
}

/// Runs `cherenkov info`.
pub fn run(args: Args) -> ExitCode {
    let scene = match parse_file(&args.scene) {
        Ok(scene) => scene,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    // The render-side build checks what the parser leaves to the renderer (lights, media, tracks).
    let built = cherenkov_render::scene::RenderScene::build(&scene);
    let build_warnings = built.as_ref().map_or(&[][..], |b| &b.warnings[..]);
    print!(
        "{}",
        summary(
            &args.scene.display().to_string(),
            &scene,
            build_warnings,
            args.max_warnings
        )
    );
    let built = match built {
        Ok(built) => built,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if scene.film.time.is_some() && built.has_media() {
        println!(
            "time bins: refused by render: time-resolved rendering does not support participating \
             media yet"
        );
    }
    if has_cherenkov_lights(&scene) {
        print!(
            "{}",
            cherenkov_render::cherenkov::track_summary(&built.lights, 8)
        );
        print!(
            "{}",
            cherenkov_render::cherenkov::timing::time_summary(&built)
        );
    }
    let warnings = scene.warnings.len() + built.warnings.len();
    if args.strict && warnings > 0 {
        eprintln!("error: {warnings} warning(s), and --strict makes warnings errors");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

/// True when the scene has a Cherenkov light (a beam or a surface emitter).
fn has_cherenkov_lights(s: &Scene) -> bool {
    let beams = s
        .lights
        .iter()
        .any(|l| matches!(l.kind, LightKind::Cherenkov(_)));
    let surfaces = s
        .shapes
        .iter()
        .any(|x| matches!(x.area_light, Some(AreaLightDesc::Cherenkov(_))));
    beams || surfaces
}

fn material_name(k: &MaterialKind) -> &'static str {
    match k {
        MaterialKind::Diffuse { .. } => "diffuse",
        MaterialKind::Dielectric { .. } => "dielectric",
        MaterialKind::ThinDielectric { .. } => "thindielectric",
        MaterialKind::Conductor { .. } => "conductor",
        MaterialKind::Mirror { .. } => "mirror",
        MaterialKind::CoatedDiffuse { .. } => "coateddiffuse",
        MaterialKind::Plastic { .. } => "plastic",
        MaterialKind::Substrate { .. } => "substrate",
        MaterialKind::Uber { .. } => "uber",
        MaterialKind::Translucent { .. } => "translucent",
        MaterialKind::DiffuseTransmission { .. } => "diffusetransmission",
        MaterialKind::Mix { .. } => "mix",
        MaterialKind::Interface => "interface",
    }
}

fn filter_name(k: &FilterKind) -> String {
    match k {
        FilterKind::Box => "box".into(),
        FilterKind::Triangle => "triangle".into(),
        FilterKind::Gaussian { sigma, .. } => format!("gaussian (sigma {sigma})"),
        FilterKind::Mitchell { b, c } => format!("mitchell (B {b}, C {c})"),
        FilterKind::Sinc { tau } => format!("sinc (tau {tau})"),
    }
}

fn light_name(k: &LightKind) -> &'static str {
    match k {
        LightKind::Point { .. } => "point",
        LightKind::Spot { .. } => "spot",
        LightKind::Distant { .. } => "distant",
        LightKind::Infinite { .. } => "infinite",
        LightKind::Cherenkov(_) => "cherenkov",
    }
}

/// "3 diffuse, 1 conductor" from names.
fn tally<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let mut m: BTreeMap<&str, usize> = BTreeMap::new();
    names.for_each(|n| *m.entry(n).or_default() += 1);
    if m.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = m.iter().map(|(k, v)| format!("{v} {k}")).collect();
    format!(" ({})", parts.join(", "))
}

fn vec3(v: [f64; 3]) -> String {
    let f = |x: f64| {
        let s = format!("{:.4}", x + 0.0);
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    format!("({}, {}, {})", f(v[0]), f(v[1]), f(v[2]))
}

fn param_value(v: &ParamValue) -> String {
    let list = |items: Vec<String>| {
        if items.len() == 1 {
            items[0].clone()
        } else {
            format!("[{}]", items.join(" "))
        }
    };
    match v {
        ParamValue::Int(v) => list(v.iter().map(|x| x.to_string()).collect()),
        ParamValue::Float(v) => list(v.iter().map(|x| x.to_string()).collect()),
        ParamValue::Bool(v) => list(v.iter().map(|x| x.to_string()).collect()),
        ParamValue::String(v) => list(v.iter().map(|x| format!("\"{x}\"")).collect()),
        ParamValue::Vec2(v) => format!("{} pairs", v.len()),
        ParamValue::Vec3(v) => format!("{} triples", v.len()),
        ParamValue::Spectrum(s) => format!("{s:?}"),
        ParamValue::Texture(t) => format!("texture \"{t}\""),
    }
}

/// The text `cherenkov info` prints for a parsed scene; `build_warnings` are those of the render-side
/// build (already located), listed after the parser's.
pub fn summary(name: &str, s: &Scene, build_warnings: &[String], max_warnings: usize) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "scene: {name}");
    let c = &s.camera;
    let kind = match c.kind {
        CameraKind::Perspective { fov } => format!("perspective, fov {fov}"),
        CameraKind::Orthographic => "orthographic".to_string(),
    };
    let _ = writeln!(
        o,
        "camera: {kind}, at {} looking along {}, lens radius {}",
        vec3(c.transform.point([0.0; 3])),
        vec3(c.transform.vector([0.0, 0.0, 1.0])),
        c.lens_radius
    );
    let f = &s.film;
    let _ = writeln!(
        o,
        "film: {}x{}, crop window [{} {} {} {}]{}",
        f.x_resolution,
        f.y_resolution,
        f.crop_window[0],
        f.crop_window[1],
        f.crop_window[2],
        f.crop_window[3],
        f.filename
            .as_ref()
            .map(|n| format!(", output \"{n}\""))
            .unwrap_or_default()
    );
    if let Some(t) = &f.time {
        let _ = writeln!(
            o,
            "time bins: {} of {} ns from {} ns, time at the {} (rendered by SPPM and the path \
             tracer; docs/transient.md)",
            t.bins,
            t.bin_ns,
            t.start_ns,
            if t.unwarped {
                "visible point"
            } else {
                "sensor"
            }
        );
    }
    let _ = writeln!(
        o,
        "sampler: {}, {} samples per pixel",
        s.sampler.name, s.sampler.pixel_samples
    );
    let _ = writeln!(
        o,
        "filter: {}, radius {} x {}",
        filter_name(&s.filter.kind),
        s.filter.radius[0],
        s.filter.radius[1]
    );
    let _ = writeln!(
        o,
        "integrator: {}, max depth {}",
        s.integrator.name, s.integrator.max_depth
    );
    for p in &s.integrator.params.0 {
        if p.name != "maxdepth" {
            let _ = writeln!(o, "  {} = {}", p.name, param_value(&p.value));
        }
    }
    let shape_kind = |k: &ShapeKind| match k {
        ShapeKind::Mesh(_) => "mesh",
        ShapeKind::Sphere { .. } => "sphere",
        ShapeKind::Disk { .. } => "disk",
        ShapeKind::Cylinder { .. } => "cylinder",
    };
    let _ = writeln!(
        o,
        "shapes: {}{}",
        s.shapes.len(),
        tally(s.shapes.iter().map(|x| shape_kind(&x.kind)))
    );
    let _ = writeln!(o, "triangles: {}", s.triangle_count());
    if !s.objects.is_empty() || !s.instances.is_empty() {
        let proto: usize = s.objects.iter().map(|x| x.shapes.len()).sum();
        let _ = writeln!(
            o,
            "objects: {} ({proto} shapes), instances: {}",
            s.objects.len(),
            s.instances.len()
        );
    }
    let _ = writeln!(
        o,
        "materials: {}{}",
        s.materials.len(),
        tally(s.materials.iter().map(|m| material_name(&m.kind)))
    );
    let _ = writeln!(o, "textures: {}", s.textures.len());
    let area = s.shapes.iter().filter(|x| x.area_light.is_some()).count();
    let _ = writeln!(
        o,
        "lights: {}{}, area-light shapes: {area}",
        s.lights.len(),
        tally(s.lights.iter().map(|l| light_name(&l.kind)))
    );
    if !s.media.is_empty() {
        let _ = writeln!(
            o,
            "media: {}{}",
            s.media.len(),
            tally(s.media.iter().map(|m| m.kind.as_str()))
        );
    }
    let total = s.warnings.len() + build_warnings.len();
    let _ = writeln!(o, "warnings: {total}");
    let all = s
        .warnings
        .iter()
        .map(|w| format!("{}: {}", w.loc, w.message))
        .chain(build_warnings.iter().cloned());
    for w in all.take(max_warnings) {
        let _ = writeln!(o, "  {w}");
    }
    if total > max_warnings {
        let _ = writeln!(o, "  ... and {} more", total - max_warnings);
    }
    o
}
