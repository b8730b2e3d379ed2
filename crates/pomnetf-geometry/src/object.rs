//! Objects: collision geometry (convex parts), surface, and the 64-point cloud the field sees.
//!
//! - [`Object::builtin`] / [`builtin_objects`]: our embedded primitive-built set with YCB names and
//!   dimensions, listed in `data/objects/manifest.toml` (45 seen, 5 unseen).
//! - [`Object::from_mesh_file`]: an OBJ or STL mesh (for example a real YCB scan), re-centered on
//!   its bounding-box center, collision by convex hull or convex decomposition.
//! - [`Object::resolve`]: a built-in name or a mesh path.
//!
//! Every object frame has its origin at the bounding-box center of the object (SPEC.md §2).

use std::path::{Path, PathBuf};

use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::shape::{SharedShape, TypedShape};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::error::{Error, MeshErrorKind, Result};
use crate::format::{SCHEMA, ShapeFile, pose_of};
use crate::load::TriangleMesh;
use crate::math::{Isometry3, Point3, Real, Translation3, Vector3};

/// Number of points in the field's shape input (Sec. IV-F).
pub const N_CLOUD_POINTS: usize = 64;

/// Number of surface samples farthest point sampling chooses from.
const N_SURFACE_SAMPLES: usize = 4096;

/// Seed of the surface sampling, fixed so that an object always gets the same cloud.
const CLOUD_SEED: u64 = 0x5eed_c10d;

/// Whether an embedded object is in the training set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// Used for training.
    Seen,
    /// Held out for testing generalization.
    Unseen,
}

/// How a mesh file becomes collision geometry.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum CollisionModel {
    /// One convex hull of all vertices (fast; fills concavities such as a mug's inside).
    #[default]
    ConvexHull,
    /// The convex pieces of an OBJ file with one `o` group per piece (for example
    /// `../shared/assets/ycb/convex/<name>.obj`), re-centered with the object's own offset.
    ConvexPieces(PathBuf),
    /// A V-HACD decomposition computed by parry (slow: seconds per object).
    Vhacd,
}

