//! Slowing electrons in water: random-walk tracks are as long as the CSDA range, emit the photons the
//! physics crate counts for slowing to threshold, and their light narrows its cone as beta falls and
//! stops at threshold.

use cherenkov_core::math::Vec2;
use cherenkov_physics::csda::{lowest_kinetic_energy_mev, photons_to_threshold, range_cm};
use cherenkov_physics::rng::SplitMix64;
use cherenkov_physics::vector::Vec3;
use cherenkov_physics::{
    transport, Band, Material, Particle, RefractiveIndex, Substance, SubstanceLookup, TrackSegment,
    TransportSettings,
};
use cherenkov_render::cherenkov::slowing::SlowingTracks;

/// Water everywhere.
struct Water(Material);

impl SubstanceLookup for Water {
    fn medium_at(&self, _: Vec3) -> Option<usize> {
        Some(0)
    }
    fn distance_to_boundary_cm(&self, _: Vec3, _: Vec3) -> f64 {
        f64::INFINITY
    }
    fn material(&self, _: usize) -> &Material {
        &self.0
    }
}

/// `count` electron tracks from the origin along +z, the k-th of `energy_mev(k)`, with or without
/// scattering, from one random stream (so every track is walked with its own random numbers).
fn walk_energies(
    energy_mev: impl Fn(usize) -> f64,
    count: usize,
    scatter: bool,
    seed: u64,
) -> Vec<Vec<TrackSegment>> {
    let water = Water(Material::named("water").unwrap());
    let mut settings =
        TransportSettings::random_walk(lowest_kinetic_energy_mev(&Particle::ELECTRON));
    settings.scatter = scatter;
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|k| {
            let mut segs = Vec::new();
            transport(
                &Particle::ELECTRON,
                [0.0; 3],
                [0.0, 0.0, 1.0],
                energy_mev(k),
                &water,
                &settings,
                &mut rng,
                &mut segs,
            )
            .unwrap();
            segs
        })
        .collect()
}

/// `count` electron tracks of `energy_mev` from the origin along +z, with or without scattering.
fn walk(energy_mev: f64, count: usize, scatter: bool) -> Vec<Vec<TrackSegment>> {
    walk_energies(|_| energy_mev, count, scatter, 11)
}

fn path_cm(track: &[TrackSegment]) -> f64 {
    track.iter().map(|s| s.length_cm).sum()
}

