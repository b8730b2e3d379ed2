//! TOML formats (scenes, the object manifest) and their conversion into domain types.
//!
//! This is the one module that knows the file layout; `docs/formats.md` documents it.
//! Every struct rejects unknown keys; every value is checked and an error names the file, the
//! field as a dotted path and the value.

use std::path::{Path, PathBuf};

use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::shape::SharedShape;
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::math::{Isometry3, Point3, Real, Translation3, UnitQuaternion, Vector3};
use crate::scene::{Obstacle, ObstacleKind, Region, Scene, SpeedConstants, Support};
use crate::shape::Primitive;

/// The schema version this build reads and writes.
pub(crate) const SCHEMA: u32 = 1;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    schema: u32,
    name: String,
    #[serde(default)]
    description: String,
    workspace: WorkspaceFile,
    robot: RobotFile,
    speed: SpeedFile,
    #[serde(default)]
    supports: Vec<SupportFile>,
    #[serde(default)]
    obstacles: Vec<ShapeFile>,
    #[serde(default)]
    regions: Vec<RegionFile>,
    #[serde(default)]
    crossings: Vec<CrossingFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RegionFile {
    name: String,
    support: String,
    min: Option<[Real; 2]>,
    max: Option<[Real; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CrossingFile {
    between: [String; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WorkspaceFile {
    min: [Real; 3],
    max: [Real; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    base_xyz: [Real; 3],
    #[serde(default)]
    base_rpy: [Real; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpeedFile {
    d_min: Real,
    d_max: Real,
    s_const: Real,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportFile {
    name: String,
    xyz: [Real; 3],
    #[serde(default)]
    rpy: [Real; 3],
    size: [Real; 2],
}

/// One shape entry: an obstacle of a scene or a part of a manifest object. Which dimension
/// fields are required depends on `kind`; the others must be absent.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ShapeFile {
    #[serde(default)]
    pub(crate) name: Option<String>,
    pub(crate) kind: String,
    #[serde(default)]
    pub(crate) xyz: [Real; 3],
    #[serde(default)]
    pub(crate) rpy: [Real; 3],
    pub(crate) size: Option<[Real; 3]>,
    pub(crate) radius: Option<Real>,
    pub(crate) height: Option<Real>,
    pub(crate) inner_radius: Option<Real>,
    pub(crate) bottom: Option<Real>,
    pub(crate) segments: Option<u32>,
    pub(crate) path: Option<String>,
    pub(crate) scale: Option<Real>,
    pub(crate) collision: Option<String>,
    /// Obstacles only: its upward face is a support (a box's top, a cylinder's top disc's
    /// inscribed square).
    pub(crate) support: Option<bool>,
}

/// A checked shape entry.
#[derive(Debug, Clone)]
pub(crate) enum ShapeSpec {
    Primitive(Primitive),
    /// An open-topped cylindrical shell along z (a mug's or a bowl's wall) with an optional bottom.
    Tube {
        radius: Real,
        inner_radius: Real,
        height: Real,
        bottom: Real,
        segments: u32,
    },
    /// A convex ellipsoid with full axis lengths `size`.
    Ellipsoid {
        size: Vector3<Real>,
    },
    Mesh {
        path: PathBuf,
        scale: Real,
        collision: String,
    },
}

fn parse_error(source: &Path, err: impl std::fmt::Display) -> Error {
    Error::Parse { path: source.to_path_buf(), message: err.to_string().trim_end().to_string() }
}

fn check_finite(source: &Path, field: &str, values: &[Real]) -> Result<()> {
    for (i, v) in values.iter().enumerate() {
        if !v.is_finite() {
            let field = if values.len() > 1 { format!("{field}[{i}]") } else { field.to_string() };
            return Err(Error::invalid(source, field, v, "must be finite"));
        }
    }
    Ok(())
}

fn check_positive(source: &Path, field: &str, values: &[Real]) -> Result<()> {
    check_finite(source, field, values)?;
    for (i, v) in values.iter().enumerate() {
        if *v <= 0.0 {
            let field = if values.len() > 1 { format!("{field}[{i}]") } else { field.to_string() };
            return Err(Error::invalid(source, field, v, "must be positive"));
        }
    }
    Ok(())
}

pub(crate) fn pose_of(xyz: &[Real; 3], rpy: &[Real; 3]) -> Isometry3<Real> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

impl ShapeFile {
    /// Checks the entry; `at` is its dotted path (`obstacles[2]`), `dir` resolves mesh paths.
    pub(crate) fn check(&self, source: &Path, at: &str, dir: &Path) -> Result<ShapeSpec> {
        check_finite(source, &format!("{at}.xyz"), &self.xyz)?;
        check_finite(source, &format!("{at}.rpy"), &self.rpy)?;
        let allowed: &[&str] = match self.kind.as_str() {
            "box" => &["size"],
            "cylinder" | "capsule" => &["radius", "height"],
            "sphere" => &["radius"],
            "tube" => &["radius", "inner_radius", "height", "bottom", "segments"],
            "ellipsoid" => &["size"],
            "mesh" => &["path", "scale", "collision"],
            other => {
                return Err(Error::invalid(
                    source,
                    format!("{at}.kind"),
                    format!("\"{other}\""),
                    "expected one of box, cylinder, capsule, sphere, tube, ellipsoid, mesh",
                ));
            }
        };
        let present = [
            ("size", self.size.is_some()),
            ("radius", self.radius.is_some()),
            ("height", self.height.is_some()),
            ("inner_radius", self.inner_radius.is_some()),
            ("bottom", self.bottom.is_some()),
            ("segments", self.segments.is_some()),
            ("path", self.path.is_some()),
            ("scale", self.scale.is_some()),
            ("collision", self.collision.is_some()),
        ];
        for (key, is_present) in present {
            if is_present && !allowed.contains(&key) {
                return Err(Error::invalid(
                    source,
                    format!("{at}.{key}"),
                    "(set)",
                    format!(
                        "not a field of a {}; a {} takes {}",
                        self.kind,
                        self.kind,
                        allowed.join(", ")
                    ),
                ));
            }
        }
        let need = |key: &str, v: Option<Real>| -> Result<Real> {
            let v = v.ok_or_else(|| {
                Error::invalid(
                    source,
                    format!("{at}.{key}"),
                    "(missing)",
                    format!("a {} needs `{key}`", self.kind),
                )
            })?;
            check_positive(source, &format!("{at}.{key}"), &[v])?;
            Ok(v)
        };
        let need_size = || -> Result<Vector3<Real>> {
            let size = self.size.ok_or_else(|| {
                Error::invalid(
                    source,
                    format!("{at}.size"),
                    "(missing)",
                    format!("a {} needs `size`", self.kind),
                )
            })?;
            check_positive(source, &format!("{at}.size"), &size)?;
            Ok(Vector3::from(size))
        };
        let res = match self.kind.as_str() {
            "box" => ShapeSpec::Primitive(Primitive::Box { size: need_size()? }),
            "cylinder" => ShapeSpec::Primitive(Primitive::Cylinder {
                radius: need("radius", self.radius)?,
                height: need("height", self.height)?,
            }),
            "capsule" => {
                let radius = need("radius", self.radius)?;
                let height = need("height", self.height)?;
                if height < 2.0 * radius {
                    return Err(Error::invalid(
                        source,
                        format!("{at}.height"),
                        height,
                        format!(
                            "a capsule's height is tip to tip and must be at least 2 * radius = {}",
                            2.0 * radius
                        ),
                    ));
                }
                ShapeSpec::Primitive(Primitive::Capsule { radius, height })
            }
            "sphere" => {
                ShapeSpec::Primitive(Primitive::Sphere { radius: need("radius", self.radius)? })
            }
            "ellipsoid" => ShapeSpec::Ellipsoid { size: need_size()? },
            "tube" => {
                let radius = need("radius", self.radius)?;
                let inner_radius = need("inner_radius", self.inner_radius)?;
                let height = need("height", self.height)?;
                let bottom = match self.bottom {
                    Some(b) => {
                        check_finite(source, &format!("{at}.bottom"), &[b])?;
                        if !(0.0..height).contains(&b) {
                            return Err(Error::invalid(
                                source,
                                format!("{at}.bottom"),
                                b,
                                "must be in [0, height)",
                            ));
                        }
                        b
                    }
                    None => 0.0,
                };
                if inner_radius >= radius {
                    return Err(Error::invalid(
                        source,
                        format!("{at}.inner_radius"),
                        inner_radius,
                        format!("must be below radius = {radius}"),
                    ));
                }
                let segments = self.segments.unwrap_or(16);
                if !(6..=64).contains(&segments) {
                    return Err(Error::invalid(
                        source,
                        format!("{at}.segments"),
                        segments,
                        "must be in 6..=64",
                    ));
                }
                ShapeSpec::Tube { radius, inner_radius, height, bottom, segments }
            }
            "mesh" => {
                let path = self.path.as_ref().ok_or_else(|| {
                    Error::invalid(source, format!("{at}.path"), "(missing)", "a mesh needs `path`")
                })?;
                let scale = match self.scale {
                    Some(s) => {
                        check_positive(source, &format!("{at}.scale"), &[s])?;
                        s
                    }
                    None => 1.0,
                };
                let collision = self.collision.clone().unwrap_or_else(|| "convex_hull".to_string());
                if collision != "convex_hull" && collision != "convex_decomposition" {
                    return Err(Error::invalid(
                        source,
                        format!("{at}.collision"),
                        format!("\"{collision}\""),
                        "expected convex_hull or convex_decomposition",
                    ));
                }
                ShapeSpec::Mesh { path: dir.join(path), scale, collision }
            }
            _ => unreachable!("kinds were checked above"),
        };
        Ok(res)
    }
}

impl ShapeSpec {
    /// The convex parts of this shape in its own frame, as `(frame_from_part, shape)`.
    pub(crate) fn convex_parts(
        &self,
        source: &Path,
        at: &str,
    ) -> Result<Vec<(Isometry3<Real>, SharedShape)>> {
        let res = match self {
            ShapeSpec::Primitive(p) => vec![p.to_shared()],
            ShapeSpec::Ellipsoid { size } => {
                let half = size / 2.0;
                let mut points = Vec::new();
                let (n_lat, n_lon) = (10, 20);
                for i in 0..=n_lat {
                    let theta = std::f64::consts::PI * i as Real / n_lat as Real;
                    for j in 0..n_lon {
                        let phi = std::f64::consts::TAU * j as Real / n_lon as Real;
                        points.push(Point3::new(
                            half.x * theta.sin() * phi.cos(),
                            half.y * theta.sin() * phi.sin(),
                            half.z * theta.cos(),
                        ));
                    }
                }
                let hull = SharedShape::convex_hull(&points)
                    .expect("an ellipsoid with positive axes has a hull");
                vec![(Isometry3::identity(), hull)]
            }
            ShapeSpec::Tube { radius, inner_radius, height, bottom, segments } => {
                // The wall as `segments` boxes around the axis, each spanning its arc's chord at the
                // outer radius so that neighbours overlap and leave no gap.
                let n = *segments as Real;
                let half_angle = std::f64::consts::PI / n;
                let thickness = radius - inner_radius;
                let mid_r = (radius + inner_radius) / 2.0;
                let chord = 2.0 * radius * half_angle.tan();
                let mut parts = Vec::new();
                for k in 0..*segments {
                    let angle = 2.0 * half_angle * k as Real;
                    let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
                    let center = rot * Vector3::new(mid_r, 0.0, 0.0);
                    parts.push((
                        Isometry3::from_parts(Translation3::from(center), rot),
                        SharedShape::cuboid(thickness / 2.0, chord / 2.0, height / 2.0),
                    ));
                }
                if *bottom > 0.0 {
                    let (iso, cyl) =
                        Primitive::Cylinder { radius: *radius, height: *bottom }.to_shared();
                    let lift = Translation3::new(0.0, 0.0, -height / 2.0 + bottom / 2.0);
                    parts.push((Isometry3::from_parts(lift, Default::default()) * iso, cyl));
                }
                parts
            }
            ShapeSpec::Mesh { path, scale, collision } => {
                let in_file = |err: Error| {
                    Error::invalid(
                        source,
                        format!("{at}.path"),
                        format!("\"{}\"", path.display()),
                        err.to_string(),
                    )
                };
                let mesh = crate::load::mesh(path).map_err(in_file)?.scaled(*scale);
                match collision.as_str() {
                    "convex_decomposition" => {
                        let compound =
                            SharedShape::convex_decomposition(&mesh.vertices, &mesh.indices);
                        compound.as_compound().map(|c| c.shapes().to_vec()).unwrap_or_default()
                    }
                    _ => {
                        let hull =
                            crate::object::convex_hull_of(&mesh.vertices).ok_or_else(|| {
                                in_file(Error::Mesh {
                                    path: path.clone(),
                                    kind: crate::error::MeshErrorKind::Degenerate,
                                })
                            })?;
                        vec![(Isometry3::identity(), hull)]
                    }
                }
            }
        };
        if res.is_empty() {
            return Err(Error::invalid(source, at, "(empty)", "the shape has no convex parts"));
        }
        Ok(res)
    }
}

pub(crate) fn parse_scene(text: &str, source: &Path, dir: &Path) -> Result<Scene> {
    let file: SceneFile = toml::from_str(text).map_err(|e| parse_error(source, e))?;
    if file.schema != SCHEMA {
        return Err(Error::invalid(
            source,
            "schema",
            file.schema,
            format!("this build reads schema {SCHEMA}"),
        ));
    }
    check_finite(source, "workspace.min", &file.workspace.min)?;
    check_finite(source, "workspace.max", &file.workspace.max)?;
    for i in 0..3 {
        if file.workspace.max[i] <= file.workspace.min[i] {
            return Err(Error::invalid(
                source,
                format!("workspace.max[{i}]"),
                file.workspace.max[i],
                format!("must exceed workspace.min[{i}] = {}", file.workspace.min[i]),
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
            format!("must exceed speed.d_min = {}", file.speed.d_min),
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
                "names must be unique",
            ));
        }
        let world_from_obstacle = pose_of(&o.xyz, &o.rpy);
        let spec = o.check(source, &at, dir)?;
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
                                collision: collision.clone(),
                                half_extents: aabb.half_extents(),
                            },
                        )
                    }
                    _ => {
                        return Err(Error::invalid(
                            source,
                            format!("{at}.kind"),
                            format!("\"{}\"", o.kind),
                            "obstacles are box, cylinder, capsule, sphere or mesh",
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
                    format!("a support named `{}` exists already", support.name),
                ));
            }
            supports.push(support);
        }
        obstacles.push(obstacle);
    }
    for (i, s) in supports.iter().enumerate().take(file.supports.len()) {
        if crate::scene::obstacle_under(s, &obstacles).is_none() {
            return Err(Error::invalid(
                source,
                format!("supports[{i}]"),
                format!("\"{}\"", s.name),
                format!(
                    "the rectangle lies on no obstacle's top: its plane must lie within {} m of \
                     the top face of an obstacle that covers it",
                    crate::scene::SUPPORT_TOLERANCE
                ),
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
                "names must be unique",
            ));
        }
        let Some(support) = supports.iter().position(|s| s.name == r.support) else {
            let known: Vec<&str> = supports.iter().map(|s| s.name.as_str()).collect();
            return Err(Error::invalid(
                source,
                format!("{at}.support"),
                format!("\"{}\"", r.support),
                format!("names no support of the scene (supports: {})", known.join(", ")),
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
                    format!("must exceed {at}.min[{k}] = {}", min[k]),
                ));
            }
            if max[k] <= lo[k] || min[k] >= hi[k] {
                return Err(Error::invalid(
                    source,
                    format!("{at}.min"),
                    format!("{min:?} to {max:?}"),
                    format!(
                        "the region lies off its support `{}` (world x, y from {lo:?} to {hi:?})",
                        s.name
                    ),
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
                    format!("names no region of the scene (regions: {})", known.join(", ")),
                ));
            };
            pair[k] = r;
        }
        if pair[0] == pair[1] {
            return Err(Error::invalid(
                source,
                format!("crossings[{i}].between"),
                format!("{:?}", c.between),
                "a crossing joins two different regions",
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
        |reason: String| Err(Error::invalid(source, format!("{at}.support"), "true", reason));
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
        _ => return refuse("only box and cylinder obstacles can be supports".to_string()),
    };
    let sign = if axes[up_axis].z >= 0.0 { 1.0 } else { -1.0 };
    let normal = axes[up_axis] * sign;
    let tilt = normal.z.clamp(-1.0, 1.0).acos();
    if tilt > SUPPORT_MAX_TILT {
        return refuse(format!(
            "its most upward face is tilted {tilt:.4} rad from +z, more than {SUPPORT_MAX_TILT}"
        ));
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

pub(crate) fn compound_aabb(parts: &[(Isometry3<Real>, SharedShape)]) -> Aabb {
    let mut res = Aabb::new_invalid();
    for (iso, shape) in parts {
        res.merge(&shape.compute_aabb(iso));
    }
    res
}

/// FNV-1a 64 of `bytes` as 16 hex digits: a stable digest for cache keys (not cryptographic).
pub(crate) fn digest_hex(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        hash ^= u64::from(*b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{hash:016x}")
}
