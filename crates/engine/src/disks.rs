//! Delayed states of the disks.

use edisks_geometry::{Field, Vec2};

/// No disk (end of a cell list, no partner).
pub(crate) const NONE: u32 = u32::MAX;

/// The hot part of a disk: it was at `r` with velocity `v` at local time
/// `t`; `next` links it into its cell's list; `best` is its kept pair. One
/// 64-byte record aligned to a cache line, so a prediction touches one line
/// per candidate and the disks of an event one line each (48-byte records
/// straddled two lines every other disk, and `best` lay in a third).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct Disk {
    pub r: Vec2,
    pub v: Vec2,
    pub t: f64,
    pub next: u32,
    pub cell: u32,
    pub best: BestPair,
}

impl Disk {
    /// Position and velocity at local time `at`.
    #[inline(always)]
    pub fn at<F: Field>(&self, field: &F, at: f64) -> (Vec2, Vec2) {
        let dt = at - self.t;
        (
            field.position(self.r, self.v, dt),
            field.velocity(self.v, dt),
        )
    }
}

/// The earliest pair contact a disk found in its last full prediction, kept
/// so that a cell crossing only needs to look at the newly adjacent cells.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BestPair {
    pub time: f64,
    pub partner: u32,
    pub stamp: u32,
}

impl BestPair {
    pub const NONE: BestPair = BestPair {
        time: f64::INFINITY,
        partner: NONE,
        stamp: 0,
    };
}

/// Every disk's state, and the cold per-disk data.
#[derive(Clone, Debug, Default)]
pub(crate) struct Disks {
    pub d: Vec<Disk>,
    /// Periodic images crossed in x.
    pub image: Vec<i64>,
    /// Previous disk in the cell list.
    pub prev: Vec<u32>,
}

impl Disks {
    /// The disks of a checkpoint, unlinked (their cells as stored).
    pub fn from_states(states: &[crate::DiskState]) -> Self {
        Disks {
            d: states
                .iter()
                .map(|s| Disk {
                    r: Vec2::new(s.r[0], s.r[1]),
                    v: Vec2::new(s.v[0], s.v[1]),
                    t: s.t,
                    next: NONE,
                    cell: s.cell,
                    best: BestPair::NONE,
                })
                .collect(),
            image: states.iter().map(|s| s.image).collect(),
            prev: vec![NONE; states.len()],
        }
    }

    pub fn new(r: &[Vec2], v: &[Vec2], t: &[f64], image: Vec<i64>, cell: &[u32]) -> Self {
        let n = r.len();
        Disks {
            d: (0..n)
                .map(|i| Disk {
                    r: r[i],
                    v: v[i],
                    t: t[i],
                    next: NONE,
                    cell: cell[i],
                    best: BestPair::NONE,
                })
                .collect(),
            image,
            prev: vec![NONE; n],
        }
    }

    pub fn len(&self) -> usize {
        self.d.len()
    }

    /// Position and velocity of disk `i` at local time `at`.
    #[inline(always)]
    pub fn at<F: Field>(&self, field: &F, i: usize, at: f64) -> (Vec2, Vec2) {
        self.d[i].at(field, at)
    }

    /// Moves disk `i`'s delayed state to local time `at`.
    #[inline(always)]
    pub fn advance<F: Field>(&mut self, field: &F, i: usize, at: f64) -> (Vec2, Vec2) {
        let d = &mut self.d[i];
        let (r, v) = d.at(field, at);
        d.r = r;
        d.v = v;
        d.t = at;
        (r, v)
    }

    /// Links disk `i` at the head of `cell`'s list.
    pub fn link(&mut self, head: &mut u32, i: u32, cell: u32) {
        let h = *head;
        let iu = i as usize;
        self.d[iu].next = h;
        self.d[iu].cell = cell;
        self.prev[iu] = NONE;
        if h != NONE {
            self.prev[h as usize] = i;
        }
        *head = i;
    }

    /// Unlinks disk `i` from the list whose head is `head`.
    pub fn unlink(&mut self, head: &mut u32, i: u32) {
        let iu = i as usize;
        let (p, n) = (self.prev[iu], self.d[iu].next);
        if p == NONE {
            *head = n;
        } else {
            self.d[p as usize].next = n;
        }
        if n != NONE {
            self.prev[n as usize] = p;
        }
    }
}
