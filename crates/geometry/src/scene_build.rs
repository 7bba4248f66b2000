//! Building the geometry from a scene description: shapes to world- or prototype-space primitives,
//! prototypes to their own BVHs, instances and world primitives into the top-level BVH.

use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_scene::{FloatTex, Loc, Mesh, Scene, ShapeDesc, ShapeKind, Transform};

use crate::aabb::Aabb;
use crate::affine::Affine;
use crate::error::GeometryError;
use crate::geometry::Geometry;
use crate::primset::{Instance, Item, QuadricPrim, SetBuilder, ShapeRec, Tri};
use crate::shapes::quadric::{phi_max_radians, Quadric};
use crate::shapes::triangle;

/// Largest number of primitive ids (one is kept free for `NONE`).
const MAX_PRIMS: u64 = u32::MAX as u64 - 1;

fn err(loc: &Loc, message: impl Into<String>) -> GeometryError {
    GeometryError {
        loc: loc.clone(),
        message: message.into(),
    }
}

impl Geometry {
    /// Builds the geometry of `scene`: fails on shapes, transforms or instances it cannot use.
    pub fn from_scene(scene: &Scene) -> Result<Geometry, GeometryError> {
        let mut ctx = BuildCtx::default();
        let mut world = SetBuilder::default();
        let mut shape_prims = Vec::with_capacity(scene.shapes.len());
        for sd in &scene.shapes {
            let start = ctx.next_prim;
            ctx.add_shape(&mut world, sd)?;
            shape_prims.push(start as u32..ctx.next_prim as u32);
        }
        let world_prims = ctx.next_prim as u32;

        let mut protos = Vec::with_capacity(scene.objects.len());
        let mut proto_shape_prims = Vec::with_capacity(scene.objects.len());
        ctx.in_prototype = true;
        for obj in &scene.objects {
            let mut b = SetBuilder::default();
            let mut ranges = Vec::with_capacity(obj.shapes.len());
            for sd in &obj.shapes {
                let start = ctx.next_prim;
                ctx.add_shape(&mut b, sd)?;
                ranges.push(start as u32..ctx.next_prim as u32);
            }
            protos.push(b.finish(&ctx.shapes));
            proto_shape_prims.push(ranges);
        }

        let mut instances = Vec::new();
        for inst in &scene.instances {
            let Some(proto) = protos.get(inst.object as usize) else {
                return Err(err(
                    &inst.loc,
                    format!("instance of unknown object prototype {}", inst.object),
                ));
            };
            let xf = Affine::from_transform(&inst.transform).map_err(|m| err(&inst.loc, m))?;
            if proto.is_empty() {
                continue;
            }
            let corners = proto.bounds.corners().map(|c| xf.point(c));
            let b = Aabb::from_points(&corners).padded();
            world.instances.push((instances.len() as u32, b));
            instances.push(Instance {
                proto: inst.object,
                xf,
            });
        }

        let world = world.finish(&ctx.shapes);
        let mut prim_items = vec![Item::Quadric(0); world_prims as usize];
        let mut areas = vec![0.0f32; world_prims as usize];
        for (k, t) in world.tris.iter().enumerate() {
            prim_items[t.prim as usize] = Item::Tri(k as u32);
            let [p0, p1, p2] = world.tri_positions(t);
            areas[t.prim as usize] = triangle::area(p0, p1, p2);
        }
        for (k, q) in world.quadrics.iter().enumerate() {
            prim_items[q.prim as usize] = Item::Quadric(k as u32);
            areas[q.prim as usize] = quadric_world_area(q);
        }
        Ok(Geometry {
            world,
            protos,
            instances,
            shapes: ctx.shapes,
            shape_prims,
            proto_shape_prims,
            prim_items,
            lights: vec![NONE; world_prims as usize],
            areas,
            proto_prim_count: ctx.next_prim as u32 - world_prims,
            warnings: ctx.warnings,
        })
    }
}

