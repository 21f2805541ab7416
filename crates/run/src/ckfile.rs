//! The binary checkpoint file: framing, fixed-width disk records and a
//! streaming checksum. Only bytes here; what the JSON header means is
//! run_file's business.
//!
//! Layout, every integer little-endian:
//!
//! | bytes   | what |
//! |---------|------|
//! | 8       | magic `EDISKSCK` |
//! | 4       | [`VERSION`] (u32) |
//! | 4 + t   | tag length (u32), tag (UTF-8, e.g. `edisks-run-checkpoint`) |
//! | 8 + h   | header length (u64), header (UTF-8 JSON) |
//! | 8 + 52n | disk count n (u64), n records: r.x r.y v.x v.y t (f64 bits), image (i64), cell (u32) |
//! | 8 + 8m  | last-collision count m (u64; `u64::MAX`: none), m times (f64 bits) |
//! | 8       | FNV-1a 64 of every byte before it |
//!
//! Floats are stored as their bits, so a state reads back bit for bit. The
//! writer streams through the checksum into any `Write` (a `BufWriter` on
//! the file): nothing of the size of the disks is built in memory. The
//! reader checks every length against the file's size before allocating,
//! and refuses a file whose checksum differs: with FNV-1a every single
//! changed byte changes the checksum (each step is a bijection of the
//! state), so no one-byte corruption passes.

use std::io::{self, Read, Write};

use edisks_engine::DiskState;

use crate::checksum::Fnv1a64;

/// The first bytes of every binary checkpoint.
pub const MAGIC: &[u8; 8] = b"EDISKSCK";
/// Version of the layout above.
pub const VERSION: u32 = 1;
/// Bytes per disk record.
pub const DISK_BYTES: usize = 52;
/// The last-collision count of a file without last-collision times.
const NO_TIMES: u64 = u64::MAX;
/// Records encoded per write or read call: large enough that the call
/// overhead vanishes, small enough to stay in cache.
const BATCH: usize = 1024;

/// Why a file was refused.
#[derive(Debug, thiserror::Error)]
pub enum FormatError {
    /// The file does not start with [`MAGIC`].
    #[error("not a binary edisks checkpoint (no EDISKSCK magic)")]
    NotThisFormat,
    /// Written by another version of the layout.
    #[error("format version {0} is not supported (this program reads version {VERSION})")]
    Version(u32),
    /// A length does not fit the file: cut short or damaged.
    #[error("corrupt or truncated ({0})")]
    Truncated(String),
    /// The bytes are not the ones written.
    #[error(
        "checksum mismatch (stored fnv1a64:{stored:016x}, computed fnv1a64:{computed:016x}): the file is corrupt"
    )]
    Checksum {
        /// The checksum in the file.
        stored: u64,
        /// The checksum of the bytes read.
        computed: u64,
    },
    /// Reading failed.
    #[error("{0}")]
    Io(#[from] io::Error),
}

/// What a file holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Contents {
    /// The tag (what kind of file this is).
    pub tag: String,
    /// The header's bytes (JSON to the caller).
    pub header: Vec<u8>,
    /// The disks.
    pub disks: Vec<DiskState>,
    /// Each disk's last-collision time, when the file has them.
    pub last_collision: Option<Vec<f64>>,
}

/// A writer that checksums what passes through it.
struct Hashing<W> {
    inner: W,
    hash: Fnv1a64,
}

impl<W: Write> Hashing<W> {
    fn put(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.hash.update(bytes);
        self.inner.write_all(bytes)
    }
}

