//! Binned surface-area-heuristic build (Wald 2007, "On fast Construction of SAH-based Bounding Volume
//! Hierarchies"): per node, item centroids are binned along all three axes, the cheapest bin boundary
//! by SAH is chosen, and items are partitioned in place. Nodes are emitted depth-first.

use cherenkov_core::math::Vec3;

use super::node::{Node, MAX_DEPTH};
use super::{wide, Bvh};
use crate::aabb::Aabb;

/// Bins per axis.
const BINS: usize = 16;
/// Ranges this small always become leaves; larger ones follow the SAH. With 4-wide nodes a level of
/// the tree costs a quarter of the binary tree's visits, so small leaves pay: forcing leaves of up
/// to 4 items made the Cornell box test three times as many triangles (docs/performance.md).
const MIN_LEAF: usize = 2;
/// Largest leaf the SAH may choose.
const MAX_LEAF: usize = 8;
/// Cost of visiting an interior node relative to intersecting one item.
const TRAVERSAL_COST: f32 = 1.0;
/// Below this depth splits follow the SAH; deeper ones split at the median, which bounds the depth
/// (and so the traversal stack) even for pathological inputs.
const SAH_DEPTH: usize = 32;

/// One item during the build: its box and its index in the caller's order.
#[derive(Clone, Copy, Debug)]
struct BuildItem {
    min: Vec3,
    max: Vec3,
    index: u32,
}

impl BuildItem {
    /// Twice the centroid (the factor cancels out of every comparison).
    #[inline]
    fn centroid2(&self) -> Vec3 {
        self.min + self.max
    }
}

/// Builds a BVH over `boxes`; returns it and the leaf order: `order[i]` is the caller's index of the
/// item the BVH calls `i`.
pub(crate) fn build(boxes: &[Aabb]) -> (Bvh, Vec<u32>) {
    let (binary, order) = build_binary(boxes);
    (
        Bvh {
            nodes: wide::collapse(&binary),
        },
        order,
    )
}

/// The binary SAH tree over `boxes` in depth-first order, and the leaf order.
pub(crate) fn build_binary(boxes: &[Aabb]) -> (Vec<Node>, Vec<u32>) {
    let mut items: Vec<BuildItem> = boxes
        .iter()
        .enumerate()
        .map(|(i, b)| BuildItem {
            min: b.min,
            max: b.max,
            index: i as u32,
        })
        .collect();
    let mut nodes = Vec::with_capacity((2 * items.len() / MAX_LEAF.min(4)).max(1));
    if !items.is_empty() {
        build_node(&mut items, 0, 0, &mut nodes);
    }
    (nodes, items.iter().map(|it| it.index).collect())
}

/// A chosen split: items whose bin along `axis` is `<= bin` go left.
#[derive(Clone, Copy, Debug)]
struct Split {
    axis: usize,
    bin: usize,
    cost: f32,
}

fn build_node(items: &mut [BuildItem], first: usize, depth: usize, nodes: &mut Vec<Node>) {
    let idx = nodes.len();
    nodes.push(Node::default());
    let mut bounds = Aabb::EMPTY;
    let mut cbounds = Aabb::EMPTY;
    for it in items.iter() {
        bounds.min = bounds.min.min(it.min);
        bounds.max = bounds.max.max(it.max);
        cbounds.grow(it.centroid2());
    }
    nodes[idx].set_bounds(&bounds);
    let n = items.len();
    let leaf = |nodes: &mut Vec<Node>| {
        nodes[idx].offset = first as u32;
        nodes[idx].count = n as u32;
    };
    if n <= MIN_LEAF || depth + 1 >= MAX_DEPTH {
        leaf(nodes);
        return;
    }
    let extent = cbounds.max - cbounds.min;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mid = if !(extent[axis] > 0.0) {
        // All centroids coincide: no split separates them, only keep leaves small.
        if n <= MAX_LEAF {
            leaf(nodes);
            return;
        }
        n / 2
    } else if depth >= SAH_DEPTH {
        median_split(items, axis)
    } else {
        let area = bounds.surface_area();
        match best_split(items, &cbounds) {
            Some(s) if area > 0.0 => {
                let split_cost = TRAVERSAL_COST + s.cost / area;
                if n <= MAX_LEAF && n as f32 <= split_cost {
                    leaf(nodes);
                    return;
                }
                let mid = partition(items, &cbounds, s);
                if mid == 0 || mid == n {
                    median_split(items, axis)
                } else {
                    mid
                }
            }
            _ => {
                if n <= MAX_LEAF {
                    leaf(nodes);
                    return;
                }
                median_split(items, axis)
            }
        }
    };
    let (left, right) = items.split_at_mut(mid);
    build_node(left, first, depth + 1, nodes);
    nodes[idx].offset = nodes.len() as u32;
    build_node(right, first + mid, depth + 1, nodes);
}

/// Bin of a doubled centroid coordinate.
#[inline]
fn bin_of(c: f32, cmin: f32, scale: f32) -> usize {
    (((c - cmin) * scale) as usize).min(BINS - 1)
}

