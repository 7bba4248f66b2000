//! What makes two partial renders parts of the same image: the scene and every setting that changes
//! the image.
//!
//! - The scene hash is SHA-256 of a canonical serialisation of the parsed description (its `Debug`
//!   text, which prints every float so it reads back exactly), with the source locations and parser
//!   warnings left out (so the same scene opened from another directory hashes the same) and each
//!   referenced image file (image textures, environment maps) and track file (a Cherenkov light's
//!   `"string tracks"`) replaced by the SHA-256 of its bytes.
//! - The settings are a canonical `key=value` text of the image-changing settings (integrator,
//!   iterations, photons, radius, alpha, maxdepth, seed, resolution, crop window, radius update) and
//!   the renderer's version; threads, output paths, time limits and checkpointing are not part of it.
//!   The text is stored in the file, so a refusal can say which setting differs.

use crate::integrator::sppm::{CherenkovEstimator, RadiusUpdate, SppmSettings};
use cherenkov_film::PixelBounds;
use cherenkov_scene::description::{LightKind, Loc, Scene, TextureKind};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// SHA-256 of `bytes`.
pub fn sha256(bytes: &[u8]) -> [u8; 32] {
    Sha256::digest(bytes).into()
}

/// Lower-case hex of a hash.
pub fn hex(hash: &[u8]) -> String {
    hash.iter().map(|b| format!("{b:02x}")).collect()
}

/// The identity of a render: scene hash and canonical settings text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RenderIdentity {
    /// Hash of the scene ([`scene_hash`]).
    pub scene_hash: [u8; 32],
    /// Canonical settings text ([`sppm_settings_text`]).
    pub settings: String,
}

impl RenderIdentity {
    /// SHA-256 of the settings text.
    pub fn settings_hash(&self) -> [u8; 32] {
        sha256(self.settings.as_bytes())
    }

    /// Why `other` is not part of the same render, or `None` if it is.
    pub fn mismatch(&self, other: &RenderIdentity) -> Option<String> {
        if self.scene_hash != other.scene_hash {
            return Some(format!(
                "it is of another scene (scene hash {} vs {})",
                &hex(&other.scene_hash)[..16],
                &hex(&self.scene_hash)[..16]
            ));
        }
        if self.settings != other.settings {
            return Some(format!(
                "it was rendered with other settings: {}",
                settings_diff(&self.settings, &other.settings)
            ));
        }
        None
    }
}

/// The lines that differ between two settings texts: `key FOUND, expected EXPECTED`.
pub fn settings_diff(expected: &str, found: &str) -> String {
    let pairs = |t: &str| -> Vec<(String, String)> {
        t.lines()
            .map(|l| {
                let (k, v) = l.split_once('=').unwrap_or((l, ""));
                (k.to_string(), v.to_string())
            })
            .collect()
    };
    let (e, f) = (pairs(expected), pairs(found));
    let mut out = Vec::new();
    for (k, v) in &f {
        match e.iter().find(|(ek, _)| ek == k) {
            Some((_, ev)) if ev == v => {}
            Some((_, ev)) => out.push(format!("{k} {v}, expected {ev}")),
            None => out.push(format!("{k} {v}, expected none")),
        }
    }
    for (k, v) in &e {
        if !f.iter().any(|(fk, _)| fk == k) {
            out.push(format!("{k} none, expected {v}"));
        }
    }
    if out.is_empty() {
        "settings differ in form".to_string()
    } else {
        out.join(", ")
    }
}

