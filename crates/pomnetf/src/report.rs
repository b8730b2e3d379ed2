//! JSON views of geometry types for the command line (the library keeps serde off its domain
//! types; these are the program's own output format).

use pomnetf_geometry::math::{Isometry3, Real};
use pomnetf_geometry::{ObstacleKind, Pose, Scene};
use serde_json::{Value, json};

/// A number, or `null` for infinities and NaN (which JSON cannot hold).
pub(crate) fn finite_or_null(v: Real) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

fn pose_json(iso: &Isometry3<Real>) -> Value {
    let p = Pose::from_isometry(iso);
    let q = iso.rotation;
    json!({ "xyz": [p.x, p.y, p.z], "rpy": [p.roll, p.pitch, p.yaw], "quat_wxyz": [q.w, q.i, q.j, q.k] })
}

/// The resolved scene: workspace bounds, robot base, speed constants, supports and obstacles.
pub(crate) fn scene_json(scene: &Scene) -> Value {
    let obstacles: Vec<Value> = scene
        .obstacles()
        .iter()
        .map(|o| {
            let mut entry = json!({ "name": o.name, "pose": pose_json(&o.world_from_obstacle) });
            match &o.kind {
                ObstacleKind::Primitive(p) => {
                    entry["kind"] = json!(p.kind());
                    for (name, values) in p.dimensions() {
                        entry[name] =
                            if values.len() == 1 { json!(values[0]) } else { json!(values) };
                    }
                }
                ObstacleKind::Mesh { path, scale, collision, half_extents } => {
                    entry["kind"] = json!("mesh");
                    entry["path"] = json!(path.display().to_string());
                    entry["scale"] = json!(scale);
                    entry["collision"] = json!(collision);
                    entry["extents"] = json!((half_extents * 2.0).as_slice());
                }
            }
            entry
        })
        .collect();
    let supports: Vec<Value> = scene
        .supports
        .iter()
        .map(
            |s| json!({ "name": s.name, "pose": pose_json(&s.world_from_support), "size": s.size }),
        )
        .collect();
    json!({
        "schema": 1,
        "name": scene.name,
        "description": scene.description,
        "source": scene.source.display().to_string(),
        "workspace": { "min": scene.workspace.mins.coords.as_slice(), "max": scene.workspace.maxs.coords.as_slice() },
        "robot_base": pose_json(&scene.world_from_base),
        "speed": { "d_min": scene.speed.d_min, "d_max": scene.speed.d_max, "s_const": scene.speed.s_const },
        "supports": supports,
        "obstacles": obstacles,
    })
}
