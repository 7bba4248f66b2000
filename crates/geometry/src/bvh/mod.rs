//! The bounding volume hierarchy: binned-SAH build, flattened 32-byte nodes in depth-first order,
//! iterative near-child-first traversal with a fixed-size stack.
//!
//! The BVH knows only boxes and item indices; what an item is (a triangle, a sphere, an instance) is
//! decided by the primitive set that owns it, which reorders its items into the leaf order the build
//! returns so that a leaf's items are adjacent in memory.

mod build;
mod node;
mod traverse;

pub(crate) use build::build;
pub(crate) use node::{Node, MAX_DEPTH};

/// A flattened BVH. Node 0 is the root; an interior node's first child follows it directly.
#[derive(Clone, Debug, Default)]
pub(crate) struct Bvh {
    /// Nodes in depth-first order.
    pub nodes: Vec<Node>,
}
