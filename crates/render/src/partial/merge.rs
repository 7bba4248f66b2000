//! Adding partial renders: refuses parts of another scene, other settings, other extents or
//! overlapping iterations, and tells which iterations no part covers.

use super::format::Partial;
use super::iterations::IterationSet;

/// The sum of `parts` (each with a name for messages), or why they cannot be added.
pub fn merge_partials(parts: &[(String, Partial)]) -> Result<Partial, String> {
    let Some((first_name, first)) = parts.first() else {
        return Err("no partial files to merge".to_string());
    };
    let mut film = first.film().map_err(|e| format!("{first_name}: {e}"))?;
    let mut out = first.clone();
    let mut owner: Vec<(&str, &IterationSet)> = vec![(first_name, &first.iterations)];
    for (name, p) in &parts[1..] {
        if let Some(why) = first.identity.mismatch(&p.identity) {
            return Err(format!("{name} cannot be merged with {first_name}: {why}"));
        }
        if (p.full, p.bounds) != (first.full, first.bounds)
            || p.total_iterations != first.total_iterations
            || p.seed != first.seed
            || p.photons_per_iteration != first.photons_per_iteration
        {
            return Err(format!(
                "{name} cannot be merged with {first_name}: its header disagrees (image extent, \
                 iteration count, seed or photons per iteration)"
            ));
        }
        for (other_name, other) in &owner {
            let both = other.intersection(&p.iterations);
            if !both.is_empty() {
                return Err(format!(
                    "{name} and {other_name} overlap: both hold iterations {both}; \
                     each iteration must come from one partial"
                ));
            }
        }
        owner.push((name, &p.iterations));
        film.try_merge(&p.film().map_err(|e| format!("{name}: {e}"))?)
            .map_err(|e| format!("{name}: {e}"))?;
        out.iterations = out.iterations.union(&p.iterations);
        out.photons += p.photons;
        out.render_seconds += p.render_seconds;
    }
    out.rejected = film.rejected_samples();
    out.sums = film.sums().to_vec();
    Ok(out)
}

/// The iterations of the whole render that `merged` does not cover.
pub fn missing_iterations(merged: &Partial) -> IterationSet {
    IterationSet::from_range(0..merged.total_iterations).difference(&merged.iterations)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::partial::identity::RenderIdentity;
    use cherenkov_film::{Film, PixelBounds};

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
