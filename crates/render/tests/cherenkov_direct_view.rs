//! The camera sees Cherenkov tracks directly (docs/cherenkov-light.md, "The direct view"): light
//! traced from the cones to the pinhole, splatted into the image.
//!
//! - One straight track seen by a camera inside dispersive water: every wavelength's light lies
//!   within one pixel of the point where the angle between the track and the direction to the
//!   camera is theta(lambda), blue further along the track than red; the whole image's luminance
//!   times the pixels' solid angles is the closed-form irradiance N'/(2 pi rho sin theta) from the
//!   Frank-Tamm yield, within 2 %; the path tracer and SPPM render the same image; the image does
//!   not depend on the thread count and is black with `cherenkov_direct` off.
//! - The same track seen from the air above a flat water surface: the image's luminance times
//!   solid angle equals the irradiance of the track's own cone photons (a stratified (t, phi) grid,
//!   refracted with the renderer's Fresnel and Snell) through a small sphere at the camera, within
//!   2 %, and the light sits where the photons cross the surface toward the camera.

mod common;
use cherenkov_core::math::{DVec3, Vec2, Vec3};
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_film::Image;
use cherenkov_physics::constants::HC_EV_NM;
use cherenkov_physics::{frank_tamm, Particle, RefractiveIndex};
use cherenkov_render::cherenkov::direct_view::{self, Splat, ViewNumbers, ViewStats};
use cherenkov_render::sampler::Sampler;
use cherenkov_render::scene::RenderScene;
use common::*;

const RES: u32 = 64;
const JOULE_PER_EV: f64 = 1.602_176_634e-19;
const RATE: f64 = 1e14;

/// A 2 MeV electron along +z from the origin, 0.3 long, in a water block; the camera in the water at
/// (0.3, 0, 0.5) looking at the emitting point.
const IN_WATER: &str = r#"
Film "rgb" "integer xresolution" [ 64 ] "integer yresolution" [ 64 ]
LookAt 0.3 0 0.5  0 0 0.15  0 1 0
Camera "perspective" "float fov" [ 8 ]
Sampler "independent" "integer pixelsamples" [ 4 ]
WorldBegin
LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ]
    "point3 from" [ 0 0 0 ] "point3 to" [ 0 0 1 ] "float maxlength" [ 0.3 ]
    "integer particles" [ 1 ] "float rate" [ 1e14 ] "string transport" "straight"
AttributeBegin
    Material "dielectric" "spectrum eta" "water"
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 4 5 6 4 6 7 8 9 10 8 10 11 12 13 14 12 14 15 16 17 18 16 18 19 20 21 22 20 22 23 ]
    "point3 P" [ 2 -2 -2 2 2 -2 2 2 2 2 -2 2 -2 -2 -2 -2 -2 2 -2 2 2 -2 2 -2 -2 2 -2 -2 2 2 2 2 2 2 2 -2 -2 -2 -2 2 -2 -2 2 -2 2 -2 -2 2 -2 -2 2 2 -2 2 2 2 2 -2 2 2 -2 -2 -2 -2 2 -2 2 2 -2 2 -2 -2 ]
AttributeEnd
"#;

fn beta() -> f64 {
    Particle::ELECTRON.at_kinetic_energy(2.0).unwrap().beta
}

/// The closed form at the camera: the distance along the track of the point emitting toward `c`
/// at `lambda` (angle between the track and the direction to the camera = theta), and the
/// irradiance there in W m^-2 nm^-1 (one track, RATE per second).
fn expected(c: DVec3, lambda: f64) -> (f64, f64) {
    let n = RefractiveIndex::named("water").unwrap().n(lambda);
    let cos = 1.0 / (beta() * n);
    let sin = (1.0 - cos * cos).sqrt();
    let rho = c.x.hypot(c.y);
    // Bisection on the angle itself (not the closed form the renderer uses).
    let angle = |t: f64| {
        let v = c - DVec3::new(0.0, 0.0, t);
        (v.z / v.length()).acos()
    };
    let (mut lo, mut hi) = (-1.0, c.z);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if angle(mid) < cos.acos() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let per_m = frank_tamm::photons_per_cm_per_nm_at_n(-1.0, beta(), n, lambda) * 100.0;
    let watts = per_m * RATE * HC_EV_NM / lambda * JOULE_PER_EV;
    (
        0.5 * (lo + hi),
        watts / (2.0 * std::f64::consts::PI * rho * sin),
    )
}

