//! The Rerun recorder: the deformed mesh, cracks and curves as an `.rrd` file.
//!
//! Entities (docs/recording.md): `wall` (Mesh3D at z = 0, one colour per triangle from
//! its compressive principal stress), `cracks/broken` and `cracks/damaged` (LineStrips3D),
//! `contacts` (Arrows3D: the contact force on each node),
//! `curves/<channel>` (Scalars, sent in columns). Timelines `step` and `time`.
use super::replay::{RecordedFrame, Topology};
use super::{Frame, Row, Sink};
use crate::error::{FdemError, Result};
use crate::model::Model;
use rerun::{Color, LineStrips3D, Mesh3D, RecordingStream, Scalars, TimeColumn};
use std::path::{Path, PathBuf};

/// Curve rows buffered before they are sent as one column chunk.
const ROWS_PER_CHUNK: usize = 256;

/// Writes a Rerun recording; the file is created before the run starts.
pub struct RrdRecorder {
    path: PathBuf,
    rec: Option<RecordingStream>,
    topology: Topology,
    /// Largest compressive stress seen so far (Pa): the top of the colour scale.
    stress_scale: f64,
    /// Drawn length of the largest contact force of a frame (m).
    arrow_length: f32,
    columns: Vec<String>,
    steps: Vec<i64>,
    times: Vec<f64>,
    /// Buffered values, one vector per column.
    values: Vec<Vec<f64>>,
}