/// Streams a file of `tag`, `header`, `disks` and `last_collision` into
/// `out` (which should be buffered), and flushes it.
pub fn write<W: Write>(
    out: W,
    tag: &str,
    header: &[u8],
    disks: &[DiskState],
    last_collision: Option<&[f64]>,
) -> io::Result<()> {
    let mut w = Hashing {
        inner: out,
        hash: Fnv1a64::new(),
    };
    w.put(MAGIC)?;
    w.put(&VERSION.to_le_bytes())?;
    let tag_len = u32::try_from(tag.len()).map_err(io::Error::other)?;
    w.put(&tag_len.to_le_bytes())?;
    w.put(tag.as_bytes())?;
    w.put(&(header.len() as u64).to_le_bytes())?;
    w.put(header)?;
    w.put(&(disks.len() as u64).to_le_bytes())?;
    let mut buf = Vec::with_capacity(BATCH * DISK_BYTES);
    for batch in disks.chunks(BATCH) {
        buf.clear();
        for d in batch {
            for x in [d.r[0], d.r[1], d.v[0], d.v[1], d.t] {
                buf.extend_from_slice(&x.to_bits().to_le_bytes());
            }
            buf.extend_from_slice(&d.image.to_le_bytes());
            buf.extend_from_slice(&d.cell.to_le_bytes());
        }
        w.put(&buf)?;
    }
    match last_collision {
        None => w.put(&NO_TIMES.to_le_bytes())?,
        Some(times) => {
            w.put(&(times.len() as u64).to_le_bytes())?;
            for batch in times.chunks(BATCH) {
                buf.clear();
                for t in batch {
                    buf.extend_from_slice(&t.to_bits().to_le_bytes());
                }
                w.put(&buf)?;
            }
        }
    }
    let sum = w.hash.finish();
    w.inner.write_all(&sum.to_le_bytes())?;
    w.inner.flush()
}

/// A reader that checksums what it reads and counts what is left.
struct Reading<R> {
    inner: R,
    hash: Fnv1a64,
    left: u64,
}

impl<R: Read> Reading<R> {
    /// Reads exactly `buf.len()` bytes into `buf`, or says what was cut.
    fn take(&mut self, buf: &mut [u8], what: &str) -> Result<(), FormatError> {
        self.room(buf.len() as u64, what)?;
        self.inner.read_exact(buf).map_err(|e| {
            if e.kind() == io::ErrorKind::UnexpectedEof {
                FormatError::Truncated(format!("the file ends inside the {what}"))
            } else {
                FormatError::Io(e)
            }
        })?;
        self.hash.update(buf);
        self.left -= buf.len() as u64;
        Ok(())
    }

    /// Refuses before allocating when `bytes` more would pass the end.
    fn room(&self, bytes: u64, what: &str) -> Result<(), FormatError> {
        if bytes > self.left {
            return Err(FormatError::Truncated(format!(
                "{what}: {bytes} bytes needed, {} left in the file",
                self.left
            )));
        }
        Ok(())
    }

    fn u32(&mut self, what: &str) -> Result<u32, FormatError> {
        let mut b = [0; 4];
        self.take(&mut b, what)?;
        Ok(u32::from_le_bytes(b))
    }

    fn u64(&mut self, what: &str) -> Result<u64, FormatError> {
        let mut b = [0; 8];
        self.take(&mut b, what)?;
        Ok(u64::from_le_bytes(b))
    }

    /// `count` items of `size` bytes, checked against what is left.
    fn bytes_for(&self, count: u64, size: usize, what: &str) -> Result<usize, FormatError> {
        let bytes = count
            .checked_mul(size as u64)
            .ok_or_else(|| FormatError::Truncated(format!("{count} {what} cannot fit a file")))?;
        self.room(bytes, what)?;
        usize::try_from(bytes).map_err(|_| FormatError::Truncated(format!("{count} {what}")))
    }
}

