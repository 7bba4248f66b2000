//! Connecting to the cone (docs/cherenkov-light.md, "Connecting to the cone"): the irradiance the
//! connection gives on a screen equals the light's own photons landing there (the photon pass's
//! estimate, in the same absolute units), within 1 %, for straight tracks of a spread beam and for
//! slowing tracks of a random walk; the segment tree's probabilities are exact and positive wherever
//! a segment emits toward the receiver.

use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::rng::Pcg32;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_render::cherenkov::Connector;
use cherenkov_render::light::Light;
use cherenkov_render::scene::RenderScene;
use std::path::Path;

/// Screen plane z = SCREEN.
const SCREEN: f64 = 0.6;

fn scene(light: &str) -> RenderScene {
    let text = format!(
        "Film \"rgb\" \"integer xresolution\" [ 8 ] \"integer yresolution\" [ 8 ]
         Camera \"perspective\"
         WorldBegin
         {light}
         AttributeBegin Material \"dielectric\" \"spectrum eta\" \"water\"
         Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
         \"point3 P\" [ -2 -2 -1  2 -2 -1  2 2 -1  -2 2 -1  -2 -2 2  2 -2 2  2 2 2  -2 2 2 ] AttributeEnd"
    );
    let desc = cherenkov_scene::parse_str(&text, "connection.pbrt", Path::new(".")).unwrap();
    RenderScene::build(&desc).unwrap()
}

fn one_wavelength(lambda: f32) -> SampledWavelengths {
    SampledWavelengths {
        lambda: [lambda; 4],
        pdf: [1.0; 4],
    }
}

/// Photon flux (spectral power at `lambda`) per annulus [edges[k], edges[k+1]) of the screen, from
/// `photons` photons of the light.
fn photon_flux(scene: &RenderScene, lambda: f32, photons: usize, edges: &[f64]) -> Vec<f64> {
    let Light::Cherenkov(light) = &scene.lights[0] else {
        panic!("a Cherenkov light");
    };
    let w = one_wavelength(lambda);
    let mut rng = Pcg32::new(11, 3);
    let mut flux = vec![0.0; edges.len() - 1];
    for _ in 0..photons {
        let u1 = Vec2::new(rng.next_f32(), rng.next_f32());
        let u2 = Vec2::new(rng.next_f32(), rng.next_f32());
        let Some(le) = light.sample_le(u1, u2, &w) else {
            continue;
        };
        let (o, d) = (le.ray.o.as_dvec3(), le.ray.d.as_dvec3().normalize());
        if !(d.z > 0.0) {
            continue;
        }
        let t = (SCREEN - o.z) / d.z;
        let hit = o + t * d;
        let r = hit.x.hypot(hit.y);
        let k = edges.partition_point(|&e| e <= r);
        if k >= 1 && k < edges.len() {
            flux[k - 1] += le.l[0] as f64 / (le.pdf_pos * le.pdf_dir) as f64;
        }
    }
    flux.iter().map(|f| f / photons as f64).collect()
}

/// The connection's flux through the same annuli: its irradiance on the screen (normal to the rays
/// times the cosine to the screen's normal) integrated by the midpoint rule.
fn connection_flux(c: &Connector, lambda: f64, edges: &[f64], nr: usize, nphi: usize) -> Vec<f64> {
    (0..edges.len() - 1)
        .map(|k| {
            let (r0, r1) = (edges[k], edges[k + 1]);
            let mut sum = 0.0;
            for i in 0..nr {
                let r = r0 + (r1 - r0) * (i as f64 + 0.5) / nr as f64;
                for j in 0..nphi {
                    let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / nphi as f64;
                    let p = Vec3::new(
                        (r * phi.cos()) as f32,
                        (r * phi.sin()) as f32,
                        SCREEN as f32,
                    );
                    let e: f64 = (0..c.segments().len())
                        .filter_map(|s| c.connect(s, p, lambda))
                        .map(|cp| {
                            let v = p.as_dvec3() - cp.point;
                            cp.photons * v.z.abs() / v.length()
                        })
                        .sum();
                    sum += e * r;
                }
            }
            sum * (r1 - r0) / nr as f64 * 2.0 * std::f64::consts::PI / nphi as f64
        })
        .collect()
}

fn connector(scene: &RenderScene) -> &Connector {
    scene.nee_lights().connectors[0]
        .as_ref()
        .expect("a connector")
}

