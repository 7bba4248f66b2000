//! Track files: steps a random walk took, written as CSV and as JSON Lines, read back to the same
//! segments, media and boundary cuts included; a malformed file is refused with its line; the light's
//! `rate` is events per second, so every track of an event carries the event's whole rate.

use cherenkov_physics::rng::SplitMix64;
use cherenkov_physics::vector::Vec3;
use cherenkov_physics::{
    transport, Material, Particle, SubstanceLookup, TrackSegment, TransportSettings,
};
use cherenkov_render::cherenkov::track_file::{self, FileTrack, TrackFormat};

/// Water for z < 10 cm, glass up to z = 20 cm, nothing beyond.
struct Slabs {
    materials: [Material; 2],
}

impl SubstanceLookup for Slabs {
    fn medium_at(&self, p: Vec3) -> Option<usize> {
        match p[2] {
            z if z < 10.0 => Some(0),
            z if z < 20.0 => Some(1),
            _ => None,
        }
    }
    fn distance_to_boundary_cm(&self, p: Vec3, d: Vec3) -> f64 {
        [10.0, 20.0]
            .iter()
            .map(|&z| (z - p[2]) / d[2])
            .filter(|&s| s > 0.0)
            .fold(f64::INFINITY, f64::min)
    }
    fn material(&self, m: usize) -> &Material {
        &self.materials[m]
    }
}

fn slabs() -> Slabs {
    Slabs {
        materials: [
            Material::named("water").unwrap(),
            Material::named("glass-BK7").unwrap(),
        ],
    }
}

/// Three random-walk electron tracks from just before the water-glass boundary.
fn walked() -> Vec<FileTrack> {
    let world = slabs();
    let mut rng = SplitMix64::new(7);
    let settings = TransportSettings::random_walk(0.05);
    (0..3)
        .map(|k| {
            let mut segments = Vec::new();
            transport(
                &Particle::ELECTRON,
                [0.0, 0.0, 9.5],
                [0.1 * k as f64, 0.0, 1.0],
                3.0,
                &world,
                &settings,
                &mut rng,
                &mut segments,
            )
            .unwrap();
            FileTrack {
                event: 7,
                id: k + 1,
                particle: Particle::ELECTRON,
                segments,
            }
        })
        .collect()
}

fn close(a: &TrackSegment, b: &TrackSegment) -> bool {
    let near = |x: f64, y: f64| (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs()));
    (0..3).all(|k| near(a.start_cm[k], b.start_cm[k]) && near(a.direction[k], b.direction[k]))
        && near(a.length_cm, b.length_cm)
        && a.medium == b.medium
        && near(a.beta_start, b.beta_start)
        && near(a.beta_end, b.beta_end)
        && near(a.kinetic_energy_start_mev, b.kinetic_energy_start_mev)
        && near(a.kinetic_energy_end_mev, b.kinetic_energy_end_mev)
        && near(a.time_start_ns, b.time_start_ns)
}

#[test]
fn written_tracks_read_back_to_the_same_segments() {
    let tracks = walked();
    assert!(tracks.iter().all(|t| t.segments.len() > 5));
    assert!(tracks
        .iter()
        .any(|t| t.segments.iter().any(|s| s.medium == 1)));
    // Scene units of 2 cm, so positions are scaled on the way out and back.
    let cm_per_unit = 2.0;
    let rows = track_file::rows(&tracks, cm_per_unit).unwrap();
    let world = slabs();
    for format in [TrackFormat::Csv, TrackFormat::JsonLines] {
        let text = track_file::write(&rows, format);
        let back = track_file::parse(&text, format).unwrap();
        let read = track_file::tracks_from_steps(&back, &world, |_| {}, cm_per_unit, 1e-7).unwrap();
        assert_eq!(read.len(), tracks.len());
        for (a, b) in tracks.iter().zip(&read) {
            assert_eq!((a.event, a.id, a.particle), (b.event, b.id, b.particle));
            assert_eq!(a.segments.len(), b.segments.len(), "{format:?}");
            for (s, r) in a.segments.iter().zip(&b.segments) {
                assert!(close(s, r), "{format:?}\n{s:?}\n{r:?}");
            }
        }
    }
}

