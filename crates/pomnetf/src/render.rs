//! Pictures of a scene: three orthographic views side by side (top x-y, front x-z, side y-z) with
//! the obstacles, the workspace bounds, the support surfaces, the robot base and objects at given
//! poses, drawn with `plotters` into a PNG or an SVG file.
//!
//! Every view has the same scale (1 m is the same length on both axes and in every view) and is
//! clipped to the workspace bounds enlarged by 0.15 m (and the robot base), so that a wide table
//! does not squash the picture. Shapes are drawn as the 2-D convex hulls of the projected vertices
//! of their convex pieces, semi-transparent, so that nothing hides anything else.
//!
//! Text uses DejaVu Sans, embedded by the `dejavu` crate and registered with plotters' `ab_glyph`
//! support on first use.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context, bail};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};
use pomnetf_geometry::math::{Isometry3, Point3, Real, Vector3};
use pomnetf_geometry::parry::shape::SharedShape;
use pomnetf_geometry::{Object, Pose, Scene};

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

/// Picture size in pixels.
pub(crate) const WIDTH: u32 = 1800;
pub(crate) const HEIGHT: u32 = 650;
/// Height of the strip with the picture's title.
pub(crate) const TITLE_H: u32 = 40;
/// Width of the legend column on the right.
pub(crate) const LEGEND_W: u32 = 250;
/// Height of the strip with a view's title.
pub(crate) const PANEL_TITLE_H: u32 = 26;
/// Margins of a view's chart; the right one leaves room for the last tick label.
pub(crate) const MARGIN: u32 = 10;
const MARGIN_RIGHT: u32 = 24;
/// Sizes of the tick label areas below and left of a view's plot.
const X_LABEL_AREA: u32 = 44;
const Y_LABEL_AREA: u32 = 64;

/// How far the views reach beyond the workspace bounds, meters.
const VIEW_MARGIN: Real = 0.15;
/// How far the views reach beyond the robot base, meters.
const BASE_MARGIN: Real = 0.06;
/// Segments of the circle of a cylinder, ball or capsule.
const ROUND_SEGMENTS: u32 = 24;

/// The font family every text uses; DejaVu Sans is registered under this name.
pub(crate) const FONT: &str = "sans-serif";

pub(crate) const OBSTACLE_COLOR: RGBColor = RGBColor(105, 105, 115);
pub(crate) const SUPPORT_COLOR: RGBColor = RGBColor(0, 120, 110);
pub(crate) const WORKSPACE_COLOR: RGBColor = RGBColor(30, 30, 30);
pub(crate) const BASE_COLOR: RGBColor = RGBColor(0, 0, 0);
/// Colors of the objects, in order, repeating (Tableau 10 without its gray and cyan).
const OBJECT_COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
];

/// Draws `scene` with the placed objects into `out` (PNG for .png, SVG for .svg).
pub(crate) fn render_scene(scene: &Scene, placed: &[Placed<'_>], out: &Path) -> anyhow::Result<()> {
    check_picture_path(out)?;
    let picture =
        Picture::new(scene, placed).with_context(|| format!("cannot draw {}", out.display()))?;
    write_picture(&picture, out)
}

/// A picture of [`WIDTH`] x [`HEIGHT`] pixels that draws itself on any plotters backend.
pub(crate) trait Drawing {
    /// Draws the whole picture on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static;
}

/// Refuses an output path that is neither .png nor .svg.
pub(crate) fn check_picture_path(out: &Path) -> anyhow::Result<()> {
    let extension = out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if !matches!(extension.as_deref(), Some("png" | "svg")) {
        bail!("cannot draw {}: unknown picture format (use .png or .svg)", out.display());
    }
    Ok(())
}

/// Draws `picture` into `out`: SVG for .svg, PNG otherwise (see [`check_picture_path`]).
pub(crate) fn write_picture(picture: &impl Drawing, out: &Path) -> anyhow::Result<()> {
    check_picture_path(out)?;
    register_fonts().with_context(|| format!("cannot draw {}", out.display()))?;
    let svg_out = out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if svg_out.as_deref() == Some("svg") {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
            picture.draw(&root).with_context(|| format!("cannot draw {}", out.display()))?;
            root.present().with_context(|| format!("cannot draw {}", out.display()))?;
        }
        std::fs::write(out, svg).with_context(|| format!("cannot write {}", out.display()))?;
    } else {
        // Draw into memory first, so that a failed drawing leaves no half-drawn file behind.
        let mut pixels = vec![255u8; WIDTH as usize * HEIGHT as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut pixels, (WIDTH, HEIGHT)).into_drawing_area();
            picture.draw(&root).with_context(|| format!("cannot draw {}", out.display()))?;
            root.present().with_context(|| format!("cannot draw {}", out.display()))?;
        }
        let mut file = BitMapBackend::new(out, (WIDTH, HEIGHT));
        file.blit_bitmap((0, 0), (WIDTH, HEIGHT), &pixels)
            .with_context(|| format!("cannot draw {}", out.display()))?;
        file.present().with_context(|| format!("cannot write {}", out.display()))?;
    }
    Ok(())
}