/// Reads and verifies a file of `len` bytes from `input`.
pub fn read<R: Read>(input: R, len: u64) -> Result<Contents, FormatError> {
    let mut r = Reading {
        inner: input,
        hash: Fnv1a64::new(),
        left: len,
    };
    let mut magic = [0; 8];
    if len < MAGIC.len() as u64 {
        return Err(FormatError::NotThisFormat);
    }
    r.take(&mut magic, "magic")?;
    if &magic != MAGIC {
        return Err(FormatError::NotThisFormat);
    }
    let version = r.u32("version")?;
    if version != VERSION {
        return Err(FormatError::Version(version));
    }
    let tag_len = r.u32("tag length")?;
    let mut tag = vec![0; r.bytes_for(u64::from(tag_len), 1, "tag")?];
    r.take(&mut tag, "tag")?;
    let header_len = r.u64("header length")?;
    let mut header = vec![0; r.bytes_for(header_len, 1, "header")?];
    r.take(&mut header, "header")?;
    let n = r.u64("disk count")?;
    // The count, the trailer and the checksum must fit after the disks too.
    let disk_bytes = r.bytes_for(n, DISK_BYTES, "disk records")?;
    r.room(disk_bytes as u64 + 16, "disk records and what follows")?;
    let mut disks = Vec::with_capacity(n as usize);
    let mut buf = vec![0; BATCH * DISK_BYTES];
    let mut left = n as usize;
    while left > 0 {
        let k = left.min(BATCH);
        let chunk = &mut buf[..k * DISK_BYTES];
        r.take(chunk, "disk records")?;
        disks.extend(chunk.chunks_exact(DISK_BYTES).map(disk_of));
        left -= k;
    }
    let m = r.u64("last-collision count")?;
    let last_collision = if m == NO_TIMES {
        None
    } else {
        let bytes = r.bytes_for(m, 8, "last-collision times")?;
        let mut times = Vec::with_capacity(m as usize);
        let mut done = 0;
        while done < bytes {
            let k = (bytes - done).min(BATCH * 8);
            let chunk = &mut buf[..k];
            r.take(chunk, "last-collision times")?;
            times.extend(chunk.chunks_exact(8).map(|b| f64::from_bits(le_u64(b))));
            done += k;
        }
        Some(times)
    };
    let computed = r.hash.finish();
    let mut b = [0; 8];
    r.take(&mut b, "checksum")?;
    let stored = u64::from_le_bytes(b);
    if r.left != 0 {
        return Err(FormatError::Truncated(format!(
            "{} bytes after the checksum",
            r.left
        )));
    }
    if stored != computed {
        return Err(FormatError::Checksum { stored, computed });
    }
    let tag = String::from_utf8(tag)
        .map_err(|_| FormatError::Truncated("the tag is not UTF-8".into()))?;
    Ok(Contents {
        tag,
        header,
        disks,
        last_collision,
    })
}

fn le_u64(b: &[u8]) -> u64 {
    let mut a = [0; 8];
    a.copy_from_slice(&b[..8]);
    u64::from_le_bytes(a)
}

