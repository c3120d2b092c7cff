//! `ModelBuilder`: filled by scripts or Rust, validated once by `build()`.
use super::assemble::assemble;
use super::types::*;
use crate::error::{FdemError, Result};
use crate::geometry::{Mesher, Polygon};

/// One block as the user describes it.
#[derive(Clone, Debug)]
pub struct BlockSpec {
    pub name: String,
    pub tag: String,
    pub outline: Polygon,
    pub solid: String,
    pub fidelity: Fidelity,
    pub mesher: Mesher,
    pub thickness: f64,
    /// Blocks of one group are meshed together and bonded by crack elements of the
    /// group's bond material (see [`ModelBuilder::bond`]).
    pub group: Option<String>,
    /// Angle of the material x axis from the global x axis, counter-clockwise (rad).
    pub axes: f64,
    /// Where a fracturable block may crack: `None` on every interior edge; otherwise only
    /// on the interior edges that lie on one of these segments (m), its triangles sharing
    /// nodes across the others (Lourenço's potential cracks in the middle of each unit).
    pub crack_lines: Option<Vec<[[f64; 2]; 2]>>,
}

impl BlockSpec {
    /// A block with no tag, group, axes or crack lines.
    pub fn new(
        name: &str,
        outline: Polygon,
        solid: &str,
        fidelity: Fidelity,
        mesher: Mesher,
        thickness: f64,
    ) -> Self {
        BlockSpec {
            name: name.into(),
            tag: String::new(),
            outline,
            solid: solid.into(),
            fidelity,
            mesher,
            thickness,
            group: None,
            axes: 0.0,
            crack_lines: None,
        }
    }
}

/// Which side of a block's bounding box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Bottom,
    Top,
    Left,
    Right,
}

impl Side {
    pub const ALL: [Side; 4] = [Side::Bottom, Side::Top, Side::Left, Side::Right];

    /// The name scripts use.
    pub fn name(self) -> &'static str {
        match self {
            Side::Bottom => "bottom",
            Side::Top => "top",
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

impl std::str::FromStr for Side {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Side::ALL
            .into_iter()
            .find(|side| side.name() == s)
            .ok_or_else(|| format!("unknown side `{s}` (bottom, top, left, right)"))
    }
}

/// A symbolic node selection, resolved after meshing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Selector {
    /// Block name, or any block if `None`.
    pub body: Option<String>,
    /// Block tag, or any tag.
    pub tag: Option<String>,
    /// Box `[xmin, ymin, xmax, ymax]` (m).
    pub region: Option<[f64; 4]>,
    /// Nodes on one side of the block's bounding box.
    pub side: Option<Side>,
    /// Blocks whose name starts with this (the bonds name units `<prefix>c<course>u<k>`,
    /// so `"bc3u"` selects course 3).
    pub name_prefix: Option<String>,
}

/// As the script writes it: `#{ body: "beam", side: "top" }`.
impl std::fmt::Display for Selector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut parts = vec![];
        if let Some(b) = &self.body {
            parts.push(format!("body: \"{b}\""));
        }
        if let Some(t) = &self.tag {
            parts.push(format!("tag: \"{t}\""));
        }
        if let Some(p) = &self.name_prefix {
            parts.push(format!("name_prefix: \"{p}\""));
        }
        if let Some(side) = self.side {
            parts.push(format!("side: \"{}\"", side.name()));
        }
        if let Some(r) = self.region {
            parts.push(format!("region: [{}, {}, {}, {}]", r[0], r[1], r[2], r[3]));
        }
        if parts.is_empty() {
            write!(f, "#{{}}")
        } else {
            write!(f, "#{{ {} }}", parts.join(", "))
        }
    }
}

/// A boundary-condition change in a phase, before resolution.
#[derive(Clone, Debug)]
pub struct MotionSpec {
    pub nodes: Selector,
    pub dof: [Option<Dof>; 2],
}

/// A load before resolution.
#[derive(Clone, Debug)]
pub enum LoadSpec {
    Gravity([f64; 2]),
    /// Pressure (Pa) on the outline edges of the selected side of a block, pointing inwards.
    Pressure {
        on: Selector,
        pressure: f64,
    },
    /// Total force (N) shared equally by the selected nodes.
    Force {
        on: Selector,
        force: [f64; 2],
    },
}

