//! The partial-render file: encoding, decoding (which refuses anything damaged), atomic writing.
//!
//! Layout (little-endian; `docs/partial-format.md` has the full table):
//! magic `\x89CKV\r\n\x1a\n`, format version (u32), scene hash, settings hash, seed, total
//! iterations, photons per iteration, photons traced, rejected samples, render seconds, resolution,
//! pixel bounds, fraction bits, settings text, iteration ranges, pixel sums (7 x i128 per pixel), the
//! time axis (version 2: bin count, start and width, then 3 x i128 per pixel and bin), and last a
//! SHA-256 of everything before it, so a truncated or corrupted file is refused.

use super::identity::{hex, sha256, RenderIdentity};
use super::iterations::IterationSet;
use cherenkov_film::film::FIXED_FRACTION_BITS;
use cherenkov_film::{Film, PixelBounds, PixelSum, TimeBins, TransientFilm};
use sha2::{Digest, Sha256};
use std::io::Write;
use std::path::Path;

/// The first eight bytes of every partial file.
pub const MAGIC: [u8; 8] = *b"\x89CKV\r\n\x1a\n";

/// The format version this build writes and reads.
pub const FORMAT_VERSION: u32 = 2;

/// Bytes per pixel and time bin: r, g, b as i128.
const BIN_BYTES: usize = 3 * 16;

/// Bytes per pixel: r, g, b, weight, splat r, g, b as i128.
const PIXEL_BYTES: usize = 7 * 16;

/// A partial render: the film's exact sums over a set of iterations, and what identifies the render.
#[derive(Clone, Debug, PartialEq)]
pub struct Partial {
    /// Scene hash and settings text.
    pub identity: RenderIdentity,
    /// Seed of the render.
    pub seed: u64,
    /// Iterations of the whole render.
    pub total_iterations: u32,
    /// Photons per iteration.
    pub photons_per_iteration: u64,
    /// Photons traced for the sums (all covered iterations).
    pub photons: u64,
    /// The iterations the sums cover.
    pub iterations: IterationSet,
    /// Samples the film dropped as non-finite or out of range.
    pub rejected: u64,
    /// Wall time spent rendering the covered iterations (summed over runs and merges).
    pub render_seconds: f64,
    /// Full image resolution.
    pub full: (u32, u32),
    /// The pixels held (the crop window).
    pub bounds: PixelBounds,
    /// Per-pixel sums, row by row over `bounds`.
    pub sums: Vec<PixelSum>,
    /// A transient render's per pixel and bin sums (docs/transient.md), `None` for a steady one.
    pub time: Option<TransientFilm>,
}

/// A partial render to write, borrowing its parts (a film's sums need not be copied to be written).
#[derive(Clone, Copy, Debug)]
pub struct PartialView<'a> {
    /// Scene hash and settings text.
    pub identity: &'a RenderIdentity,
    /// Seed of the render.
    pub seed: u64,
    /// Iterations of the whole render.
    pub total_iterations: u32,
    /// Photons per iteration.
    pub photons_per_iteration: u64,
    /// Photons traced for the sums.
    pub photons: u64,
    /// The iterations the sums cover.
    pub iterations: &'a IterationSet,
    /// Samples the film dropped.
    pub rejected: u64,
    /// Wall time spent rendering.
    pub render_seconds: f64,
    /// Full image resolution.
    pub full: (u32, u32),
    /// The pixels held.
    pub bounds: PixelBounds,
    /// Per-pixel sums, row by row over `bounds`.
    pub sums: &'a [PixelSum],
    /// A transient render's per pixel and bin sums, `None` for a steady one.
    pub time: Option<&'a TransientFilm>,
}

/// Passes bytes on to a writer and hashes them.
struct HashingWriter<W: Write> {
    inner: W,
    hasher: Sha256,
}

impl<W: Write> Write for HashingWriter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hasher.update(&buf[..n]);
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

