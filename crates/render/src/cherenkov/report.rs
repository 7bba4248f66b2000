//! The particle-track report of `cherenkov info`: per Cherenkov light, its tracks (count, total and
//! superluminal length, the media crossed), the photons per second it emits over 360-830 nm and the range
//! of its Cherenkov angles. Slowing tracks (random walks, track files) are reported as they are: their
//! particles and counts, the kinetic energies along their steps, the events and photons per event, and
//! lengths and angles from the betas along the steps rather than the light's parameters.

use super::light::TrackReport;
use crate::light::Light;
use std::fmt::Write as _;

/// One line per Cherenkov light of `lights` (at most `max_lines`, then a count of the rest), and a total;
/// empty if there is none.
pub fn track_summary(lights: &[Light], max_lines: usize) -> String {
    let reports: Vec<TrackReport> = lights
        .iter()
        .filter_map(|l| match l {
            Light::Cherenkov(c) => Some(c.report()),
            _ => None,
        })
        .collect();
    if reports.is_empty() {
        return String::new();
    }
    let mut s = String::new();
    let _ = writeln!(s, "particle tracks: {} Cherenkov lights", reports.len());
    for (i, r) in reports.iter().enumerate().take(max_lines) {
        let angles = r
            .angle_range_deg
            .map_or("none (below threshold)".to_string(), |(a, b)| {
                format!("{a:.2}-{b:.2} deg")
            });
        let media: Vec<String> = r
            .media
            .iter()
            .map(|(name, m)| format!("{name} {m:.4} m"))
            .collect();
        let what = match &r.slowing {
            None => format!(
                "{} {:.4} MeV (beta {:.4}), {} tracks",
                r.particle, r.kinetic_energy_mev, r.beta, r.tracks
            ),
            Some(w) => {
                let kinds: Vec<String> = w
                    .particles
                    .iter()
                    .map(|(name, n)| format!("{n} {name}"))
                    .collect();
                let energies = w
                    .energy_range_mev
                    .map_or("no steps in the scene".to_string(), |(lo, hi)| {
                        format!("kinetic energy {lo:.4}-{hi:.4} MeV along the steps")
                    });
                let plural =
                    |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
                let events = if w.from_file {
                    format!("track file: {}, ", plural(w.events, "event"))
                } else if w.walked {
                    "random walk (an event per particle): ".to_string()
                } else {
                    "straight tracks, each at its own energy: ".to_string()
                };
                let events = match &w.spectrum {
                    Some((name, mean)) => format!("{name}, mean {mean:.4} MeV; {events}"),
                    None => events,
                };
                format!(
                    "{events}{} ({}), {energies}, {:.4e} photons per event",
                    plural(r.tracks as usize, "track"),
                    kinds.join(", "),
                    w.photons_per_event
                )
            }
        };
        let _ = writeln!(
            s,
            "  light {i}: {what}, {} segments, length {:.4} m ({:.4} m superluminal), {:.4e} photons/s, Cherenkov angle {angles}; {}",
            r.segments,
            r.total_length_m,
            r.superluminal_length_m,
            r.photons_per_s,
            media.join(", ")
        );
    }
    if reports.len() > max_lines {
        let _ = writeln!(s, "  ... and {} more", reports.len() - max_lines);
    }
    let tracks: u64 = reports.iter().map(|r| r.tracks as u64).sum();
    let length: f64 = reports.iter().map(|r| r.total_length_m).sum();
    let superluminal: f64 = reports.iter().map(|r| r.superluminal_length_m).sum();
    let photons: f64 = reports.iter().map(|r| r.photons_per_s).sum();
    let lo = reports
        .iter()
        .filter_map(|r| r.angle_range_deg.map(|a| a.0))
        .fold(f64::INFINITY, f64::min);
    let hi = reports
        .iter()
        .filter_map(|r| r.angle_range_deg.map(|a| a.1))
        .fold(f64::NEG_INFINITY, f64::max);
    let angles = if lo <= hi {
        format!("{lo:.2}-{hi:.2} deg")
    } else {
        "none".to_string()
    };
    let _ = writeln!(
        s,
        "  total: {tracks} tracks, {length:.4} m ({superluminal:.4} m superluminal), {photons:.4e} photons/s (360-830 nm), Cherenkov angles {angles}"
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::RenderScene;
    use std::path::Path;

    #[test]
    fn reports_tracks_and_angles() {
        let text = "Film \"rgb\" \"integer xresolution\" [ 4 ] \"integer yresolution\" [ 4 ]
            Camera \"perspective\" WorldBegin
            LightSource \"cherenkov\" \"point3 from\" [ 0 0 0 ] \"point3 to\" [ 0 0 1 ] \"integer particles\" [ 3 ]
            AttributeBegin Material \"dielectric\" \"float eta\" [ 1.5 ]
            Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
                \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]
            AttributeEnd";
        let desc = cherenkov_scene::parse_str(text, "t.pbrt", Path::new(".")).unwrap();
        let scene = RenderScene::build(&desc).unwrap();
        let s = track_summary(&scene.lights, 4);
        assert!(s.contains("1 Cherenkov lights"), "{s}");
        assert!(s.contains("3 tracks"), "{s}");
        // 2 MeV electrons in n = 1.5: theta = acos(1 / (0.9791 * 1.5)) = 47.08 degrees.
        assert!(s.contains("47.08-47.08 deg"), "{s}");
        assert!(track_summary(&[], 4).is_empty());
    }

    #[test]
    fn slowing_tracks_report_the_betas_along_their_steps() {
        let text = "Film \"rgb\" \"integer xresolution\" [ 4 ] \"integer yresolution\" [ 4 ]
            Camera \"perspective\" WorldBegin
            LightSource \"cherenkov\" \"point3 from\" [ 0 0 0 ] \"point3 to\" [ 0 0 1 ] \"integer particles\" [ 3 ]
                \"string transport\" \"randomwalk\" \"float metersperunit\" [ 0.01 ]
            AttributeBegin Material \"dielectric\" \"float eta\" [ 1.5 ]
            Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
                \"point3 P\" [ -9 -9 -9  9 -9 -9  9 9 -9  -9 9 -9  -9 -9 9  9 -9 9  9 9 9  -9 9 9 ]
            AttributeEnd";
        let desc = cherenkov_scene::parse_str(text, "t.pbrt", Path::new(".")).unwrap();
        let scene = RenderScene::build(&desc).unwrap();
        let s = track_summary(&scene.lights, 4);
        // 2 MeV electrons slowing to threshold in n = 1.5: the widest cone is 47.08 degrees at the
        // start, and the ring closes at threshold (not one angle for the whole track).
        assert!(s.contains("random walk"), "{s}");
        assert!(s.contains("3 tracks (3 electron)"), "{s}");
        assert!(s.contains("Cherenkov angle 0.00-47.08 deg"), "{s}");
        let Light::Cherenkov(c) = &scene.lights[0] else {
            panic!("a Cherenkov light");
        };
        let r = c.report();
        let w = r.slowing.unwrap();
        assert_eq!(w.events, 3);
        let (lo, hi) = w.energy_range_mev.unwrap();
        // Threshold in n = 1.5: T = m (1/sqrt(1 - 1/n^2) - 1) = 0.1746 MeV.
        assert!(
            (hi - 2.0).abs() < 1e-9 && (lo - 0.1746).abs() < 0.01,
            "{lo} {hi}"
        );
        assert!(r.superluminal_length_m <= r.total_length_m && r.superluminal_length_m > 0.0);
        // The default rate, 1e10 particles per second, each an event.
        assert!((r.photons_per_s / (w.photons_per_event * 1e10) - 1.0).abs() < 1e-9);
    }
}