/// A phase before resolution.
#[derive(Clone, Debug)]
pub struct PhaseSpec {
    pub name: String,
    pub duration: f64,
    pub motions: Vec<MotionSpec>,
    pub ramps: Vec<LoadRamp>,
    pub mass_damping: f64,
    /// Stiffness-proportional damping β (s): with `mass_damping` α, Rayleigh's
    /// `C = α M + β K` ([`rayleigh`]).
    pub stiffness_damping: f64,
    pub velocity_ramp: f64,
    pub until: Vec<EndCondition>,
}

impl PhaseSpec {
    pub fn new(name: &str, duration: f64) -> Self {
        Self {
            name: name.into(),
            duration,
            motions: vec![],
            ramps: vec![],
            mass_damping: 0.0,
            stiffness_damping: 0.0,
            velocity_ramp: 0.0,
            until: vec![],
        }
    }
}

/// What a measure will read, before resolution.
#[derive(Clone, Debug)]
pub enum MeasureSpec {
    Reaction(Selector, usize),
    Displacement(Selector, usize),
    /// Crack elements of a kind with at least one node in the selection.
    JointWork(Selector, super::JointKind),
}

/// Rayleigh's coefficients `(α, β)` (1/s, s) of `C = α M + β K` that damp the modes at
/// frequencies `f1`, `f2` (Hz) with the ratios `z1`, `z2`, from `ξ(ω) = α/(2ω) + β ω/2`:
///
/// ```text
/// α = 2 ω₁ ω₂ (ξ₁ ω₂ − ξ₂ ω₁)/(ω₂² − ω₁²),   β = 2 (ξ₂ ω₂ − ξ₁ ω₁)/(ω₂² − ω₁²)
/// ```
/// An error names what is wrong: a ratio outside [0, 1), a frequency not positive, equal
/// frequencies, or a pair that needs a negative α or β.
pub fn rayleigh(z: [f64; 2], f: [f64; 2]) -> std::result::Result<(f64, f64), String> {
    for r in z {
        if !(0.0..1.0).contains(&r) {
            return Err(format!("a damping ratio must lie in [0, 1), got {r}"));
        }
    }
    for x in f {
        if !(x > 0.0 && x.is_finite()) {
            return Err(format!(
                "a frequency must be positive and finite, got {x} Hz"
            ));
        }
    }
    if f[0] == f[1] {
        return Err(format!(
            "the two frequencies must differ, got {} Hz twice",
            f[0]
        ));
    }
    let w = f.map(|x| 2.0 * std::f64::consts::PI * x);
    let den = w[1] * w[1] - w[0] * w[0];
    let alpha = 2.0 * w[0] * w[1] * (z[0] * w[1] - z[1] * w[0]) / den;
    let beta = 2.0 * (z[1] * w[1] - z[0] * w[0]) / den;
    if alpha < -1e-12 * alpha.abs().max(1.0) || beta < 0.0 {
        return Err(format!(
            "ratios {z:?} at {f:?} Hz need α = {alpha:.4} 1/s, β = {beta:.4e} s: Rayleigh damping needs both ≥ 0"
        ));
    }
    Ok((alpha.max(0.0), beta))
}

/// When a ground motion starts: at a time of the analysis (s) or with a phase.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Time(f64),
    Phase(String),
}

/// Collects a scene; `build()` validates it into a [`Model`].
#[derive(Clone, Debug, Default)]
pub struct ModelBuilder {
    pub solids: Vec<Solid>,
    pub blocks: Vec<BlockSpec>,
    pub supports: Vec<MotionSpec>,
    pub loads: Vec<(LoadSpec, f64)>,
    pub phases: Vec<PhaseSpec>,
    pub measures: Vec<(String, MeasureSpec)>,
    pub numerics: Numerics,
    /// `(group, bed, head)`: joints between blocks of the group use these materials'
    /// crack laws, `bed` for joints closer to horizontal, `head` for the others.
    pub bonds: Vec<(String, String, String)>,
    /// Velocity histories for `Dof::History`.
    pub histories: Vec<Vec<[f64; 2]>>,
    /// When each history starts: at a time (s) or with a named phase; a history without
    /// an entry starts at 0.
    pub history_start: Vec<Start>,
    /// Where a script made each item, keyed `block `NAME``, `material `NAME`` or
    /// `selection #{ … }`: an error found at `build()` is reported there.
    pub origins: std::collections::HashMap<String, Origin>,
}

