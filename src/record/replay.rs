//! Reading a recording back: summary, scalar export and pictures of the deformed mesh.
use super::mcap_file::{FRAME, SCALARS, TOPOLOGY};
use crate::error::{FdemError, Result};
use crate::output::register_font;
use plotters::prelude::*;
use std::path::Path;

/// A recorded frame.
#[derive(Clone, Debug, Default, serde::Deserialize, serde::Serialize)]
pub struct RecordedFrame {
    pub step: u64,
    pub time_s: f64,
    /// Node positions, flat `[x0, y0, x1, y1, …]` (m).
    pub x_m: Vec<f32>,
    /// Largest damage of each crack element.
    pub damage: Vec<f32>,
    /// Broken crack elements.
    pub broken: Vec<usize>,
    /// Stress `[σx, σy, τxy]` of each triangle, flat (Pa).
    #[serde(default)]
    pub stress_pa: Vec<f32>,
    /// Equivalent plastic strain κ of each triangle's compression law (0 until it crushes).
    #[serde(default)]
    pub compression_strain: Vec<f32>,
    /// Nodes that carry a contact force, and that force, flat `[fx, fy, …]` (N).
    #[serde(default)]
    pub contact_nodes: Vec<u32>,
    #[serde(default)]
    pub contact_n: Vec<f32>,
    /// Fidelity of each block at this frame: 0 rigid, 1 elastic, 2 fracturable (a block
    /// of fidelity auto is 1 until it is promoted); empty in recordings before 24 Dec 2026.
    #[serde(default)]
    pub fidelity: Vec<u8>,
}

/// The topology, as recorded once.
#[derive(Clone, Debug, Default, serde::Deserialize, serde::Serialize)]
pub struct Topology {
    /// Reference node positions (m).
    pub nodes: Vec<[f64; 2]>,
    pub triangles: Vec<[u32; 3]>,
    pub tri_body: Vec<u32>,
    #[serde(default)]
    pub bodies: Vec<BodyInfo>,
    /// Crack elements as node quadruples (edge of one triangle, then the other's).
    pub joints: Vec<[u32; 4]>,
    pub joint_between_blocks: Vec<bool>,
}

/// Name and tag of a body.
#[derive(Clone, Debug, Default, serde::Deserialize, serde::Serialize)]
pub struct BodyInfo {
    pub name: String,
    pub tag: String,
}

impl Topology {
    pub fn from_model(m: &crate::model::Model) -> Self {
        Self {
            nodes: m.nodes.clone(),
            triangles: m.tris.clone(),
            tri_body: m.tri_body.clone(),
            bodies: m
                .bodies
                .iter()
                .map(|b| BodyInfo {
                    name: b.name.clone(),
                    tag: b.tag.clone(),
                })
                .collect(),
            joints: m.joints.iter().map(|j| j.nodes).collect(),
            joint_between_blocks: (0..m.joints.len())
                .map(|j| m.joint_between_blocks(j))
                .collect(),
        }
    }
}

impl RecordedFrame {
    /// The compressive principal stress of each of `n` triangles (Pa; 0 where the frame
    /// holds no stress).
    pub fn triangle_compression(&self, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| {
                self.stress_pa.get(3 * k..3 * k + 3).map_or(0.0, |s| {
                    super::compressive_principal([s[0] as f64, s[1] as f64, s[2] as f64])
                })
            })
            .collect()
    }

    /// The recorded form of a live frame (single precision).
    pub fn from_frame(f: &super::Frame) -> Self {
        Self {
            step: f.step,
            time_s: f.time,
            x_m: f
                .positions
                .iter()
                .flat_map(|p| [p[0] as f32, p[1] as f32])
                .collect(),
            damage: f
                .joint_state
                .iter()
                .map(|s| s.iter().map(|p| p.damage).fold(0.0, f64::max) as f32)
                .collect(),
            broken: f
                .broken
                .iter()
                .enumerate()
                .filter(|(_, &b)| b)
                .map(|(i, _)| i)
                .collect(),
            stress_pa: f.stress.iter().flat_map(|s| s.map(|v| v as f32)).collect(),
            compression_strain: f.compression.iter().map(|c| c.kappa as f32).collect(),
            contact_nodes: (0..f.contact.len() as u32)
                .filter(|&i| f.contact[i as usize] != [0.0; 2])
                .collect(),
            contact_n: f
                .contact
                .iter()
                .filter(|c| **c != [0.0; 2])
                .flat_map(|c| [c[0] as f32, c[1] as f32])
                .collect(),
            fidelity: f.fidelity.to_vec(),
        }
    }
}

