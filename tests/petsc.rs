//! The PETSc KSP backend (`linear_solver.backend = "petsc"`, feature `petsc`) on the KGD
//! toughness case shortened to 1 s (coarse shipped mesh, 3 456 unknowns, ~32 steps, ~200 Newton
//! iterations): MUMPS and an iterative KSP against faer's LU, bad options and a diverging KSP as
//! one-line errors, and an `mpirun -np 2` run against one rank.
//!
//! Every check runs the binary: PETSc initializes once per process and keeps a global options
//! database, so each configuration gets a process of its own. Release mode
//! (`cargo test --release --features petsc`).
#![cfg(feature = "petsc")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("monofrac-petsc-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `[mpirun -np N] monofrac run cases/kgd_toughness.toml` up to t = 1 s into `out`, with
/// `backend` and PETSc options after `--`.
fn run(np: Option<usize>, out: &Path, backend: &str, petsc: &[&str]) -> Output {
    let exe = env!("CARGO_BIN_EXE_monofrac");
    let mut cmd = match np {
        Some(n) => {
            let mut c = Command::new("mpirun");
            c.args([
                "--allow-run-as-root",
                "--oversubscribe",
                "-np",
                &n.to_string(),
                exe,
            ]);
            c
        }
        None => Command::new(exe),
    };
    let backend = format!("linear_solver.backend=\"{backend}\"");
    cmd.args(["run", "cases/kgd_toughness.toml", "-q", "--out"])
        .arg(out)
        .args([
            "--set",
            "time.end=1.0",
            "--set",
            "time.output_times=[1.0]",
            "--set",
            "verify.times=[1.0]",
            "--set",
            "output.figures=false",
            "--set",
            &backend,
        ]);
    if !petsc.is_empty() {
        cmd.arg("--").args(petsc);
    }
    cmd.current_dir(root()).output().expect("run monofrac")
}