/// The splats of one view sample at a single wavelength (all four slots at `lambda`).
fn splats_at(scene: &RenderScene, lambda: f32, k: u64) -> Vec<Splat> {
    let w = SampledWavelengths {
        lambda: [lambda; 4],
        pdf: [1.0; 4],
    };
    let mut sampler = Sampler::for_key(&[9, k]);
    let u = ViewNumbers::draw(&mut sampler);
    let mut out = Vec::new();
    let mut stats = ViewStats::default();
    direct_view::sample_splats(scene, &w, &u, &mut sampler, &mut stats, &mut |s| {
        out.push(s)
    });
    out
}

/// Sum over the image of luminance times each pixel's solid angle: the luminance of the irradiance
/// arriving at the camera (W m^-2 nm^-1 in the renderer's Y units).
fn luminance_times_solid_angle(scene: &RenderScene, img: &Image) -> f64 {
    let mut sum = 0.0;
    for y in 0..img.height {
        for x in 0..img.width {
            let v = lum(img.pixels[(y * img.width + x) as usize]);
            if v != 0.0 {
                let r = scene
                    .camera
                    .generate_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), Vec2::splat(0.5));
                let (_, per_sr) = scene.camera.pinhole_view(r.o + r.d).unwrap();
                sum += v / per_sr as f64;
            }
        }
    }
    sum
}

/// The luminance of an irradiance spectrum E(lambda), by the renderer's own colour conversion over
/// stratified wavelengths.
fn luminance_of(e: impl Fn(f64) -> f64) -> f64 {
    let k = 4096;
    (0..k)
        .map(|i| {
            let w = SampledWavelengths::sample_visible((i as f32 + 0.5) / k as f32);
            let mut l = cherenkov_core::spectrum::SampledSpectrum::zero();
            for j in 0..4 {
                l[j] = e(w.lambda[j] as f64) as f32;
            }
            lum(cherenkov_render::color::to_linear_srgb(l, &w))
        })
        .sum::<f64>()
        / k as f64
}

