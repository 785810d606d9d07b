//! Hostile cage and weight files (issue 15): counts in a file never reserve more memory than the
//! file can fill. Runs under a time and memory budget; the figures are printed.

use cagelab_coords::{weights_file, Cage, CoordsKind};
use cagelab_testkit::budget::{within, PeakAlloc};
use std::time::Duration;

#[global_allocator]
static A: PeakAlloc = PeakAlloc;

const MB: usize = 1 << 20;

#[test]
fn off_cage_counts_do_not_reserve_memory() {
    // 16M vertices and faces announced by a 30-byte file reserved 2 × 400 MB before reading any.
    for counts in ["16777216 16777216 0", "18446744073709551615 18446744073709551615 0"] {
        let text = format!("OFF\n{counts}\n0 0 0\n");
        let (r, c) = within("OFF cage counts", Duration::from_millis(200), MB, || Cage::read_bytes(text.as_bytes(), "c.off"));
        let e = r.expect_err("truncated").to_string();
        assert!(e.contains("ends inside vertex 2"), "{e}");
        println!("OFF cage announcing {counts}: {c}: {e}");
    }
}

#[test]
fn weight_file_reserves_what_its_text_can_hold() {
    // The rows × cols the app expects (1M × 1024) reserved up to 2 GB for a one-line file.
    let text = "0.5 0.5\n";
    let (r, c) = within("weights", Duration::from_millis(200), MB, || weights_file::read(text, 1 << 20, 1 << 10, CoordsKind::Mvc));
    let e = r.expect_err("wrong shape").to_string();
    assert!(e.contains("row 1") && e.contains("1024"), "{e}");
    println!("weight file for 1M × 1024: {c}: {e}");
}
