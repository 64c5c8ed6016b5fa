//! `run --mcap FILE`: the run as an MCAP file (the log format of Foxglove and ROS 2), in JSON
//! messages with Foxglove's well-known schemas, so Foxglove opens it with no set-up.
//!
//! ```text
//! topic        schema (jsonschema)       one message per written instant, holding
//! /tf          foxglove.FrameTransforms  world -> vehicle_<id>: position, heading as a
//!                                        rotation about +z
//! /poses       foxglove.PosesInFrame     every vehicle's pose in frame "world", by id
//! /scene       foxglove.SceneUpdate      entity "vehicle <id>": a disc (cylinder) of the
//!                                        vehicle's radius (d_sep/2 by default) coloured by
//!                                        state, an arrow along its heading
//! /bands       foxglove.SceneUpdate      entity "bands <id>": each united conflicting-heading
//!                                        arc (Fig. 2/9) as a line around the vehicle
//! /bands/data  deconflict.HeadingBands   the same as numbers: id, in_conflict, γ+, γ-, u,
//!                                        u_d, bands [{lo, hi}] (schema: HEADING_BANDS_SCHEMA)
//! ```
//!
//! Log and publish times are the simulation time t in nanoseconds (the file starts at 0);
//! instants are written as in `trajectory.csv` (every `--record-every`-th). States: `free`
//! (flies u_d), `constrained` (deviates from u_d, not in conflict), `in conflict` (the heading
//! is inside a united cone), `colliding` (closer than d_sep to a sensed vehicle), also in each
//! entity's metadata. The file is written whole (temporary file, renamed at the end), without
//! compression (the `mcap` crate's compressors are C libraries).
//!
//! # Runtime and size
//! The bands are the cones of every vehicle against all others, O(n² + n k log k) per written
//! instant for n vehicles sensing k each. About 2.6 kB per vehicle per written instant
//! (`random_disc --sensing-range 8`, 20 vehicles, 4001 instants: 207 MB in 1 s of CPU;
//! `--record-every 10`: 21 MB): thin large runs with `--record-every`.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use deconflict_sim::{world_bands, SimError, WholeFile, World};
use mcap::records::MessageHeader;
use mcap::write::NoSeek;
use serde::Serialize;
use serde_json::json;

/// The JSON schema of `/bands/data` (`deconflict.HeadingBands`).
pub const HEADING_BANDS_SCHEMA: &str = r#"{
  "title": "deconflict.HeadingBands",
  "description": "Every vehicle's conflicting headings (collision cones after union) and the control the paper's law computes, at one instant",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "title": "time", "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "description": "Simulation time"},
    "vehicles": {
      "type": "array",
      "description": "One entry per vehicle, by id",
      "items": {
        "type": "object",
        "properties": {
          "id": {"type": "integer", "description": "Vehicle id"},
          "in_conflict": {"type": "boolean", "description": "The heading is inside a united cone"},
          "gamma_plus": {"type": ["number", "null"], "description": "γ+, rad (null: no cone)"},
          "gamma_minus": {"type": ["number", "null"], "description": "γ-, rad (null: no cone)"},
          "u": {"type": "number", "description": "Flown turn rate, rad/s"},
          "u_desired": {"type": "number", "description": "Desired turn rate after saturation, rad/s"},
          "bands": {
            "type": "array",
            "description": "Conflicting headings, rad counter-clockwise from +x: lo in [0, 2π), hi = lo + width (may exceed 2π), sorted by lo",
            "items": {"type": "object", "properties": {"lo": {"type": "number"}, "hi": {"type": "number"}}}
          }
        }
      }
    }
  }
}"#;

/// Schema names and descriptions of the Foxglove schemas this export uses: each schema
/// document lists the fields written (Foxglove reads the messages by the schema's name).
const FOXGLOVE: [(&str, &str); 3] = [
    (
        "foxglove.FrameTransforms",
        "A list of transforms between coordinate frames",
    ),
    (
        "foxglove.PosesInFrame",
        "An array of timestamped poses for an object or reference frame in 3D space",
    ),
    (
        "foxglove.SceneUpdate",
        "An update to the entities displayed in a 3D scene",
    ),
];