#[test]
fn a_track_seen_from_inside_the_water_lies_on_its_cherenkov_angle() {
    let scene = build(&scene_from_str(IN_WATER, &repo_root()));
    assert!(direct_view::available(&scene));
    let c = scene.camera.position().as_dvec3();
    // Each wavelength: its one splat within a pixel of the projection of the point at theta(lambda).
    let mut along = Vec::new();
    for lambda in [380.0f32, 450.0, 550.0, 650.0, 800.0] {
        let (t, _) = expected(c, lambda as f64);
        let want = scene.camera.project(Vec3::new(0.0, 0.0, t as f32)).unwrap();
        let s = splats_at(&scene, lambda, 1);
        assert_eq!(s.len(), 4, "{lambda}: {s:?}");
        for p in &s {
            assert!(
                (p.raster - want).length() < 1.0,
                "{lambda}: {:?} {want:?}",
                p.raster
            );
        }
        along.push((t, want));
    }
    // Blue has the larger angle in water, so its point lies further along the track (toward the
    // camera's foot), and so does its image, by several pixels here.
    for pair in along.windows(2) {
        assert!(pair[0].0 > pair[1].0, "{:?}", along);
    }
    let track = (along[0].1 - along[4].1).length();
    assert!(track > 4.0, "380-800 nm span {track} pixels");

    // The rendered image (path tracer): all light on the segment of those points, within one pixel;
    // the blue channel's centroid further along the track than the red's; the absolute irradiance.
    let img = path(&scene, 4, 3, 0);
    let (t_red, _) = expected(c, 830.0);
    let (t_blue, _) = expected(c, 360.0);
    let a = scene
        .camera
        .project(Vec3::new(0.0, 0.0, t_red as f32))
        .unwrap();
    let b = scene
        .camera
        .project(Vec3::new(0.0, 0.0, t_blue as f32))
        .unwrap();
    let axis = (b - a).normalize();
    let (mut cb, mut wb, mut cr, mut wr) = (0.0, 0.0, 0.0, 0.0);
    for y in 0..RES {
        for x in 0..RES {
            let p = img.pixels[(y * RES + x) as usize];
            if p == [0.0; 3] {
                continue;
            }
            let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - a;
            let s = q.dot(axis);
            let off = (q - axis * s).length();
            assert!(
                off < 1.5 && s > -1.5 && s < (b - a).length() + 1.5,
                "light at pixel ({x}, {y}) off the segment"
            );
            let (r, bl) = (p[0].max(0.0) as f64, p[2].max(0.0) as f64);
            cr += r * s as f64;
            wr += r;
            cb += bl * s as f64;
            wb += bl;
        }
    }
    let (blue, red) = (cb / wb, cr / wr);
    println!("blue centroid {blue:.2} px, red {red:.2} px along the track's image");
    assert!(blue > red + 1.0, "blue {blue} red {red}");
    let got = luminance_times_solid_angle(&scene, &img);
    let want = luminance_of(|l| expected(c, l).1);
    println!("luminance x solid angle: image {got:.6e}, closed form {want:.6e}");
    assert!((got / want - 1.0).abs() < 0.02, "{got} {want}");

    // SPPM renders the same image (nothing else is visible here), bit for bit across threads.
    let s = sppm_settings(4, 1000, 0.01, 3, 0);
    let one = with_threads(1, || sppm(&scene, &s));
    let two = with_threads(2, || sppm(&scene, &s));
    assert_eq!(bits(&one), bits(&two));
    let got_sppm = luminance_times_solid_angle(&scene, &one);
    assert!((got_sppm / want - 1.0).abs() < 0.02, "{got_sppm} {want}");
    // Off: black.
    let off = sppm(
        &scene,
        &cherenkov_render::integrator::sppm::SppmSettings {
            cherenkov_direct: false,
            ..s
        },
    );
    assert!(off.pixels.iter().all(|p| *p == [0.0; 3]));
}

/// The track of the air test, in water of constant index N_WATER below the surface z = 0.
const N_WATER: f64 = 1.33;
const START: [f64; 3] = [-0.3, 0.0, -0.7];
const LENGTH: f64 = 0.5;

fn track_dir() -> DVec3 {
    DVec3::new(1.0, 0.15, 0.8).normalize()
}

/// A scene with that track in a water block whose top face is z = 0, the camera in the air at `c`
/// looking at `target`.
fn above_water(c: DVec3, target: DVec3) -> String {
    let to = DVec3::from(START) + track_dir();
    format!(
        r#"
Film "rgb" "integer xresolution" [ 64 ] "integer yresolution" [ 64 ]
LookAt {} {} {}  {} {} {}  0 1 0
Camera "perspective" "float fov" [ 10 ]
WorldBegin
LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ]
    "point3 from" [ {} {} {} ] "point3 to" [ {} {} {} ] "float maxlength" [ {LENGTH} ]
    "integer particles" [ 1 ] "float rate" [ 1e14 ] "string transport" "straight"
AttributeBegin
    Material "dielectric" "float eta" [ {N_WATER} ]
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 4 5 6 4 6 7 8 9 10 8 10 11 12 13 14 12 14 15 16 17 18 16 18 19 20 21 22 20 22 23 ]
    "point3 P" [ 3 -3 -3 3 3 -3 3 3 0 3 -3 0 -3 -3 -3 -3 -3 0 -3 3 0 -3 3 -3 -3 3 -3 -3 3 0 3 3 0 3 3 -3 -3 -3 -3 3 -3 -3 3 -3 0 -3 -3 0 -3 -3 0 3 -3 0 3 3 0 -3 3 0 -3 -3 -3 -3 3 -3 3 3 -3 3 -3 -3 ]
