//! A discrete navigation function over the object's position (the task-space guide of JIST):
//! a grid over the workspace, each cell's clearance, and Dijkstra from the goal with a cost
//! that grows near obstacles.
//!
//! - [`NavigationFunction::new`]: the grid for a scene, an object and a goal position.
//! - [`NavigationFunction::value`]: the cost-to-go of a position (m, weighted), infinite where
//!   the goal cannot be reached on the grid.
//! - [`NavigationFunction::lookahead`]: the point a given distance ahead along the descent
//!   from a position: the next task-space target of the tree's extensions.
//!
//! The clearance of a cell is the distance from its center to the nearest obstacle (parry
//! point queries) less the object's smallest half extent: the object fits through a cell with
//! positive clearance in its thinnest orientation at least. The cost of moving between
//! neighbouring cells (26-neighbourhood) is the step length times the mean of their costs
//! `1 + clearance_weight * max(0, 1 - clearance / clearance_scale)`. The cells of the start and
//! goal are always free (the problem has checked both poses).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use nalgebra::{Point3, Vector3};
use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::parry::bounding_volume::Aabb;
use pomnetf_geometry::parry::query::PointQuery;
use pomnetf_geometry::{Object, Real, Scene};
use serde::Deserialize;

/// Settings of [`NavigationFunction`]; every default is documented.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavigationConfig {
    /// The grid's cell size, m. Default: 0.025.
    pub cell: Real,
    /// How much more a cell at zero clearance costs than a free one. Default: 4.
    pub clearance_weight: Real,
    /// Clearance from which a cell costs nothing extra, m. Default: 0.05.
    pub clearance_scale: Real,
}

/// The navigation function of one scene, object and goal.
#[derive(Debug, Clone)]
pub struct NavigationFunction {
    min: Point3<Real>,
    cell: Real,
    dims: [usize; 3],
    clearance: Vec<Real>,
    cost_to_go: Vec<Real>,
    /// The neighbour one step nearer the goal (itself at the goal or where unreachable).
    next: Vec<u32>,
    goal: Point3<Real>,
}

impl NavigationConfig {
    /// Refuses settings the navigation function cannot work with.
    pub fn check(&self) -> Result<(), SettingError> {
        check::positive("cell", self.cell)?;
        check::positive("clearance_scale", self.clearance_scale)?;
        check::non_negative("clearance_weight", self.clearance_weight)
    }
}

impl Default for NavigationConfig {
    fn default() -> NavigationConfig {
        NavigationConfig { cell: 0.025, clearance_weight: 4.0, clearance_scale: 0.05 }
    }
}

impl NavigationFunction {
    /// The grid over `scene.workspace` for `object`, with Dijkstra from `goal` (a position in
    /// the workspace); `start` is kept free too. `cfg.cell` must be positive (the planner's
    /// config check ensures it).
    pub fn new(
        scene: &Scene,
        object: &Object,
        start: &Point3<Real>,
        goal: &Point3<Real>,
        cfg: &NavigationConfig,
    ) -> NavigationFunction {
        let ws = &scene.workspace;
        let extents = ws.extents();
        let dims: [usize; 3] =
            std::array::from_fn(|i| ((extents[i] / cfg.cell).ceil() as usize).max(1) + 1);
        let cell = cfg.cell;
        let n = dims[0] * dims[1] * dims[2];
        let inflate = object.extents().min() / 2.0;
        let obstacles: Vec<Aabb> =
            scene.obstacles().iter().map(|o| o.shape.compute_aabb(&o.world_from_shape)).collect();
        let mut res = NavigationFunction {
            min: ws.mins,
            cell,
            dims,
            clearance: vec![0.0; n],
            cost_to_go: vec![Real::INFINITY; n],
            next: (0..n as u32).collect(),
            goal: *goal,
        };
        for index in 0..n {
            let p = res.center(index);
            let mut best = Real::INFINITY;
            for (o, aabb) in scene.obstacles().iter().zip(&obstacles) {
                if aabb.distance_to_local_point(&p, true) >= best {
                    continue;
                }
                best = best.min(o.shape.distance_to_point(&o.world_from_shape, &p, true));
            }
            res.clearance[index] = best - inflate;
        }
        res.solve(start, goal, cfg);
        res
    }

    /// The same grid (its clearances are the scene's and the object's) with Dijkstra from
    /// another `goal`, `start` kept free: the navigation function of another query of the same
    /// object in the same scene, without recomputing the clearances.
    pub fn retarget(
        &self,
        start: &Point3<Real>,
        goal: &Point3<Real>,
        cfg: &NavigationConfig,
    ) -> NavigationFunction {
        let n = self.clearance.len();
        let mut res = NavigationFunction {
            min: self.min,
            cell: self.cell,
            dims: self.dims,
            clearance: self.clearance.clone(),
            cost_to_go: vec![Real::INFINITY; n],
            next: (0..n as u32).collect(),
            goal: *goal,
        };
        res.solve(start, goal, cfg);
        res
    }

