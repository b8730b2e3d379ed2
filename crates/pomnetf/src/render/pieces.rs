//! The convex pieces a picture draws: the scene's obstacles and the placed objects, each shape
//! tessellated into world-frame vertices (cuboids' corners, rounded shapes' circles).

use pomnetf_geometry::math::{Isometry3, Point3, Real, Vector3};
use pomnetf_geometry::parry::shape::SharedShape;
use pomnetf_geometry::{Object, Pose, Scene};

/// Segments of the circle of a cylinder, ball or capsule.
const ROUND_SEGMENTS: u32 = 24;

/// Who a convex piece belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Owner {
    Obstacle,
    /// A placed object (index into the placed objects) at one of its poses (index into its
    /// finite poses).
    Object {
        index: usize,
        pose: usize,
    },
    /// A link of a robot drawn at one of its configurations (index into the configurations).
    Link {
        arm: usize,
    },
}

/// One convex piece of an obstacle or of a placed object, world frame.
#[derive(Debug)]
pub(crate) struct Piece {
    pub(crate) owner: Owner,
    pub(crate) vertices: Vec<Point3<Real>>,
}

/// World vertices of every convex piece of the obstacles, then of each object at each pose.
pub(crate) fn collect_pieces(scene: &Scene, objects: &[(&Object, Vec<Pose>)]) -> Vec<Piece> {
    let mut todo = Vec::new();
    for obstacle in scene.obstacles() {
        todo.push((Owner::Obstacle, obstacle.world_from_shape, &obstacle.shape));
    }
    for (index, (object, poses)) in objects.iter().enumerate() {
        for (pose, world_from_obj) in poses.iter().map(Pose::to_isometry).enumerate() {
            for (obj_from_part, shape) in object.parts() {
                let owner = Owner::Object { index, pose };
                todo.push((owner, world_from_obj * obj_from_part, shape));
            }
        }
    }
    let mut pieces = shape_pieces(todo);
    // Compound parts went to the end of the list: back to obstacles first, then the objects and
    // their poses in order.
    pieces.sort_by_key(|p| match p.owner {
        Owner::Obstacle => (0, 0, 0),
        Owner::Object { index, pose } => (1, index, pose),
        Owner::Link { arm } => (2, arm, 0),
    });
    pieces
}

/// World vertices of every convex piece of the shapes (`owner`, `world_from_shape`, shape),
/// compounds expanded into their parts (which come after the other shapes).
pub(crate) fn shape_pieces(mut todo: Vec<(Owner, Isometry3<Real>, &SharedShape)>) -> Vec<Piece> {
    let mut pieces = Vec::with_capacity(todo.len());
    let mut next = 0;
    while next < todo.len() {
        let (owner, world_from_shape, shape) = todo[next];
        next += 1;
        if let Some(compound) = shape.as_compound() {
            for (shape_from_part, part) in compound.shapes() {
                todo.push((owner, world_from_shape * shape_from_part, part));
            }
            continue;
        }
        let local: Vec<Point3<Real>> = if let Some(s) = shape.as_cuboid() {
            s.to_trimesh().0
        } else if let Some(s) = shape.as_cylinder() {
            s.to_trimesh(ROUND_SEGMENTS).0
        } else if let Some(s) = shape.as_ball() {
            s.to_trimesh(ROUND_SEGMENTS / 2, ROUND_SEGMENTS).0
        } else if let Some(s) = shape.as_capsule() {
            s.to_trimesh(ROUND_SEGMENTS / 2, ROUND_SEGMENTS).0
        } else if let Some(s) = shape.as_convex_polyhedron() {
            s.points().to_vec()
        } else if let Some(s) = shape.as_trimesh() {
            s.vertices().to_vec()
        } else if let Some(s) = shape.as_support_map() {
            sphere_directions().iter().map(|d| s.local_support_point(d)).collect()
        } else {
            shape.compute_local_aabb().vertices().to_vec()
        };
        let vertices = local.iter().map(|v| world_from_shape * v).collect();
        pieces.push(Piece { owner, vertices });
    }
    pieces
}

/// Unit directions spread over the sphere (latitude-longitude grid with the poles).
fn sphere_directions() -> Vec<Vector3<Real>> {
    use std::f64::consts::PI;
    let (n_lat, n_lon) = (ROUND_SEGMENTS / 2, ROUND_SEGMENTS);
    let mut res = vec![Vector3::z(), -Vector3::z()];
    for i in 1..n_lat {
        let theta = PI * f64::from(i) / f64::from(n_lat);
        for j in 0..n_lon {
            let phi = 2.0 * PI * f64::from(j) / f64::from(n_lon);
            res.push(Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()));
        }
    }
    res
}
