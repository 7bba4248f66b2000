//! The connection through one planar interface (docs/cherenkov-light.md, "Through one planar
//! interface") against photons: cone photons emitted along a track in water, refracted through the
//! flat water surface with the renderer's Fresnel transmittance and Snell refraction
//! (`cherenkov_shading::bxdf::fresnel`), histogrammed on small patches in the air above. The
//! connection's irradiance, averaged over each patch, must match within 1 %.

use cherenkov_core::math::{DVec3, Vec3};
use cherenkov_physics::frank_tamm;
use cherenkov_render::cherenkov::connection::EmittingSegment;
use cherenkov_render::cherenkov::refracted::{connect_refracted, Plane};
use cherenkov_shading::bxdf::fresnel::{fr_dielectric, refract};

const N_AIR: f64 = 1.0;
const LAMBDA: f64 = 450.0;

fn segment() -> EmittingSegment {
    // Tilted upward so that much of the cone escapes the surface below the critical angle.
    let dir = Vec3::new(1.0, 0.15, 0.8).normalize();
    EmittingSegment {
        start: Vec3::new(-0.3, 0.0, -0.7),
        dir,
        length: 0.5,
        medium: 0,
        charge_e: -1.0,
        beta_start: 0.99,
        beta_end: 0.99,
        scatter: cherenkov_render::cherenkov::slowing::Scatter::NONE,
    }
}

fn plane() -> Plane {
    Plane {
        point: DVec3::new(0.0, 0.0, 0.0),
        normal: DVec3::Z,
    }
}

/// The receiver at height `z` above the surface on the refracted ray of the cone photon (t, phi).
fn receiver(seg: &EmittingSegment, n2: f64, t: f64, phi: f64, z: f64) -> DVec3 {
    let d = seg.dir.as_dvec3();
    let cos = frank_tamm::cos_theta(seg.beta_start, n2).unwrap();
    let sin = (1.0 - cos * cos).sqrt();
    let b1 = d.cross(DVec3::Y).normalize();
    let b2 = d.cross(b1);
    let x = seg.start.as_dvec3() + t * d;
    let w = cos * d + sin * (phi.cos() * b1 + phi.sin() * b2);
    assert!(w.z > 0.0);
    let y = x + (-x.z / w.z) * w;
    let (wt, _) = refract(
        (-w).as_vec3(),
        Vec3::new(0.0, 0.0, -1.0),
        (N_AIR / n2) as f32,
    )
    .unwrap();
    let wt = wt.as_dvec3().normalize();
    y + (z / wt.z) * wt
}

/// The irradiance on the horizontal square of side `h` centred at `p` (z = p.z), by photons: a
/// stratified grid of `nt` x `nphi` cone photons, each refracted with weight T.
fn photon_patch(seg: &EmittingSegment, n2: f64, p: DVec3, h: f64, nt: usize, nphi: usize) -> f64 {
    let a = seg.start.as_dvec3();
    let d = seg.dir.as_dvec3();
    let len = seg.length as f64;
    let cos = frank_tamm::cos_theta(seg.beta_start, n2).unwrap();
    let sin = (1.0 - cos * cos).sqrt();
    let b1 = d.cross(DVec3::Y).normalize();
    let b2 = d.cross(b1);
    let per_unit = frank_tamm::photons_per_cm_per_nm_at_n(seg.charge_e, seg.beta_start, n2, LAMBDA);
    let weight = per_unit * len / (nt * nphi) as f64;
    let mut rng = cherenkov_core::rng::Pcg32::new(7, 3);
    let mut sum = 0.0;
    for i in 0..nt {
        for j in 0..nphi {
            let t = (i as f64 + rng.next_f64()) / nt as f64 * len;
            let phi = (j as f64 + rng.next_f64()) / nphi as f64 * std::f64::consts::TAU;
            let x = a + t * d;
            let w = cos * d + sin * (phi.cos() * b1 + phi.sin() * b2);
            if !(w.z > 0.0) {
                continue;
            }
            let y = x + (-x.z / w.z) * w;
            // The renderer's convention: wi points away from the surface on the incident side.
            let wi = (-w).as_vec3();
            let Some((wt, _)) = refract(wi, Vec3::new(0.0, 0.0, -1.0), (N_AIR / n2) as f32) else {
                continue;
            };
            let wt = wt.as_dvec3().normalize();
            let tr = 1.0 - fr_dielectric(w.z as f32, (N_AIR / n2) as f32) as f64;
            if !(wt.z > 0.0) {
                continue;
            }
            let q = y + ((p.z - y.z) / wt.z) * wt;
            if (q.x - p.x).abs() < 0.5 * h && (q.y - p.y).abs() < 0.5 * h {
                sum += weight * tr;
            }
        }
    }
    sum / (h * h)
}

