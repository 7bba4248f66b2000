//! A set of primitives with its BVH: the world, or one object prototype.
//!
//! Triangle data is stored once per set, in the set's space (world space for the world, prototype
//! space for a prototype): positions in one flat array, renumbered in the order the leaf-ordered
//! triangles first use them so that a leaf's vertices sit close together, three indices per
//! triangle, and optional per-vertex normals and uvs parallel to the positions.

use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{face_forward, Vec2, Vec3};
use cherenkov_core::SurfaceHit;

use crate::aabb::Aabb;
use crate::affine::Affine;
use crate::bvh::{self, Bvh};
use crate::shapes::quadric::Quadric;
use crate::shapes::triangle::{self, DEFAULT_UV};
use crate::traversal_ray::TraversalRay;

/// What a scene shape contributes to every hit on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ShapeRec {
    /// `ShapeDesc::material`.
    pub material: u32,
    /// Reverse orientation XOR the transform swaps handedness.
    pub flip: bool,
    /// The mesh has vertex normals.
    pub normals: bool,
    /// The mesh has vertex uvs.
    pub uvs: bool,
}

/// One triangle: vertex indices into its set's arrays, global primitive id, shape record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Tri {
    /// Vertex indices.
    pub v: [u32; 3],
    /// Global primitive id.
    pub prim: u32,
    /// Index into the shape records.
    pub shape: u32,
}

/// Per-triangle surface data that does not depend on the hit point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TriPre {
    /// Winding normal, flipped per the shape ([`triangle::winding_normal`]).
    pub ng: Vec3,
    /// dp/du ([`triangle::dpdu`] of the mesh's uvs, or of pbrt's default uvs).
    pub dpdu: Vec3,
}

/// An analytic shape placed by its transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct QuadricPrim {
    /// The shape in object space.
    pub q: Quadric,
    /// Object to set space.
    pub xf: Affine,
    /// Reverse orientation XOR the transform swaps handedness.
    pub flip: bool,
    /// Global primitive id.
    pub prim: u32,
    /// Index into the shape records.
    pub shape: u32,
}

/// A placed copy of a prototype.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Instance {
    /// Index of the prototype set.
    pub proto: u32,
    /// Prototype to world.
    pub xf: Affine,
}

/// What a BVH item of a set is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Item {
    /// Index into the set's triangles.
    Tri(u32),
    /// Index into the set's quadrics.
    Quadric(u32),
    /// Index into the geometry's instances (world set only).
    Instance(u32),
}

/// The closest hit found so far, in the space of the set that holds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HitRec {
    /// Ray parameter.
    pub t: f32,
    /// The item hit, in its set.
    pub item: Item,
    /// The instance through which it was hit, or `NONE` for the world set.
    pub inst: u32,
    /// Barycentrics (triangles) or the object-space point (quadrics).
    pub data: Vec3,
}

impl Default for HitRec {
    fn default() -> Self {
        HitRec {
            t: f32::INFINITY,
            item: Item::Quadric(0),
            inst: NONE,
            data: Vec3::ZERO,
        }
    }
}

/// Surface quantities of a hit or a sampled point in set space: the world's record itself, so that
/// the surface at a hit is written once, straight into the query's result. Its `t` is 0 and its
/// `light` is `NONE`; the query fills both in.
pub(crate) type LocalSurface = SurfaceHit;

/// Primitives, their storage and their BVH.
#[derive(Clone, Debug, Default)]
pub(crate) struct PrimSet {
    /// The hierarchy over `items`.
    pub bvh: Bvh,
    /// Items in leaf order.
    pub items: Vec<Item>,
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals, parallel to `positions` (empty if no mesh has any).
    pub normals: Vec<Vec3>,
    /// Vertex uvs, parallel to `positions` (empty if no mesh has any).
    pub uvs: Vec<Vec2>,
    /// Triangles in leaf order.
    pub tris: Vec<Tri>,
    /// Per triangle (parallel to `tris`): its vertex positions, read by the intersection test
    /// without going through the vertex indices.
    pub tri_p: Vec<[Vec3; 3]>,
    /// Per triangle (parallel to `tris`): what the surface at a hit needs that does not depend on
    /// where the triangle is hit, computed once at build (the same numbers the hit would compute).
    pub tri_pre: Vec<TriPre>,
    /// Analytic shapes in leaf order.
    pub quadrics: Vec<QuadricPrim>,
    /// Every item is a triangle, so item `i` (leaf order) is triangle `i`.
    pub tris_only: bool,
    /// Bounds of everything in the set.
    pub bounds: Aabb,
}

