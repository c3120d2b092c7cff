//! Meshes the blocks and resolves selections into a flat [`Model`].
use super::builder::{BlockSpec, LoadSpec, MeasureSpec, ModelBuilder, Selector, Side};
use super::pieces::{add_group, Group};
use super::types::*;
use crate::error::{FdemError, Result};
use std::collections::HashMap;

pub(super) fn assemble(b: &ModelBuilder) -> Result<Model> {
    check_overlaps(b)?;
    let mut m = Model {
        solids: b.solids.clone(),
        bodies: vec![],
        nodes: vec![],
        node_body: vec![],
        node_site: vec![],
        tris: vec![],
        tri_body: vec![],
        tri_free_edges: vec![],
        joints: vec![],
        loads: vec![],
        initial_factors: b.loads.iter().map(|l| l.1).collect(),
        phases: vec![],
        measures: vec![],
        numerics: b.numerics.clone(),
        histories: b.histories.clone(),
        history_start: b.history_starts()?,
    };
    let solid_of = |name: &str| b.solids.iter().position(|s| s.name == name).unwrap() as u32;
    let mut seen = std::collections::HashSet::new();
    for (id, spec) in b.blocks.iter().enumerate() {
        let group: Vec<(usize, &BlockSpec)> = match &spec.group {
            None => vec![(id, spec)],
            Some(g) if seen.insert(g.clone()) => b
                .blocks
                .iter()
                .enumerate()
                .filter(|(_, s)| s.group.as_deref() == Some(g))
                .collect(),
            Some(_) => continue,
        };
        let bond = spec
            .group
            .as_ref()
            .and_then(|g| b.bonds.iter().find(|(n, _, _)| n == g))
            .map(|(_, bed, head)| [solid_of(bed), solid_of(head)]);
        let solids = group.iter().map(|(_, s)| solid_of(&s.solid)).collect();
        add_group(
            &mut m,
            &Group {
                blocks: group,
                solids,
                bond,
            },
        )?;
    }
    let sup = b
        .supports
        .iter()
        .map(|s| resolve_motion(&m, s))
        .collect::<Result<Vec<_>>>()?;
    for (spec, _) in &b.loads {
        let l = match spec {
            LoadSpec::Gravity(g) => Load::Gravity(*g),
            LoadSpec::Pressure { on, pressure } => Load::Nodal(pressure_forces(&m, on, *pressure)?),
            LoadSpec::Force { on, force } => {
                let n = select(&m, on)?;
                let k = 1.0 / n.len() as f64;
                Load::Nodal(
                    n.iter()
                        .map(|&i| (i, [force[0] * k, force[1] * k]))
                        .collect(),
                )
            }
        };
        m.loads.push(l);
    }
    for (i, p) in b.phases.iter().enumerate() {
        let mut motions = if i == 0 { sup.clone() } else { vec![] };
        for s in &p.motions {
            motions.push(resolve_motion(&m, s)?);
        }
        m.phases.push(Phase {
            name: p.name.clone(),
            duration: p.duration,
            motions,
            ramps: p.ramps.clone(),
            mass_damping: p.mass_damping,
            stiffness_damping: p.stiffness_damping,
            velocity_ramp: p.velocity_ramp,
            until: p.until.clone(),
        });
    }
    if m.phases.is_empty() && !sup.is_empty() {
        return Err(FdemError::Invalid("the analysis has no phase".into()));
    }
    for (name, spec) in &b.measures {
        let kind = match spec {
            MeasureSpec::Reaction(s, d) => MeasureKind::Reaction(select(&m, s)?, *d),
            MeasureSpec::Displacement(s, d) => MeasureKind::Displacement(select(&m, s)?, *d),
            MeasureSpec::JointWork(s, kind) => {
                let mut touched = vec![false; m.nodes.len()];
                for n in select(&m, s)? {
                    touched[n as usize] = true;
                }
                // a kind the model has none of (units that cannot crack) measures 0
                MeasureKind::JointWork(
                    (0..m.joints.len())
                        .filter(|&j| m.joint_is(j, *kind))
                        .filter(|&j| m.joints[j].nodes.iter().any(|&n| touched[n as usize]))
                        .map(|j| j as u32)
                        .collect(),
                )
            }
        };
        m.measures.push(Measure {
            name: name.clone(),
            kind,
        });
    }
    // how far an auto scene was refined, in every curve and recording
    let auto = m
        .bodies
        .iter()
        .any(|b| b.fidelity == crate::model::Fidelity::Auto);
    if auto && !m.measures.iter().any(|x| x.name == FRACTURABLE_BLOCKS) {
        m.measures.push(Measure {
            name: FRACTURABLE_BLOCKS.into(),
            kind: MeasureKind::FracturableBlocks,
        });
    }
    Ok(m)
}

/// The column of [`MeasureKind::FracturableBlocks`].
pub const FRACTURABLE_BLOCKS: &str = "fracturable_blocks";