AttributeEnd
"#,
        c.x, c.y, c.z, target.x, target.y, target.z, START[0], START[1], START[2], to.x, to.y, to.z
    )
}

/// Cone photons of the track at `lambda` on a stratified nt x nphi grid of (t, phi), refracted at
/// z = 0 with the renderer's Snell and Fresnel: (the photons per nm per m^2 through a sphere of
/// radius `eps` around `c` divided by its cross-section, i.e. the sum over arriving directions of
/// the irradiance normal to them; the mean point where those photons cross the surface).
fn photons_at(c: DVec3, lambda: f64, eps: f64, nt: usize, nphi: usize) -> (f64, DVec3) {
    use cherenkov_shading::bxdf::fresnel::{fr_dielectric, refract};
    let a = DVec3::from(START);
    let d = track_dir();
    let cos = frank_tamm::cos_theta(beta(), N_WATER).unwrap();
    let sin = (1.0 - cos * cos).sqrt();
    let b1 = d.cross(DVec3::Y).normalize();
    let b2 = d.cross(b1);
    let per_m = frank_tamm::photons_per_cm_per_nm_at_n(-1.0, beta(), N_WATER, lambda) * 100.0;
    let weight = per_m * LENGTH / (nt * nphi) as f64;
    let eta = (1.0 / N_WATER) as f32;
    let mut rng = cherenkov_core::rng::Pcg32::new(5, 1);
    let (mut sum, mut crossing, mut hits) = (0.0, DVec3::ZERO, 0.0);
    for i in 0..nt {
        for j in 0..nphi {
            let t = (i as f64 + rng.next_f64()) / nt as f64 * LENGTH;
            let phi = (j as f64 + rng.next_f64()) / nphi as f64 * std::f64::consts::TAU;
            let x = a + t * d;
            let w = cos * d + sin * (phi.cos() * b1 + phi.sin() * b2);
            if !(w.z > 0.0) {
                continue;
            }
            let y = x + (-x.z / w.z) * w;
            let Some((wt, _)) = refract((-w).as_vec3(), Vec3::new(0.0, 0.0, -1.0), eta) else {
                continue;
            };
            let wt = wt.as_dvec3().normalize();
            // Closest approach of the refracted ray to c.
            let s = (c - y).dot(wt);
            if s > 0.0 && (y + s * wt - c).length() < eps {
                let tr = 1.0 - fr_dielectric(w.z as f32, eta) as f64;
                sum += weight * tr;
                crossing += y * tr;
                hits += tr;
            }
        }
    }
    (
        sum / (std::f64::consts::PI * eps * eps),
        crossing / hits.max(1e-300),
    )
}

