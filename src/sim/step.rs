//! One explicit step: every stage is one call.
use super::arrays::{any_slot, gather, CHUNK};
use super::ledger::Partial;
use super::selective::{Prescribed, ALONE};
use super::team::{for_each_chunk, Chunks, Cuts};
use super::Simulation;

/// Largest fraction of its element size a node may move in one step before the run
/// is declared unstable.
pub(crate) const MAX_STEP_MOTION: f64 = 0.05;

impl Simulation {
    /// Advances one time step (central difference). Returns the node that moved too
    /// far, if the step went unstable.
    pub fn step(&mut self) -> Result<(), String> {
        self.lap(0);
        self.contacts
            .update(&self.model, &self.state.x, &self.state.joint_broken);
        self.lap(1);
        self.triangle_forces(true);
        self.lap(2);
        self.joint_forces();
        self.insert_cracks();
        self.follow_promotions();
        self.lap(3);
        self.contact_forces();
        self.lap(4);
        if self.arrays.keeps_previous() {
            let st = &mut self.state;
            st.x_prev.copy_from_slice(&st.x);
            st.v_prev.copy_from_slice(&st.v);
        }
        let coefficients = self.update_coefficients();
        self.gather_for_groups_or_ties(coefficients);
        self.lap(5);
        self.integrate(coefficients);
        self.move_rigid_bodies();
        self.book_joint_work();
        self.lap(6);
        let r = self.account_step();
        self.lap(7);
        r
    }

    /// Advances `n` steps with the pool's other workers kept as a team between them (as a
    /// run does); stops at the first unstable step.
    pub fn steps(&mut self, n: u64) -> Result<(), String> {
        super::team::with_team(|| (0..n).try_for_each(|_| self.step()))
    }

    /// Adds the time since the last lap to stage `k` when stage timing is on.
    #[inline(always)]
    fn lap(&mut self, k: usize) {
        if let Some(c) = &mut self.clock {
            let now = std::time::Instant::now();
            c.seconds[k] += (now - c.last).as_secs_f64();
            c.last = now;
        }
    }

    /// Gravity per unit inertial mass, `g / s` (the nodal masses are scaled by the mass
    /// scaling `s`; gravity acts on the real mass), plus the mass damping's pull towards
    /// the ground's velocity, `α v_g` (mass damping acts on `v − v_g`), and `(c_v, c_f)`
    /// of the velocity update `v' = c_v v + c_f f/m`: the central difference with mass
    /// damping α solved for v'.
    fn update_coefficients(&self) -> ([f64; 2], (f64, f64)) {
        let (dt, s) = (self.kick_step(), self.model.numerics.mass_scaling);
        let alpha = self.loading.mass_damping;
        let pull = self.loading.ground_pull();
        let g = [
            self.loading.gravity[0] / s + pull[0],
            self.loading.gravity[1] / s + pull[1],
        ];
        let c = (
            (1.0 - 0.5 * alpha * dt) / (1.0 + 0.5 * alpha * dt),
            dt / (1.0 + 0.5 * alpha * dt),
        );
        (g, c)
    }

    /// Stage 4: with tied nodes or selective mass, every node's forces are gathered first
    /// and then each group's sums (a group may span chunks).
    /// `(g, c)` are [`Self::update_coefficients`].
    fn gather_for_groups_or_ties(&mut self, (g, c): ([f64; 2], (f64, f64))) {
        if self.ties.on && !self.selective.on {
            self.gather_for_ties(g);
        }
        if self.selective.on {
            self.gather_for_groups(g, c);
        }
        if self.ties.on {
            let sel = &self.selective;
            self.ties.sum_groups(sel.on.then_some(&sel.f[..]));
        }
    }

