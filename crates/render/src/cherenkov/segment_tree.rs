//! A tree over the emitting segments of one Cherenkov light, to choose which segment a receiving point
//! connects to (docs/cherenkov-light.md, "Connecting to the cone"), in O(log n) per sample like
//! pbrt-v4's BVH light sampler.
//!
//! Every node keeps the bounds of its segments, their power (length times the largest Frank-Tamm
//! factor z^2 sin^2 theta_max over the visible band), a cone bounding their directions and the range
//! [theta_lo, theta_hi] of their Cherenkov angles over the visible band. A node's importance for a
//! receiver p is its power over the squared distance to its centre (at least its radius squared),
//! and zero where no direction from the node's bounding sphere to p can make an angle in
//! [theta_lo, theta_hi] with a direction of the cone: then no segment of it emits toward p. A sample
//! descends from the root choosing a child in proportion to importance; among the few segments of a
//! leaf it chooses in proportion to their exact irradiance at p (their connections, summed over the
//! wavelengths). The probability of the chosen segment is the product of these choices, exact, and
//! positive for every segment that emits toward p, so the estimate is unbiased with no MIS (the light
//! is a delta light).
//!
//! A segment whose cone is spread (`EmittingSegment::scatter`, the physics crate's `cone_spread`)
//! has its angle range widened by the largest deviation of its cone's axis, so the bound holds for the spread emission too.
//!
//! Nodes are built by median splits along the longest axis of the centroids (deterministic).

use super::connection::{ConnectionSample, EmittingSegment};
use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::spectrum::{SampledSpectrum, N_WAVELENGTHS};

/// Segments per leaf at most.
const LEAF_SEGMENTS: usize = 4;
/// Angular margin of the cone test (radians): covers the rounding of bounds and the grid of the index
/// range over the band.
const ANGLE_MARGIN: f32 = 2e-3;

#[derive(Clone, Copy, Debug)]
struct Node {
    lo: Vec3,
    hi: Vec3,
    axis: Vec3,
    /// cos of the half-angle of the direction cone (-1: all directions).
    cos_spread: f32,
    theta_lo: f32,
    theta_hi: f32,
    power: f32,
    /// First segment of the node.
    first: u32,
    /// Segments in the node.
    count: u32,
    /// Index of the second child (the first follows the node); 0 for a leaf.
    right: u32,
}

/// Per-segment bounds used while building.
#[derive(Clone, Copy, Debug)]
struct Bound {
    lo: Vec3,
    hi: Vec3,
    theta_lo: f32,
    theta_hi: f32,
    power: f32,
    /// The segment's index in the input.
    source: u32,
}

/// The tree: segments reordered so that every node's segments are contiguous.
#[derive(Clone, Debug, Default)]
pub struct SegmentTree {
    segments: Vec<EmittingSegment>,
    /// Per segment (tree order), its index in the input.
    sources: Vec<u32>,
    nodes: Vec<Node>,
}

impl SegmentTree {
    /// Builds over `segments`; `n_range[m]` is the (smallest, largest) index of medium m over the
    /// visible band. Segments that never emit in the band are dropped.
    pub fn build(segments: Vec<EmittingSegment>, n_range: &[(f64, f64)]) -> SegmentTree {
        let mut items: Vec<(EmittingSegment, Bound)> = segments
            .into_iter()
            .enumerate()
            .filter_map(|(source, s)| {
                let &(n_min, n_max) = n_range.get(s.medium as usize)?;
                let b_max = s.beta_start.max(s.beta_end);
                let b_min = s.beta_start.min(s.beta_end);
                if !(b_max * n_max > 1.0) || !(s.length > 0.0) || !s.length.is_finite() {
                    return None;
                }
                // A spread cone (cone_spread) reaches up to its largest deflection beyond the range.
                let margin = s.scatter.max_deviation(s.dir, s.length) as f32;
                let theta_hi = (1.0 / (b_max * n_max)).acos() as f32 + margin;
                let theta_lo = if b_min * n_min > 1.0 {
                    ((1.0 / (b_min * n_min)).acos() as f32 - margin).max(0.0)
                } else {
                    0.0
                };
                let sin2 = 1.0 - 1.0 / (b_max * n_max * b_max * n_max);
                let power = (s.length as f64 * s.charge_e * s.charge_e * sin2) as f32;
                let end = s.start + s.dir * s.length;
                Some((
                    s,
                    Bound {
                        lo: s.start.min(end),
                        hi: s.start.max(end),
                        theta_lo,
                        theta_hi,
                        power,
                        source: source as u32,
                    },
                ))
            })
            .collect();
        let mut nodes = Vec::with_capacity(2 * items.len() / LEAF_SEGMENTS + 1);
        if !items.is_empty() {
            let len = items.len();
            build_node(&mut items, 0, len, &mut nodes);
        }
        SegmentTree {
            sources: items.iter().map(|(_, b)| b.source).collect(),
            segments: items.into_iter().map(|(s, _)| s).collect(),
            nodes,
        }
    }