/// A whole recording in memory.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    pub topology: Topology,
    pub frames: Vec<RecordedFrame>,
    /// Scalar channel names, in the order of the first row.
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Recording {
    /// Values of one scalar channel.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }

    /// The frame whose step is nearest to that of the row where channel `col` comes
    /// closest to `target` (the `step` channel, else the first); `None` without rows or
    /// frames.
    pub fn frame_where(&self, col: usize, target: f64) -> Option<usize> {
        let step_col = self.columns.iter().position(|c| c == "step").unwrap_or(0);
        let row = self
            .rows
            .iter()
            .min_by(|a, b| (a[col] - target).abs().total_cmp(&(b[col] - target).abs()))?;
        let step = row[step_col];
        (0..self.frames.len()).min_by(|&a, &b| {
            (self.frames[a].step as f64 - step)
                .abs()
                .total_cmp(&(self.frames[b].step as f64 - step).abs())
        })
    }
}

/// Reads a recording; a truncated or corrupt file is an error naming the file.
pub fn read_recording(path: &Path) -> Result<Recording> {
    let bad = |e: String| {
        FdemError::Invalid(format!(
            "{}: not a readable fdem recording: {e}",
            path.display()
        ))
    };
    let bytes = std::fs::read(path).map_err(|source| FdemError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let mut rec = Recording::default();
    let mut seen_topology = false;
    for msg in mcap::MessageStream::new(&bytes).map_err(|e| bad(e.to_string()))? {
        let msg = msg.map_err(|e| bad(e.to_string()))?;
        match msg.channel.topic.as_str() {
            TOPOLOGY => {
                rec.topology = serde_json::from_slice(&msg.data).map_err(|e| bad(e.to_string()))?;
                seen_topology = true;
            }
            FRAME => rec
                .frames
                .push(serde_json::from_slice(&msg.data).map_err(|e| bad(e.to_string()))?),
            SCALARS => {
                let v: serde_json::Map<String, serde_json::Value> =
                    serde_json::from_slice(&msg.data).map_err(|e| bad(e.to_string()))?;
                if rec.columns.is_empty() {
                    rec.columns = v.keys().cloned().collect();
                }
                rec.rows.push(
                    rec.columns
                        .iter()
                        .map(|c| v.get(c).and_then(|x| x.as_f64()).unwrap_or(f64::NAN))
                        .collect(),
                );
            }
            _ => {}
        }
    }
    if !seen_topology {
        return Err(bad("no topology message".into()));
    }
    Ok(rec)
}

/// What the triangles of a picture are coloured by.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Colour {
    /// Blocks shaded alternately.
    #[default]
    Blocks,
    /// The displacement from the reference, `|x − X|` (blue 0 to red at the largest).
    Displacement,
    /// The speed between the frames around this one.
    Velocity,
    /// Each block's fidelity at this frame: rigid grey, elastic blue, fracturable brick
    /// (where a scene of fidelity auto was refined).
    Fidelity,
}

impl Colour {
    /// The colour of a name: `blocks`, `displacement`, `velocity` or `fidelity`.
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "blocks" => Colour::Blocks,
            "displacement" => Colour::Displacement,
            "velocity" => Colour::Velocity,
            "fidelity" => Colour::Fidelity,
            _ => return None,
        })
    }
}

/// How a frame is drawn: displacements magnified `magnify` times (1: true scale), and
/// the triangles' colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Render {
    pub magnify: f64,
    pub colour: Colour,
}

impl Default for Render {
    fn default() -> Self {
        Render {
            magnify: 1.0,
            colour: Colour::Blocks,
        }
    }
}

/// Blue (0) through green to red (1).
fn heat(v: f64) -> RGBColor {
    let v = v.clamp(0.0, 1.0);
    let (r, g, b) = if v < 0.5 {
        (0.0, 2.0 * v, 1.0 - 2.0 * v)
    } else {
        (2.0 * v - 1.0, 2.0 - 2.0 * v, 0.0)
    };
    RGBColor((255.0 * r) as u8, (200.0 * g) as u8, (255.0 * b) as u8)
}

/// Per node: the quantity a picture is coloured by (m or m/s), and its unit's name.
fn node_values(rec: &Recording, k: usize, colour: Colour) -> Option<(Vec<f64>, &'static str, f64)> {
    let f = &rec.frames[k];
    let t = &rec.topology;
    match colour {
        Colour::Blocks | Colour::Fidelity => None,
        Colour::Displacement => Some((
            t.nodes
                .iter()
                .enumerate()
                .map(|(n, x0)| {
                    let dx = f.x_m[2 * n] as f64 - x0[0];
                    let dy = f.x_m[2 * n + 1] as f64 - x0[1];
                    dx.hypot(dy)
                })
                .collect(),
            "displacement (mm)",
            1e3,
        )),
        Colour::Velocity => {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(rec.frames.len() - 1));
            let (fa, fb) = (&rec.frames[a], &rec.frames[b]);
            let dt = (fb.time_s - fa.time_s).max(f64::MIN_POSITIVE);
            Some((
                (0..t.nodes.len())
                    .map(|n| {
                        let dx = (fb.x_m[2 * n] - fa.x_m[2 * n]) as f64;
                        let dy = (fb.x_m[2 * n + 1] - fa.x_m[2 * n + 1]) as f64;
                        dx.hypot(dy) / dt
                    })
                    .collect(),
                "speed (m/s)",
                1.0,
            ))
        }
    }
}