/// Registers DejaVu Sans (regular and bold) as [`FONT`] with plotters, once per process.
pub(crate) fn register_fonts() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    let registered = REGISTERED.get_or_init(|| {
        let fonts =
            [(FontStyle::Normal, dejavu::sans::regular()), (FontStyle::Bold, dejavu::sans::bold())];
        for (style, bytes) in fonts {
            register_font(FONT, style, bytes).map_err(|_| {
                format!("the embedded DejaVu Sans font ({}) is not readable", style.as_str())
            })?;
        }
        Ok(())
    });
    registered.clone().map_err(anyhow::Error::msg)
}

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

/// The plotting area of a view: world view coordinates, meters.
pub(crate) type ViewArea<DB> = DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A point of a view: (horizontal, vertical), meters.
pub(crate) type P2 = (Real, Real);

/// An axis-aligned rectangle of a view, meters.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rect {
    pub(crate) x0: Real,
    pub(crate) x1: Real,
    pub(crate) y0: Real,
    pub(crate) y1: Real,
}

impl Rect {
    pub(crate) fn contains(&self, p: P2) -> bool {
        (self.x0..=self.x1).contains(&p.0) && (self.y0..=self.y1).contains(&p.1)
    }
}

/// The three orthographic views.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum View {
    /// x right, y up, looking down -z.
    Top,
    /// x right, z up, looking along +y.
    Front,
    /// -y right (y grows to the left), z up, looking along +x: the scene as the robot sees it.
    Side,
}

impl View {
    pub(crate) const ALL: [View; 3] = [View::Top, View::Front, View::Side];

    /// The view's coordinates of a world point.
    pub(crate) fn project(self, p: &Point3<Real>) -> P2 {
        match self {
            View::Top => (p.x, p.y),
            View::Front => (p.x, p.z),
            View::Side => (-p.y, p.z),
        }
    }

    /// Unit vector from the scene toward the viewer.
    pub(crate) fn toward_viewer(self) -> Vector3<Real> {
        match self {
            View::Top => Vector3::z(),
            View::Front => -Vector3::y(),
            View::Side => -Vector3::x(),
        }
    }

    /// Distance along the viewing direction: larger is farther from the viewer.
    pub(crate) fn depth(self, p: &Point3<Real>) -> Real {
        match self {
            View::Top => -p.z,
            View::Front => p.y,
            View::Side => p.x,
        }
    }

    /// The range of the view's coordinates over a world box.
    pub(crate) fn rect(self, lo: &Point3<Real>, hi: &Point3<Real>) -> Rect {
        let (a, b) = (self.project(lo), self.project(hi));
        Rect { x0: a.0.min(b.0), x1: a.0.max(b.0), y0: a.1.min(b.1), y1: a.1.max(b.1) }
    }

