//! Foxglove's well-known schemas, JSON-encoded: each frame as a `foxglove.SceneUpdate` with
//! the deformed wall (a triangle list coloured by compressive stress) and its broken
//! crack elements (red line segments), so that Foxglove's 3D panel draws the run.
use super::replay::{RecordedFrame, Topology};
use super::stress_rgb;
use serde::Serialize;

/// Topic of the scene updates.
pub const SCENE: &str = "/foxglove/scene";

/// The schema record of [`SCENE`]: Foxglove recognises `foxglove.SceneUpdate` by name;
/// this text describes the part of it that fdem writes (entities of triangles and lines).
pub const SCENE_SCHEMA: &str = r#"{"title":"foxglove.SceneUpdate","description":"fdem frame: entity `wall` (one triangle list, a colour per vertex) and entity `cracks` (a line list of the broken crack elements)","type":"object","properties":{"deletions":{"type":"array"},"entities":{"type":"array","items":{"type":"object","properties":{"timestamp":{"type":"object"},"frame_id":{"type":"string"},"id":{"type":"string"},"lines":{"type":"array"},"triangles":{"type":"array"}}}}}}"#;

#[derive(Serialize)]
struct Time {
    sec: u32,
    nsec: u32,
}

#[derive(Serialize, Clone, Copy)]
struct Vec3 {
    x: f32,
    y: f32,
    z: f32,
}

#[derive(Serialize)]
struct Quaternion {
    x: f32,
    y: f32,
    z: f32,
    w: f32,
}

#[derive(Serialize)]
struct Pose {
    position: Vec3,
    orientation: Quaternion,
}

#[derive(Serialize, Clone, Copy)]
struct Color {
    r: f32,
    g: f32,
    b: f32,
    a: f32,
}

#[derive(Serialize)]
struct Triangles {
    pose: Pose,
    points: Vec<Vec3>,
    color: Color,
    colors: Vec<Color>,
    indices: Vec<u32>,
}

#[derive(Serialize)]
struct Lines {
    /// 2 = LINE_LIST: segments 0-1, 2-3, …
    #[serde(rename = "type")]
    kind: u8,
    pose: Pose,
    /// Pixels when `scale_invariant`.
    thickness: f32,
    scale_invariant: bool,
    points: Vec<Vec3>,
    color: Color,
    colors: Vec<Color>,
    indices: Vec<u32>,
}

#[derive(Serialize)]
struct Entity {
    timestamp: Time,
    frame_id: &'static str,
    id: &'static str,
    lifetime: Time,
    frame_locked: bool,
    metadata: Vec<()>,
    arrows: Vec<()>,
    cubes: Vec<()>,
    spheres: Vec<()>,
    cylinders: Vec<()>,
    lines: Vec<Lines>,
    triangles: Vec<Triangles>,
    texts: Vec<()>,
    models: Vec<()>,
}

/// A `foxglove.SceneUpdate` message.
#[derive(Serialize)]
pub struct SceneUpdate {
    deletions: Vec<()>,
    entities: Vec<Entity>,
}

fn identity() -> Pose {
    let zero = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };
    let orientation = Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };
    Pose {
        position: zero,
        orientation,
    }
}

fn entity(id: &'static str, time: f64) -> Entity {
    let t = time.max(0.0);
    let timestamp = Time {
        sec: t.floor().min(u32::MAX as f64) as u32,
        nsec: ((t - t.floor()) * 1e9).min(999_999_999.0) as u32,
    };
    Entity {
        timestamp,
        frame_id: "wall",
        id,
        lifetime: Time { sec: 0, nsec: 0 },
        frame_locked: false,
        metadata: vec![],
        arrows: vec![],
        cubes: vec![],
        spheres: vec![],
        cylinders: vec![],
        lines: vec![],
        triangles: vec![],
        texts: vec![],
        models: vec![],
    }
}