/// Draws frame `k` at true scale, blocks shaded alternately, broken crack elements in
/// red and damaged ones (D > 0.5) in orange ([`render_frame_with`] with the defaults).
pub fn render_frame(rec: &Recording, k: usize, path: &Path) -> Result<()> {
    render_frame_with(rec, k, path, Render::default())
}

/// Draws frame `k`: the mesh with its displacements magnified `r.magnify` times (said
/// in the title), coloured by `r.colour` (with the scale's range in the title), broken
/// crack elements in red and damaged ones (D > 0.5) in orange.
pub fn render_frame_with(rec: &Recording, k: usize, path: &Path, r: Render) -> Result<()> {
    register_font();
    let f = &rec.frames[k];
    let t = &rec.topology;
    let mag = r.magnify;
    let pos = |n: u32| {
        let x0 = t.nodes[n as usize];
        (
            x0[0] + mag * (f.x_m[2 * n as usize] as f64 - x0[0]),
            x0[1] + mag * (f.x_m[2 * n as usize + 1] as f64 - x0[1]),
        )
    };
    let values = node_values(rec, k, r.colour);
    // the frame as drawn, and the reference, both in view
    let drawn: Vec<[f64; 2]> = (0..t.nodes.len() as u32)
        .map(|n| {
            let p = pos(n);
            [p.0, p.1]
        })
        .chain(t.nodes.iter().copied())
        .collect();
    let b = crate::geometry::bounds(&drawn);
    let (w, h) = ((b[2] - b[0]).max(1e-9), (b[3] - b[1]).max(1e-9));
    let pad = 0.15 * w.max(h);
    let px = 1200.0 / (w + 2.0 * pad).max(h + 2.0 * pad);
    let size = (
        ((w + 2.0 * pad) * px) as u32 + 40,
        ((h + 2.0 * pad) * px) as u32 + 60,
    );
    let fail = |e: String| FdemError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    };
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let top = values
        .as_ref()
        .map_or(0.0, |(v, _, _)| v.iter().copied().fold(0.0, f64::max));
    let mut title = format!(
        "step {}, t = {:.4} s, {} broken crack elements",
        f.step,
        f.time_s,
        f.broken.len()
    );
    if mag != 1.0 {
        title += &format!("; displacements × {mag}");
    }
    if let Some((_, unit, scale)) = &values {
        title += &format!("; {unit}: blue 0 to red {:.3}", top * scale);
    }
    let by_fidelity = r.colour == Colour::Fidelity;
    if by_fidelity {
        let n = |c: u8| f.fidelity.iter().filter(|&&x| x == c).count();
        title += &format!(
            "; blocks: {} fracturable (brick), {} elastic (blue), {} rigid (grey)",
            n(2),
            n(1),
            n(0)
        );
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .build_cartesian_2d((b[0] - pad)..(b[2] + pad), (b[1] - pad)..(b[3] + pad))
        .map_err(|e| fail(e.to_string()))?;
    let shades = [
        RGBColor(222, 184, 150),
        RGBColor(200, 160, 125),
        RGBColor(235, 205, 175),
    ];
    let fills = t.triangles.iter().zip(&t.tri_body).map(|(tri, &body)| {
        let fill = match &values {
            Some((v, _, _)) => {
                let mean = tri.iter().map(|&n| v[n as usize]).sum::<f64>() / 3.0;
                heat(if top > 0.0 { mean / top } else { 0.0 })
            }
            None if by_fidelity => match f.fidelity.get(body as usize) {
                Some(0) => RGBColor(170, 170, 170),
                Some(1) => RGBColor(150, 185, 225),
                _ => RGBColor(200, 120, 90),
            },
            None => shades[body as usize % 3],
        };
        Polygon::new(
            tri.iter().map(|&n| pos(n)).collect::<Vec<_>>(),
            fill.filled(),
        )
    });
    chart.draw_series(fills).map_err(|e| fail(e.to_string()))?;
    let mut broken = vec![false; t.joints.len()];
    f.broken.iter().for_each(|&j| broken[j] = true);
    let lines = t.joints.iter().enumerate().filter_map(|(j, n)| {
        let d = f.damage.get(j).copied().unwrap_or(0.0);
        let style = if broken[j] {
            RED.stroke_width(3)
        } else if d > 0.5 {
            RGBColor(255, 150, 0).stroke_width(2)
        } else {
            return None;
        };
        Some(PathElement::new(vec![pos(n[0]), pos(n[1])], style))
    });
    chart.draw_series(lines).map_err(|e| fail(e.to_string()))?;
    root.present().map_err(|e| fail(e.to_string()))
}