/// A script position: the line and column of the script's own call, and, when the item
/// was made inside a module function, the module lines it went through.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Origin {
    pub line: u32,
    pub col: u32,
    /// `"typologies.rhai:128:5 in tu_eindhoven_test"`, one per call inside modules.
    pub via: Vec<String>,
}

impl ModelBuilder {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds or replaces a solid material.
    pub fn solid(&mut self, s: Solid) -> &mut Self {
        self.solids.retain(|o| o.name != s.name);
        self.solids.push(s);
        self
    }

    /// Adds a block; returns its index.
    pub fn block(&mut self, b: BlockSpec) -> usize {
        self.blocks.push(b);
        self.blocks.len() - 1
    }

    /// A support held for the whole analysis (phases may change it).
    pub fn support(&mut self, m: MotionSpec) {
        self.supports.push(m);
    }

    /// Adds a load with its initial factor; returns its index.
    pub fn load(&mut self, l: LoadSpec, initial_factor: f64) -> usize {
        self.loads.push((l, initial_factor));
        self.loads.len() - 1
    }

    /// Bonds the blocks of `group` with crack elements of material `bed` on joints closer
    /// to horizontal and `head` on the others (mortar).
    pub fn bond(&mut self, group: &str, bed: &str, head: &str) {
        self.bonds.retain(|(g, _, _)| g != group);
        self.bonds.push((group.into(), bed.into(), head.into()));
    }

    /// Adds a ground motion from `(t, a)` samples (s, m/s²): integrated to a velocity
    /// history by the trapezoidal rule, starting at rest. Returns its id for `Dof::History`.
    pub fn acceleration_history(&mut self, samples: &[[f64; 2]]) -> Result<usize> {
        if samples.len() < 2 || samples.windows(2).any(|w| !(w[1][0] > w[0][0])) {
            return Err(FdemError::Invalid(
                "an acceleration history needs at least two rows with increasing time".into(),
            ));
        }
        let mut v = vec![[samples[0][0], 0.0]];
        for w in samples.windows(2) {
            let last = v.last().unwrap()[1];
            v.push([
                w[1][0],
                last + 0.5 * (w[0][1] + w[1][1]) * (w[1][0] - w[0][0]),
            ]);
        }
        self.histories.push(v);
        Ok(self.histories.len() - 1)
    }

    /// Adds a velocity history `(t, v)` (from rest) that starts at `start`; returns its
    /// id for `Dof::History`.
    pub fn velocity_history(&mut self, samples: Vec<[f64; 2]>, start: Start) -> usize {
        self.histories.push(samples);
        self.history_start
            .resize(self.histories.len() - 1, Start::Time(0.0));
        self.history_start.push(start);
        self.histories.len() - 1
    }

    /// Every history's start resolved: a phase by its index; an unknown phase, or a
    /// start time that is negative or not finite, is an error.
    pub(crate) fn history_starts(&self) -> Result<Vec<crate::model::HistoryStart>> {
        (0..self.histories.len())
            .map(|k| match self.history_start.get(k) {
                None => Ok(crate::model::HistoryStart::Time(0.0)),
                Some(Start::Time(t)) if *t >= 0.0 && t.is_finite() => {
                    Ok(crate::model::HistoryStart::Time(*t))
                }
                Some(Start::Time(t)) => Err(FdemError::Invalid(format!(
                    "ground motion {k}: start {t} s must be ≥ 0 and finite"
                ))),
                Some(Start::Phase(name)) => self
                    .phases
                    .iter()
                    .position(|p| &p.name == name)
                    .map(crate::model::HistoryStart::Phase)
                    .ok_or_else(|| {
                        let names: Vec<&str> =
                            self.phases.iter().map(|p| p.name.as_str()).collect();
                        FdemError::Invalid(format!(
                            "ground motion {k}: no phase `{name}` to start with (the phases: {})",
                            names.join(", ")
                        ))
                    }),
            })
            .collect()
    }

    pub fn phase(&mut self, p: PhaseSpec) {
        self.phases.push(p);
    }

    pub fn measure(&mut self, name: &str, m: MeasureSpec) {
        self.measures.push((name.into(), m));
    }

    /// The fidelity block `b` is built with: a fracturable block takes
    /// `numerics.fidelity`'s ("auto", "elastic", "rigid"; its own for "block").
    pub fn fidelity_of(&self, b: &BlockSpec) -> Fidelity {
        match b.fidelity {
            Fidelity::Fracturable => self.numerics.fracturable_as,
            f => f,
        }
    }