/// The connection's irradiance on the same horizontal patch: E (normal to the ray) times the
/// arriving direction's z, summed over the emitting points, averaged over a k x k grid.
fn connection_patch(seg: &EmittingSegment, n2: f64, p: DVec3, h: f64, k: usize) -> (f64, bool) {
    let mut sum = 0.0;
    let mut failed = false;
    for i in 0..k {
        for j in 0..k {
            let q = p + DVec3::new(
                ((i as f64 + 0.5) / k as f64 - 0.5) * h,
                ((j as f64 + 0.5) / k as f64 - 0.5) * h,
                0.0,
            );
            let r = connect_refracted(seg, n2, N_AIR, LAMBDA, 1.0, &plane(), q);
            failed |= r.failed;
            for pt in &r.points[..r.count] {
                sum += pt.photons * pt.arriving.z;
            }
        }
    }
    (sum / (k * k) as f64, failed)
}

#[test]
fn refracted_connection_solves_snell_and_the_cone() {
    let seg = segment();
    let n2 = 1.33;
    let cos = 1.0 / (0.99 * n2);
    let mut found = 0;
    for (t, phi, z) in [(0.1, 0.3, 0.3), (0.25, -0.5, 0.5), (0.4, 0.9, 0.05)] {
        let p = receiver(&seg, n2, t, phi, z);
        let r = connect_refracted(&seg, n2, N_AIR, LAMBDA, 1.0, &plane(), p);
        assert!(!r.failed);
        assert!(
            r.points[..r.count].iter().any(|pt| (pt.t - t).abs() < 1e-7),
            "t {t}: {:?}",
            &r.points[..r.count]
        );
        for pt in &r.points[..r.count] {
            let w2 = (pt.on_plane - pt.emit).normalize();
            let c = w2.dot(seg.dir.as_dvec3().normalize()) - cos;
            assert!(c.abs() < 1e-9, "{c}");
            assert!(pt.on_plane.z.abs() < 1e-12);
            // Snell: n2 sin(theta2) = n1 sin(theta1).
            let s2 = (1.0 - w2.z * w2.z).sqrt();
            let s1 = (1.0 - pt.arriving.z * pt.arriving.z).sqrt();
            assert!((n2 * s2 - N_AIR * s1).abs() < 1e-9, "{s2} {s1}");
            // The tangential directions agree (plane of incidence).
            let tw2 = DVec3::new(w2.x, w2.y, 0.0).normalize();
            let tw1 = DVec3::new(pt.arriving.x, pt.arriving.y, 0.0).normalize();
            assert!(tw2.dot(tw1) > 1.0 - 1e-9);
            assert!(pt.transmittance > 0.0 && pt.transmittance < 1.0);
            found += 1;
        }
    }
    assert!(found >= 3, "{found}");
    // A receiver below the surface (same side as the track) or on it gets nothing.
    let below = connect_refracted(
        &seg,
        n2,
        N_AIR,
        LAMBDA,
        1.0,
        &plane(),
        DVec3::new(0.3, 0.1, 0.0),
    );
    assert_eq!(below.count, 0);
}