/// The topics, in channel order: (topic, schema name).
pub const TOPICS: [(&str, &str); 5] = [
    ("/tf", "foxglove.FrameTransforms"),
    ("/poses", "foxglove.PosesInFrame"),
    ("/scene", "foxglove.SceneUpdate"),
    ("/bands", "foxglove.SceneUpdate"),
    ("/bands/data", "deconflict.HeadingBands"),
];

/// Colours by state, RGBA in [0, 1]: free, constrained, in conflict, colliding.
const STATE_COLOURS: [(&str, [f64; 4]); 4] = [
    ("free", [0.20, 0.65, 0.30, 0.6]),
    ("constrained", [0.95, 0.70, 0.10, 0.7]),
    ("in conflict", [0.90, 0.40, 0.05, 0.8]),
    ("colliding", [0.85, 0.05, 0.05, 0.9]),
];

/// Most degrees between two points of a drawn band arc.
const ARC_STEP_DEG: f64 = 10.0;
/// A drawn arc's points are rounded to 1 / this (units): they are a picture, and full
/// precision would triple the file (the numbers are in `/bands/data`).
const ARC_SCALE: f64 = 1e4;

/// An MCAP file being written, one instant at a time ([`McapExport::observe`]).
pub struct McapExport {
    writer: mcap::Writer<NoSeek<WholeFile>>,
    path: PathBuf,
    every: usize,
    channels: [u16; TOPICS.len()],
    sequence: u32,
    messages: u64,
    order: Vec<usize>,
    buf: Vec<u8>,
}

/// A written file's summary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct McapWritten {
    /// Where it is.
    pub path: PathBuf,
    /// Messages written, over all topics.
    pub messages: u64,
}

impl McapExport {
    /// Starts writing `path` (under a temporary name until [`McapExport::finish`]), writing
    /// every `every`-th instant (0 is taken as 1).
    pub fn create(path: &Path, every: usize) -> Result<Self> {
        let ctx = || format!("{}: cannot write the MCAP file", path.display());
        let file = WholeFile::create(path).with_context(ctx)?;
        let mut writer = mcap::WriteOptions::new()
            .compression(None)
            .disable_seeking(true)
            .create(NoSeek::new(file))
            .with_context(ctx)?;
        let mut schema_ids = BTreeMap::new();
        for (name, description) in FOXGLOVE {
            let doc = foxglove_schema(name, description);
            let id = writer
                .add_schema(name, "jsonschema", doc.as_bytes())
                .with_context(ctx)?;
            schema_ids.insert(name, id);
        }
        let id = writer
            .add_schema(
                "deconflict.HeadingBands",
                "jsonschema",
                HEADING_BANDS_SCHEMA.as_bytes(),
            )
            .with_context(ctx)?;
        schema_ids.insert("deconflict.HeadingBands", id);
        let mut channels = [0; TOPICS.len()];
        for (slot, (topic, schema)) in channels.iter_mut().zip(TOPICS) {
            *slot = writer
                .add_channel(schema_ids[schema], topic, "json", &BTreeMap::new())
                .with_context(ctx)?;
        }
        Ok(McapExport {
            writer,
            path: path.to_path_buf(),
            every: every.max(1),
            channels,
            sequence: 0,
            messages: 0,
            order: Vec::new(),
            buf: Vec::new(),
        })
    }

