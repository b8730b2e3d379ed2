//! `pomnetf render plan`: a plan (the `plan.json` of `pomnetf plan`) in its scene, in the three
//! orthographic views of `render scene` (top x-y, front x-z, side y-z), at one scale.
//!
//! Drawn over the scene (obstacles, support surfaces, workspace bounds, robot base):
//! - the object's path: its origin's polyline, one color per segment (one grasp each), with
//!   "start" and "goal" at its ends;
//! - the object's outline at the start and the end of every segment (so at every regrasp pose)
//!   and at a few poses in between, in its segment's color;
//! - each regrasp pose marked with a cross and its number;
//! - the arm at a few configurations (the first and the middle one of each segment, and the
//!   last one, at most `--arms` in all): its links' collision shapes outlined, and the chain's
//!   frame origins by FK joined as a stick figure, in the color of the segment it holds.
//!
//! The views reach the workspace bounds, the robot base and every arm drawn.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use clap::builder::RangedU64ValueParser;
use plotters::coord::Shift;
use plotters::prelude::*;
use pomnetf_geometry::math::{Isometry3, Point3, Real, Vector3};
use pomnetf_geometry::{Object, Pose, Scene};
use pomnetf_kinematics::{LoadOptions, Robot, fk_into};
use pomnetf_plan::{PLAN_SCHEMA, Plan, PlanOutcome};
use serde_json::{Value, json};

use crate::render::{self, Drawing, FONT, Layout, Outline, Owner, P2, Piece, Swatch, View};
use crate::{Collision, load_object, load_scene};

/// `pomnetf render plan`.
#[derive(Debug, Args)]
pub(crate) struct RenderPlanArgs {
    /// A plan written by `pomnetf plan --out` (JSON).
    #[arg(long)]
    plan: PathBuf,
    /// The scene: a built-in name or a scene TOML file (default: the plan's scene, by name).
    #[arg(long)]
    scene: Option<String>,
    /// The object: a built-in name or an .obj/.stl mesh file (default: the plan's, by name).
    #[arg(long)]
    object: Option<String>,
    /// The robot: a built-in name or a URDF file (default: the plan's, by name).
    #[arg(long)]
    robot: Option<String>,
    /// The most arm configurations to draw.
    #[arg(long, default_value_t = 6,
          value_parser = RangedU64ValueParser::<usize>::new().range(0..=64))]
    arms: usize,
    /// The picture: .png or .svg.
    #[arg(long)]
    out: PathBuf,
}

/// Runs `pomnetf render plan`.
pub(crate) fn run_render_plan(args: &RenderPlanArgs) -> anyhow::Result<Value> {
    render::check_picture_path(&args.out)?;
    let plan = read_plan(&args.plan)?;
    let from_plan = |given: &Option<String>, recorded: &str, what: &str| {
        let name = given.clone().unwrap_or_else(|| recorded.to_string());
        let hint = if given.is_none() {
            format!(" (the plan's {what}; pass --{what} to give it)")
        } else {
            String::new()
        };
        (name, hint)
    };
    let (scene_name, hint) = from_plan(&args.scene, &plan.scene, "scene");
    let scene = load_scene(&scene_name).with_context(|| format!("scene `{scene_name}`{hint}"))?;
    if scene.name != plan.scene {
        bail!(
            "{}: the plan is in scene `{}`, not `{}` ({scene_name})",
            args.plan.display(),
            plan.scene,
            scene.name
        );
    }
    let (object_name, hint) = from_plan(&args.object, &plan.object, "object");
    let object = load_object(&object_name, Collision::Hull)
        .with_context(|| format!("object `{object_name}`{hint}"))?;
    let (robot_name, hint) = from_plan(&args.robot, &plan.robot, "robot");
    let robot = Robot::resolve(&robot_name, &LoadOptions::default())
        .with_context(|| format!("robot `{robot_name}`{hint}"))?;
    let picture = PlanPicture::new(&plan, &scene, &object, &robot, args.arms)
        .with_context(|| format!("{}", args.plan.display()))?;
    render::write_picture(&picture, &args.out)?;
    Ok(json!({
        "out": args.out.display().to_string(),
        "plan": args.plan.display().to_string(),
        "scene": scene.name,
        "object": object.name,
        "segments": plan.segments.len(),
        "regrasps": plan.regrasps.len(),
        "arms": picture.arms.len(),
    }))
}