    pub(crate) fn title(self) -> &'static str {
        match self {
            View::Top => "top view (x-y), looking down -z",
            View::Front => "front view (x-z), looking along +y",
            View::Side => "side view (y-z), looking along +x",
        }
    }

    pub(crate) fn axis_names(self) -> (&'static str, &'static str) {
        match self {
            View::Top => ("x [m]", "y [m]"),
            View::Front => ("x [m]", "z [m]"),
            View::Side => ("y [m]  (+y to the left)", "z [m]"),
        }
    }

    /// The world coordinate shown by a horizontal view coordinate.
    pub(crate) fn horizontal_label(self, h: Real) -> Real {
        if self == View::Side { -h } else { h }
    }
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
        const ROW: i32 = 24;
        const SWATCH_X: i32 = 8;
        const TEXT_X: i32 = 44;
        let (_, h) = area.dim_in_pixel();
        let text = TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        let mut rows = scene_legend_rows(self.scene);
        // Rows that fit above the scale note at the bottom.
        let first_y = PANEL_TITLE_H as i32 + MARGIN as i32 + ROW / 2;
        let max_rows = ((h as i32 - 2 * ROW - first_y) / ROW).max(0) as usize;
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
        for (i, (swatch, label)) in rows.iter().enumerate() {
            let y = first_y + i as i32 * ROW;
            draw_swatch(area, *swatch, (SWATCH_X, y))?;
            area.draw_text(label, &text, (TEXT_X, y))?;
        }
        let note = TextStyle::from((FONT, 13).into_font())
            .color(&RGBColor(90, 90, 90))
            .pos(Pos::new(HPos::Left, VPos::Center));
        let scale_note = format!("orthographic, 1 m = {scale:.0} px");
        area.draw_text(&scale_note, &note, (SWATCH_X, h as i32 - ROW))?;
        Ok(())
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

/// Fills `root` white, draws the picture's `title` and splits the rest into the three view
/// panels (in [`View::ALL`] order) and the legend column, laid out for the world box `lo`-`hi`.
#[allow(clippy::type_complexity, reason = "the plotters types are what they are")]
pub(crate) fn draw_frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    lo: &Point3<Real>,
    hi: &Point3<Real>,
) -> anyhow::Result<(Vec<DrawingArea<DB, Shift>>, DrawingArea<DB, Shift>, Layout)>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title_area, body) = root.split_vertically(TITLE_H);
    let title_style = TextStyle::from((FONT, 22, FontStyle::Bold).into_font())
        .pos(Pos::new(HPos::Center, VPos::Center));
    title_area.draw_text(title, &title_style, (WIDTH as i32 / 2, TITLE_H as i32 / 2))?;
    let (views_area, legend_area) = body.split_horizontally(WIDTH - LEGEND_W);
    let layout = Layout::new(lo, hi);
    let breaks = [layout.widths[0] as i32, (layout.widths[0] + layout.widths[1]) as i32];
    let panels = views_area.split_by_breakpoints(breaks, [] as [i32; 0]);
    Ok((panels, legend_area, layout))
}

