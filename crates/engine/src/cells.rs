//! The cell grid: square-ish cells not smaller than a diameter, periodic in
//! x (and in y for a periodic box), with intrusive doubly linked lists.
//!
//! A column's bottom row extends down to -infinity and its top row up to
//! +infinity, so no disk ever leaves the grid however high it flies: disks
//! above the grid share the top row's tall cells and still see every disk
//! they could touch.

use edisks_geometry::Vec2;

use crate::disks::NONE;

/// A neighbour cell of a disk's cell, with the image shift to apply to the
/// positions of the disks in it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Neighbour {
    pub cell: u32,
    pub shift: Vec2,
}

/// The cells of the stencils of two disks in interior cells `ca` and
/// `cb = ca + dx + dy nx` (|dx|, |dy| <= 1), as wrapping offsets: those
/// both stencils hold (from `ca`), and those only one holds (from `ca`,
/// from `cb`).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PairStencil {
    pub shared: [u32; 9],
    pub n_shared: usize,
    pub only_a: [u32; 5],
    pub n_a: usize,
    pub only_b: [u32; 5],
    pub n_b: usize,
}

#[derive(Clone, Debug)]
pub(crate) struct Grid {
    pub nx: u32,
    pub ny: u32,
    pub wx: f64,
    pub wy: f64,
    pub width: f64,
    /// Periodic height (periodic box) or None (column).
    pub periodic_height: Option<f64>,
    head: Vec<u32>,
}

impl Grid {
    /// A grid for a box of `width` and either a periodic `height` or a
    /// column whose grid spans `[0, grid_height)` (top row extended to
    /// infinity). Cells are at least `cell_min` wide.
    pub fn new(width: f64, periodic_height: Option<f64>, grid_height: f64, cell_min: f64) -> Self {
        let nx = ((width / cell_min).floor() as u32).max(1);
        let wx = width / nx as f64;
        let (ny, wy) = match periodic_height {
            Some(h) => {
                let ny = ((h / cell_min).floor() as u32).max(1);
                (ny, h / ny as f64)
            }
            None => {
                let ny = ((grid_height / wx).ceil() as u32).max(1);
                (ny, wx)
            }
        };
        Grid {
            nx,
            ny,
            wx,
            wy,
            width,
            periodic_height,
            head: vec![NONE; (nx * ny) as usize],
        }
    }

    /// The cell holding a centre at `r` (x in [0, width) up to round-off).
    pub fn cell_of(&self, r: Vec2) -> u32 {
        let cx = ((r.x / self.wx).floor() as i64).clamp(0, self.nx as i64 - 1) as u32;
        let cy = ((r.y / self.wy).floor() as i64).clamp(0, self.ny as i64 - 1) as u32;
        cy * self.nx + cx
    }

    /// Column and row of a cell (one division, done once per prediction).
    #[inline(always)]
    pub fn coords(&self, cell: u32) -> (u32, u32) {
        let cy = cell / self.nx;
        (cell - cy * self.nx, cy)
    }

    /// True if the 3 x 3 stencil of (cx, cy) needs no image shift and no
    /// clipping: its cells are the runs `cell - nx - 1 ..= cell - nx + 1`,
    /// `cell - 1 ..= cell + 1` and `cell + nx - 1 ..= cell + nx + 1`.
    #[inline(always)]
    pub fn interior(&self, cx: u32, cy: u32) -> bool {
        cx >= 1 && cx + 1 < self.nx && cy >= 1 && cy + 1 < self.ny
    }

    /// Lower-left and upper-right corners of cell (cx, cy); a column's
    /// bottom and top rows are unbounded below and above.
    #[inline(always)]
    pub fn bounds_xy(&self, cx: u32, cy: u32) -> (Vec2, Vec2) {
        let lo_x = cx as f64 * self.wx;
        let hi_x = if cx + 1 == self.nx {
            self.width
        } else {
            (cx + 1) as f64 * self.wx
        };
        let mut lo_y = cy as f64 * self.wy;
        let mut hi_y = match self.periodic_height {
            Some(h) if cy + 1 == self.ny => h,
            _ => (cy + 1) as f64 * self.wy,
        };
        if self.periodic_height.is_none() {
            if cy == 0 {
                lo_y = f64::NEG_INFINITY;
            }
            if cy + 1 == self.ny {
                hi_y = f64::INFINITY;
            }
        }
        (Vec2::new(lo_x, lo_y), Vec2::new(hi_x, hi_y))
    }

