//! Adding partial renders: refuses parts of another scene, other settings, other extents or
//! overlapping iterations, and tells which iterations no part covers.

use super::format::Partial;
use super::iterations::IterationSet;
use cherenkov_film::Film;

/// Adds partial renders one at a time (so only one is in memory besides the sum), checking each
/// against the first.
#[derive(Debug, Default)]
pub struct Merger {
    /// The first part's name and its header with the running sums (`None` before the first part).
    sum: Option<(String, Partial, Film)>,
    /// Every part's name and iterations, for overlap messages.
    owners: Vec<(String, IterationSet)>,
}

impl Merger {
    /// An empty merge.
    pub fn new() -> Merger {
        Merger::default()
    }

    /// Adds one part, or says why it does not belong (the merge is unchanged then).
    pub fn add(&mut self, name: &str, part: Partial) -> Result<(), String> {
        let Some((first_name, first, film)) = &mut self.sum else {
            self.owners
                .push((name.to_string(), part.iterations.clone()));
            let mut header = part.clone_header();
            header.time = part.time.clone();
            let film = part.into_film().map_err(|e| format!("{name}: {e}"))?;
            header.rejected = film.rejected_samples();
            self.sum = Some((name.to_string(), header, film));
            return Ok(());
        };
        if let Some(why) = first.identity.mismatch(&part.identity) {
            return Err(format!("{name} cannot be merged with {first_name}: {why}"));
        }
        if (part.full, part.bounds) != (first.full, first.bounds)
            || part.total_iterations != first.total_iterations
            || part.seed != first.seed
            || part.photons_per_iteration != first.photons_per_iteration
        {
            return Err(format!(
                "{name} cannot be merged with {first_name}: its header disagrees (image extent, \
                 iteration count, seed or photons per iteration)"
            ));
        }
        let bins = |p: &Partial| p.time.as_ref().map(|t| t.bins());
        if bins(first) != bins(&part) {
            return Err(format!(
                "{name} cannot be merged with {first_name}: their time bins differ ({:?} vs {:?})",
                bins(&part),
                bins(first)
            ));
        }
        for (other_name, other) in &self.owners {
            let both = other.intersection(&part.iterations);
            if !both.is_empty() {
                return Err(format!(
                    "{name} and {other_name} overlap: both hold iterations {both}; \
                     each iteration must come from one partial"
                ));
            }
        }
        self.owners
            .push((name.to_string(), part.iterations.clone()));
        first.iterations = first.iterations.union(&part.iterations);
        first.photons += part.photons;
        first.render_seconds += part.render_seconds;
        if let (Some(sum), Some(t)) = (first.time.as_mut(), part.time.as_ref()) {
            sum.try_merge(t).map_err(|e| format!("{name}: {e}"))?;
        }
        let other = part.into_film().map_err(|e| format!("{name}: {e}"))?;
        film.try_merge(&other).map_err(|e| format!("{name}: {e}"))?;
        first.rejected = film.rejected_samples();
        Ok(())
    }

    /// Number of parts added.
    pub fn parts(&self) -> usize {
        self.owners.len()
    }

    /// The merged header (its `sums` left empty) and film, or an error if no part was added.
    pub fn finish(self) -> Result<(Partial, Film), String> {
        let (_, header, film) = self.sum.ok_or("no partial files to merge")?;
        Ok((header, film))
    }
}

/// The sum of `parts` (each with a name for messages), or why they cannot be added.
pub fn merge_partials(parts: &[(String, Partial)]) -> Result<Partial, String> {
    let mut m = Merger::new();
    for (name, p) in parts {
        m.add(name, p.clone())?;
    }
    let (mut header, film) = m.finish()?;
    header.sums = film.sums().to_vec();
    Ok(header)
}

/// The iterations of the whole render that `merged` does not cover.
pub fn missing_iterations(merged: &Partial) -> IterationSet {
    IterationSet::from_range(0..merged.total_iterations).difference(&merged.iterations)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::partial::identity::RenderIdentity;
    use cherenkov_film::PixelBounds;

    fn part(iterations: IterationSet, value: f32) -> Partial {
        let bounds = PixelBounds {
            x0: 0,
            y0: 0,
            x1: 2,
            y1: 1,
        };
        let mut film = Film::with_bounds((2, 1), bounds);
        for _ in 0..iterations.len() {
            film.add_sample(0, 0, [value; 3], 1.0);
        }
        Partial {
            identity: RenderIdentity {
                scene_hash: [3; 32],
                settings: "seed=1\n".to_string(),
            },
            seed: 1,
            total_iterations: 10,
            photons_per_iteration: 5,
            photons: 5 * iterations.len(),
            iterations,
            rejected: 1,
            render_seconds: 1.0,
            full: (2, 1),
            bounds,
            sums: film.sums().to_vec(),
            time: None,
        }
    }

    #[test]
    fn merges_disjoint_parts_and_reports_missing_iterations() {
        let parts = vec![
            ("a".to_string(), part(IterationSet::from_range(0..3), 0.1)),
            (
                "b".to_string(),
                part(IterationSet::from_ranges([5..7, 9..10]), 0.3),
            ),
        ];
        let m = merge_partials(&parts).unwrap();
        assert_eq!(m.iterations, IterationSet::from_ranges([0..3, 5..7, 9..10]));
        assert_eq!(m.photons, 30);
        assert_eq!(m.rejected, 2);
        assert_eq!(m.sums[0].weight_f64(), 6.0);
        assert_eq!(missing_iterations(&m).to_string(), "3..5, 7..9");
    }

    #[test]
    fn refuses_overlaps_other_scenes_and_other_settings() {
        let a = ("a".to_string(), part(IterationSet::from_range(0..5), 0.1));
        let b = ("b".to_string(), part(IterationSet::from_range(4..8), 0.1));
        let e = merge_partials(&[a.clone(), b]).unwrap_err();
        assert!(e.contains("overlap") && e.contains("4..5"), "{e}");
        let mut c = part(IterationSet::from_range(5..8), 0.1);
        c.identity.scene_hash = [4; 32];
        let e = merge_partials(&[a.clone(), ("c".into(), c)]).unwrap_err();
        assert!(e.contains("another scene"), "{e}");
        let mut d = part(IterationSet::from_range(5..8), 0.1);
        d.identity.settings = "seed=2\n".into();
        let e = merge_partials(&[a.clone(), ("d".into(), d)]).unwrap_err();
        assert!(e.contains("seed 2, expected 1"), "{e}");
        let mut f = part(IterationSet::from_range(5..8), 0.1);
        f.full = (3, 1);
        assert!(merge_partials(&[a, ("f".into(), f)])
            .unwrap_err()
            .contains("header"));
        assert!(merge_partials(&[]).is_err());
    }
}