    /// The index in the input of segment `i` (tree order): the light's own segment index.
    pub fn source(&self, i: usize) -> Option<usize> {
        self.sources.get(i).map(|&s| s as usize)
    }

    /// The segments in tree order.
    pub fn segments(&self) -> &[EmittingSegment] {
        &self.segments
    }

    /// Nodes in the tree (memory: 64 bytes each).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Descends the tree for the receiver `p` with `u.x`, then chooses among the leaf's segments with
    /// `u.y` in proportion to the irradiance `connect(i)` gives them (points and irradiance per
    /// wavelength).
    #[inline]
    pub fn sample(
        &self,
        p: Vec3,
        u: Vec2,
        connect: impl Fn(usize) -> ([Vec3; N_WAVELENGTHS], SampledSpectrum),
    ) -> Option<ConnectionSample> {
        let root = self.nodes.first()?;
        if !(importance(root, p) > 0.0) {
            return None;
        }
        let mut i = 0usize;
        let mut pmf = 1.0f64;
        let mut ux = u.x as f64;
        loop {
            let node = &self.nodes[i];
            if node.right == 0 {
                return self.sample_leaf(node, pmf, u.y, connect);
            }
            let (l, r) = (i + 1, node.right as usize);
            let (il, ir) = (
                importance(&self.nodes[l], p) as f64,
                importance(&self.nodes[r], p) as f64,
            );
            if !(il + ir > 0.0) {
                return None;
            }
            let pl = il / (il + ir);
            if ux < pl {
                ux = (ux / pl).min(1.0 - f64::EPSILON);
                pmf *= pl;
                i = l;
            } else {
                ux = ((ux - pl) / (1.0 - pl)).clamp(0.0, 1.0 - f64::EPSILON);
                pmf *= 1.0 - pl;
                i = r;
            }
        }
    }

    /// Chooses among a leaf's segments in proportion to their summed irradiance.
    #[inline]
    fn sample_leaf(
        &self,
        node: &Node,
        pmf: f64,
        u: f32,
        connect: impl Fn(usize) -> ([Vec3; N_WAVELENGTHS], SampledSpectrum),
    ) -> Option<ConnectionSample> {
        let mut found: [([Vec3; N_WAVELENGTHS], SampledSpectrum); LEAF_SEGMENTS] =
            [([Vec3::ZERO; N_WAVELENGTHS], SampledSpectrum::zero()); LEAF_SEGMENTS];
        let mut weights = [0.0f64; LEAF_SEGMENTS];
        let mut total = 0.0;
        let first = node.first as usize;
        for k in 0..node.count as usize {
            found[k] = connect(first + k);
            weights[k] = found[k].1 .0.iter().map(|&e| e as f64).sum();
            total += weights[k];
        }
        if !(total > 0.0) {
            return None;
        }
        let target = u as f64 * total;
        let mut acc = 0.0;
        let mut chosen = node.count as usize - 1;
        for (k, w) in weights.iter().enumerate().take(node.count as usize) {
            acc += w;
            if target < acc && *w > 0.0 {
                chosen = k;
                break;
            }
        }
        while !(weights[chosen] > 0.0) {
            chosen -= 1;
        }
        let (points, irradiance) = found[chosen];
        Some(ConnectionSample {
            points,
            irradiance,
            pmf: (pmf * weights[chosen] / total) as f32,
            segment: (first + chosen) as u32,
        })
    }

