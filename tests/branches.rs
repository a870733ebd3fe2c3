//! Branch switches of the interface laws (issue #4, item 3; `src/solve/branches.rs`): the
//! counters a run reports, checked on the toughness KGD of `cases/kgd_toughness.toml` (4 s).
//!
//! Every interface point the crack passes goes from the elastic branch to softening and to fully
//! broken, each change seen at a Newton iterate of some step; a point can jump from elastic to
//! broken within one iteration, so the loading switches are at least the number of points that
//! broke. That needs `solver.predictor = false`: the counts start at each solve's first iterate,
//! and the predictor's guess (the extrapolation of the last two steps) can carry a point across
//! a branch before it (75 switches for 77 broken points with it, 1 001 without; docs/verification.md
//! "Branch switches"). Without friction there is no stick/slip branch. The history's per-step
//! columns add up to the summary's totals.

mod common;

use monofrac::output::history::read_history;

#[test]
fn a_propagating_crack_reports_its_loading_switches() {
    let (r, out) = common::run_quiet(
        "kgd_toughness",
        &[
            "time.end=4",
            "time.output_times=[4.0]",
            "verify.times=[4.0]",
            "solver.predictor=false",
        ],
        "branches",
    );
    let c = &r.summary.counters;
    // fully broken points at the end: three per broken P2 interface element at least the
    // broken length over the element size (h = 0.15 m on the path), minus the 1 m notch that
    // starts open but intact
    let broken_points = 3.0 * (r.summary.final_metrics.half_length_m - 1.0) / 0.15;
    assert!(broken_points > 30.0, "{broken_points} broken points");
    assert!(
        c.loading_switches as f64 >= broken_points,
        "{} loading switches for ~{broken_points:.0} broken points",
        c.loading_switches
    );
    assert_eq!(c.slide_switches, 0, "frictionless: {c:?}");
    // a point switch counts once, however many kinds changed at it
    assert!(c.branch_switches >= c.loading_switches.max(c.contact_switches));
    assert!(c.branch_switches <= c.loading_switches + c.contact_switches);
    assert!(c.branch_reversals <= c.branch_switches);
    let (head, cols) = read_history(&out.join("history.csv")).expect("history");
    let col = |name: &str| {
        let i = head.iter().position(|h| h == name).expect(name);
        cols[i].iter().sum::<f64>()
    };
    assert_eq!(col("branch_switches"), c.branch_switches as f64);
    assert_eq!(col("branch_reversals"), c.branch_reversals as f64);
    let _ = std::fs::remove_dir_all(&out);
}
