//! Runs the paper's 2592-design sweep once, for `valgrind --tool=callgrind` (set
//! `RAYON_NUM_THREADS=1` for a repeatable count): `profile_sweep [early]`.

use airbag_core::document::io::{Format, parse};
use airbag_core::document::presets::preset;
use airbag_core::study::sweep::{SweepControl, SweepSpec, run_sweep};

fn main() {
    let mut spec: SweepSpec = parse(
        include_str!("../../presets/tl-stream-sweep.ron"),
        Format::Ron,
        None,
    )
    .expect("sweep spec parses");
    spec.early_exit = std::env::args().any(|a| a == "early");
    let base = preset("tl-stream.ron").expect("preset").expect("parses");
    let r = run_sweep(&base, &spec, &SweepControl::default(), |_| {}).expect("sweep runs");
    println!(
        "{} evaluated, {} valid, {} invalid, early exit {}",
        r.evaluated, r.valid, r.invalid_designs, spec.early_exit
    );
}
