//! The dynamic state of a run: positions, velocities, force buffers, crack and crushing states.
use crate::fem::PlasticState;
use crate::joint::PointState;
use crate::model::Model;

/// What the step changes: node motion, per-element force buffers and element histories.
#[derive(Clone, Debug)]
pub struct State {
    /// Node positions (m) and velocities (m/s).
    pub x: Vec<[f64; 2]>,
    pub v: Vec<[f64; 2]>,
    /// Support reaction of every prescribed direction in the last step (N).
    pub reaction: Vec<[f64; 2]>,
    /// Positions and velocities before the step, kept only for rigid bodies and joint work.
    pub(crate) x_prev: Vec<[f64; 2]>,
    pub(crate) v_prev: Vec<[f64; 2]>,
    /// Forces of each triangle on its three nodes, and its viscous power (W).
    pub(crate) tri_f: Vec<[f64; 6]>,
    pub(crate) tri_power: Vec<f64>,
    /// Plastic strain, equivalent plastic strain and plastic work of each triangle.
    pub tri_plastic: Vec<PlasticState>,
    /// Forces of each crack element on its four nodes.
    pub(crate) joint_f: Vec<[f64; 8]>,
    pub joint_state: Vec<[PointState; 3]>,
    /// Crack elements whose three points are intact (`point_is_intact`): their forces come
    /// from `intact_crack_forces` without touching `joint_state`.
    pub(crate) joint_intact: Vec<bool>,
    pub joint_broken: Vec<bool>,
    /// Broken in the last step: their faces become contact candidates.
    pub(crate) joint_new_break: Vec<bool>,
    /// How each crack element takes part: intrinsic, dormant, waiting or live (`ties`).
    pub(crate) joint_status: Vec<u8>,
    /// Dormant elements whose strength the last crack stage found reached.
    pub(crate) joint_request: Vec<bool>,
    /// Global stress `[σxx, σyy, σxy]` of every triangle from the last triangle stage (Pa),
    /// kept only when crack elements are inserted on demand.
    pub(crate) tri_sigma: Vec<[f64; 3]>,
    pub time: f64,
    pub step: u64,
    /// Fastest node speed of the last step (m/s).
    pub vmax: f64,
}

impl State {
    /// The model at rest in its reference positions; `keep_previous` allocates the
    /// positions and velocities before the step (rigid bodies and joint-work measures).
    pub fn at_rest(m: &Model, keep_previous: bool) -> Self {
        let (nn, nt, nj) = (m.nodes.len(), m.tris.len(), m.joints.len());
        let prev = if keep_previous { nn } else { 0 };
        State {
            x: m.nodes.clone(),
            v: vec![[0.0; 2]; nn],
            reaction: vec![[0.0; 2]; nn],
            x_prev: vec![[0.0; 2]; prev],
            v_prev: vec![[0.0; 2]; prev],
            tri_f: vec![[0.0; 6]; nt],
            tri_power: vec![0.0; nt],
            tri_plastic: vec![Default::default(); nt],
            joint_f: vec![[0.0; 8]; nj],
            joint_state: vec![[Default::default(); 3]; nj],
            joint_intact: vec![true; nj],
            joint_broken: vec![false; nj],
            joint_new_break: vec![false; nj],
            joint_status: vec![0; nj],
            joint_request: vec![false; nj],
            tri_sigma: vec![[0.0; 3]; if m.has_dormant_cracks() { nt } else { 0 }],
            time: 0.0,
            step: 0,
            vmax: 0.0,
        }
    }

    /// Crack elements broken so far.
    pub fn broken_count(&self) -> usize {
        self.joint_broken.iter().filter(|&&b| b).count()
    }

    /// Crack elements inserted on demand so far (waiting or taking part).
    pub fn inserted_count(&self) -> usize {
        use super::ties::{LIVE, WAITING};
        (self.joint_status.iter())
            .filter(|&&s| s == WAITING || s == LIVE)
            .count()
    }
}