    /// The probability that [`SegmentTree::sample`] chooses segment `target` for `p`.
    pub fn pmf(
        &self,
        p: Vec3,
        target: usize,
        connect: impl Fn(usize) -> ([Vec3; N_WAVELENGTHS], SampledSpectrum),
    ) -> f32 {
        let Some(root) = self.nodes.first() else {
            return 0.0;
        };
        if !(importance(root, p) > 0.0) || target >= self.segments.len() {
            return 0.0;
        }
        let mut i = 0usize;
        let mut pmf = 1.0f64;
        loop {
            let node = &self.nodes[i];
            if node.right == 0 {
                let first = node.first as usize;
                let w = |k: usize| -> f64 { connect(k).1 .0.iter().map(|&e| e as f64).sum() };
                let total: f64 = (first..first + node.count as usize).map(w).sum();
                return if total > 0.0 {
                    (pmf * w(target) / total) as f32
                } else {
                    0.0
                };
            }
            let (l, r) = (i + 1, node.right as usize);
            let (il, ir) = (
                importance(&self.nodes[l], p) as f64,
                importance(&self.nodes[r], p) as f64,
            );
            if !(il + ir > 0.0) {
                return 0.0;
            }
            let right = &self.nodes[r];
            if target >= right.first as usize {
                pmf *= ir / (il + ir);
                i = r;
            } else {
                pmf *= il / (il + ir);
                i = l;
            }
        }
    }
}

/// Builds the node of `items[a..b]` (appended to `nodes`) and its children.
fn build_node(items: &mut [(EmittingSegment, Bound)], a: usize, b: usize, nodes: &mut Vec<Node>) {
    let slice = &items[a..b];
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    let (mut c_lo, mut c_hi) = (lo, hi);
    let mut theta_lo = f32::INFINITY;
    let mut theta_hi = 0.0f32;
    let mut power = 0.0f64;
    let mut dir_sum = Vec3::ZERO;
    for (s, bd) in slice {
        lo = lo.min(bd.lo);
        hi = hi.max(bd.hi);
        let c = 0.5 * (bd.lo + bd.hi);
        c_lo = c_lo.min(c);
        c_hi = c_hi.max(c);
        theta_lo = theta_lo.min(bd.theta_lo);
        theta_hi = theta_hi.max(bd.theta_hi);
        power += bd.power as f64;
        dir_sum += s.dir;
    }
    let n = slice.len() as f32;
    let (axis, cos_spread) = if dir_sum.length() > 1e-3 * n {
        let axis = dir_sum.normalize();
        let c = slice
            .iter()
            .map(|(s, _)| s.dir.dot(axis))
            .fold(1.0f32, f32::min);
        (axis, c)
    } else {
        (Vec3::Z, -1.0)
    };
    let index = nodes.len();
    nodes.push(Node {
        lo,
        hi,
        axis,
        cos_spread,
        theta_lo,
        theta_hi,
        power: power as f32,
        first: a as u32,
        count: (b - a) as u32,
        right: 0,
    });
    if b - a <= LEAF_SEGMENTS {
        return;
    }
    let extent = c_hi - c_lo;
    let axis_k = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mid = (b - a) / 2;
    let key = |it: &(EmittingSegment, Bound)| 0.5 * (it.1.lo[axis_k] + it.1.hi[axis_k]);
    items[a..b].select_nth_unstable_by(mid, |x, y| key(x).total_cmp(&key(y)));
    build_node(items, a, a + mid, nodes);
    let right = nodes.len() as u32;
    nodes[index].right = right;
    build_node(items, a + mid, b, nodes);
}

/// The node's importance for a receiver at `p` (see the module's documentation).
#[inline]
fn importance(node: &Node, p: Vec3) -> f32 {
    let c = 0.5 * (node.lo + node.hi);
    let r = 0.5 * (node.hi - node.lo).length() * (1.0 + 1e-5) + 1e-7;
    let v = p - c;
    let d2 = v.length_squared();
    if d2 > r * r && node.cos_spread > -1.0 {
        let d = d2.sqrt();
        let theta_b = (r / d).min(1.0).asin();
        let psi = (v.dot(node.axis) / d).clamp(-1.0, 1.0).acos();
        let theta_d = node.cos_spread.clamp(-1.0, 1.0).acos();
        let spread = theta_b + theta_d + ANGLE_MARGIN;
        if psi - spread > node.theta_hi || psi + spread < node.theta_lo {
            return 0.0;
        }
    }
    node.power / d2.max(r * r)
}
