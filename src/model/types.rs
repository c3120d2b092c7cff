//! Plain data of a validated model (SI units, no Rhai types).
use crate::fem::Orthotropic;
use crate::joint::CrackLaw;

/// A solid material of blocks.
#[derive(Clone, Debug, PartialEq)]
pub struct Solid {
    pub name: String,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Orthotropic elasticity along the material axes (global x, y).
    pub elastic: Orthotropic,
    /// Crack law of the crack elements inside fracturable blocks.
    pub crack: CrackLaw,
    /// Coulomb friction coefficient of dry contact.
    pub friction: f64,
    /// Viscous damping of the triangles as a fraction ξ of critical for the element mode.
    pub damping_ratio: f64,
    /// Crushing: a Hill-type surface over the x and y hardening/softening curves; `None`
    /// keeps the units linear.
    pub compression: Option<crate::fem::HillSpec>,
}

/// How much a block may do, and how much it costs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fidelity {
    /// One elastic body: triangles share nodes, no crack elements.
    Elastic,
    /// Every triangle owns its nodes; every internal edge is a crack element.
    Fracturable,
    /// A rigid body: meshed for contact and mass only, moving as a whole (free, or with
    /// every node prescribed alike).
    Rigid,
    /// Meshed as `Fracturable`, but starts elastic: its node copies move as one and its
    /// crack elements are dormant until one of them reaches `numerics.promote_at` of its
    /// strength; then the whole block is promoted to fracturable, every crack element
    /// taking over the traction its triangles carry (`src/sim/ties.rs`).
    Auto,
}

impl Fidelity {
    /// Whether the block is meshed with a node per triangle corner and crack elements on
    /// its interior edges (fracturable, or auto which may become so).
    pub fn cracks(self) -> bool {
        matches!(self, Fidelity::Fracturable | Fidelity::Auto)
    }
}

/// One block of the assembled mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    pub tag: String,
    pub solid: u32,
    pub fidelity: Fidelity,
    /// Out-of-plane thickness (m).
    pub thickness: f64,
    /// Angle of the material x axis from the global x axis, counter-clockwise (rad).
    pub axes: f64,
    pub nodes: std::ops::Range<u32>,
    pub tris: std::ops::Range<u32>,
}

/// A four-node crack element: edge 0→1 of triangle `tris[0]`, edge 3→2 of `tris[1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    pub nodes: [u32; 4],
    pub tris: [u32; 2],
    pub solid: u32,
    /// Initial length (m).
    pub length: f64,
}

/// A prescribed state of one degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dof {
    Free,
    /// Velocity prescribed (m/s); 0 holds the current position.
    Velocity(f64),
    /// Velocity following history `k` of the model (a ground motion).
    History(usize),
}

/// A change of boundary condition on a node set at the start of a phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    pub nodes: Vec<u32>,
    /// `[x, y]`; `None` leaves that direction as it was.
    pub dof: [Option<Dof>; 2],
}

/// An external load whose factor each phase can ramp.
#[derive(Clone, Debug, PartialEq)]
pub enum Load {
    /// Acceleration of gravity applied to all masses (m/s²).
    Gravity([f64; 2]),
    /// Nodal forces at factor 1 (N), e.g. an edge pressure.
    Nodal(Vec<(u32, [f64; 2])>),
}

/// Ramp of one load's factor during a phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadRamp {
    pub load: usize,
    pub to: f64,
    /// Time over which the factor moves from its current value to `to` (s).
    pub over: f64,
}

/// A named quantity recorded in `curve.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Measure {
    pub name: String,
    pub kind: MeasureKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum MeasureKind {
    /// Sum of the support reactions on the nodes in direction 0 (x) or 1 (y), N.
    Reaction(Vec<u32>, usize),
    /// Mean displacement of the nodes in direction 0 or 1, m.
    Displacement(Vec<u32>, usize),
    /// Work absorbed by these crack elements since the start (J): what they store
    /// elastically plus what they dissipate in fracture and friction.
    JointWork(Vec<u32>),
    /// Blocks of fidelity auto promoted to fracturable so far (a count): added as the
    /// column `fracturable_blocks` to every model that has such blocks.
    FracturableBlocks,
}

/// Which crack elements a work measure counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    All,
    /// Crack elements inside a unit (both triangles in one block).
    Unit,
    /// Mortar joints between blocks whose edge is closer to horizontal.
    Bed,
    /// Mortar joints between blocks whose edge is closer to vertical.
    Head,
}

/// When a phase stops early.
#[derive(Clone, Debug, PartialEq)]
pub enum EndCondition {
    /// `|measure| ≥ value`.
    Reaches(String, f64),
    /// After the peak of `|measure|`, it fell below `fraction · peak`.
    DropsBelow(String, f64),
    /// Collapse: some free node moves faster than this speed (m/s).
    Collapse(f64),
}