fn err(path: &Path, e: impl std::fmt::Display) -> FdemError {
    FdemError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// The recorders' colour map ([`super::stress_rgb`]) as a Rerun colour.
fn stress_colour(x: f64) -> Color {
    let [r, g, b] = super::stress_rgb(x);
    Color::from_rgb(r, g, b)
}

impl RrdRecorder {
    pub fn create(path: &Path) -> Result<Self> {
        // Rerun's file sink opens the file on its own thread: create it here so that a bad
        // path fails before the run.
        std::fs::File::create(path).map_err(|source| FdemError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let rec = rerun::RecordingStreamBuilder::new("fdem")
            .save(path)
            .map_err(|e| err(path, e))?;
        Ok(Self {
            path: path.to_path_buf(),
            rec: Some(rec),
            topology: Topology::default(),
            stress_scale: 0.0,
            arrow_length: 0.0,
            columns: vec![],
            steps: vec![],
            times: vec![],
            values: vec![],
        })
    }

    fn stream(&self) -> Result<&RecordingStream> {
        self.rec
            .as_ref()
            .ok_or_else(|| err(&self.path, "recording already finished"))
    }

    /// Logs the static part: the view's axes.
    pub fn write_topology(&mut self, t: &Topology) -> Result<()> {
        self.topology = t.clone();
        let b = crate::geometry::bounds(&t.nodes);
        self.arrow_length = (0.05 * (b[2] - b[0]).max(b[3] - b[1])) as f32;
        let rec = self.stream()?;
        rec.log_static("/", &rerun::ViewCoordinates::RIGHT_HAND_Y_UP())
            .map_err(|e| err(&self.path, e))
    }

    /// Logs one frame of the deformed mesh and its cracks.
    pub fn write_frame(&mut self, f: &RecordedFrame) -> Result<()> {
        let t = &self.topology;
        let pos = |n: u32| {
            let k = 2 * n as usize;
            [f.x_m[k], f.x_m[k + 1], 0.0f32]
        };
        let compression = f.triangle_compression(t.triangles.len());
        self.stress_scale = compression.iter().fold(self.stress_scale, |a, &c| a.max(c));
        let scale = self.stress_scale.max(f64::MIN_POSITIVE);
        let vertices: Vec<[f32; 3]> = t.triangles.iter().flat_map(|tri| tri.map(pos)).collect();
        let colours: Vec<Color> = compression
            .iter()
            .flat_map(|c| [stress_colour(c / scale); 3])
            .collect();
        let mut broken = vec![false; t.joints.len()];
        for &j in &f.broken {
            if let Some(b) = broken.get_mut(j) {
                *b = true;
            }
        }
        let segment = |n: &[u32; 4]| vec![pos(n[0]), pos(n[1])];
        let (mut open, mut damaged) = (vec![], vec![]);
        for (j, n) in t.joints.iter().enumerate() {
            if broken[j] {
                open.push(segment(n));
            } else if f.damage.get(j).copied().unwrap_or(0.0) > 0.5 {
                damaged.push(segment(n));
            }
        }
        let rec = self.stream()?;
        rec.set_time_sequence("step", f.step as i64);
        rec.set_duration_secs("time", f.time_s);
        let io = |e| err(&self.path, e);
        rec.log("wall", &Mesh3D::new(vertices).with_vertex_colors(colours))
            .map_err(io)?;
        rec.log(
            "cracks/broken",
            &LineStrips3D::new(open)
                .with_colors([Color::from_rgb(220, 20, 20)])
                .with_radii([rerun::Radius::new_ui_points(2.0)]),
        )
        .map_err(io)?;
        // contact forces as arrows at their nodes, the largest one 5 % of the scene long
        let fmax = f
            .contact_n
            .chunks(2)
            .map(|c| (c[0] * c[0] + c[1] * c[1]).sqrt())
            .fold(0.0f32, f32::max);
        let scale = if fmax > 0.0 {
            self.arrow_length / fmax
        } else {
            0.0
        };
        let origins: Vec<[f32; 3]> = f.contact_nodes.iter().map(|&n| pos(n)).collect();
        let vectors: Vec<[f32; 3]> = f
            .contact_n
            .chunks(2)
            .map(|c| [c[0] * scale, c[1] * scale, 0.0])
            .collect();
        rec.log(
            "contacts",
            &rerun::Arrows3D::from_vectors(vectors)
                .with_origins(origins)
                .with_colors([Color::from_rgb(30, 140, 60)]),
        )
        .map_err(io)?;
        rec.log(
            "cracks/damaged",
            &LineStrips3D::new(damaged)
                .with_colors([Color::from_rgb(255, 150, 0)])
                .with_radii([rerun::Radius::new_ui_points(1.5)]),
        )
        .map_err(io)
    }

    /// Buffers one curve row; full buffers are sent as columns.
    pub fn write_scalars(&mut self, step: u64, time: f64, values: &[(&str, f64)]) -> Result<()> {
        if self.columns.is_empty() {
            self.columns = values.iter().map(|(k, _)| k.to_string()).collect();
            self.values = vec![vec![]; self.columns.len()];
            self.send_blueprint()?;
        }
        self.steps.push(step as i64);
        self.times.push(time);
        for (i, col) in self.values.iter_mut().enumerate() {
            col.push(values.get(i).map_or(f64::NAN, |v| v.1));
        }
        if self.steps.len() >= ROWS_PER_CHUNK {
            self.send_scalars()?;
        }
        Ok(())
    }

    /// The viewer's layout: the wall on the left; on the right the measures (their names
    /// carry their units) above the energies in J.
    fn send_blueprint(&self) -> Result<()> {
        use rerun::blueprint::{
            Blueprint, BlueprintActivation, Horizontal, Spatial3DView, TimeSeriesView, Vertical,
        };
        let curves = |energy: bool| -> Vec<String> {
            self.columns
                .iter()
                .filter(|c| c.ends_with("_J") == energy && c.as_str() != "dt_s")
                .map(|c| format!("/curves/{c}"))
                .collect()
        };
        let wall = Spatial3DView::new("wall").with_origin("/").with_contents([
            "/wall",
            "/cracks/**",
            "/contacts",
        ]);
        let right = Vertical::new([
            TimeSeriesView::new("measures")
                .with_contents(curves(false))
                .into(),
            TimeSeriesView::new("energy (J)")
                .with_contents(curves(true))
                .into(),
        ]);
        Blueprint::new(Horizontal::new([wall.into(), right.into()]).with_column_shares([0.6, 0.4]))
            .send(self.stream()?, BlueprintActivation::default())
            .map_err(|e| err(&self.path, e))
    }

    fn send_scalars(&mut self) -> Result<()> {
        if self.steps.is_empty() {
            return Ok(());
        }
        let rec = self.stream()?;
        for (name, col) in self.columns.iter().zip(&self.values) {
            let columns = Scalars::update_fields()
                .with_scalars(col.iter().copied())
                .columns_of_unit_batches()
                .map_err(|e| err(&self.path, e))?;
            rec.send_columns(
                format!("curves/{name}"),
                [
                    TimeColumn::new_sequence("step", self.steps.iter().copied()),
                    TimeColumn::new_duration_secs("time", self.times.iter().copied()),
                ],
                columns,
            )
            .map_err(|e| err(&self.path, e))?;
        }
        self.steps.clear();
        self.times.clear();
        self.values.iter_mut().for_each(Vec::clear);
        Ok(())
    }

    /// Sends what is buffered and closes the file.
    pub fn close(&mut self) -> Result<()> {
        if self.rec.is_none() {
            return Ok(());
        }
        self.send_scalars()?;
        if let Some(rec) = self.rec.take() {
            rec.flush_blocking().map_err(|e| err(&self.path, e))?;
            rec.disconnect();
        }
        Ok(())
    }
}

impl Sink for RrdRecorder {
    fn topology(&mut self, model: &Model) -> Result<()> {
        self.write_topology(&Topology::from_model(model))
    }

    fn wants_frames(&self) -> bool {
        true
    }

    fn frame(&mut self, f: &Frame) -> Result<()> {
        self.write_frame(&RecordedFrame::from_frame(f))
    }

    fn row(&mut self, row: &Row) -> Result<()> {
        self.write_scalars(row.sample.step, row.sample.time, &row.scalars())
    }

    fn finish(&mut self) -> Result<()> {
        self.close()
    }
}

impl Drop for RrdRecorder {
    fn drop(&mut self) {
        let _ = self.close();
    }
}

/// Converts an MCAP recording into a Rerun file.
pub fn convert_to_rrd(rec: &super::Recording, path: &Path) -> Result<()> {
    let mut out = RrdRecorder::create(path)?;
    out.write_topology(&rec.topology)?;
    let step_col = rec.columns.iter().position(|c| c == "step");
    let time_col = rec.columns.iter().position(|c| c == "time_s");
    for row in &rec.rows {
        let values: Vec<(&str, f64)> = rec
            .columns
            .iter()
            .zip(row)
            .enumerate()
            .filter(|(i, _)| Some(*i) != step_col && Some(*i) != time_col)
            .map(|(_, (c, v))| (c.as_str(), *v))
            .collect();
        let step = step_col.map_or(0, |i| row[i] as u64);
        let time = time_col.map_or(0.0, |i| row[i]);
        out.write_scalars(step, time, &values)?;
    }
    for f in &rec.frames {
        out.write_frame(f)?;
    }
    out.close()
}
