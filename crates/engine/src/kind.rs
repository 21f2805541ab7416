//! What a scheduled event is.

use edisks_geometry::CellEdges;

/// The kind of a scheduled event (one byte in the queue).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum Kind {
    /// Disk-disk collision with the event's partner.
    Collision,
    /// The disk touches the floor.
    Floor,
    /// The disk touches the lid.
    Lid,
    /// Leaves its cell through the left edge.
    CrossLeft,
    /// Through the right edge.
    CrossRight,
    /// Through the lower edge.
    CrossDown,
    /// Through the upper edge.
    CrossUp,
}

/// The edges of a cell named as the crossing events through them, so that
/// geometry's cell-exit kernel hands back the event kind itself.
impl CellEdges for Kind {
    const LEFT: Kind = Kind::CrossLeft;
    const RIGHT: Kind = Kind::CrossRight;
    const DOWN: Kind = Kind::CrossDown;
    const UP: Kind = Kind::CrossUp;
    /// Comes only with an infinite time, which is never scheduled.
    const NEVER: Kind = Kind::CrossRight;
}
