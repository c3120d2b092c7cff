//! Turns meshed blocks into nodes, triangles, crack elements and bonded joints.
use super::builder::BlockSpec;
use super::types::*;
use crate::error::{FdemError, Result};
use crate::geometry::{mesh_group, mesh_polygon, MeshPiece, Mesher};
use std::collections::HashMap;

/// Blocks meshed together: one block, or a bonded group whose facing edges share
/// their mesh vertices and are joined by crack elements of the bond's material.
pub(super) struct Group<'a> {
    pub blocks: Vec<(usize, &'a BlockSpec)>,
    pub solids: Vec<u32>,
    /// Materials of the bed and head joints between different blocks (a bonded group).
    pub bond: Option<[u32; 2]>,
}

fn mesh(g: &Group) -> Result<(MeshPiece, Vec<usize>)> {
    let (id, first) = g.blocks[0];
    let fail = |source| FdemError::Mesh {
        block: first.name.clone(),
        id,
        source,
    };
    if g.blocks.len() == 1 {
        let piece = mesh_polygon(&first.outline, first.mesher).map_err(fail)?;
        let n = piece.tris.len();
        return Ok((piece, vec![0; n]));
    }
    if g.blocks
        .iter()
        .any(|(_, b)| matches!(b.mesher, Mesher::Grid { .. }))
    {
        // structured blocks: mesh each on its own, then join and split T-junctions
        let mut pieces = Vec::with_capacity(g.blocks.len());
        for (id, b) in &g.blocks {
            pieces.push(
                mesh_polygon(&b.outline, b.mesher).map_err(|source| FdemError::Mesh {
                    block: b.name.clone(),
                    id: *id,
                    source,
                })?,
            );
        }
        return Ok(crate::geometry::merge_pieces(&pieces));
    }
    let size = g
        .blocks
        .iter()
        .map(|(_, b)| match b.mesher {
            Mesher::Delaunay { size } => size,
            Mesher::Grid { .. } => f64::INFINITY,
        })
        .fold(f64::INFINITY, f64::min);
    let polys: Vec<_> = g.blocks.iter().map(|(_, b)| b.outline.clone()).collect();
    mesh_group(&polys, size).map_err(fail)
}

/// An edge shared by two triangles of a piece: edge `k` of triangle `t` runs from vertex
/// `a` to `b`, edge `ka` of triangle `ta` from `b` to `a`.
struct InteriorEdge {
    t: usize,
    k: usize,
    ta: usize,
    ka: usize,
    a: u32,
    b: u32,
}

/// The interior edges of a piece, in the order the triangles meet them.
fn interior_edges(piece: &MeshPiece) -> Vec<InteriorEdge> {
    let mut open: HashMap<(u32, u32), (usize, usize)> = HashMap::new();
    let mut out = Vec::with_capacity(3 * piece.tris.len() / 2);
    for (t, tri) in piece.tris.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            match open.remove(&(b, a)) {
                Some((ta, ka)) => out.push(InteriorEdge { t, k, ta, ka, a, b }),
                None => {
                    open.insert((a, b), (t, k));
                }
            }
        }
    }
    out
}

/// Whether the edge `p`–`q` lies on one of `lines` (within 1e-9 m of a segment).
fn on_crack_line(lines: &[[[f64; 2]; 2]], p: [f64; 2], q: [f64; 2]) -> bool {
    let near = |x: [f64; 2], [a, b]: [[f64; 2]; 2]| {
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let l2 = ex * ex + ey * ey;
        let s = (((x[0] - a[0]) * ex + (x[1] - a[1]) * ey) / l2).clamp(0.0, 1.0);
        (a[0] + s * ex - x[0]).hypot(a[1] + s * ey - x[1]) <= 1e-9
    };
    lines.iter().any(|&l| near(p, l) && near(q, l))
}

/// Whether the interior edge `a`–`b` of block `k` of the group is a crack element: every
/// interior edge of a fracturable block, or only those on its crack lines.
fn cracks_at(g: &Group, piece: &MeshPiece, k: usize, a: u32, b: u32) -> bool {
    let spec = g.blocks[k].1;
    spec.fidelity.cracks()
        && spec.crack_lines.as_ref().is_none_or(|lines| {
            on_crack_line(lines, piece.points[a as usize], piece.points[b as usize])
        })
}

