//! The built geometry of a scene and its ray queries.

use std::ops::Range;

use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{face_forward, Vec3};
use cherenkov_core::ray::Ray;
use cherenkov_core::SurfaceHit;

use crate::aabb::Aabb;
use crate::primset::{HitRec, Instance, Item, PrimSet, ShapeRec};
use crate::traversal_ray::TraversalRay;

/// A few world primitives and the box around them ([`Geometry::primitive_list`]), tested one by
/// one by [`Geometry::intersect_among`].
#[derive(Clone, Debug)]
pub struct PrimitiveList {
    /// The primitives.
    items: Vec<Item>,
    /// The box around them (empty for none).
    bounds: Aabb,
}

impl PrimitiveList {
    /// Whether the list holds no primitive.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
}

/// Everything that answers ray queries for a scene: a two-level BVH over the world's primitives and
/// the instances of object prototypes, each prototype with its own BVH built once.
///
/// Primitive ids: the world's primitives are numbered `0..primitive_count()` in the order of
/// `scene.shapes` (see [`Geometry::shape_primitives`]); primitives of prototypes are numbered after
/// them, and a hit through an instance reports the prototype primitive's id (shared by all instances,
/// never carrying a light: pbrt does not support area lights on instances).
#[derive(Clone, Debug)]
pub struct Geometry {
    /// World primitives and instances.
    pub(crate) world: PrimSet,
    /// One set per object prototype.
    pub(crate) protos: Vec<PrimSet>,
    /// Placed prototypes.
    pub(crate) instances: Vec<Instance>,
    /// Per-shape records (world shapes, then prototype shapes).
    pub(crate) shapes: Vec<ShapeRec>,
    /// Global primitive ids of each world shape.
    pub(crate) shape_prims: Vec<Range<u32>>,
    /// Global primitive ids of each shape of each object prototype.
    pub(crate) proto_shape_prims: Vec<Vec<Range<u32>>>,
    /// Where each world primitive lives in the world set.
    pub(crate) prim_items: Vec<Item>,
    /// Area light of each world primitive, or `NONE`.
    pub(crate) lights: Vec<u32>,
    /// World-space area of each world primitive.
    pub(crate) areas: Vec<f32>,
    /// Number of primitive ids in prototypes.
    pub(crate) proto_prim_count: u32,
    /// Non-fatal problems met while building.
    pub(crate) warnings: Vec<String>,
}

impl Geometry {
    /// Closest hit in `(0, ray.t_max)`.
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceHit> {
        let r = TraversalRay::new(ray.o, ray.d);
        if !r.is_valid() || !(ray.t_max > 0.0) {
            return None;
        }
        let mut t_max = ray.t_max;
        let mut rec = HitRec::default();
        let hit = self.world.bvh.traverse(&r, &mut t_max, false, |i, t| {
            self.hit_world_item(i, &r, t, &mut rec, false)
        });
        hit.then(|| self.surface_hit(&rec))
    }

    /// True if anything is hit in `(0, ray.t_max)`; stops at the first hit found.
    pub fn occluded(&self, ray: &Ray) -> bool {
        let r = TraversalRay::new(ray.o, ray.d);
        if !r.is_valid() || !(ray.t_max > 0.0) {
            return false;
        }
        let mut t_max = ray.t_max;
        let mut rec = HitRec::default();
        self.world.bvh.traverse(&r, &mut t_max, true, |i, t| {
            self.hit_world_item(i, &r, t, &mut rec, true)
        })
    }

    /// The world primitives `prims` (ids that are not world primitives are left out) with the box
    /// around them, for [`intersect_among`](Self::intersect_among).
    pub fn primitive_list(&self, prims: &[u32]) -> PrimitiveList {
        let items: Vec<Item> = prims
            .iter()
            .filter_map(|&p| self.prim_items.get(p as usize).copied())
            .collect();
        let bounds = items
            .iter()
            .fold(Aabb::EMPTY, |b, &it| b.union(&self.world.item_box(it)));
        PrimitiveList { items, bounds }
    }

    /// Closest hit in `(0, ray.t_max)` among the primitives of `list` only, tested one by one
    /// after their box: for a few primitives, such as a scene's emitters, much cheaper than
    /// [`intersect`](Self::intersect), and with it an [`occluded`](Self::occluded) query up to the
    /// hit answers "does this ray reach an emitter first" without a closest-hit query over the
    /// scene.
    pub fn intersect_among(&self, ray: &Ray, list: &PrimitiveList) -> Option<SurfaceHit> {
        let r = TraversalRay::new(ray.o, ray.d);
        if !r.is_valid() || !(ray.t_max > 0.0) || !list.bounds.may_meet(&r, ray.t_max) {
            return None;
        }
        let mut t_max = ray.t_max;
        let mut rec = HitRec::default();
        let mut hit = false;
        for &item in &list.items {
            hit |= self.world.hit(item, &r, &mut t_max, &mut rec);
        }
        hit.then(|| self.surface_hit(&rec))
    }

