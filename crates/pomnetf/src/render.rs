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
//!
//! - `view`: the three orthographic views and their 2-D coordinates;
//! - `canvas`: the plot scaffolding every picture shares (size, fonts, frame, charts, legend);
//! - `clip`: 2-D convex hulls clipped to a view;
//! - `pieces`: the convex pieces drawn, tessellated;
//! - `scene`: the scene picture, and the backdrop the other pictures draw their scene with.

mod canvas;
mod clip;
mod pieces;
mod scene;
mod view;

pub(crate) use canvas::*;
pub(crate) use clip::{Outline, fill_clipped, hull, outline_clipped};
pub(crate) use pieces::{Owner, Piece, collect_pieces, shape_pieces};
pub(crate) use scene::{
    Placed, draw_backdrop, draw_base, render_scene, scene_box, scene_legend_rows,
};
pub(crate) use view::{P2, View};
