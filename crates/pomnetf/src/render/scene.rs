//! The picture of a scene (`pomnetf render scene`): its backdrop (obstacles, supports, bounds,
//! robot base) in the three views, with objects drawn at poses or along a path; the backdrop
//! and the scene's box are shared by the other pictures.

use std::path::Path;

use anyhow::{Context, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use pomnetf_geometry::math::{Point3, Real, Vector3};
use pomnetf_geometry::{Object, Pose, Scene};

use super::canvas::*;
use super::clip::{Outline, fill_clipped, hull, outline_clipped};
use super::pieces::{Owner, Piece, collect_pieces};
use super::view::{P2, Rect, View, ViewArea};

/// Objects to draw: each object at each of its poses.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Placed<'a> {
    /// The object.
    pub(crate) object: &'a Object,
    /// Where to draw it.
    pub(crate) poses: &'a [Pose],
    /// Whether the poses are a path: their origins joined by a line (else separate poses, such
    /// as stable rests).
    pub(crate) path: bool,
}

/// How far the views reach beyond the workspace bounds, meters.
const VIEW_MARGIN: Real = 0.15;
/// How far the views reach beyond the robot base, meters.
const BASE_MARGIN: Real = 0.06;

/// Draws `scene` with the placed objects into `out` (PNG for .png, SVG for .svg).
pub(crate) fn render_scene(scene: &Scene, placed: &[Placed<'_>], out: &Path) -> anyhow::Result<()> {
    check_picture_path(out)?;
    let picture =
        Picture::new(scene, placed).with_context(|| format!("cannot draw {}", out.display()))?;
    write_picture(&picture, out)
}

/// Everything a picture shows, in world coordinates, ready to be projected into the views.
#[derive(Debug)]
struct Picture<'a> {
    scene: &'a Scene,
    /// The placed objects, each with its finite poses only.
    objects: Vec<(&'a Object, Vec<Pose>)>,
    /// Per object: are its poses a path?
    paths: Vec<bool>,
    /// Convex pieces of the obstacles, then of the objects at each pose.
    pieces: Vec<Piece>,
    /// The world box the views must show.
    lo: Point3<Real>,
    hi: Point3<Real>,
}

impl<'a> Picture<'a> {
    fn new(scene: &'a Scene, placed: &[Placed<'a>]) -> anyhow::Result<Picture<'a>> {
        let objects: Vec<(&Object, Vec<Pose>)> = placed
            .iter()
            .map(|p| (p.object, p.poses.iter().filter(|q| q.is_finite()).copied().collect()))
            .collect();
        let (lo, hi) = scene_box(scene)?;
        let pieces = collect_pieces(scene, &objects);
        let paths = placed.iter().map(|p| p.path).collect();
        Ok(Picture { scene, objects, paths, pieces, lo, hi })
    }

    fn draw_view<DB: DrawingBackend>(
        &self,
        panel: &DrawingArea<DB, Shift>,
        view: View,
        layout: &Layout,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let panel_title = format!("{}: {}", self.scene.name, view.title());
        let (area, rect) = view_chart(panel, view, layout, &self.lo, &self.hi, &panel_title)?;
        let area = &area;
        draw_backdrop(area, view, &rect, self.scene, &self.pieces)?;

        // Objects at their poses: each convex piece filled and outlined (faintly when an object
        // has many overlapping pieces).
        for group in self.pieces.chunk_by(|a, b| a.owner == b.owner) {
            let Owner::Object { index, .. } = group[0].owner else { continue };
            let color = object_color(index);
            let n_poses = self.objects[index].1.len();
            // Fainter with many poses, and with many (overlapping) pieces.
            let fade = (5.0 / n_poses.max(5) as Real).sqrt();
            let alpha = (0.4 * fade).max(0.03) / (group.len() as Real).sqrt();
            let stroke =
                color.mix((0.9 * fade).max(0.15) / if group.len() > 1 { 2.5 } else { 1.0 });
            for piece in group {
                let outline = hull(piece.vertices.iter().map(|v| view.project(v)).collect());
                fill_clipped(area, &outline, &rect, color.mix(alpha), stroke)?;
            }
        }
        // Paths and origins over all objects, darker than the shapes they run over.
        for (index, (_, poses)) in self.objects.iter().enumerate() {
            let color = darker(object_color(index));
            let origins: Vec<P2> =
                poses.iter().map(|p| view.project(&Point3::from(p.position()))).collect();
            if origins.len() > 1 && self.paths[index] {
                let style = color.stroke_width(2);
                outline_clipped(area, &origins, &rect, style, Outline::Open)?;
            }
            for &p in origins.iter().filter(|&&p| rect.contains(p)) {
                area.draw(&Circle::new(p, 3, color.filled()))?;
            }
            if let [first, .., last] = origins[..]
                && self.paths[index]
            {
                // "start" above right of the first origin, "end" below right of the last.
                let style = TextStyle::from((FONT, 13).into_font()).color(&color);
                for (p, text, offset) in [(first, "start", (6, -17)), (last, "end", (6, 3))] {
                    if rect.contains(p) {
                        let label = Text::new(text, offset, style.clone());
                        area.draw(&(EmptyElement::at(p) + label))?;
                    }
                }
            }
        }

        draw_base(area, view, &rect, self.scene)?;
        Ok(())
    }

    fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        scale: Real,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let mut rows = scene_legend_rows(self.scene);
        // Rows that fit above the scale note at the bottom.
        let max_rows = legend_capacity(area);
        let any_path =
            self.objects.iter().zip(&self.paths).any(|((_, poses), &path)| path && poses.len() > 1);
        let extra_rows = usize::from(any_path) + usize::from(!self.objects.is_empty());
        let object_rows = max_rows.saturating_sub(rows.len() + extra_rows);
        for (index, (object, poses)) in self.objects.iter().enumerate() {
            if index + 1 == object_rows && self.objects.len() > object_rows {
                rows.push((Swatch::None, format!("... and {} more", self.objects.len() - index)));
                break;
            }
            let poses = match poses.len() {
                1 => "1 pose".to_string(),
                n => format!("{n} poses"),
            };
            let label = format!("{}, {poses}", shorten(&object.name, 20));
            rows.push((Swatch::Fill(object_color(index)), label));
        }
        if any_path {
            let swatch = Swatch::Line(darker(object_color(0)));
            rows.push((swatch, "path of the origin".to_string()));
        }
        if !self.objects.is_empty() {
            rows.push((Swatch::Dot(darker(object_color(0))), "object origin".to_string()));
        }
        draw_legend_rows(area, &rows, scale)
    }
}