    /// Stage 5: gathers forces per node, applies supports and mass damping, updates
    /// velocities and positions, and sums the works of the step per fixed-size chunk.
    /// `(g, (c_v, c_f))` are [`Self::update_coefficients`].
    pub(crate) fn integrate(&mut self, (g, (c_v, c_f)): ([f64; 2], (f64, f64))) {
        let dt = self.dt;
        let (alpha, vf) = (self.loading.mass_damping, self.loading.velocity_factor);
        // the mass damping's pull towards the ground (in `g`): booked as mass damping, not
        // as external work
        let pull = self.loading.ground_pull();
        let ground_v = self.loading.ground_velocity;
        let load = &self.loading;
        let (inv_dt, inv_kick) = (1.0 / dt, 1.0 / self.kick_step());
        let (a, c, ties, sel) = (&self.arrays, &self.contacts, &self.ties, &self.selective);
        let beta = sel.beta;
        let super::State {
            x,
            v,
            reaction,
            tri_f,
            joint_f,
            ..
        } = &mut self.state;
        let (tri_f, joint_f) = (&*tri_f, &*joint_f);
        let partials = &mut self.ledger.partials;
        let (mass, hi2, chunk_hi2) = (&a.mass, &a.h_inv2, &a.chunk_h_inv2);
        // a tied node moves with its group: the group's force over the group's mass
        let inv_mass = if ties.on { &ties.inv_mass } else { &a.inv_mass };
        let (fext, pres, tv) = (&load.f_ext, &load.prescribed, &load.target_v);
        let (pair_f, pair_slot_start, pair_slots) = (&c.forces, &c.slot_start, &c.slots);
        let chunks = (
            Chunks::new(x, CHUNK),
            Chunks::new(v, CHUNK),
            Chunks::new(reaction, CHUNK),
            Chunks::new(partials, 1),
        );
        let ext_chunk = &load.ext_chunk;
        for_each_chunk(chunks, |c, (xc, vc, rc, part)| {
            let mut p = Partial::default();
            let gather_at = a.chunk_gather(c);
            // chunks without external forces or contacts skip those arrays (a zero force
            // adds the same bits as the array's zeros would)
            let nodes = c * CHUNK..c * CHUNK + xc.len();
            let (loaded, touching) = (ext_chunk[c], any_slot(pair_slot_start, nodes));
            for k in 0..xc.len() {
                let i = c * CHUNK + k;
                let m = mass[i];
                let fe = if loaded {
                    [fext[i][0] + m * g[0], fext[i][1] + m * g[1]]
                } else {
                    [0.0 + m * g[0], 0.0 + m * g[1]]
                };
                let (f, fj, fc) = if ties.on {
                    // with selective mass too, the groups' gather serves both
                    let (f, fj, fc) = if sel.on {
                        (&sel.f, &sel.f_joint, &sel.f_contact)
                    } else {
                        (&ties.f, &ties.f_joint, &ties.f_contact)
                    };
                    let own = if ties.is_tied(i) {
                        ties.group_f[ties.root[i] as usize]
                    } else {
                        f[i]
                    };
                    (own, fj[i], fc[i])
                } else if sel.on {
                    (sel.f[i], sel.f_joint[i], sel.f_contact[i])
                } else {
                    let ft = gather_at.triangles(tri_f, i);
                    let fj = gather_at.joints(joint_f, k, i);
                    let fc = if touching {
                        gather(pair_slot_start, pair_slots, pair_f, i)
                    } else {
                        [0.0; 2]
                    };
                    let f = [ft[0] + fj[0] + fc[0] + fe[0], ft[1] + fj[1] + fc[1] + fe[1]];
                    (f, fj, fc)
                };
                let v0 = vc[k];
                let group = if sel.on { sel.group_of[i] } else { ALONE };
                let vn = if group != ALONE && pres[i] == [false; 2] {
                    // selective mass: M⁻¹ f of the group
                    let acc = sel.acceleration(group as usize, f, inv_mass[i]);
                    [c_v * v0[0] + c_f * acc[0], c_v * v0[1] + c_f * acc[1]]
                } else if pres[i] == [false; 2] {
                    // the common case, without branches per direction
                    let im = inv_mass[i];
                    [c_v * v0[0] + c_f * f[0] * im, c_v * v0[1] + c_f * f[1] * im]
                } else {
                    // prescribed directions; a group member's reaction carries the group's
                    // coupling, its free direction the group's acceleration
                    let acc =
                        (group != ALONE).then(|| sel.acceleration(group as usize, f, inv_mass[i]));
                    std::array::from_fn(|d| {
                        if pres[i][d] {
                            let vn = tv[i][d] * vf;
                            // the mass damping's pull acts on free directions only
                            rc[k][d] = m * (vn - v0[d]) * inv_kick - (f[d] - m * pull[d]);
                            if acc.is_some() {
                                let a_p = (vn - c_v * v0[d]) / c_f;
                                rc[k][d] += sel.reaction_coupling(group as usize, d, m, a_p);
                            }
                            p.w_sup += rc[k][d] * (0.5 * (v0[d] + vn));
                            vn
                        } else if let Some(acc) = acc {
                            c_v * v0[d] + c_f * acc[d]
                        } else {
                            c_v * v0[d] + c_f * f[d] * inv_mass[i]
                        }
                    })
                };
                let avg = [0.5 * (v0[0] + vn[0]), 0.5 * (v0[1] + vn[1])];
                if alpha > 0.0 {
                    for d in 0..2 {
                        // the pull `m α v_g` in `fe` is no load; on a free direction the
                        // damper to the moving ground dissipates `α m (v − v_g)²` and the
                        // ground puts in `−α m (v − v_g) v_g` through it
                        let drag = m * pull[d] * avg[d];
                        p.w_ext -= drag;
                        if !pres[i][d] {
                            let ground = m * pull[d] * ground_v[d];
                            p.w_mass += alpha * m * avg[d] * avg[d] - 2.0 * drag + ground;
                            p.w_ext += ground - drag;
                        }
                    }
                }
                let speed2 = vn[0] * vn[0] + vn[1] * vn[1];
                if group != ALONE {
                    // β m (|v|² − |v̄_g|²): the relative motion's extra kinetic energy and
                    // mass-damping power, which sum over the group to β Σ m |v − v̄_g|²
                    let g = group as usize;
                    let (vg0, vg1) = (sel.velocity_before[g], sel.velocity_after[g]);
                    let gavg = [0.5 * (vg0[0] + vg1[0]), 0.5 * (vg0[1] + vg1[1])];
                    let sq = |u: [f64; 2]| u[0] * u[0] + u[1] * u[1];
                    p.kinetic += 0.5 * beta * m * (speed2 - sq(vg1));
                    p.w_mass += alpha * beta * m * (sq(avg) - sq(gavg));
                }
                xc[k] = [xc[k][0] + dt * vn[0], xc[k][1] + dt * vn[1]];
                vc[k] = vn;
                // works as powers (W); the step's dt multiplies the chunk sums
                let power = |f: [f64; 2]| f[0] * avg[0] + f[1] * avg[1];
                p.w_joint += power(fj);
                p.w_contact += power(fc);
                p.w_ext += power(fe);
                p.kinetic += 0.5 * m * speed2;
                p.vmax = p.vmax.max(speed2);
            }
            // motion per step over element size, squared: bounded for the chunk by its
            // fastest node and smallest element, node by node only when that bound fails
            p.worst = p.vmax * chunk_hi2[c];
            let limit2 = (MAX_STEP_MOTION * inv_dt) * (MAX_STEP_MOTION * inv_dt);
            if !(p.worst <= limit2 && p.kinetic.is_finite()) {
                (p.worst, p.worst_node) = fastest_over_size(vc, &hi2[c * CHUNK..], c * CHUNK);
            }
            part[0] = p;
        });
    }