impl PrimSet {
    /// True if the set holds nothing.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Vertex positions of a triangle.
    #[inline(always)]
    pub fn tri_positions(&self, t: &Tri) -> [Vec3; 3] {
        let p = &self.positions;
        [p[t.v[0] as usize], p[t.v[1] as usize], p[t.v[2] as usize]]
    }

    /// The box of a triangle or quadric item (empty for an instance), as the BVH build boxes it.
    pub fn item_box(&self, item: Item) -> Aabb {
        match item {
            Item::Tri(k) => Aabb::from_points(&self.tri_p[k as usize]),
            Item::Quadric(k) => quadric_box(&self.quadrics[k as usize]),
            Item::Instance(_) => Aabb::EMPTY,
        }
    }

    /// Tests item `i` (leaf order) unless it is an instance; records a hit closer than `*t_max`.
    /// In a set of triangles only, item `i` is triangle `i`, tested without reading the item.
    #[inline(always)]
    pub fn hit_item(&self, i: u32, r: &TraversalRay, t_max: &mut f32, rec: &mut HitRec) -> bool {
        if self.tris_only {
            return self.hit_tri(i, r, t_max, rec);
        }
        self.hit(self.items[i as usize], r, t_max, rec)
    }

    /// Tests triangle `k`; records a hit closer than `*t_max`.
    #[inline(always)]
    pub fn hit_tri(&self, k: u32, r: &TraversalRay, t_max: &mut f32, rec: &mut HitRec) -> bool {
        let [p0, p1, p2] = self.tri_p[k as usize];
        match triangle::intersect(r, p0, p1, p2, *t_max) {
            Some(h) => {
                *t_max = h.t;
                *rec = HitRec {
                    t: h.t,
                    item: Item::Tri(k),
                    inst: NONE,
                    data: Vec3::from_array(h.b),
                };
                true
            }
            None => false,
        }
    }

    /// Tests one item unless it is an instance; records a hit closer than `*t_max`.
    #[inline(always)]
    pub fn hit(&self, item: Item, r: &TraversalRay, t_max: &mut f32, rec: &mut HitRec) -> bool {
        match item {
            Item::Tri(k) => self.hit_tri(k, r, t_max, rec),
            Item::Quadric(k) => {
                let q = &self.quadrics[k as usize];
                let o = q.xf.inv_point(r.o);
                let d = q.xf.inv_vector(r.d);
                match q.q.intersect(o, d, *t_max) {
                    Some(h) => {
                        *t_max = h.t;
                        *rec = HitRec {
                            t: h.t,
                            item: Item::Quadric(k),
                            inst: NONE,
                            data: h.p,
                        };
                        true
                    }
                    None => false,
                }
            }
            Item::Instance(_) => false,
        }
    }

    /// Surface at barycentrics `b` of triangle `k`, oriented per pbrt-v4: the winding normal,
    /// flipped by `flip`, then moved to the side of the interpolated vertex normal when there is one.
    pub fn tri_surface(&self, k: u32, b: Vec3, shapes: &[ShapeRec]) -> LocalSurface {
        let t = &self.tris[k as usize];
        let s = &shapes[t.shape as usize];
        let p = self.tri_p[k as usize];
        let pre = &self.tri_pre[k as usize];
        let pos = p[0] * b.x + p[1] * b.y + p[2] * b.z;
        let mut ng = pre.ng;
        let uv = if s.uvs {
            t.v.map(|v| self.uvs[v as usize])
        } else {
            DEFAULT_UV
        };
        let dpdu = pre.dpdu;
        let mut ns = ng;
        if s.normals {
            let n = t.v.map(|v| self.normals[v as usize]);
            let ni = n[0] * b.x + n[1] * b.y + n[2] * b.z;
            if ni.length_squared() > 0.0 {
                ns = ni.normalize();
                ng = face_forward(ng, ns);
            }
        }
        LocalSurface {
            t: 0.0,
            p: pos,
            ng,
            ns,
            uv: uv[0] * b.x + uv[1] * b.y + uv[2] * b.z,
            dpdu,
            prim: t.prim,
            material: s.material,
            light: NONE,
        }
    }

