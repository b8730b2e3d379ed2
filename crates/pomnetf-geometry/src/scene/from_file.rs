//! A scene built from its file ([`crate::format::SceneFile`]): every value checked, an error
//! naming the file, the field as a dotted path and the value.

use std::path::Path;

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::shape::SharedShape;

use super::{
    Obstacle, ObstacleKind, Region, SUPPORT_TOLERANCE, Scene, SpeedConstants, Support,
    obstacle_under,
};
use crate::error::{Error, FieldErrorKind, Result};
use crate::format::{self, SceneFile, check_finite, check_positive, pose_of};
use crate::math::{Isometry3, Point3, Real, Translation3, UnitQuaternion, Vector3};
use crate::parts::{ShapeSpec, compound_aabb};
use crate::shape::Primitive;

/// Parses and checks a scene file's `text`; `source` names it in errors, `dir` resolves mesh paths.
pub(crate) fn parse_scene(text: &str, source: &Path, dir: &Path) -> Result<Scene> {
    let file: SceneFile = format::parse(text, source)?;
    format::check_schema(source, file.schema)?;
    check_finite(source, "workspace.min", &file.workspace.min)?;
    check_finite(source, "workspace.max", &file.workspace.max)?;
    for i in 0..3 {
        if file.workspace.max[i] <= file.workspace.min[i] {
            return Err(Error::invalid(
                source,
                format!("workspace.max[{i}]"),
                file.workspace.max[i],
                FieldErrorKind::NotAbove {
                    bound_field: format!("workspace.min[{i}]"),
                    bound: file.workspace.min[i],
                },
            ));
        }
    }
    let workspace = Aabb::new(Point3::from(file.workspace.min), Point3::from(file.workspace.max));
    check_finite(source, "robot.base_xyz", &file.robot.base_xyz)?;
    check_finite(source, "robot.base_rpy", &file.robot.base_rpy)?;
    let world_from_base = pose_of(&file.robot.base_xyz, &file.robot.base_rpy);

    check_positive(source, "speed.d_min", &[file.speed.d_min])?;
    check_positive(source, "speed.d_max", &[file.speed.d_max])?;
    check_positive(source, "speed.s_const", &[file.speed.s_const])?;
    if file.speed.d_max <= file.speed.d_min {
        return Err(Error::invalid(
            source,
            "speed.d_max",
            file.speed.d_max,
            FieldErrorKind::NotAbove {
                bound_field: "speed.d_min".to_string(),
                bound: file.speed.d_min,
            },
        ));
    }
    let speed = SpeedConstants {
        d_min: file.speed.d_min,
        d_max: file.speed.d_max,
        s_const: file.speed.s_const,
    };

    let mut supports = Vec::new();
    for (i, s) in file.supports.iter().enumerate() {
        let at = format!("supports[{i}]");
        check_finite(source, &format!("{at}.xyz"), &s.xyz)?;
        check_finite(source, &format!("{at}.rpy"), &s.rpy)?;
        check_positive(source, &format!("{at}.size"), &s.size)?;
        supports.push(Support {
            name: s.name.clone(),
            world_from_support: pose_of(&s.xyz, &s.rpy),
            size: s.size,
        });
    }

    let mut obstacles: Vec<Obstacle> = Vec::new();
    for (i, o) in file.obstacles.iter().enumerate() {
        let at = format!("obstacles[{i}]");
        let name = o.name.clone().unwrap_or_else(|| format!("obstacle_{i}"));
        if obstacles.iter().any(|other| other.name == name) {
            return Err(Error::invalid(
                source,
                format!("{at}.name"),
                format!("\"{name}\""),
                FieldErrorKind::Duplicate,
            ));
        }
        let world_from_obstacle = pose_of(&o.xyz, &o.rpy);
        let spec = ShapeSpec::of_entry(o, source, &at, dir)?;
        let obstacle = match spec {
            ShapeSpec::Primitive(p) => Obstacle::primitive(&name, p, world_from_obstacle),
            ref other => {
                let parts = other.convex_parts(source, &at)?;
                let (shape, kind) = match other {
                    ShapeSpec::Mesh { path, scale, collision } => {
                        let aabb = compound_aabb(&parts);
                        (
                            if parts.len() == 1 && parts[0].0 == Isometry3::identity() {
                                parts[0].1.clone()
                            } else {
                                SharedShape::compound(parts)
                            },
                            ObstacleKind::Mesh {
                                path: path.clone(),
                                scale: *scale,
                                collision: collision.as_str().to_string(),
                                half_extents: aabb.half_extents(),
                            },
                        )
                    }
                    _ => {
                        return Err(Error::invalid(
                            source,
                            format!("{at}.kind"),
                            format!("\"{}\"", o.shape.kind()),
                            FieldErrorKind::NotAnObstacle,
                        ));
                    }
                };
                Obstacle {
                    name,
                    kind,
                    world_from_obstacle,
                    world_from_shape: world_from_obstacle,
                    shape,
                }
            }
        };
        if o.support == Some(true) {
            let support = obstacle_support(source, &at, &obstacle)?;
            if supports.iter().any(|s| s.name == support.name) {
                return Err(Error::invalid(
                    source,
                    format!("{at}.support"),
                    "true",
                    FieldErrorKind::SupportExists { name: support.name.clone() },
                ));
            }
            supports.push(support);
        }
        obstacles.push(obstacle);
    }
    for (i, s) in supports.iter().enumerate().take(file.supports.len()) {
        if obstacle_under(s, &obstacles).is_none() {
            return Err(Error::invalid(
                source,
                format!("supports[{i}]"),
                format!("\"{}\"", s.name),
                FieldErrorKind::SupportOnNothing { tolerance: SUPPORT_TOLERANCE },
            ));
        }
    }
    let (regions, crossings) = parse_regions(source, &file, &supports)?;
    Ok(Scene::new(
        file.name,
        file.description,
        source.to_path_buf(),
        workspace,
        world_from_base,
        supports,
        speed,
        obstacles,
    )
    .with_regions(regions, crossings))
}

