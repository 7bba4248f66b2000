//! Image loading (PNG, EXR) and textures built from a scene: imagemap lookups with sRGB decoding, wrap
//! modes, scale and invert, checkerboard, scale and mix.

mod common;

use cherenkov_core::math::Vec2;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_scene::*;
use cherenkov_shading::spectrum::color::srgb_decode;
use cherenkov_shading::texture::TexInput;
use cherenkov_shading::{load_image, SpectrumUsage, Textures};
use std::path::PathBuf;

fn temp_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cherenkov-shading-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A 2 x 2 PNG: top row red, white; bottom row black, grey 128.
fn write_png(name: &str) -> PathBuf {
    let p = temp_path(name);
    let img =
        image::RgbImage::from_raw(2, 2, vec![255, 0, 0, 255, 255, 255, 0, 0, 0, 128, 128, 128])
            .unwrap();
    img.save(&p).unwrap();
    p
}

fn write_exr() -> PathBuf {
    use exr::prelude::*;
    let p = temp_path("tex.exr");
    write_rgb_file(&p, 2, 1, |x, _y| {
        if x == 0 {
            (0.25f32, 0.5f32, 2.0f32)
        } else {
            (1.0, 1.0, 1.0)
        }
    })
    .unwrap();
    p
}

fn texture(name: &str, value: TextureValue, kind: TextureKind) -> TextureDesc {
    TextureDesc {
        name: name.into(),
        value,
        kind,
        mapping: TextureMapping::Uv {
            su: 1.0,
            sv: 1.0,
            du: 0.0,
            dv: 0.0,
        },
        loc: Loc::default(),
    }
}

#[test]
fn png_and_exr_load_linear_rgb_top_row_first() {
    let png_path = write_png("load.png");
    let png = load_image(&png_path).unwrap();
    assert_eq!((png.width, png.height), (2, 2));
    assert_eq!(png.pixels[0], [1.0, 0.0, 0.0]);
    assert_eq!(png.pixels[2], [0.0, 0.0, 0.0]);
    assert!((png.pixels[3][0] - srgb_decode(128.0 / 255.0)).abs() < 1e-6);
    let exr = load_image(&write_exr()).unwrap();
    assert_eq!((exr.width, exr.height), (2, 1));
    assert_eq!(exr.pixels[0], [0.25, 0.5, 2.0]);
    let _ = std::fs::remove_file(png_path);
    let _ = std::fs::remove_file(temp_path("tex.exr"));
}

#[test]
fn scene_textures_evaluate() {
    let png = write_png("scene.png");
    let mut scene = common::scene_with(vec![]);
    let image = |wrap, scale, invert| TextureKind::ImageMap {
        filename: png.clone(),
        wrap,
        scale,
        invert,
        srgb: true,
    };
    scene.textures = vec![
        texture(
            "img",
            TextureValue::Spectrum,
            image(WrapMode::Clamp, 1.0, false),
        ),
        texture(
            "inv",
            TextureValue::Float,
            image(WrapMode::Black, 0.5, true),
        ),
        texture(
            "checks",
            TextureValue::Spectrum,
            TextureKind::Checkerboard {
                tex1: SpectrumTex::Value(SpectrumDesc::Constant(0.2)),
                tex2: SpectrumTex::Value(SpectrumDesc::Constant(0.8)),
            },
        ),
        texture(
            "scaled",
            TextureValue::Spectrum,
            TextureKind::Scale {
                tex: SpectrumTex::Texture(2),
                scale: SpectrumTex::Value(SpectrumDesc::Constant(0.5)),
            },
        ),
        texture(
            "mixed",
            TextureValue::Spectrum,
            TextureKind::Mix {
                tex1: SpectrumTex::Value(SpectrumDesc::Constant(0.0)),
                tex2: SpectrumTex::Value(SpectrumDesc::Constant(1.0)),
                amount: FloatTex::Texture(1),
            },
        ),
        texture(
            "missing",
            TextureValue::Float,
            TextureKind::ImageMap {
                filename: "/nonexistent.png".into(),
                wrap: WrapMode::Repeat,
                scale: 1.0,
                invert: false,
                srgb: true,
            },
        ),
    ];
    let t = Textures::from_scene(&scene).unwrap();
    assert_eq!(t.len(), 6);
    assert!(
        t.warnings().iter().any(|w| w.contains("missing")),
        "{:?}",
        t.warnings()
    );
    let w = SampledWavelengths::sample_visible(0.37);
    // (s, t) = (0.25, 0.75): texel centre of the top-left (red) texel.
    let red = t.eval_spectrum(
        &TexInput::Tex(0),
        Vec2::new(0.25, 0.75),
        &w,
        SpectrumUsage::Albedo,
    );
    let white = t.eval_spectrum(
        &TexInput::Tex(0),
        Vec2::new(0.75, 0.75),
        &w,
        SpectrumUsage::Albedo,
    );
    assert!(white.0.iter().all(|&v| (v - 1.0).abs() < 1e-3), "{white:?}");
    let fixed = SampledWavelengths {
        lambda: [450.0, 520.0, 600.0, 650.0],
        pdf: [1.0; 4],
    };
    let red_fixed = t.eval_spectrum(
        &TexInput::Tex(0),
        Vec2::new(0.25, 0.75),
        &fixed,
        SpectrumUsage::Albedo,
    );
    assert!(red_fixed[3] > 0.5 && red_fixed[0] < 0.2, "{red_fixed:?}");
    assert!(red.0.iter().all(|v| (0.0..=1.0).contains(v)));
    // Float image, inverted after scaling: bottom-left black texel -> 1 - 0 = 1; outside: black wrap -> 1.
    assert!((t.eval_float(&TexInput::Tex(1), Vec2::new(0.25, 0.25)) - 1.0).abs() < 1e-6);
    assert!((t.eval_float(&TexInput::Tex(1), Vec2::new(0.75, 0.75)) - 0.5).abs() < 1e-6);
    assert!((t.eval_float(&TexInput::Tex(1), Vec2::new(5.0, 5.0)) - 1.0).abs() < 1e-6);
    let c = |uv: Vec2| t.eval_spectrum(&TexInput::Tex(3), uv, &w, SpectrumUsage::Albedo)[0];
    assert!(
        (c(Vec2::new(0.5, 0.5)) - 0.1).abs() < 1e-6 && (c(Vec2::new(1.5, 0.5)) - 0.4).abs() < 1e-6
    );
    let m = t.eval_spectrum(
        &TexInput::Tex(4),
        Vec2::new(0.75, 0.75),
        &w,
        SpectrumUsage::Albedo,
    )[0];
    assert!((m - 0.5).abs() < 1e-6);
    assert!((t.eval_float(&TexInput::Tex(5), Vec2::new(0.1, 0.1)) - 0.5).abs() < 1e-6);
    let _ = std::fs::remove_file(png);
}