/// The canonical settings text of an SPPM render of a `full`-pixel film holding `bounds`.
pub fn sppm_settings_text(
    settings: &SppmSettings,
    full: (u32, u32),
    bounds: PixelBounds,
) -> String {
    let radius = match settings.radius.filter(|r| *r > 0.0 && r.is_finite()) {
        Some(r) => format!("{r:?}"),
        None => "auto".to_string(),
    };
    let update = match settings.radius_update {
        RadiusUpdate::Global => "global",
        RadiusUpdate::Pixel => "pixel",
    };
    // Photons only (the default) adds no line, so identities of renders before the estimator existed
    // stay what they were.
    let cherenkov = match settings.cherenkov {
        CherenkovEstimator::Photons => String::new(),
        e => format!("cherenkovestimator={}\n", e.name()),
    };
    // The direct view on (the default) adds no line either.
    let direct = if settings.cherenkov_direct {
        ""
    } else {
        "cherenkovdirect=off\n"
    };
    format!(
        "renderer=cherenkov-render {}\nintegrator=sppm\niterations={}\nphotons={}\nradius={radius}\n\
         alpha={:?}\nmaxdepth={}\nseed={}\nradiusupdate={update}\nresolution={}x{}\n\
         pixels={},{}..{},{}\n{cherenkov}{direct}",
        env!("CARGO_PKG_VERSION"),
        settings.iterations,
        settings.photons_per_iteration.max(1),
        settings.alpha,
        settings.max_depth,
        settings.seed,
        full.0,
        full.1,
        bounds.x0,
        bounds.y0,
        bounds.x1,
        bounds.y1,
    )
}

/// The hash of a file's bytes as a path-like token, or the path itself if it cannot be read.
fn content_token(path: &Path) -> PathBuf {
    match std::fs::read(path) {
        Ok(bytes) => PathBuf::from(format!("sha256:{}", hex(&sha256(&bytes)))),
        Err(_) => PathBuf::from(format!("unreadable:{}", path.display())),
    }
}

/// Removes every `Loc { .. }` from a `Debug` text (paths may contain escaped quotes).
fn strip_locs(text: &str) -> String {
    let sample = format!("{:?}", Loc::default());
    // The Debug text of a Loc starts with its name and first field: `Loc { file: "`.
    let prefix = &sample[..sample.find('"').map_or(sample.len(), |i| i + 1)];
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(prefix) {
        out.push_str(&rest[..at]);
        let after = &rest[at + prefix.len()..];
        // Skip the quoted file name (with escapes), then up to the closing brace.
        let mut escaped = false;
        let mut end_quote = None;
        for (i, c) in after.char_indices() {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => {
                    end_quote = Some(i);
                    break;
                }
                _ => {}
            }
        }
        let Some(q) = end_quote else {
            out.push_str(&rest[at..]);
            return out;
        };
        let tail = &after[q + 1..];
        match tail.find('}') {
            Some(b) => {
                out.push_str("Loc");
                rest = &tail[b + 1..];
            }
            None => {
                out.push_str(&rest[at..]);
                return out;
            }
        }
    }
    out.push_str(rest);
    out
}

