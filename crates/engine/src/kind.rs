//! What a scheduled event is.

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
