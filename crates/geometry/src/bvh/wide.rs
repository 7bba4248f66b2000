//! The 4-wide node and the collapse of the binary SAH tree into 4-wide nodes.
//!
//! Each wide node stands for a binary node and up to two levels below it: starting from its two
//! children, the interior child with the largest surface area is replaced by its own two children
//! until there are four children or only leaves (the greedy collapse of Wald et al. 2008, "Getting
//! Rid of Packets"). The binary leaves stay leaves, so the items and their order are the build's.

use super::node::Node;
use crate::aabb::Aabb;

/// Children per wide node.
pub(crate) const WIDTH: usize = 4;

/// `WideNode::count` of a child that is an interior node.
pub(crate) const INTERIOR: u32 = u32::MAX;

/// A node of up to four children. Their boxes are stored structure-of-arrays, one lane per child,
/// so that the four slab tests of a node are four-lane vector operations.
///
/// A child is a leaf of `count` items starting at item `child`, or an interior node at index
/// `child` when `count == INTERIOR`. An unused slot is a leaf of no items with the empty box, which
/// no ray meets (and which would visit nothing if one did).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct WideNode {
    /// Child boxes: `bounds[2 * axis]` holds the lower and `bounds[2 * axis + 1]` the upper side
    /// along `axis`, lane `k` for child `k`.
    pub bounds: [[f32; WIDTH]; 6],
    /// Per child: first item of a leaf, or index of an interior node.
    pub child: [u32; WIDTH],
    /// Per child: number of items of a leaf, or [`INTERIOR`].
    pub count: [u32; WIDTH],
}

impl WideNode {
    /// A node whose four slots are unused.
    const EMPTY: WideNode = WideNode {
        bounds: [
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        child: [0; WIDTH],
        count: [0; WIDTH],
    };

    /// Sets the box of child slot `k`.
    fn set_bounds(&mut self, k: usize, b: &Aabb) {
        for axis in 0..3 {
            self.bounds[2 * axis][k] = b.min[axis];
            self.bounds[2 * axis + 1][k] = b.max[axis];
        }
    }

    /// The box of child slot `k`.
    #[cfg(test)]
    pub fn child_bounds(&self, k: usize) -> Aabb {
        let side = |s: usize| {
            cherenkov_core::math::Vec3::new(
                self.bounds[s][k],
                self.bounds[2 + s][k],
                self.bounds[4 + s][k],
            )
        };
        Aabb {
            min: side(0),
            max: side(1),
        }
    }
}

/// Collapses a binary tree in depth-first order (as [`super::build::build_binary`] emits it) into
/// wide nodes, the root at index 0. A binary root that is a leaf becomes a root with one child.
pub(crate) fn collapse(binary: &[Node]) -> Vec<WideNode> {
    let mut out = Vec::with_capacity(binary.len() / 2 + 1);
    if !binary.is_empty() {
        collapse_node(binary, 0, &mut out);
    }
    out
}

/// Emits the wide node for binary node `idx` and, depth-first, those below it; returns its index.
fn collapse_node(binary: &[Node], idx: usize, out: &mut Vec<WideNode>) -> u32 {
    let me = out.len();
    out.push(WideNode::EMPTY);
    let mut kids = [0usize; WIDTH];
    let mut n = if binary[idx].count > 0 {
        kids[0] = idx;
        1
    } else {
        kids[..2].copy_from_slice(&binary[idx].children(idx));
        2
    };
    while n < WIDTH {
        let widest = (0..n)
            .filter(|&k| binary[kids[k]].count == 0)
            .max_by(|&a, &b| {
                let area = |k: usize| binary[kids[k]].bounds().surface_area();
                area(a).total_cmp(&area(b))
            });
        let Some(k) = widest else { break };
        let [a, b] = binary[kids[k]].children(kids[k]);
        kids[k] = a;
        kids[n] = b;
        n += 1;
    }
    for (k, &c) in kids[..n].iter().enumerate() {
        let node = &binary[c];
        out[me].set_bounds(k, &node.bounds());
        let (child, count) = if node.count > 0 {
            (node.offset, node.count)
        } else {
            (collapse_node(binary, c, out), INTERIOR)
        };
        out[me].child[k] = child;
        out[me].count[k] = count;
    }
    me as u32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bvh::build::build_binary;
    use cherenkov_core::math::Vec3;
    use cherenkov_core::rng::Pcg32;

    /// Checks that every item is in exactly one leaf whose box holds it, that child boxes nest in
    /// their parent's box, and that interior children come after their parent (so the walk ends).
    fn check(nodes: &[WideNode], order: &[u32], boxes: &[Aabb]) {
        let mut seen = vec![0u32; boxes.len()];
        fn walk(
            nodes: &[WideNode],
            idx: usize,
            parent: Aabb,
            order: &[u32],
            boxes: &[Aabb],
            seen: &mut [u32],
        ) {
            let n = &nodes[idx];
            for k in 0..WIDTH {
                let b = n.child_bounds(k);
                if n.count[k] == INTERIOR {
                    assert!(parent.union(&b) == parent);
                    assert!(n.child[k] as usize > idx);
                    walk(nodes, n.child[k] as usize, b, order, boxes, seen);
                } else if n.count[k] == 0 {
                    assert!(b.is_empty());
                } else {
                    assert!(parent.union(&b) == parent);
                    for i in n.child[k]..n.child[k] + n.count[k] {
                        let ib = boxes[order[i as usize] as usize];
                        assert!(b.union(&ib) == b);
                        seen[i as usize] += 1;
                    }
                }
            }
        }
        let all = boxes.iter().fold(Aabb::EMPTY, |a, b| a.union(b));
        walk(nodes, 0, all, order, boxes, &mut seen);
        assert!(seen.iter().all(|&s| s == 1));
    }

    fn random_boxes(n: usize, seed: u64) -> Vec<Aabb> {
        let mut r = Pcg32::new(seed, 5);
        (0..n)
            .map(|_| {
                let p = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 10.0;
                let s = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 0.1;
                Aabb { min: p, max: p + s }
            })
            .collect()
    }

    #[test]
    fn collapsed_tree_holds_every_item_once() {
        for n in [1, 3, 5, 17, 5000] {
            let boxes = random_boxes(n, n as u64);
            let (binary, order) = build_binary(&boxes);
            let wide = collapse(&binary);
            check(&wide, &order, &boxes);
            // Each wide node stands for one to three binary interior nodes (a leaf root: none).
            let interior = binary.iter().filter(|b| b.count == 0).count();
            assert!(wide.len() <= interior.max(1), "{} {interior}", wide.len());
            assert!(interior <= 3 * wide.len(), "{} {interior}", wide.len());
        }
        assert!(collapse(&[]).is_empty());
    }

    #[test]
    fn a_leaf_root_becomes_one_child() {
        let boxes = random_boxes(2, 1);
        let (binary, order) = build_binary(&boxes);
        assert_eq!(binary.len(), 1);
        let wide = collapse(&binary);
        assert_eq!(wide.len(), 1);
        assert_eq!((wide[0].child[0], wide[0].count[0]), (0, 2));
        assert_eq!(&wide[0].count[1..], &[0, 0, 0]);
        check(&wide, &order, &boxes);
    }

    #[test]
    fn node_is_two_cache_lines() {
        assert_eq!(std::mem::size_of::<WideNode>(), 128);
    }
}