/// Reads a plan: the [`Plan`] record, or a planner outcome holding one (`"outcome": "solved"`).
pub(crate) fn read_plan(path: &Path) -> anyhow::Result<Plan> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let value: Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not valid JSON", path.display()))?;
    let plan = match value.get("outcome").and_then(Value::as_str) {
        Some("solved") => match serde_json::from_value::<PlanOutcome>(value) {
            Ok(PlanOutcome::Solved(plan)) => plan,
            Ok(PlanOutcome::Failed(_)) => unreachable!("tagged `solved`"),
            Err(err) => bail!("{}: not a plan: {err}", path.display()),
        },
        Some("failed") => {
            let reason = value.get("reason").map_or_else(|| "?".to_string(), Value::to_string);
            bail!(
                "{}: the planner found no plan (reason: {reason}), nothing to draw",
                path.display()
            );
        }
        _ => serde_json::from_value::<Plan>(value)
            .with_context(|| format!("{}: not a plan", path.display()))?,
    };
    if plan.schema != PLAN_SCHEMA {
        bail!(
            "{}: plan schema {} is not the schema {PLAN_SCHEMA} this build reads",
            path.display(),
            plan.schema
        );
    }
    Ok(plan)
}

/// Object poses drawn per segment between its two ends.
const INNER_OUTLINES: usize = 2;
/// How far the views reach beyond an arm drawn, meters.
const ARM_MARGIN: Real = 0.05;
const REGRASP_COLOR: RGBColor = RGBColor(200, 0, 0);

/// The arm at one configuration, world frame.
#[derive(Debug)]
struct Arm {
    /// The segment whose configuration it is.
    segment: usize,
    /// The chain's frame origins from the base to the tool.
    chain: Vec<Point3<Real>>,
}

/// Everything the picture shows, world frame.
#[derive(Debug)]
struct PlanPicture<'a> {
    plan: &'a Plan,
    scene: &'a Scene,
    object: &'a Object,
    /// Obstacles, then the object's outlines (`Owner::Object`, index = segment), then the arms'
    /// links (`Owner::Link`, index into `arms`).
    pieces: Vec<Piece>,
    arms: Vec<Arm>,
    /// Object outlines drawn.
    outlines: usize,
    lo: Point3<Real>,
    hi: Point3<Real>,
}

impl<'a> PlanPicture<'a> {
    fn new(
        plan: &'a Plan,
        scene: &'a Scene,
        object: &'a Object,
        robot: &Robot,
        max_arms: usize,
    ) -> anyhow::Result<PlanPicture<'a>> {
        let names: Vec<&str> = robot.joints().iter().map(|j| j.name.as_str()).collect();
        if plan.joint_names != names {
            bail!(
                "the plan's joints [{}] are not robot `{}`'s [{}]",
                plan.joint_names.join(", "),
                robot.name(),
                names.join(", ")
            );
        }
        if plan.segments.is_empty() {
            bail!("the plan has no segments");
        }
        for (i, segment) in plan.segments.iter().enumerate() {
            if segment.object_path.is_empty() {
                bail!("segments[{i}].object_path is empty");
            }
            if let Some((k, q)) = segment
                .joint_path
                .iter()
                .enumerate()
                .find(|(_, q)| q.len() != robot.dof() || !q.iter().all(|v| v.is_finite()))
            {
                bail!(
                    "segments[{i}].joint_path[{k}] = {q:?} is not {} finite joint values",
                    robot.dof()
                );
            }
        }
        // The object at both ends of each segment and a few poses in between.
        let outline_poses: Vec<Vec<Pose>> = plan
            .segments
            .iter()
            .map(|s| {
                let n = s.object_path.len();
                let mut picks: Vec<usize> =
                    (0..=INNER_OUTLINES + 1).map(|k| k * (n - 1) / (INNER_OUTLINES + 1)).collect();
                picks.dedup();
                picks.iter().map(|&i| s.object_path[i]).filter(Pose::is_finite).collect()
            })
            .collect();
        let objects: Vec<(&Object, Vec<Pose>)> =
            outline_poses.iter().map(|poses| (object, poses.clone())).collect();
        let outlines = outline_poses.iter().map(Vec::len).sum();
        let mut pieces = render::collect_pieces(scene, &objects);

