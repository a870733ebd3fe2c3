//! The quick stress suite (`monofrac stress-test --quick`): every scene converges with a closed
//! mass balance and no spurious pressure extremum, or stops with a one-line message and intact
//! output; the control scene (Terzaghi's undrained first step without the pressure
//! stabilisation) must be flagged, which shows the oscillation check can fail.

use std::path::PathBuf;
use std::process::Command;

/// Scenes that fail today, open in issue #7 (docs/stability.md, "What fails today"): both show
/// a p_f minimum next to a maximum in the closed part of the initial notch during the first
/// steps, where the coupled leak-off exchange with an almost impermeable matrix is the only
/// source and the residual conductance the only outflow (a two-node physical bump the check
/// cannot tell from a wiggle). Each must still fail only for that reason (no panic, no stall);
/// when one is fixed, remove it here.
const KNOWN_FAILURES: [&str; 2] = ["perm-1e-22-kgd", "coupled-nu-0.495"];

#[test]
fn quick_stress_suite_survives() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("monofrac-stress-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_monofrac"))
        .args(["stress-test", "--quick", "--out", out.to_str().unwrap()])
        .current_dir(&root)
        .output()
        .expect("run monofrac");
    let err = String::from_utf8_lossy(&o.stderr);
    // exit 0: all scenes pass; 1: some failed (checked against the known failures below)
    assert!(matches!(o.status.code(), Some(0 | 1)), "{err}");
    let mut rd = csv::Reader::from_path(out.join("stress.csv")).unwrap();
    let head = rd.headers().unwrap().clone();
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (iname, iv, ireason) = (col("name"), col("verdict"), col("reason"));
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert!(rows.len() >= 30, "{} scenes", rows.len());
    assert!(rows.iter().any(|r| &r[iv] == "flagged (control)"), "{err}");
    for r in &rows {
        if &r[iv] != "FAIL" {
            continue;
        }
        assert!(
            KNOWN_FAILURES.contains(&&r[iname]) && r[ireason].starts_with("oscillation"),
            "scene {} failed: {}\n{err}",
            &r[iname],
            &r[ireason]
        );
    }
    assert!(out.join("stress.md").exists() && out.join("stress.png").exists());
}