/// The `[[regions]]` and `[[crossings]]` of a scene file, checked against its supports.
fn parse_regions(
    source: &Path,
    file: &SceneFile,
    supports: &[Support],
) -> Result<(Vec<Region>, Vec<[usize; 2]>)> {
    let mut regions: Vec<Region> = Vec::new();
    for (i, r) in file.regions.iter().enumerate() {
        let at = format!("regions[{i}]");
        if regions.iter().any(|other| other.name == r.name) {
            return Err(Error::invalid(
                source,
                format!("{at}.name"),
                format!("\"{}\"", r.name),
                FieldErrorKind::Duplicate,
            ));
        }
        let Some(support) = supports.iter().position(|s| s.name == r.support) else {
            let known: Vec<&str> = supports.iter().map(|s| s.name.as_str()).collect();
            return Err(Error::invalid(
                source,
                format!("{at}.support"),
                format!("\"{}\"", r.support),
                FieldErrorKind::NoSuch { what: "support", known: known.join(", ") },
            ));
        };
        // The support's rectangle, as world x, y bounds.
        let s = &supports[support];
        let (mut lo, mut hi) = ([Real::INFINITY; 2], [Real::NEG_INFINITY; 2]);
        for [x, y] in [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]] {
            let corner =
                s.world_from_support * Point3::new(x * s.size[0] / 2.0, y * s.size[1] / 2.0, 0.0);
            for k in 0..2 {
                lo[k] = lo[k].min(corner[k]);
                hi[k] = hi[k].max(corner[k]);
            }
        }
        let min = r.min.unwrap_or(lo);
        let max = r.max.unwrap_or(hi);
        check_finite(source, &format!("{at}.min"), &min)?;
        check_finite(source, &format!("{at}.max"), &max)?;
        for k in 0..2 {
            if max[k] <= min[k] {
                return Err(Error::invalid(
                    source,
                    format!("{at}.max[{k}]"),
                    max[k],
                    FieldErrorKind::NotAbove {
                        bound_field: format!("{at}.min[{k}]"),
                        bound: min[k],
                    },
                ));
            }
            if max[k] <= lo[k] || min[k] >= hi[k] {
                return Err(Error::invalid(
                    source,
                    format!("{at}.min"),
                    format!("{min:?} to {max:?}"),
                    FieldErrorKind::OffSupport {
                        support: s.name.clone(),
                        rectangle: Box::new([lo, hi]),
                    },
                ));
            }
        }
        regions.push(Region { name: r.name.clone(), support, min, max });
    }
    let mut crossings = Vec::new();
    for (i, c) in file.crossings.iter().enumerate() {
        let mut pair = [0; 2];
        for (k, name) in c.between.iter().enumerate() {
            let Some(r) = regions.iter().position(|r| r.name == *name) else {
                let known: Vec<&str> = regions.iter().map(|r| r.name.as_str()).collect();
                return Err(Error::invalid(
                    source,
                    format!("crossings[{i}].between[{k}]"),
                    format!("\"{name}\""),
                    FieldErrorKind::NoSuch { what: "region", known: known.join(", ") },
                ));
            };
            pair[k] = r;
        }
        if pair[0] == pair[1] {
            return Err(Error::invalid(
                source,
                format!("crossings[{i}].between"),
                format!("{:?}", c.between),
                FieldErrorKind::SameRegion,
            ));
        }
        crossings.push(pair);
    }
    Ok((regions, crossings))
}

