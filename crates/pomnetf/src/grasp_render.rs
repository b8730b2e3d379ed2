//! `pomnetf render grasps`: an object and its best grasps in three orthographic views side by
//! side (top x-y, front x-z, side y-z, as `render scene` draws them), object frame.
//!
//! The object is its surface mesh, shaded by how squarely each triangle faces the viewer and
//! painted back to front. Each grasp is the Panda hand's palm and finger boxes in outline, at
//! the grasp's opening, colored by score (viridis, over the scores drawn), the worst first and
//! the best last and thicker; its two contacts are dots. Every view has the same scale.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use pomnetf_geometry::Object;
use pomnetf_geometry::math::{Isometry3, Point3, Real, Vector3};
use pomnetf_kinematics::grasp::{Grasp, Gripper};

use crate::render::{
    self, Drawing, FONT, LEGEND_W, Layout, P2, TITLE_H, View, WIDTH, darker, view_chart,
    write_picture,
};

/// How far the views reach beyond the object and the hands, meters.
const VIEW_MARGIN: Real = 0.01;

const OBJECT_COLOR: RGBColor = RGBColor(150, 160, 178);
/// Viridis, low to high.
const SCORE_STOPS: [RGBColor; 5] = [
    RGBColor(68, 1, 84),
    RGBColor(59, 82, 139),
    RGBColor(33, 145, 140),
    RGBColor(94, 201, 98),
    RGBColor(253, 231, 37),
];

/// Draws `object` with `grasps` (best first; `n_found` is how many the sampler found in all)
/// into `out`, a .png or .svg file.
pub(crate) fn render_grasps(
    object: &Object,
    gripper: &Gripper,
    grasps: &[Grasp],
    n_found: usize,
    out: &Path,
) -> anyhow::Result<()> {
    crate::render::check_picture_path(out)?;
    write_picture(&Picture::new(object, gripper, grasps, n_found), out)
}

/// One grasp ready to draw: its boxes' corners (palm, fingers), contacts and color.
#[derive(Debug)]
struct DrawnGrasp {
    boxes: Vec<[Point3<Real>; 8]>,
    contacts: [Point3<Real>; 2],
    color: RGBColor,
}

/// Everything the picture shows, object frame.
#[derive(Debug)]
struct Picture<'a> {
    object: &'a Object,
    /// The grasps in drawing order: the worst first, the best last.
    grasps: Vec<DrawnGrasp>,
    /// The scores drawn, lowest and highest.
    score_range: Option<(Real, Real)>,
    n_found: usize,
    lo: Point3<Real>,
    hi: Point3<Real>,
}

impl<'a> Picture<'a> {
    fn new(object: &'a Object, gripper: &Gripper, grasps: &[Grasp], n_found: usize) -> Picture<'a> {
        let score_range = grasps.iter().fold(None, |range: Option<(Real, Real)>, g| {
            Some(range.map_or((g.score, g.score), |(lo, hi)| (lo.min(g.score), hi.max(g.score))))
        });
        let (mut lo, mut hi) = (object.aabb().mins, object.aabb().maxs);
        let mut drawn = Vec::with_capacity(grasps.len());
        for grasp in grasps.iter().rev() {
            let boxes: Vec<[Point3<Real>; 8]> = gripper
                .boxes(grasp.opening)
                .iter()
                .map(|(tcp_from_box, cuboid)| {
                    box_corners(&(grasp.obj_from_grasp * tcp_from_box), &cuboid.half_extents)
                })
                .collect();
            for p in boxes.iter().flatten() {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
            let t = score_range
                .map_or(1.0, |(a, b)| if b > a { (grasp.score - a) / (b - a) } else { 1.0 });
            drawn.push(DrawnGrasp { boxes, contacts: grasp.contacts, color: score_color(t) });
        }
        let margin = Vector3::repeat(VIEW_MARGIN);
        Picture { object, grasps: drawn, score_range, n_found, lo: lo - margin, hi: hi + margin }
    }
}

impl Drawing for Picture<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let (title_area, body) = root.split_vertically(TITLE_H);
        let title = format!(
            "grasps of {}: the best {} of {} found (Panda hand, object frame)",
            self.object.name,
            self.grasps.len(),
            self.n_found
        );
        let title_style = TextStyle::from((FONT, 22, FontStyle::Bold).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center));
        title_area.draw_text(&title, &title_style, (WIDTH as i32 / 2, TITLE_H as i32 / 2))?;
        let (views_area, legend_area) = body.split_horizontally(WIDTH - LEGEND_W);
        let layout = Layout::new(&self.lo, &self.hi);
        let widths = layout.widths;
        let breaks = [widths[0] as i32, (widths[0] + widths[1]) as i32];
        let panels = views_area.split_by_breakpoints(breaks, [] as [i32; 0]);
        for (panel, view) in panels.iter().zip(View::ALL) {
            self.draw_view(panel, view, &layout)?;
        }
        self.draw_legend(&legend_area, layout.scale)?;
        Ok(())
    }
}