    /// Crack elements inserted on demand: those whose strength the crack stage found
    /// reached are inserted before the nodes move.
    fn insert_cracks(&mut self) {
        if self.ties.on {
            self.ties
                .insert_requested(&self.model, &self.arrays, &mut self.state);
        }
    }

    /// With tied nodes, every node's forces are gathered first (a group may span
    /// chunks): total with the external force and gravity `g`, crack elements, contact.
    fn gather_for_ties(&mut self, g: [f64; 2]) {
        let t = &mut self.ties;
        let out = (&mut t.f[..], &mut t.f_joint[..], &mut t.f_contact[..]);
        let parts = (&self.arrays, &self.contacts, &self.state, &self.loading);
        gather_all(parts, g, out);
    }

    /// With selective mass, every node's forces are gathered first, then each group's
    /// sums (a group may span chunks); `c` is `(c_v, c_f)` of the velocity update.
    fn gather_for_groups(&mut self, g: [f64; 2], c: (f64, f64)) {
        let s = &mut self.selective;
        let out = (&mut s.f[..], &mut s.f_joint[..], &mut s.f_contact[..]);
        let parts = (&self.arrays, &self.contacts, &self.state, &self.loading);
        gather_all(parts, g, out);
        let mut sums = s.sums_scratch();
        let (sel, v, mass) = (&*s, &self.state.v, &self.arrays.mass);
        let cuts = &sel.chunk_groups[..];
        let load = &self.loading;
        let p = Prescribed {
            on: &load.prescribed,
            target: &load.target_v,
            factor: load.velocity_factor,
        };
        let chunks = (
            Cuts::new(&mut sums.0, cuts),
            Cuts::new(&mut sums.1, cuts),
            Cuts::new(&mut sums.2, cuts),
            Cuts::new(&mut sums.3, cuts),
        );
        for_each_chunk(chunks, |ch, out| {
            sel.sum_groups(cuts[ch] as usize, (&sel.f, v, mass, p), c, out)
        });
        (
            s.shift,
            s.mean_acceleration,
            s.velocity_before,
            s.velocity_after,
        ) = sums;
    }