    /// Validates the scene, meshes it and resolves selections.
    pub fn build(&self) -> Result<Model> {
        self.validate()?;
        // numerics.fidelity relabels the fracturable blocks before they are meshed
        if self
            .blocks
            .iter()
            .any(|b| self.fidelity_of(b) != b.fidelity)
        {
            let mut b = self.clone();
            for blk in &mut b.blocks {
                blk.fidelity = self.fidelity_of(blk);
            }
            return assemble(&b);
        }
        assemble(self)
    }

    fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(FdemError::Invalid(m));
        for s in &self.solids {
            let (e, c) = (&s.elastic, &s.crack);
            let checks = [
                ("density", s.density > 0.0),
                ("E (Ex, Ey)", e.q11 > 0.0 && e.q22 > 0.0),
                ("G", e.g > 0.0),
                (
                    "nu (the stiffness must stay positive definite)",
                    e.q11 * e.q22 > e.q12 * e.q12,
                ),
                // ν_xy = q12 / q22
                ("nu (−1 < nu < 0.5)", e.q12 > -e.q22 && e.q12 < 0.5 * e.q22),
                ("ft", c.ft > 0.0),
                ("fs", c.fs > 0.0),
                ("GfI", c.gf1 > 0.0),
                ("GfII", c.gf2 > 0.0),
                ("mu", c.mu >= 0.0),
                (
                    "mu_r (0 ≤ mu_r ≤ mu)",
                    c.mu_residual >= 0.0 && c.mu_residual <= c.mu,
                ),
                ("GfII_per_MPa", c.gf2_per_pa >= 0.0),
                (
                    "kt_kc_crack (0 < kt/kc ≤ 1)",
                    c.unload_ratio > 0.0 && c.unload_ratio <= 1.0,
                ),
                ("friction", s.friction >= 0.0),
                ("damping", s.damping_ratio >= 0.0),
            ];
            if let Some((field, _)) = checks.iter().find(|(_, ok)| !ok) {
                return bad(format!("material `{}`: `{field}` is out of range", s.name));
            }
        }
        let mut names = std::collections::HashSet::new();
        let mut triangles = 0.0;
        for b in &self.blocks {
            if let crate::geometry::Mesher::Delaunay { size } = b.mesher {
                if !(size > 0.0 && size.is_finite()) {
                    return bad(format!(
                        "block `{}`: size {size} must be positive (m)",
                        b.name
                    ));
                }
            }
            triangles += b.mesher.estimated_triangles(b.outline.area());
            if !(triangles <= self.numerics.max_triangles) {
                return bad(format!(
                    "block `{}` would bring the mesh to about {triangles:.2e} triangles, past the limit of {:.0e} (a coarser `size` or `grid`, or numerics `max_triangles` to raise it)",
                    b.name, self.numerics.max_triangles
                ));
            }
            if !names.insert(b.name.as_str()) {
                return bad(format!("two blocks are named `{}`", b.name));
            }
            if !(b.thickness > 0.0) {
                return bad(format!("block `{}`: thickness must be positive", b.name));
            }
            if !self.solids.iter().any(|s| s.name == b.solid) {
                return Err(FdemError::UnknownSolid {
                    block: b.name.clone(),
                    solid: b.solid.clone(),
                });
            }
        }
        for (g, bed, head) in &self.bonds {
            for s in [bed, head] {
                if !self.solids.iter().any(|o| o.name == *s) {
                    return bad(format!("bond of group `{g}`: unknown material `{s}`"));
                }
            }
            if !self.blocks.iter().any(|b| b.group.as_deref() == Some(g)) {
                return bad(format!("bond of group `{g}`: no block is in that group"));
            }
        }
        if self.blocks.is_empty() {
            return bad("the scene has no blocks".into());
        }
        let history_ok = |dof: &[Option<Dof>; 2]| {
            dof.iter().all(|d| match d {
                Some(Dof::History(k)) => *k < self.histories.len(),
                Some(Dof::Velocity(v)) => v.is_finite(),
                _ => true,
            })
        };
        for m in &self.supports {
            if !history_ok(&m.dof) {
                return bad(format!(
                    "support on {}: a history that does not exist ({} loaded) or a velocity that is not finite",
                    m.nodes,
                    self.histories.len()
                ));
            }
        }
        for p in &self.phases {
            if !(p.duration > 0.0 && p.duration.is_finite()) {
                return bad(format!(
                    "phase `{}`: duration {} must be positive and finite",
                    p.name, p.duration
                ));
            }
            for (key, v) in [
                ("mass_damping", p.mass_damping),
                ("stiffness_damping", p.stiffness_damping),
                ("velocity_ramp", p.velocity_ramp),
            ] {
                if !non_negative(v) {
                    return bad(format!("phase `{}`: {key} {v} must be ≥ 0", p.name));
                }
            }
            for m in &p.motions {
                if !history_ok(&m.dof) {
                    return bad(format!(
                        "phase `{}`: a move on {} follows a history that does not exist ({} loaded) or a velocity that is not finite",
                        p.name,
                        m.nodes,
                        self.histories.len()
                    ));
                }
            }
            for r in &p.ramps {
                if r.load >= self.loads.len() {
                    return bad(format!(
                        "phase `{}`: load {} does not exist",
                        p.name, r.load
                    ));
                }
            }
            for u in &p.until {
                if let EndCondition::Reaches(n, _) | EndCondition::DropsBelow(n, _) = u {
                    if !self.measures.iter().any(|(m, _)| m == n) {
                        return Err(FdemError::UnknownMeasure(n.clone()));
                    }
                }
            }
        }
        let n = &self.numerics;
        if !(n.dt_safety > 0.0 && n.dt_safety <= 1.0) {
            return bad(format!("dt_safety {} must be in (0, 1]", n.dt_safety));
        }
        if !(n.contact_penalty_factor > 0.0) {
            return bad("contact penalty factor must be positive".into());
        }
        if !(n.mass_scaling >= 1.0 && n.mass_scaling.is_finite()) {
            return bad(format!(
                "mass scaling {} must be a finite number ≥ 1",
                n.mass_scaling
            ));
        }
        if !(n.selective_mass >= 0.0 && n.selective_mass.is_finite()) {
            return bad(format!(
                "numerics selective_mass {} must be a finite number ≥ 0",
                n.selective_mass
            ));
        }
        if let Some(f) = n.contact_floor.filter(|f| !(*f > 0.0 && *f <= 1.0)) {
            return bad(format!(
                "numerics contact_floor {f} must lie in (0, 1]: the fraction of the contact penalty a pair may be lowered to"
            ));
        }
        if !(n.insert_at > 0.0 && n.insert_at <= 1.0) {
            return bad(format!(
                "numerics insert_at {} must lie in (0, 1]: the fraction of the strength at which a crack element is inserted",
                n.insert_at
            ));
        }
        if !(n.promote_at > 0.0 && n.promote_at <= 1.0) {
            return bad(format!(
                "numerics promote_at {} must lie in (0, 1]: the fraction of the strength at which an auto block is promoted to fracturable",
                n.promote_at
            ));
        }
        for b in self
            .blocks
            .iter()
            .filter(|b| self.fidelity_of(b) == Fidelity::Auto)
        {
            let s = self.solids.iter().find(|s| s.name == b.solid);
            if let Some(s) = s.filter(|s| !(s.crack.ft.is_finite() && s.crack.fs.is_finite())) {
                return bad(format!(
                    "block `{}`: fidelity auto needs a material with a finite strength, and `{}` has ft = {}, fs = {}",
                    b.name, s.name, s.crack.ft, s.crack.fs
                ));
            }
        }
        if n.selective_mass > 0.0 && n.insert_unit_cracks {
            return bad(
                "numerics selective_mass and insert_cracks cannot be combined: inserted cracks tie the node copies instead".into(),
            );
        }
        if !(n.penalty_factor > 0.0) {
            return bad("penalty factor must be positive".into());
        }
        if let Some(dt) = n.dt {
            if !(dt > 0.0 && dt.is_finite()) {
                return bad(format!("numerics dt {dt} must be positive and finite"));
            }
        }
        for (key, v) in [
            ("tangential", n.tangential_factor),
            ("contact_damping", n.contact_damping),
            ("node_contact_damping", n.node_contact_damping),
            ("buffer", n.contact_buffer.unwrap_or(0.0)),
        ] {
            if !non_negative(v) {
                return bad(format!("numerics {key} {v} must be ≥ 0"));
            }
        }
        if n.samples_per_phase == 0 {
            return bad("numerics samples must be at least 1".into());
        }
        Ok(())
    }
}

/// A finite value ≥ 0.
fn non_negative(v: f64) -> bool {
    v >= 0.0 && v.is_finite()
}
