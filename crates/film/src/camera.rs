//! Perspective (pinhole or thin lens) and orthographic cameras with pbrt's conventions.
//!
//! ```text
//! Transform [ 1 -0 -0 -0  -0 1 -0 -0  -0 -0 -1 -0  -0 -1 6.8 1 ]
//! Camera "perspective" "float fov" [ 19.5 ] "float lensradius" [ 0.05 ] "float focaldistance" [ 6.8 ]
//! ```
//!
//! Camera space is pbrt's: +z forward, +y up, +x to the right of the image (left-handed). The screen
//! window defaults to x in [-aspect, aspect], y in [-1, 1] for wide images (x in [-1, 1],
//! y in [-1/aspect, 1/aspect] otherwise), so the field of view spans the shorter axis. Raster space has
//! x to the right and y down, pixel (i, j) covering [i, i+1) x [j, j+1); raster (0, 0) is the screen
//! window's (xmin, ymax) corner. This is pbrt-v3's `ScreenToRaster` and pbrt-v4's `CameraBase`, so
//! rays land on the same pixels as pbrt's reference images.

use cherenkov_core::math::{Mat3, Vec2, Vec3};
use cherenkov_core::ray::Ray;
use cherenkov_core::sampling::sample_disk_concentric;
use cherenkov_scene::description::{CameraDesc, CameraKind, FilmDesc};

/// Projection of a built camera.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Projection {
    /// Rays from the lens centre through the image plane at z = 1.
    Perspective,
    /// Parallel rays along +z from the image plane at z = 0.
    Orthographic,
}

/// A camera ready to generate rays in world space.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    projection: Projection,
    /// Camera-space point (on z = 1 for perspective, z = 0 for orthographic) of raster (0, 0).
    raster_origin: Vec2,
    /// Camera-space step per raster pixel in x and y (y step is negative: raster y runs down).
    raster_step: Vec2,
    /// Rotation and scale part of camera-to-world.
    to_world: Mat3,
    /// Its inverse.
    to_camera: Mat3,
    /// Full image resolution in pixels.
    resolution: Vec2,
    /// World position of the camera-space origin.
    origin: Vec3,
    lens_radius: f32,
    focal_distance: f32,
}

