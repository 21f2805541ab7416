//! The edisks command-line program (being written).

fn main() {
    println!("edisks {}", env!("CARGO_PKG_VERSION"));
}