/// The corner `3 t + j` that stands for each triangle corner: corners of one block joined
/// across an interior edge that is not a crack element share a node (union–find).
fn shared_corners(g: &Group, piece: &MeshPiece, labels: &[usize]) -> Vec<u32> {
    let mut rep: Vec<u32> = (0..3 * piece.tris.len() as u32).collect();
    fn find(rep: &mut [u32], mut c: u32) -> u32 {
        while rep[c as usize] != c {
            rep[c as usize] = rep[rep[c as usize] as usize];
            c = rep[c as usize];
        }
        c
    }
    for e in interior_edges(piece) {
        let l = labels[e.t];
        if labels[e.ta] != l || !g.blocks[l].1.fidelity.cracks() {
            continue;
        }
        if cracks_at(g, piece, l, e.a, e.b) {
            continue;
        }
        // edge k of t runs a → b, edge ka of ta runs b → a
        let pairs = [
            (3 * e.t + e.k, 3 * e.ta + (e.ka + 1) % 3),
            (3 * e.t + (e.k + 1) % 3, 3 * e.ta + e.ka),
        ];
        for (c0, c1) in pairs {
            let (r0, r1) = (find(&mut rep, c0 as u32), find(&mut rep, c1 as u32));
            rep[r0.max(r1) as usize] = r0.min(r1);
        }
    }
    (0..rep.len() as u32).map(|c| find(&mut rep, c)).collect()
}

/// Refuses a crack line that no edge of its block's mesh lies on: it would crack nowhere.
fn check_crack_lines(m: &Model, g: &Group, first_joint: usize) -> Result<()> {
    let first_body = m.bodies.len() - g.blocks.len();
    for (k, (id, spec)) in g.blocks.iter().enumerate() {
        let Some(lines) = &spec.crack_lines else {
            continue;
        };
        let body = (first_body + k) as u32;
        for l in lines {
            let meshed = m.joints[first_joint..].iter().any(|j| {
                m.tri_body[j.tris[0] as usize] == body
                    && m.tri_body[j.tris[1] as usize] == body
                    && on_crack_line(
                        std::slice::from_ref(l),
                        m.nodes[j.nodes[0] as usize],
                        m.nodes[j.nodes[1] as usize],
                    )
            });
            if !meshed {
                return Err(FdemError::Invalid(format!(
                    "block `{}` (id {id}): the crack line ({}, {})–({}, {}) lies on no edge of its mesh: put it on a grid line, or mesh the block finer",
                    spec.name, l[0][0], l[0][1], l[1][0], l[1][1]
                )));
            }
        }
    }
    Ok(())
}

