//! Tables as CSV: a header line of column names, then one line per row.
//! Numbers print in Rust's shortest round-trip form (`NaN`, `inf` for the
//! non-finite), which pandas, gnuplot and numpy all read.

use std::fmt::Write;

use edisks_observables::Table;

/// The CSV text of `table`.
pub fn to_csv(table: &Table) -> String {
    let mut s = String::new();
    let header: Vec<String> = table.columns.iter().map(|c| quote(c)).collect();
    let _ = writeln!(s, "{}", header.join(","));
    for row in &table.rows {
        let mut first = true;
        for x in row {
            if !first {
                s.push(',');
            }
            first = false;
            let _ = write!(s, "{x}");
        }
        s.push('\n');
    }
    s
}

pub(crate) fn quote(name: &str) -> String {
    if name.contains([',', '"', '\n']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_string()
    }
}

/// A table name made safe as a file name in the output folder.
pub fn file_name(name: &str) -> String {
    let base: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    let base = base.trim_start_matches('.').to_string();
    let base = if base.is_empty() {
        "table".to_string()
    } else {
        base
    };
    if base.ends_with(".csv") {
        base
    } else {
        format!("{base}.csv")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_header_and_rows() {
        let t = Table {
            name: "profiles.csv".into(),
            columns: vec!["y".into(), "a,b".into()],
            rows: vec![vec![0.5, 0.25], vec![1.5, f64::NAN]],
        };
        assert_eq!(to_csv(&t), "y,\"a,b\"\n0.5,0.25\n1.5,NaN\n");
        assert_eq!(file_name("profiles.csv"), "profiles.csv");
        assert_eq!(file_name("../x y"), "_x_y.csv");
    }
}