#[test]
fn steps_are_cut_at_boundaries_and_end_where_the_world_does() {
    // One straight step from z = 5 to z = 25 (scene units of 1 cm), losing 2 MeV uniformly.
    let text = "1,electron,0,0,5,3,0\n1,electron,0,0,25,1,1\n2,muon,0,0,0,100,0\n";
    let steps = track_file::parse(text, TrackFormat::Csv).unwrap();
    let tracks = track_file::tracks_from_steps(&steps, &slabs(), |_| {}, 1.0, 1e-7).unwrap();
    assert_eq!(tracks.len(), 2);
    let s = &tracks[0].segments;
    assert_eq!(s.len(), 2, "{s:?}");
    assert_eq!((s[0].medium, s[1].medium), (0, 1));
    assert!((s[0].length_cm - 5.0).abs() < 1e-9 && (s[1].length_cm - 10.0).abs() < 1e-9);
    assert!((s[0].kinetic_energy_end_mev - 2.5).abs() < 1e-9);
    assert!((s[1].kinetic_energy_end_mev - 1.5).abs() < 1e-9);
    assert!((s[1].time_start_ns - 0.25).abs() < 1e-12);
    assert!(s[0].beta_end < s[0].beta_start);
    // A track of one row has no steps.
    assert!(tracks[1].segments.is_empty());
}