/// The first pair of blocks (in the order they were added) whose interiors overlap. Only
/// pairs whose bounding boxes meet are tested, found by a sweep along x: a wall of 23,000
/// units once took minutes with every pair tested.
fn check_overlaps(b: &ModelBuilder) -> Result<()> {
    let boxes: Vec<[f64; 4]> = b.blocks.iter().map(|k| k.outline.bounds()).collect();
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&i, &j| boxes[i][0].total_cmp(&boxes[j][0]));
    let mut pairs = vec![];
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j][0] > boxes[i][2] {
                break;
            }
            if boxes[j][1] <= boxes[i][3] && boxes[i][1] <= boxes[j][3] {
                pairs.push((i.min(j), i.max(j)));
            }
        }
    }
    pairs.sort_unstable();
    for (i, j) in pairs {
        let (p, q) = (&b.blocks[i].outline, &b.blocks[j].outline);
        if crate::geometry::interiors_overlap(p, q) {
            return Err(FdemError::Overlap {
                a: b.blocks[i].name.clone(),
                b: b.blocks[j].name.clone(),
            });
        }
    }
    Ok(())
}

fn body_box(m: &Model, body: usize) -> [f64; 4] {
    let r = &m.bodies[body].nodes;
    crate::geometry::bounds(&m.nodes[r.start as usize..r.end as usize])
}

fn on_side(p: [f64; 2], bb: [f64; 4], side: Side) -> bool {
    let tol = 1e-9 * (bb[2] - bb[0]).max(bb[3] - bb[1]);
    match side {
        Side::Bottom => (p[1] - bb[1]).abs() <= tol,
        Side::Top => (p[1] - bb[3]).abs() <= tol,
        Side::Left => (p[0] - bb[0]).abs() <= tol,
        Side::Right => (p[0] - bb[2]).abs() <= tol,
    }
}

/// Node ids matched by a selector, in increasing order; an empty match is an error.
pub fn select(m: &Model, s: &Selector) -> Result<Vec<u32>> {
    let mut out = vec![];
    for (bi, body) in m.bodies.iter().enumerate() {
        if s.body.as_ref().is_some_and(|n| *n != body.name)
            || s.tag.as_ref().is_some_and(|t| *t != body.tag)
            || s.name_prefix
                .as_ref()
                .is_some_and(|p| !body.name.starts_with(p.as_str()))
        {
            continue;
        }
        let bb = body_box(m, bi);
        for n in body.nodes.clone() {
            let p = m.nodes[n as usize];
            if let Some(r) = s.region {
                if p[0] < r[0] || p[0] > r[2] || p[1] < r[1] || p[1] > r[3] {
                    continue;
                }
            }
            if s.side.is_some_and(|side| !on_side(p, bb, side)) {
                continue;
            }
            out.push(n);
        }
    }
    if out.is_empty() {
        let mut hint = String::new();
        if let Some(name) = &s.body {
            if !m.bodies.iter().any(|b| &b.name == name) {
                let names: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).take(12).collect();
                let more = if m.bodies.len() > 12 { ", …" } else { "" };
                hint = format!(
                    " (there is no block `{name}`; blocks: {}{more})",
                    names.join(", ")
                );
            }
        }
        return Err(FdemError::EmptySelection(s.to_string(), hint));
    }
    Ok(out)
}

fn resolve_motion(m: &Model, s: &super::builder::MotionSpec) -> Result<Motion> {
    Ok(Motion {
        nodes: select(m, &s.nodes)?,
        dof: s.dof,
    })
}

/// Nodal forces of a uniform pressure on the outline edges whose both nodes are selected.
fn pressure_forces(m: &Model, on: &Selector, p: f64) -> Result<Vec<(u32, [f64; 2])>> {
    let sel = select(m, on)?;
    let chosen: std::collections::HashSet<u32> = sel.iter().copied().collect();
    let mut acc: std::collections::BTreeMap<u32, [f64; 2]> = Default::default();
    let mut edge_count: HashMap<(u32, u32), u32> = HashMap::new();
    // outline edges: for shared-node bodies an edge used once; for fracturable ones, edges of
    // boundary triangles with no crack element on them.
    let mut jointed = std::collections::HashSet::new();
    for j in &m.joints {
        jointed.insert((j.nodes[0], j.nodes[1]));
        jointed.insert((j.nodes[2], j.nodes[3]));
    }
    for t in &m.tris {
        for k in 0..3 {
            let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
            *edge_count.entry((a, b)).or_default() += 1;
        }
    }
    for (ti, t) in m.tris.iter().enumerate() {
        let th = m.bodies[m.tri_body[ti] as usize].thickness;
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let key = (a.min(b), a.max(b));
            if edge_count[&key] != 1 || jointed.contains(&(a, b)) || jointed.contains(&(b, a)) {
                continue;
            }
            if !(chosen.contains(&a) && chosen.contains(&b)) {
                continue;
            }
            let (pa, pb) = (m.nodes[a as usize], m.nodes[b as usize]);
            // outward normal of a counter-clockwise edge is (dy, −dx); pressure pushes inwards
            let (fx, fy) = (
                -(pb[1] - pa[1]) * p * th * 0.5,
                (pb[0] - pa[0]) * p * th * 0.5,
            );
            for n in [a, b] {
                let e = acc.entry(n).or_default();
                e[0] += fx;
                e[1] += fy;
            }
        }
    }
    if acc.is_empty() {
        return Err(FdemError::EmptySelection(
            format!("pressure edges of {on}"),
            " (a pressure acts on free outline edges: a side bonded to another block has none)"
                .into(),
        ));
    }
    Ok(acc.into_iter().collect())
}