    /// Writes the world's current instant if its index is a multiple of `every`. Call from
    /// [`World::run`]'s `on_frame`; an error names the file.
    pub fn observe(&mut self, world: &World) -> Result<(), SimError> {
        if !world.step_index().is_multiple_of(self.every) {
            return Ok(());
        }
        let ns = (world.time() * 1e9).round() as u64;
        let timestamp = Time {
            sec: ns / 1_000_000_000,
            nsec: ns % 1_000_000_000,
        };
        let vehicles = world.vehicles();
        // By id, whatever order the world keeps its vehicles in.
        self.order.clear();
        self.order.extend(0..vehicles.len());
        self.order.sort_by_key(|&i| vehicles[i].id);

        let n = self.order.len();
        let (mut tf, mut poses, mut scene, mut arcs, mut data) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for &i in &self.order {
            let (v, s) = (&vehicles[i], &world.states()[i]);
            let step = &world.steps()[i];
            let c = &step.command;
            let h = s.heading;
            let position = Vector3 {
                x: s.position.x,
                y: s.position.y,
                z: 0.0,
            };
            let orientation = Quaternion {
                x: 0.0,
                y: 0.0,
                z: (h / 2.0).sin(),
                w: (h / 2.0).cos(),
            };
            let pose = Pose {
                position,
                orientation,
            };
            tf.push(FrameTransform {
                timestamp,
                parent_frame_id: "world",
                child_frame_id: format!("vehicle_{}", v.id),
                translation: position,
                rotation: orientation,
            });
            poses.push(pose);

            let touching = (vehicles.get(step.nearest_index as usize))
                .is_some_and(|other| step.nearest < v.radius + other.radius);
            let state = if touching {
                3
            } else if c.in_conflict {
                2
            } else if !c.follows_desired {
                1
            } else {
                0
            };
            let (state_name, rgba) = STATE_COLOURS[state];
            let r = v.radius;
            let metadata = [KeyValue {
                key: "state",
                value: state_name,
            }];
            scene.push(Entity {
                timestamp,
                frame_id: "world",
                id: format!("vehicle {}", v.id),
                lifetime: Time::ZERO,
                frame_locked: false,
                metadata,
                cylinders: vec![Cylinder {
                    pose,
                    size: Vector3 {
                        x: 2.0 * r,
                        y: 2.0 * r,
                        z: 0.02 * r,
                    },
                    bottom_scale: 1.0,
                    top_scale: 1.0,
                    color: Color::from(rgba),
                }],
                arrows: vec![Arrow {
                    pose,
                    shaft_length: 1.2 * r,
                    shaft_diameter: 0.12 * r,
                    head_length: 0.4 * r,
                    head_diameter: 0.3 * r,
                    color: Color::from([0.1, 0.1, 0.1, 1.0]),
                }],
                lines: Vec::new(),
            });

            let b = world_bands(world, i)?;
            arcs.push(Entity {
                timestamp,
                frame_id: "world",
                id: format!("bands {}", v.id),
                lifetime: Time::ZERO,
                frame_locked: false,
                metadata,
                cylinders: Vec::new(),
                arrows: Vec::new(),
                lines: (b.bands.iter())
                    .map(|&(lo, hi)| Line {
                        r#type: 0,
                        pose: Pose::IDENTITY,
                        thickness: 0.15 * r,
                        scale_invariant: false,
                        points: arc_points(position.x, position.y, 1.6 * r, lo, hi),
                        color: Color::from([0.85, 0.1, 0.1, 0.8]),
                        colors: [],
                        indices: [],
                    })
                    .collect(),
            });
            data.push(VehicleBandsMsg {
                id: v.id,
                in_conflict: c.in_conflict,
                gamma_plus: c.gamma_plus.is_finite().then_some(c.gamma_plus),
                gamma_minus: c.gamma_minus.is_finite().then_some(c.gamma_minus),
                u: c.u,
                u_desired: c.u_desired,
                bands: b.bands.iter().map(|&(lo, hi)| Band { lo, hi }).collect(),
            });
        }
        let messages: [&dyn erased::Json; TOPICS.len()] = [
            &FrameTransforms { transforms: tf },
            &PosesInFrame {
                timestamp,
                frame_id: "world",
                poses,
            },
            &SceneUpdate {
                deletions: [],
                entities: scene,
            },
            &SceneUpdate {
                deletions: [],
                entities: arcs,
            },
            &HeadingBands {
                timestamp,
                vehicles: data,
            },
        ];
        for (channel, message) in self.channels.into_iter().zip(messages) {
            let io = |e: String| SimError::Io {
                path: self.path.clone(),
                source: std::io::Error::other(e),
            };
            self.buf.clear();
            message
                .write_json(&mut self.buf)
                .map_err(|e| io(e.to_string()))?;
            let header = MessageHeader {
                channel_id: channel,
                sequence: self.sequence,
                log_time: ns,
                publish_time: ns,
            };
            self.writer
                .write_to_known_channel(&header, &self.buf)
                .map_err(|e| io(e.to_string()))?;
            self.messages += 1;
        }
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }

