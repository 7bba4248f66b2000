//! A resolved RGB image: linear sRGB floats, row 0 at the top.

/// A linear-sRGB float image, row-major with row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels, row by row.
    pub pixels: Vec<[f32; 3]>,
}

impl Image {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            pixels: vec![[0.0; 3]; width as usize * height as usize],
        }
    }

    /// True when `pixels` holds exactly `width * height` entries.
    pub fn is_consistent(&self) -> bool {
        self.pixels.len() as u64 == u64::from(self.width) * u64::from(self.height)
    }

    /// The pixel at (x, y), or `None` outside the image.
    pub fn get(&self, x: u32, y: u32) -> Option<[f32; 3]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        self.pixels
            .get(y as usize * self.width as usize + x as usize)
            .copied()
    }

    /// Mean of each channel over the whole image (f64 sums; zeros for an empty image).
    pub fn channel_means(&self) -> [f64; 3] {
        let mut s = [0.0f64; 3];
        for p in &self.pixels {
            for c in 0..3 {
                s[c] += f64::from(p[c]);
            }
        }
        let n = self.pixels.len().max(1) as f64;
        s.map(|v| v / n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexing_and_means() {
        let mut img = Image::new(3, 2);
        img.pixels[4] = [6.0, 0.0, 3.0];
        assert!(img.is_consistent());
        assert_eq!(img.get(1, 1), Some([6.0, 0.0, 3.0]));
        assert_eq!(img.get(3, 0), None);
        assert_eq!(img.channel_means(), [1.0, 0.0, 0.5]);
    }
}
