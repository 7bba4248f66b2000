//! Every class of error is `file:line:col: expected ..., found ...`; every unknown thing is a located
//! warning that says what is used instead.

use cherenkov_scene::*;
use std::path::{Path, PathBuf};

fn error(src: &str) -> SceneError {
    match parse_str(src, "bad.pbrt", Path::new(".")) {
        Ok(_) => panic!("expected an error for {src:?}"),
        Err(e) => e,
    }
}

/// Checks the error's line and column and that its message has `what` and says what was found.
fn check(src: &str, line: u32, col: u32, what: &str) {
    let e = error(src);
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("bad.pbrt:{line}:{col}: ")),
        "{src:?}: {shown}"
    );
    assert!(shown.contains(what), "{src:?}: {shown}");
    assert!(
        shown.contains("expected") && shown.contains("found"),
        "{src:?}: {shown}"
    );
}

/// [`check`] of `src` inside the world block: `line` and `col` are those within `src`.
fn check_world(src: &str, line: u32, col: u32, what: &str) {
    check(&format!("WorldBegin\n{src}"), line + 1, col, what);
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cherenkov-scene-err-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn syntax_errors() {
    check(
        "WorldBegin\n  Shape \"sphere\" \"float radius [ 1 ]\n",
        2,
        18,
        "closing",
    );
    check("Translate 1 x 2", 1, 13, "Translate");
    check("Transform [ 1 2 3 ]", 1, 19, "Transform");
    check("Scale 1 1", 1, 10, "end of the file");
    check("WorldBegin\n 42", 2, 2, "a directive");
    check("WorldBegin\n [ ", 2, 2, "a directive");
    check_world("Shape sphere", 1, 7, "a shape type");
    check("ActiveTransform Sometimes", 1, 17, "StartTime");
    check_world(
        "Shape \"sphere\" \"float radius\"",
        1,
        30,
        "parameter value",
    );
    check_world("Shape \"sphere\" \"float radius\" [ 1 ", 1, 35, "']'");
    check_world(
        "Shape \"sphere\" \"float radius\" [ 1 \"two\" ]",
        1,
        35,
        "a number",
    );
    check_world(
        "Attribute \"camera\" \"float fov\" 3",
        1,
        11,
        "attribute target",
    );
    check_world(
        "Texture \"t\" \"vector\" \"constant\"",
        1,
        13,
        "texture type",
    );
}

#[test]
fn parameter_errors() {
    check_world(
        "Shape \"sphere\" \"real radius\" 1",
        1,
        16,
        "parameter type",
    );
    check_world("Shape \"sphere\" \"radius\" 1", 1, 16, "declaration");
    check_world(
        "Shape \"trianglemesh\" \"integer indices\" [ 0 1.5 2 ]",
        1,
        22,
        "integers",
    );
    check_world(
        "Shape \"trianglemesh\" \"point3 P\" [ 0 1 ]",
        1,
        22,
        "triples",
    );
    check_world(
        "Shape \"trianglemesh\" \"point2 uv\" [ 0 1 2 ]",
        1,
        22,
        "pairs",
    );
    check_world(
        "LightSource \"point\" \"rgb I\" [ 1 1 ]",
        1,
        21,
        "three numbers",
    );
    check_world(
        "LightSource \"point\" \"bool on\" \"yes\"",
        1,
        21,
        "true or false",
    );
    check_world(
        "Material \"dielectric\" \"spectrum eta\" \"unobtainium\"",
        1,
        23,
        "named spectrum",
    );
    check_world(
        "Material \"dielectric\" \"spectrum eta\" [ 400 1.5 500 ]",
        1,
        23,
        "pairs",
    );
    check_world(
        "LightSource \"point\" \"blackbody I\" [ ]",
        1,
        21,
        "temperature",
    );
    check_world(
        "Material \"diffuse\" \"texture reflectance\" [ 1 ]",
        1,
        20,
        "texture name",
    );
    check_world(
        "LightSource \"point\" \"float scale\" [ 1e999 ]",
        1,
        37,
        "finite",
    );
}

#[test]
fn mesh_errors() {
    let tri = "Shape \"trianglemesh\" \"point3 P\" [ 0 0 0 1 0 0 0 1 0 0 0 1 ]";
    check_world(
        &format!("{tri} \"integer indices\" [ 0 1 ]"),
        1,
        61,
        "multiple of 3",
    );
    check_world(
        &format!("{tri} \"integer indices\" [ 0 1 4 ]"),
        1,
        61,
        "0..4",
    );
    check_world(
        &format!("{tri} \"integer indices\" [ 0 1 -1 ]"),
        1,
        61,
        "found -1",
    );
    check_world(tri, 1, 1, "integer indices");
    check_world(
        "Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 ]",
        1,
        1,
        "positions",
    );
    check_world("Shape \"bilinearmesh\" \"point3 P\" [ 0 0 0 1 0 0 0 1 0 1 1 0 ] \"integer indices\" [ 0 1 2 ]", 1, 61, "multiple of 4");
    check_world(
        "Shape \"plymesh\" \"string filename\" \"nowhere.ply\"",
        1,
        17,
        "readable PLY",
    );
    check_world("Shape \"plymesh\"", 1, 1, "filename");
}

#[test]
fn reference_errors() {
    check(
        "WorldBegin\nNamedMaterial \"ghost\"",
        2,
        15,
        "MakeNamedMaterial",
    );
    check("WorldBegin\nObjectInstance \"ghost\"", 2, 16, "ObjectBegin");
    check(
        "WorldBegin\nMediumInterface \"ghost\" \"\"\nShape \"sphere\"",
        3,
        1,
        "MakeNamedMedium",
    );
    check(
        "MediumInterface \"\" \"ghost\"\nCamera \"perspective\"",
        2,
        1,
        "MakeNamedMedium",
    );
    check(
        "WorldBegin\nMaterial \"mix\" \"string materials\" [ \"a\" ]",
        2,
        16,
        "two material names",
    );
    check_world("ObjectBegin \"a\"\nObjectBegin \"b\"", 2, 13, "ObjectEnd");
}

#[test]
fn include_errors() {
    let dir = tmpdir("inc");
    std::fs::write(dir.join("a.pbrt"), "Include \"b.pbrt\"\n").unwrap();
    std::fs::write(dir.join("b.pbrt"), "\n  Include \"a.pbrt\"\n").unwrap();
    std::fs::write(dir.join("c.pbrt"), "Include \"missing.pbrt\"\n").unwrap();
    std::fs::write(dir.join("d.pbrt"), "Include \".\"\n").unwrap();
    let e = parse_file(&dir.join("a.pbrt")).unwrap_err();
    assert!(
        e.loc.file.ends_with("b.pbrt") && (e.loc.line, e.loc.col) == (2, 11),
        "{e}"
    );
    assert!(e.message.contains("include loop"), "{e}");
    let e = parse_file(&dir.join("c.pbrt")).unwrap_err();
    assert!(
        e.to_string()
            .contains("c.pbrt:1:9: expected a readable file, found"),
        "{e}"
    );
    assert!(e.message.contains("missing.pbrt"), "{e}");
    let e = parse_file(&dir.join("d.pbrt")).unwrap_err();
    assert!(e.message.contains("regular file"), "{e}");
    assert!(parse_file(&dir.join("none.pbrt")).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn lying_ply_header_is_a_clean_error() {
    let dir = tmpdir("ply");
    std::fs::write(
        dir.join("big.ply"),
        "ply\nformat binary_little_endian 1.0\nelement vertex 999999999999\nproperty float x\nproperty float y\n\
         property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\0\0\0\0",
    )
    .unwrap();
    std::fs::write(
        dir.join("s.pbrt"),
        "WorldBegin\nShape \"plymesh\" \"string filename\" \"big.ply\"\n",
    )
    .unwrap();
    let e = parse_file(&dir.join("s.pbrt")).unwrap_err();
    let shown = e.to_string();
    assert!(
        shown.contains("big.ply:10:1: expected room for 999999999999 'vertex' records"),
        "{shown}"
    );
    assert!(shown.contains("s.pbrt:2:17"), "{shown}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn warnings(src: &str) -> Vec<Warning> {
    parse_str(src, "w.pbrt", Path::new("."))
        .unwrap_or_else(|e| panic!("{e}"))
        .warnings
}

/// Checks there is exactly one warning, at `line:col`, mentioning `what` and what happens instead.
fn warns(src: &str, line: u32, col: u32, what: &str) {
    let w = warnings(src);
    assert_eq!(w.len(), 1, "{src:?}: {w:?}");
    assert_eq!((w[0].loc.line, w[0].loc.col), (line, col), "{src:?}: {w:?}");
    assert!(w[0].message.contains(what), "{src:?}: {}", w[0].message);
    assert!(
        [
            "instead",
            "ignored",
            "skipped",
            "left out",
            "do not emit",
            "is used",
            "dropped",
            "fail"
        ]
        .iter()
        .any(|s| w[0].message.contains(s)),
        "{src:?}: {}",
        w[0].message
    );
}

#[test]
fn unknown_things_are_located_warnings() {
    warns(
        "WorldBegin\nShape \"hyperboloid\" \"float p1\" 1",
        2,
        1,
        "hyperboloid",
    );
    warns(
        "WorldBegin\nMaterial \"velvet\" \"float fuzz\" 1\nShape \"sphere\"",
        2,
        1,
        "velvet",
    );
    warns(
        "WorldBegin\nShape \"sphere\" \"float radiu\" 1",
        2,
        16,
        "radiu",
    );
    warns(
        "WorldBegin\nShape \"sphere\" \"rgb radius\" [1 1 1]",
        2,
        16,
        "wrong type",
    );
    warns(
        "WorldBegin\nMaterial \"matte\" \"float sigma\" 20\nShape \"sphere\"",
        2,
        18,
        "sigma",
    );
    warns(
        "WorldBegin\nLightSource \"goniometric\"",
        2,
        1,
        "goniometric",
    );
    warns(
        "WorldBegin\nAreaLightSource \"glow\"\nShape \"sphere\"",
        2,
        1,
        "glow",
    );
    warns("Camera \"realistic\"", 1, 1, "realistic");
    warns("Film \"polaroid\"", 1, 1, "polaroid");
    warns("PixelFilter \"blur\"", 1, 1, "blur");
    warns("ColorSpace \"aces2065-1\"", 1, 12, "aces2065-1");
    warns(
        "WorldBegin\nTexture \"t\" \"float\" \"marble\"",
        2,
        1,
        "marble",
    );
    warns(
        "WorldBegin\nMaterial \"diffuse\" \"texture reflectance\" \"ghost\"\nShape \"sphere\"",
        2,
        20,
        "ghost",
    );
    warns(
        "WorldBegin\nAttributeBegin\nShape \"sphere\"",
        2,
        1,
        "never closed",
    );
    warns("WorldBegin\nScale 0 1 1", 2, 1, "singular");
    warns(
        "WorldBegin\nCoordSysTransform \"nowhere\"",
        2,
        19,
        "nowhere",
    );
    warns(
        "WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"normal N\" [0 0 1]",
        2,
        1,
        "normals",
    );
}

#[test]
fn bad_input_never_panics_on_odd_bytes() {
    for src in [
        "\u{feff}WorldBegin",
        "\0\0\0",
        "\"",
        "[",
        "]",
        "#",
        "Shape \"\"",
        "Include \"\"",
        "\u{1F600}",
        "\r\n\r\n",
    ] {
        let _ = parse_str(src, "odd.pbrt", Path::new("."));
    }
}

#[test]
fn deep_nesting_is_a_clean_error() {
    let src = format!("WorldBegin\n{}", "AttributeBegin\n".repeat(20_000));
    let e = error(&src);
    assert_eq!(e.loc.line, 10_002);
    assert!(e.message.contains("nested blocks"), "{e}");
}

#[test]
fn v3_blackbody_scale_outside_lights_warns() {
    warns(
        "WorldBegin\nMaterial \"diffuse\" \"blackbody reflectance\" [ 5000 2 ]\nShape \"sphere\"",
        2,
        20,
        "blackbody scale 2",
    );
    warns(
        "MakeNamedMedium \"m\" \"string type\" \"homogeneous\" \"blackbody Le\" [ 5000 3 ]",
        1,
        49,
        "blackbody scale 3",
    );
}

#[test]
fn structural_errors_follow_pbrt_v4() {
    // Unknown directives are errors (they were skipped with a warning).
    check(
        "WorldBegin\nFrobnicate \"x\" [ 1 2 ] \"float y\" 3\nShape \"sphere\"",
        2,
        1,
        "a directive",
    );
    check("Frobnicate", 1, 1, "'Frobnicate'");
    // Unmatched and mismatched ends.
    check("WorldBegin\nAttributeEnd", 2, 1, "AttributeBegin");
    check("WorldBegin\n  TransformEnd", 2, 3, "TransformBegin");
    check("WorldBegin\nObjectEnd", 2, 1, "ObjectBegin");
    check(
        "WorldBegin\nAttributeBegin\nTransformEnd",
        3,
        1,
        "AttributeEnd (closing the AttributeBegin of line 2)",
    );
    check(
        "WorldBegin\nObjectBegin \"o\"\nAttributeEnd",
        3,
        1,
        "ObjectEnd",
    );
    // One world, options before it, the scene description inside it.
    check("WorldBegin\nWorldBegin", 2, 1, "second WorldBegin");
    check(
        "WorldBegin\nFilm \"rgb\" \"integer xresolution\" 8",
        2,
        1,
        "before WorldBegin",
    );
    check(
        "WorldBegin\nCamera \"perspective\"",
        2,
        1,
        "before WorldBegin",
    );
    check("Shape \"sphere\"", 1, 1, "WorldBegin before Shape");
    check("\nAttributeBegin", 2, 1, "WorldBegin before AttributeBegin");
    check(
        "WorldBegin\nWorldEnd\nShape \"sphere\"",
        3,
        1,
        "after WorldEnd",
    );
    check(
        "WorldBegin\nObjectBegin \"o\"\nLightSource \"point\"",
        3,
        1,
        "inside ObjectBegin",
    );
}

#[test]
fn binary_input_is_an_error_not_an_empty_scene() {
    for (src, line, col) in [
        (&b"\0\0\0\x01"[..], 1, 1),
        (b"WorldBegin\n  Shape\0", 2, 8),
        (b"WorldBegin\n\x7fELF", 2, 1),
        (b"WorldBegin Shape \"a\0b\"", 1, 20),
        (b"\xff\xfe\xfd", 1, 1),
        (b"PK\x03\x04\x14\x00", 1, 3),
    ] {
        let dir = tmpdir("bin");
        let file = dir.join("b.pbrt");
        std::fs::write(&file, src).unwrap();
        let e = parse_file(&file).unwrap_err();
        assert_eq!((e.loc.line, e.loc.col), (line, col), "{src:?}: {e}");
        assert!(
            e.message.contains("expected") && e.message.contains("binary file"),
            "{src:?}: {e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
    // Invalid UTF-8 inside a string or a comment is still read (lossily): only the language's own
    // words and numbers must be text.
    let dir = tmpdir("latin1");
    let file = dir.join("l.pbrt");
    std::fs::write(
        &file,
        b"WorldBegin # caf\xe9\nMakeNamedMaterial \"caf\xe9\" \"string type\" \"diffuse\"\n",
    )
    .unwrap();
    assert!(parse_file(&file).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn out_of_range_values_are_located_errors() {
    // Options block: film, sampler, camera, filter, integrator.
    check(
        "Film \"rgb\" \"integer xresolution\" [ -5 ]",
        1,
        12,
        "\"xresolution\" in 1..=4294967295, found -5",
    );
    check(
        "Film \"rgb\" \"integer yresolution\" 0",
        1,
        12,
        "yresolution",
    );
    check(
        "Film \"rgb\" \"integer xresolution\" 100000 \"integer yresolution\" 100000",
        1,
        12,
        "found 100000 x 100000 (10000000000 pixels rendered), which would need 1240000000000 bytes",
    );
    // A crop window of a large image is what is rendered, and counts.
    assert!(parse_str(
        "Film \"rgb\" \"integer xresolution\" 100000 \"integer yresolution\" 100000 \"float cropwindow\" [ 0 0.01 0 0.01 ]",
        "crop.pbrt",
        Path::new(".")
    )
    .is_ok());
    for crop in [
        "[ 0 1 0 ]",
        "[ -0.5 1 0 1 ]",
        "[ 0 1 0.5 1.5 ]",
        "[ 0.5 0.5 0 1 ]",
    ] {
        check(
            &format!("Film \"rgb\" \"float cropwindow\" {crop}"),
            1,
            12,
            "cropwindow",
        );
    }
    check(
        "Sampler \"halton\" \"integer pixelsamples\" -4",
        1,
        18,
        "\"pixelsamples\" in 1..=8388608, found -4",
    );
    check(
        "Sampler \"stratified\" \"integer xsamples\" 0",
        1,
        22,
        "xsamples",
    );
    check(
        "Sampler \"stratified\" \"integer xsamples\" 4096 \"integer ysamples\" 4096",
        1,
        22,
        "at most 8388608 samples per pixel",
    );
    check("Camera \"perspective\" \"float fov\" 180", 1, 22, "fov");
    check(
        "Camera \"perspective\" \"float lensradius\" -1",
        1,
        22,
        "lensradius",
    );
    check(
        "Camera \"perspective\" \"float focaldistance\" 0",
        1,
        22,
        "focaldistance",
    );
    check(
        "Camera \"perspective\" \"float screenwindow\" [ 1 -1 -1 1 ]",
        1,
        22,
        "screenwindow",
    );
    check(
        "PixelFilter \"gaussian\" \"float xradius\" -1",
        1,
        24,
        "xradius",
    );
    check("PixelFilter \"box\" \"float ywidth\" 0", 1, 19, "ywidth");
    check(
        "Integrator \"path\" \"integer maxdepth\" -1",
        1,
        19,
        "maxdepth",
    );
    check(
        "Integrator \"sppm\" \"integer iterations\" 0",
        1,
        19,
        "iterations",
    );
    check(
        "Integrator \"sppm\" \"integer photonsperiteration\" 0",
        1,
        19,
        "photonsperiteration",
    );
    check(
        "Integrator \"sppm\" \"integer photonsperiteration\" -7",
        1,
        19,
        "photonsperiteration",
    );
    check("Integrator \"sppm\" \"float radius\" -0.1", 1, 19, "radius");
    check("Integrator \"sppm\" \"float alpha\" 1.5", 1, 19, "alpha");
    // World block: shapes.
    check_world(
        "Shape \"sphere\" \"float radius\" -1",
        1,
        16,
        "\"radius\" positive, found -1",
    );
    check_world("Shape \"disk\" \"float radius\" 0", 1, 14, "radius");
    check_world(
        "Shape \"disk\" \"float radius\" 1 \"float innerradius\" 2",
        1,
        31,
        "innerradius",
    );
    check_world("Shape \"cylinder\" \"float radius\" -2", 1, 18, "radius");
    check_world("Shape \"sphere\" \"float phimax\" 400", 1, 16, "phimax");
    check_world(
        "Shape \"loopsubdiv\" \"integer levels\" -1 \"point3 P\" [0 0 0 1 0 0 0 1 0]",
        1,
        20,
        "levels",
    );
}

#[test]
fn in_range_values_and_pbrt_conventions_still_parse() {
    let s = parse_str(
        "Film \"rgb\" \"integer xresolution\" 65536 \"integer yresolution\" 1 \"float cropwindow\" [ 1 0 0.25 0 ]\n\
         Sampler \"stratified\" \"integer xsamples\" 2 \"integer ysamples\" 3\n\
         Integrator \"sppm\" \"integer photonsperiteration\" -1 \"integer iterations\" 8\n\
         Camera \"perspective\" \"float fov\" 179 \"float lensradius\" 0\n\
         WorldBegin\nShape \"disk\" \"float innerradius\" 0.5\n",
        "ok.pbrt",
        Path::new("."),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((s.film.x_resolution, s.film.y_resolution), (65536, 1));
    assert_eq!(s.film.crop_window, [0.0, 1.0, 0.0, 0.25]);
    assert_eq!(s.sampler.pixel_samples, 6);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}
