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

    /// The image shrunk by an integer `factor`, each output pixel the mean of a factor x factor block
    /// (f64 sums); trailing rows and columns that do not fill a block are dropped. 0 is taken as 1.
    pub fn downsample(&self, factor: u32) -> Image {
        let f = factor.max(1);
        if !self.is_consistent() {
            return Image::new(0, 0);
        }
        let (w, h) = (self.width / f, self.height / f);
        let mut out = Image::new(w, h);
        let inv = 1.0 / (f64::from(f) * f64::from(f));
        for y in 0..h {
            for x in 0..w {
                let mut s = [0.0f64; 3];
                for yy in y * f..(y + 1) * f {
                    let row = yy as usize * self.width as usize;
                    for p in &self.pixels[row + (x * f) as usize..row + ((x + 1) * f) as usize] {
                        for (sc, &v) in s.iter_mut().zip(p) {
                            *sc += f64::from(v);
                        }
                    }
                }
                out.pixels[(y * w + x) as usize] = s.map(|v| (v * inv) as f32);
            }
        }
        out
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

    #[test]
    fn downsample_averages_blocks() {
        let mut img = Image::new(5, 4);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            *p = [i as f32, 1.0, 0.0];
        }
        let small = img.downsample(2);
        assert_eq!((small.width, small.height), (2, 2));
        // Block (0,0): pixels 0, 1, 5, 6.
        assert_eq!(small.get(0, 0), Some([3.0, 1.0, 0.0]));
        assert_eq!(small.get(1, 1), Some([15.0, 1.0, 0.0]));
        assert_eq!(img.downsample(0), img);
    }
}