/// A view's panel: its title above, then the chart with axes and grid at `layout.scale` px per
/// meter on both axes, centered on the world box `lo`-`hi`. Returns the chart's plotting area
/// (world view coordinates, meters) and the rectangle it shows.
pub(crate) fn view_chart<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    view: View,
    layout: &Layout,
    lo: &Point3<Real>,
    hi: &Point3<Real>,
    title: &str,
) -> anyhow::Result<(ViewArea<DB>, Rect)>
where
    DB::ErrorType: 'static,
{
    let (title_area, chart_area) = panel.split_vertically(PANEL_TITLE_H);
    let (panel_w, _) = title_area.dim_in_pixel();
    let style = TextStyle::from((FONT, 16).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    let center_x =
        (MARGIN + Y_LABEL_AREA + panel_w.saturating_sub(MARGIN + Y_LABEL_AREA) / 2) as i32;
    title_area.draw_text(title, &style, (center_x, PANEL_TITLE_H as i32 / 2))?;

    // The plot's size in pixels, and the ranges that give it exactly `layout.scale` px per
    // meter on both axes, centered on the box the view must show.
    let (w, h) = chart_area.dim_in_pixel();
    let plot_w = w.saturating_sub(MARGIN + MARGIN_RIGHT + Y_LABEL_AREA).max(1);
    let plot_h = h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(1);
    let need = view.rect(lo, hi);
    let (cx, cy) = ((need.x0 + need.x1) / 2.0, (need.y0 + need.y1) / 2.0);
    let (half_w, half_h) =
        (f64::from(plot_w) / layout.scale / 2.0, f64::from(plot_h) / layout.scale / 2.0);
    let rect = Rect { x0: cx - half_w, x1: cx + half_w, y0: cy - half_h, y1: cy + half_h };

    let mut chart = ChartBuilder::on(&chart_area)
        .margin_top(MARGIN)
        .margin_bottom(MARGIN)
        .margin_left(MARGIN)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(rect.x0..rect.x1, rect.y0..rect.y1)?;
    let h_label = |v: &Real| meters(view.horizontal_label(*v));
    let v_label = |v: &Real| meters(*v);
    let (h_name, v_name) = view.axis_names();
    chart
        .configure_mesh()
        .x_desc(h_name)
        .y_desc(v_name)
        .x_labels((plot_w / 70).clamp(3, 15) as usize)
        .y_labels((plot_h / 50).clamp(3, 15) as usize)
        .x_label_formatter(&h_label)
        .y_label_formatter(&v_label)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .bold_line_style(BLACK.mix(0.08))
        .light_line_style(TRANSPARENT)
        .draw()?;
    Ok((chart.plotting_area().clone(), rect))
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

/// `text` cut to at most `max` characters, with an ellipsis when cut.
pub(crate) fn shorten(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        text.to_string()
    } else {
        let mut res: String = text.chars().take(max.saturating_sub(3)).collect();
        res.push_str("...");
        res
    }
}

/// A tick label in meters; never "-0.00".
pub(crate) fn meters(v: Real) -> String {
    let v = if v.abs() < 0.005 { 0.0 } else { v };
    format!("{v:.2}")
}

pub(crate) fn object_color(index: usize) -> RGBColor {
    OBJECT_COLORS[index % OBJECT_COLORS.len()]
}

/// The color of an object's path and origins.
pub(crate) fn darker(color: RGBColor) -> RGBColor {
    let f = |c: u8| (f64::from(c) * 0.65) as u8;
    RGBColor(f(color.0), f(color.1), f(color.2))
}

/// Widths of the three view panels and the common scale, pixels per meter: the largest scale at
/// which every view shows the world box in the picture's fixed size.
#[derive(Debug)]
pub(crate) struct Layout {
    pub(crate) widths: [u32; 3],
    pub(crate) scale: Real,
}

impl Layout {
    pub(crate) fn new(lo: &Point3<Real>, hi: &Point3<Real>) -> Layout {
        let total_w = WIDTH - LEGEND_W;
        let extra_w = MARGIN + MARGIN_RIGHT + Y_LABEL_AREA;
        let plot_h = HEIGHT - TITLE_H - PANEL_TITLE_H - 2 * MARGIN - X_LABEL_AREA;
        let rects = View::ALL.map(|view| view.rect(lo, hi));
        let widths_m = rects.map(|r| (r.x1 - r.x0).max(1e-3));
        let max_h_m = rects.iter().map(|r| (r.y1 - r.y0).max(1e-3)).fold(0.0, Real::max);
        let sum_w_m: Real = widths_m.iter().sum();
        let scale = (f64::from(total_w - 3 * extra_w) / sum_w_m).min(f64::from(plot_h) / max_h_m);
        // Each panel gets its plot's width at `scale` (rounded up) and a third of what is left.
        let mut widths = widths_m.map(|m| extra_w + (m * scale).ceil() as u32);
        let left = total_w.saturating_sub(widths.iter().sum());
        for w in &mut widths[..2] {
            *w += left / 3;
        }
        widths[2] = total_w.saturating_sub(widths[0] + widths[1]);
        Layout { widths, scale }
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

/// What a legend row shows left of its text.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    None,
    Fill(RGBColor),
    Line(RGBColor),
    Dashed(RGBColor),
    Base,
    Dot(RGBColor),
    Cross(RGBColor),
}

pub(crate) fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    swatch: Swatch,
    (x, y): (i32, i32),
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = (x, x + 28);
    match swatch {
        Swatch::None => {}
        Swatch::Fill(color) => {
            area.draw(&Rectangle::new([(x0, y - 7), (x1, y + 7)], color.mix(0.3).filled()))?;
            area.draw(&Rectangle::new([(x0, y - 7), (x1, y + 7)], color.mix(0.9)))?;
        }
        Swatch::Line(color) => {
            area.draw(&PathElement::new(vec![(x0, y), (x1, y)], color.stroke_width(2)))?;
        }
        Swatch::Dashed(color) => {
            let dashed =
                DashedPathElement::new(vec![(x0, y), (x1, y)], 6, 4, color.stroke_width(1));
            area.draw(&dashed)?;
        }
        Swatch::Base => {
            area.draw(&TriangleMarker::new(((x0 + x1) / 2, y), 7, BASE_COLOR.filled()))?;
        }
        Swatch::Dot(color) => {
            area.draw(&Circle::new(((x0 + x1) / 2, y), 3, color.filled()))?;
        }
        Swatch::Cross(color) => {
            area.draw(&Cross::new(((x0 + x1) / 2, y), 6, color.stroke_width(3)))?;
        }
    }
    Ok(())
}

/// Fills a convex polygon clipped to `rect` and draws its outline; a degenerate polygon (a
/// segment, seen edge-on) is drawn as its outline only.
pub(crate) fn fill_clipped<DB: DrawingBackend, F: Into<ShapeStyle>, S: Into<ShapeStyle>>(
    area: &ViewArea<DB>,
    polygon: &[P2],
    rect: &Rect,
    fill: F,
    stroke: S,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let fill = fill.into().filled();
    let stroke = stroke.into();
    if polygon.len() < 3 {
        return outline_clipped(area, polygon, rect, stroke, Outline::Open);
    }
    let clipped = clip_polygon(polygon, rect);
    if clipped.len() >= 3 {
        area.draw(&Polygon::new(clipped.clone(), fill))?;
        let mut closed = clipped;
        closed.push(closed[0]);
        area.draw(&PathElement::new(closed, stroke))?;
    }
    Ok(())
}

/// How [`outline_clipped`] joins its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outline {
    /// A polyline from the first point to the last.
    Open,
    /// A polygon: the last point joined to the first.
    Closed,
    /// A polygon in dashes.
    Dashed,
}

