//! The 32-byte flattened BVH node.

use crate::aabb::Aabb;

/// Deepest tree the builder produces; the traversal stack holds this many entries.
pub(crate) const MAX_DEPTH: usize = 64;

/// Leaf: `count > 0` items starting at `offset`. Interior: `count == 0`, the first child is the next
/// node, the second child is at `offset`, `axis` is the split axis (for near-child-first order).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C, align(32))]
pub(crate) struct Node {
    /// Lower corner of the box.
    pub min: [f32; 3],
    /// First item (leaf) or second child (interior).
    pub offset: u32,
    /// Upper corner of the box.
    pub max: [f32; 3],
    /// Number of items (0 for interior nodes).
    pub count: u16,
    /// Split axis of an interior node.
    pub axis: u8,
    /// Padding to 32 bytes.
    pub pad: u8,
}

impl Node {
    /// Sets the node's box.
    pub fn set_bounds(&mut self, b: &Aabb) {
        self.min = b.min.to_array();
        self.max = b.max.to_array();
    }

    /// The node's box.
    #[cfg(test)]
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: cherenkov_core::math::Vec3::from_array(self.min),
            max: cherenkov_core::math::Vec3::from_array(self.max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_is_32_bytes() {
        assert_eq!(std::mem::size_of::<Node>(), 32);
    }
}
