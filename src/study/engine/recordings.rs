//! Measures of a case's recording (a case with the label `_record: true` leaves
//! `run.mcap`): the order in which the crack elements of each kind first broke, and
//! pictures of its frames.
use super::reduce::{err, floats, RResult, Results};
use crate::record::{read_recording, render_frame_with, Colour, Recording, Render};
use crate::script::named;
use rhai::{Array, Dynamic, Engine, Map};
use std::rc::Rc;

/// What a crack element is, by what it joins: a crack through a unit, or a bed joint
/// against the blocks named `base` or `beam`, an interior bed joint (nearer horizontal
/// than vertical), or a head joint.
fn crack_kind(rec: &Recording, node_body: &[u32], j: usize) -> &'static str {
    let t = &rec.topology;
    let name = |n: u32| {
        t.bodies
            .get(node_body[n as usize] as usize)
            .map_or("", |b| b.name.as_str())
    };
    let n = t.joints[j];
    if !t.joint_between_blocks[j] {
        return "crack through a unit";
    }
    let (a, b) = (name(n[0]), name(n[2]));
    if a == "base" || b == "base" {
        return "bottom bed joint";
    }
    if a == "beam" || b == "beam" {
        return "top bed joint";
    }
    let (p, q) = (t.nodes[n[0] as usize], t.nodes[n[1] as usize]);
    if (q[1] - p[1]).abs() < (q[0] - p[0]).abs() {
        "interior bed joint"
    } else {
        "head joint"
    }
}

/// The curve's value of `column` at the row nearest to `step` (NaN without it).
fn at_step(rec: &Recording, column: &str, step: f64) -> f64 {
    let col = |name: &str| rec.columns.iter().position(|c| c == name);
    let (Some(c), Some(s)) = (col(column), col("step")) else {
        return f64::NAN;
    };
    rec.rows
        .iter()
        .min_by(|a, b| (a[s] - step).abs().total_cmp(&(b[s] - step).abs()))
        .map_or(f64::NAN, |r| r[c])
}

/// Each kind of crack element in the order its first one broke, with the top
/// displacement (m) at that frame.
pub fn crack_sequence(rec: &Recording) -> Vec<(&'static str, f64)> {
    let t = &rec.topology;
    let mut node_body = vec![u32::MAX; t.nodes.len()];
    for (tri, &b) in t.triangles.iter().zip(&t.tri_body) {
        tri.iter().for_each(|&n| node_body[n as usize] = b);
    }
    let mut seen: Vec<(&'static str, f64)> = vec![];
    for f in &rec.frames {
        for &j in &f.broken {
            let k = crack_kind(rec, &node_body, j);
            if !seen.iter().any(|s| s.0 == k) {
                seen.push((k, at_step(rec, "displacement_m", f.step as f64)));
            }
        }
    }
    seen
}

/// The frame nearest to top displacement `d` (m) ([`Recording::frame_where`] on
/// `displacement_m`); the last frame for a recording without that curve.
pub fn frame_near(rec: &Recording, d: f64) -> usize {
    let last = rec.frames.len().saturating_sub(1);
    let col = rec.columns.iter().position(|c| c == "displacement_m");
    col.and_then(|c| rec.frame_where(c, d)).unwrap_or(last)
}

impl Results {
    /// Case `k`'s recording, read once.
    fn recording(&self, k: i64) -> RResult<Rc<Recording>> {
        let Some(c) = usize::try_from(k).ok().and_then(|k| self.cases.get(k)) else {
            return err(format!(
                "case {k}: the study has {} cases",
                self.cases.len()
            ));
        };
        if let Some(r) = self.recordings.borrow().get(&c.id) {
            return Ok(r.clone());
        }
        let path = c.dir.join("run.mcap");
        if !path.exists() {
            return err(format!(
                "case {k} ({}) has no recording: declare it with `_record: true`",
                c.id
            ));
        }
        let rec = Rc::new(read_recording(&path).or_else(|e| err(e.to_string()))?);
        self.recordings
            .borrow_mut()
            .insert(c.id.clone(), rec.clone());
        Ok(rec)
    }
}

pub fn register(engine: &mut Engine) {
    named(
        engine,
        "crack_sequence",
        &["r: Results", "case: int", "array"],
        |r: &mut Results, k: i64| -> RResult<Array> {
            let rec = r.recording(k)?;
            Ok(crack_sequence(&rec)
                .into_iter()
                .map(|(kind, d)| {
                    let mut m = Map::new();
                    m.insert("kind".into(), kind.into());
                    m.insert("at_m".into(), d.into());
                    Dynamic::from(m)
                })
                .collect())
        },
    );
    named(
        engine,
        "render",
        &["r: Results", "case: int", "file: string", "at_m: number"],
        |r: &mut Results, k: i64, file: &str, at: Dynamic| -> RResult<()> {
            let at = floats(&vec![at], "render: the displacement")?[0];
            render(r, k, file, Some(at), Colour::Blocks)
        },
    );
    named(
        engine,
        "render",
        &["r: Results", "case: int", "file: string", "options: map"],
        |r: &mut Results, k: i64, file: &str, o: Map| -> RResult<()> {
            let at = match o.get("at_m") {
                Some(at) => Some(floats(&vec![at.clone()], "render: `at_m`")?[0]),
                None => None,
            };
            let colour = match o.get("colour") {
                Some(c) => {
                    let name = c.clone().into_string().unwrap_or_default();
                    Colour::from_name(&name).ok_or_else(|| {
                        format!("render: `colour` is blocks, displacement, velocity or fidelity, not `{name}`")
                    })?
                }
                None => Colour::Blocks,
            };
            render(r, k, file, at, colour)
        },
    );
    named(
        engine,
        "render",
        &["r: Results", "case: int", "file: string"],
        |r: &mut Results, k: i64, file: &str| -> RResult<()> {
            render(r, k, file, None, Colour::Blocks)
        },
    );
}

/// Draws case `k`'s frame nearest to the top displacement `at` (m), or its last frame,
/// into the page's `file`, coloured by `colour`.
fn render(r: &mut Results, k: i64, file: &str, at: Option<f64>, colour: Colour) -> RResult<()> {
    let rec = r.recording(k)?;
    let p = r.page_path(file)?;
    let frame = match at {
        Some(at) => frame_near(&rec, at),
        None => rec.frames.len().saturating_sub(1),
    };
    let look = Render {
        colour,
        ..Render::default()
    };
    render_frame_with(&rec, frame, &p, look).or_else(|e| err(e.to_string()))
}
