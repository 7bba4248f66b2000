//! `--gamut`: the EXR holds the film's linear sRGB mapped exactly to the chosen gamut and says so in
//! its header; the default sRGB output is unchanged (no chromaticities written: sRGB is EXR's default).

use cherenkov_film::{read_exr, Gamut};
use std::path::PathBuf;
use std::process::Command;

/// A violet point light (400-420 nm, outside the sRGB gamut) over a white sphere, 6x6 pixels.
const VIOLET: &str = "Film \"rgb\" \"integer xresolution\" 6 \"integer yresolution\" 6\n\
    Sampler \"independent\" \"integer pixelsamples\" 4\n\
    LookAt 0 0 -3  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 30\n\
    WorldBegin\n\
    LightSource \"point\" \"point3 from\" [ 0 0 -2 ] \"spectrum I\" [ 400 5 420 5 ]\n\
    Shape \"sphere\" \"float radius\" 0.5\n";

fn tmpdir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("cherenkov-gamut-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn render(scene: &std::path::Path, out: &std::path::Path, gamut: &str) {
    let ok = Command::new(env!("CARGO_BIN_EXE_cherenkov"))
        .args([
            "render",
            scene.to_str().unwrap(),
            "-q",
            "--seed",
            "3",
            "--gamut",
            gamut,
            "-o",
        ])
        .arg(out)
        .status()
        .unwrap()
        .success();
    assert!(ok, "render --gamut {gamut}");
}

#[test]
fn wide_gamut_exrs_are_the_srgb_film_mapped_and_marked() {
    let dir = tmpdir();
    let scene = dir.join("violet.pbrt");
    std::fs::write(&scene, VIOLET).unwrap();
    let srgb_path = dir.join("srgb.exr");
    render(&scene, &srgb_path, "srgb");
    let srgb = read_exr(&srgb_path).unwrap();
    // The violet is outside sRGB: some pixel has a negative component, kept in the EXR.
    assert!(
        srgb.pixels.iter().any(|p| p.iter().any(|&v| v < 0.0)),
        "no out-of-gamut pixel"
    );
    let bytes = std::fs::read(&srgb_path).unwrap();
    let has = |b: &[u8], what: &[u8]| b.windows(what.len()).any(|w| w == what);
    assert!(!has(&bytes, b"chromaticities"));
    for gamut in [Gamut::Rec2020, Gamut::AcesCg] {
        let name = format!("{gamut:?}").to_ascii_lowercase();
        let path = dir.join(format!("{name}.exr"));
        render(&scene, &path, &name);
        let wide = read_exr(&path).unwrap();
        assert_eq!(wide.pixels.len(), srgb.pixels.len());
        for (w, s) in wide.pixels.iter().zip(&srgb.pixels) {
            let want = gamut.convert(*s);
            for k in 0..3 {
                assert!(
                    (w[k] - want[k]).abs() <= 1e-6 * (1.0 + want[k].abs()),
                    "{gamut:?}: {w:?} vs {want:?}"
                );
            }
        }
        let bytes = std::fs::read(&path).unwrap();
        assert!(has(&bytes, b"chromaticities"), "{gamut:?}");
        assert!(has(&bytes, gamut.name().as_bytes()), "{gamut:?}");
    }
    // A bad name is refused before anything renders.
    let out = Command::new(env!("CARGO_BIN_EXE_cherenkov"))
        .args([
            "render",
            scene.to_str().unwrap(),
            "-q",
            "--gamut",
            "p3",
            "-o",
        ])
        .arg(dir.join("bad.exr"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("rec2020"));
    assert!(!dir.join("bad.exr").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
