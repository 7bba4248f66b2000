//! Shapes, ray intersection and the BVH.