/// Mean and standard error of the mean.
fn mean_se(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

#[test]
fn every_track_is_as_long_as_the_csda_range_and_tracks_differ() {
    // Continuous slowing down has no straggling: the path to the cutoff is the CSDA range for every
    // track whatever its deflections, so each track (not a mean) is held to it, to the accuracy of the
    // step integration (0.1 %; measured: 1e-6). The tracks are genuinely different walks: their end
    // points scatter.
    let water = Material::named("water").unwrap();
    for energy in [1.0, 2.0] {
        let tracks = walk(energy, 100, true);
        let range = range_cm(&water, &Particle::ELECTRON, energy);
        let mut worst = 0.0f64;
        for t in &tracks {
            let p = path_cm(t);
            worst = worst.max((p / range - 1.0).abs());
            assert!(
                (p / range - 1.0).abs() < 0.001,
                "{energy} MeV: {p} cm vs {range} cm"
            );
        }
        eprintln!(
            "{energy} MeV: every path within {:.4} % of the CSDA range",
            100.0 * worst
        );
        let depth: Vec<f64> = tracks
            .iter()
            .map(|t| t.last().map_or(0.0, |s| s.end_cm()[2]))
            .collect();
        let (mean_depth, se) = mean_se(&depth);
        eprintln!(
            "{energy} MeV: CSDA range {range:.4} cm, mean depth reached {mean_depth:.4} +- {se:.4} cm"
        );
        // Distinct walks: end depths spread (a standard error > 0.5 % of the range means a sample sd
        // above 5 %), and no two tracks end at the same point.
        assert!(
            se > 0.005 * range,
            "{energy} MeV: the tracks do not differ ({se})"
        );
        let mut ends: Vec<[f64; 3]> = tracks.iter().map(|t| t.last().unwrap().end_cm()).collect();
        ends.sort_by(|a, b| a[2].total_cmp(&b[2]));
        assert!(ends.windows(2).all(|w| w[0] != w[1]));
        // Scattering bends the tracks: the mean depth is well short of the path, by more than its
        // statistical error allows.
        assert!(
            mean_depth + 3.0 * se < 0.8 * range,
            "{energy} MeV: depth {mean_depth} of {range}"
        );
    }
}

#[test]
fn mean_path_over_random_energies_is_the_mean_csda_range() {
    // Electrons of energies uniform in [1, 2] MeV, drawn at random: the mean path over the tracks
    // against the mean CSDA range over the energy spectrum (a quadrature), within three standard
    // errors of the sample mean plus the 0.1 % of the step integration.
    let water = Material::named("water").unwrap();
    let mut draw = SplitMix64::new(99);
    use cherenkov_physics::UniformSource;
    let energies: Vec<f64> = (0..200).map(|_| 1.0 + draw.uniform()).collect();
    let tracks = walk_energies(|k| energies[k], energies.len(), true, 12);
    let paths: Vec<f64> = tracks.iter().map(|t| path_cm(t)).collect();
    let (mean, se) = mean_se(&paths);
    // Midpoint rule over 1000 energies: far more accurate than the statistics.
    let want = (0..1000)
        .map(|i| range_cm(&water, &Particle::ELECTRON, 1.0 + (i as f64 + 0.5) / 1000.0))
        .sum::<f64>()
        / 1000.0;
    eprintln!("mean path {mean:.4} +- {se:.4} cm, mean CSDA range {want:.4} cm");
    // The spread of the ranges over the spectrum makes the standard error ~1.3 % of the mean.
    assert!(se > 0.005 * want && se < 0.03 * want, "{se}");
    assert!(
        (mean - want).abs() < 3.0 * se + 0.001 * want,
        "{mean} +- {se} vs {want}"
    );
}

#[test]
fn photons_per_track_are_those_to_threshold() {
    let medium = Substance::named("water").unwrap();
    let index = RefractiveIndex::named("water").unwrap();
    let band = Band::VISIBLE;
    for energy in [1.0, 2.0] {
        let tracks = walk(energy, 20, true);
        let mut light = SlowingTracks::new(std::slice::from_ref(&index), 1.0);
        for t in &tracks {
            light.push_track(t, -1.0);
        }
        assert_eq!(light.tracks, 20);
        // Midpoint rule over the band in 1 nm steps.
        let steps = (band.to_nm - band.from_nm) as usize;
        let per_track = (0..steps)
            .map(|i| light.photons_per_nm(band.from_nm + i as f64 + 0.5))
            .sum::<f64>()
            / tracks.len() as f64;
        let want = photons_to_threshold(&medium, &Particle::ELECTRON, energy, band);
        eprintln!("{energy} MeV: {per_track:.2} photons per track, {want:.2} to threshold");
        assert!(
            (per_track / want - 1.0).abs() < 0.02,
            "{energy} MeV: {per_track} vs {want}"
        );
        assert!((light.band_photons() / tracks.len() as f64 / want - 1.0).abs() < 0.05);
    }
}

#[test]
fn cone_narrows_as_beta_falls_and_stops_at_threshold() {
    let index = RefractiveIndex::named("water").unwrap();
    let lambda = 450.0;
    let n = index.n(lambda);
    let track = walk(2.0, 1, false).concat();
    // Where beta crosses 1/n: the end of the emitting part.
    let crossing = track
        .iter()
        .find(|s| s.beta_end * n <= 1.0)
        .map(|s| {
            let f = (s.beta_start - 1.0 / n) / (s.beta_start - s.beta_end);
            s.start_cm[2] + f * s.length_cm
        })
        .unwrap();
    let mut light = SlowingTracks::new(&[index], 1.0);
    light.push_track(&track, -1.0);
    let k = 20_000;
    let mut photons = Vec::new();
    let mut rng = SplitMix64::new(5);
    use cherenkov_physics::UniformSource;
    for _ in 0..k {
        let u1 = Vec2::new(rng.uniform() as f32, rng.uniform() as f32);
        let u2 = Vec2::new(rng.uniform() as f32, rng.uniform() as f32);
        if let Some(p) = light.sample(lambda, u1, u2) {
            photons.push(p);
        }
    }
    assert!(photons.len() > k * 9 / 10);
    for p in &photons {
        assert!(p.beta * n >= 1.0 - 1e-9, "beta {} below threshold", p.beta);
        assert!(
            p.origin.z as f64 <= crossing + 1e-4,
            "{} past {crossing}",
            p.origin.z
        );
    }
    // The angle to the track (along +z) from the directions alone, in five bins of depth.
    let bins = 5;
    let mut sum = vec![0.0f64; bins];
    let mut count = vec![0usize; bins];
    for p in &photons {
        let b = ((p.origin.z as f64 / crossing) * bins as f64) as usize;
        let b = b.min(bins - 1);
        sum[b] += (p.direction.z.clamp(-1.0, 1.0) as f64).acos().to_degrees();
        count[b] += 1;
    }
    let mean: Vec<f64> = sum
        .iter()
        .zip(&count)
        .map(|(s, &c)| s / c.max(1) as f64)
        .collect();
    assert!(count.iter().all(|&c| c > 100), "{count:?}");
    eprintln!("mean angle by depth bin, degrees: {mean:.2?}");
    assert!(mean.windows(2).all(|w| w[1] < w[0]), "{mean:?}");
    let max_angle = (1.0 / (track[0].beta_start * n)).acos().to_degrees();
    assert!(
        mean[0] <= max_angle + 1e-3 && mean[bins - 1] < 0.8 * mean[0],
        "{mean:?}"
    );
}

/// A water box of +-1 scene units of 10 cm with one randomwalk beam of `energy` MeV electrons along +x.
fn scene(energy: f64, extra: &str) -> cherenkov_render::scene::RenderScene {
    let text = format!(
        "Film \"rgb\" \"integer xresolution\" [ 8 ] \"integer yresolution\" [ 8 ]
         Camera \"perspective\"
         WorldBegin
         LightSource \"cherenkov\" \"float energy\" [ {energy} ] \"point3 from\" [ 0 0 0 ]
             \"point3 to\" [ 1 0 0 ] \"integer particles\" [ 40 ] \"float rate\" [ 1e9 ]
             \"float metersperunit\" [ 0.1 ] \"string transport\" \"randomwalk\" {extra}
         AttributeBegin Material \"dielectric\" \"spectrum eta\" \"water\"
         Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
         \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]
         AttributeEnd"
    );
    let desc = cherenkov_scene::parse_str(&text, "walk.pbrt", std::path::Path::new(".")).unwrap();
    assert!(desc.warnings.is_empty(), "{:?}", desc.warnings);
    cherenkov_render::scene::RenderScene::build(&desc).unwrap()
}

