//! File input: text files and triangle meshes (OBJ through tobj, STL through stl_io).
//!
//! With `dataset` (which writes), this is the only module of the crate that touches the file
//! system.

use std::path::Path;

use crate::error::{Error, MeshErrorKind, Result};
use crate::math::{Point3, Real};

/// An indexed triangle mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions, meters.
    pub vertices: Vec<Point3<Real>>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from outside.
    pub indices: Vec<[u32; 3]>,
    /// For OBJ files with several `o`/`g` groups: the first triangle of each group, in order.
    /// Empty for single-group files and STL.
    pub group_starts: Vec<usize>,
}

impl TriangleMesh {
    /// The mesh with every vertex multiplied by `scale`.
    pub fn scaled(mut self, scale: Real) -> TriangleMesh {
        for v in &mut self.vertices {
            *v *= scale;
        }
        self
    }

    /// The triangles of group `g` (all triangles when the mesh has no groups).
    pub fn group_triangles(&self, g: usize) -> &[[u32; 3]] {
        if self.group_starts.is_empty() {
            return &self.indices;
        }
        let start = self.group_starts[g];
        let end = self.group_starts.get(g + 1).copied().unwrap_or(self.indices.len());
        &self.indices[start..end]
    }

    /// Number of groups (1 when the file had none).
    pub fn n_groups(&self) -> usize {
        self.group_starts.len().max(1)
    }

    /// The volume centroid of the mesh read as one closed surface (the signed tetrahedra from
    /// its first vertex), or `None` when it encloses no volume (below 1e-9 of its bounding box's
    /// largest extent cubed).
    pub fn volume_centroid(&self) -> Option<Point3<Real>> {
        let origin = self.vertices.first()?.coords;
        let mut volume = 0.0;
        let mut moment = nalgebra::Vector3::zeros();
        for tri in &self.indices {
            let [a, b, c] = tri.map(|i| self.vertices[i as usize].coords - origin);
            let v = a.dot(&b.cross(&c)) / 6.0;
            volume += v;
            moment += (a + b + c) * (v / 4.0);
        }
        let mut lo = nalgebra::Vector3::repeat(Real::INFINITY);
        let mut hi = nalgebra::Vector3::repeat(Real::NEG_INFINITY);
        for v in &self.vertices {
            lo = lo.inf(&v.coords);
            hi = hi.sup(&v.coords);
        }
        let scale = (hi - lo).max();
        (volume.abs() > 1e-9 * scale * scale * scale)
            .then(|| Point3::from(origin + moment / volume))
    }
}

/// Reads a whole text file.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })
}

/// Loads a triangle mesh from an `.obj` or `.stl` file, as stored (no re-centering).
/// A file without triangles, with indices out of range or with non-finite coordinates is an error.
pub fn mesh(path: &Path) -> Result<TriangleMesh> {
    if !path.exists() {
        return Err(Error::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "mesh file not found"),
        });
    }
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let res = match extension.as_str() {
        "obj" => load_obj(path)?,
        "stl" => load_stl(path)?,
        _ => {
            return Err(Error::Mesh {
                path: path.to_path_buf(),
                kind: MeshErrorKind::UnsupportedFormat { extension },
            });
        }
    };
    if res.indices.is_empty() {
        return Err(Error::Mesh { path: path.to_path_buf(), kind: MeshErrorKind::NoTriangles });
    }
    let n = res.vertices.len() as u32;
    if let Some(t) = res.indices.iter().find(|t| t.iter().any(|&i| i >= n)) {
        return Err(Error::Mesh {
            path: path.to_path_buf(),
            kind: MeshErrorKind::Malformed {
                detail: format!("triangle {t:?} indexes past {n} vertices"),
            },
        });
    }
    if let Some(v) = res.vertices.iter().find(|v| !v.coords.iter().all(|c| c.is_finite())) {
        return Err(Error::Mesh {
            path: path.to_path_buf(),
            kind: MeshErrorKind::Malformed {
                detail: format!("vertex {:?} is not finite", v.coords.as_slice()),
            },
        });
    }
    Ok(res)
}

fn load_obj(path: &Path) -> Result<TriangleMesh> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_lines: true,
        ignore_points: true,
    };
    let (models, _materials) = tobj::load_obj(path, &options).map_err(|e| Error::Parse {
        entry: None,
        path: path.to_path_buf(),
        message: format!("not a readable OBJ file: {e}"),
    })?;
    let mut res = TriangleMesh::default();
    for model in &models {
        let m = &model.mesh;
        let base = res.vertices.len() as u32;
        if models.len() > 1 {
            res.group_starts.push(res.indices.len());
        }
        res.vertices.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| Point3::new(p[0] as Real, p[1] as Real, p[2] as Real)),
        );
        res.indices
            .extend(m.indices.chunks_exact(3).map(|t| [base + t[0], base + t[1], base + t[2]]));
    }
    Ok(res)
}

fn load_stl(path: &Path) -> Result<TriangleMesh> {
    let mut file = std::fs::File::open(path)
        .map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let stl = stl_io::read_stl(&mut file).map_err(|e| Error::Parse {
        entry: None,
        path: path.to_path_buf(),
        message: format!("not a readable STL file: {e}"),
    })?;
    let vertices = stl
        .vertices
        .iter()
        .map(|v| Point3::new(v[0] as Real, v[1] as Real, v[2] as Real))
        .collect();
    let indices = stl
        .faces
        .iter()
        .map(|f| [f.vertices[0] as u32, f.vertices[1] as u32, f.vertices[2] as u32])
        .collect();
    Ok(TriangleMesh { vertices, indices, group_starts: Vec::new() })
}
