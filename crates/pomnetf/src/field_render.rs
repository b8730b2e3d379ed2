//! `pomnetf render field`: a heat map of the learned T over a plane for a fixed goal, beside the
//! ground-truth speed S* on the same plane.

use std::path::Path;

use anyhow::{Context, bail};
use plotters::prelude::*;
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_geometry::speed::speed_batch;
use pomnetf_geometry::{AlwaysReachable, Object, Pose, Scene, SpeedSample, TimeField, TimeSample};

/// A plane through the workspace: the axis held fixed and its value, meters.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Slice {
    axis: usize,
    value: f64,
}

impl std::str::FromStr for Slice {
    type Err = String;

    /// `x=0.5`, `y=0`, `z=0.2`.
    fn from_str(s: &str) -> Result<Slice, String> {
        let (axis, value) =
            s.split_once('=').ok_or_else(|| format!("`{s}`: expected x=.., y=.. or z=.."))?;
        let axis = match axis.trim() {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            other => return Err(format!("`{other}`: the slice axis is x, y or z")),
        };
        let value: f64 = value.trim().parse().map_err(|_| format!("`{value}`: not a number"))?;
        if !value.is_finite() {
            return Err(format!("`{value}`: not finite"));
        }
        Ok(Slice { axis, value })
    }
}

/// Draws T(p, goal) and S*(p) over the slice, p with the goal's orientation.
pub(crate) fn render_field(
    checkpoint: &Path,
    scene: &Scene,
    object: &Object,
    goal: &Pose,
    slice: Slice,
    cells: usize,
    out: &Path,
) -> anyhow::Result<()> {
    if !(8..=400).contains(&cells) {
        bail!("--cells {cells}: expected 8..=400");
    }
    let evaluator = FieldEvaluator::load(checkpoint)?;
    let field = evaluator.bind(object.cloud())?;
    let (u, v) = match slice.axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let ws = &scene.workspace;
    let (u0, u1, v0, v1) = (ws.mins[u], ws.maxs[u], ws.mins[v], ws.maxs[v]);
    let mut poses = Vec::with_capacity(cells * cells);
    for j in 0..cells {
        for i in 0..cells {
            let mut p = goal.to_array();
            p[slice.axis] = slice.value;
            p[u] = u0 + (i as f64 + 0.5) / cells as f64 * (u1 - u0);
            p[v] = v0 + (j as f64 + 0.5) / cells as f64 * (v1 - v0);
            poses.push(Pose::from_array(p));
        }
    }
    let goals = vec![*goal; poses.len()];
    let mut times = vec![TimeSample::default(); poses.len()];
    field.eval_batch(&poses, &goals, &mut times);
    let mut speeds = vec![SpeedSample::default(); poses.len()];
    speed_batch(scene, object, &AlwaysReachable, &poses, &mut speeds, &mut Vec::new());

    crate::render::register_fonts().with_context(|| format!("cannot draw {}", out.display()))?;
    let ctx = || format!("{}: drawing the field", out.display());
    let root = BitMapBackend::new(out, (1300, 600)).into_drawing_area();
    root.fill(&WHITE).with_context(ctx)?;
    let (left, right) = root.split_horizontally(650);
    let names = ["x", "y", "z"];
    let t_values: Vec<f64> = times.iter().map(|t| t.time).collect();
    let t_max = t_values.iter().copied().filter(|t| t.is_finite()).fold(0.0, f64::max).max(1e-9);
    let s_values: Vec<f64> = speeds.iter().map(|s| s.speed).collect();
    let (s_min, s_max) = (scene.speed.min_speed(), scene.speed.s_const);
    let at = format!("{}={}", names[slice.axis], slice.value);
    let panels = [
        (
            left,
            format!("learned T to the goal (x), {at}: 0 to {t_max:.3} s"),
            &t_values,
            0.0,
            t_max,
        ),
        (
            right,
            format!("ground-truth speed S*, {at}: {s_min:.2} to {s_max:.2}"),
            &s_values,
            s_min,
            s_max,
        ),
    ];
    for (area, title, values, lo, hi) in panels {
        let mut chart = ChartBuilder::on(&area)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(u0..u1, v0..v1)
            .with_context(ctx)?;
        chart
            .configure_mesh()
            .x_desc(format!("{} [m]", names[u]))
            .y_desc(format!("{} [m]", names[v]))
            .disable_mesh()
            .draw()
            .with_context(ctx)?;
        let (du, dv) = ((u1 - u0) / cells as f64, (v1 - v0) / cells as f64);
        chart
            .draw_series((0..cells * cells).map(|k| {
                let (i, j) = (k % cells, k / cells);
                let (x, y) = (u0 + i as f64 * du, v0 + j as f64 * dv);
                Rectangle::new(
                    [(x, y), (x + du, y + dv)],
                    heat((values[k] - lo) / (hi - lo)).filled(),
                )
            }))
            .with_context(ctx)?;
        let g = goal.to_array();
        chart
            .draw_series(std::iter::once(Cross::new((g[u], g[v]), 8, RED.stroke_width(3))))
            .with_context(ctx)?;
    }
    root.present().with_context(ctx)?;
    Ok(())
}

/// Dark blue (0) through teal and green to yellow (1); out-of-range values are clamped.
fn heat(t: f64) -> RGBColor {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 1.0 };
    let stops = [
        (0.0, (68.0, 1.0, 84.0)),
        (0.33, (49.0, 104.0, 142.0)),
        (0.66, (53.0, 183.0, 121.0)),
        (1.0, (253.0, 231.0, 37.0)),
    ];
    let k = stops.iter().position(|s| s.0 >= t).unwrap_or(3).max(1);
    let (a, b) = (stops[k - 1], stops[k]);
    let w = (t - a.0) / (b.0 - a.0);
    let mix = |p: f64, q: f64| (p + (q - p) * w).round() as u8;
    RGBColor(mix(a.1.0, b.1.0), mix(a.1.1, b.1.1), mix(a.1.2, b.1.2))
}
