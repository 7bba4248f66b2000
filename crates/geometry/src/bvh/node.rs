//! The binary node the SAH build emits, before [`super::wide`] collapses the tree into 4-wide nodes.

use crate::aabb::Aabb;

/// Deepest binary tree the builder produces.
pub(crate) const MAX_DEPTH: usize = 64;

/// Leaf: `count > 0` items starting at `offset`. Interior: `count == 0`, the first child is the next
/// node, the second child is at `offset`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub(crate) struct Node {
    /// Lower corner of the box.
    pub min: [f32; 3],
    /// Upper corner of the box.
    pub max: [f32; 3],
    /// First item (leaf) or second child (interior).
    pub offset: u32,
    /// Number of items (0 for interior nodes).
    pub count: u32,
}

impl Node {
    /// Sets the node's box.
    pub fn set_bounds(&mut self, b: &Aabb) {
        self.min = b.min.to_array();
        self.max = b.max.to_array();
    }

    /// The node's box.
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: cherenkov_core::math::Vec3::from_array(self.min),
            max: cherenkov_core::math::Vec3::from_array(self.max),
        }
    }

    /// The two children of an interior node at index `idx`.
    pub fn children(&self, idx: usize) -> [usize; 2] {
        [idx + 1, self.offset as usize]
    }
}
