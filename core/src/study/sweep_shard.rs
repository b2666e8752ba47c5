//! A sweep split into shards: the grid points of one index range, and the merge of shards'
//! reports into exactly the report of the whole sweep.
//!
//! The whole sweep ([`crate::study::sweep::run_sweep`]) keeps the best valid rows in a total
//! order (score descending, then grid index), so the best `k` of the union of the shards' best
//! `k` are the whole sweep's best `k`, and the counts add up.

use crate::study::sweep::{SweepReport, better};

pub use crate::study::sweep::run_sweep_range;

/// Merges shards' reports of one sweep (same spec, disjoint ranges) into the whole sweep's;
/// `keep_best` is the spec's. `None` for no reports or reports of different grids.
pub fn merge_sweep_reports(parts: &[SweepReport], keep_best: usize) -> Option<SweepReport> {
    let first = parts.first()?;
    if parts
        .iter()
        .any(|p| p.total != first.total || p.paths != first.paths)
    {
        return None;
    }
    let mut out = SweepReport {
        total: first.total,
        paths: first.paths.clone(),
        ..SweepReport::default()
    };
    for p in parts {
        out.evaluated += p.evaluated;
        out.valid += p.valid;
        out.invalid_designs += p.invalid_designs;
        out.failed_runs += p.failed_runs;
        out.oscillating += p.oscillating;
        out.cancelled |= p.cancelled;
        out.best.extend(p.best.iter().cloned());
    }
    out.best.sort_by(better);
    out.best.truncate(keep_best.max(1));
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::param::Split;
    use crate::document::presets::preset;
    use crate::study::sweep::{SweepControl, SweepParameter, SweepSpec, Values, run_sweep};

    #[test]
    fn merged_shards_equal_the_whole_sweep() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let spec = SweepSpec {
            parameters: vec![
                SweepParameter {
                    path: "bags[*].vents[lid].open_pressure_pa".into(),
                    values: Values::Range {
                        lower: 6000.0,
                        upper: 12000.0,
                        points: 4,
                    },
                    split: Split::Each,
                },
                SweepParameter {
                    path: "bags[*].vents[burst].area_m2".into(),
                    values: Values::List(vec![0.15, 0.4, 0.7]),
                    split: Split::Proportional,
                },
            ],
            keep_best: 3,
            ..SweepSpec::default()
        };
        let whole = run_sweep(&d, &spec, &SweepControl::default(), |_| {}).unwrap();
        let parts: Vec<SweepReport> = [0..5, 5..7, 7..12]
            .into_iter()
            .map(|r| run_sweep_range(&d, &spec, r, &SweepControl::default(), |_| {}).unwrap())
            .collect();
        let merged = merge_sweep_reports(&parts, spec.keep_best).unwrap();
        assert_eq!(merged, whole);
        assert!(whole.valid > 0);
    }
}
