//! Plots of training: the loss curve.

use std::path::Path;

use anyhow::Context;
use plotters::prelude::*;
use pomnetf_field::train::LogRow;

/// The training loss against the step, log scale, as a PNG.
pub(crate) fn loss_curve(rows: &[LogRow], title: &str, out: &Path) -> anyhow::Result<()> {
    let ctx = || format!("{}: drawing the loss curve", out.display());
    crate::render::register_fonts().with_context(ctx)?;
    let root = BitMapBackend::new(out, (900, 500)).into_drawing_area();
    root.fill(&WHITE).with_context(ctx)?;
    let finite: Vec<&LogRow> = rows.iter().filter(|r| r.loss.is_finite() && r.loss > 0.0).collect();
    let (lo, hi) =
        finite.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(r.loss), hi.max(r.loss)));
    let (lo, hi) = if finite.is_empty() { (1e-3, 1.0) } else { (lo * 0.8, hi * 1.25) };
    let last = rows.last().map_or(1, |r| r.step.max(1));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0usize..last, (lo..hi).log_scale())
        .with_context(ctx)?;
    chart
        .configure_mesh()
        .x_desc("step")
        .y_desc("training loss (targets sharpen while alpha rises)")
        .y_label_formatter(&|v| format!("{v:.3}"))
        .draw()
        .with_context(ctx)?;
    chart
        .draw_series(LineSeries::new(finite.iter().map(|r| (r.step, r.loss)), BLUE.stroke_width(2)))
        .with_context(ctx)?;
    root.present().with_context(ctx)?;
    Ok(())
}