impl PartialView<'_> {
    /// Writes the file's bytes to `w`, streaming (the checksum is computed on the way).
    pub fn write_to(&self, w: &mut dyn Write) -> std::io::Result<()> {
        let mut h = HashingWriter {
            inner: std::io::BufWriter::with_capacity(1 << 16, w),
            hasher: Sha256::new(),
        };
        h.write_all(&MAGIC)?;
        h.write_all(&FORMAT_VERSION.to_le_bytes())?;
        h.write_all(&self.identity.scene_hash)?;
        h.write_all(&self.identity.settings_hash())?;
        h.write_all(&self.seed.to_le_bytes())?;
        h.write_all(&self.total_iterations.to_le_bytes())?;
        h.write_all(&self.photons_per_iteration.to_le_bytes())?;
        h.write_all(&self.photons.to_le_bytes())?;
        h.write_all(&self.rejected.to_le_bytes())?;
        h.write_all(&self.render_seconds.to_le_bytes())?;
        for v in [
            self.full.0,
            self.full.1,
            self.bounds.x0,
            self.bounds.y0,
            self.bounds.x1,
            self.bounds.y1,
            FIXED_FRACTION_BITS,
        ] {
            h.write_all(&v.to_le_bytes())?;
        }
        let text = self.identity.settings.as_bytes();
        h.write_all(&(text.len() as u32).to_le_bytes())?;
        h.write_all(text)?;
        let ranges = self.iterations.ranges();
        h.write_all(&(ranges.len() as u32).to_le_bytes())?;
        for r in ranges {
            h.write_all(&r.start.to_le_bytes())?;
            h.write_all(&r.end.to_le_bytes())?;
        }
        h.write_all(&(self.sums.len() as u64).to_le_bytes())?;
        let mut px = [0u8; PIXEL_BYTES];
        for p in self.sums {
            for (k, v) in p
                .rgb
                .iter()
                .chain([&p.weight])
                .chain(p.splat.iter())
                .enumerate()
            {
                px[16 * k..16 * k + 16].copy_from_slice(&v.to_le_bytes());
            }
            h.write_all(&px)?;
        }
        match self.time {
            None => h.write_all(&0u32.to_le_bytes())?,
            Some(t) => {
                let bins = t.bins();
                h.write_all(&bins.count.to_le_bytes())?;
                h.write_all(&bins.start_ns.to_le_bytes())?;
                h.write_all(&bins.width_ns.to_le_bytes())?;
                h.write_all(&t.rejected().to_le_bytes())?;
                let mut b = [0u8; BIN_BYTES];
                for s in t.sums() {
                    for (k, v) in s.iter().enumerate() {
                        b[16 * k..16 * k + 16].copy_from_slice(&v.to_le_bytes());
                    }
                    h.write_all(&b)?;
                }
            }
        }
        let digest: [u8; 32] = h.hasher.finalize_reset().into();
        h.inner.write_all(&digest)?;
        h.inner.flush()
    }

    /// Writes the file atomically (temporary file, fsync, rename).
    pub fn write(&self, path: &Path) -> Result<(), String> {
        cherenkov_film::output::atomic::write_atomically(path, |f| {
            self.write_to(f).map_err(|e| e.to_string())
        })
    }
}

impl Partial {
    /// The film these sums make.
    pub fn film(&self) -> Result<Film, String> {
        Film::from_sums(self.full, self.bounds, self.sums.clone(), self.rejected)
    }

    /// The film these sums make, without copying them.
    pub fn into_film(self) -> Result<Film, String> {
        Film::from_sums(self.full, self.bounds, self.sums, self.rejected)
    }

    /// Everything but the sums (which are left empty).
    pub fn clone_header(&self) -> Partial {
        Partial {
            identity: self.identity.clone(),
            iterations: self.iterations.clone(),
            sums: Vec::new(),
            time: None,
            ..*self
        }
    }