    /// Dijkstra from `goal` over the free cells (`start`'s and `goal`'s always free).
    fn solve(&mut self, start: &Point3<Real>, goal: &Point3<Real>, cfg: &NavigationConfig) {
        let res = self;
        let cell = res.cell;
        let cost =
            |c: Real| 1.0 + cfg.clearance_weight * (1.0 - c / cfg.clearance_scale).clamp(0.0, 1.0);
        let (start_cell, goal_cell) = (res.cell_of(start), res.cell_of(goal));
        let free = |res: &NavigationFunction, i: usize| {
            res.clearance[i] > 0.0 || i == start_cell || i == goal_cell
        };
        let mut heap = BinaryHeap::new();
        res.cost_to_go[goal_cell] = 0.0;
        heap.push(Reverse((0u64, goal_cell as u32)));
        let offsets = neighbour_offsets();
        while let Some(Reverse((bits, u))) = heap.pop() {
            let u = u as usize;
            let du = Real::from_bits(bits);
            if du > res.cost_to_go[u] {
                continue;
            }
            let cu = cost(res.clearance[u]);
            let [ux, uy, uz] = res.coords(u);
            for (d, length) in &offsets {
                let (x, y, z) = (ux as i64 + d[0], uy as i64 + d[1], uz as i64 + d[2]);
                if !res.inside(x, y, z) {
                    continue;
                }
                let v = res.index(x as usize, y as usize, z as usize);
                if !free(res, v) {
                    continue;
                }
                let dv = du + length * cell * 0.5 * (cu + cost(res.clearance[v]));
                if dv < res.cost_to_go[v] {
                    res.cost_to_go[v] = dv;
                    res.next[v] = u as u32;
                    // Non-negative floats order like their bits.
                    heap.push(Reverse((dv.to_bits(), v as u32)));
                }
            }
        }
    }

    /// The cost-to-go of position `p` (its cell's), m weighted by the clearance cost; infinite
    /// where the grid does not join it to the goal.
    pub fn value(&self, p: &Point3<Real>) -> Real {
        self.cost_to_go[self.cell_of(p)]
    }

    /// The clearance of `p`'s cell, m (less the object's smallest half extent).
    pub fn clearance(&self, p: &Point3<Real>) -> Real {
        self.clearance[self.cell_of(p)]
    }

    /// The point `distance` (m) ahead of `p` along the descent to the goal (cell centers, the
    /// goal itself at the end); `None` where `p`'s cell is not joined to the goal.
    pub fn lookahead(&self, p: &Point3<Real>, distance: Real) -> Option<Point3<Real>> {
        let mut i = self.cell_of(p);
        if !self.cost_to_go[i].is_finite() {
            return None;
        }
        let mut at = *p;
        let mut left = distance;
        loop {
            let next = self.next[i] as usize;
            let to = if next == i { self.goal } else { self.center(next) };
            let step = (to - at).norm();
            if step >= left {
                return Some(at + (to - at) * (left / step));
            }
            if next == i {
                return Some(self.goal);
            }
            left -= step;
            at = to;
            i = next;
        }
    }

    /// The cells' centers from `p` to the goal along the descent (the goal last); empty where
    /// `p` is not joined to the goal.
    pub fn path(&self, p: &Point3<Real>) -> Vec<Point3<Real>> {
        let mut i = self.cell_of(p);
        if !self.cost_to_go[i].is_finite() {
            return Vec::new();
        }
        let mut res = vec![*p];
        while self.next[i] as usize != i {
            i = self.next[i] as usize;
            res.push(self.center(i));
        }
        res.push(self.goal);
        res
    }

    /// Cells of the grid along x, y and z.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    fn center(&self, index: usize) -> Point3<Real> {
        let [x, y, z] = self.coords(index);
        self.min + Vector3::new(x as Real, y as Real, z as Real) * self.cell
    }

    fn coords(&self, index: usize) -> [usize; 3] {
        let x = index % self.dims[0];
        let y = (index / self.dims[0]) % self.dims[1];
        let z = index / (self.dims[0] * self.dims[1]);
        [x, y, z]
    }

    fn index(&self, x: usize, y: usize, z: usize) -> usize {
        x + self.dims[0] * (y + self.dims[1] * z)
    }

    fn inside(&self, x: i64, y: i64, z: i64) -> bool {
        [x, y, z].iter().zip(&self.dims).all(|(v, d)| *v >= 0 && (*v as usize) < *d)
    }

    /// The cell whose center is nearest `p` (clamped into the grid).
    fn cell_of(&self, p: &Point3<Real>) -> usize {
        let c: [usize; 3] = std::array::from_fn(|i| {
            let v = ((p[i] - self.min[i]) / self.cell).round();
            (v.max(0.0) as usize).min(self.dims[i] - 1)
        });
        self.index(c[0], c[1], c[2])
    }
}

/// The 26 neighbours' offsets and lengths (in cells).
fn neighbour_offsets() -> Vec<([i64; 3], Real)> {
    let mut res = Vec::with_capacity(26);
    for x in -1i64..=1 {
        for y in -1i64..=1 {
            for z in -1i64..=1 {
                if (x, y, z) != (0, 0, 0) {
                    res.push(([x, y, z], ((x * x + y * y + z * z) as Real).sqrt()));
                }
            }
        }
    }
    res
}

#[cfg(test)]
mod tests;