impl EndCondition {
    /// What the condition says, for the run's report.
    pub fn describe(&self) -> String {
        match self {
            EndCondition::Reaches(n, v) => format!("`{n}` reached {v}"),
            EndCondition::DropsBelow(n, f) => format!("`{n}` dropped below {f} of its peak"),
            EndCondition::Collapse(s) => format!("collapse (a node faster than {s} m/s)"),
        }
    }
}

/// One stage of the analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    pub name: String,
    /// Longest duration (s).
    pub duration: f64,
    pub motions: Vec<Motion>,
    pub ramps: Vec<LoadRamp>,
    /// Mass-proportional damping α (1/s) during the phase, on the velocities relative
    /// to the ground (the motion the phase's records give the supports).
    pub mass_damping: f64,
    /// Stiffness-proportional damping β (s) of the triangles during the phase.
    pub stiffness_damping: f64,
    /// Time over which prescribed velocities rise smoothly from 0 (s).
    pub velocity_ramp: f64,
    pub until: Vec<EndCondition>,
}

/// When a history's own clock starts on the analysis clock.
#[derive(Clone, Debug, PartialEq)]
pub enum HistoryStart {
    /// At this time of the analysis (s).
    Time(f64),
    /// When phase `k` begins.
    Phase(usize),
}

/// The default damping ratio ζ of the contact modes.
pub const DEFAULT_CONTACT_DAMPING: f64 = 2.0;

/// Numerical settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Numerics {
    /// Δt = safety · Δt_crit unless `dt` is set.
    pub dt_safety: f64,
    pub dt: Option<f64>,
    /// Joint (crack element) penalty as a multiple of the larger modulus: p = α E.
    pub penalty_factor: f64,
    /// Contact penalty as a multiple of the smaller of the two solids' larger moduli.
    /// The default 1 gives a contact about as stiff as an intact joint of the default
    /// α = 10 (≈ 6 p_c/H against p/h), so a joint that breaks in compression hands over
    /// without a jump; with `cap_contact_penalty` a stiffer pair (steel–steel) is lowered
    /// so that it does not shrink the time step below the elements' own limit.
    pub contact_penalty_factor: f64,
    /// Lower the contact penalty of a solid pair whose contact bound lies below the
    /// elements' critical step to the value that bound allows, instead of shrinking Δt
    /// (the run reports each lowered pair). Off: the contact bound sets Δt.
    pub cap_contact_penalty: bool,
    /// With `cap_contact_penalty`: the fraction of the requested contact penalty that a
    /// pair may be lowered to, and is lowered to when it would need less (its bound at
    /// that penalty then sets Δt). `None`: 0.1 for a pair whose free faces touch at the
    /// start (dry joints) and 0.02 for the others, and a pair that would need less keeps
    /// its penalty and sets Δt.
    pub contact_floor: Option<f64>,
    /// Tangential contact stiffness as a fraction of the normal penalty.
    pub tangential_factor: f64,
    /// Damping ratio ζ of the contact modes of rigid bodies (normal and tangential),
    /// shared by the pairs of a mode (`contact::dashpot`); 2 by default, where the
    /// restitution of rocking blocks has come within 1 % of its limit (`docs/method.md`).
    pub contact_damping: f64,
    /// Damping ratio of the contact modes between deformable sides: a node vibrating on
    /// its contact spring, a mode of the mesh rather than of the bodies; 0.2 by default
    /// (more lets the dashpots carry part of a sliding block's weight, and its friction
    /// falls: `docs/method.md`).
    pub node_contact_damping: f64,
    /// Broad-phase buffer (m); `None` picks a tenth of the smallest element.
    pub contact_buffer: Option<f64>,
    /// Rows written to the curve per phase.
    pub samples_per_phase: usize,
    /// Accept crack elements whose GfI is smaller than their pre-peak elastic energy
    /// (they would snap back). Only for scenes whose joints never soften, such as the
    /// reference benchmark; the softening length is then clamped to `op`.
    pub allow_snap_back: bool,
    /// Mass scaling `s ≥ 1`: the inertia of every node is `s` times its mass, so the
    /// critical step grows by `√s`; gravity still acts on the real mass. Quasi-static
    /// runs only: the inertia check warns when the kinetic energy this adds is too large.
    pub mass_scaling: f64,
    /// The most triangles a scene may mesh into (estimated before meshing).
    pub max_triangles: f64,
    /// Insert the crack elements inside units on demand: each unit starts as a continuum
    /// (the node copies at a mesh vertex move as one), and a crack element takes part only
    /// once the stress of its two triangles on its edge reaches its strength. Off: every
    /// crack element is elastic with the penalty from the start (intrinsic).
    pub insert_unit_cracks: bool,
    /// With insertion on, the fraction `k` of the strength at which a dormant element is
    /// inserted: when `σ ≥ k ft` or `|τ| ≥ k fs + μ (−σ)⁺` on its edge (0 < k ≤ 1,
    /// default 1). The inserted element starts on its curve with the traction it takes
    /// over, so `k < 1` only lets it take part earlier.
    pub insert_at: f64,
    /// For blocks of fidelity `Auto`, the fraction `k` of the strength at which the block
    /// is promoted to fracturable: when any of its dormant crack elements reaches it, in
    /// the sense of `insert_at` (0 < k ≤ 1).
    pub promote_at: f64,
    /// The fidelity every fracturable block of the scene is built with
    /// (`numerics.fidelity`): `Fracturable` (each block's own, "block"), `Auto`, `Elastic`
    /// (auto's ceiling: no block ever cracks) or `Rigid`.
    pub fracturable_as: Fidelity,
    /// Selective mass scaling β ≥ 0: the relative motion of the node copies that crack
    /// elements join carries `(1 + β)` times its mass, their motion together none more
    /// (`src/sim/selective.rs`), so the penalty of the crack elements sets a larger Δt.
    /// 0 (the default) is the lumped mass.
    pub selective_mass: f64,
    /// Choose β: starting from `selective_mass`, double it plus one (3, 7, 15, 31, …, at
    /// most [`MAX_AUTO_SELECTIVE_MASS`]) until the crack elements no longer set Δt.
    pub selective_auto: bool,
}