    /// This partial as a view, for writing.
    pub fn view(&self) -> PartialView<'_> {
        PartialView {
            identity: &self.identity,
            seed: self.seed,
            total_iterations: self.total_iterations,
            photons_per_iteration: self.photons_per_iteration,
            photons: self.photons,
            iterations: &self.iterations,
            rejected: self.rejected,
            render_seconds: self.render_seconds,
            full: self.full,
            bounds: self.bounds,
            sums: &self.sums,
            time: self.time.as_ref(),
        }
    }

    /// Encodes the file's bytes.
    pub fn encode(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(256 + self.sums.len() * PIXEL_BYTES);
        // Writing to a Vec cannot fail.
        let _ = self.view().write_to(&mut b);
        b
    }

    /// Decodes a file's bytes, refusing a wrong magic number or version, a bad checksum (truncated or
    /// corrupted file) and inconsistent contents, with a message saying which.
    pub fn decode(bytes: &[u8]) -> Result<Partial, String> {
        if bytes.len() < 12 || bytes[..8] != MAGIC {
            return Err("not a cherenkov partial render (wrong magic number)".to_string());
        }
        let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if version == 1 {
            return Err(format!(
                "partial format version 1 (written before time-resolved rendering), but this cherenkov \
                 reads version {FORMAT_VERSION} only; re-render it"
            ));
        }
        if version != FORMAT_VERSION {
            return Err(format!(
                "partial format version {version}, but this cherenkov reads version {FORMAT_VERSION} only"
            ));
        }
        if bytes.len() < 12 + 32 {
            return Err("truncated partial file (too short for its checksum)".to_string());
        }
        let (body, digest) = bytes.split_at(bytes.len() - 32);
        if sha256(body) != digest {
            return Err(
                "corrupt or truncated partial file (checksum mismatch); re-render it".to_string(),
            );
        }
        let mut r = Reader { b: body, at: 12 };
        let scene_hash = r.array::<32>()?;
        let settings_hash = r.array::<32>()?;
        let seed = r.u64()?;
        let total_iterations = r.u32()?;
        let photons_per_iteration = r.u64()?;
        let photons = r.u64()?;
        let rejected = r.u64()?;
        let render_seconds = f64::from_le_bytes(r.array::<8>()?);
        let full = (r.u32()?, r.u32()?);
        let bounds = PixelBounds {
            x0: r.u32()?,
            y0: r.u32()?,
            x1: r.u32()?,
            y1: r.u32()?,
        };
        let fraction_bits = r.u32()?;
        if fraction_bits != FIXED_FRACTION_BITS {
            return Err(format!(
                "sums have {fraction_bits} fraction bits, this cherenkov uses {FIXED_FRACTION_BITS}"
            ));
        }
        let text_len = r.u32()? as usize;
        let settings = String::from_utf8(r.take(text_len)?.to_vec())
            .map_err(|_| "settings text is not UTF-8".to_string())?;
        let identity = RenderIdentity {
            scene_hash,
            settings,
        };
        if identity.settings_hash() != settings_hash {
            return Err("settings hash does not match the settings text".to_string());
        }
        let n_ranges = r.u32()? as usize;
        if n_ranges > r.remaining() / 8 {
            return Err(format!("{n_ranges} iteration ranges cannot fit the file"));
        }
        let mut iterations = IterationSet::new();
        let mut last_end = None;
        for _ in 0..n_ranges {
            let (start, end) = (r.u32()?, r.u32()?);
            // Ranges are written sorted, disjoint and non-adjacent; anything else is damage.
            if start >= end || end > total_iterations || last_end.is_some_and(|e| start <= e) {
                return Err(format!(
                    "bad iteration range {start}..{end} (of {total_iterations} iterations)"
                ));
            }
            last_end = Some(end);
            iterations.insert(start..end);
        }
        let n_pixels = r.u64()?;
        let area = bounds.area() as u64;
        let valid_bounds = bounds.x0 <= bounds.x1
            && bounds.y0 <= bounds.y1
            && bounds.x1 <= full.0
            && bounds.y1 <= full.1;
        if !valid_bounds || n_pixels != area {
            return Err(format!(
                "{n_pixels} pixels do not fit bounds {bounds:?} of a {}x{} image",
                full.0, full.1
            ));
        }
        // The pixel count comes from the file: check it against the bytes really there, in checked
        // arithmetic (2^60 pixels times 112 bytes wraps to 0), before allocating anything.
        let pixel_bytes = usize::try_from(n_pixels)
            .ok()
            .and_then(|n| n.checked_mul(PIXEL_BYTES));
        // The time axis's bin count (4 bytes) follows the pixel data.
        let avail = r.remaining().saturating_sub(4);
        if pixel_bytes.is_none_or(|n| n > avail) {
            return Err(format!(
                "{avail} bytes of pixel data, but {n_pixels} pixels need {}",
                u128::from(n_pixels) * PIXEL_BYTES as u128
            ));
        }
        let mut sums = Vec::with_capacity(r.remaining() / PIXEL_BYTES);
        for _ in 0..n_pixels {
            let mut v = [0i128; 7];
            for x in &mut v {
                *x = i128::from_le_bytes(r.array::<16>()?);
            }
            sums.push(PixelSum {
                rgb: [v[0], v[1], v[2]],
                weight: v[3],
                splat: [v[4], v[5], v[6]],
            });
        }
        let n_bins = r.u32()?;
        let time = if n_bins == 0 {
            None
        } else {
            let start = f64::from_le_bytes(r.array::<8>()?);
            let width = f64::from_le_bytes(r.array::<8>()?);
            let bins = TimeBins::new(start, width, n_bins).map_err(|e| format!("bad {e}"))?;
            let time_rejected = r.u64()?;
            let count = (n_pixels as usize).checked_mul(n_bins as usize);
            if count.and_then(|c| c.checked_mul(BIN_BYTES)) != Some(r.remaining()) {
                return Err(format!(
                    "{} bytes of time-bin data, but {n_pixels} pixels x {n_bins} bins need {}",
                    r.remaining(),
                    u128::from(n_pixels) * u128::from(n_bins) * BIN_BYTES as u128
                ));
            }
            let mut sums = Vec::with_capacity(count.unwrap_or(0));
            for _ in 0..count.unwrap_or(0) {
                let mut v = [0i128; 3];
                for x in &mut v {
                    *x = i128::from_le_bytes(r.array::<16>()?);
                }
                sums.push(v);
            }
            Some(TransientFilm::from_sums(bounds, bins, sums, time_rejected)?)
        };
        if r.remaining() != 0 {
            return Err(format!("{} bytes after the sums", r.remaining()));
        }
        Ok(Partial {
            identity,
            seed,
            total_iterations,
            photons_per_iteration,
            photons,
            iterations,
            rejected,
            render_seconds,
            full,
            bounds,
            sums,
            time,
        })
    }

    /// Writes the file atomically (temporary file, fsync, rename).
    pub fn write(&self, path: &Path) -> Result<(), String> {
        self.view().write(path)
    }

    /// Reads and decodes a file; errors name the file.
    pub fn read(path: &Path) -> Result<Partial, String> {
        let bytes =
            std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        Partial::decode(&bytes).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// A one-line summary: iterations, photons, scene hash prefix.
    pub fn summary(&self) -> String {
        format!(
            "iterations {} of {}, {} photons, scene {}",
            self.iterations,
            self.total_iterations,
            self.photons,
            &hex(&self.identity.scene_hash)[..12]
        )
    }
}

