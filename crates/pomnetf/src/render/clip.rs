//! 2-D convex hulls and their clipping to a view's rectangle (Sutherland-Hodgman for polygons,
//! Liang-Barsky for segments), drawn filled or as outlines.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use pomnetf_geometry::math::Real;

use super::view::{P2, Rect, ViewArea};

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
}
