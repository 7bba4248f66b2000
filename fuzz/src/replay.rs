//! Replays a fuzz target's committed inputs and a fixed number of deterministic mutations of them
//! through its entry point, on stable Rust: the short fuzzing run of the test suite.
//!
//! Inputs are `fuzz/seeds/<target>/*` and `fuzz/regressions/<target>/*` (crash inputs the fuzzers
//! found, kept so the crashes stay fixed). Mutations are libFuzzer's simplest ones (bit flips, byte
//! and integer overwrites with boundary values, insertions, deletions, duplications, splices with
//! another input, truncations) drawn from a fixed-seed generator, so every run tries the same inputs.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// What a replay tried.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Replayed {
    /// Committed inputs (seeds and regressions) run.
    pub committed: usize,
    /// Mutated inputs run.
    pub mutated: usize,
    /// Inputs the entry point accepted (returned true for).
    pub accepted: usize,
}

/// The `fuzz` directory, from a crate directory two levels below the repository root.
pub fn fuzz_dir(crate_dir: &str) -> PathBuf {
    Path::new(crate_dir).join("../../fuzz")
}

/// The files of `dir`, sorted by name (none if it does not exist).
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter(|e| e.path().is_file())
                .map(|e| {
                    let p = e.path();
                    (p.display().to_string(), std::fs::read(&p).unwrap())
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

/// SplitMix64: a tiny generator with a fixed seed.
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Boundary values libFuzzer also tries: counts and sizes that overflow or wrap.
const INTERESTING: [u64; 12] = [
    0,
    1,
    0x7f,
    0xff,
    0x7fff,
    0xffff,
    0x7fff_ffff,
    0xffff_ffff,
    1 << 30,
    1 << 60,
    0x7fff_ffff_ffff_ffff,
    u64::MAX,
];

/// Text pieces worth inserting (numbers at the edges, structure characters).
const TOKENS: [&str; 14] = [
    " ",
    "\n",
    "[",
    "]",
    "\"",
    "#",
    ",",
    "{",
    "}",
    "-1",
    "1e400",
    "nan",
    "4294967296",
    "-0",
];

/// One to four random mutations of `input` (`other` is another input to splice from).
pub fn mutate(rng: &mut Rng, input: &[u8], other: &[u8]) -> Vec<u8> {
    let mut b = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(b.len() + 1);
        match rng.below(9) {
            0 if !b.is_empty() => {
                let i = at.min(b.len() - 1);
                b[i] ^= 1 << rng.below(8);
            }
            1 if !b.is_empty() => {
                let i = at.min(b.len() - 1);
                b[i] = rng.next() as u8;
            }
            2 => {
                // An integer at the edge of its type, 1, 2, 4 or 8 bytes, either byte order.
                let width = 1 << rng.below(4);
                let v = INTERESTING[rng.below(INTERESTING.len())];
                let bytes = if rng.below(2) == 0 {
                    v.to_le_bytes()
                } else {
                    v.to_be_bytes()
                };
                let piece = if bytes[0] == 0 && width < 8 {
                    &bytes[8 - width..]
                } else {
                    &bytes[..width]
                };
                let end = (at + width).min(b.len());
                b.splice(at..end, piece.iter().copied());
            }
            3 => {
                let t = TOKENS[rng.below(TOKENS.len())];
                b.splice(at..at, t.bytes());
            }
            4 => {
                let digits = (rng.next() >> rng.below(64)).to_string();
                b.splice(at..at, digits.bytes());
            }
            5 => {
                let end = (at + 1 + rng.below(32)).min(b.len());
                b.drain(at.min(end)..end);
            }
            6 => {
                let end = (at + 1 + rng.below(64)).min(b.len());
                let piece = b[at.min(end)..end].to_vec();
                let to = rng.below(b.len() + 1);
                b.splice(to..to, piece);
            }
            7 if !other.is_empty() => {
                let from = rng.below(other.len());
                let end = (from + 1 + rng.below(128)).min(other.len());
                b.splice(at..at, other[from..end].iter().copied());
            }
            _ => b.truncate(at),
        }
    }
    b
}

/// Runs `entry` on every committed input of `target` (at least one must exist) and on `mutations`
/// mutated ones; a panic fails with the input's origin and bytes (mutated inputs are also written to
/// the system temporary directory, to be added under `fuzz/regressions/<target>/` once fixed).
pub fn replay(
    fuzz: &Path,
    target: &str,
    entry: impl Fn(&[u8]) -> bool,
    mutations: usize,
) -> Replayed {
    let mut inputs = files(&fuzz.join("seeds").join(target));
    assert!(
        !inputs.is_empty(),
        "no seeds for {target} in {}",
        fuzz.display()
    );
    inputs.extend(files(&fuzz.join("regressions").join(target)));
    let mut seen = Replayed::default();
    let run = |name: &str, bytes: &[u8]| -> bool {
        match catch_unwind(AssertUnwindSafe(|| entry(bytes))) {
            Ok(accepted) => accepted,
            Err(_) => {
                let keep = std::env::temp_dir().join(format!("cherenkov-fuzz-{target}-crash"));
                let _ = std::fs::write(&keep, bytes);
                panic!(
                    "{target}: {name} panicked (input saved to {}): {:?}",
                    keep.display(),
                    String::from_utf8_lossy(&bytes[..bytes.len().min(2000)])
                );
            }
        }
    };
    for (name, bytes) in &inputs {
        seen.committed += 1;
        seen.accepted += usize::from(run(name, bytes));
    }
    let mut rng = Rng::new(0x00c3_e7e4_0f0f_2026 ^ target.len() as u64);
    for k in 0..mutations {
        let (name, input) = &inputs[rng.below(inputs.len())];
        let (_, other) = &inputs[rng.below(inputs.len())];
        // Mutations of mutations reach further from the seeds, as a fuzzer's corpus does.
        let mut bytes = mutate(&mut rng, input, other);
        if rng.below(4) == 0 {
            bytes = mutate(&mut rng, &bytes, other);
        }
        seen.mutated += 1;
        seen.accepted += usize::from(run(&format!("mutation {k} of {name}"), &bytes));
    }
    seen
}