/// Draws the segments between consecutive `points`, clipped to `rect`.
pub(crate) fn outline_clipped<DB: DrawingBackend, S: Into<ShapeStyle>>(
    area: &ViewArea<DB>,
    points: &[P2],
    rect: &Rect,
    style: S,
    outline: Outline,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let style = style.into();
    let n = points.len();
    let segments = if outline == Outline::Open || n < 3 { n.saturating_sub(1) } else { n };
    for i in 0..segments {
        let Some((a, b)) = clip_segment(points[i], points[(i + 1) % n], rect) else { continue };
        if outline == Outline::Dashed {
            area.draw(&DashedPathElement::new(vec![a, b], 6, 4, style))?;
        } else {
            area.draw(&PathElement::new(vec![a, b], style))?;
        }
    }
    Ok(())
}

/// The z component of (a - o) x (b - o).
fn cross(o: P2, a: P2, b: P2) -> Real {
    (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
}

/// The convex hull of 2-D points, counter-clockwise, without repeated or collinear points; fewer
/// than three points when they are all on one line (monotone chain).
pub(crate) fn hull(mut points: Vec<P2>) -> Vec<P2> {
    const EPS: Real = 1e-9;
    points.retain(|p| p.0.is_finite() && p.1.is_finite());
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup_by(|a, b| (a.0 - b.0).abs() < EPS && (a.1 - b.1).abs() < EPS);
    if points.len() < 3 {
        return points;
    }
    // Lower chain left to right, then upper chain right to left; each chain's last point is the
    // other's first.
    let mut chains = [Vec::with_capacity(points.len()), Vec::with_capacity(points.len())];
    for (chain, forward) in chains.iter_mut().zip([true, false]) {
        let ordered: Vec<P2> =
            if forward { points.clone() } else { points.iter().rev().copied().collect() };
        for p in ordered {
            while chain.len() >= 2
                && cross(chain[chain.len() - 2], chain[chain.len() - 1], p) <= EPS * EPS
            {
                chain.pop();
            }
            chain.push(p);
        }
        chain.pop();
    }
    let [mut res, upper] = chains;
    res.extend(upper);
    if res.len() < 3 {
        // All points on one line: its two ends.
        return vec![points[0], points[points.len() - 1]];
    }
    res
}

/// A convex polygon clipped to `rect` (Sutherland-Hodgman).
fn clip_polygon(polygon: &[P2], rect: &Rect) -> Vec<P2> {
    let mut res = polygon.to_vec();
    // Each edge: inside test, and the point where a segment crossing it meets it.
    for edge in 0..4 {
        let input = std::mem::take(&mut res);
        let Some(&last) = input.last() else { break };
        let inside = |p: P2| match edge {
            0 => p.0 >= rect.x0,
            1 => p.0 <= rect.x1,
            2 => p.1 >= rect.y0,
            _ => p.1 <= rect.y1,
        };
        let meet = |a: P2, b: P2| {
            if edge < 2 {
                let x = if edge == 0 { rect.x0 } else { rect.x1 };
                (x, a.1 + (x - a.0) / (b.0 - a.0) * (b.1 - a.1))
            } else {
                let y = if edge == 2 { rect.y0 } else { rect.y1 };
                (a.0 + (y - a.1) / (b.1 - a.1) * (b.0 - a.0), y)
            }
        };
        let mut prev = last;
        for &cur in &input {
            match (inside(prev), inside(cur)) {
                (true, true) => res.push(cur),
                (true, false) => res.push(meet(prev, cur)),
                (false, true) => {
                    res.push(meet(prev, cur));
                    res.push(cur);
                }
                (false, false) => {}
            }
            prev = cur;
        }
    }
    res
}

/// The part of segment a-b inside `rect` (Liang-Barsky), if any.
fn clip_segment(a: P2, b: P2, rect: &Rect) -> Option<(P2, P2)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0, 1.0);
    for (p, q) in
        [(-dx, a.0 - rect.x0), (dx, rect.x1 - a.0), (-dy, a.1 - rect.y0), (dy, rect.y1 - a.1)]
    {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = Real::max(t0, t);
            } else {
                t1 = Real::min(t1, t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_inner_points() {
        let pts = vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5), (0.5, 0.0)];
        assert_eq!(hull(pts), vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    }

    #[test]
    fn hull_of_collinear_points_is_a_segment() {
        let pts = vec![(0.0, 0.0), (2.0, 2.0), (1.0, 1.0), (2.0, 2.0)];
        assert_eq!(hull(pts), vec![(0.0, 0.0), (2.0, 2.0)]);
    }

    #[test]
    fn clipping() {
        let rect = Rect { x0: 0.0, x1: 1.0, y0: 0.0, y1: 1.0 };
        let square = [(-1.0, -1.0), (2.0, -1.0), (2.0, 2.0), (-1.0, 2.0)];
        let clipped = clip_polygon(&square, &rect);
        assert_eq!(hull(clipped), vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        assert!(clip_polygon(&[(2.0, 2.0), (3.0, 2.0), (3.0, 3.0)], &rect).is_empty());
        assert_eq!(clip_segment((-1.0, 0.5), (2.0, 0.5), &rect), Some(((0.0, 0.5), (1.0, 0.5))));
        assert_eq!(clip_segment((-1.0, 2.0), (2.0, 2.0), &rect), None);
    }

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