    /// Writes the summary and renames the file to its final name.
    pub fn finish(mut self) -> Result<McapWritten> {
        let ctx = || format!("{}: cannot write", self.path.display());
        self.writer.finish().with_context(ctx)?;
        let file = self.writer.into_inner().into_inner();
        file.commit().with_context(ctx)?;
        Ok(McapWritten {
            path: self.path,
            messages: self.messages,
        })
    }
}

/// A JSON schema document naming a Foxglove well-known schema, with the fields this export
/// writes (Foxglove's own definitions: <https://docs.foxglove.dev/docs/sdk/schemas>).
fn foxglove_schema(name: &str, description: &str) -> String {
    let time = json!({"type": "object", "title": "time", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}});
    let vector3 = json!({"title": "foxglove.Vector3", "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}});
    let quaternion = json!({"title": "foxglove.Quaternion", "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"},
        "w": {"type": "number"}}});
    let pose = json!({"title": "foxglove.Pose", "type": "object", "properties": {
        "position": vector3, "orientation": quaternion}});
    let color = json!({"title": "foxglove.Color", "type": "object", "properties": {
        "r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"},
        "a": {"type": "number"}}});
    let properties = match name {
        "foxglove.FrameTransforms" => json!({"transforms": {"type": "array", "items": {
            "title": "foxglove.FrameTransform", "type": "object", "properties": {
                "timestamp": time, "parent_frame_id": {"type": "string"},
                "child_frame_id": {"type": "string"}, "translation": vector3,
                "rotation": quaternion}}}}),
        "foxglove.PosesInFrame" => json!({
            "timestamp": time, "frame_id": {"type": "string"},
            "poses": {"type": "array", "items": pose}}),
        _ => json!({
            "deletions": {"type": "array", "items": {
                "title": "foxglove.SceneEntityDeletion", "type": "object", "properties": {
                    "timestamp": time, "type": {"type": "integer"}, "id": {"type": "string"}}}},
            "entities": {"type": "array", "items": {
                "title": "foxglove.SceneEntity", "type": "object", "properties": {
                    "timestamp": time,
                    "frame_id": {"type": "string"},
                    "id": {"type": "string"},
                    "lifetime": {"type": "object", "title": "duration", "properties": {
                        "sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
                    "frame_locked": {"type": "boolean"},
                    "metadata": {"type": "array", "items": {
                        "title": "foxglove.KeyValuePair", "type": "object", "properties": {
                            "key": {"type": "string"}, "value": {"type": "string"}}}},
                    "arrows": {"type": "array", "items": {
                        "title": "foxglove.ArrowPrimitive", "type": "object", "properties": {
                            "pose": pose, "shaft_length": {"type": "number"},
                            "shaft_diameter": {"type": "number"},
                            "head_length": {"type": "number"},
                            "head_diameter": {"type": "number"}, "color": color}}},
                    "cylinders": {"type": "array", "items": {
                        "title": "foxglove.CylinderPrimitive", "type": "object", "properties": {
                            "pose": pose, "size": vector3, "bottom_scale": {"type": "number"},
                            "top_scale": {"type": "number"}, "color": color}}},
                    "lines": {"type": "array", "items": {
                        "title": "foxglove.LinePrimitive", "type": "object", "properties": {
                            "type": {"type": "integer",
                                     "description": "0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},
                            "pose": pose, "thickness": {"type": "number"},
                            "scale_invariant": {"type": "boolean"},
                            "points": {"type": "array", "items": vector3},
                            "color": color,
                            "colors": {"type": "array", "items": color},
                            "indices": {"type": "array", "items": {"type": "integer"}}}}}}}}}),
    };
    let doc = json!({
        "title": name,
        "description": description,
        "type": "object",
        "properties": properties,
    });
    doc.to_string()
}

/// Points of the arc of radius `r` around `(x, y)` from heading `lo` to `hi` (rad), at most
/// [`ARC_STEP_DEG`] apart, rounded to 1 / [`ARC_SCALE`].
fn arc_points(x: f64, y: f64, r: f64, lo: f64, hi: f64) -> Vec<Vector3> {
    let width = (hi - lo).clamp(0.0, TAU);
    let n = ((width.to_degrees() / ARC_STEP_DEG).ceil() as usize).max(1);
    let round = |v: f64| (v * ARC_SCALE).round() / ARC_SCALE;
    (0..=n)
        .map(|k| {
            let a = lo + width * k as f64 / n as f64;
            Vector3 {
                x: round(x + r * a.cos()),
                y: round(y + r * a.sin()),
                z: 0.0,
            }
        })
        .collect()
}

/// The messages, serialised as they are declared (Foxglove's field names).
mod erased {
    /// A message that writes itself as JSON.
    pub(super) trait Json {
        fn write_json(&self, out: &mut Vec<u8>) -> serde_json::Result<()>;
    }

    impl<T: serde::Serialize> Json for T {
        fn write_json(&self, out: &mut Vec<u8>) -> serde_json::Result<()> {
            serde_json::to_writer(out, self)
        }
    }
}

/// `time` / `duration` of Foxglove's schemas.
#[derive(Clone, Copy, Serialize)]
struct Time {
    sec: u64,
    nsec: u64,
}

impl Time {
    const ZERO: Time = Time { sec: 0, nsec: 0 };
}

#[derive(Clone, Copy, Serialize)]
struct Vector3 {
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Clone, Copy, Serialize)]
struct Quaternion {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

#[derive(Clone, Copy, Serialize)]
struct Pose {
    position: Vector3,
    orientation: Quaternion,
}

impl Pose {
    const IDENTITY: Pose = Pose {
        position: Vector3 {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        },
        orientation: Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        },
    };
}

#[derive(Clone, Copy, Serialize)]
struct Color {
    r: f64,
    g: f64,
    b: f64,
    a: f64,
}

impl From<[f64; 4]> for Color {
    fn from([r, g, b, a]: [f64; 4]) -> Self {
        Color { r, g, b, a }
    }
}

#[derive(Serialize)]
struct FrameTransform {
    timestamp: Time,
    parent_frame_id: &'static str,
    child_frame_id: String,
    translation: Vector3,
    rotation: Quaternion,
}

#[derive(Serialize)]
struct FrameTransforms {
    transforms: Vec<FrameTransform>,
}

#[derive(Serialize)]
struct PosesInFrame {
    timestamp: Time,
    frame_id: &'static str,
    poses: Vec<Pose>,
}

#[derive(Clone, Copy, Serialize)]
struct KeyValue {
    key: &'static str,
    value: &'static str,
}

#[derive(Serialize)]
struct Cylinder {
    pose: Pose,
    size: Vector3,
    bottom_scale: f64,
    top_scale: f64,
    color: Color,
}

#[derive(Serialize)]
struct Arrow {
    pose: Pose,
    shaft_length: f64,
    shaft_diameter: f64,
    head_length: f64,
    head_diameter: f64,
    color: Color,
}

#[derive(Serialize)]
struct Line {
    /// 0: LINE_STRIP.
    r#type: u8,
    pose: Pose,
    thickness: f64,
    scale_invariant: bool,
    points: Vec<Vector3>,
    color: Color,
    colors: [Color; 0],
    indices: [u32; 0],
}

#[derive(Serialize)]
struct Entity {
    timestamp: Time,
    frame_id: &'static str,
    id: String,
    lifetime: Time,
    frame_locked: bool,
    metadata: [KeyValue; 1],
    cylinders: Vec<Cylinder>,
    arrows: Vec<Arrow>,
    lines: Vec<Line>,
}

#[derive(Serialize)]
struct SceneUpdate {
    deletions: [u8; 0],
    entities: Vec<Entity>,
}

#[derive(Serialize)]
struct Band {
    lo: f64,
    hi: f64,
}

#[derive(Serialize)]
struct VehicleBandsMsg {
    id: u32,
    in_conflict: bool,
    /// `None` (JSON null) without a cone.
    gamma_plus: Option<f64>,
    gamma_minus: Option<f64>,
    u: f64,
    u_desired: f64,
    bands: Vec<Band>,
}

#[derive(Serialize)]
struct HeadingBands {
    timestamp: Time,
    vehicles: Vec<VehicleBandsMsg>,
}