fn check(scene: &RenderScene, lambda: f32, edges: &[f64], grid: (usize, usize), tol: f64) {
    let photons = photon_flux(scene, lambda, 2_000_000, edges);
    let conn = connection_flux(connector(scene), lambda as f64, edges, grid.0, grid.1);
    for (k, (p, c)) in photons.iter().zip(&conn).enumerate() {
        let rel = (c - p) / p;
        println!(
            "{lambda} nm, r in [{:.3}, {:.3}): photons {p:.5e}, connection {c:.5e} ({:+.2} %)",
            edges[k],
            edges[k + 1],
            100.0 * rel
        );
        assert!(rel.abs() < tol, "bin {k}: photons {p} connection {c}");
    }
}

#[test]
fn straight_tracks_connection_equals_the_photon_estimate() {
    // 40 electrons of a 2 MeV beam spread by 8 degrees, straight through 0.1 m of water; the ring on
    // the screen 0.5 m beyond the end lies between 0.4 and 0.56 m.
    let s = scene(
        "LightSource \"cherenkov\" \"point3 from\" [ 0 0 0 ] \"point3 to\" [ 0 0 1 ] \"float spread\" [ 8 ]
         \"integer particles\" [ 40 ] \"float maxlength\" [ 0.1 ] \"float rate\" [ 1e12 ]",
    );
    let edges = [0.40, 0.45, 0.48, 0.51, 0.54, 0.60];
    check(&s, 450.0, &edges, (240, 96), 0.01);
    check(&s, 650.0, &edges, (240, 96), 0.01);
}

#[test]
fn slowing_tracks_connection_equals_the_photon_estimate() {
    // Random walks of 3 MeV electrons: beta falls along every step and the cone narrows.
    let s = scene(
        "LightSource \"cherenkov\" \"point3 from\" [ 0 0 0 ] \"point3 to\" [ 0 0 1 ]
         \"float energy\" [ 3 ] \"integer particles\" [ 6 ] \"string transport\" \"randomwalk\"
         \"float metersperunit\" [ 0.05 ] \"float rate\" [ 1e12 ]",
    );
    assert!(connector(&s).segments().len() > 30);
    let edges = [0.0, 0.3, 0.45, 0.6, 0.8, 1.2];
    // The irradiance of many short steps has many edges: a fine quadrature grid.
    check(&s, 420.0, &edges, (400, 320), 0.01);
}

#[test]
fn the_tree_chooses_every_emitting_segment_with_its_exact_probability() {
    let s = scene(
        "LightSource \"cherenkov\" \"point3 from\" [ 0 0 0 ] \"point3 to\" [ 0 0 1 ]
         \"float energy\" [ 3 ] \"integer particles\" [ 10 ] \"string transport\" \"randomwalk\"
         \"float metersperunit\" [ 0.05 ]",
    );
    let c = connector(&s);
    let n = c.segments().len();
    let w = SampledWavelengths::sample_visible(0.3);
    let mut rng = Pcg32::new(5, 9);
    let mut receivers = 0;
    for _ in 0..40 {
        let p = Vec3::new(
            rng.next_f32() - 0.5,
            rng.next_f32() - 0.5,
            1.5 * rng.next_f32() - 0.2,
        );
        let emitting: Vec<usize> = (0..n)
            .filter(|&i| (0..4).any(|k| c.connect(i, p, w.lambda[k] as f64).is_some()))
            .collect();
        let pmfs: Vec<f32> = (0..n).map(|i| c.pmf(p, &w, i)).collect();
        for &i in &emitting {
            assert!(pmfs[i] > 0.0, "segment {i} emits toward {p} but has pmf 0");
        }
        for (i, &q) in pmfs.iter().enumerate() {
            if q > 0.0 {
                assert!(
                    emitting.contains(&i),
                    "segment {i} has pmf {q} but emits nothing"
                );
            }
        }
        let total: f64 = pmfs.iter().map(|&q| q as f64).sum();
        assert!(total <= 1.0 + 1e-4, "{total}");
        // Sampling gives the probability the pmf says, for the segment it chose.
        for _ in 0..20 {
            let u = Vec2::new(rng.next_f32(), rng.next_f32());
            if let Some(cs) = c.sample(p, &w, u) {
                let want = pmfs[cs.segment as usize];
                assert!((cs.pmf - want).abs() <= 1e-4 * want, "{} {want}", cs.pmf);
            }
        }
        receivers += (!emitting.is_empty()) as u32;
    }
    assert!(receivers > 10, "{receivers}");
}