/// A rigid object in its own frame.
#[derive(Debug, Clone)]
pub struct Object {
    /// The object's name (the YCB name for the embedded set, the file stem for meshes).
    pub name: String,
    /// Where it came from: the mesh file, or `builtin:<manifest>`.
    pub source: PathBuf,
    /// The embedded set's split; `None` for objects loaded from files.
    pub split: Option<Split>,
    /// One line on what the model is (from the manifest); empty for meshes.
    pub description: String,
    /// `obj_from_file`: the translation that re-centered the file's coordinates.
    pub obj_from_file: Isometry3<Real>,
    parts: Vec<(Isometry3<Real>, SharedShape)>,
    collision: SharedShape,
    surface: TriangleMesh,
    aabb: Aabb,
    cloud: Vec<Point3<Real>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestFile {
    schema: u32,
    objects: Vec<ManifestObject>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestObject {
    name: String,
    split: Split,
    #[serde(default)]
    description: String,
    parts: Vec<ShapeFile>,
}

const MANIFEST: &str = include_str!("../../../data/objects/manifest.toml");
const MANIFEST_SOURCE: &str = "builtin:data/objects/manifest.toml";

impl Object {
    /// An object from convex parts given in any frame; the parts are re-centered on their
    /// bounding-box center. `surface` is the visible surface in the same frame, or `None` to use
    /// the parts' own surfaces. An empty list of parts is an error.
    pub fn from_parts(
        name: &str,
        source: PathBuf,
        parts: Vec<(Isometry3<Real>, SharedShape)>,
        surface: Option<TriangleMesh>,
    ) -> Result<Object> {
        if parts.is_empty() {
            return Err(Error::invalid(
                source,
                "parts",
                "[]",
                "an object needs at least one convex part",
            ));
        }
        let center = crate::format::compound_aabb(&parts).center().coords;
        Ok(Object::centered(name, source, parts, surface, center))
    }

    /// The object with its frame's origin at `center` (in the frame of the inputs).
    fn centered(
        name: &str,
        source: PathBuf,
        parts: Vec<(Isometry3<Real>, SharedShape)>,
        surface: Option<TriangleMesh>,
        center: Vector3<Real>,
    ) -> Object {
        let obj_from_file = Isometry3::from_parts(Translation3::from(-center), Default::default());
        let parts: Vec<_> =
            parts.into_iter().map(|(iso, shape)| (obj_from_file * iso, shape)).collect();
        let surface = match surface {
            Some(mut mesh) => {
                for v in &mut mesh.vertices {
                    *v = obj_from_file * *v;
                }
                mesh
            }
            None => parts_surface(&parts),
        };
        let collision = if parts.len() == 1 && parts[0].0 == Isometry3::identity() {
            parts[0].1.clone()
        } else {
            SharedShape::compound(parts.clone())
        };
        let mut aabb = Aabb::from_points(surface.vertices.iter().copied());
        aabb.merge(&crate::format::compound_aabb(&parts));
        let mut object = Object {
            name: name.to_string(),
            source,
            split: None,
            description: String::new(),
            obj_from_file,
            parts,
            collision,
            surface,
            aabb,
            cloud: Vec::new(),
        };
        object.cloud = object.sample_cloud(N_CLOUD_POINTS);
        object
    }

    /// An embedded object by its name in `data/objects/manifest.toml`.
    pub fn builtin(name: &str) -> Result<Object> {
        let manifest = manifest()?;
        let index = manifest.objects.iter().position(|o| o.name == name).ok_or_else(|| {
            Error::UnknownName {
                what: "object",
                name: name.to_string(),
                known: manifest
                    .objects
                    .iter()
                    .map(|o| o.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        })?;
        object_of_entry(&manifest.objects[index], index)
    }

    /// A mesh file (`.obj` or `.stl`), re-centered on its bounding-box center.
    pub fn from_mesh_file(path: &Path, collision: &CollisionModel) -> Result<Object> {
        let mesh = crate::load::mesh(path)?;
        let hull = convex_hull_of(&mesh.vertices).ok_or_else(|| Error::Mesh {
            path: path.to_path_buf(),
            kind: MeshErrorKind::Degenerate,
        })?;
        let parts = match collision {
            CollisionModel::ConvexHull => vec![(Isometry3::identity(), hull)],
            CollisionModel::Vhacd => {
                let compound = SharedShape::convex_decomposition(&mesh.vertices, &mesh.indices);
                compound
                    .as_compound()
                    .map(|c| c.shapes().to_vec())
                    .unwrap_or_else(|| vec![(Isometry3::identity(), hull)])
            }
            CollisionModel::ConvexPieces(pieces_path) => {
                let pieces = crate::load::mesh(pieces_path)?;
                let mut parts = Vec::new();
                for g in 0..pieces.n_groups() {
                    let points: Vec<Point3<Real>> = pieces
                        .group_triangles(g)
                        .iter()
                        .flatten()
                        .map(|&i| pieces.vertices[i as usize])
                        .collect();
                    if let Some(piece) = convex_hull_of(&points) {
                        parts.push((Isometry3::identity(), piece));
                    }
                }
                if parts.is_empty() {
                    return Err(Error::Mesh {
                        path: pieces_path.clone(),
                        kind: MeshErrorKind::Degenerate,
                    });
                }
                parts
            }
        };
        // Center on the mesh's own bounding box, not the pieces', so that every collision model
        // of one file gives the same object frame.
        let center = Aabb::from_points(mesh.vertices.iter().copied()).center().coords;
        let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("mesh").to_string();
        Ok(Object::centered(&name, path.to_path_buf(), parts, Some(mesh), center))
    }

    /// A built-in name, or a path to an `.obj` / `.stl` file (convex-hull collision).
    pub fn resolve(name_or_path: &str) -> Result<Object> {
        let path = Path::new(name_or_path);
        let is_mesh = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("obj") || e.eq_ignore_ascii_case("stl"));
        if is_mesh {
            return Object::from_mesh_file(path, &CollisionModel::ConvexHull);
        }
        Object::builtin(name_or_path)
    }

    /// The convex parts in the object frame, `(obj_from_part, shape)`.
    pub fn parts(&self) -> &[(Isometry3<Real>, SharedShape)] {
        &self.parts
    }

    /// The collision shape in the object frame (a compound when there are several parts).
    pub fn collision(&self) -> &SharedShape {
        &self.collision
    }

    /// The visible surface in the object frame.
    pub fn surface(&self) -> &TriangleMesh {
        &self.surface
    }

    /// The bounding box in the object frame, centered at the origin.
    pub fn aabb(&self) -> &Aabb {
        &self.aabb
    }

    /// Full extents of the bounding box, meters.
    pub fn extents(&self) -> Vector3<Real> {
        self.aabb.extents()
    }

    /// The center of mass for uniform density, object frame, meters: the volume centroid of the
    /// surface mesh when that is one closed mesh (a mesh file, or a single part), otherwise
    /// (several overlapping parts) the volume centroid of the collision shapes, in which overlaps
    /// count twice. Grasp scores and stable rests ([`crate::placement`]) both use it.
    pub fn center_of_mass(&self) -> Point3<Real> {
        let part_built =
            self.parts.len() > 1 && self.surface.group_starts.len() == self.parts.len();
        if !part_built && let Some(centroid) = self.surface.volume_centroid() {
            return centroid;
        }
        self.collision.mass_properties(1.0).local_com
    }

    /// The 64-point cloud by farthest point sampling of the surface, object frame (Sec. IV-F).
    pub fn cloud(&self) -> &[Point3<Real>] {
        &self.cloud
    }

    /// A digest of the object's geometry (its parts' poses and extents, its surface and its
    /// cloud), as 16 hex digits, for cache keys.
    pub fn digest(&self) -> String {
        let mut text = format!("{}|{:?}|{}|", self.name, self.aabb, self.surface.indices.len());
        for (iso, shape) in &self.parts {
            text.push_str(&format!("{iso:?}:{:?};", shape.compute_local_aabb()));
        }
        for p in self.surface.vertices.iter().chain(&self.cloud) {
            text.push_str(&format!("{:?}", p.coords.as_slice()));
        }
        crate::format::digest_hex(text.as_bytes())
    }

    /// `n` points on the surface by farthest point sampling of area-weighted samples; the
    /// sampling is seeded, so the same object always gives the same points.
    pub fn sample_cloud(&self, n: usize) -> Vec<Point3<Real>> {
        let mut rng = ChaCha8Rng::seed_from_u64(CLOUD_SEED);
        let samples =
            sample_surface(&self.surface, &self.parts, N_SURFACE_SAMPLES.max(n), &mut rng);
        farthest_point_sampling(&samples, n)
    }
}

/// The convex hull of `points`, or `None` when they span no volume (flat, a line, a point).
pub(crate) fn convex_hull_of(points: &[Point3<Real>]) -> Option<SharedShape> {
    let aabb = Aabb::from_points(points.iter().copied());
    let scale = aabb.extents().max();
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    let hull = SharedShape::convex_hull(points)?;
    let volume = hull.mass_properties(1.0).mass();
    (volume > 1e-9 * scale * scale * scale).then_some(hull)
}

/// Names of the embedded objects, in manifest order, with their split.
pub fn builtin_object_names() -> Result<Vec<(String, Split)>> {
    Ok(manifest()?.objects.iter().map(|o| (o.name.clone(), o.split)).collect())
}

/// All embedded objects of a split (or all of them with `None`), in manifest order.
pub fn builtin_objects(split: Option<Split>) -> Result<Vec<Object>> {
    let manifest = manifest()?;
    manifest
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| split.is_none_or(|s| o.split == s))
        .map(|(i, o)| object_of_entry(o, i))
        .collect()
}

/// The embedded manifest, parsed once.
fn manifest() -> Result<&'static ManifestFile> {
    static PARSED: std::sync::OnceLock<std::result::Result<ManifestFile, String>> =
        std::sync::OnceLock::new();
    PARSED
        .get_or_init(|| {
            parse_manifest(MANIFEST, Path::new(MANIFEST_SOURCE)).map_err(|e| e.to_string())
        })
        .as_ref()
        .map_err(|message| Error::Parse {
            path: PathBuf::from(MANIFEST_SOURCE),
            message: message.clone(),
        })
}

/// Parses an object manifest (the format of `data/objects/manifest.toml`) and builds every
/// object in it, so that a broken entry is found at once. Mesh parts resolve against the folder
/// of `source`.
pub fn objects_from_manifest_str(text: &str, source: &Path) -> Result<Vec<Object>> {
    let manifest = parse_manifest(text, source)?;
    let dir = source.parent().unwrap_or(Path::new("."));
    manifest
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| object_of_entry_at(o, i, source, dir))
        .collect()
}

