//! The MCAP recorder: JSON messages on fdem's three channels and Foxglove's scene topic,
//! chunked and zstd-compressed.
use super::foxglove;
use super::replay::{RecordedFrame, Topology};
use super::{Frame, Row, Sink};
use crate::error::{FdemError, Result};
use crate::model::Model;
use mcap::records::MessageHeader;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Topics of a recording (see docs/recording.md).
pub const TOPOLOGY: &str = "/fdem/topology";
pub const FRAME: &str = "/fdem/frame";
pub const SCALARS: &str = "/fdem/scalars";

/// Writes a recording; the file is created (and so checked) before the run starts.
pub struct McapRecorder {
    path: PathBuf,
    writer: Option<mcap::Writer<BufWriter<File>>>,
    channels: [u16; 4],
    sequence: u32,
    /// For the scene updates: the topology, and the largest compression so far (Pa).
    topology: Topology,
    stress_scale: f64,
}

fn err(path: &Path, e: impl std::fmt::Display) -> FdemError {
    FdemError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl McapRecorder {
    pub fn create(path: &Path) -> Result<Self> {
        let file = File::create(path).map_err(|source| FdemError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let mut w = mcap::Writer::new(BufWriter::new(file)).map_err(|e| err(path, e))?;
        let schema = |w: &mut mcap::Writer<BufWriter<File>>, name: &str, body: &str| {
            w.add_schema(name, "jsonschema", body.as_bytes())
        };
        let s0 = schema(&mut w, "fdem.Topology", r#"{"type":"object","properties":{"nodes":{"type":"array"},"triangles":{"type":"array"},"tri_body":{"type":"array"},"bodies":{"type":"array"},"joints":{"type":"array"},"joint_between_blocks":{"type":"array"}}}"#).map_err(|e| err(path, e))?;
        let s1 = schema(&mut w, "fdem.Frame", r#"{"type":"object","properties":{"step":{"type":"integer"},"time_s":{"type":"number"},"x_m":{"type":"array","items":{"type":"number"}},"damage":{"type":"array"},"broken":{"type":"array"},"stress_pa":{"type":"array","items":{"type":"number"}},"compression_strain":{"type":"array","items":{"type":"number"}},"contact_nodes":{"type":"array","items":{"type":"integer"}},"contact_n":{"type":"array","items":{"type":"number"}}}}"#).map_err(|e| err(path, e))?;
        let s2 = schema(
            &mut w,
            "fdem.Scalars",
            r#"{"type":"object","additionalProperties":{"type":"number"}}"#,
        )
        .map_err(|e| err(path, e))?;
        let meta = BTreeMap::new();
        let c0 = w
            .add_channel(s0, TOPOLOGY, "json", &meta)
            .map_err(|e| err(path, e))?;
        let c1 = w
            .add_channel(s1, FRAME, "json", &meta)
            .map_err(|e| err(path, e))?;
        let c2 = w
            .add_channel(s2, SCALARS, "json", &meta)
            .map_err(|e| err(path, e))?;
        let s3 = schema(&mut w, "foxglove.SceneUpdate", foxglove::SCENE_SCHEMA)
            .map_err(|e| err(path, e))?;
        let c3 = w
            .add_channel(s3, foxglove::SCENE, "json", &meta)
            .map_err(|e| err(path, e))?;
        Ok(Self {
            path: path.to_path_buf(),
            writer: Some(w),
            channels: [c0, c1, c2, c3],
            sequence: 0,
            topology: Topology::default(),
            stress_scale: 0.0,
        })
    }

    fn write(&mut self, channel: usize, time: f64, value: &impl serde::Serialize) -> Result<()> {
        let data = serde_json::to_vec(value).map_err(|e| err(&self.path, e))?;
        let ns = (time.max(0.0) * 1e9) as u64;
        self.sequence += 1;
        let header = MessageHeader {
            channel_id: self.channels[channel],
            sequence: self.sequence,
            log_time: ns,
            publish_time: ns,
        };
        let path = self.path.clone();
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| err(&path, "recording already finished"))?;
        w.write_to_known_channel(&header, &data)
            .map_err(|e| err(&path, e))
    }
}

impl Sink for McapRecorder {
    fn topology(&mut self, m: &Model) -> Result<()> {
        let t = Topology::from_model(m);
        self.write(0, 0.0, &t)?;
        self.topology = t;
        Ok(())
    }

    fn wants_frames(&self) -> bool {
        true
    }

    fn frame(&mut self, f: &Frame) -> Result<()> {
        let r = RecordedFrame::from_frame(f);
        self.write(1, f.time, &r)?;
        let compression = r.triangle_compression(self.topology.triangles.len());
        self.stress_scale = compression.iter().fold(self.stress_scale, |a, &c| a.max(c));
        let scene = foxglove::scene_update(&self.topology, &r, &compression, self.stress_scale);
        self.write(3, f.time, &scene)
    }

    fn row(&mut self, row: &Row) -> Result<()> {
        let (step, time, values) = (row.sample.step, row.sample.time, row.scalars());
        let mut m = serde_json::Map::new();
        m.insert("step".into(), step.into());
        m.insert("time_s".into(), time.into());
        for (k, v) in &values {
            m.insert((*k).into(), serde_json::json!(v));
        }
        self.write(2, time, &serde_json::Value::Object(m))
    }

    fn finish(&mut self) -> Result<()> {
        if let Some(mut w) = self.writer.take() {
            w.finish().map_err(|e| err(&self.path, e))?;
        }
        Ok(())
    }
}

impl Drop for McapRecorder {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