/// The default of `numerics.promote_at`.
pub const DEFAULT_PROMOTE_AT: f64 = 0.3;

/// The largest β that `selective_mass: "auto"` takes: past it the extra inertia moves the
/// answer (J4D on the 40 mm Delaunay mesh, F(2 mm) at 2.5 mm: 62.2 kN with β = 31,
/// 65.4 kN with 127), and the crack elements set Δt instead.
pub const MAX_AUTO_SELECTIVE_MASS: f64 = 63.0;

impl Default for Numerics {
    fn default() -> Self {
        Self {
            dt_safety: 0.5,
            dt: None,
            penalty_factor: 10.0,
            contact_penalty_factor: 1.0,
            cap_contact_penalty: true,
            contact_floor: None,
            tangential_factor: 0.5,
            contact_damping: DEFAULT_CONTACT_DAMPING,
            node_contact_damping: 0.2,
            contact_buffer: None,
            samples_per_phase: 500,
            allow_snap_back: false,
            mass_scaling: 1.0,
            max_triangles: 4e6,
            insert_unit_cracks: false,
            insert_at: 1.0,
            promote_at: DEFAULT_PROMOTE_AT,
            fracturable_as: Fidelity::Fracturable,
            selective_mass: 0.0,
            selective_auto: false,
        }
    }
}

/// The validated model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub solids: Vec<Solid>,
    pub bodies: Vec<Body>,
    /// Reference node positions (m).
    pub nodes: Vec<[f64; 2]>,
    pub node_body: Vec<u32>,
    /// Mesh vertex of each node: nodes of a fracturable block that coincide share a site.
    pub node_site: Vec<u32>,
    pub tris: Vec<[u32; 3]>,
    pub tri_body: Vec<u32>,
    /// Outline edges of each triangle as a bit mask (bit k: edge from local node k to k+1).
    pub tri_free_edges: Vec<u8>,
    pub joints: Vec<Joint>,
    pub loads: Vec<Load>,
    /// Factor of each load before the first phase.
    pub initial_factors: Vec<f64>,
    pub phases: Vec<Phase>,
    pub measures: Vec<Measure>,
    pub numerics: Numerics,
    /// Velocity histories `(t, v)` (s, m/s), piecewise linear, for `Dof::History`.
    pub histories: Vec<Vec<[f64; 2]>>,
    /// When each history's clock starts (its `t = 0`).
    pub history_start: Vec<HistoryStart>,
}

impl Model {
    /// Whether some crack elements start dormant: insertion on, or a block of fidelity
    /// `Auto`.
    pub fn has_dormant_cracks(&self) -> bool {
        self.numerics.insert_unit_cracks || self.bodies.iter().any(|b| b.fidelity == Fidelity::Auto)
    }

    /// Whether crack element `j` joins two different blocks (a mortar joint) rather than
    /// two triangles of one unit.
    pub fn joint_between_blocks(&self, j: usize) -> bool {
        let t = self.joints[j].tris;
        self.tri_body[t[0] as usize] != self.tri_body[t[1] as usize]
    }

    /// Whether crack element `j` is of `kind`: inside a unit, or a mortar joint closer to
    /// horizontal (bed) or to vertical (head) in its initial position.
    pub fn joint_is(&self, j: usize, kind: JointKind) -> bool {
        let between = self.joint_between_blocks(j);
        let n = self.joints[j].nodes;
        let (p, q) = (self.nodes[n[0] as usize], self.nodes[n[1] as usize]);
        let flat = (q[0] - p[0]).abs() >= (q[1] - p[1]).abs();
        match kind {
            JointKind::All => true,
            JointKind::Unit => !between,
            JointKind::Bed => between && flat,
            JointKind::Head => between && !flat,
        }
    }

    /// `(crack elements inside units, mortar joints between blocks)`.
    pub fn joint_counts(&self) -> (usize, usize) {
        let between = (0..self.joints.len())
            .filter(|&j| self.joint_between_blocks(j))
            .count();
        (self.joints.len() - between, between)
    }
}
