//! Contacts between triangles: candidates, sorted pairs, friction history, and their detection.
use crate::contact::{ContactGrid, ContactLaw, PairHistory, RigidInertia, SideInertia};
use crate::model::Model;

/// Contact state: candidates, sorted pairs and their friction history.
#[derive(Debug, Default, Clone)]
pub(crate) struct Contacts {
    pub candidate: Vec<bool>,
    /// Free (outline or broken) edges of each triangle, bit k for edge k→k+1.
    pub free_edges: Vec<u8>,
    /// Triangles around each mesh site.
    pub site_tri_start: Vec<u32>,
    pub site_tris: Vec<u32>,
    /// Triangles next to a broken crack element.
    pub opened: Vec<bool>,
    pub list: Vec<u32>,
    pub pairs: Vec<[u32; 2]>,
    /// Each pair's history: elastic slip and the touch of its dashpots.
    pub history: Vec<PairHistory>,
    pub forces: Vec<[f64; 12]>,
    /// Work of each pair's friction and dashpots in the last step (J).
    pub friction: Vec<[f64; 2]>,
    /// Normal force of each pair in the last step (N).
    pub normal: Vec<f64>,
    pub slot_start: Vec<u32>,
    pub slots: Vec<u32>,
    /// Fill cursor while building `slots`, kept to avoid allocating at each detection.
    pub fill: Vec<u32>,
    pub new_pairs: Vec<[u32; 2]>,
    pub new_history: Vec<PairHistory>,
    /// `(tri_a, tri_b, joint)` for every crack element, sorted.
    pub joined: Vec<(u32, u32, u32)>,
    /// Laws indexed by `solid_a * n_solids + solid_b`.
    pub laws: Vec<ContactLaw>,
    pub buffer: f64,
    pub drift: f64,
    pub dirty: bool,
    pub detections: u64,
    pub grid: Box<ContactGrid>,
    /// `1/m` of every node for the contact damping, 0 for a node held in both directions.
    pub node_inv_mass: Vec<f64>,
    /// The rigid body of each triangle (`u32::MAX`: deformable), and each rigid body's
    /// inertia, its centre kept current by the step.
    pub tri_rigid_body: Vec<u32>,
    pub rigid: Vec<RigidInertia>,
    /// Normal stiffness of each pair shared between its six nodes (N/m), from the last
    /// contact stage.
    pub stiffness: Vec<[f64; 6]>,
    /// The contact stiffness on every node and every rigid body in the last step (N/m):
    /// the contact modes that the dashpots damp.
    pub node_stiffness: Vec<f64>,
    pub rigid_stiffness: Vec<f64>,
}

/// What the dashpots see of each side: [`Contacts::node_inv_mass`],
/// [`Contacts::node_stiffness`], [`Contacts::tri_rigid_body`], [`Contacts::rigid`] and
/// [`Contacts::rigid_stiffness`].
pub(crate) type Inertias<'a> = (
    &'a [f64],
    &'a [f64],
    &'a [u32],
    &'a [RigidInertia],
    &'a [f64],
);

/// The inertia of triangle `t`'s side of a pair.
#[inline(always)]
pub(crate) fn side_inertia(
    tris: &[[u32; 3]],
    (node_inv_mass, node_stiffness, tri_rigid_body, rigid, rigid_stiffness): Inertias<'_>,
    t: usize,
) -> SideInertia {
    match tri_rigid_body[t] {
        u32::MAX => SideInertia::Nodes {
            inv_mass: tris[t].map(|n| node_inv_mass[n as usize]),
            stiffness: tris[t].map(|n| node_stiffness[n as usize]),
        },
        b => SideInertia::Rigid {
            inertia: rigid[b as usize],
            stiffness: rigid_stiffness[b as usize],
        },
    }
}

impl Contacts {
    /// Sums the pairs' stiffness on every node (in slot order) and on every rigid body,
    /// for the next step's dashpots.
    pub fn gather_stiffness(&mut self, rigid: &[super::arrays::RigidBody]) {
        let shares = self.stiffness.as_flattened();
        let nn = self.slot_start.len().saturating_sub(1);
        self.node_stiffness.resize(nn, 0.0);
        for (i, k) in self.node_stiffness.iter_mut().enumerate() {
            let (a, b) = (self.slot_start[i] as usize, self.slot_start[i + 1] as usize);
            *k = self.slots[a..b].iter().map(|&s| shares[s as usize]).sum();
        }
        self.rigid_stiffness.clear();
        for r in rigid {
            let k = self
                .node_stiffness
                .get(r.nodes.clone())
                .map_or(0.0, |k| k.iter().sum());
            self.rigid_stiffness.push(k);
        }
    }

