//! Issue #4, verification (b): a fracture started from a short notch at 45° to S_Hmax turns
//! towards S_Hmax, more sharply as S_Hmax − S_hmin grows.
//!
//! `cases/reorientation.toml` on its small mesh (`meshes/reorientation_small.msh`: the
//! fracturable zone cut to [−0.6, 0.6] × [−0.4, 0.4] m, h = 0.1 m), 0.8 s of injection (breakdown
//! at ~0.6 s), at S_Hmax − S_hmin = 0.5 and 2 MPa. The measure is the metric `wing_turn_deg`:
//! by how much the chord of each wing over its first notch length (0.2 m) beyond the notch is
//! turned from the notch towards S_Hmax, averaged over the two wings (45° = along S_Hmax).
//! Expected from the kink of a pressurised inclined crack (maximum hoop stress): the kink grows
//! with K_II/K_I, here (ΔS/2)/p_net with p_net ≈ 1–5 MPa, from ~10° to ~40°. Asserted: both
//! turns towards S_Hmax (positive) and the larger stress difference turns more. Measured:
//! 12.1° (one wing goes on along the notch, the other turns by 24°) and 27.8°. The small zone
//! lets the wings reach its edge, which is why the turn is measured near the notch; the
//! default mesh's three-point ladder is `monofrac verify reorientation` (docs/verification.md).

mod common;

use std::path::PathBuf;

#[test]
fn a_45_degree_notch_turns_towards_shmax_more_sharply_at_higher_stress_difference() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("monofrac-reorientation-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let sets: Vec<String> = [
        "mesh.file=../meshes/reorientation_small.msh",
        "time.end=0.8",
        "time.output_times=[0.8]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows = monofrac::verify::reorientation_ladder(
        &root.join("cases/reorientation.toml"),
        &out,
        &sets,
        &[0.5e6, 2e6],
        true,
    )
    .unwrap_or_else(|e| panic!("{}", e.1));
    let turns: Vec<f64> = rows
        .iter()
        .map(|r| r.wing_turn_deg.expect("a wing left the notch"))
        .collect();
    println!("wing turns at ΔS = 0.5, 2 MPa: {turns:?}");
    assert!(turns.iter().all(|&t| t > 0.0), "turns {turns:?}");
    assert!(turns[1] > turns[0], "turns {turns:?}");
    for r in &rows {
        assert!(r.steps > 0 && r.tensile_failures > 0);
    }
}

/// `solver.front_freeze_on_reversal` (docs/stability.md "Fronts that hop"): freezing a front
/// that hops between two positions and refreshing it from the converged state leaves the result
/// where it was. The refresh bounds the frozen front's offset from the converged state's to 1 %
/// of an element (1 mm at h = 0.1 m), so the broken tip moves by less than that and the inlet
/// pressure by far less than 0.1 % (measured: 0.07 mm and 5e-5 relative; the Newton iterations
/// fall from 361 to 183).
#[test]
fn freezing_a_hopping_front_keeps_the_result() {
    let run = |on: bool| {
        let freeze = format!("solver.front_freeze_on_reversal={on}");
        let (r, out) = common::run_quiet(
            "reorientation",
            &[
                "mesh.file=../meshes/reorientation_small.msh",
                "time.end=0.8",
                "time.output_times=[0.8]",
                &freeze,
            ],
            &format!("hop-{on}"),
        );
        let _ = std::fs::remove_dir_all(&out);
        r.summary.final_metrics
    };
    let (off, on) = (run(false), run(true));
    let dl = (on.half_length_m - off.half_length_m).abs();
    assert!(
        dl < 1e-3,
        "half-length {} against {}",
        on.half_length_m,
        off.half_length_m
    );
    let dp = (on.net_pressure_pa - off.net_pressure_pa).abs() / off.net_pressure_pa;
    assert!(
        dp < 1e-3,
        "net pressure {} against {}",
        on.net_pressure_pa,
        off.net_pressure_pa
    );
}