fn parse_manifest(text: &str, source: &Path) -> Result<ManifestFile> {
    let file: ManifestFile = toml::from_str(text).map_err(|e| Error::Parse {
        path: source.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })?;
    if file.schema != SCHEMA {
        return Err(Error::invalid(
            source,
            "schema",
            file.schema,
            format!("this build reads schema {SCHEMA}"),
        ));
    }
    for (i, o) in file.objects.iter().enumerate() {
        if file.objects[..i].iter().any(|other| other.name == o.name) {
            return Err(Error::invalid(
                source,
                format!("objects[{i}].name"),
                format!("\"{}\"", o.name),
                "names must be unique",
            ));
        }
        if o.parts.is_empty() {
            return Err(Error::invalid(
                source,
                format!("objects[{i}].parts"),
                "[]",
                "an object needs at least one part",
            ));
        }
    }
    Ok(file)
}

fn object_of_entry(entry: &ManifestObject, index: usize) -> Result<Object> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/objects");
    object_of_entry_at(entry, index, Path::new(MANIFEST_SOURCE), &dir)
}

/// Builds one manifest entry; mesh parts resolve against `dir`.
fn object_of_entry_at(
    entry: &ManifestObject,
    index: usize,
    source: &Path,
    dir: &Path,
) -> Result<Object> {
    let mut parts = Vec::new();
    for (j, part) in entry.parts.iter().enumerate() {
        let at = format!("objects[{index}].parts[{j}]");
        if part.support.is_some() {
            return Err(Error::invalid(
                source,
                format!("{at}.support"),
                "(set)",
                "only a scene's obstacles can be supports",
            ));
        }
        let spec = part.check(source, &at, dir)?;
        let frame = pose_of(&part.xyz, &part.rpy);
        for (iso, shape) in spec.convex_parts(source, &at)? {
            parts.push((frame * iso, shape));
        }
    }
    let mut object = Object::from_parts(&entry.name, source.to_path_buf(), parts, None)?;
    object.description = entry.description.clone();
    object.split = Some(entry.split);
    Ok(object)
}