impl Picture<'_> {
    fn draw_view<DB: DrawingBackend>(
        &self,
        panel: &DrawingArea<DB, Shift>,
        view: View,
        layout: &Layout,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (area, _) = view_chart(panel, view, layout, &self.lo, &self.hi, view.title())?;

        // The surface, back to front, shaded by how squarely each triangle faces the viewer.
        let surface = self.object.surface();
        let toward = view.toward_viewer();
        let mut triangles: Vec<(Real, Real, [P2; 3])> = surface
            .indices
            .iter()
            .filter_map(|t| {
                let [a, b, c] = t.map(|i| surface.vertices[i as usize]);
                let normal = (b - a).cross(&(c - a));
                let norm = normal.norm();
                (norm > 0.0).then(|| {
                    let depth = -((a.coords + b.coords + c.coords) / 3.0).dot(&toward);
                    let facing = (normal / norm).dot(&toward).abs();
                    (depth, facing, [view.project(&a), view.project(&b), view.project(&c)])
                })
            })
            .collect();
        triangles.sort_by(|x, y| y.0.total_cmp(&x.0));
        for (_, facing, corners) in &triangles {
            let shade = 0.35 + 0.65 * facing;
            let f = |c: u8| (f64::from(c) * shade + 255.0 * (1.0 - shade) * 0.25) as u8;
            let color = RGBColor(f(OBJECT_COLOR.0), f(OBJECT_COLOR.1), f(OBJECT_COLOR.2));
            area.draw(&Polygon::new(corners.to_vec(), color.filled()))?;
        }
        // The center of the object frame.
        area.draw(&Cross::new((0.0, 0.0), 5, BLACK.stroke_width(1)))?;

        // The hands: the worst first, the best last and thicker.
        let n = self.grasps.len();
        for (i, grasp) in self.grasps.iter().enumerate() {
            let width = if i + 1 == n { 3 } else { 1 };
            let style = grasp.color.stroke_width(width);
            for corners in &grasp.boxes {
                for (a, b) in BOX_EDGES {
                    let segment = vec![view.project(&corners[a]), view.project(&corners[b])];
                    area.draw(&PathElement::new(segment, style))?;
                }
            }
            for contact in &grasp.contacts {
                area.draw(&Circle::new(view.project(contact), 3, darker(grasp.color).filled()))?;
            }
        }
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
        const ROW: i32 = render::LEGEND_ROW;
        const X: i32 = render::LEGEND_SWATCH_X;
        const TEXT_X: i32 = render::LEGEND_TEXT_X;
        let text = render::legend_text();
        let mut y = render::LEGEND_FIRST_Y;
        area.draw(&Rectangle::new([(X, y - 7), (X + 28, y + 7)], OBJECT_COLOR.filled()))?;
        area.draw_text("object surface", &text, (TEXT_X, y))?;
        y += ROW;
        let swatch = score_color(1.0);
        area.draw(&Rectangle::new([(X, y - 7), (X + 28, y + 7)], swatch.stroke_width(1)))?;
        area.draw_text("palm and fingers, outline", &text, (TEXT_X, y))?;
        y += ROW;
        area.draw(&Circle::new((X + 14, y), 3, darker(swatch).filled()))?;
        area.draw_text("contacts", &text, (TEXT_X, y))?;
        y += ROW;
        area.draw(&PathElement::new(vec![(X, y), (X + 28, y)], swatch.stroke_width(3)))?;
        area.draw_text("the best grasp", &text, (TEXT_X, y))?;
        y += ROW;
        area.draw(&Cross::new((X + 14, y), 5, BLACK.stroke_width(1)))?;
        area.draw_text("object frame origin", &text, (TEXT_X, y))?;
        y += ROW + ROW / 2;
        match self.score_range {
            Some((lo, hi)) => {
                area.draw_text("score (color)", &text, (X, y))?;
                y += ROW;
                const BAR_W: i32 = 200;
                for i in 0..BAR_W {
                    let color = score_color(f64::from(i) / f64::from(BAR_W - 1));
                    area.draw(&Rectangle::new(
                        [(X + i, y - 8), (X + i + 1, y + 8)],
                        color.filled(),
                    ))?;
                }
                y += ROW;
                let right = TextStyle::from((FONT, 13).into_font())
                    .pos(Pos::new(HPos::Right, VPos::Center));
                let left =
                    TextStyle::from((FONT, 13).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
                area.draw_text(&format!("{lo:.3}"), &left, (X, y))?;
                area.draw_text(&format!("{hi:.3}"), &right, (X + BAR_W, y))?;
            }
            None => area.draw_text("no grasps found", &text, (X, y))?,
        }
        render::draw_scale_note(area, scale)
    }
}

/// The corners of a box of half-extents `half` posed at `obj_from_box`, indexed by the bits
/// (x, y, z) of their signs.
fn box_corners(obj_from_box: &Isometry3<Real>, half: &Vector3<Real>) -> [Point3<Real>; 8] {
    std::array::from_fn(|i| {
        let sign = |bit: usize| if i & (1 << bit) != 0 { 1.0 } else { -1.0 };
        obj_from_box * Point3::new(sign(0) * half.x, sign(1) * half.y, sign(2) * half.z)
    })
}

/// The 12 edges of a box, as pairs of corner indices of [`box_corners`].
const BOX_EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// Viridis at `t` in [0, 1].
fn score_color(t: Real) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (SCORE_STOPS.len() - 1) as Real;
    let i = (t.floor() as usize).min(SCORE_STOPS.len() - 2);
    let f = t - i as Real;
    let (a, b) = (SCORE_STOPS[i], SCORE_STOPS[i + 1]);
    let mix = |x: u8, y: u8| (f64::from(x) * (1.0 - f) + f64::from(y) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_edges_join_corners_one_axis_apart() {
        for (a, b) in BOX_EDGES {
            assert_eq!((a ^ b).count_ones(), 1, "{a}-{b}");
        }
        let corners = box_corners(&Isometry3::identity(), &Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(corners[0], Point3::new(-1.0, -2.0, -3.0));
        assert_eq!(corners[7], Point3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn score_colors_run_from_purple_to_yellow() {
        assert_eq!(score_color(0.0), SCORE_STOPS[0]);
        assert_eq!(score_color(1.0), SCORE_STOPS[4]);
        assert_eq!(score_color(2.0), SCORE_STOPS[4]);
    }
}
