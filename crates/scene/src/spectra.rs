//! Named spectra (pbrt-v4's list plus this project's media) and `.spd` spectrum files.

/// Spectra pbrt-v4 knows by name (`src/pbrt/util/spectrum.cpp`, `namedSpectra`).
const PBRT_NAMES: &[&str] = &[
    "glass-BK7",
    "glass-BAF10",
    "glass-FK51A",
    "glass-LASF9",
    "glass-F5",
    "glass-F10",
    "glass-F11",
    "metal-Ag-eta",
    "metal-Ag-k",
    "metal-Al-eta",
    "metal-Al-k",
    "metal-Au-eta",
    "metal-Au-k",
    "metal-Cu-eta",
    "metal-Cu-k",
    "metal-CuZn-eta",
    "metal-CuZn-k",
    "metal-MgO-eta",
    "metal-MgO-k",
    "metal-TiO2-eta",
    "metal-TiO2-k",
    "stdillum-A",
    "stdillum-D50",
    "stdillum-D65",
    "stdillum-F1",
    "stdillum-F2",
    "stdillum-F3",
    "stdillum-F4",
    "stdillum-F5",
    "stdillum-F6",
    "stdillum-F7",
    "stdillum-F8",
    "stdillum-F9",
    "stdillum-F10",
    "stdillum-F11",
    "stdillum-F12",
    "illum-acesD60",
];

/// Camera sensors pbrt-v4 knows; each has `_r`, `_g` and `_b` curves.
const PBRT_SENSORS: &[&str] = &[
    "canon_eos_100d",
    "canon_eos_1dx_mkii",
    "canon_eos_200d",
    "canon_eos_200d_mkii",
    "canon_eos_5d",
    "canon_eos_5d_mkii",
    "canon_eos_5d_mkiii",
    "canon_eos_5d_mkiv",
    "canon_eos_5ds",
    "canon_eos_m",
    "hasselblad_l1d_20c",
    "nikon_d810",
    "nikon_d850",
    "sony_ilce_6400",
    "sony_ilce_7m3",
    "sony_ilce_7rm3",
    "sony_ilce_9",
];

/// This project's media, whose refractive index the physics crate provides.
pub const OUR_NAMES: &[&str] = &[
    "water",
    "heavy-water",
    "glass-BK7",
    "fused-silica",
    "pmma",
    "air",
];

/// True if `name` is a named spectrum of pbrt-v4 or of this project.
pub fn is_named_spectrum(name: &str) -> bool {
    if PBRT_NAMES.contains(&name) || OUR_NAMES.contains(&name) {
        return true;
    }
    PBRT_SENSORS.iter().any(|s| {
        name.strip_prefix(s)
            .is_some_and(|rest| matches!(rest, "_r" | "_g" | "_b"))
    })
}

/// Parses the text of an `.spd` file: white-space separated (wavelength nm, value) pairs, `#` comments.
/// Returns the pairs sorted by wavelength, or a message saying what was wrong.
pub(crate) fn parse_spd(text: &str) -> Result<Vec<(f32, f32)>, String> {
    let mut vals = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for w in line.split_whitespace() {
            match w.parse::<f32>() {
                Ok(v) if v.is_finite() => vals.push(v),
                _ => return Err(format!("line {}: expected a number, found '{w}'", n + 1)),
            }
        }
    }
    pairs(&vals)
}

/// Groups (wavelength, value) pairs and sorts them; an odd count or no pair is an error.
pub(crate) fn pairs(vals: &[f32]) -> Result<Vec<(f32, f32)>, String> {
    if vals.is_empty() || !vals.len().is_multiple_of(2) {
        return Err(format!(
            "expected (wavelength, value) pairs, found {} value(s)",
            vals.len()
        ));
    }
    let mut p: Vec<(f32, f32)> = vals.chunks_exact(2).map(|c| (c[0], c[1])).collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_spectra_include_pbrt_and_ours() {
        assert!(is_named_spectrum("metal-Cu-eta"));
        assert!(is_named_spectrum("stdillum-D65"));
        assert!(is_named_spectrum("water"));
        assert!(is_named_spectrum("heavy-water"));
        assert!(is_named_spectrum("nikon_d850_g"));
        assert!(!is_named_spectrum("nikon_d850_x"));
        assert!(!is_named_spectrum("unobtainium"));
    }

    #[test]
    fn spd_text_is_read_and_sorted() {
        let p = parse_spd("# comment\n500 1.5\n400 2 # tail\n").unwrap();
        assert_eq!(p, vec![(400.0, 2.0), (500.0, 1.5)]);
        assert!(parse_spd("400 1 500").is_err());
        assert!(parse_spd("400 x").is_err());
    }
}