/// Meshes a group and appends its bodies to the model.
pub(super) fn add_group(m: &mut Model, g: &Group) -> Result<()> {
    let (piece, labels) = mesh(g)?;
    let corner_rep = if g.blocks.iter().any(|(_, b)| b.crack_lines.is_some()) {
        shared_corners(g, &piece, &labels)
    } else {
        vec![]
    };
    let site0 = m.node_site.iter().map(|&s| s + 1).max().unwrap_or(0);
    // global triangle id of each piece triangle
    let mut global = vec![0u32; piece.tris.len()];
    for (k, (id, spec)) in g.blocks.iter().enumerate() {
        let (n0, t0) = (m.nodes.len() as u32, m.tris.len() as u32);
        let body = m.bodies.len() as u32;
        // a node per mesh vertex (elastic, rigid), per triangle corner (fracturable), or
        // per group of corners joined across edges off the crack lines
        let mut node_of: HashMap<u32, u32> = HashMap::new();
        let partial = spec.fidelity.cracks() && spec.crack_lines.is_some();
        for (t, tri) in piece
            .tris
            .iter()
            .enumerate()
            .filter(|(t, _)| labels[*t] == k)
        {
            let mut nodes = [0u32; 3];
            for (j, &v) in tri.iter().enumerate() {
                let key = if partial {
                    Some(corner_rep[3 * t + j])
                } else if !spec.fidelity.cracks() {
                    Some(v)
                } else {
                    None
                };
                let existing = key.and_then(|c| node_of.get(&c).copied());
                nodes[j] = existing.unwrap_or_else(|| {
                    let n = m.nodes.len() as u32;
                    m.nodes.push(piece.points[v as usize]);
                    m.node_body.push(body);
                    m.node_site.push(site0 + v);
                    if let Some(c) = key {
                        node_of.insert(c, n);
                    }
                    n
                });
            }
            global[t] = m.tris.len() as u32;
            m.tris.push(nodes);
            m.tri_body.push(body);
            m.tri_free_edges.push(0);
        }
        if m.tris.len() as u32 == t0 {
            return Err(FdemError::Invalid(format!(
                "block `{}` (id {id}) received no triangles",
                spec.name
            )));
        }
        m.bodies.push(Body {
            name: spec.name.clone(),
            tag: spec.tag.clone(),
            solid: g.solids[k],
            fidelity: spec.fidelity,
            thickness: spec.thickness,
            axes: spec.axes,
            nodes: n0..m.nodes.len() as u32,
            tris: t0..m.tris.len() as u32,
        });
    }
    // edges: crack elements inside fracturable blocks, bonds between blocks, outline otherwise
    let first_joint = m.joints.len();
    let mut paired = vec![[false; 3]; piece.tris.len()];
    for InteriorEdge { t, k, ta, ka, a, b } in interior_edges(&piece) {
        paired[t][k] = true;
        paired[ta][ka] = true;
        let (la, lb) = (labels[ta], labels[t]);
        let solid = if la != lb {
            let Some([bed, head]) = g.bond else { continue };
            let (p, q) = (piece.points[a as usize], piece.points[b as usize]);
            if (q[0] - p[0]).abs() >= (q[1] - p[1]).abs() {
                bed
            } else {
                head
            }
        } else if cracks_at(g, &piece, la, a, b) {
            g.solids[la]
        } else {
            continue;
        };
        let (ga, gb) = (global[ta] as usize, global[t] as usize);
        let nodes = [
            m.tris[ga][ka],
            m.tris[ga][(ka + 1) % 3],
            m.tris[gb][k],
            m.tris[gb][(k + 1) % 3],
        ];
        let (p, q) = (m.nodes[nodes[0] as usize], m.nodes[nodes[1] as usize]);
        m.joints.push(Joint {
            nodes,
            tris: [ga as u32, gb as u32],
            solid,
            length: (q[0] - p[0]).hypot(q[1] - p[1]),
        });
    }
    check_crack_lines(m, g, first_joint)?;
    // in node order, like the triangles: a thread's share of the crack elements then
    // touches mostly the nodes it integrates (found in the mesh's order, they spread
    // over the whole group)
    m.joints[first_joint..].sort_by_key(|j| j.nodes.iter().min().copied());
    if g.bond.is_some() && g.blocks.len() > 1 {
        let mut bonded = vec![false; g.blocks.len()];
        let first_body = m.bodies.len() - g.blocks.len();
        for j in &m.joints {
            let (a, b) = (
                m.tri_body[j.tris[0] as usize] as usize,
                m.tri_body[j.tris[1] as usize] as usize,
            );
            if a != b && a >= first_body && b >= first_body {
                bonded[a - first_body] = true;
                bonded[b - first_body] = true;
            }
        }
        if let Some(k) = bonded.iter().position(|&b| !b) {
            let (id, spec) = g.blocks[k];
            return Err(FdemError::Invalid(format!(
                "block `{}` (id {id}) is in bonded group `{}` but touches no other block of it: move it, or leave it out of the group",
                spec.name,
                spec.group.as_deref().unwrap_or("")
            )));
        }
    }
    for (t, p) in paired.iter().enumerate() {
        let mask: u8 = (0..3).map(|k| ((!p[k]) as u8) << k).sum();
        m.tri_free_edges[global[t] as usize] = mask;
    }
    Ok(())
}
