//! Rasterising a region of the `(y, z)` plane on a regular grid and merging its cells into few
//! rectangles (the drawings of domain and goal cross sections).
//!
//! A cell is *inside* when the membership test accepts its centre. Inside cells are merged
//! into maximal horizontal runs per row, and a run is extended upwards while the next row has a
//! run with exactly the same columns, so a region becomes a handful of rectangles instead of one
//! per cell.

use hop_dynamics::{Apex, Interval, Real};
use hop_regions::{Model, Policy};

/// Largest number of cells of one grid (a larger request is refused: [`Grid::new`] gives
/// `None`).
pub const MAX_CELLS: usize = 4_000_000;

/// A regular grid over a rectangle of the `(y, z)` plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Left edge of column 0, m.
    pub y0: Real,
    /// Bottom edge of row 0, m.
    pub z0: Real,
    /// Cell width, m.
    pub dy: Real,
    /// Cell height, m.
    pub dz: Real,
    /// Number of columns.
    pub columns: usize,
    /// Number of rows.
    pub rows: usize,
}

impl Grid {
    /// `columns x rows` cells spanning exactly `y x z`; `None` for an empty or non-finite
    /// rectangle, zero cells or more than [`MAX_CELLS`].
    pub fn new(y: Interval, z: Interval, columns: usize, rows: usize) -> Option<Grid> {
        let finite = y.lo.is_finite() && y.hi.is_finite() && z.lo.is_finite() && z.hi.is_finite();
        if !finite || y.hi <= y.lo || z.hi <= z.lo || columns == 0 || rows == 0 {
            return None;
        }
        if columns.checked_mul(rows)? > MAX_CELLS {
            return None;
        }
        Some(Grid {
            y0: y.lo,
            z0: z.lo,
            dy: y.width() / columns as Real,
            dz: z.width() / rows as Real,
            columns,
            rows,
        })
    }

    /// Square cells of side `cell` aligned on multiples of `cell` (so grids of different regions
    /// line up), covering `y x z`; `None` as for [`Grid::new`] or for a non-positive `cell`.
    pub fn aligned(y: Interval, z: Interval, cell: Real) -> Option<Grid> {
        if !(cell.is_finite() && cell > 0.0) {
            return None;
        }
        let finite = y.lo.is_finite() && y.hi.is_finite() && z.lo.is_finite() && z.hi.is_finite();
        if !finite || y.hi < y.lo || z.hi < z.lo {
            return None;
        }
        let c0 = (y.lo / cell).floor();
        let c1 = (y.hi / cell).ceil().max(c0 + 1.0);
        let r0 = (z.lo / cell).floor();
        let r1 = (z.hi / cell).ceil().max(r0 + 1.0);
        let (columns, rows) = (c1 - c0, r1 - r0);
        if columns * rows > MAX_CELLS as Real {
            return None;
        }
        Some(Grid {
            y0: c0 * cell,
            z0: r0 * cell,
            dy: cell,
            dz: cell,
            columns: columns as usize,
            rows: rows as usize,
        })
    }

    /// Centre `(y, z)` of the cell at `column`, `row`.
    #[inline]
    pub fn centre(&self, column: usize, row: usize) -> (Real, Real) {
        (
            self.y0 + (column as Real + 0.5) * self.dy,
            self.z0 + (row as Real + 0.5) * self.dz,
        )
    }

    /// Area of one cell, m^2.
    #[inline]
    pub fn cell_area(&self) -> Real {
        self.dy * self.dz
    }

    /// The `y` range covered.
    #[inline]
    pub fn y_range(&self) -> Interval {
        Interval::new(self.y0, self.y0 + self.columns as Real * self.dy)
    }

    /// The `z` range covered.
    #[inline]
    pub fn z_range(&self) -> Interval {
        Interval::new(self.z0, self.z0 + self.rows as Real * self.dz)
    }

    /// Column holding `y` (`None` outside).
    #[inline]
    pub fn column_of(&self, y: Real) -> Option<usize> {
        let c = ((y - self.y0) / self.dy).floor();
        (c >= 0.0 && c < self.columns as Real).then_some(c as usize)
    }
}

/// An axis-aligned rectangle `[y] x [z]` of the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Horizontal range, m.
    pub y: Interval,
    /// Vertical range, m.
    pub z: Interval,
}