    /// Elastic energy stored in the triangles (J), summed in triangle order.
    pub fn strain_energy(&self) -> f64 {
        self.strain_energy_of(&self.triangle_stress())
    }

    /// Sums the energies of `tri` (from [`Self::triangle_stress`]) in order, so the sum
    /// is the same for any thread count.
    pub(crate) fn strain_energy_of(&self, tri: &[([f64; 3], f64)]) -> f64 {
        tri.iter().map(|(_, e)| e).sum()
    }

    /// Plastic work dissipated by crushing (J): `Σ w_p A0 t` over the triangles in order.
    pub(crate) fn crushing_work(&self) -> f64 {
        (self
            .state
            .tri_plastic
            .iter()
            .zip(&self.arrays.tri_ref)
            .zip(&self.arrays.tri_thick))
        .map(|((p, r), t)| p.work * r.area * t)
        .sum()
    }

    /// Adds the step's works to the energy ledger and checks stability.
    fn account_step(&mut self) -> Result<(), String> {
        let mut s = self.ledger.sum_partials();
        let dt = self.dt;
        // the chunks summed powers, squared speeds and squared motion ratios per step
        for w in [
            &mut s.w_ext,
            &mut s.w_sup,
            &mut s.w_mass,
            &mut s.w_joint,
            &mut s.w_contact,
        ] {
            *w *= dt;
        }
        s.vmax = s.vmax.sqrt();
        s.worst = s.worst.sqrt() * dt;
        let e = &mut self.ledger.energy;
        e.kinetic = s.kinetic;
        e.external += s.w_ext;
        e.support += s.w_sup;
        // with selective mass, the relative kinetic energy that splitting groups lose
        e.mass_damping += s.w_mass + std::mem::take(&mut self.selective.split_loss);
        e.joint -= s.w_joint;
        e.contact -= s.w_contact;
        // viscous dissipation: the triangles' powers summed in order (sequential: a
        // parallel region here cost a thread wake-up every step, for a microsecond's sum)
        let visc: f64 = self.state.tri_power.iter().sum();
        let e = &mut self.ledger.energy;
        e.viscous += visc * dt;
        let (friction, damping) = self
            .contacts
            .friction
            .iter()
            .fold((0.0, 0.0), |(f, d), w| (f + w[0], d + w[1]));
        e.friction += friction;
        e.contact_damping += damping;
        self.contacts.drift += 2.0 * s.vmax * dt;
        self.dt_last = dt;
        let st = &mut self.state;
        st.vmax = s.vmax;
        st.time += dt;
        st.step += 1;
        if !(s.worst <= MAX_STEP_MOTION) {
            let n = s.worst_node as usize;
            let body = &self.model.bodies[self.model.node_body[n] as usize].name;
            let speed = st.v[n][0].hypot(st.v[n][1]);
            if let Some(source) = self.first_nonfinite_force() {
                return Err(format!(
                    "node {n} of block `{body}` got a velocity of {speed:.3e} m/s: {source} (a defect of the element law, not of the time step; please report it)"
                ));
            }
            return Err(format!(
                "node {n} of block `{body}` moved {:.3} of its element size in one step (velocity {speed:.3e} m/s); \
                 reduce dt_safety (Δt = {:.3e} s, Δt_crit = {:.3e} s, limited by {})",
                s.worst,
                self.dt,
                self.limit.dt_crit,
                self.limit.limited_by
            ));
        }
        Ok(())
    }