/// World-space area of a placed quadric: exact for similarity transforms, otherwise the mean area
/// scale over a stratified grid of object-space points (sampled uniformly by object area).
pub(crate) fn quadric_world_area(q: &QuadricPrim) -> f32 {
    let a = q.q.object_area();
    if let Some(s) = q.xf.similarity {
        return a * s * s;
    }
    const N: usize = 64;
    let mut sum = 0.0f64;
    for i in 0..N {
        for j in 0..N {
            let u = Vec2::new((i as f32 + 0.5) / N as f32, (j as f32 + 0.5) / N as f32);
            let p = q.q.sample_point(u);
            sum += q.xf.area_scale(q.q.surface(p).n) as f64;
        }
    }
    a * (sum / (N * N) as f64) as f32
}

/// State shared by every set while building.
#[derive(Default)]
struct BuildCtx {
    shapes: Vec<ShapeRec>,
    next_prim: u64,
    warnings: Vec<String>,
    /// Shapes being added belong to an object prototype (alpha is not applied there).
    in_prototype: bool,
}

impl BuildCtx {
    /// Adds one scene shape to `set` (nothing if it is invisible).
    fn add_shape(&mut self, set: &mut SetBuilder, sd: &ShapeDesc) -> Result<(), GeometryError> {
        match &sd.alpha {
            Some(FloatTex::Value(a)) if *a <= 0.0 => return Ok(()),
            // Partial and textured alpha of world shapes is applied by the renderer's ray queries
            // (it evaluates textures); here such shapes are ordinary primitives.
            Some(_) if self.in_prototype => self.warnings.push(format!(
                "{}: alpha on a shape inside an object prototype is not supported; the shape is opaque",
                sd.loc
            )),
            _ => {}
        }
        let xf = Affine::from_transform(&sd.transform).map_err(|m| err(&sd.loc, m))?;
        let shape = self.shapes.len() as u32;
        let flip = sd.reverse_orientation ^ xf.swaps_handedness;
        let mut rec = ShapeRec {
            material: sd.material,
            flip,
            normals: false,
            uvs: false,
        };
        match &sd.kind {
            ShapeKind::Mesh(mesh) => {
                let n_tris = (mesh.indices.len() / 3) as u64;
                if self.next_prim + n_tris > MAX_PRIMS {
                    return Err(err(&sd.loc, "too many primitives"));
                }
                add_mesh(
                    set,
                    mesh,
                    &sd.transform,
                    sd.reverse_orientation,
                    shape,
                    self.next_prim,
                )
                .map_err(|m| err(&sd.loc, m))?;
                rec.normals = mesh.normals.is_some();
                rec.uvs = mesh.uvs.is_some();
                self.next_prim += n_tris;
            }
            kind => {
                if self.next_prim + 1 > MAX_PRIMS {
                    return Err(err(&sd.loc, "too many primitives"));
                }
                let q = quadric(kind).map_err(|m| err(&sd.loc, m))?;
                set.quadrics.push(QuadricPrim {
                    q,
                    xf,
                    flip,
                    prim: self.next_prim as u32,
                    shape,
                });
                self.next_prim += 1;
            }
        }
        self.shapes.push(rec);
        Ok(())
    }
}

