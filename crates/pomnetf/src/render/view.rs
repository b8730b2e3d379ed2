//! The three orthographic views of a picture and the 2-D coordinates they project the world
//! into.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use pomnetf_geometry::math::{Point3, Real, Vector3};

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