fn text(o: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// history.csv as (header, rows).
fn history(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let t = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let mut lines = t.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Columns that are round-off or wall time, not the solution: the final Newton residuals (below
/// the 1e-8 tolerance, their digits are noise), the mass-balance error (~1e-16), timings, and
/// the time-error estimate (a difference of nearly equal states: the solvers' 1e-8 agreement
/// divided by a 1e-3 relative error leaves ~1e-5 of its digits).
const NOISE: [&str; 5] = [
    "time_error",
    "residual_u",
    "residual_pf",
    "mass_balance_error",
    "factor_s",
];

/// Largest difference of each solution column of two histories, relative to the column's
/// largest magnitude; the histories must have the same steps.
fn max_rel_diff(a: &Path, b: &Path) -> Vec<(String, f64)> {
    let (ha, ra) = history(a);
    let (hb, rb) = history(b);
    assert_eq!(ha, hb, "history columns");
    assert_eq!(ra.len(), rb.len(), "number of history rows (steps)");
    ha.iter()
        .enumerate()
        .filter(|(_, h)| !NOISE.contains(&h.as_str()))
        .map(|(j, h)| {
            let scale = ra
                .iter()
                .map(|r| r[j].abs())
                .fold(0.0, f64::max)
                .max(1e-300);
            let d = ra
                .iter()
                .zip(&rb)
                .map(|(x, y)| (x[j] - y[j]).abs())
                .fold(0.0, f64::max);
            (h.clone(), d / scale)
        })
        .collect()
}

/// The worst column of `max_rel_diff`, asserted below `tol`.
fn assert_same_history(a: &Path, b: &Path, tol: f64) {
    let d = max_rel_diff(a, b);
    let worst = d
        .iter()
        .cloned()
        .fold((String::new(), 0.0), |w, x| if x.1 > w.1 { x } else { w });
    assert!(worst.1 <= tol, "worst column {worst:?} > {tol:e}: {d:?}");
    // The checked columns include the answer: half-length, pressure and apertures.
    for c in [
        "half_length_m",
        "net_pressure_pa",
        "max_aperture_m",
        "inlet_aperture_m",
    ] {
        assert!(d.iter().any(|(h, _)| h == c), "{c} not in history");
    }
}

fn faer_reference(name: &str) -> PathBuf {
    let out = tmp(name);
    let o = run(None, &out, "faer", &[]);
    assert!(o.status.success(), "{}", text(&o));
    out
}

/// MUMPS (the default options) against faer. Both are pivoting direct solvers and take the same
/// Newton iterates up to round-off; the Newton tolerance (1e-8 on the scaled residual) then
/// keeps the two runs on the same steps, and the converged states differ at round-off level
/// amplified by the conditioning of the scaled system (measured 7e-12 relative). 1e-8 leaves
/// room for other BLAS/MUMPS builds and is still 5 orders below the discretization error.
#[test]
fn mumps_agrees_with_faer_on_kgd_toughness() {
    let faer = faer_reference("faer-a");
    let out = tmp("mumps");
    let o = run(None, &out, "petsc", &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert_same_history(&faer, &out, 1e-8);
    let s = summary(&out);
    // preonly: one "iteration" (one application of the LU) per solve.
    assert_eq!(s["linear_iterations"], s["newton_iterations"], "{s}");
}

/// An iterative KSP on the saddle-point structure: FGMRES with a Schur-complement fieldsplit on
/// the index sets `u` and `p` that monofrac hands to PETSc (u block by MUMPS, the Schur complement
/// approximated by one LU solve with A_pp - A_pu diag(A_uu)^-1 A_up, so FGMRES iterates). Solved to a relative residual of
/// 1e-10, inexact Newton takes the same iterates as the direct solvers up to that error,
/// amplified by the conditioning (measured: same steps, 1e-11); 1e-6 allows for that.
#[test]
fn fieldsplit_schur_gmres_converges_and_agrees_with_faer() {
    let faer = faer_reference("faer-b");
    let out = tmp("fieldsplit");
    let opts = [
        "-ksp_type",
        "fgmres",
        "-ksp_rtol",
        "1e-10",
        "-pc_type",
        "fieldsplit",
        "-pc_fieldsplit_type",
        "schur",
        "-pc_fieldsplit_schur_fact_type",
        "full",
        "-pc_fieldsplit_schur_precondition",
        "selfp",
        "-fieldsplit_u_ksp_type",
        "preonly",
        "-fieldsplit_u_pc_type",
        "lu",
        "-fieldsplit_u_pc_factor_mat_solver_type",
        "mumps",
        "-fieldsplit_p_ksp_type",
        "preonly",
        "-fieldsplit_p_pc_type",
        "lu",
        "-fieldsplit_p_pc_factor_mat_solver_type",
        "mumps",
    ];
    let o = run(None, &out, "petsc", &opts);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary(&out);
    let (its, newton) = (
        s["linear_iterations"].as_u64().unwrap(),
        s["newton_iterations"].as_u64().unwrap(),
    );
    // Genuinely iterative: more than one Krylov iteration per Newton iteration on average.
    assert!(
        its > 2 * newton,
        "{its} Krylov for {newton} Newton iterations"
    );
    assert_same_history(&faer, &out, 1e-6);
}

/// An unknown KSP type, after `--` or in the case's `linear_solver.petsc_options`, is refused
/// before the run starts, with PETSc's message naming it.
#[test]
fn an_unknown_ksp_type_is_a_one_line_error() {
    let out = tmp("bad-type");
    let o = run(None, &out, "petsc", &["-ksp_type", "no_such_krylov"]);
    let from_case = Command::new(env!("CARGO_BIN_EXE_monofrac"))
        .args(["run", "cases/kgd_toughness.toml", "-q", "--out"])
        .arg(&out)
        .args(["--set", "linear_solver.backend=\"petsc\""])
        .args([
            "--set",
            "linear_solver.petsc_options=\"-pc_type no_such_pc\"",
        ])
        .current_dir(root())
        .output()
        .expect("run monofrac");
    for (o, name) in [(o, "no_such_krylov"), (from_case, "no_such_pc")] {
        let t = text(&o);
        assert!(!o.status.success(), "{t}");
        assert!(t.contains(name), "{t}");
        assert!(t.contains("KSPSetFromOptions"), "{t}");
        assert!(!t.contains("panicked"), "{t}");
        // One line on stderr, no PETSc traceback.
        assert_eq!(
            String::from_utf8_lossy(&o.stderr).trim().lines().count(),
            1,
            "{t}"
        );
    }
}

/// A KSP that cannot converge (unpreconditioned GMRES, 3 iterations) makes every Newton
/// attempt fail with the converged reason and iteration count; the step is cut until the run
/// stops with that message — an error, not a panic.
#[test]
fn a_diverging_ksp_names_its_reason() {
    let out = tmp("diverging");
    let opts = ["-ksp_type", "gmres", "-pc_type", "none", "-ksp_max_it", "3"];
    let o = run(None, &out, "petsc", &opts);
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(t.contains("KSP_DIVERGED_ITS"), "{t}");
    assert!(t.contains("after 3 iterations"), "{t}");
    assert!(!t.contains("panicked"), "{t}");
    // The failure is recorded in the summary as well, with the iterations spent: 3 in each
    // failed solve, one solve per attempt.
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    let (its, newton) = (
        s["linear_iterations"].as_u64().unwrap(),
        s["newton_iterations"].as_u64().unwrap(),
    );
    assert!(
        newton > 0 && its == 3 * newton,
        "{its} Krylov, {newton} Newton: {s}"
    );
}

/// `mpirun -np 2`: every rank assembles the same system and inserts its half of the rows;
/// MUMPS factors the distributed matrix and the solution is gathered to both ranks. Only rank
/// 0 writes (one summary line on stdout). The parallel LU eliminates in another order than the
/// serial one, so the runs agree to round-off amplified by the conditioning (measured 5e-12);
/// 1e-8 as for faer against MUMPS.
#[test]
fn two_mpi_ranks_give_the_history_of_one() {
    let have_mpirun = Command::new("mpirun").arg("--version").output().is_ok();
    if !have_mpirun {
        eprintln!("skip two_mpi_ranks_give_the_history_of_one: mpirun not on PATH");
        return;
    }
    let one = tmp("np1");
    let o = run(None, &one, "petsc", &[]);
    assert!(o.status.success(), "{}", text(&o));
    let two = tmp("np2");
    let o = run(Some(2), &two, "petsc", &[]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    let lines = String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter(|l| l.contains("Newton iterations"))
        .count();
    assert_eq!(lines, 1, "one summary line from rank 0: {t}");
    assert_same_history(&one, &two, 1e-8);
}

/// `solver.reuse_factorization` has no effect with the KSP backend: a case that sets it gets a
/// warning naming the key (and none when it is left at its default).
#[test]
fn reuse_factorization_with_petsc_is_a_warning() {
    let case = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let c =
            monofrac::case::Case::load(&root().join("cases/kgd_toughness.toml"), &sets).unwrap();
        monofrac::model::Model::new(c).unwrap().warnings
    };
    let petsc = "linear_solver.backend=\"petsc\"";
    let named = |w: &[String]| w.iter().any(|w| w.contains("solver.reuse_factorization"));
    assert!(named(&case(&[
        petsc,
        "solver.reuse_factorization=\"step\""
    ])));
    assert!(!named(&case(&[petsc])));
    assert!(!named(&case(&["solver.reuse_factorization=\"step\""])));
}