/// SHA-256 of the scene's canonical serialisation (see the module docs).
pub fn scene_hash(scene: &Scene) -> [u8; 32] {
    let mut s = scene.clone();
    s.warnings.clear();
    for t in &mut s.textures {
        if let TextureKind::ImageMap { filename, .. } = &mut t.kind {
            *filename = content_token(filename);
        }
    }
    for l in &mut s.lights {
        match &mut l.kind {
            LightKind::Infinite {
                filename: Some(f), ..
            } => *f = content_token(f),
            LightKind::Cherenkov(desc) => {
                if let Some(path) = &mut desc.tracks {
                    *path = content_token(path);
                }
            }
            _ => {}
        }
    }
    let text = strip_locs(&format!("{s:?}"));
    let mut h = Sha256::new();
    h.update(b"cherenkov scene v1\n");
    h.update(text.as_bytes());
    h.finalize().into()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> SppmSettings {
        SppmSettings {
            iterations: 8,
            photons_per_iteration: 1000,
            radius: Some(0.05),
            alpha: 2.0 / 3.0,
            max_depth: 5,
            seed: 3,
            radius_update: RadiusUpdate::Global,
            time_limit: None,
            cherenkov: Default::default(),
            cherenkov_direct: true,
        }
    }

    const BOUNDS: PixelBounds = PixelBounds {
        x0: 0,
        y0: 0,
        x1: 4,
        y1: 4,
    };

    #[test]
    fn locations_do_not_change_the_scene_hash_but_content_does() {
        let text = "Camera \"perspective\"\nWorldBegin\nShape \"sphere\" \"float radius\" 1\n";
        let a =
            cherenkov_scene::parse_str(text, "/one/place/a \"q\".pbrt", Path::new("/x")).unwrap();
        let b =
            cherenkov_scene::parse_str(&format!("\n\n{text}"), "b.pbrt", Path::new("/y")).unwrap();
        assert_eq!(scene_hash(&a), scene_hash(&b));
        let c =
            cherenkov_scene::parse_str(&text.replace(" 1\n", " 2\n"), "a.pbrt", Path::new("/x"))
                .unwrap();
        assert_ne!(scene_hash(&a), scene_hash(&c));
    }

    #[test]
    fn the_track_file_contents_are_in_the_scene_hash() {
        let dir =
            std::env::temp_dir().join(format!("cherenkov-hash-tracks-{}", std::process::id()));
        let (one, two) = (dir.join("one"), dir.join("two"));
        for d in [&one, &two] {
            std::fs::create_dir_all(d).unwrap();
        }
        let rows = "1,e-,0,0,0,2,0\n1,e-,0,0,1,1.5,0.04\n";
        std::fs::write(one.join("t.csv"), rows).unwrap();
        std::fs::write(two.join("t.csv"), rows.replace("1.5", "1.4")).unwrap();
        std::fs::write(two.join("same.csv"), rows).unwrap();
        let scene = |dir: &Path, name: &str| {
            let text =
                format!("WorldBegin\nLightSource \"cherenkov\" \"string tracks\" \"{name}\"\n");
            let file = dir.join("s.pbrt").display().to_string();
            scene_hash(&cherenkov_scene::parse_str(&text, &file, dir).unwrap())
        };
        // One row differs: another scene. The same rows under another name and directory: the same.
        assert_ne!(scene(&one, "t.csv"), scene(&two, "t.csv"));
        assert_eq!(scene(&one, "t.csv"), scene(&two, "same.csv"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn strip_locs_handles_escapes_and_junk() {
        let l = Loc {
            file: "a\"}b".into(),
            line: 3,
            col: 4,
        };
        let text = format!("X {{ loc: {l:?}, v: 1 }}");
        assert_eq!(strip_locs(&text), "X { loc: Loc, v: 1 }");
        assert_eq!(
            strip_locs("Loc { file: \"unterminated"),
            "Loc { file: \"unterminated"
        );
    }

    #[test]
    fn every_image_setting_changes_the_identity_but_time_limits_do_not() {
        let base = sppm_settings_text(&settings(), (4, 4), BOUNDS);
        let changes: [fn(&mut SppmSettings); 11] = [
            |s| s.iterations = 9,
            |s| s.photons_per_iteration = 999,
            |s| s.radius = None,
            |s| s.radius = Some(0.050001),
            |s| s.alpha = 0.7,
            |s| s.max_depth = 6,
            |s| s.seed = 4,
            |s| s.radius_update = RadiusUpdate::Pixel,
            |s| s.cherenkov = CherenkovEstimator::Both,
            |s| s.cherenkov = CherenkovEstimator::Connection,
            |s| s.cherenkov_direct = false,
        ];
        for change in changes {
            let mut s = settings();
            change(&mut s);
            assert_ne!(sppm_settings_text(&s, (4, 4), BOUNDS), base);
        }
        assert_ne!(sppm_settings_text(&settings(), (5, 4), BOUNDS), base);
        let crop = PixelBounds { x0: 1, ..BOUNDS };
        assert_ne!(sppm_settings_text(&settings(), (4, 4), crop), base);
        let mut s = settings();
        s.time_limit = Some(std::time::Duration::from_secs(1));
        assert_eq!(sppm_settings_text(&s, (4, 4), BOUNDS), base);
        let mut other = settings();
        other.seed = 9;
        other.max_depth = 2;
        let a = RenderIdentity {
            scene_hash: [1; 32],
            settings: base.clone(),
        };
        let b = RenderIdentity {
            scene_hash: [1; 32],
            settings: sppm_settings_text(&other, (4, 4), BOUNDS),
        };
        let msg = a.mismatch(&b).unwrap();
        assert!(
            msg.contains("maxdepth 2, expected 5") && msg.contains("seed 9, expected 3"),
            "{msg}"
        );
        assert!(a.mismatch(&a.clone()).is_none());
        let c = RenderIdentity {
            scene_hash: [2; 32],
            ..a.clone()
        };
        assert!(a.mismatch(&c).unwrap().contains("another scene"));
    }
}