/// The surface of a set of convex parts as one mesh (overlapping parts keep their inner faces;
/// [`sample_surface`] discards samples inside other parts).
fn parts_surface(parts: &[(Isometry3<Real>, SharedShape)]) -> TriangleMesh {
    let mut res = TriangleMesh::default();
    for (iso, shape) in parts {
        let (vertices, indices) = shape_trimesh(shape);
        let base = res.vertices.len() as u32;
        res.group_starts.push(res.indices.len());
        res.vertices.extend(vertices.into_iter().map(|v| iso * v));
        res.indices.extend(indices.into_iter().map(|t| [t[0] + base, t[1] + base, t[2] + base]));
    }
    res
}

/// A triangle mesh of a convex parry shape in its own frame.
pub(crate) fn shape_trimesh(shape: &SharedShape) -> (Vec<Point3<Real>>, Vec<[u32; 3]>) {
    match shape.as_typed_shape() {
        TypedShape::Cuboid(c) => c.to_trimesh(),
        TypedShape::Cylinder(c) => c.to_trimesh(24),
        TypedShape::Ball(b) => b.to_trimesh(12, 24),
        TypedShape::Capsule(c) => c.to_trimesh(12, 24),
        TypedShape::ConvexPolyhedron(c) => c.to_trimesh(),
        TypedShape::Compound(c) => {
            let mut vertices = Vec::new();
            let mut indices = Vec::new();
            for (iso, part) in c.shapes() {
                let (v, i) = shape_trimesh(part);
                let base = vertices.len() as u32;
                vertices.extend(v.into_iter().map(|p| iso * p));
                indices.extend(i.into_iter().map(|t| [t[0] + base, t[1] + base, t[2] + base]));
            }
            (vertices, indices)
        }
        _ => {
            // Any other shape: its bounding box.
            let aabb = shape.compute_local_aabb();
            let (vertices, indices) =
                parry3d_f64::shape::Cuboid::new(aabb.half_extents()).to_trimesh();
            (vertices.into_iter().map(|p| p + aabb.center().coords).collect(), indices)
        }
    }
}