/// Checks an analytic shape's parameters and clamps them as pbrt does.
fn quadric(kind: &ShapeKind) -> Result<Quadric, String> {
    let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
    match *kind {
        ShapeKind::Sphere {
            radius,
            zmin,
            zmax,
            phimax,
        } => {
            if !finite(&[radius, zmin, zmax, phimax]) || !(radius > 0.0) {
                return Err(format!(
                    "sphere needs a positive finite radius (got {radius})"
                ));
            }
            Ok(Quadric::sphere(radius, zmin, zmax, phimax))
        }
        ShapeKind::Disk {
            height,
            radius,
            inner_radius,
            phimax,
        } => {
            let valid = finite(&[height, radius, inner_radius, phimax])
                && radius > 0.0
                && inner_radius >= 0.0
                && inner_radius < radius;
            if !valid {
                return Err(format!(
                    "disk needs 0 <= innerradius < radius (got {inner_radius}, {radius})"
                ));
            }
            Ok(Quadric::Disk {
                height,
                radius,
                inner_radius,
                phi_max: phi_max_radians(phimax),
            })
        }
        ShapeKind::Cylinder {
            radius,
            zmin,
            zmax,
            phimax,
        } => {
            if !finite(&[radius, zmin, zmax, phimax]) || !(radius > 0.0) {
                return Err(format!(
                    "cylinder needs a positive finite radius (got {radius})"
                ));
            }
            Ok(Quadric::Cylinder {
                radius,
                zmin: zmin.min(zmax),
                zmax: zmin.max(zmax),
                phi_max: phi_max_radians(phimax),
            })
        }
        ShapeKind::Mesh(_) => Err("internal: a mesh is not a quadric".into()),
    }
}

/// Transforms a mesh into set space and appends it. Vertex normals are transformed as normals and,
/// as in pbrt-v4, negated under `ReverseOrientation`.
fn add_mesh(
    set: &mut SetBuilder,
    mesh: &Mesh,
    tr: &Transform,
    reverse: bool,
    shape: u32,
    first_prim: u64,
) -> Result<(), String> {
    let nv = mesh.positions.len();
    if !mesh.indices.len().is_multiple_of(3) {
        return Err(format!(
            "mesh has {} indices, not a multiple of 3",
            mesh.indices.len()
        ));
    }
    if let Some(&bad) = mesh.indices.iter().find(|&&i| i as usize >= nv) {
        return Err(format!("mesh index {bad} is out of range ({nv} vertices)"));
    }
    if mesh.normals.as_ref().is_some_and(|n| n.len() != nv) {
        return Err("mesh has a different number of normals and positions".into());
    }
    if mesh.uvs.as_ref().is_some_and(|n| n.len() != nv) {
        return Err("mesh has a different number of uvs and positions".into());
    }
    if set.positions.len() + nv > u32::MAX as usize {
        return Err("mesh has too many vertices".into());
    }
    let base = set.positions.len();
    set.positions.reserve(nv);
    for p in &mesh.positions {
        let w = tr.point([p[0] as f64, p[1] as f64, p[2] as f64]);
        let w = Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32);
        if !w.is_finite() {
            set.positions.truncate(base);
            return Err("mesh has a non-finite vertex position".into());
        }
        set.positions.push(w);
    }
    if let Some(ns) = &mesh.normals {
        set.normals.resize(base, Vec3::ZERO);
        for n in ns {
            let w = tr.normal([n[0] as f64, n[1] as f64, n[2] as f64]);
            let len = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            let s = if len > 0.0 && len.is_finite() {
                if reverse {
                    -1.0 / len
                } else {
                    1.0 / len
                }
            } else {
                0.0
            };
            set.normals.push(Vec3::new(
                (w[0] * s) as f32,
                (w[1] * s) as f32,
                (w[2] * s) as f32,
            ));
        }
    }
    if let Some(uvs) = &mesh.uvs {
        set.uvs.resize(base, Vec2::ZERO);
        set.uvs.extend(uvs.iter().map(|uv| {
            let v = Vec2::from_array(*uv);
            if v.is_finite() {
                v
            } else {
                Vec2::ZERO
            }
        }));
    }
    set.tris.reserve(mesh.indices.len() / 3);
    for (k, c) in mesh.indices.chunks_exact(3).enumerate() {
        set.tris.push(Tri {
            v: [c[0] + base as u32, c[1] + base as u32, c[2] + base as u32],
            prim: (first_prim + k as u64) as u32,
            shape,
        });
    }
    Ok(())
}
