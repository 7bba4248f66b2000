//! A band of vacuum wavelengths [from_nm, to_nm] over which photons are counted.

/// A wavelength band in nm, from_nm < to_nm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Shortest wavelength, nm.
    pub from_nm: f64,
    /// Longest wavelength, nm.
    pub to_nm: f64,
}

impl Band {
    /// The band [from_nm, to_nm], or `None` unless 0 < from_nm < to_nm and both are finite.
    pub fn new(from_nm: f64, to_nm: f64) -> Option<Band> {
        (from_nm.is_finite() && to_nm.is_finite() && from_nm > 0.0 && to_nm > from_nm)
            .then_some(Band { from_nm, to_nm })
    }

    /// The visible band of the renderer, 360-830 nm.
    pub const VISIBLE: Band = Band {
        from_nm: 360.0,
        to_nm: 830.0,
    };

    /// Whether the band lies inside [lo, hi].
    pub fn within(&self, (lo, hi): (f64, f64)) -> bool {
        self.from_nm >= lo && self.to_nm <= hi
    }
}

/// Evenly spaced wavelengths across a band: `steps` steps from `band.from_nm` to `band.to_nm`, for
/// tabulating a spectrum over the band or scanning it for extremes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandGrid {
    /// The band the grid spans.
    pub band: Band,
    /// Number of steps (the grid has `steps + 1` points, both ends included).
    pub steps: usize,
}

impl BandGrid {
    /// The visible band in 94 steps of 5 nm: 360, 365, ..., 830 nm.
    pub const VISIBLE: BandGrid = BandGrid {
        band: Band::VISIBLE,
        steps: 94,
    };

    /// The width of one step, nm.
    pub fn step_nm(&self) -> f64 {
        (self.band.to_nm - self.band.from_nm) / self.steps as f64
    }

    /// The `steps + 1` grid points from_nm + i step_nm, i = 0..=steps, nm.
    pub fn points(&self) -> impl Iterator<Item = f64> {
        let (from, step) = (self.band.from_nm, self.step_nm());
        (0..=self.steps).map(move |i| from + step * i as f64)
    }

    /// The `steps` midpoints of the steps, nm: the nodes of the midpoint rule over the band.
    pub fn midpoints(&self) -> impl Iterator<Item = f64> {
        let (from, width, steps) = (
            self.band.from_nm,
            self.band.to_nm - self.band.from_nm,
            self.steps,
        );
        (0..steps).map(move |i| from + width * (i as f64 + 0.5) / steps as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visible_grid_is_every_5_nm() {
        let g = BandGrid::VISIBLE;
        assert_eq!(g.step_nm(), 5.0);
        let p: Vec<f64> = g.points().collect();
        assert_eq!(p.len(), 95);
        assert_eq!((p[0], p[1], p[94]), (360.0, 365.0, 830.0));
        let m: Vec<f64> = g.midpoints().collect();
        assert_eq!(m.len(), 94);
        assert_eq!((m[0], m[93]), (362.5, 827.5));
    }

    #[test]
    fn validates() {
        assert!(Band::new(300.0, 700.0).is_some());
        assert!(Band::new(700.0, 300.0).is_none());
        assert!(Band::new(0.0, 300.0).is_none());
        assert!(Band::new(300.0, f64::INFINITY).is_none());
        assert!(Band::new(300.0, 700.0).unwrap().within((200.0, 1000.0)));
        assert!(!Band::new(300.0, 700.0).unwrap().within((400.0, 1000.0)));
    }
}