impl Rect {
    /// `(y, z)` lies in the closed rectangle.
    #[inline]
    pub fn contains(&self, y: Real, z: Real) -> bool {
        self.y.contains(y) && self.z.contains(z)
    }
}

/// A rasterised region: the merged rectangles of its inside cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    /// The grid it was computed on.
    pub grid: Grid,
    /// Disjoint rectangles covering exactly the inside cells.
    pub rects: Vec<Rect>,
    /// Number of inside cells.
    pub cells: usize,
}

impl Raster {
    /// An empty raster on `grid`.
    pub fn empty(grid: Grid) -> Self {
        Self {
            grid,
            rects: Vec::new(),
            cells: 0,
        }
    }

    /// Covered area, m^2 (inside cells times the cell area).
    #[inline]
    pub fn area(&self) -> Real {
        self.cells as Real * self.grid.cell_area()
    }

    /// `(y, z)` lies in a drawn rectangle.
    pub fn contains(&self, y: Real, z: Real) -> bool {
        self.rects.iter().any(|r| r.contains(y, z))
    }
}

/// Rasterises `inside(y, z)` (called at every cell centre) on `grid`.
pub fn rasterize(grid: &Grid, mut inside: impl FnMut(Real, Real) -> bool) -> Raster {
    rasterize_cells(grid, |column, row| {
        let (y, z) = grid.centre(column, row);
        inside(y, z)
    })
}

/// Rasterises `inside(column, row)` on `grid`, row by row from the bottom.
pub fn rasterize_cells(grid: &Grid, mut inside: impl FnMut(usize, usize) -> bool) -> Raster {
    // Runs of the previous row still open: (first column, last column, first row).
    let mut open: Vec<(usize, usize, usize)> = Vec::new();
    let mut rects = Vec::new();
    let mut cells = 0;
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let rect = |c0: usize, c1: usize, r0: usize, r1: usize| Rect {
        y: Interval::new(
            grid.y0 + c0 as Real * grid.dy,
            grid.y0 + (c1 + 1) as Real * grid.dy,
        ),
        z: Interval::new(
            grid.z0 + r0 as Real * grid.dz,
            grid.z0 + (r1 + 1) as Real * grid.dz,
        ),
    };
    for row in 0..grid.rows {
        runs.clear();
        let mut start = None;
        for column in 0..grid.columns {
            if inside(column, row) {
                cells += 1;
                start.get_or_insert(column);
            } else if let Some(s) = start.take() {
                runs.push((s, column - 1));
            }
        }
        if let Some(s) = start {
            runs.push((s, grid.columns - 1));
        }
        // Both lists are sorted by first column: merge-walk them.
        let mut next_open = Vec::with_capacity(runs.len());
        let mut k = 0;
        for &(c0, c1) in &runs {
            while k < open.len() && open[k].0 < c0 {
                let (a, b, r0) = open[k];
                rects.push(rect(a, b, r0, row - 1));
                k += 1;
            }
            if k < open.len() && open[k].0 == c0 && open[k].1 == c1 {
                next_open.push(open[k]);
                k += 1;
            } else {
                next_open.push((c0, c1, row));
            }
        }
        for &(a, b, r0) in &open[k..] {
            rects.push(rect(a, b, r0, row - 1));
        }
        open = next_open;
    }
    for (a, b, r0) in open {
        rects.push(rect(a, b, r0, grid.rows - 1));
    }
    Raster {
        grid: *grid,
        rects,
        cells,
    }
}

/// Default cell size of the per-policy cross sections, m.
pub const CROSS_SECTION_CELL: Real = 0.02;

/// The `(y, z)` cross section of `policy`'s domain `D` at apex speed `speed`, on square cells of
/// side `cell` aligned on multiples of `cell`, inside the policy's domain box. `None` when the
/// domain is empty, the speed lies outside the box, or the grid is unusable.
pub fn domain_raster(model: &Model, policy: &Policy, speed: Real, cell: Real) -> Option<Raster> {
    let b = policy.domain_box()?;
    if !b.yd.contains(speed) {
        return None;
    }
    let grid = Grid::aligned(b.y, b.z, cell)?;
    Some(rasterize(&grid, |y, z| {
        policy.domain_contains(model, &Apex::new(y, z, speed))
    }))
}