    /// Closest hit found by testing every primitive (no BVH): the reference the BVH is tested
    /// against. Slow; not for rendering.
    pub fn intersect_brute_force(&self, ray: &Ray) -> Option<SurfaceHit> {
        let r = TraversalRay::new(ray.o, ray.d);
        if !r.is_valid() || !(ray.t_max > 0.0) {
            return None;
        }
        let mut t_max = ray.t_max;
        let mut rec = HitRec::default();
        let mut hit = false;
        for i in 0..self.world.items.len() as u32 {
            if let Item::Instance(k) = self.world.items[i as usize] {
                let inst = &self.instances[k as usize];
                let proto = &self.protos[inst.proto as usize];
                let pr = TraversalRay::new(inst.xf.inv_point(r.o), inst.xf.inv_vector(r.d));
                for j in 0..proto.items.len() as u32 {
                    if proto.hit_item(j, &pr, &mut t_max, &mut rec) {
                        rec.inst = k;
                        hit = true;
                    }
                }
            } else {
                hit |= self.world.hit_item(i, &r, &mut t_max, &mut rec);
            }
        }
        hit.then(|| self.surface_hit(&rec))
    }

    #[inline(always)]
    fn hit_world_item(
        &self,
        i: u32,
        r: &TraversalRay,
        t_max: &mut f32,
        rec: &mut HitRec,
        any_hit: bool,
    ) -> bool {
        if self.world.tris_only {
            return self.world.hit_tri(i, r, t_max, rec);
        }
        match self.world.items[i as usize] {
            Item::Instance(k) => {
                let inst = &self.instances[k as usize];
                let proto = &self.protos[inst.proto as usize];
                let pr = TraversalRay::new(inst.xf.inv_point(r.o), inst.xf.inv_vector(r.d));
                let hit = proto
                    .bvh
                    .traverse(&pr, t_max, any_hit, |j, t| proto.hit_item(j, &pr, t, rec));
                if hit {
                    rec.inst = k;
                }
                hit
            }
            _ => self.world.hit_item(i, r, t_max, rec),
        }
    }

    /// Turns the recorded closest hit into the full surface record, in world space.
    fn surface_hit(&self, rec: &HitRec) -> SurfaceHit {
        // Built in place: the set's record is the result, with `t` and `light` filled in here.
        if rec.inst == NONE {
            let mut s = self.world.local_surface(rec, &self.shapes);
            s.t = rec.t;
            s.light = self.lights.get(s.prim as usize).copied().unwrap_or(NONE);
            s
        } else {
            let inst = &self.instances[rec.inst as usize];
            let mut s = self.protos[inst.proto as usize].local_surface(rec, &self.shapes);
            s.t = rec.t;
            s.p = inst.xf.point(s.p);
            s.ng = inst.xf.normal(s.ng).normalize_or_zero();
            s.ns = face_forward(inst.xf.normal(s.ns).normalize_or_zero(), s.ng);
            s.dpdu = inst.xf.vector(s.dpdu);
            s
        }
    }

    /// World bounds (min, max); both zero for an empty scene.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let b = self.world.bounds;
        if b.is_empty() {
            (Vec3::ZERO, Vec3::ZERO)
        } else {
            (b.min, b.max)
        }
    }

    /// Number of world primitives (the ids lights can be attached to).
    pub fn primitive_count(&self) -> usize {
        self.prim_items.len()
    }

    /// Number of primitive ids used by object prototypes (numbered after the world's).
    pub fn prototype_primitive_count(&self) -> usize {
        self.proto_prim_count as usize
    }

    /// Number of instances placed in the world.
    pub fn instance_count(&self) -> usize {
        self.instances.len()
    }

    /// Global primitive ids made from `scene.shapes[shape]` (empty for invisible or unknown shapes).
    pub fn shape_primitives(&self, shape: usize) -> Range<u32> {
        self.shape_prims.get(shape).cloned().unwrap_or(0..0)
    }

    /// Global primitive ids made from `scene.objects[object].shapes[shape]` (shared by all instances;
    /// empty for invisible or unknown shapes).
    pub fn prototype_shape_primitives(&self, object: usize, shape: usize) -> Range<u32> {
        self.proto_shape_prims
            .get(object)
            .and_then(|o| o.get(shape))
            .cloned()
            .unwrap_or(0..0)
    }

    /// Attaches area light `light` to world primitive `prim` (reported as `SurfaceHit::light`);
    /// ids outside the world's primitives are ignored.
    pub fn set_primitive_light(&mut self, prim: u32, light: u32) {
        if let Some(l) = self.lights.get_mut(prim as usize) {
            *l = light;
        }
    }

    /// The area light of world primitive `prim`, or `NONE`.
    pub fn primitive_light(&self, prim: u32) -> u32 {
        self.lights.get(prim as usize).copied().unwrap_or(NONE)
    }

    /// World-space area of world primitive `prim` (0 for other ids).
    pub fn primitive_area(&self, prim: u32) -> f32 {
        self.areas.get(prim as usize).copied().unwrap_or(0.0)
    }

    /// Non-fatal problems met while building (unsupported alpha textures, ...), each with its location.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
}