    /// Surface at object-space point `p_obj` of quadric `k`.
    pub fn quadric_surface(&self, k: u32, p_obj: Vec3, shapes: &[ShapeRec]) -> LocalSurface {
        let q = &self.quadrics[k as usize];
        let s = q.q.surface(p_obj);
        let n_obj = if q.flip { -s.n } else { s.n };
        let ng = q.xf.normal(n_obj).normalize_or_zero();
        LocalSurface {
            t: 0.0,
            p: q.xf.point(p_obj),
            ng,
            ns: ng,
            uv: s.uv,
            dpdu: q.xf.vector(s.dpdu),
            prim: q.prim,
            material: shapes[q.shape as usize].material,
            light: NONE,
        }
    }

    /// Surface of the recorded hit, in set space.
    pub fn local_surface(&self, rec: &HitRec, shapes: &[ShapeRec]) -> LocalSurface {
        match rec.item {
            Item::Tri(k) => self.tri_surface(k, rec.data, shapes),
            Item::Quadric(k) => self.quadric_surface(k, rec.data, shapes),
            Item::Instance(_) => unreachable_surface(),
        }
    }
}

/// Instance items never reach surface evaluation (their hits are recorded in the prototype's set);
/// should one arrive, a zero record is returned rather than a panic.
fn unreachable_surface() -> LocalSurface {
    LocalSurface {
        t: 0.0,
        p: Vec3::ZERO,
        ng: Vec3::Z,
        ns: Vec3::Z,
        uv: Vec2::ZERO,
        dpdu: Vec3::X,
        prim: NONE,
        material: NONE,
        light: NONE,
    }
}

/// Collects a set's primitives before its BVH is built.
#[derive(Clone, Debug, Default)]
pub(crate) struct SetBuilder {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals (shorter than positions until padded).
    pub normals: Vec<Vec3>,
    /// Vertex uvs (shorter than positions until padded).
    pub uvs: Vec<Vec2>,
    /// Triangles in input order.
    pub tris: Vec<Tri>,
    /// Quadrics in input order.
    pub quadrics: Vec<QuadricPrim>,
    /// Instances (index into the geometry's list, world box).
    pub instances: Vec<(u32, Aabb)>,
}

impl SetBuilder {
    /// Builds the BVH, reorders items into leaf order and renumbers vertices by first use; `shapes`
    /// are the shape records the triangles refer to (their orientation is precomputed).
    pub fn finish(mut self, shapes: &[ShapeRec]) -> PrimSet {
        let any_normals = !self.normals.is_empty();
        let any_uvs = !self.uvs.is_empty();
        if any_normals {
            self.normals.resize(self.positions.len(), Vec3::ZERO);
        }
        if any_uvs {
            self.uvs.resize(self.positions.len(), Vec2::ZERO);
        }
        let mut items =
            Vec::with_capacity(self.tris.len() + self.quadrics.len() + self.instances.len());
        let mut boxes = Vec::with_capacity(items.capacity());
        for (i, t) in self.tris.iter().enumerate() {
            let p = t.v.map(|v| self.positions[v as usize]);
            items.push(Item::Tri(i as u32));
            boxes.push(Aabb::from_points(&p));
        }
        for (i, q) in self.quadrics.iter().enumerate() {
            items.push(Item::Quadric(i as u32));
            boxes.push(quadric_box(q));
        }
        for &(k, b) in &self.instances {
            items.push(Item::Instance(k));
            boxes.push(b);
        }
        let bounds = boxes.iter().fold(Aabb::EMPTY, |a, b| a.union(b));
        let (bvh, order) = bvh::build(&boxes);

        let mut tris = Vec::with_capacity(self.tris.len());
        let mut quadrics = Vec::with_capacity(self.quadrics.len());
        let mut leaf_items = Vec::with_capacity(items.len());
        let mut remap = vec![u32::MAX; self.positions.len()];
        let mut positions = Vec::with_capacity(self.positions.len());
        let mut normals = Vec::new();
        let mut uvs = Vec::new();
        for &o in &order {
            match items[o as usize] {
                Item::Tri(i) => {
                    let mut t = self.tris[i as usize];
                    for v in t.v.iter_mut() {
                        let old = *v as usize;
                        if remap[old] == u32::MAX {
                            remap[old] = positions.len() as u32;
                            positions.push(self.positions[old]);
                            if any_normals {
                                normals.push(self.normals[old]);
                            }
                            if any_uvs {
                                uvs.push(self.uvs[old]);
                            }
                        }
                        *v = remap[old];
                    }
                    leaf_items.push(Item::Tri(tris.len() as u32));
                    tris.push(t);
                }
                Item::Quadric(i) => {
                    leaf_items.push(Item::Quadric(quadrics.len() as u32));
                    quadrics.push(self.quadrics[i as usize]);
                }
                inst @ Item::Instance(_) => leaf_items.push(inst),
            }
        }
        let tri_p: Vec<[Vec3; 3]> = tris
            .iter()
            .map(|t| t.v.map(|v| positions[v as usize]))
            .collect();
        let tri_pre = tris
            .iter()
            .zip(&tri_p)
            .map(|(t, p)| {
                let s = shapes.get(t.shape as usize);
                let flip = s.is_some_and(|s| s.flip);
                let uv = if s.is_some_and(|s| s.uvs) && !uvs.is_empty() {
                    t.v.map(|v| uvs[v as usize])
                } else {
                    DEFAULT_UV
                };
                let ng = triangle::winding_normal(p[0], p[1], p[2], flip);
                TriPre {
                    ng,
                    dpdu: triangle::dpdu(*p, uv, ng),
                }
            })
            .collect();
        PrimSet {
            bvh,
            items: leaf_items,
            positions,
            normals,
            uvs,
            tris,
            tri_p,
            tri_pre,
            tris_only: quadrics.is_empty() && self.instances.is_empty(),
            quadrics,
            bounds,
        }
    }
}