    /// The first element whose forces of this step are not finite, named with its block
    /// and the positions it saw: where a NaN or infinity entered the step.
    fn first_nonfinite_force(&self) -> Option<String> {
        let (m, st) = (&*self.model, &self.state);
        let bad = |f: &[f64]| f.iter().any(|v| !v.is_finite());
        let block = |t: u32| &m.bodies[m.tri_body[t as usize] as usize].name;
        // the positions the forces came from: those before the step, where they are kept
        let before = |n: u32| st.x_prev.get(n as usize).copied().unwrap_or([f64::NAN; 2]);
        if let Some(i) = st.tri_f.iter().position(|f| bad(f)) {
            let x = m.tris[i].map(before);
            let v = m.tris[i].map(|n| st.v_prev.get(n as usize).copied().unwrap_or([f64::NAN; 2]));
            return Some(format!(
                "triangle {i} of block `{}` gave non-finite forces from positions {x:?}, velocities {v:?} and plastic state {:?}",
                block(i as u32),
                st.tri_plastic[i]
            ));
        }
        if let Some(j) = st.joint_f.iter().position(|f| bad(f)) {
            let e = &m.joints[j];
            let x = e.nodes.map(before);
            return Some(format!(
                "crack element {j} (between blocks `{}` and `{}`) gave non-finite forces from positions {x:?} (state {:?})",
                block(e.tris[0]),
                block(e.tris[1]),
                st.joint_state[j]
            ));
        }
        let c = &self.contacts;
        let k = c.forces.iter().position(|f| bad(f))?;
        let [a, b] = c.pairs[k];
        let (xa, xb) = (
            m.tris[a as usize].map(before),
            m.tris[b as usize].map(before),
        );
        Some(format!(
            "the contact of triangles {a} (block `{}`) and {b} (block `{}`) gave non-finite forces from positions {xa:?} and {xb:?}",
            block(a),
            block(b)
        ))
    }
}

/// Largest `|v|² / h²` over the nodes of a chunk and its node (`first` is the chunk's
/// first node); a speed that is not finite counts as infinite.
fn fastest_over_size(v: &[[f64; 2]], h_inv2: &[f64], first: usize) -> (f64, u32) {
    let mut worst = (0.0, first as u32);
    for (k, (v, hi2)) in v.iter().zip(h_inv2).enumerate() {
        let r = (v[0] * v[0] + v[1] * v[1]) * hi2;
        let r = if r.is_finite() { r } else { f64::INFINITY };
        if r > worst.0 {
            worst = (r, (first + k) as u32);
        }
    }
    worst
}

/// Total, crack-element and contact force per node.
type NodeForces<'a> = (&'a mut [[f64; 2]], &'a mut [[f64; 2]], &'a mut [[f64; 2]]);

/// Every node's forces into `(f, f_joint, f_contact)`: the total with the external force
/// and gravity `g`, the crack elements' and the contacts'.
fn gather_all(
    (a, c, st, load): (
        &super::Arrays,
        &super::Contacts,
        &super::State,
        &super::Loading,
    ),
    g: [f64; 2],
    (f, f_joint, f_contact): NodeForces<'_>,
) {
    let chunks = (
        Chunks::new(f, CHUNK),
        Chunks::new(f_joint, CHUNK),
        Chunks::new(f_contact, CHUNK),
    );
    for_each_chunk(chunks, |ch, (f, fj, fc)| {
        let gather_at = a.chunk_gather(ch);
        // as in the integration: chunks without loads or contacts skip those arrays
        let nodes = ch * CHUNK..ch * CHUNK + f.len();
        let (loaded, touching) = (load.ext_chunk[ch], any_slot(&c.slot_start, nodes));
        for k in 0..f.len() {
            let i = ch * CHUNK + k;
            let ft = gather_at.triangles(&st.tri_f, i);
            fj[k] = gather_at.joints(&st.joint_f, k, i);
            fc[k] = if touching {
                gather(&c.slot_start, &c.slots, &c.forces, i)
            } else {
                [0.0; 2]
            };
            let m = a.mass[i];
            let fe = if loaded {
                [load.f_ext[i][0] + m * g[0], load.f_ext[i][1] + m * g[1]]
            } else {
                [0.0 + m * g[0], 0.0 + m * g[1]]
            };
            f[k] = [
                ft[0] + fj[k][0] + fc[k][0] + fe[0],
                ft[1] + fj[k][1] + fc[k][1] + fe[1],
            ];
        }
    });
}