/// The `(y, z)` cross section of `policy`'s feasible goal set `G_f` at apex speed `speed`, as
/// [`domain_raster`] inside the policy's goal box.
pub fn goal_raster(model: &Model, policy: &Policy, speed: Real, cell: Real) -> Option<Raster> {
    let b = policy.goal_box()?;
    if !b.yd.contains(speed) {
        return None;
    }
    let grid = Grid::aligned(b.y, b.z, cell)?;
    Some(rasterize(&grid, |y, z| {
        policy.goal_contains(model, &Apex::new(y, z, speed))
    }))
}

/// Policies indexed by the grid columns their box overlaps, for one speed: the candidates to
/// test at a cell are those of its column only.
#[derive(Debug, Clone)]
pub(crate) struct ColumnIndex {
    bins: Vec<Vec<u32>>,
}

impl ColumnIndex {
    /// Indexes the policies whose box (from `boxes`) holds `speed`.
    pub(crate) fn new(
        grid: &Grid,
        policies: &[Policy],
        speed: Real,
        boxes: impl Fn(&Policy) -> Option<hop_regions::Aabb>,
    ) -> Self {
        let mut bins = vec![Vec::new(); grid.columns];
        let last = grid.columns as Real - 1.0;
        for (i, p) in policies.iter().enumerate() {
            let Some(b) = boxes(p) else { continue };
            if !b.yd.contains(speed) || b.z.hi < grid.z0 {
                continue;
            }
            let c0 = ((b.y.lo - grid.y0) / grid.dy).floor().max(0.0);
            let c1 = ((b.y.hi - grid.y0) / grid.dy).floor().min(last);
            if c0.is_nan() || c1.is_nan() || c0 > c1 {
                continue;
            }
            for bin in &mut bins[c0 as usize..=c1 as usize] {
                bin.push(i as u32);
            }
        }
        Self { bins }
    }

    /// Candidate policy indices for `column`.
    #[inline]
    pub(crate) fn candidates(&self, column: usize) -> &[u32] {
        self.bins.get(column).map_or(&[], Vec::as_slice)
    }
}

/// The union of the domains of `policies` at `speed`, on `grid` (the paper's `D_g` cross
/// section).
pub fn domain_union_raster(model: &Model, policies: &[Policy], grid: &Grid, speed: Real) -> Raster {
    let index = ColumnIndex::new(grid, policies, speed, Policy::domain_box);
    rasterize_cells(grid, |c, r| {
        in_domain_union(model, policies, &index, grid, c, r, speed)
    })
}

/// `G_g = D_g ∩ (∪ G_f)` at `speed` on `grid`: the feasible goals of `policies` that also lie in
/// the union of their domains.
pub fn goal_union_raster(model: &Model, policies: &[Policy], grid: &Grid, speed: Real) -> Raster {
    union_rasters(model, policies, grid, speed).1
}

/// Both `D_g` and `G_g = D_g ∩ (∪ G_f)` at `speed` on `grid`, sharing the domain tests.
pub fn union_rasters(
    model: &Model,
    policies: &[Policy],
    grid: &Grid,
    speed: Real,
) -> (Raster, Raster) {
    let domains = ColumnIndex::new(grid, policies, speed, Policy::domain_box);
    let goals = ColumnIndex::new(grid, policies, speed, Policy::goal_box);
    let mut mask = vec![false; grid.columns * grid.rows];
    let domain = rasterize_cells(grid, |c, r| {
        let inside = in_domain_union(model, policies, &domains, grid, c, r, speed);
        mask[r * grid.columns + c] = inside;
        inside
    });
    let goal = rasterize_cells(grid, |c, r| {
        if !mask[r * grid.columns + c] {
            return false;
        }
        let (y, z) = grid.centre(c, r);
        goals
            .candidates(c)
            .iter()
            .filter_map(|&i| policies.get(i as usize))
            .any(|p| {
                p.goal_box().is_some_and(|b| b.z.contains(z))
                    && p.goal_contains(model, &Apex::new(y, z, speed))
            })
    });
    (domain, goal)
}

fn in_domain_union(
    model: &Model,
    policies: &[Policy],
    index: &ColumnIndex,
    grid: &Grid,
    column: usize,
    row: usize,
    speed: Real,
) -> bool {
    let (y, z) = grid.centre(column, row);
    index
        .candidates(column)
        .iter()
        .filter_map(|&i| policies.get(i as usize))
        .any(|p| {
            p.domain_box().is_some_and(|b| b.z.contains(z))
                && p.domain_contains(model, &Apex::new(y, z, speed))
        })
}