impl Drawing for Picture<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (panels, legend_area, layout) =
            draw_frame(root, &title_text(self.scene), &self.lo, &self.hi)?;
        for (panel, view) in panels.iter().zip(View::ALL) {
            self.draw_view(panel, view, &layout)?;
        }
        self.draw_legend(&legend_area, layout.scale)?;
        Ok(())
    }
}

/// The world box a picture of `scene` shows: the workspace bounds enlarged by [`VIEW_MARGIN`],
/// and the robot base.
pub(crate) fn scene_box(scene: &Scene) -> anyhow::Result<(Point3<Real>, Point3<Real>)> {
    let ws = &scene.workspace;
    let margin = Vector3::repeat(VIEW_MARGIN);
    let (mut lo, mut hi) = (ws.mins - margin, ws.maxs + margin);
    if !(0..3).all(|i| lo[i].is_finite() && hi[i].is_finite() && lo[i] <= hi[i]) {
        bail!(
            "scene {} has invalid workspace bounds {:?} to {:?}",
            scene.name,
            ws.mins.coords.as_slice(),
            ws.maxs.coords.as_slice()
        );
    }
    // The views reach the robot base too (objects outside the workspace are clipped: one
    // stray pose must not shrink the picture).
    let base = Point3::from(scene.world_from_base.translation.vector);
    if base.iter().all(|v| v.is_finite()) {
        lo = lo.inf(&(base - Vector3::repeat(BASE_MARGIN)));
        hi = hi.sup(&(base + Vector3::repeat(BASE_MARGIN)));
    }
    Ok((lo, hi))
}

