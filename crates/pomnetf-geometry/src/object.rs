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
use parry3d_f64::shape::SharedShape;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, FieldErrorKind, MeshErrorKind, Result};
use crate::load::TriangleMesh;
use crate::math::{Isometry3, Point3, Real, Translation3, Vector3};
use crate::parts::{compound_aabb, convex_hull_of};

mod cloud;
mod manifest;

pub use cloud::farthest_point_sampling;
pub use manifest::{builtin_object_names, builtin_objects, objects_from_manifest_str};

/// Number of points in the field's shape input (Sec. IV-F).
pub const N_CLOUD_POINTS: usize = 64;

/// Number of surface samples farthest point sampling chooses from.
const N_SURFACE_SAMPLES: usize = 4096;

/// Seed of the surface sampling, fixed so that an object always gets the same cloud.
const CLOUD_SEED: u64 = 0x5eed_c10d;

/// Whether an embedded object is in the training set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
            return Err(Error::invalid(source, "parts", "[]", FieldErrorKind::NoConvexParts));
        }
        let center = compound_aabb(&parts).center().coords;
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
            None => cloud::parts_surface(&parts),
        };
        let collision = if parts.len() == 1 && parts[0].0 == Isometry3::identity() {
            parts[0].1.clone()
        } else {
            SharedShape::compound(parts.clone())
        };
        let mut aabb = Aabb::from_points(surface.vertices.iter().copied());
        aabb.merge(&compound_aabb(&parts));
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
        let manifest = manifest::manifest()?;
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
        manifest::object_of_entry(&manifest.objects[index], index)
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
        crate::cache::digest_hex(text.as_bytes())
    }

    /// `n` points on the surface by farthest point sampling of area-weighted samples; the
    /// sampling is seeded, so the same object always gives the same points.
    pub fn sample_cloud(&self, n: usize) -> Vec<Point3<Real>> {
        let mut rng = ChaCha8Rng::seed_from_u64(CLOUD_SEED);
        let samples =
            cloud::sample_surface(&self.surface, &self.parts, N_SURFACE_SAMPLES.max(n), &mut rng);
        cloud::farthest_point_sampling(&samples, n)
    }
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