fn disk_of(b: &[u8]) -> DiskState {
    let f = |i: usize| f64::from_bits(le_u64(&b[8 * i..]));
    let mut cell = [0; 4];
    cell.copy_from_slice(&b[48..52]);
    DiskState {
        r: [f(0), f(1)],
        v: [f(2), f(3)],
        t: f(4),
        image: le_u64(&b[40..]) as i64,
        cell: u32::from_le_bytes(cell),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn disk(i: u32) -> DiskState {
        let x = f64::from(i);
        DiskState {
            r: [0.1 * x, 1.0 / (x + 3.0)],
            v: [-x, f64::MIN_POSITIVE],
            t: -0.0,
            image: -(i64::from(i)) - 7,
            cell: u32::MAX - i,
        }
    }

    fn encoded(c: &Contents) -> Vec<u8> {
        let mut out = Vec::new();
        write(
            &mut out,
            &c.tag,
            &c.header,
            &c.disks,
            c.last_collision.as_deref(),
        )
        .unwrap();
        out
    }

    fn sample(n: u32, times: bool) -> Contents {
        Contents {
            tag: "edisks-run-checkpoint".into(),
            header: br#"{"phase":"relax"}"#.to_vec(),
            disks: (0..n).map(disk).collect(),
            last_collision: times.then(|| (0..n).map(|i| -1e300 + f64::from(i)).collect()),
        }
    }

    fn decode(bytes: &[u8]) -> Result<Contents, FormatError> {
        read(bytes, bytes.len() as u64)
    }

    #[test]
    fn the_layout_is_the_documented_one() {
        let c = sample(3, false);
        let bytes = encoded(&c);
        let t = c.tag.len();
        let h = c.header.len();
        assert_eq!(bytes.len(), 8 + 4 + 4 + t + 8 + h + 8 + 52 * 3 + 8 + 8);
        assert_eq!(&bytes[..8], b"EDISKSCK");
        assert_eq!(bytes[8..12], 1u32.to_le_bytes());
        let disks_at = 16 + t + 8 + h + 8;
        assert_eq!(
            bytes[disks_at..disks_at + 8],
            c.disks[0].r[0].to_bits().to_le_bytes()
        );
        let end = bytes.len() - 8;
        assert_eq!(bytes[end - 8..end], u64::MAX.to_le_bytes());
        assert_eq!(
            bytes[end..],
            crate::checksum::fnv1a64(&bytes[..end]).to_le_bytes()
        );
    }

    #[test]
    fn refusals_name_what_is_wrong() {
        let bytes = encoded(&sample(5, true));
        let e = decode(&bytes[..bytes.len() - 30]).unwrap_err();
        assert!(matches!(e, FormatError::Truncated(_)), "{e}");
        assert!(e.to_string().contains("corrupt or truncated"), "{e}");
        let e = decode(b"{\"format\": 1}").unwrap_err();
        assert!(matches!(e, FormatError::NotThisFormat), "{e}");
        let mut v2 = bytes.clone();
        v2[8] = 2;
        assert!(matches!(decode(&v2).unwrap_err(), FormatError::Version(2)));
        let mut flipped = bytes.clone();
        let at = bytes.len() - 20;
        flipped[at] ^= 1;
        let e = decode(&flipped).unwrap_err();
        assert!(matches!(e, FormatError::Checksum { .. }), "{e}");
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(matches!(
            decode(&longer).unwrap_err(),
            FormatError::Truncated(_)
        ));
    }

    #[test]
    fn a_huge_count_is_refused_before_allocating() {
        let c = sample(1, false);
        let mut bytes = encoded(&c);
        let at = 16 + c.tag.len() + 8 + c.header.len();
        bytes[at..at + 8].copy_from_slice(&(u64::MAX / 2).to_le_bytes());
        assert!(matches!(
            decode(&bytes).unwrap_err(),
            FormatError::Truncated(_)
        ));
    }

    #[test]
    fn batches_are_seamless() {
        // Around the batch size, where a record could be cut in two.
        for n in [0, 1, BATCH as u32 - 1, BATCH as u32, BATCH as u32 + 1, 2500] {
            let c = sample(n, n % 2 == 0);
            assert_eq!(decode(&encoded(&c)).unwrap(), c, "n = {n}");
        }
    }

    fn any_f64() -> impl Strategy<Value = f64> {
        any::<u64>().prop_map(f64::from_bits)
    }

    prop_compose! {
        fn any_disk()(r in [any_f64(), any_f64()], v in [any_f64(), any_f64()],
                      t in any_f64(), image in any::<i64>(), cell in any::<u32>()) -> DiskState {
            DiskState { r, v, t, image, cell }
        }
    }

    prop_compose! {
        fn any_contents()(tag in "[a-z-]{0,24}", header in proptest::collection::vec(any::<u8>(), 0..64),
                          disks in proptest::collection::vec(any_disk(), 0..40),
                          times in proptest::option::of(proptest::collection::vec(any_f64(), 0..40)))
                          -> Contents {
            Contents { tag, header, disks, last_collision: times }
        }
    }

    /// Bit patterns compared, NaNs included.
    fn same(a: &Contents, b: &Contents) -> bool {
        let bits = |d: &DiskState| {
            (
                d.r.map(f64::to_bits),
                d.v.map(f64::to_bits),
                d.t.to_bits(),
                d.image,
                d.cell,
            )
        };
        a.tag == b.tag
            && a.header == b.header
            && a.disks.iter().map(bits).eq(b.disks.iter().map(bits))
            && a.last_collision
                .as_ref()
                .map(|t| t.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                == b.last_collision
                    .as_ref()
                    .map(|t| t.iter().map(|x| x.to_bits()).collect())
    }

    proptest! {
        #[test]
        fn round_trips_bit_for_bit(c in any_contents()) {
            let back = decode(&encoded(&c)).unwrap();
            prop_assert!(same(&back, &c));
        }

        #[test]
        fn any_flipped_byte_is_refused(c in any_contents(), at in any::<prop::sample::Index>(),
                                       mask in 1u8..=255) {
            let mut bytes = encoded(&c);
            let i = at.index(bytes.len());
            bytes[i] ^= mask;
            prop_assert!(decode(&bytes).is_err(), "byte {} ^ {:#x} passed", i, mask);
        }

        #[test]
        fn any_cut_is_refused(c in any_contents(), at in any::<prop::sample::Index>()) {
            let bytes = encoded(&c);
            let cut = at.index(bytes.len());
            prop_assert!(decode(&bytes[..cut]).is_err());
        }
    }
}