/// Bounds-checked little-endian reads.
struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.b.len() - self.at < n {
            return Err("truncated partial file".to_string());
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array()?))
    }

    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array()?))
    }

    fn remaining(&self) -> usize {
        self.b.len() - self.at
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn sample() -> Partial {
        let bounds = PixelBounds {
            x0: 1,
            y0: 0,
            x1: 3,
            y1: 2,
        };
        let mut film = Film::with_bounds((4, 2), bounds);
        film.add_sample(1, 0, [0.25, -1.5, 3.0], 1.0);
        film.add_sample(2, 1, [1e-9, 7.0, 0.0], 1.0);
        film.add_splat(2, 1, [1.0, 2.0, 3.0]);
        Partial {
            identity: RenderIdentity {
                scene_hash: [7; 32],
                settings: "integrator=sppm\nseed=1\n".to_string(),
            },
            seed: 1,
            total_iterations: 10,
            photons_per_iteration: 100,
            photons: 300,
            iterations: IterationSet::from_ranges([0..2, 5..6]),
            rejected: 2,
            render_seconds: 0.5,
            full: (4, 2),
            bounds,
            sums: film.sums().to_vec(),
            time: None,
        }
    }

    #[test]
    fn roundtrip_is_exact() {
        let p = sample();
        let bytes = p.encode();
        assert_eq!(
            bytes.len(),
            12 + 32 + 32 + 8 + 4 + 8 * 4 + 7 * 4 + 4 + 23 + 4 + 16 + 8 + 4 * 112 + 4 + 32
        );
        assert_eq!(Partial::decode(&bytes).unwrap(), p);
        assert_eq!(
            p.film().unwrap().image(1.0),
            Partial::decode(&bytes).unwrap().film().unwrap().image(1.0)
        );
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_refused() {
        let bytes = sample().encode();
        for n in 0..bytes.len() {
            assert!(Partial::decode(&bytes[..n]).is_err(), "truncated to {n}");
        }
        for i in 0..bytes.len() {
            let mut b = bytes.clone();
            b[i] ^= 0x10;
            let e = Partial::decode(&b).unwrap_err();
            assert!(!e.is_empty());
        }
    }

    #[test]
    fn the_time_axis_round_trips_and_is_checked() {
        let mut p = sample();
        let bins = TimeBins::new(-0.5, 0.125, 3).unwrap();
        let mut t = TransientFilm::new(p.bounds, bins);
        t.add(0, 2, [1.5, -2.0, 1e-9]);
        t.add(3, 0, [7.0, 0.0, 0.25]);
        p.time = Some(t);
        let bytes = p.encode();
        assert_eq!(bytes.len(), sample().encode().len() + 24 + 4 * 3 * 48);
        let back = Partial::decode(&bytes).unwrap();
        assert_eq!(back, p);
        // A changed bin count no longer fits the data (the checksum is fixed up to reach the check).
        let at = sample().encode().len() - 36;
        let mut b = bytes[..bytes.len() - 32].to_vec();
        b[at..at + 4].copy_from_slice(&4u32.to_le_bytes());
        let digest = sha256(&b);
        b.extend_from_slice(&digest);
        assert!(Partial::decode(&b).unwrap_err().contains("time-bin data"));
    }

    #[test]
    fn refusals_say_why() {
        let bytes = sample().encode();
        let mut b = bytes.clone();
        b[8] = 3;
        assert!(Partial::decode(&b).unwrap_err().contains("version 3"));
        b[8] = 1;
        assert!(Partial::decode(&b)
            .unwrap_err()
            .contains("version 1 (written before time-resolved rendering)"));
        assert!(Partial::decode(b"hello world, not a partial")
            .unwrap_err()
            .contains("magic"));
        let mut b = bytes.clone();
        let last = b.len() - 40;
        b[last] ^= 1;
        assert!(Partial::decode(&b).unwrap_err().contains("checksum"));
        assert!(Partial::decode(&bytes[..bytes.len() - 1])
            .unwrap_err()
            .contains("checksum"));
        // A well-formed file whose contents disagree with themselves is refused too.
        let mut p = sample();
        p.iterations = IterationSet::from_range(0..11);
        assert!(Partial::decode(&p.encode()).unwrap_err().contains("0..11"));
        let mut p = sample();
        p.sums.pop();
        assert!(Partial::decode(&p.encode())
            .unwrap_err()
            .contains("do not fit"));
    }

    /// A well-formed, correctly checksummed file claiming `bounds` and `n_pixels` pixels with no
    /// pixel data: 196 bytes (empty settings text, no iteration ranges).
    pub(crate) fn crafted(full: (u32, u32), bounds: PixelBounds, n_pixels: u64) -> Vec<u8> {
        let mut p = sample();
        p.identity.settings = String::new();
        p.iterations = IterationSet::new();
        p.full = full;
        p.bounds = bounds;
        p.sums = Vec::new();
        let mut b = p.encode();
        // The pixel count, then the time axis's bin count (0), then the checksum.
        let at = b.len() - 32 - 4 - 8;
        b.truncate(b.len() - 32);
        b[at..at + 8].copy_from_slice(&n_pixels.to_le_bytes());
        let digest = sha256(&b);
        b.extend_from_slice(&digest);
        b
    }

    #[test]
    fn a_pixel_count_the_file_cannot_hold_is_refused_without_allocating() {
        // 2^60 pixels of 112 bytes: the byte count wraps to 0 in usize, matching the empty pixel data.
        let side = 1u32 << 30;
        let bounds = PixelBounds {
            x0: 0,
            y0: 0,
            x1: side,
            y1: side,
        };
        let b = crafted((side, side), bounds, 1 << 60);
        assert_eq!(b.len(), 200);
        let e = Partial::decode(&b).unwrap_err();
        assert!(e.contains("0 bytes of pixel data"), "{e}");
        // Counts that fit in usize but not in the file, and the largest bounds, are refused too.
        let full = (u32::MAX, u32::MAX);
        let all = PixelBounds {
            x0: 0,
            y0: 0,
            x1: u32::MAX,
            y1: u32::MAX,
        };
        let e = Partial::decode(&crafted(full, all, all.area() as u64)).unwrap_err();
        assert!(e.contains("pixels need"), "{e}");
        assert!(Partial::decode(&crafted((4, 2), sample().bounds, 4)).is_err());
    }

    #[test]
    fn write_and_read_a_file() {
        let dir = std::env::temp_dir().join(format!("cherenkov-partial-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.partial");
        sample().write(&path).unwrap();
        assert_eq!(Partial::read(&path).unwrap(), sample());
        let e = Partial::read(&dir.join("missing.partial")).unwrap_err();
        assert!(
            e.contains("missing.partial") && e.contains("cannot read"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