    /// The pair stencils, indexed by `3 (dx + 1) + (dy + 1)`.
    pub fn pair_stencils(&self) -> [PairStencil; 9] {
        let nx = i64::from(self.nx);
        let off = |ox: i64, oy: i64| (ox + oy * nx) as u32;
        let mut out = [PairStencil::default(); 9];
        for dx in -1..=1_i64 {
            for dy in -1..=1_i64 {
                let p = &mut out[(3 * (dx + 1) + (dy + 1)) as usize];
                for oy in -1..=1_i64 {
                    for ox in -1..=1_i64 {
                        // (ox, oy) from a; (ox - dx, oy - dy) from b.
                        if (ox - dx).abs() <= 1 && (oy - dy).abs() <= 1 {
                            p.shared[p.n_shared] = off(ox, oy);
                            p.n_shared += 1;
                        } else {
                            p.only_a[p.n_a] = off(ox, oy);
                            p.n_a += 1;
                        }
                        // (ox, oy) from b; (ox + dx, oy + dy) from a.
                        if (ox + dx).abs() > 1 || (oy + dy).abs() > 1 {
                            p.only_b[p.n_b] = off(ox, oy);
                            p.n_b += 1;
                        }
                    }
                }
            }
        }
        out
    }

    /// The head of a cell's list.
    #[inline(always)]
    pub fn head(&self, cell: u32) -> u32 {
        self.head[cell as usize]
    }

    /// Every cell's head, by cell index.
    #[inline(always)]
    pub fn heads(&self) -> &[u32] {
        &self.head
    }

    /// The head of a cell's list, to relink it.
    pub fn head_mut(&mut self, cell: u32) -> &mut u32 {
        &mut self.head[cell as usize]
    }

    /// Cell index from column and row.
    #[inline(always)]
    pub fn index(&self, cx: u32, cy: u32) -> u32 {
        cy * self.nx + cx
    }

    /// The (up to) nine cells around `cell`, with the image shift of each.
    /// Fewer at a column's bottom and top rows.
    #[inline]
    pub fn neighbours(&self, cell: u32, out: &mut [Neighbour; 9]) -> usize {
        let nx = self.nx;
        let (cx, cy) = self.coords(cell);
        if self.interior(cx, cy) {
            // Interior: no images, no clipping.
            let mut k = 0;
            for base in [cell - nx, cell, cell + nx] {
                for c in [base - 1, base, base + 1] {
                    out[k] = Neighbour {
                        cell: c,
                        shift: Vec2::zeros(),
                    };
                    k += 1;
                }
            }
            return 9;
        }
        self.stencil_xy(cx, cy, -1, 1, -1, 1, out)
    }

    /// The full 3 x 3 stencil of (cx, cy) with image shifts (the general path).
    #[inline]
    pub fn full_stencil(&self, cx: u32, cy: u32, out: &mut [Neighbour; 9]) -> usize {
        self.stencil_xy(cx, cy, -1, 1, -1, 1, out)
    }

    /// The three cells that become adjacent when a disk enters `cell`
    /// moving in direction (dx, dy) (one of them zero): the far column or row
    /// of the new 3 x 3 stencil. Their (cell, image) pairs are never in the
    /// old stencil, whatever the grid size.
    #[inline]
    pub fn leading_edge(
        &self,
        cx: u32,
        cy: u32,
        dx: i64,
        dy: i64,
        out: &mut [Neighbour; 9],
    ) -> usize {
        if dx != 0 {
            self.stencil_xy(cx, cy, dx, dx, -1, 1, out)
        } else {
            self.stencil_xy(cx, cy, -1, 1, dy, dy, out)
        }
    }

    /// Cells at column offsets `x0..=x1` and row offsets `y0..=y1` of
    /// (cx, cy), with image shifts, in a fixed order.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn stencil_xy(
        &self,
        cx: u32,
        cy: u32,
        x0: i64,
        x1: i64,
        y0: i64,
        y1: i64,
        out: &mut [Neighbour; 9],
    ) -> usize {
        let (cx, cy) = (cx as i64, cy as i64);
        let (nx, ny) = (self.nx as i64, self.ny as i64);
        let mut k = 0;
        for dy in y0..=y1 {
            let mut y = cy + dy;
            let mut sy = 0.0;
            match self.periodic_height {
                Some(h) => {
                    // With fewer than 3 rows a row is visited again with another
                    // image shift: that is right, it holds other images.
                    if y < 0 {
                        y += ny;
                        sy = -h;
                    } else if y >= ny {
                        y -= ny;
                        sy = h;
                    }
                }
                None => {
                    if y < 0 || y >= ny {
                        continue;
                    }
                }
            }
            for dx in x0..=x1 {
                let mut x = cx + dx;
                let mut sx = 0.0;
                if x < 0 {
                    x += nx;
                    sx = -self.width;
                } else if x >= nx {
                    x -= nx;
                    sx = self.width;
                }
                out[k] = Neighbour {
                    cell: (y * nx + x) as u32,
                    shift: Vec2::new(sx, sy),
                };
                k += 1;
            }
        }
        k
    }
}