/// The box of a placed quadric: its object box's corners in set space, padded.
fn quadric_box(q: &QuadricPrim) -> Aabb {
    let (lo, hi) = q.q.object_bounds();
    let corners = Aabb { min: lo, max: hi }.corners().map(|c| q.xf.point(c));
    Aabb::from_points(&corners).padded()
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;

    /// A builder with `n` random triangles (one shape record).
    fn triangles(n: u32) -> SetBuilder {
        let mut r = Pcg32::new(6, 1);
        let mut b = SetBuilder::default();
        for i in 0..n {
            for _ in 0..3 {
                b.positions
                    .push(Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 4.0);
            }
            b.tris.push(Tri {
                v: [3 * i, 3 * i + 1, 3 * i + 2],
                prim: i,
                shape: 0,
            });
        }
        b
    }

    const SHAPES: [ShapeRec; 1] = [ShapeRec {
        material: 0,
        flip: false,
        normals: false,
        uvs: false,
    }];

    #[test]
    fn a_set_of_triangles_only_numbers_items_as_triangles() {
        let set = triangles(300).finish(&SHAPES);
        assert!(set.tris_only);
        for (i, item) in set.items.iter().enumerate() {
            assert_eq!(*item, Item::Tri(i as u32));
        }
        // The item's test and the triangle's test agree (the fast path skips the item).
        let mut r = Pcg32::new(2, 2);
        let mut hits = 0;
        for _ in 0..2000 {
            let o = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 4.0;
            let d = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) - 0.5;
            let ray = TraversalRay::new(o, d);
            for i in 0..set.items.len() as u32 {
                let (mut ta, mut tb) = (f32::INFINITY, f32::INFINITY);
                let (mut ra, mut rb) = (HitRec::default(), HitRec::default());
                let a = set.hit(set.items[i as usize], &ray, &mut ta, &mut ra);
                let b = set.hit_item(i, &ray, &mut tb, &mut rb);
                assert_eq!((a, ta, ra), (b, tb, rb));
                hits += a as usize;
            }
        }
        assert!(hits > 1000, "{hits}");
    }

    #[test]
    fn a_set_with_a_quadric_or_an_instance_is_not_triangles_only() {
        let mut with_sphere = triangles(5);
        with_sphere.quadrics.push(QuadricPrim {
            q: Quadric::sphere(1.0, -1.0, 1.0, 360.0),
            xf: Affine::from_transform(&cherenkov_scene::Transform::IDENTITY).unwrap(),
            flip: false,
            prim: 5,
            shape: 0,
        });
        let set = with_sphere.finish(&SHAPES);
        assert!(!set.tris_only);
        assert_eq!(
            set.items
                .iter()
                .filter(|i| matches!(i, Item::Quadric(_)))
                .count(),
            1
        );
        let mut with_instance = triangles(5);
        with_instance.instances.push((
            0,
            Aabb {
                min: Vec3::ZERO,
                max: Vec3::ONE,
            },
        ));
        assert!(!with_instance.finish(&SHAPES).tris_only);
        assert!(triangles(0).finish(&SHAPES).tris_only);
    }
}
