//! The inputs of the commands: scenes, objects (built-in or meshes, with their collision
//! geometry), poses on the command line or in JSON files.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use pomnetf_geometry::object::{Split, builtin_objects};
use pomnetf_geometry::{CollisionModel, Object, Pose, Scene};
use serde_json::Value;

/// How a mesh file becomes collision geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Collision {
    /// One convex hull (fast; fills concavities).
    Hull,
    /// The convex pieces in `convex/<file name>` beside the mesh (as in ../shared/assets/ycb).
    Pieces,
    /// A V-HACD decomposition computed on load (slow).
    Vhacd,
}

pub(crate) fn load_scene(name_or_path: &str) -> anyhow::Result<Scene> {
    Ok(Scene::resolve(name_or_path)?)
}

/// A built-in object name, or a mesh file with the chosen collision geometry.
pub(crate) fn load_object(name_or_path: &str, collision: Collision) -> anyhow::Result<Object> {
    let path = Path::new(name_or_path);
    if collision == Collision::Hull || path.extension().is_none() {
        return Ok(Object::resolve(name_or_path)?);
    }
    Ok(Object::from_mesh_file(path, &collision_model(path, collision)?)?)
}

pub(crate) fn collision_model(mesh: &Path, collision: Collision) -> anyhow::Result<CollisionModel> {
    Ok(match collision {
        Collision::Hull => CollisionModel::ConvexHull,
        Collision::Vhacd => CollisionModel::Vhacd,
        Collision::Pieces => {
            let file_name =
                mesh.file_name().with_context(|| format!("{}: not a file", mesh.display()))?;
            let pieces = mesh.parent().unwrap_or(Path::new(".")).join("convex").join(file_name);
            if !pieces.exists() {
                bail!(
                    "{}: --collision pieces needs the convex pieces in {}, which does not exist",
                    mesh.display(),
                    pieces.display()
                );
            }
            CollisionModel::ConvexPieces(pieces)
        }
    })
}

/// A pose written `x,y,z,roll,pitch,yaw`.
pub(crate) fn parse_pose(text: &str) -> anyhow::Result<Pose> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>().with_context(|| format!("`{v}` is not a number")))
        .collect::<anyhow::Result<_>>()?;
    let Ok(a) = <[f64; 6]>::try_from(values.as_slice()) else {
        bail!("`{text}`: expected x,y,z,roll,pitch,yaw (6 numbers)");
    };
    let pose = Pose { x: a[0], y: a[1], z: a[2], roll: a[3], pitch: a[4], yaw: a[5] };
    pomnetf_geometry::error::check_poses_finite(&[pose])?;
    Ok(pose.wrapped())
}

/// Reads a JSON list of poses. Coordinates are numbers; the strings "NaN", "inf" and "-inf" are
/// read too, so that a non-finite value gets a clear error naming the pose and coordinate.
pub(crate) fn read_poses(path: &Path) -> anyhow::Result<Vec<Pose>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let value: Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not valid JSON", path.display()))?;
    let Value::Array(items) = value else {
        bail!("{}: expected a list of [x, y, z, roll, pitch, yaw]", path.display());
    };
    let mut res = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let coords = item.as_array().filter(|a| a.len() == 6).with_context(|| {
            format!(
                "{}: pose {i}: expected [x, y, z, roll, pitch, yaw], got {item}",
                path.display()
            )
        })?;
        let mut a = [0.0; 6];
        for (k, c) in coords.iter().enumerate() {
            a[k] = match c {
                Value::Number(n) => n.as_f64(),
                Value::String(s) => s.trim().parse::<f64>().ok(),
                _ => None,
            }
            .with_context(|| {
                format!("{}: pose {i}: coordinate {k} = {c} is not a number", path.display())
            })?;
        }
        res.push(Pose { x: a[0], y: a[1], z: a[2], roll: a[3], pitch: a[4], yaw: a[5] });
    }
    pomnetf_geometry::error::check_poses_finite(&res)
        .with_context(|| format!("{}", path.display()))?;
    Ok(res.into_iter().map(Pose::wrapped).collect())
}

/// The objects named by `--objects`: a split, a comma-separated list, a mesh folder or file.
pub(crate) fn load_objects(spec: &str, collision: Collision) -> anyhow::Result<Vec<Object>> {
    let res = match spec {
        "all" => builtin_objects(None)?,
        "seen" => builtin_objects(Some(Split::Seen))?,
        "unseen" => builtin_objects(Some(Split::Unseen))?,
        _ if Path::new(spec).is_dir() => {
            let mut files: Vec<PathBuf> = std::fs::read_dir(spec)
                .with_context(|| spec.to_string())?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                        e.eq_ignore_ascii_case("obj") || e.eq_ignore_ascii_case("stl")
                    })
                })
                .collect();
            files.sort();
            if files.is_empty() {
                bail!("{spec}: the folder holds no .obj or .stl mesh");
            }
            let mut res = Vec::with_capacity(files.len());
            for f in &files {
                res.push(Object::from_mesh_file(f, &collision_model(f, collision)?)?);
            }
            res
        }
        _ => spec
            .split(',')
            .map(|name| load_object(name.trim(), collision))
            .collect::<anyhow::Result<_>>()?,
    };
    if res.is_empty() {
        bail!("--objects {spec}: no objects selected");
    }
    Ok(res)
}