impl Camera {
    /// Builds the camera of a scene: its projection, transform and lens, with the film's resolution
    /// and the (given or default) screen window.
    pub fn from_scene(camera: &CameraDesc, film: &FilmDesc) -> Result<Camera, String> {
        let (xres, yres) = (film.x_resolution, film.y_resolution);
        if xres == 0 || yres == 0 {
            return Err(format!("film resolution {xres}x{yres} has no pixels"));
        }
        let window = match camera.screen_window {
            Some(w) => w.map(f64::from),
            None => default_screen_window(xres, yres),
        };
        let [xmin, xmax, ymin, ymax] = window;
        if !window.iter().all(|v| v.is_finite()) || xmax == xmin || ymax == ymin {
            return Err(format!("degenerate screen window {window:?}"));
        }
        // Scale from screen space to camera space on the image plane.
        let (projection, scale) = match camera.kind {
            CameraKind::Perspective { fov } => {
                if !(fov > 0.0 && fov < 180.0) {
                    return Err(format!(
                        "perspective fov {fov} must lie strictly between 0 and 180 degrees"
                    ));
                }
                let half = (f64::from(fov) * 0.5).to_radians();
                (Projection::Perspective, half.tan())
            }
            CameraKind::Orthographic => (Projection::Orthographic, 1.0),
        };
        let lens_radius = camera.lens_radius;
        let focal_distance = camera.focal_distance;
        if !(lens_radius.is_finite() && lens_radius >= 0.0) {
            return Err(format!("lens radius {lens_radius} must be >= 0"));
        }
        if lens_radius > 0.0 && !(focal_distance.is_finite() && focal_distance > 0.0) {
            return Err(format!("focal distance {focal_distance} must be > 0"));
        }
        let m = &camera.transform.m;
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err("camera transform has non-finite entries".to_string());
        }
        let to_world = Mat3::from_cols(
            Vec3::new(m[0][0] as f32, m[1][0] as f32, m[2][0] as f32),
            Vec3::new(m[0][1] as f32, m[1][1] as f32, m[2][1] as f32),
            Vec3::new(m[0][2] as f32, m[1][2] as f32, m[2][2] as f32),
        );
        if to_world.determinant() == 0.0 {
            return Err("camera transform is singular".to_string());
        }
        let origin = Vec3::new(m[0][3] as f32, m[1][3] as f32, m[2][3] as f32);
        let raster_origin = Vec2::new((xmin * scale) as f32, (ymax * scale) as f32);
        let raster_step = Vec2::new(
            ((xmax - xmin) * scale / f64::from(xres)) as f32,
            ((ymin - ymax) * scale / f64::from(yres)) as f32,
        );
        Ok(Camera {
            projection,
            raster_origin,
            raster_step,
            to_world,
            to_camera: to_world.inverse(),
            resolution: Vec2::new(xres as f32, yres as f32),
            origin,
            lens_radius,
            focal_distance,
        })
    }

    /// The world-space ray through continuous raster point `p_raster`, leaving the lens at the point
    /// that `u_lens` (in [0,1)^2) maps to; its direction has unit length.
    #[inline]
    pub fn generate_ray(&self, p_raster: Vec2, u_lens: Vec2) -> Ray {
        let p = self.raster_origin + self.raster_step * p_raster;
        let (mut o, mut d) = match self.projection {
            Projection::Perspective => (Vec3::ZERO, Vec3::new(p.x, p.y, 1.0).normalize()),
            Projection::Orthographic => (Vec3::new(p.x, p.y, 0.0), Vec3::Z),
        };
        if self.lens_radius > 0.0 {
            let lens = sample_disk_concentric(u_lens) * self.lens_radius;
            let focus = o + d * (self.focal_distance / d.z);
            // The ray leaves the lens point itself, for the orthographic camera too (pbrt-v3 and v4
            // both drop the film point's offset there; we keep their images).
            o = Vec3::new(lens.x, lens.y, 0.0);
            d = (focus - o).normalize();
        }
        Ray::new(
            self.to_world * o + self.origin,
            (self.to_world * d).normalize(),
        )
    }

    /// World position of the camera (the centre of its lens).
    pub fn position(&self) -> Vec3 {
        self.origin
    }

    /// The raster position a world point is seen at through the lens centre, if it lies in front of
    /// the camera and inside the image (for splatting light-path contributions).
    pub fn project(&self, p_world: Vec3) -> Option<Vec2> {
        let p = self.to_camera * (p_world - self.origin);
        let on_plane = match self.projection {
            Projection::Perspective => {
                if p.z <= 0.0 || !p.z.is_finite() {
                    return None;
                }
                Vec2::new(p.x / p.z, p.y / p.z)
            }
            Projection::Orthographic => Vec2::new(p.x, p.y),
        };
        let raster = (on_plane - self.raster_origin) / self.raster_step;
        let inside = raster.x >= 0.0
            && raster.y >= 0.0
            && raster.x < self.resolution.x
            && raster.y < self.resolution.y;
        inside.then_some(raster)
    }

    /// True for a perspective camera without a lens (a pinhole: [`Camera::pinhole_view`] applies).
    pub fn is_pinhole(&self) -> bool {
        self.projection == Projection::Perspective && self.lens_radius == 0.0
    }

    /// For a pinhole perspective camera (lens radius 0), the raster position a world point is seen at
    /// and the raster area per steradian of arriving directions there, dA_raster / d(omega): a delta
    /// light of irradiance E (normal to the ray) arriving at the pinhole from that point is a pixel
    /// value E * dA_raster / d(omega) for a box pixel of unit raster area (pbrt-v4's pinhole We, with
    /// its cos^4 and the receiver's cos folded into this Jacobian: it is 1 / (A cos^3) for a camera
    /// without scale, A the pixel's area on the plane z = 1). `None` for orthographic and thin-lens
    /// cameras, behind the camera and outside the image.
    pub fn pinhole_view(&self, p_world: Vec3) -> Option<(Vec2, f32)> {
        if self.projection != Projection::Perspective || self.lens_radius > 0.0 {
            return None;
        }
        let raster = self.project(p_world)?;
        let p = self.to_camera * (p_world - self.origin);
        // The camera-space point on z = 1 and its world direction, unnormalised.
        let c = Vec3::new(p.x / p.z, p.y / p.z, 1.0);
        let m = (self.to_world * c).length() as f64;
        let det = self.to_world.determinant().abs() as f64;
        let pixel = (self.raster_step.x as f64 * self.raster_step.y as f64).abs();
        let per_sr = m * m * m / (det * pixel);
        (per_sr.is_finite() && per_sr > 0.0).then_some((raster, per_sr as f32))
    }

    /// World direction of the optical axis (camera +z), unit length.
    pub fn forward(&self) -> Vec3 {
        (self.to_world * Vec3::Z).normalize()
    }
}

