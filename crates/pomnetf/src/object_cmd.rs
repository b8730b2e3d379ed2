//! `pomnetf object export`: an object's collision geometry as an OBJ file, in its object frame,
//! one `o` group per convex part, so that other tools can check plans against the shapes the
//! planner uses.
//!
//! Boxes and convex polyhedra are written exactly; cylinders, balls and capsules are tessellated
//! with `--segments` points per turn, on their surfaces (so slightly inside the exact shapes).
//! Each part is written as the convex hull of its points, triangles wound counter-clockwise seen
//! from outside. Reading the file back with one convex piece per group
//! (`CollisionModel::ConvexPieces`, `--collision pieces`) gives the same parts.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::builder::RangedU64ValueParser;
use clap::{Args, Subcommand};
use pomnetf_geometry::math::{Isometry3, Point3, Real};
use pomnetf_geometry::parry::shape::{Shape, TypedShape};
use pomnetf_geometry::parry::transformation::try_convex_hull;
use serde_json::{Value, json};

use crate::{Collision, load_object};

/// `pomnetf object ...`.
#[derive(Debug, Subcommand)]
pub(crate) enum ObjectCommand {
    /// Writes the object's collision geometry (object frame) as an OBJ file, one `o` group per
    /// convex part, triangulated.
    Export(ExportArgs),
}

/// `pomnetf object export`.
#[derive(Debug, Args)]
pub(crate) struct ExportArgs {
    /// A built-in object name or an .obj/.stl mesh file.
    #[arg(long)]
    object: String,
    /// The OBJ file to write.
    #[arg(long)]
    out: PathBuf,
    /// Points per turn of cylinders, balls and capsules.
    #[arg(long, default_value_t = 32,
          value_parser = RangedU64ValueParser::<u32>::new().range(6..=1024))]
    segments: u32,
    /// Collision geometry of mesh objects.
    #[arg(long, value_enum, default_value_t = Collision::Hull)]
    collision: Collision,
}

pub(crate) fn run(command: &ObjectCommand) -> anyhow::Result<Value> {
    match command {
        ObjectCommand::Export(args) => run_export(args),
    }
}

fn run_export(args: &ExportArgs) -> anyhow::Result<Value> {
    if !args.out.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) {
        bail!("cannot write {}: expected an .obj file", args.out.display());
    }
    let object = load_object(&args.object, args.collision)?;
    let mut text = format!(
        "# pomnetf object export: collision geometry of `{}`, object frame (meters), one group \
         per convex part\n",
        object.name
    );
    let mut convex = Vec::new();
    for (obj_from_part, shape) in object.parts() {
        flatten(*obj_from_part, shape.as_ref(), &mut convex);
    }
    let (mut n_vertices, mut n_triangles) = (0usize, 0usize);
    for (index, (obj_from_part, shape)) in convex.iter().enumerate() {
        let points = part_points(obj_from_part, *shape, args.segments);
        let (vertices, mut triangles) = try_convex_hull(&points).map_err(|e| {
            anyhow::anyhow!("{}: part {index} has no convex hull ({e:?})", object.name)
        })?;
        // Outward winding: the signed volume of the closed hull is positive.
        let origin = vertices[0].coords;
        let volume: Real = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize].coords - origin);
                a.dot(&b.cross(&c))
            })
            .sum();
        if volume < 0.0 {
            for t in &mut triangles {
                t.swap(1, 2);
            }
        }
        writeln!(text, "o part_{index}")?;
        for v in &vertices {
            writeln!(text, "v {} {} {}", v.x, v.y, v.z)?;
        }
        for t in &triangles {
            let [a, b, c] = t.map(|i| n_vertices + i as usize + 1);
            writeln!(text, "f {a} {b} {c}")?;
        }
        n_vertices += vertices.len();
        n_triangles += triangles.len();
    }
    std::fs::write(&args.out, text)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    Ok(json!({
        "object": object.name,
        "out": args.out.display().to_string(),
        "parts": convex.len(),
        "vertices": n_vertices,
        "triangles": n_triangles,
        "segments": args.segments,
    }))
}

/// The convex shapes of `shape` at `iso` (compounds opened), into `out`.
fn flatten<'a>(
    iso: Isometry3<Real>,
    shape: &'a dyn Shape,
    out: &mut Vec<(Isometry3<Real>, &'a dyn Shape)>,
) {
    match shape.as_compound() {
        Some(compound) => {
            for (sub, part) in compound.shapes() {
                flatten(iso * sub, part.as_ref(), out);
            }
        }
        None => out.push((iso, shape)),
    }
}

/// Points whose convex hull is the (tessellated) convex `shape` at `iso`, object frame.
fn part_points(iso: &Isometry3<Real>, shape: &dyn Shape, segments: u32) -> Vec<Point3<Real>> {
    let vertices = match shape.as_typed_shape() {
        TypedShape::Cuboid(s) => s.to_trimesh().0,
        TypedShape::ConvexPolyhedron(s) => s.to_trimesh().0,
        TypedShape::Cylinder(s) => s.to_trimesh(segments).0,
        TypedShape::Ball(s) => s.to_trimesh(segments, segments / 2).0,
        TypedShape::Capsule(s) => s.to_trimesh(segments, (segments / 4).max(2)).0,
        TypedShape::Cone(s) => s.to_trimesh(segments).0,
        // Any other shape: the corners of its bounding box.
        _ => shape.compute_local_aabb().vertices().to_vec(),
    };
    vertices.iter().map(|v| iso * v).collect()
}