        // The arm: first and middle configurations of every segment, and the last one.
        let mut picks: Vec<(usize, &[Real])> = Vec::new();
        for (i, s) in plan.segments.iter().enumerate() {
            if let (Some(first), Some(middle)) =
                (s.joint_path.first(), s.joint_path.get(s.joint_path.len() / 2))
            {
                picks.push((i, first));
                if s.joint_path.len() > 2 {
                    picks.push((i, middle));
                }
            }
        }
        let last_segment = plan.segments.len() - 1;
        if let Some(last) = plan.segments[last_segment].joint_path.last() {
            picks.push((last_segment, last));
        }
        picks.dedup_by(|a, b| a.1 == b.1);
        if picks.len() > max_arms {
            // Evenly spread, the first and the last kept.
            let n = picks.len();
            picks = (0..max_arms)
                .map(|k| picks[if max_arms == 1 { 0 } else { k * (n - 1) / (max_arms - 1) }])
                .collect();
        }
        let world_from_base = plan.world_from_base.to_isometry();
        let mut frames = vec![Isometry3::identity(); robot.n_frames()];
        let mut arms = Vec::with_capacity(picks.len());
        let mut todo = Vec::new();
        for (arm, (segment, q)) in picks.iter().enumerate() {
            fk_into(robot, q, &mut frames);
            for (k, frame) in robot.frames().iter().enumerate() {
                for shape in &frame.shapes {
                    let world_from_shape = world_from_base * frames[k] * shape.link_from_shape;
                    todo.push((Owner::Link { arm }, world_from_shape, &shape.shape));
                }
            }
            let chain = robot
                .chain()
                .iter()
                .map(|&k| Point3::from((world_from_base * frames[k]).translation.vector))
                .collect();
            arms.push(Arm { segment: *segment, chain });
        }
        let mut links = render::shape_pieces(todo);
        links.sort_by_key(|p| match p.owner {
            Owner::Link { arm } => arm,
            _ => 0,
        });
        // The views reach every arm drawn.
        let (mut lo, mut hi) = render::scene_box(scene)?;
        let margin = Vector3::repeat(ARM_MARGIN);
        for v in links.iter().flat_map(|p| &p.vertices).chain(arms.iter().flat_map(|a| &a.chain)) {
            if v.iter().all(|c| c.is_finite()) {
                lo = lo.inf(&(v - margin));
                hi = hi.sup(&(v + margin));
            }
        }
        pieces.extend(links);
        Ok(PlanPicture { plan, scene, object, pieces, arms, outlines, lo, hi })
    }

    /// The color of arm `k`: its segment's, lighter the earlier it comes in the plan.
    fn arm_color(&self, k: usize) -> RGBColor {
        let base = render::darker(render::object_color(self.arms[k].segment));
        let t = if self.arms.len() > 1 { k as Real / (self.arms.len() - 1) as Real } else { 1.0 };
        let white = 0.55 * (1.0 - t);
        let mix = |c: u8| (Real::from(c) * (1.0 - white) + 255.0 * white) as u8;
        RGBColor(mix(base.0), mix(base.1), mix(base.2))
    }

    fn title(&self) -> String {
        let plan = self.plan;
        let validated = if plan.stats.validation.is_some() { "validated" } else { "not validated" };
        format!(
            "plan by {}: {} in {}, {} segment{}, {} regrasp{}, {}",
            plan.planner,
            plan.object,
            plan.scene,
            plan.segments.len(),
            if plan.segments.len() == 1 { "" } else { "s" },
            plan.regrasps.len(),
            if plan.regrasps.len() == 1 { "" } else { "s" },
            validated
        )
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
        let title = format!("{}: {}", self.scene.name, view.title());
        let (area, rect) = render::view_chart(panel, view, layout, &self.lo, &self.hi, &title)?;
        let area = &area;
        render::draw_backdrop(area, view, &rect, self.scene, &self.pieces)?;
        let project =
            |piece: &Piece| render::hull(piece.vertices.iter().map(|v| view.project(v)).collect());

        // The arms' links faintly, under the object; their stick figures over it.
        for piece in &self.pieces {
            let Owner::Link { arm } = piece.owner else { continue };
            let color = self.arm_color(arm);
            render::fill_clipped(area, &project(piece), &rect, color.mix(0.04), color.mix(0.3))?;
        }
        for piece in &self.pieces {
            let Owner::Object { index, .. } = piece.owner else { continue };
            let color = render::object_color(index);
            render::fill_clipped(area, &project(piece), &rect, color.mix(0.3), color.mix(0.9))?;
        }
        for (k, arm) in self.arms.iter().enumerate() {
            let color = self.arm_color(k);
            let points: Vec<P2> = arm.chain.iter().map(|p| view.project(p)).collect();
            render::outline_clipped(area, &points, &rect, color.stroke_width(2), Outline::Open)?;
            for &p in points.iter().filter(|&&p| rect.contains(p)) {
                area.draw(&Circle::new(p, 2, color.filled()))?;
            }
        }
        // The object's path, one color per segment.
        for (index, segment) in self.plan.segments.iter().enumerate() {
            let color = render::darker(render::object_color(index));
            let points: Vec<P2> = segment
                .object_path
                .iter()
                .filter(|p| p.is_finite())
                .map(|p| view.project(&Point3::from(p.position())))
                .collect();
            render::outline_clipped(area, &points, &rect, color.stroke_width(3), Outline::Open)?;
        }
        let label = |at: &Pose, text: String, offset: (i32, i32), color: RGBColor| {
            let p = view.project(&Point3::from(at.position()));
            if !rect.contains(p) {
                return Ok(());
            }
            let style = TextStyle::from((FONT, 13).into_font()).color(&color);
            area.draw(&(EmptyElement::at(p) + Text::new(text, offset, style)))
        };
        let ends = [self.plan.object_path.first(), self.plan.object_path.last()];
        if let [Some(start), Some(goal)] = ends {
            let color = render::darker(render::object_color(0));
            label(start, "start".into(), (6, -17), color)?;
            let color = render::darker(render::object_color(self.plan.segments.len() - 1));
            label(goal, "goal".into(), (6, 3), color)?;
        }
        // The regrasp poses.
        for (k, regrasp) in self.plan.regrasps.iter().enumerate() {
            let p = view.project(&Point3::from(regrasp.pose.position()));
            if rect.contains(p) {
                area.draw(&Cross::new(p, 7, REGRASP_COLOR.stroke_width(3)))?;
            }
            label(&regrasp.pose, format!("regrasp {}", k + 1), (-72, -18), REGRASP_COLOR)?;
        }
        render::draw_base(area, view, &rect, self.scene)?;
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
        let mut rows = render::scene_legend_rows(self.scene);
        let max_rows = render::legend_capacity(area);
        let tail_rows = 4;
        let segment_rows = max_rows.saturating_sub(rows.len() + tail_rows);
        let segments = &self.plan.segments;
        for (index, segment) in segments.iter().enumerate() {
            if index + 1 == segment_rows && segments.len() > segment_rows {
                rows.push((Swatch::None, format!("... and {} more", segments.len() - index)));
                break;
            }
            let smoothed = if segment.smoothed { " (RMP)" } else { "" };
            let label = format!("segment {}: grasp #{}{smoothed}", index + 1, segment.grasp.index);
            rows.push((Swatch::Fill(render::object_color(index)), label));
        }
        let dark = render::darker(render::object_color(0));
        let object = render::shorten(&self.object.name, 16);
        rows.push((Swatch::Line(dark), format!("{object}, {} outlines", self.outlines)));
        rows.push((
            Swatch::Cross(REGRASP_COLOR),
            format!("regrasp ({})", self.plan.regrasps.len()),
        ));
        rows.push((Swatch::Dot(dark), format!("arm at {} configurations", self.arms.len())));
        rows.push((Swatch::None, "(lighter: earlier)".to_string()));
        render::draw_legend_rows(area, &rows, scale)
    }
}

impl Drawing for PlanPicture<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (panels, legend, layout) = render::draw_frame(root, &self.title(), &self.lo, &self.hi)?;
        for (panel, view) in panels.iter().zip(View::ALL) {
            self.draw_view(panel, view, &layout)?;
        }
        self.draw_legend(&legend, layout.scale)
    }
}