#[test]
fn a_malformed_file_is_refused_with_its_line() {
    let dir = std::env::temp_dir().join(format!("cherenkov-track-file-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("bad.csv");
    std::fs::write(
        &csv,
        "track,particle,x,y,z,energy,time\n1,e-,0,0,0,2,0\n1,e-,0,0,1,two,0.1\n",
    )
    .unwrap();
    let e = track_file::read(&csv).unwrap_err();
    assert!(e.contains("line 3") && e.contains("energy 'two'"), "{e}");
    let jsonl = dir.join("bad.jsonl");
    std::fs::write(
        &jsonl,
        "{\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":0,\"energy\":2}\n",
    )
    .unwrap();
    let e = track_file::read(&jsonl).unwrap_err();
    assert!(
        e.contains("line 1") && e.contains("missing key \"time\""),
        "{e}"
    );
    let mixed = "1,e-,0,0,0,2,0\n1,proton,0,0,1,2,0\n";
    let steps = track_file::parse(mixed, TrackFormat::Csv).unwrap();
    let e = track_file::tracks_from_steps(&steps, &slabs(), |_| {}, 1.0, 1e-7).unwrap_err();
    assert_eq!(e.line, 2);
    assert!(track_file::read(&dir.join("missing.csv")).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn the_shipped_track_file_scene_renders_its_tracks() {
    use cherenkov_render::light::Light;
    let path = root().join("scenes/track-file.pbrt");
    let desc = cherenkov_scene::parse_file(&path).unwrap();
    let scene = cherenkov_render::scene::RenderScene::build(&desc).unwrap();
    let Light::Cherenkov(light) = &scene.lights[0] else {
        panic!("a Cherenkov light");
    };
    let report = light.report();
    let rows = track_file::read(&root().join("scenes/tracks/muon-deltas.csv")).unwrap();
    let mut ids: Vec<i64> = rows.iter().map(|r| r.track).collect();
    ids.dedup();
    assert_eq!(report.tracks as usize, ids.len());
    assert!(report.media.iter().any(|m| m.0 == "water" && m.1 > 0.05));
    assert!(light.spectral_photon_rate(450.0) > 0.0);
    // One event: a muon and its delta rays, as the report says.
    let w = report.slowing.expect("a track file's report");
    assert!(w.from_file);
    assert_eq!(w.events, 1);
    assert_eq!(w.particles[0], ("muon", 1));
    assert_eq!(w.particles[1], ("electron", ids.len() - 1));
    let (lo, hi) = w.energy_range_mev.unwrap();
    assert!(lo < 0.3 && hi == 1000.0, "{lo} {hi}");
}

/// A scene of a water box (|x|, |y|, |z| < 10 cm) with a Cherenkov light of rate `rate` reading the
/// track file `text` (scene units of 1 cm), and its light.
fn track_light(name: &str, text: &str, rate: f64) -> cherenkov_render::cherenkov::CherenkovLight {
    use cherenkov_render::light::Light;
    let dir = std::env::temp_dir().join(format!("cherenkov-track-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("t.csv"), text).unwrap();
    let scene = format!(
        "Film \"rgb\" \"integer xresolution\" [ 8 ] \"integer yresolution\" [ 8 ]
         Camera \"perspective\"
         WorldBegin
         LightSource \"cherenkov\" \"string tracks\" \"t.csv\" \"float rate\" [ {rate} ]
             \"float metersperunit\" [ 0.01 ]
         AttributeBegin Material \"dielectric\" \"spectrum eta\" \"water\"
         Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
         \"point3 P\" [ -10 -10 -10  10 -10 -10  10 10 -10  -10 10 -10  -10 -10 10  10 -10 10  10 10 10  -10 10 10 ]
         AttributeEnd"
    );
    std::fs::write(dir.join("s.pbrt"), scene).unwrap();
    let desc = cherenkov_scene::parse_file(&dir.join("s.pbrt")).unwrap();
    let built = cherenkov_render::scene::RenderScene::build(&desc).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let Light::Cherenkov(light) = &built.lights[0] else {
        panic!("a Cherenkov light");
    };
    light.clone()
}

/// Photons per second over 360-830 nm emitted by `light`, integrated over its spectral photon rate.
fn band_photon_rate(light: &cherenkov_render::cherenkov::CherenkovLight) -> f64 {
    let band = cherenkov_physics::Band::VISIBLE;
    let steps = 470;
    let dl = (band.to_nm - band.from_nm) / steps as f64;
    (0..steps)
        .map(|i| light.spectral_photon_rate(band.from_nm + (i as f64 + 0.5) * dl) * dl)
        .sum()
}

#[test]
fn rate_is_events_per_second_and_every_track_of_an_event_gets_all_of_it() {
    use cherenkov_physics::{frank_tamm, Band, RefractiveIndex};
    // Five muon tracks of 4 cm at a constant 1 GeV (beta constant along each step), no event column.
    let rows = |event: &dyn Fn(usize) -> Option<i64>| -> String {
        (0..5)
            .map(|k| {
                let e = event(k).map_or(String::new(), |e| format!("{e},"));
                let y = k as f64 - 2.0;
                format!(
                    "{e}{},mu-,-2,{y},0,1000,0\n{e}{},mu-,2,{y},0,1000,0.14\n",
                    k + 1,
                    k + 1
                )
            })
            .collect()
    };
    let rate = 1e6;
    let water = RefractiveIndex::named("water").unwrap();
    let beta = cherenkov_physics::Particle::MUON.beta_at(1000.0);
    let per_track = frank_tamm::photons_per_cm(-1.0, beta, &water, Band::VISIBLE) * 4.0;
    let one = track_light("one-event", &rows(&|_| None), rate);
    let flux = band_photon_rate(&one);
    // One event of five tracks: rate x the photons of all five (not a fifth of it).
    let want = rate * 5.0 * per_track;
    assert!((flux / want - 1.0).abs() < 1e-3, "{flux} vs {want}");
    let report = one.report();
    assert!((report.photons_per_s / want - 1.0).abs() < 1e-3);
    let w = report.slowing.unwrap();
    assert_eq!((w.events, w.particles.clone()), (1, vec![("muon", 5)]));
    assert!((w.photons_per_event / (5.0 * per_track) - 1.0).abs() < 1e-3);
    // The same tracks given one event id in a column: the same light.
    let same = band_photon_rate(&track_light("same-event", &rows(&|_| Some(42)), rate));
    assert!((same / flux - 1.0).abs() < 1e-12);
    // Two events (tracks 1-3 in event 1, 4-5 in event 2): the light of the mean event, half of it.
    let two = track_light(
        "two-events",
        &rows(&|k| Some(if k < 3 { 1 } else { 2 })),
        rate,
    );
    assert!((band_photon_rate(&two) / (0.5 * flux) - 1.0).abs() < 1e-12);
    assert_eq!(two.report().slowing.unwrap().events, 2);
    // An event id may come back later in the file (rows of events interleaved): still two events.
    let interleaved = track_light("interleaved", &rows(&|k| Some((k % 2) as i64)), rate);
    assert_eq!(interleaved.report().slowing.unwrap().events, 2);
}

#[test]
fn a_change_of_event_starts_a_new_track_even_with_the_same_track_id() {
    let text = "event,track,particle,x,y,z,energy,time\n\
                1,1,e-,0,0,0,2,0\n1,1,e-,0,0,1,1.5,0.04\n\
                2,1,e-,0,0,0,2,0\n2,1,e-,0,0,1,1.5,0.04\n";
    let steps = track_file::parse(text, TrackFormat::Csv).unwrap();
    assert_eq!(track_file::event_count(&steps), 2);
    let tracks = track_file::tracks_from_steps(&steps, &slabs(), |_| {}, 1.0, 1e-7).unwrap();
    assert_eq!(tracks.len(), 2);
    assert_eq!((tracks[0].event, tracks[1].event), (1, 2));
    assert!(tracks.iter().all(|t| t.segments.len() == 1));
}

#[test]
fn a_scene_naming_a_bad_track_file_is_refused_with_its_line() {
    let dir = std::env::temp_dir().join(format!("cherenkov-track-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("t.csv"), "1,e-,0,0,0,2,0\n1,e-,0,0,1,2\n").unwrap();
    let scene = dir.join("s.pbrt");
    std::fs::write(
        &scene,
        "WorldBegin\nLightSource \"cherenkov\" \"string tracks\" \"t.csv\"\n",
    )
    .unwrap();
    let desc = cherenkov_scene::parse_file(&scene).unwrap();
    let Err(e) = cherenkov_render::scene::RenderScene::build(&desc) else {
        panic!("a bad track file is an error");
    };
    assert!(e.contains("t.csv") && e.contains("line 2"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn beam_parameters_beside_a_track_file_are_warnings() {
    let text = "WorldBegin\nLightSource \"cherenkov\" \"string tracks\" \"t.csv\" \"float energy\" [ 3 ]\n";
    let desc = cherenkov_scene::parse_str(text, "w.pbrt", std::path::Path::new("/scenes")).unwrap();
    let cherenkov_scene::LightKind::Cherenkov(e) = &desc.lights[0].kind else {
        panic!("a Cherenkov light");
    };
    assert_eq!(e.tracks.as_deref(), Some(std::path::Path::new("t.csv")));
    let warnings = &desc.warnings;
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0]
        .message
        .contains("\"energy\" is not used with a track file"));
    // A track file on an area light is an error at the parameter.
    let area = "WorldBegin\nAreaLightSource \"cherenkov\" \"string tracks\" \"t.csv\"\n";
    let e =
        cherenkov_scene::parse_str(area, "w.pbrt", std::path::Path::new("/scenes")).unwrap_err();
    assert_eq!((e.loc.line, e.loc.col), (2, 29), "{e}");
}

#[test]
fn the_shipped_muon_loses_what_its_delta_rays_carry_plus_the_restricted_loss() {
    use cherenkov_physics::delta_ray::restricted_energy_after_mev;
    use cherenkov_physics::vector::length;
    let rows = track_file::read(&root().join("scenes/tracks/muon-deltas.csv")).unwrap();
    let muon: Vec<_> = rows.iter().filter(|r| r.track == 1).collect();
    assert!(muon.iter().all(|r| r.particle == Particle::MUON));
    let water = Material::named("water").unwrap();
    let n_max = cherenkov_physics::RefractiveIndex::named("water")
        .unwrap()
        .max_n_in(360.0, 830.0);
    let cut = Particle::ELECTRON.threshold_kinetic_energy_mev(n_max);
    // Every step of the muon either loses the restricted loss along its length or, at one point, the
    // energy of the delta ray born there.
    let (mut continuous, mut drops) = (0.0, Vec::new());
    for w in muon.windows(2) {
        let d = [0, 1, 2].map(|k| w[1].position[k] - w[0].position[k]);
        let (t0, t1) = (w[0].kinetic_energy_mev, w[1].kinetic_energy_mev);
        if length(d) == 0.0 {
            drops.push((w[0].position, t0 - t1));
        } else {
            let want = restricted_energy_after_mev(&water, &Particle::MUON, t0, length(d), cut);
            assert!((t1 - want).abs() < 1e-9 * t0, "{t1} vs {want}");
            continuous += t0 - t1;
        }
    }
    // Each delta ray starts where the muon drops by its energy, above the cut.
    let mut starts: Vec<_> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        if r.track != 1 && (i == 0 || rows[i - 1].track != r.track) {
            assert_eq!(r.particle, Particle::ELECTRON);
            starts.push((r.position, r.kinetic_energy_mev));
        }
    }
    assert!(!starts.is_empty());
    assert_eq!(starts.len(), drops.len());
    for ((p, e), (q, drop)) in starts.iter().zip(&drops) {
        assert_eq!(p, q);
        assert!((e - drop).abs() < 1e-9 && *e >= cut, "{e} {drop}");
    }
    let total = muon[0].kinetic_energy_mev - muon[muon.len() - 1].kinetic_energy_mev;
    let deltas: f64 = starts.iter().map(|s| s.1).sum();
    assert!(
        (total - deltas - continuous).abs() < 1e-9,
        "{total} {deltas} {continuous}"
    );
}