/// The scene's obstacles (the [`Owner::Obstacle`] pieces, filled, farthest first), support
/// surfaces and workspace bounds in one view.
pub(crate) fn draw_backdrop<DB: DrawingBackend>(
    area: &ViewArea<DB>,
    view: View,
    rect: &Rect,
    scene: &Scene,
    pieces: &[Piece],
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    // Obstacles, farthest first.
    let mut obstacles: Vec<(Real, Vec<P2>)> = pieces
        .iter()
        .filter(|piece| piece.owner == Owner::Obstacle)
        .map(|piece| {
            let depth = piece.vertices.iter().map(|v| view.depth(v)).sum::<Real>()
                / piece.vertices.len().max(1) as Real;
            (depth, hull(piece.vertices.iter().map(|v| view.project(v)).collect()))
        })
        .collect();
    obstacles.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, outline) in &obstacles {
        fill_clipped(area, outline, rect, OBSTACLE_COLOR.mix(0.2), OBSTACLE_COLOR.mix(0.85))?;
    }

    // Support surfaces: thin outlines (lines when seen edge-on).
    for support in &scene.supports {
        let [sx, sy] = support.size;
        let corners: Vec<P2> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(a, b)| {
                let local = Point3::new(a * sx / 2.0, b * sy / 2.0, 0.0);
                view.project(&(support.world_from_support * local))
            })
            .collect();
        let style = SUPPORT_COLOR.stroke_width(2);
        outline_clipped(area, &hull(corners), rect, style, Outline::Closed)?;
    }

    // Workspace bounds of the object origin.
    let ws = view.rect(&scene.workspace.mins, &scene.workspace.maxs);
    let ws_outline = [(ws.x0, ws.y0), (ws.x1, ws.y0), (ws.x1, ws.y1), (ws.x0, ws.y1)];
    let style = WORKSPACE_COLOR.stroke_width(1);
    outline_clipped(area, &ws_outline, rect, style, Outline::Dashed)?;
    Ok(())
}

/// The robot base, a triangle with its name, in one view.
pub(crate) fn draw_base<DB: DrawingBackend>(
    area: &ViewArea<DB>,
    view: View,
    rect: &Rect,
    scene: &Scene,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let base = view.project(&Point3::from(scene.world_from_base.translation.vector));
    if rect.contains(base) {
        let style = TextStyle::from((FONT, 13).into_font()).color(&BASE_COLOR);
        area.draw(
            &(EmptyElement::at(base)
                + TriangleMarker::new((0, 0), 7, BASE_COLOR.filled())
                + Text::new("robot base", (9, 4), style)),
        )?;
    }
    Ok(())
}

/// The picture's title: the scene's name and description.
fn title_text(scene: &Scene) -> String {
    if scene.description.is_empty() {
        format!("scene {}", scene.name)
    } else {
        format!("scene {}: {}", scene.name, shorten(&scene.description, 120))
    }
}

/// The legend rows of a scene's backdrop: obstacles, supports, workspace bounds, robot base.
pub(crate) fn scene_legend_rows(scene: &Scene) -> Vec<(Swatch, String)> {
    vec![
        (Swatch::Fill(OBSTACLE_COLOR), format!("obstacles ({})", scene.obstacles().len())),
        (Swatch::Line(SUPPORT_COLOR), "support surfaces".to_string()),
        (Swatch::Dashed(WORKSPACE_COLOR), "workspace (origin bounds)".to_string()),
        (Swatch::Base, "robot base".to_string()),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_png_and_svg() {
        let scene = Scene::builtin("u_tunnel").unwrap();
        let objects = pomnetf_geometry::object::builtin_objects(None).unwrap();
        let poses =
            [Pose::new(0.5, 0.3, 0.5, 0.0, 0.0, 0.0), Pose::new(0.5, -0.3, 0.1, 0.3, 0.2, 1.0)];
        let placed = [Placed { object: &objects[0], poses: &poses, path: true }];
        let dir = tempfile::tempdir().unwrap();
        for (name, magic) in [("scene.png", &b"\x89PNG"[..]), ("scene.svg", &b"<svg"[..])] {
            let out = dir.path().join(name);
            render_scene(&scene, &placed, &out).unwrap();
            let bytes = std::fs::read(&out).unwrap();
            assert!(bytes.starts_with(magic), "{name}");
        }
        let missing = dir.path().join("missing/scene.png");
        let err = render_scene(&scene, &placed, &missing).unwrap_err();
        assert!(err.to_string().contains("missing"), "{err}");
    }

    #[test]
    fn unknown_format_is_an_error() {
        let scene = Scene::builtin("tabletop").unwrap();
        let err = render_scene(&scene, &[], Path::new("/tmp/picture.bmp")).unwrap_err();
        assert!(err.to_string().contains("picture.bmp"), "{err}");
    }
}
