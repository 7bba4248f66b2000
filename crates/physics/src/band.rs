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

#[cfg(test)]
mod tests {
    use super::*;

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