#[test]
fn a_track_seen_through_a_flat_water_surface_matches_its_photons() {
    // The camera on the refracted ray of the cone photon (t, phi) = (0.25, the first azimuth whose
    // photon leaves the water well below the critical angle), 0.4 above the surface.
    let a = DVec3::from(START);
    let d = track_dir();
    let cos = frank_tamm::cos_theta(beta(), N_WATER).unwrap();
    let sin = (1.0 - cos * cos).sqrt();
    let b1 = d.cross(DVec3::Y).normalize();
    let b2 = d.cross(b1);
    let phi = (0..64)
        .map(|k| k as f64 / 64.0 * std::f64::consts::TAU)
        .find(|&phi| (cos * d + sin * (phi.cos() * b1 + phi.sin() * b2)).z > 0.85)
        .expect("an azimuth leaving the water");
    let x = a + 0.25 * d;
    let w = cos * d + sin * (phi.cos() * b1 + phi.sin() * b2);
    let y = x + (-x.z / w.z) * w;
    let (wt, _) = cherenkov_shading::bxdf::fresnel::refract(
        (-w).as_vec3(),
        Vec3::new(0.0, 0.0, -1.0),
        (1.0 / N_WATER) as f32,
    )
    .unwrap();
    let wt = wt.as_dvec3().normalize();
    let c = y + (0.4 / wt.z) * wt;
    let scene = build(&scene_from_str(&above_water(c, y), &repo_root()));

    // Photons through a sphere of radius 0.015 around the camera, at 450 nm; with a constant index
    // the spectrum is N'(lambda) h c / lambda times the same geometry and Fresnel factor.
    let (photons_450, crossing) = photons_at(c, 450.0, 0.015, 2000, 2000);
    let power = |l: f64| {
        let per = frank_tamm::photons_per_cm_per_nm_at_n(-1.0, beta(), N_WATER, l)
            / frank_tamm::photons_per_cm_per_nm_at_n(-1.0, beta(), N_WATER, 450.0);
        photons_450 * per * RATE * HC_EV_NM / l * JOULE_PER_EV
    };
    let want = luminance_of(power);

    // The direct view through the surface (the straight legs are blocked by it): the path tracer's
    // image is that light alone.
    let img = path(&scene, 16, 3, 0);
    let got = luminance_times_solid_angle(&scene, &img);
    println!("through the surface: luminance x solid angle, image {got:.6e}, photons {want:.6e}");
    assert!(
        want > 0.0 && (got / want - 1.0).abs() < 0.02,
        "{got} {want}"
    );
    // Where: the image's light sits where the photons cross the surface toward the camera.
    let (mut m, mut sum) = (Vec2::ZERO, 0.0);
    for yy in 0..RES {
        for xx in 0..RES {
            let v = lum(img.pixels[(yy * RES + xx) as usize]).max(0.0);
            m += Vec2::new(xx as f32 + 0.5, yy as f32 + 0.5) * v as f32;
            sum += v;
        }
    }
    let centroid = m / sum as f32;
    let at = scene.camera.project(crossing.as_vec3()).unwrap();
    println!("image centroid {centroid:?}, photons' crossing seen at {at:?}");
    assert!((centroid - at).length() < 1.0, "{centroid:?} {at:?}");
}

#[test]
fn the_direct_view_is_attenuated_by_the_water_it_crosses_and_merges_exactly() {
    // The in-water scene filled with an absorbing medium (sigma_a = 2 per unit, no scattering): the
    // light at the camera is the closed form times exp(-2 r(lambda)), r the distance to the
    // emitting point.
    let text = IN_WATER
        .replace(
            "WorldBegin",
            "MakeNamedMedium \"absorb\" \"string type\" \"homogeneous\" \"spectrum sigma_a\" [ 360 2 830 2 ] \"spectrum sigma_s\" [ 360 0 830 0 ]\nWorldBegin",
        )
        .replace("LookAt", "MediumInterface \"\" \"absorb\"\nLookAt")
        .replace(
            "    Material \"dielectric\"",
            "    MediumInterface \"absorb\" \"absorb\"\n    Material \"dielectric\"",
        );
    let scene = build(&scene_from_str(&text, &repo_root()));
    assert!(scene.has_media());
    let c = scene.camera.position().as_dvec3();
    let want = luminance_of(|l| {
        let (t, e) = expected(c, l);
        e * (-2.0 * (c - DVec3::new(0.0, 0.0, t)).length()).exp()
    });
    let img = path(&scene, 4, 3, 0);
    let got = luminance_times_solid_angle(&scene, &img);
    println!("absorbing water: image {got:.6e}, closed form x transmittance {want:.6e}");
    assert!((got / want - 1.0).abs() < 0.02, "{got} {want}");
    let s = sppm_settings(4, 1000, 0.01, 3, 0);
    let whole = sppm(&scene, &s);
    assert!((luminance_times_solid_angle(&scene, &whole) / want - 1.0).abs() < 0.02);

    // Iterations 0..2 and 2..4 rendered apart and merged are the bits of 0..4 (no medium here).
    let scene = build(&scene_from_str(IN_WATER, &repo_root()));
    let s = sppm_settings(4, 1000, 0.01, 3, 0);
    let run = |r: std::ops::Range<u32>| {
        let mut film = cherenkov_film::Film::new(&scene.film);
        cherenkov_render::integrator::sppm::render_sppm(&scene, &s, r, &mut film, &|_| {}, &|| {
            false
        });
        film
    };
    let mut first = run(0..2);
    first.merge(&run(2..4));
    assert_eq!(bits(&first.image(0.0)), bits(&run(0..4).image(0.0)));
}