/// Largest angle between world +z and the face an obstacle's `support = true` makes a support
/// of, radians.
const SUPPORT_MAX_TILT: Real = 0.02;

/// The support an obstacle marked `support = true` gives: a box's face most nearly facing world
/// +z, or a cylinder's cap facing up (its inscribed square), named after the obstacle.
fn obstacle_support(source: &Path, at: &str, obstacle: &Obstacle) -> Result<Support> {
    let rotation = obstacle.world_from_obstacle.rotation;
    let center = obstacle.world_from_obstacle.translation.vector;
    let axes = [rotation * Vector3::x(), rotation * Vector3::y(), rotation * Vector3::z()];
    let refuse =
        |kind: FieldErrorKind| Err(Error::invalid(source, format!("{at}.support"), "true", kind));
    let (up_axis, half_height, size) = match obstacle.kind {
        ObstacleKind::Primitive(Primitive::Box { size }) => {
            let i =
                (0..3).max_by(|&a, &b| axes[a].z.abs().total_cmp(&axes[b].z.abs())).unwrap_or(2);
            (i, size[i] / 2.0, [size[(i + 1) % 3], size[(i + 2) % 3]])
        }
        ObstacleKind::Primitive(Primitive::Cylinder { radius, height }) => {
            let side = radius * std::f64::consts::SQRT_2;
            (2, height / 2.0, [side, side])
        }
        _ => return refuse(FieldErrorKind::SupportShape),
    };
    let sign = if axes[up_axis].z >= 0.0 { 1.0 } else { -1.0 };
    let normal = axes[up_axis] * sign;
    let tilt = normal.z.clamp(-1.0, 1.0).acos();
    if tilt > SUPPORT_MAX_TILT {
        return refuse(FieldErrorKind::SupportTilted { tilt, max: SUPPORT_MAX_TILT });
    }
    let x_axis = axes[(up_axis + 1) % 3];
    let y_axis = normal.cross(&x_axis);
    let frame = nalgebra::Rotation3::from_basis_unchecked(&[x_axis, y_axis, normal]);
    Ok(Support {
        name: obstacle.name.clone(),
        world_from_support: Isometry3::from_parts(
            Translation3::from(center + normal * half_height),
            UnitQuaternion::from_rotation_matrix(&frame),
        ),
        size,
    })
}