#[test]
fn refracted_connection_matches_refracted_photons() {
    let seg = segment();
    let h = 0.04;
    for (n2, t, phi, z) in [
        (1.33, 0.1, 0.3, 0.3),
        (1.33, 0.25, -0.5, 0.5),
        (1.345, 0.4, 0.9, 0.15),
    ] {
        let p = receiver(&seg, n2, t, phi, z);
        let (conn, failed) = connection_patch(&seg, n2, p, h, 8);
        assert!(!failed);
        assert!(conn > 0.0, "no connection at {p:?}");
        let photons = photon_patch(&seg, n2, p, h, 3000, 3000);
        let rel = (conn - photons).abs() / photons;
        eprintln!("n2 {n2} p {p:?}: connection {conn:.6e} photons {photons:.6e} rel {rel:.2e}");
        assert!(
            rel < 0.01,
            "n2 {n2} p {p:?}: connection {conn} photons {photons}"
        );
    }
}

#[test]
fn no_root_fails_on_a_grid_of_receivers() {
    // The track, and one that crosses the surface (only its part below emits into the air).
    let crossing = EmittingSegment {
        length: 1.5,
        ..segment()
    };
    for seg in [segment(), crossing] {
        let (mut connected, mut multiple, mut failed) = (0, 0, 0);
        let k = 60;
        for i in 0..k {
            for j in 0..k {
                let p = DVec3::new(
                    -1.0 + 3.0 * (i as f64 + 0.5) / k as f64,
                    -1.5 + 3.0 * (j as f64 + 0.5) / k as f64,
                    0.02 + 0.6 * ((i * 7 + j * 3) % 11) as f64 / 10.0,
                );
                let r = connect_refracted(&seg, 1.33, N_AIR, LAMBDA, 1.0, &plane(), p);
                failed += r.failed as usize;
                connected += (r.count > 0) as usize;
                multiple += (r.count > 1) as usize;
                for pt in &r.points[..r.count] {
                    assert!(pt.emit.z < 0.0 && pt.photons > 0.0);
                }
            }
        }
        eprintln!(
            "length {}: {connected} of {} receivers connect, {multiple} with several points, {failed} failed",
            seg.length,
            k * k
        );
        assert_eq!(failed, 0);
        assert!(connected > k * k / 20, "{connected}");
    }
}

#[test]
fn index_matched_interface_gives_the_straight_connection() {
    // n1 = n2: no refraction, no reflection; the Jacobian must reduce to N' / (2 pi rho sin theta).
    let seg = segment();
    let n = 1.33;
    let mut checked = 0;
    for p in [
        DVec3::new(0.1, 0.2, 0.3),
        DVec3::new(0.5, -0.3, 0.1),
        DVec3::new(0.3, 0.6, 0.6),
    ] {
        let r = connect_refracted(&seg, n, n, LAMBDA, 1.0, &plane(), p);
        let straight = cherenkov_render::cherenkov::connection::connect_segment(
            &seg,
            n,
            LAMBDA,
            1.0,
            p.as_vec3(),
        );
        match straight {
            Some(c) if c.point.z < 0.0 => {
                assert_eq!(r.count, 1, "{p:?}");
                let pt = r.points[0];
                assert!((pt.t - c.t).abs() < 1e-5, "{} {}", pt.t, c.t);
                assert!((pt.transmittance - 1.0).abs() < 1e-12);
                let rel = (pt.photons - c.photons).abs() / c.photons;
                assert!(
                    rel < 1e-4,
                    "{p:?}: refracted {} straight {}",
                    pt.photons,
                    c.photons
                );
                checked += 1;
            }
            _ => assert_eq!(r.count, 0, "{p:?}"),
        }
    }
    assert!(checked >= 2, "{checked}");
}