/// pbrt's default screen window for a resolution: the shorter axis spans [-1, 1].
fn default_screen_window(xres: u32, yres: u32) -> [f64; 4] {
    let aspect = f64::from(xres) / f64::from(yres);
    if aspect > 1.0 {
        [-aspect, aspect, -1.0, 1.0]
    } else {
        [-1.0, 1.0, -1.0 / aspect, 1.0 / aspect]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pinhole_view_is_the_raster_area_per_solid_angle() {
        let film = film(64, 48);
        let mut desc = camera(CameraKind::Perspective { fov: 40.0 });
        // A rotated and scaled camera: the Jacobian must not assume a pure rotation.
        let (c, s) = (0.8f64, 0.6f64);
        desc.transform.m = [
            [2.0 * c, 0.0, 2.0 * s, 0.3],
            [0.0, 2.0, 0.0, -0.2],
            [-2.0 * s, 0.0, 2.0 * c, 1.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let cam = Camera::from_scene(&desc, &film).unwrap();
        for r in [
            Vec2::new(32.0, 24.0),
            Vec2::new(3.5, 40.25),
            Vec2::new(60.0, 2.0),
        ] {
            let ray = cam.generate_ray(r, Vec2::splat(0.5));
            let (at, per_sr) = cam.pinhole_view(ray.o + ray.d * 3.0).unwrap();
            assert!((at - r).length() < 1e-3, "{at:?} {r:?}");
            // Finite differences of the unit ray directions over a small raster square.
            let h = 1e-2;
            let dir = |q: Vec2| cam.generate_ray(q, Vec2::splat(0.5)).d.as_dvec3();
            let dx = (dir(r + Vec2::new(h, 0.0)) - dir(r - Vec2::new(h, 0.0))) / (2.0 * h as f64);
            let dy = (dir(r + Vec2::new(0.0, h)) - dir(r - Vec2::new(0.0, h))) / (2.0 * h as f64);
            let sr_per_raster = dx.cross(dy).length();
            let rel = per_sr as f64 * sr_per_raster - 1.0;
            assert!(rel.abs() < 2e-3, "{r:?}: {rel}");
        }
        let mut lens = desc.clone();
        lens.lens_radius = 0.1;
        lens.focal_distance = 2.0;
        let thin = Camera::from_scene(&lens, &film).unwrap();
        assert!(thin.pinhole_view(Vec3::new(0.3, -0.2, 5.0)).is_none());
    }
    use cherenkov_scene::description::{Loc, Transform};

    /// The inverse of the Cornell box header's `Transform`: camera at (0, 1, 6.8) looking down -z.
    fn cornell_transform() -> Transform {
        Transform {
            m: [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 1.0],
                [0.0, 0.0, -1.0, 6.8],
                [0.0, 0.0, 0.0, 1.0],
            ],
            m_inv: [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, -1.0],
                [0.0, 0.0, -1.0, 6.8],
                [0.0, 0.0, 0.0, 1.0],
            ],
        }
    }

    fn film(x: u32, y: u32) -> FilmDesc {
        FilmDesc {
            x_resolution: x,
            y_resolution: y,
            crop_window: [0.0, 1.0, 0.0, 1.0],
            filename: None,
            time: None,
            loc: Loc::default(),
        }
    }

    fn camera(kind: CameraKind) -> CameraDesc {
        CameraDesc {
            kind,
            transform: cornell_transform(),
            lens_radius: 0.0,
            focal_distance: 1e6,
            screen_window: None,
            loc: Loc::default(),
        }
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).abs().max_element() < 1e-5
    }

    #[test]
    fn cornell_central_and_corner_rays() {
        let cam = Camera::from_scene(
            &camera(CameraKind::Perspective { fov: 19.5 }),
            &film(256, 256),
        )
        .unwrap();
        assert!(close(cam.position(), Vec3::new(0.0, 1.0, 6.8)));
        let centre = cam.generate_ray(Vec2::new(128.0, 128.0), Vec2::splat(0.5));
        assert!(close(centre.o, Vec3::new(0.0, 1.0, 6.8)));
        assert!(close(centre.d, Vec3::new(0.0, 0.0, -1.0)));
        // tan(9.75 deg): the half-extent of the image plane at distance 1.
        let t = 9.75f32.to_radians().tan();
        let corner = |x: f32, y: f32| Vec3::new(x * t, y * t, -1.0).normalize();
        // Raster (0, 0) is the top-left corner: world -x (left) and +y (up).
        let tl = cam.generate_ray(Vec2::new(0.0, 0.0), Vec2::splat(0.5));
        assert!(close(tl.d, corner(-1.0, 1.0)), "{:?}", tl.d);
        let br = cam.generate_ray(Vec2::new(256.0, 256.0), Vec2::splat(0.5));
        assert!(close(br.d, corner(1.0, -1.0)), "{:?}", br.d);
        let tr = cam.generate_ray(Vec2::new(256.0, 0.0), Vec2::splat(0.5));
        assert!(close(tr.d, corner(1.0, 1.0)), "{:?}", tr.d);
        assert!((tr.d.length() - 1.0).abs() < 1e-6);
        assert!(close(cam.forward(), Vec3::new(0.0, 0.0, -1.0)));
        // Projection inverts ray generation.
        let p = Vec2::new(37.25, 201.5);
        let r = cam.generate_ray(p, Vec2::ZERO);
        let back = cam.project(r.at(3.0)).unwrap();
        assert!((back - p).abs().max_element() < 1e-3, "{back:?}");
        assert_eq!(cam.project(Vec3::new(0.0, 1.0, 7.0)), None); // behind
        assert_eq!(cam.project(Vec3::new(5.0, 1.0, 0.0)), None); // outside the image
    }

    #[test]
    fn wide_image_spans_the_fov_vertically() {
        let cam = Camera::from_scene(
            &camera(CameraKind::Perspective { fov: 90.0 }),
            &film(200, 100),
        )
        .unwrap();
        // Top edge centre: 45 degrees up; right edge centre: atan(2) to the right.
        let top = cam.generate_ray(Vec2::new(100.0, 0.0), Vec2::ZERO);
        assert!(close(top.d, Vec3::new(0.0, 1.0, -1.0).normalize()));
        let right = cam.generate_ray(Vec2::new(200.0, 50.0), Vec2::ZERO);
        assert!(close(right.d, Vec3::new(2.0, 0.0, -1.0).normalize()));
        let tall = Camera::from_scene(
            &camera(CameraKind::Perspective { fov: 90.0 }),
            &film(100, 200),
        )
        .unwrap();
        let right = tall.generate_ray(Vec2::new(100.0, 100.0), Vec2::ZERO);
        assert!(close(right.d, Vec3::new(1.0, 0.0, -1.0).normalize()));
        let top = tall.generate_ray(Vec2::new(50.0, 0.0), Vec2::ZERO);
        assert!(close(top.d, Vec3::new(0.0, 2.0, -1.0).normalize()));
    }

    #[test]
    fn thin_lens_rays_meet_on_the_focal_plane() {
        let mut desc = camera(CameraKind::Perspective { fov: 30.0 });
        desc.lens_radius = 0.1;
        desc.focal_distance = 5.0;
        let cam = Camera::from_scene(&desc, &film(64, 64)).unwrap();
        let p = Vec2::new(10.3, 40.7);
        let pin = {
            let mut d = desc.clone();
            d.lens_radius = 0.0;
            Camera::from_scene(&d, &film(64, 64))
                .unwrap()
                .generate_ray(p, Vec2::ZERO)
        };
        // The pinhole ray reaches the focal plane (world z = 6.8 - 5) at t = 5 / |d.z|.
        let focus = pin.at(5.0 / pin.d.z.abs());
        let mut spread = 0.0f32;
        for &(a, b) in &[(0.1, 0.2), (0.9, 0.5), (0.3, 0.8), (0.5, 0.5)] {
            let r = cam.generate_ray(p, Vec2::new(a, b));
            assert!((r.o.z - 6.8).abs() < 1e-5);
            spread = spread.max((r.o - cam.position()).length());
            let hit = r.at((r.o.z - 1.8) / r.d.z.abs());
            assert!(close(hit, focus), "{hit:?} vs {focus:?}");
        }
        assert!(spread > 0.01 && spread <= 0.1 + 1e-6);
    }

    #[test]
    fn orthographic_rays_are_parallel() {
        let cam = Camera::from_scene(&camera(CameraKind::Orthographic), &film(100, 50)).unwrap();
        let a = cam.generate_ray(Vec2::new(0.0, 0.0), Vec2::ZERO);
        let b = cam.generate_ray(Vec2::new(100.0, 50.0), Vec2::ZERO);
        assert!(close(a.d, Vec3::new(0.0, 0.0, -1.0)) && close(b.d, a.d));
        // Screen window x in [-2, 2], y in [-1, 1].
        assert!(close(a.o, Vec3::new(-2.0, 2.0, 6.8)));
        assert!(close(b.o, Vec3::new(2.0, 0.0, 6.8)));
        let p = cam.project(Vec3::new(-1.0, 1.5, -3.0)).unwrap();
        assert!(
            (p - Vec2::new(25.0, 12.5)).abs().max_element() < 1e-4,
            "{p:?}"
        );
    }

    #[test]
    fn orthographic_lens_rays_leave_the_lens_and_meet_at_focus() {
        let mut desc = camera(CameraKind::Orthographic);
        desc.lens_radius = 0.1;
        desc.focal_distance = 5.0;
        let cam = Camera::from_scene(&desc, &film(100, 50)).unwrap();
        // Raster (0, 0) is camera (-2, 1); its focus point is 5 ahead: world (-2, 2, 1.8).
        for &(a, b) in &[(0.1, 0.2), (0.9, 0.5), (0.5, 0.5)] {
            let r = cam.generate_ray(Vec2::ZERO, Vec2::new(a, b));
            assert!((r.o - cam.position()).length() <= 0.1 + 1e-6, "{:?}", r.o);
            let hit = r.at((r.o.z - 1.8) / r.d.z.abs());
            assert!(close(hit, Vec3::new(-2.0, 2.0, 1.8)), "{hit:?}");
        }
    }

    #[test]
    fn screen_window_is_honoured() {
        let mut desc = camera(CameraKind::Orthographic);
        desc.screen_window = Some([0.0, 1.0, 0.0, 1.0]);
        let cam = Camera::from_scene(&desc, &film(10, 10)).unwrap();
        let r = cam.generate_ray(Vec2::new(5.0, 5.0), Vec2::ZERO);
        assert!(close(r.o, Vec3::new(0.5, 1.5, 6.8)));
    }

    #[test]
    fn bad_input_is_an_error() {
        let f = film(16, 16);
        assert!(Camera::from_scene(&camera(CameraKind::Perspective { fov: 0.0 }), &f).is_err());
        assert!(Camera::from_scene(&camera(CameraKind::Perspective { fov: 180.0 }), &f).is_err());
        assert!(
            Camera::from_scene(&camera(CameraKind::Perspective { fov: f32::NAN }), &f).is_err()
        );
        assert!(Camera::from_scene(&camera(CameraKind::Orthographic), &film(0, 4)).is_err());
        let mut d = camera(CameraKind::Orthographic);
        d.screen_window = Some([1.0, 1.0, 0.0, 1.0]);
        assert!(Camera::from_scene(&d, &f).is_err());
        let mut d = camera(CameraKind::Orthographic);
        d.transform.m[0][0] = 0.0;
        assert!(Camera::from_scene(&d, &f).is_err());
    }
}
