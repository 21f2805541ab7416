//! Configurations in: a run starts from a frame of an extended XYZ file
//! (its own final.xyz or trajectory, or ASE's), and a file that does not
//! fit is refused naming the file, the line or the disks.

mod common;

use common::*;

fn start_from(file: &str, frame: Option<i64>) -> String {
    let frame = frame.map_or(String::new(), |f| format!("frame = {f}\n"));
    format!("{SMALL}\n[start]\nkind = \"xyz\"\nfile = \"{file}\"\n{frame}")
}

/// The positions of every frame of an extended-XYZ text.
fn frames(text: &str) -> Vec<Vec<(f64, f64)>> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let n: usize = lines[i].parse().unwrap();
        let f = lines[i + 2..i + 2 + n]
            .iter()
            .map(|l| {
                let c: Vec<f64> = l.split(' ').skip(2).map(|x| x.parse().unwrap()).collect();
                (c[0], c[1])
            })
            .collect();
        out.push(f);
        i += n + 2;
    }
    out
}

#[test]
fn a_run_starts_from_a_frame_of_a_trajectory_as_it_was() {
    let dir = scratch("from-xyz");
    let first = SMALL.to_string() + "\n[output.trajectory]\ninterval = 50.0\n";
    let scene = write_scene(&dir, "first.toml", &first);
    ok(&run(
        &dir,
        &[scene.to_str().unwrap(), "--out", "first", "-q"],
    ));
    let traj = std::fs::read_to_string(dir.join("first/trajectory.xyz")).unwrap();
    let given = &frames(&traj)[2];
    // The next run starts from frame 2 with no relaxation: its frame 0 is
    // that configuration, bit for bit.
    let next = start_from("first/trajectory.xyz", Some(2)).replace(
        "relax_collisions_per_particle = 20",
        "relax_collisions_per_particle = 0",
    ) + "\n[output.trajectory]\ninterval = 50.0\n";
    let scene = write_scene(&dir, "next.toml", &next);
    ok(&run(
        &dir,
        &[scene.to_str().unwrap(), "--out", "next", "-q"],
    ));
    let again = std::fs::read_to_string(dir.join("next/trajectory.xyz")).unwrap();
    assert_eq!(&frames(&again)[0], given);
    // The default frame is the last; final.xyz has one.
    let last = write_scene(&dir, "last.toml", &start_from("first/final.xyz", None));
    ok(&run(&dir, &[last.to_str().unwrap(), "--out", "last", "-q"]));
}

#[test]
fn configurations_that_do_not_fit_are_refused_naming_the_disks() {
    let dir = scratch("bad-xyz");
    let scene = write_scene(&dir, "s.toml", SMALL);
    ok(&run(&dir, &[scene.to_str().unwrap(), "--out", "ok", "-q"]));
    let good = std::fs::read_to_string(dir.join("ok/final.xyz")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let disk = |k: usize| -> Vec<String> { lines[k + 1].split(' ').map(String::from).collect() };
    let with_disk = |k: usize, x: &str, y: &str| {
        let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        let mut d = disk(k);
        d[2] = x.into();
        d[3] = y.into();
        out[k + 1] = d.join(" ");
        out.join("\n") + "\n"
    };
    let one = disk(1);
    let cases = [
        (with_disk(5, &one[2], &one[3]), "disks 1 and 5 overlap"),
        (
            with_disk(3, "4.0", "0.1"),
            "disk 3 at y = 0.1 is below the floor",
        ),
        (
            with_disk(7, "10.5", "3.0"),
            "disk 7 at x = 10.5 is outside the box",
        ),
        (
            with_disk(2, "oops", "3.0"),
            "bad.xyz:4: column 3: \"oops\" is not a number",
        ),
        (
            good.replace("Lattice=\"10 ", "Lattice=\"12 "),
            "the cell is L_x = 12, the scene's box 10",
        ),
        (
            lines[..20].join("\n") + "\n",
            "bad.xyz:1: the frame announces 30 disks, the file ends after 18",
        ),
    ];
    for (text, expected) in cases {
        std::fs::write(dir.join("bad.xyz"), &text).unwrap();
        let s = write_scene(&dir, "bad.toml", &start_from("bad.xyz", None));
        let r = run(&dir, &[s.to_str().unwrap(), "--out", "bad", "-q"]);
        let e = stderr(&r);
        assert_eq!(r.status.code(), Some(2), "{e}");
        assert!(e.contains(expected), "expected {expected:?} in: {e}");
        let line = line_of(&start_from("bad.xyz", None), "file = ");
        assert!(e.contains(&format!("bad.toml:{line}: start.file")), "{e}");
        assert!(
            !dir.join("bad").exists(),
            "a refused start wrote {:?}",
            dir.join("bad")
        );
    }
}