/// `n` area-weighted random points on the triangles of `surface`; when `surface` came from
/// several overlapping parts, samples strictly inside another part are redrawn.
fn sample_surface(
    surface: &TriangleMesh,
    parts: &[(Isometry3<Real>, SharedShape)],
    n: usize,
    rng: &mut impl Rng,
) -> Vec<Point3<Real>> {
    let tri = |t: &[u32; 3]| {
        (
            surface.vertices[t[0] as usize],
            surface.vertices[t[1] as usize],
            surface.vertices[t[2] as usize],
        )
    };
    let mut cumulative = Vec::with_capacity(surface.indices.len());
    let mut total = 0.0;
    for t in &surface.indices {
        let (a, b, c) = tri(t);
        total += (b - a).cross(&(c - a)).norm() / 2.0;
        cumulative.push(total);
    }
    let group_of = |triangle: usize| -> usize {
        surface.group_starts.partition_point(|&s| s <= triangle).saturating_sub(1)
    };
    let check_inside = parts.len() > 1 && surface.group_starts.len() == parts.len();
    let mut res = Vec::with_capacity(n);
    let mut attempts = 0;
    while res.len() < n && total > 0.0 {
        attempts += 1;
        let r = rng.random::<Real>() * total;
        let k = cumulative.partition_point(|&c| c < r).min(surface.indices.len() - 1);
        let (a, b, c) = tri(&surface.indices[k]);
        let (mut u, mut v) = (rng.random::<Real>(), rng.random::<Real>());
        if u + v > 1.0 {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        let p = a + (b - a) * u + (c - a) * v;
        if check_inside && attempts < 100 * n {
            let own = group_of(k);
            let inside_other = parts.iter().enumerate().any(|(j, (iso, shape))| {
                j != own && {
                    let local = iso.inverse_transform_point(&p);
                    let proj = shape.project_local_point(&local, false);
                    proj.is_inside && (proj.point - local).norm() > 1e-6
                }
            });
            if inside_other {
                continue;
            }
        }
        res.push(p);
    }
    res
}

/// Farthest point sampling: starts at the sample farthest from the centroid (deterministic), then
/// repeatedly takes the sample farthest from those chosen.
pub fn farthest_point_sampling(samples: &[Point3<Real>], n: usize) -> Vec<Point3<Real>> {
    if samples.is_empty() || n == 0 {
        return Vec::new();
    }
    let centroid =
        samples.iter().fold(Vector3::zeros(), |acc, p| acc + p.coords) / samples.len() as Real;
    let first = (0..samples.len())
        .max_by(|&i, &j| {
            (samples[i].coords - centroid)
                .norm_squared()
                .total_cmp(&(samples[j].coords - centroid).norm_squared())
        })
        .unwrap_or(0);
    let mut res = Vec::with_capacity(n);
    let mut nearest = vec![Real::INFINITY; samples.len()];
    let mut current = first;
    for _ in 0..n {
        res.push(samples[current]);
        let mut best = (0, -1.0);
        for (i, s) in samples.iter().enumerate() {
            let d = (s - samples[current]).norm_squared();
            if d < nearest[i] {
                nearest[i] = d;
            }
            if nearest[i] > best.1 {
                best = (i, nearest[i]);
            }
        }
        current = best.0;
    }
    res
}

/// The merged bounding box of an object's parts posed at `world_from_obj`.
pub fn world_aabb(object: &Object, world_from_obj: &Isometry3<Real>) -> Aabb {
    let mut res = Aabb::new_invalid();
    for (iso, shape) in object.parts() {
        res.merge(&shape.compute_aabb(&(world_from_obj * iso)));
    }
    res
}

#[cfg(test)]
mod tests;
