//! Configurations in: a frame of an extended XYZ file (edisks' own, ASE's,
//! OVITO's, or plain XYZ) as the disks to start from.
//!
//! Read: `pos` (2 or 3 columns; z is ignored), velocities if a `velo`,
//! `vel`, `velocities` or `momenta` column is there (edisks' disks have
//! mass 1: momenta are read as velocities), and the cell's first vector
//! from `Lattice`. A plain XYZ file (no `Properties`) is `species pos`.
//! Every malformed line is refused with its line number.

use edisks_engine::Configuration;
use edisks_geometry::Vec2;

use crate::error::{Result, input};

/// A configuration and the cell the file gave it.
#[derive(Clone, Debug, PartialEq)]
pub struct XyzFrame {
    /// The disks.
    pub configuration: Configuration,
    /// The cell's length along x (`Lattice`'s first vector), if given.
    pub cell_x: Option<f64>,
    /// The 1-based line of the frame's count line.
    pub line: usize,
    /// The header's `Time=`, if given.
    pub time: Option<f64>,
}

/// Frame `frame` of `text` (0 the first, -1 the last, -2 the one before);
/// `label` names the file in messages.
pub fn read_xyz_frame(text: &str, label: &str, frame: i64) -> Result<XyzFrame> {
    let lines: Vec<&str> = text.lines().collect();
    let starts = frame_starts(&lines, label)?;
    let count = starts.len() as i64;
    let k = if frame < 0 { count + frame } else { frame };
    if !(0..count).contains(&k) {
        return Err(input(format!(
            "{label}: start.frame = {frame}, but the file has {count} frame(s)"
        )));
    }
    parse_frame(&lines, starts[k as usize], label)
}

/// Every frame of `text`, in order (a trajectory).
pub fn read_xyz_frames(text: &str, label: &str) -> Result<Vec<XyzFrame>> {
    let lines: Vec<&str> = text.lines().collect();
    frame_starts(&lines, label)?
        .into_iter()
        .map(|s| parse_frame(&lines, s, label))
        .collect()
}

/// The 0-based line index of each frame's count line.
fn frame_starts(lines: &[&str], label: &str) -> Result<Vec<usize>> {
    let mut starts = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].trim().is_empty() && lines[i..].iter().all(|l| l.trim().is_empty()) {
            break;
        }
        let n = count_at(lines, i, label)?;
        if i + 2 + n > lines.len() {
            return Err(input(format!(
                "{label}:{}: the frame announces {n} disks, the file ends after {}",
                i + 1,
                lines.len() - (i + 2).min(lines.len())
            )));
        }
        starts.push(i);
        i += n + 2;
    }
    if starts.is_empty() {
        return Err(input(format!("{label}: no frame in the file")));
    }
    Ok(starts)
}

fn count_at(lines: &[&str], i: usize, label: &str) -> Result<usize> {
    lines[i].trim().parse().map_err(|_| {
        input(format!(
            "{label}:{}: expected the number of disks of a frame, found {:?}",
            i + 1,
            lines[i].trim()
        ))
    })
}

fn parse_frame(lines: &[&str], start: usize, label: &str) -> Result<XyzFrame> {
    let n = count_at(lines, start, label)?;
    let at = |k: usize| format!("{label}:{}", k + 1);
    let header = comment_pairs(lines[start + 1]);
    let properties = header
        .iter()
        .find(|(k, _)| k.eq_ignore_ascii_case("properties"))
        .map_or("species:S:1:pos:R:3", |(_, v)| v.as_str());
    let columns = columns(properties).ok_or_else(|| {
        input(format!(
            "{}: Properties={properties:?} is not name:type:count triples",
            at(start + 1)
        ))
    })?;
    let find = |names: &[&str]| {
        columns
            .iter()
            .find(|c| names.iter().any(|n| c.name.eq_ignore_ascii_case(n)))
    };
    let pos = find(&["pos"])
        .filter(|c| c.count >= 2)
        .ok_or_else(|| input(format!("{}: no pos column in Properties", at(start + 1))))?;
    let vel = find(&["velo", "vel", "velocities", "momenta"]).filter(|c| c.count >= 2);
    let width: usize = columns.iter().map(|c| c.count).sum();
    let mut r = Vec::with_capacity(n);
    let mut v = Vec::with_capacity(if vel.is_some() { n } else { 0 });
    for (k, line) in lines.iter().enumerate().skip(start + 2).take(n) {
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() != width {
            return Err(input(format!(
                "{}: {} columns, Properties says {width}",
                at(k),
                fields.len()
            )));
        }
        let num = |c: usize| {
            fields[c].parse::<f64>().map_err(|_| {
                input(format!(
                    "{}: column {}: {:?} is not a number",
                    at(k),
                    c + 1,
                    fields[c]
                ))
            })
        };
        r.push(Vec2::new(num(pos.first)?, num(pos.first + 1)?));
        if let Some(c) = vel {
            v.push(Vec2::new(num(c.first)?, num(c.first + 1)?));
        }
    }
    let cell_x = header
        .iter()
        .find(|(k, _)| k.eq_ignore_ascii_case("lattice"))
        .and_then(|(_, l)| l.split_whitespace().next()?.parse().ok());
    let time = header
        .iter()
        .find(|(k, _)| k.eq_ignore_ascii_case("time"))
        .and_then(|(_, t)| t.parse().ok());
    Ok(XyzFrame {
        configuration: Configuration {
            r,
            v: vel.is_some().then_some(v),
        },
        cell_x,
        line: start + 1,
        time,
    })
}

