//! End-to-end tests of `cherenkov spectrum`: output against the physics, JSON keys, the plot file, and
//! bad input giving a clear message and a non-zero exit.

use serde_json::Value;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cherenkov"))
        .arg("spectrum")
        .args(args)
        .output()
        .expect("run cherenkov")
}

fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.push("--json");
    let out = run(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn fails_with(args: &[&str], needle: &str) {
    let out = run(args);
    assert!(!out.status.success(), "{args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(needle),
        "{args:?}: stderr '{err}' lacks '{needle}'"
    );
    assert!(!err.contains("panicked"), "{err}");
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn json_has_exactly_the_documented_keys() {
    let v = json(&[
        "--particle",
        "electron",
        "--energy",
        "2",
        "--medium",
        "water",
    ]);
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "angle_deg",
            "beta",
            "gamma",
            "medium",
            "particle",
            "photons_per_cm",
            "range_nm",
            "threshold_kinetic_energy_mev"
        ]
    );
    let mut angle_keys: Vec<&str> = v["angle_deg"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    angle_keys.sort();
    assert_eq!(angle_keys, ["400", "550", "700"]);
    assert_eq!(v["range_nm"], serde_json::json!([300.0, 700.0]));
    assert_eq!(v["medium"], "water");
    assert_eq!(v["particle"], "electron");
}

#[test]
fn two_mev_electron_in_water_matches_the_physics() {
    let v = json(&["--energy", "2"]);
    let m = 0.510_998_95;
    let gamma = 1.0 + 2.0 / m;
    let beta = (1.0f64 - 1.0 / (gamma * gamma)).sqrt();
    assert!(rel(v["gamma"].as_f64().unwrap(), gamma) < 1e-12);
    assert!(rel(v["beta"].as_f64().unwrap(), beta) < 1e-12);
    // n(550 nm) = 1.334683 (REFERENCE.md).
    let a550 = (1.0 / (beta * 1.334_683)).acos().to_degrees();
    assert!((v["angle_deg"]["550"].as_f64().unwrap() - a550).abs() < 1e-4);
    let photons = v["photons_per_cm"].as_f64().unwrap();
    assert!(photons > 360.0 && photons < 376.0, "{photons}");
    let t = v["threshold_kinetic_energy_mev"].as_f64().unwrap();
    assert!(t > 0.2 && t < 0.27, "{t}");
}

#[test]
fn constant_index_yield_is_the_closed_form() {
    let v = json(&[
        "--particle",
        "proton",
        "--beta",
        "0.9",
        "--medium",
        "1.5",
        "--range",
        "400:600",
    ]);
    let sin2 = 1.0 - 1.0 / (0.81 * 2.25);
    let closed =
        2.0 * std::f64::consts::PI * 7.297_352_569_3e-3 * (1.0 / 400e-7 - 1.0 / 600e-7) * sin2;
    assert!(rel(v["photons_per_cm"].as_f64().unwrap(), closed) < 1e-9);
    let threshold = 938.272_088_16 * (1.0 / (1.0f64 - 1.0 / 2.25).sqrt() - 1.0);
    assert!(
        rel(
            v["threshold_kinetic_energy_mev"].as_f64().unwrap(),
            threshold
        ) < 1e-9
    );
    assert_eq!(v["medium"], "n=1.5");
}

#[test]
fn below_threshold_gives_no_angle_and_no_photons() {
    let v = json(&["--energy", "0.1"]);
    assert!(v["angle_deg"]["400"].is_null());
    assert_eq!(v["photons_per_cm"].as_f64().unwrap(), 0.0);
}

#[test]
fn csda_adds_range_and_photons_to_threshold() {
    let v = json(&["--energy", "2", "--csda"]);
    // ESTAR: 0.9785 g/cm^2 at 2 MeV.
    assert!(rel(v["csda_range_cm"].as_f64().unwrap(), 0.9785) < 0.02);
    let n = v["photons_to_threshold"].as_f64().unwrap();
    assert!(n > 250.0 && n < 320.0, "{n}");
    assert_eq!(v.as_object().unwrap().len(), 10);
}

#[test]
fn text_output_names_every_quantity() {
    let out = run(&[
        "--particle",
        "muon",
        "--energy",
        "1000",
        "--medium",
        "glass-BK7",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for key in [
        "beta",
        "gamma",
        "threshold kinetic energy",
        "angle at 400 nm",
        "angle at 550 nm",
        "angle at 700 nm",
        "photons per cm",
    ] {
        assert!(text.contains(key), "{text}");
    }
}

#[test]
fn custom_particle_and_named_aliases() {
    let v = json(&[
        "--particle",
        "custom",
        "--mass",
        "500",
        "--charge",
        "2",
        "--beta",
        "0.95",
        "--medium",
        "N-BK7",
    ]);
    assert_eq!(v["particle"], "custom");
    assert_eq!(v["medium"], "glass-BK7");
    let one = json(&[
        "--particle",
        "proton",
        "--beta",
        "0.95",
        "--medium",
        "N-BK7",
    ]);
    let ratio = v["photons_per_cm"].as_f64().unwrap() / one["photons_per_cm"].as_f64().unwrap();
    assert!((ratio - 4.0).abs() < 1e-9);
}

#[test]
fn default_band_is_cut_to_the_valid_range_with_a_note() {
    let out = run(&["--energy", "2", "--medium", "heavy-water", "--json"]);
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["range_nm"], serde_json::json!([500.0, 700.0]));
    assert!(String::from_utf8_lossy(&out.stderr).contains("band cut to 500-700 nm"));
}

/// Runs `cherenkov spectrum` for 0.9 c alphas in fused silica with `--plot` into a temporary file
/// with `extension`, and returns the file's bytes.
fn plot(extension: &str) -> Vec<u8> {
    let path = std::env::temp_dir().join(format!(
        "cherenkov-spectrum-test-{}.{extension}",
        std::process::id()
    ));
    let out = run(&[
        "--particle",
        "alpha",
        "--beta",
        "0.9",
        "--medium",
        "fused-silica",
        "--plot",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    bytes
}

#[test]
fn plot_writes_a_png() {
    let bytes = plot("png");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!((info.width, info.height), (960, 600));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    // White paper with dark text and both curves: blue (the spectrum) and red (the angle).
    let pixels: Vec<&[u8]> = rgb[..info.buffer_size()].chunks_exact(3).collect();
    let count = |f: fn(&[u8]) -> bool| pixels.iter().filter(|p| f(p)).count();
    let white = count(|p| p == [255, 255, 255]);
    let dark = count(|p| p.iter().all(|&c| c < 80));
    let blue = count(|p| p[2] > 180 && p[0] < 80);
    let red = count(|p| p[0] > 180 && p[2] < 80);
    assert!(white > pixels.len() / 2, "{white}");
    for (what, n) in [("dark", dark), ("blue", blue), ("red", red)] {
        assert!(n > 500, "{what}: {n} pixels");
    }
}

#[test]
fn plot_writes_an_svg_with_units_and_greek() {
    let text = String::from_utf8(plot("svg")).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG parses");
    let svg = doc.root_element();
    assert_eq!(svg.tag_name().name(), "svg");
    assert_eq!(
        (svg.attribute("width"), svg.attribute("height")),
        (Some("960"), Some("600"))
    );
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    for label in [
        "wavelength λ (nm)",
        "d²N/dx dλ (photons cm⁻¹ nm⁻¹)",
        "Cherenkov angle θ (°)",
        "alpha, T = 4823.8154 MeV, β = 0.90000, in fused-silica",
        "500",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "no {label:?} in {texts:?}"
        );
    }
    // Both curves are drawn, each a polyline of many points.
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("points")
                .is_some_and(|p| p.split(' ').count() > 100)
        })
        .count();
    assert_eq!(lines, 2, "{text}");
}

#[test]
fn bad_input_is_refused_clearly() {
    fails_with(
        &["--particle", "graviton", "--energy", "1"],
        "unknown particle 'graviton'",
    );
    fails_with(
        &["--energy", "1", "--medium", "lava"],
        "unknown medium 'lava'",
    );
    fails_with(&["--energy", "-1"], "kinetic energy must be zero or more");
    fails_with(&["--energy", "nan"], "kinetic energy must be zero or more");
    fails_with(
        &["--energy", "1", "--range", "100:700"],
        "outside the valid range",
    );
    fails_with(
        &["--energy", "1", "--medium", "pmma", "--range", "300:700"],
        "outside the valid range",
    );
    fails_with(
        &["--energy", "1", "--range", "700:300"],
        "--range must be FROM:TO",
    );
    fails_with(
        &["--energy", "1", "--range", "abc"],
        "--range must be FROM:TO",
    );
    fails_with(&["--beta", "1.2"], "beta must be");
    fails_with(
        &["--energy", "1", "--beta", "0.9"],
        "either --energy or --beta",
    );
    fails_with(&[], "--energy");
    fails_with(&["--particle", "custom", "--energy", "1"], "needs --mass");
    fails_with(
        &[
            "--particle",
            "custom",
            "--mass",
            "-5",
            "--charge",
            "1",
            "--energy",
            "1",
        ],
        "mass must be",
    );
    fails_with(&["--energy", "1", "--medium", "-1.3"], "positive number");
    fails_with(
        &["--energy", "1", "--medium", "1.4", "--csda"],
        "--csda needs a named medium",
    );
    fails_with(
        &["--energy", "2", "--plot", "/nonexistent-dir/x.png"],
        "cannot create",
    );
    fails_with(
        &["--energy", "2", "--plot", "/nonexistent-dir/x.svg"],
        "cannot create",
    );
    fails_with(
        &["--energy", "2", "--plot", "figure.pdf"],
        "expected a .svg or .png file name",
    );
}
