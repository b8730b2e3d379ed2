//! Plot scaffolding every picture shares: the picture's size and fonts, the file it goes to
//! (PNG or SVG), the frame of three view panels and a legend column at one scale, a view's
//! chart, the legend's rows, the colors and labels.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context, bail};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};
use pomnetf_geometry::math::{Point3, Real};

use super::view::{Rect, View, ViewArea};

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

/// Height of a legend row, pixels.
pub(crate) const LEGEND_ROW: i32 = 24;
/// Left edge of a legend row's swatch, pixels.
pub(crate) const LEGEND_SWATCH_X: i32 = 8;
/// Left edge of a legend row's text, pixels.
pub(crate) const LEGEND_TEXT_X: i32 = 44;
/// The middle of the legend's first row, pixels from the top of its column.
pub(crate) const LEGEND_FIRST_Y: i32 = PANEL_TITLE_H as i32 + MARGIN as i32 + LEGEND_ROW / 2;

/// The text of a legend row: 14 px, left-aligned, centered on the row.
pub(crate) fn legend_text() -> TextStyle<'static> {
    TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Left, VPos::Center))
}

/// How many legend rows fit in `area` above the scale note at its bottom.
pub(crate) fn legend_capacity<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> usize {
    let (_, h) = area.dim_in_pixel();
    ((h as i32 - 2 * LEGEND_ROW - LEGEND_FIRST_Y) / LEGEND_ROW).max(0) as usize
}

/// Draws the legend `rows` from the top of `area`, then the scale note at its bottom.
pub(crate) fn draw_legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rows: &[(Swatch, String)],
    scale: Real,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let text = legend_text();
    for (i, (swatch, label)) in rows.iter().enumerate() {
        let y = LEGEND_FIRST_Y + i as i32 * LEGEND_ROW;
        draw_swatch(area, *swatch, (LEGEND_SWATCH_X, y))?;
        area.draw_text(label, &text, (LEGEND_TEXT_X, y))?;
    }
    draw_scale_note(area, scale)
}

/// The note at the bottom of a legend: the picture's scale.
pub(crate) fn draw_scale_note<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scale: Real,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let (_, h) = area.dim_in_pixel();
    let note = TextStyle::from((FONT, 13).into_font())
        .color(&RGBColor(90, 90, 90))
        .pos(Pos::new(HPos::Left, VPos::Center));
    let scale_note = format!("orthographic, 1 m = {scale:.0} px");
    area.draw_text(&scale_note, &note, (LEGEND_SWATCH_X, h as i32 - LEGEND_ROW))?;
    Ok(())
}