/// One column group of `Properties`.
struct Column {
    name: String,
    first: usize,
    count: usize,
}

fn columns(properties: &str) -> Option<Vec<Column>> {
    let parts: Vec<&str> = properties.split(':').collect();
    if !parts.len().is_multiple_of(3) {
        return None;
    }
    let mut first = 0;
    let mut out = Vec::new();
    for t in parts.chunks(3) {
        let count: usize = t[2].parse().ok()?;
        out.push(Column {
            name: t[0].to_string(),
            first,
            count,
        });
        first += count;
    }
    Some(out)
}

/// `key=value` pairs of an extended-XYZ comment line (values may be
/// double-quoted; bare words are flags).
fn comment_pairs(line: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut chars = line.trim().chars().peekable();
    loop {
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        if chars.peek().is_none() {
            return out;
        }
        let key: String =
            std::iter::from_fn(|| chars.next_if(|c| *c != '=' && !c.is_whitespace())).collect();
        let mut value = String::new();
        if chars.next_if_eq(&'=').is_some() {
            if chars.next_if_eq(&'"').is_some() {
                value = std::iter::from_fn(|| chars.next_if(|c| *c != '"')).collect();
                chars.next();
            } else {
                value = std::iter::from_fn(|| chars.next_if(|c| !c.is_whitespace())).collect();
            }
        }
        out.push((key, value));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xyz;
    use edisks_engine::SystemInfo;

    #[test]
    fn edisks_frames_read_back_as_written() {
        let info = SystemInfo {
            n: 2,
            width: 4.0,
            height: f64::INFINITY,
            g: 0.01,
            diameter: 1.0,
            mass: 1.0,
            periodic_y: false,
        };
        let p = [Vec2::new(0.5, 0.5), Vec2::new(2.0, 3.25)];
        let v = [Vec2::new(1.0, -1.0), Vec2::new(0.0, 0.1 + 0.2)];
        let q = [Vec2::new(1.5, 0.75), Vec2::new(3.0, 1.25)];
        let text = xyz::frame(&info, 0.0, &p, &v) + &xyz::frame(&info, 1.0, &q, &v);
        let last = read_xyz_frame(&text, "t.xyz", -1).unwrap();
        assert_eq!(last.configuration.r, q.to_vec());
        assert_eq!(last.configuration.v, Some(v.to_vec()));
        assert_eq!(last.cell_x, Some(4.0));
        assert_eq!(last.line, 5);
        let first = read_xyz_frame(&text, "t.xyz", 0).unwrap();
        assert_eq!(first.configuration.r, p.to_vec());
        let all = read_xyz_frames(&text, "t.xyz").unwrap();
        assert_eq!(all.len(), 2);
        assert_eq!((all[0].time, all[1].time), (Some(0.0), Some(1.0)));
        assert_eq!(all[1], last);
    }

    #[test]
    fn ase_and_plain_xyz_files_read_without_velocities() {
        let ase = "2\nLattice=\"10.0 0.0 0.0 0.0 20.0 0.0 0.0 0.0 1.0\" Properties=species:S:1:pos:R:3 pbc=\"T F F\"\nX 0.5 0.6 0.0\nX 2.5 0.6 0.0\n";
        let f = read_xyz_frame(ase, "a.xyz", -1).unwrap();
        assert_eq!(
            f.configuration.r,
            vec![Vec2::new(0.5, 0.6), Vec2::new(2.5, 0.6)]
        );
        assert_eq!(f.configuration.v, None);
        assert_eq!(f.cell_x, Some(10.0));
        let plain = "2\nno header\nH 0.5 0.6 0\nH 2.5 0.6 0\n";
        assert_eq!(
            read_xyz_frame(plain, "p.xyz", 0)
                .unwrap()
                .configuration
                .r
                .len(),
            2
        );
    }

    #[test]
    fn malformed_files_are_refused_with_their_line() {
        let msg = |t: &str, frame: i64| read_xyz_frame(t, "m.xyz", frame).unwrap_err().to_string();
        assert_eq!(
            msg("two\nc\n", 0),
            "m.xyz:1: expected the number of disks of a frame, found \"two\""
        );
        assert_eq!(
            msg("3\nc\nX 1 1 0\n", 0),
            "m.xyz:1: the frame announces 3 disks, the file ends after 1"
        );
        assert_eq!(
            msg("1\nc\nX 1 1\n", 0),
            "m.xyz:3: 3 columns, Properties says 4"
        );
        assert_eq!(
            msg("1\nc\nX 1 y 0\n", 0),
            "m.xyz:3: column 3: \"y\" is not a number"
        );
        assert_eq!(
            msg("1\nc\nX 1 1 0\n", 1),
            "m.xyz: start.frame = 1, but the file has 1 frame(s)"
        );
        assert!(msg("", 0).contains("no frame"));
    }
}
