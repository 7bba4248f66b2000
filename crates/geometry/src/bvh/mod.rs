//! The bounding volume hierarchy: a binned-SAH binary build collapsed into 4-wide nodes (child boxes
//! structure-of-arrays), iterative traversal testing a node's four children at once and visiting
//! them nearest first.
//!
//! The BVH knows only boxes and item indices; what an item is (a triangle, a sphere, an instance) is
//! decided by the primitive set that owns it, which reorders its items into the leaf order the build
//! returns so that a leaf's items are adjacent in memory.

mod build;
mod node;
mod stack;
mod traverse;
mod wide;

pub(crate) use build::build;
pub(crate) use traverse::FAR_PAD;

/// A flattened 4-wide BVH. Node 0 is the root; nodes are in depth-first order.
#[derive(Clone, Debug, Default)]
pub(crate) struct Bvh {
    /// Nodes in depth-first order.
    pub nodes: Vec<wide::WideNode>,
}