#[test]
fn the_general_solvers_reduce_to_the_closed_forms_for_a_fixed_axis() {
    use cherenkov_render::cherenkov::connection::{connect_segment, EmittingSegment};
    use cherenkov_render::cherenkov::refracted::{connect_refracted, Plane};
    use cherenkov_render::cherenkov::slowing::Scatter;
    let seg = |b0: f64, b1: f64| EmittingSegment {
        start: Vec3::new(-0.3, 0.0, -0.7),
        dir: Vec3::new(1.0, 0.15, 0.8).normalize(),
        length: 0.5,
        medium: 0,
        charge_e: -1.0,
        beta_start: b0,
        beta_end: b1,
        scatter: Scatter::NONE,
    };
    // Straight and slowing segments, receivers in the water: the root scan with E from h' against
    // the closed form and the slowing root of connection.rs.
    let mut checked = 0;
    for s in [seg(0.99, 0.99), seg(0.97, 0.8)] {
        let d = s.dir.as_dvec3();
        let perp = s.dir.cross(Vec3::X).normalize();
        for (t, rho) in [(0.1f64, 0.05f64), (0.25, 0.2), (0.4, 0.1)] {
            let beta = s.beta_start + (s.beta_end - s.beta_start) * t / 0.5;
            let cos = 1.0 / (beta * 1.33);
            let cot = cos / (1.0 - cos * cos).sqrt();
            let p = s.start + s.dir * (t + rho * cot) as f32 + perp * rho as f32;
            let exact = connect_segment(&s, 1.33, 450.0, 1.0, p);
            let (pts, n) = direct_view::connect_axis(&s, |_| d, false, (1.33, 450.0, 1.0), p);
            match exact {
                Some(c) => {
                    assert_eq!(n, 1, "{p:?}");
                    assert!((pts[0].t - c.t).abs() < 1e-7);
                    assert!(
                        (pts[0].photons / c.photons - 1.0).abs() < 1e-5,
                        "{} {}",
                        pts[0].photons,
                        c.photons
                    );
                    checked += 1;
                }
                None => assert_eq!(n, 0),
            }
        }
    }
    assert!(checked >= 4, "{checked}");
    // Through the flat surface z = 0 to receivers in the air: against refracted.rs.
    let plane = Plane {
        point: DVec3::ZERO,
        normal: DVec3::Z,
    };
    let s = seg(0.99, 0.99);
    let d = s.dir.as_dvec3();
    let mut found = 0;
    for i in 0..8 {
        for j in 0..8 {
            let p = DVec3::new(-0.5 + 0.25 * i as f64, -0.6 + 0.2 * j as f64, 0.3);
            let want = connect_refracted(&s, 1.33, 1.0, 450.0, 1.0, &plane, p);
            let (pts, n, failed) =
                direct_view::connect_refracted_axis(&s, |_| d, (1.33, 1.0, 450.0, 1.0), &plane, p);
            assert!(!failed && !want.failed);
            assert_eq!(n, want.count.min(2), "{p:?}");
            for (got, exact) in pts[..n].iter().zip(&want.points) {
                assert!(
                    (got.t - exact.t).abs() < 1e-6,
                    "{p:?} {} {}",
                    got.t,
                    exact.t
                );
                let rel = got.photons / exact.photons - 1.0;
                assert!(rel.abs() < 1e-4, "{p:?}: {rel}");
                found += 1;
            }
        }
    }
    assert!(found >= 8, "{found}");
}