    /// Sets the inverse masses seen by the contact damping from the nodes' masses and
    /// which directions are held: a node held in both directions, and a rigid body with
    /// a held node, do not yield.
    pub fn set_inertia(&mut self, m: &Model, a: &super::Arrays, held: &[[bool; 2]]) {
        self.node_inv_mass = a
            .inv_mass
            .iter()
            .zip(held)
            .map(|(&inv, h)| if h[0] && h[1] { 0.0 } else { inv })
            .collect();
        if self.tri_rigid_body.len() != m.tris.len() {
            let mut body_of = vec![u32::MAX; m.bodies.len()];
            let rigid_bodies = m.bodies.iter().enumerate();
            let rigid_bodies =
                rigid_bodies.filter(|(_, b)| b.fidelity == crate::model::Fidelity::Rigid);
            for (k, (b, _)) in rigid_bodies.enumerate() {
                body_of[b] = k as u32;
            }
            self.tri_rigid_body = m.tri_body.iter().map(|&b| body_of[b as usize]).collect();
        }
        self.node_stiffness.resize(m.nodes.len(), 0.0);
        self.rigid_stiffness.resize(a.rigid.len(), 0.0);
        let old = std::mem::take(&mut self.rigid);
        self.rigid = a
            .rigid
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let held_body = r.nodes.clone().any(|i| held[i][0] || held[i][1]);
                let centre = match old.get(k) {
                    Some(o) => o.centre,
                    None => r.nodes.clone().fold([0.0; 2], |c, i| {
                        let x = m.nodes[i];
                        [
                            c[0] + a.mass[i] * x[0] / r.mass,
                            c[1] + a.mass[i] * x[1] / r.mass,
                        ]
                    }),
                };
                let (inv_mass, inv_moment) = if held_body {
                    (0.0, 0.0)
                } else {
                    (1.0 / r.mass, 1.0 / r.moment.max(f64::MIN_POSITIVE))
                };
                RigidInertia {
                    inv_mass,
                    inv_moment,
                    centre,
                }
            })
            .collect();
    }

    /// Scales the normal and tangential penalty of solid pair `k` (`a · n + b`) by `factor`.
    pub fn scale_penalty(&mut self, k: usize, factor: f64) {
        let law = &mut self.laws[k];
        law.penalty *= factor;
        law.tangential *= factor;
    }

    /// Candidates (triangles touching the surface), laws and the crack-element map of the
    /// model; `h_min` sets the default buffer.
    pub fn new(m: &Model, h_min: f64) -> Self {
        let ns = m.solids.len();
        let mut laws = Vec::with_capacity(ns * ns);
        for a in &m.solids {
            for b in &m.solids {
                let p = m.numerics.contact_penalty_factor
                    * a.elastic.max_modulus().min(b.elastic.max_modulus());
                laws.push(ContactLaw {
                    penalty: p,
                    tangential: m.numerics.tangential_factor * p,
                    mu: a.friction.min(b.friction),
                    damping_ratio: m.numerics.contact_damping,
                    node_damping_ratio: m.numerics.node_contact_damping,
                });
            }
        }
        let mut joined: Vec<(u32, u32, u32)> = m
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.tris[0].min(j.tris[1]), j.tris[0].max(j.tris[1]), i as u32))
            .collect();
        joined.sort_unstable();
        let n_sites = m
            .node_site
            .iter()
            .map(|&s| s as usize + 1)
            .max()
            .unwrap_or(0);
        let (site_tri_start, site_tris) = super::arrays::csr(
            n_sites,
            m.tris
                .iter()
                .enumerate()
                .flat_map(|(i, t)| t.map(|n| (m.node_site[n as usize], i as u32))),
        );
        let mut surface = vec![false; n_sites];
        for (t, &mask) in m.tris.iter().zip(&m.tri_free_edges) {
            for k in 0..3 {
                if mask & (1 << k) != 0 {
                    surface[m.node_site[t[k] as usize] as usize] = true;
                    surface[m.node_site[t[(k + 1) % 3] as usize] as usize] = true;
                }
            }
        }
        // a triangle touching the surface, even at one vertex, can be a contact target
        let candidate: Vec<bool> = m
            .tris
            .iter()
            .map(|t| t.iter().any(|&n| surface[m.node_site[n as usize] as usize]))
            .collect();
        Contacts {
            list: (0..m.tris.len() as u32)
                .filter(|&i| candidate[i as usize])
                .collect(),
            opened: vec![false; candidate.len()],
            free_edges: m.tri_free_edges.clone(),
            site_tri_start,
            site_tris,
            candidate,
            joined,
            laws,
            buffer: m.numerics.contact_buffer.unwrap_or(0.1 * h_min),
            dirty: true,
            ..Default::default()
        }
    }

    /// Triangles on both sides of newly broken crack elements become contact candidates;
    /// whether any broke.
    pub fn open_faces_of_new_breaks(&mut self, m: &Model, new_break: &[bool]) -> bool {
        if !new_break.iter().any(|&b| b) {
            return false;
        }
        for (i, &fresh) in new_break.iter().enumerate() {
            if fresh {
                let j = &m.joints[i];
                for (t, first) in [(j.tris[0], j.nodes[0]), (j.tris[1], j.nodes[2])] {
                    let local = m.tris[t as usize].iter().position(|&n| n == first).unwrap();
                    self.free_edges[t as usize] |= 1 << local;
                }
                for n in [j.nodes[0], j.nodes[1]] {
                    let s = m.node_site[n as usize] as usize;
                    let around =
                        self.site_tri_start[s] as usize..self.site_tri_start[s + 1] as usize;
                    for &t in &self.site_tris[around] {
                        self.candidate[t as usize] = true;
                        self.opened[t as usize] = true;
                    }
                }
            }
        }
        let c = &self.candidate;
        self.list.clear();
        self.list
            .extend((0..c.len() as u32).filter(|&i| c[i as usize]));
        self.dirty = true;
        true
    }

    /// Stage 0: re-detects contact pairs when a crack opened or nodes may have
    /// travelled further than the buffer since the last detection.
    pub fn update(&mut self, m: &Model, x: &[[f64; 2]], broken: &[bool]) {
        if !(self.dirty || self.drift > self.buffer) {
            return;
        }
        let mut grid = std::mem::take(&mut self.grid);
        let mut new_pairs = std::mem::take(&mut self.new_pairs);
        {
            let this = &*self;
            let (tris, tri_body) = (&m.tris, &m.tri_body);
            let (joined, opened) = (&this.joined, &this.opened);
            let bodies = &m.bodies;
            let tri_box = |t: u32| {
                let n = tris[t as usize];
                let (a, b, d) = (x[n[0] as usize], x[n[1] as usize], x[n[2] as usize]);
                [
                    a[0].min(b[0]).min(d[0]),
                    a[1].min(b[1]).min(d[1]),
                    a[0].max(b[0]).max(d[0]),
                    a[1].max(b[1]).max(d[1]),
                ]
            };
            // Pairs joined by an intact crack element interact through it, not by contact.
            // Within one fracturable block, pairs interact across a broken element, or when
            // both sit next to opened faces; elastic blocks never touch themselves.
            let accept = |a: u32, b: u32| {
                let lo = joined.partition_point(|j| (j.0, j.1) < (a, b));
                let mut k = lo;
                while k < joined.len() && (joined[k].0, joined[k].1) == (a, b) {
                    if !broken[joined[k].2 as usize] {
                        return false;
                    }
                    k += 1;
                }
                let body = tri_body[a as usize];
                if body != tri_body[b as usize] {
                    return true;
                }
                bodies[body as usize].fidelity.cracks()
                    && (k > lo || opened[a as usize] && opened[b as usize])
            };
            grid.detect(&this.list, tri_box, this.buffer, accept, &mut new_pairs);
        }
        self.grid = grid;
        let tris = &m.tris;
        let c = self;
        c.dirty = false;
        c.drift = 0.0;
        c.detections += 1;
        // carry friction history over to pairs that persist (both lists sorted)
        c.new_history.clear();
        let mut k = 0;
        for p in &new_pairs {
            while k < c.pairs.len() && c.pairs[k] < *p {
                k += 1;
            }
            c.new_history
                .push(if k < c.pairs.len() && c.pairs[k] == *p {
                    c.history[k]
                } else {
                    PairHistory::default()
                });
        }
        std::mem::swap(&mut c.pairs, &mut new_pairs);
        std::mem::swap(&mut c.history, &mut c.new_history);
        c.new_pairs = new_pairs;
        c.forces.resize(c.pairs.len(), [0.0; 12]);
        c.stiffness.resize(c.pairs.len(), [0.0; 6]);
        c.friction.resize(c.pairs.len(), [0.0; 2]);
        c.normal.resize(c.pairs.len(), 0.0);
        // node → pair-slot map
        let nn = x.len();
        c.slot_start.clear();
        c.slot_start.resize(nn + 1, 0);
        for p in &c.pairs {
            for t in p {
                for n in tris[*t as usize] {
                    c.slot_start[n as usize + 1] += 1;
                }
            }
        }
        for i in 0..nn {
            c.slot_start[i + 1] += c.slot_start[i];
        }
        c.slots.clear();
        c.slots.resize(c.slot_start[nn] as usize, 0);
        c.fill.clear();
        c.fill.extend_from_slice(&c.slot_start[..nn]);
        for (pi, p) in c.pairs.iter().enumerate() {
            for (side, t) in p.iter().enumerate() {
                for (k, n) in tris[*t as usize].iter().enumerate() {
                    c.slots[c.fill[*n as usize] as usize] = (6 * pi + 3 * side + k) as u32;
                    c.fill[*n as usize] += 1;
                }
            }
        }
    }
}
