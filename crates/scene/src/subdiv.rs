//! Loop subdivision (Loop 1987) for `Shape "loopsubdiv"`: each level splits every triangle in four,
//! with the smoothing masks for interior and boundary vertices and edges. Shading normals are
//! area-weighted vertex normals of the final mesh.

use crate::description::Mesh;
use std::collections::HashMap;

/// An undirected edge, smaller index first.
fn key(a: u32, b: u32) -> (u32, u32) {
    if a < b {
        (a, b)
    } else {
        (b, a)
    }
}

fn add(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] + b[0] * s, a[1] + b[1] * s, a[2] + b[2] * s]
}

/// One level of subdivision.
///
/// Edges are kept in the order the triangles first name them (the map only finds them), so the new
/// vertices' order and every floating-point sum are the same on every run: the mesh, and with it
/// the scene hash, does not depend on the hasher's random seed.
fn level(pos: &[[f64; 3]], tris: &[u32]) -> (Vec<[f64; 3]>, Vec<u32>) {
    // Edge -> its index in `edges`: (edge, opposite vertices seen, count of faces).
    let mut edge_index: HashMap<(u32, u32), u32> = HashMap::with_capacity(tris.len());
    let mut edges: Vec<((u32, u32), [u32; 2], u32)> = Vec::with_capacity(tris.len());
    for t in tris.chunks_exact(3) {
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            let i = *edge_index.entry(key(a, b)).or_insert_with(|| {
                edges.push((key(a, b), [c, c], 0));
                (edges.len() - 1) as u32
            });
            let e = &mut edges[i as usize];
            if e.2 < 2 {
                e.1[e.2 as usize] = c;
            }
            e.2 += 1;
        }
    }
    let n = pos.len();
    let mut neighbour_sum = vec![[0.0; 3]; n];
    let mut valence = vec![0u32; n];
    let mut boundary_sum = vec![[0.0; 3]; n];
    let mut boundary_count = vec![0u32; n];
    for &((a, b), _, faces) in &edges {
        let (a, b) = (a as usize, b as usize);
        neighbour_sum[a] = add(neighbour_sum[a], pos[b], 1.0);
        neighbour_sum[b] = add(neighbour_sum[b], pos[a], 1.0);
        valence[a] += 1;
        valence[b] += 1;
        if faces == 1 {
            boundary_sum[a] = add(boundary_sum[a], pos[b], 1.0);
            boundary_sum[b] = add(boundary_sum[b], pos[a], 1.0);
            boundary_count[a] += 1;
            boundary_count[b] += 1;
        }
    }
    let mut out: Vec<[f64; 3]> = (0..n)
        .map(|v| {
            let p = pos[v];
            if boundary_count[v] > 0 {
                if boundary_count[v] == 2 {
                    add(p.map(|x| x * 0.75), boundary_sum[v], 0.125)
                } else {
                    p
                }
            } else if valence[v] > 0 {
                let k = valence[v] as f64;
                let beta = if valence[v] == 3 {
                    3.0 / 16.0
                } else {
                    3.0 / (8.0 * k)
                };
                add(p.map(|x| x * (1.0 - k * beta)), neighbour_sum[v], beta)
            } else {
                p
            }
        })
        .collect();
    // Edge i's new vertex is vertex n + i.
    for &((a, b), opp, faces) in &edges {
        let (pa, pb) = (pos[a as usize], pos[b as usize]);
        let p = if faces == 2 {
            add(
                add(pa, pb, 1.0).map(|x| x * 0.375),
                add(pos[opp[0] as usize], pos[opp[1] as usize], 1.0),
                0.125,
            )
        } else {
            add(pa, pb, 1.0).map(|x| x * 0.5)
        };
        out.push(p);
    }
    let mut new_tris = Vec::with_capacity(tris.len() * 4);
    for t in tris.chunks_exact(3) {
        let (a, b, c) = (t[0], t[1], t[2]);
        let vertex = |u, v| n as u32 + edge_index[&key(u, v)];
        let (ab, bc, ca) = (vertex(a, b), vertex(b, c), vertex(c, a));
        new_tris.extend_from_slice(&[a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca]);
    }
    (out, new_tris)
}

/// Subdivides a triangle mesh `levels` times; indices must be valid for `pos`.
pub(crate) fn loop_subdivide(pos: &[[f64; 3]], tris: &[u32], levels: u32) -> Mesh {
    let mut p = pos.to_vec();
    let mut t = tris.to_vec();
    for _ in 0..levels {
        let (np, nt) = level(&p, &t);
        p = np;
        t = nt;
    }
    let mut normals = vec![[0.0f64; 3]; p.len()];
    for f in t.chunks_exact(3) {
        let (a, b, c) = (p[f[0] as usize], p[f[1] as usize], p[f[2] as usize]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        for &i in f {
            normals[i as usize] = add(normals[i as usize], n, 1.0);
        }
    }
    let normals = normals
        .into_iter()
        .map(|n| {
            let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if l > 0.0 {
                n.map(|x| (x / l) as f32)
            } else {
                [0.0, 0.0, 1.0]
            }
        })
        .collect();
    Mesh {
        positions: p.into_iter().map(|q| q.map(|x| x as f32)).collect(),
        indices: t,
        normals: Some(normals),
        uvs: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tetrahedron_subdivides_towards_a_smaller_smooth_shape() {
        let pos = [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ];
        let tris = [0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2];
        let m = loop_subdivide(&pos, &tris, 2);
        assert_eq!(m.indices.len(), 4 * 16 * 3);
        // Closed mesh: V - E + F = 2, so V = 2 + F / 2.
        assert_eq!(m.positions.len(), 2 + 64 / 2);
        // Smoothing pulls the corners inwards.
        let r = m.positions[0].iter().map(|x| x * x).sum::<f32>().sqrt();
        assert!(r < 3f32.sqrt() * 0.9);
    }

    #[test]
    fn flat_boundary_stays_in_its_plane() {
        let pos = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let m = loop_subdivide(&pos, &[0, 1, 2, 0, 2, 3], 3);
        assert!(m.positions.iter().all(|p| p[2] == 0.0));
        assert_eq!(m.indices.len(), 2 * 64 * 3);
    }
}