/// The cheapest bin boundary over all three axes: cost is `n_left A_left + n_right A_right`.
fn best_split(items: &[BuildItem], cb: &Aabb) -> Option<Split> {
    let mut counts = [[0u32; BINS]; 3];
    let mut boxes = [[Aabb::EMPTY; BINS]; 3];
    let ext = cb.max - cb.min;
    let scale = [0, 1, 2].map(|a| {
        if ext[a] > 0.0 {
            BINS as f32 * (1.0 - 1e-6) / ext[a]
        } else {
            0.0
        }
    });
    for it in items {
        let c = it.centroid2();
        for a in 0..3 {
            let b = bin_of(c[a], cb.min[a], scale[a]);
            counts[a][b] += 1;
            let bx = &mut boxes[a][b];
            bx.min = bx.min.min(it.min);
            bx.max = bx.max.max(it.max);
        }
    }
    let mut best: Option<Split> = None;
    for a in 0..3 {
        if !(ext[a] > 0.0) {
            continue;
        }
        // Right-to-left sweep: cost contribution of everything above each boundary.
        let mut right_cost = [0.0f32; BINS];
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0u32;
        for b in (1..BINS).rev() {
            acc = acc.union(&boxes[a][b]);
            cnt += counts[a][b];
            right_cost[b] = if cnt > 0 {
                cnt as f32 * acc.surface_area()
            } else {
                f32::NAN
            };
        }
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0u32;
        for b in 0..BINS - 1 {
            acc = acc.union(&boxes[a][b]);
            cnt += counts[a][b];
            let rc = right_cost[b + 1];
            if cnt == 0 || rc.is_nan() {
                continue;
            }
            let cost = cnt as f32 * acc.surface_area() + rc;
            if !matches!(best, Some(s) if s.cost <= cost) {
                best = Some(Split {
                    axis: a,
                    bin: b,
                    cost,
                });
            }
        }
    }
    best
}

/// Moves items left of the split to the front; returns how many there are.
fn partition(items: &mut [BuildItem], cb: &Aabb, s: Split) -> usize {
    let ext = cb.max[s.axis] - cb.min[s.axis];
    let scale = BINS as f32 * (1.0 - 1e-6) / ext;
    let cmin = cb.min[s.axis];
    let goes_left = |it: &BuildItem| bin_of(it.centroid2()[s.axis], cmin, scale) <= s.bin;
    let mut i = 0;
    let mut j = items.len();
    while i < j {
        if goes_left(&items[i]) {
            i += 1;
        } else {
            j -= 1;
            items.swap(i, j);
        }
    }
    i
}

/// Splits at the median centroid along `axis`.
fn median_split(items: &mut [BuildItem], axis: usize) -> usize {
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| {
        a.centroid2()[axis].total_cmp(&b.centroid2()[axis])
    });
    mid
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;

    fn check(nodes: &[Node], order: &[u32], boxes: &[Aabb]) {
        // Every item appears once; every leaf box holds its items; children nest in parents.
        let mut seen = vec![false; boxes.len()];
        for &i in order {
            assert!(!seen[i as usize]);
            seen[i as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
        fn walk(nodes: &[Node], order: &[u32], boxes: &[Aabb], idx: usize, depth: usize) -> usize {
            assert!(depth < MAX_DEPTH);
            let n = &nodes[idx];
            let b = n.bounds();
            if n.count > 0 {
                for k in n.offset..n.offset + n.count {
                    let ib = boxes[order[k as usize] as usize];
                    assert!(b.union(&ib) == b);
                }
                n.count as usize
            } else {
                for c in [idx + 1, n.offset as usize] {
                    assert!(b.union(&nodes[c].bounds()) == b);
                }
                walk(nodes, order, boxes, idx + 1, depth + 1)
                    + walk(nodes, order, boxes, n.offset as usize, depth + 1)
            }
        }
        assert_eq!(walk(nodes, order, boxes, 0, 0), boxes.len());
    }

    #[test]
    fn random_boxes_build_a_valid_tree() {
        let mut r = Pcg32::new(3, 5);
        let boxes: Vec<Aabb> = (0..5000)
            .map(|_| {
                let p = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 10.0;
                let s = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 0.1;
                Aabb { min: p, max: p + s }
            })
            .collect();
        let (nodes, order) = build_binary(&boxes);
        check(&nodes, &order, &boxes);
    }

    #[test]
    fn degenerate_inputs_stay_shallow() {
        // Identical boxes, and boxes at exponentially growing positions (a deep SAH tree).
        let same = vec![
            Aabb {
                min: Vec3::ZERO,
                max: Vec3::ONE
            };
            1000
        ];
        let (nodes, order) = build_binary(&same);
        check(&nodes, &order, &same);
        let expo: Vec<Aabb> = (0..120)
            .map(|i| {
                let x = 1.3f32.powi(i);
                Aabb {
                    min: Vec3::new(x, 0.0, 0.0),
                    max: Vec3::new(x * 1.01, 1.0, 1.0),
                }
            })
            .collect();
        let (nodes, order) = build_binary(&expo);
        check(&nodes, &order, &expo);
        let (empty, order) = build_binary(&[]);
        assert!(empty.is_empty() && order.is_empty());
    }
}