/// The frame as a scene update; `compression` is each triangle's compressive principal
/// stress ([`RecordedFrame::triangle_compression`]), coloured so that `scale` (Pa) is dark blue.
pub fn scene_update(
    t: &Topology,
    f: &RecordedFrame,
    compression: &[f64],
    scale: f64,
) -> SceneUpdate {
    let pos = |n: u32| {
        let k = 2 * n as usize;
        let (x, y) = (f.x_m.get(k), f.x_m.get(k + 1));
        Vec3 {
            x: x.copied().unwrap_or(0.0),
            y: y.copied().unwrap_or(0.0),
            z: 0.0,
        }
    };
    let scale = scale.max(f64::MIN_POSITIVE);
    let colour = |rgb: [u8; 3]| Color {
        r: rgb[0] as f32 / 255.0,
        g: rgb[1] as f32 / 255.0,
        b: rgb[2] as f32 / 255.0,
        a: 1.0,
    };
    let mut wall = entity("wall", f.time_s);
    wall.triangles.push(Triangles {
        pose: identity(),
        points: t.triangles.iter().flat_map(|tri| tri.map(pos)).collect(),
        color: colour(stress_rgb(0.0)),
        colors: compression
            .iter()
            .flat_map(|c| [colour(stress_rgb(c / scale)); 3])
            .collect(),
        indices: vec![],
    });
    let mut cracks = entity("cracks", f.time_s);
    cracks.lines.push(Lines {
        kind: 2,
        pose: identity(),
        thickness: 2.0,
        scale_invariant: true,
        points: f
            .broken
            .iter()
            .filter_map(|&j| t.joints.get(j))
            .flat_map(|n| [pos(n[0]), pos(n[1])])
            .collect(),
        color: colour([220, 20, 20]),
        colors: vec![],
        indices: vec![],
    });
    SceneUpdate {
        deletions: vec![],
        entities: vec![wall, cracks],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles, one broken crack element: three vertices and colours per triangle,
    /// one segment of two points, the most compressed triangle dark blue.
    #[test]
    fn a_frame_as_a_scene_update() {
        let t = Topology {
            nodes: vec![
                [0.0, 0.0],
                [1.0, 0.0],
                [0.0, 1.0],
                [1.0, 0.0],
                [1.0, 1.0],
                [0.0, 1.0],
            ],
            triangles: vec![[0, 1, 2], [3, 4, 5]],
            tri_body: vec![0, 0],
            bodies: vec![],
            joints: vec![[1, 2, 5, 3]],
            joint_between_blocks: vec![false],
        };
        let f = RecordedFrame {
            step: 10,
            time_s: 1.25,
            x_m: t
                .nodes
                .iter()
                .flat_map(|p| [p[0] as f32, p[1] as f32])
                .collect(),
            damage: vec![1.0],
            broken: vec![0],
            stress_pa: vec![0.0, -2e6, 0.0, 0.0, 0.0, 0.0],
            ..Default::default()
        };
        let compression = f.triangle_compression(t.triangles.len());
        assert_eq!(compression, [2e6, 0.0]);
        let v = serde_json::to_value(scene_update(&t, &f, &compression, 2e6)).unwrap();
        let wall = &v["entities"][0];
        assert_eq!(wall["timestamp"]["sec"], 1);
        assert_eq!(wall["timestamp"]["nsec"], 250_000_000);
        let tri = &wall["triangles"][0];
        assert_eq!(tri["points"].as_array().unwrap().len(), 6);
        assert_eq!(tri["colors"].as_array().unwrap().len(), 6);
        let blue = tri["colors"][0]["b"].as_f64().unwrap();
        assert!((blue - 140.0 / 255.0).abs() < 1e-6, "{blue}");
        let lines = &v["entities"][1]["lines"][0];
        assert_eq!(lines["type"], 2);
        assert_eq!(lines["points"][0]["x"], 1.0);
        assert_eq!(lines["points"].as_array().unwrap().len(), 2);
    }
}