#[test]
fn randomwalk_lights_emit_the_photons_of_slowing_electrons() {
    use cherenkov_core::spectrum::SampledWavelengths;
    use cherenkov_render::light::Light;
    let medium = Substance::named("water").unwrap();
    let water = Material::named("water").unwrap();
    for energy in [1.0, 2.0] {
        let s = scene(energy, "");
        let Light::Cherenkov(light) = &s.lights[0] else {
            panic!("a Cherenkov light");
        };
        let report = light.report();
        let band = Band::VISIBLE;
        let want = photons_to_threshold(&medium, &Particle::ELECTRON, energy, band);
        let steps = 470;
        let per_track = (0..steps)
            .map(|i| light.spectral_photon_rate(band.from_nm + i as f64 + 0.5))
            .sum::<f64>()
            / 1e9;
        assert!(
            (per_track / want - 1.0).abs() < 0.02,
            "{energy}: {per_track} {want}"
        );
        assert!((report.photons_per_s / 1e9 / want - 1.0).abs() < 0.05);
        // The walk ends at threshold: the path is the CSDA range less the range left below it.
        let threshold = Particle::ELECTRON.threshold_kinetic_energy_mev(
            RefractiveIndex::named("water")
                .unwrap()
                .max_n_in(band.from_nm, band.to_nm),
        );
        let range = range_cm(&water, &Particle::ELECTRON, energy)
            - range_cm(&water, &Particle::ELECTRON, threshold);
        let mean_cm = report.total_length_m * 100.0 / report.tracks as f64;
        eprintln!(
            "scene, {energy} MeV: {per_track:.2} photons per track ({want:.2} to threshold), \
             path {mean_cm:.4} cm ({range:.4} cm)"
        );
        assert!(
            (mean_cm / range - 1.0).abs() < 0.05,
            "{energy}: {mean_cm} {range}"
        );
        // Photons leave from the tracks with finite positive power.
        let w = SampledWavelengths::sample_visible(0.4);
        for i in 0..64 {
            let u = Vec2::new((i as f32 + 0.5) / 64.0, 0.5);
            if let Some(p) = light.sample_le(u, Vec2::new(0.3, 0.0), &w) {
                assert!(p.l[0] > 0.0 && p.l[0].is_finite() && p.ray.o.length() < 0.2);
            }
        }
    }
}

#[test]
fn randomwalk_is_no_longer_a_warning_and_paper_sampling_is() {
    let text = "WorldBegin\nLightSource \"cherenkov\" \"string transport\" \"randomwalk\" \"string sampling\" \"paper\"\n";
    let desc = cherenkov_scene::parse_str(text, "w.pbrt", std::path::Path::new(".")).unwrap();
    let cherenkov_scene::LightKind::Cherenkov(e) = &desc.lights[0].kind else {
        panic!("a Cherenkov light");
    };
    assert_eq!(
        e.transport,
        cherenkov_render::cherenkov::Transport::RandomWalk
    );
    let warnings = &desc.warnings;
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0]
        .message
        .contains("paper sampling assumes straight tracks"));
}

#[test]
fn the_shipped_shower_scene_builds_without_warnings() {
    use cherenkov_render::light::Light;
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/water-shower.pbrt");
    let desc = cherenkov_scene::parse_file(&path).unwrap();
    let scene = cherenkov_render::scene::RenderScene::build(&desc).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let Light::Cherenkov(light) = &scene.lights[0] else {
        panic!("a Cherenkov light");
    };
    let report = light.report();
    assert_eq!(report.tracks, 400);
    // 2 MeV electrons walked to threshold: about 0.92 cm of water each.
    let mean_cm = report.total_length_m * 100.0 / 400.0;
    assert!((mean_cm - 0.917).abs() < 0.05, "{mean_cm}");
}
