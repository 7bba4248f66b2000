//! The path tracer in time (docs/transient.md, "The path tracer in time"): a sample's camera clocks
//! (one per wavelength, so dispersion shows), the camera time at its visible point (the unwarped
//! view), and its timed contributions; and the timed splats of the light seen by the pinhole
//! (the direct view, light tracing), sorted by pixel.

use super::{Clock, TransientSetup};
use cherenkov_core::math::Vec3;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_core::SurfaceHit;

/// One timed contribution of a path-tracer sample: light at one wavelength slot (the estimate, as
/// the path's radiance holds it) and its time (at the sensor, or at the visible point unwarped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrival {
    /// The wavelength slot.
    pub slot: u8,
    /// The contribution at that slot.
    pub value: f32,
    /// Its time, ns.
    pub t_ns: f64,
}

/// A path-tracer sample's clocks and timed contributions. Built once per band of pixels and
/// restarted per sample ([`PathTime::start`]): no allocation per ray.
#[derive(Debug)]
pub struct PathTime<'a> {
    setup: &'a TransientSetup,
    clocks: [Clock; N_WAVELENGTHS],
    /// Camera time at the first vertex with a non-specular lobe, per wavelength.
    visible: Option<[f64; N_WAVELENGTHS]>,
    arrivals: Vec<Arrival>,
}

impl<'a> PathTime<'a> {
    /// Empty clocks for the renders of `setup`.
    pub fn new(setup: &'a TransientSetup) -> Self {
        PathTime {
            setup,
            clocks: [Clock::new(0.0, 550.0); N_WAVELENGTHS],
            visible: None,
            arrivals: Vec::with_capacity(64),
        }
    }

    /// Starts a camera sub-path at the wavelengths `w`: every clock at 0 in the camera's medium.
    pub fn start(&mut self, w: &SampledWavelengths) {
        self.clocks = std::array::from_fn(|k| self.setup.camera_clock(w.lambda[k]));
        self.visible = None;
        self.arrivals.clear();
    }

    /// The setup.
    pub fn setup(&self) -> &TransientSetup {
        self.setup
    }

    /// The camera sub-path advances over a straight leg from `a` to `b`.
    #[inline]
    pub fn leg(&mut self, a: Vec3, b: Vec3) {
        for c in &mut self.clocks {
            c.leg(self.setup, a, b);
        }
    }

    /// The camera sub-path bounces at `hit` from `wo` to `wi` (a transmission through a dielectric
    /// toggles its medium).
    #[inline]
    pub fn bounce(&mut self, hit: &SurfaceHit, wo: Vec3, wi: Vec3) {
        for c in &mut self.clocks {
            c.bounce(self.setup, hit, wo, wi);
        }
    }

    /// The current vertex has a non-specular lobe: the first such one is the visible point of the
    /// unwarped view.
    #[inline]
    pub fn mark_visible(&mut self) {
        if self.visible.is_none() {
            self.visible = Some(std::array::from_fn(|k| self.clocks[k].t));
        }
    }

    /// The time a straight leg from `a` to `b` takes at slot `k` in the medium the camera sub-path
    /// is in, ns (a light's leg to the current vertex).
    #[inline]
    pub fn receiver_leg_ns(&self, k: usize, a: Vec3, b: Vec3) -> f64 {
        self.clocks[k].leg_ns(self.setup, a, b)
    }

    /// Nanoseconds per scene unit in vacuum.
    #[inline]
    pub fn ns_per_unit(&self) -> f64 {
        self.setup.ns_per_unit()
    }

    /// Light `value` at slot `k` reached the current vertex at `light_ns` (its emission time plus
    /// its legs): recorded at that time plus the camera time to the vertex, or unwarped at the time
    /// it passes the visible point (the current vertex before there is one).
    #[inline]
    pub fn arrive(&mut self, k: usize, value: f32, light_ns: f64) {
        if value == 0.0 {
            return;
        }
        let cam = self.clocks[k].t;
        let t_ns = if self.setup.unwarped {
            light_ns + cam - self.visible.map_or(cam, |v| v[k])
        } else {
            light_ns + cam
        };
        self.arrivals.push(Arrival {
            slot: k as u8,
            value,
            t_ns,
        });
    }

    /// [`PathTime::arrive`] at every slot of `l`, all at `light_ns`.
    #[inline]
    pub fn arrive_all(&mut self, l: SampledSpectrum, light_ns: f64) {
        for k in 0..N_WAVELENGTHS {
            self.arrive(k, l[k], light_ns);
        }
    }

    /// Drops the sample's contributions (its estimate was discarded).
    pub fn discard(&mut self) {
        self.arrivals.clear();
    }

    /// The sample's contributions, in the order they were found.
    pub fn arrivals(&self) -> &[Arrival] {
        &self.arrivals
    }
}

/// A timed splat of the light a pinhole sees (the direct view, light tracing): pixel, linear sRGB
/// and time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewArrival {
    /// Row-major pixel index over the film's bounds.
    pub pixel: u32,
    /// Linear sRGB, as the pass's view image adds it.
    pub rgb: [f32; 3],
    /// Time at the sensor, or at the visible point unwarped, ns.
    pub t_ns: f64,
}

/// The timed splats of one view pass, sorted by pixel (stably: within a pixel in the order they
/// were made), with each pixel's range.
#[derive(Debug, Default)]
pub struct ViewTimes {
    /// The splats.
    pub list: Vec<ViewArrival>,
    start: Vec<u32>,
}

impl ViewTimes {
    /// Empties the list, keeping its memory.
    pub fn clear(&mut self) {
        self.list.clear();
        self.start.clear();
    }

    /// Sorts the splats by pixel and indexes them for `npix` pixels.
    pub fn index(&mut self, npix: usize) {
        self.list.sort_by_key(|a| a.pixel);
        self.start.clear();
        self.start.resize(npix + 1, 0);
        for a in &self.list {
            if let Some(s) = self.start.get_mut(a.pixel as usize + 1) {
                *s += 1;
            }
        }
        for i in 0..npix {
            self.start[i + 1] += self.start[i];
        }
    }

    /// The splats of pixel `i` (after [`ViewTimes::index`]).
    pub fn of(&self, i: usize) -> &[ViewArrival] {
        match (self.start.get(i), self.start.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.list[a as usize..b as usize],
            _ => &[],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_splats_are_indexed_by_pixel_in_the_order_they_were_made() {
        let mut v = ViewTimes::default();
        for (pixel, t) in [(2u32, 1.0), (0, 2.0), (2, 3.0), (5, 4.0)] {
            v.list.push(ViewArrival {
                pixel,
                rgb: [1.0; 3],
                t_ns: t,
            });
        }
        v.index(4);
        let times = |i: usize| v.of(i).iter().map(|a| a.t_ns).collect::<Vec<_>>();
        assert_eq!(times(0), vec![2.0]);
        assert!(times(1).is_empty());
        assert_eq!(times(2), vec![1.0, 3.0]);
        assert!(times(3).is_empty());
        // A splat beyond the pixels is dropped, not misplaced.
        assert!(times(4).is_empty() && times(5).is_empty());
        v.clear();
        assert!(v.of(0).is_empty());
    }
}
