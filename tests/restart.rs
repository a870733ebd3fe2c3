//! Checkpoint and restart as a user drives them: `monofrac run CASE --checkpoint-every N`, then
//! `monofrac run --restart OUT/checkpoints/step_<k>.ckpt`. A restarted run must repeat the
//! uninterrupted one: every history column but the wall-time one (`factor_s`) to 1e-10
//! relative (the checkpoint keeps every f64 bit, so in practice the rows are identical).

mod common;
use common::{monofrac, tmp};
use std::path::Path;
use std::process::Output;

use monofrac::output::history::read_history;

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "monofrac failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn run(case: &str, out: &Path, sets: &[&str], extra: &[&str]) -> Output {
    let mut args = vec!["run", case, "--out", out.to_str().unwrap(), "-q"];
    for s in sets {
        args.extend(["--set", s]);
    }
    args.extend(extra);
    monofrac(&args)
}

/// Rows of `b` whose time is after `from` equal the rows of `a` at the same times (1e-10 relative),
/// and both end at the same time with the same number of rows after `from`.
fn assert_same_history(a: &Path, b: &Path, from: f64) {
    let (ha, ca) = read_history(&a.join("history.csv")).unwrap();
    let (hb, cb) = read_history(&b.join("history.csv")).unwrap();
    assert_eq!(ha, hb, "history headers differ");
    // history.csv holds 11 significant digits: the restarted run's first row (t = from, dt = 0)
    // can read back up to half a unit of the 11th digit above the checkpoint's exact time
    let after = from + 1e-9 * from.abs().max(1.0);
    let ia: Vec<usize> = (0..ca[0].len()).filter(|&i| ca[0][i] > after).collect();
    let ib: Vec<usize> = (0..cb[0].len()).filter(|&i| cb[0][i] > after).collect();
    assert!(ia.len() > 3, "too few rows after the checkpoint");
    assert_eq!(ia.len(), ib.len(), "rows after t = {from}");
    for (col, name) in ha.iter().enumerate() {
        if name == "factor_s" {
            continue;
        }
        for (&i, &j) in ia.iter().zip(&ib) {
            let (x, y) = (ca[col][i], cb[col][j]);
            let scale = x.abs().max(y.abs()).max(f64::MIN_POSITIVE);
            assert!(
                (x - y).abs() <= 1e-10 * scale,
                "{name} at t = {}: {x} vs {y}",
                ca[0][i]
            );
        }
    }
}

/// `monofrac run --restart CK --out OUT -q EXTRA...`.
fn restart(ck: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        "--restart",
        ck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ];
    args.extend(extra);
    monofrac(&args)
}

fn checkpoint_time(ck: &Path) -> f64 {
    monofrac::checkpoint::Checkpoint::read(ck).unwrap().sim.t
}

/// KGD with Carter leak-off (wetting times, deferred leak-off and damage are history): restart at
/// step 14 into a new folder and into a copy of the interrupted run's folder.
#[test]
fn restarted_kgd_with_carter_leakoff_repeats_the_uninterrupted_run() {
    let d = tmp("kgd");
    let a = d.join("a");
    let sets = [
        "time.end=1.0",
        "time.output_times=[0.5, 1.0]",
        "verify.times=[1.0]",
        "leakoff.model=\"carter\"",
        "leakoff.carter_coefficient=3e-6",
    ];
    ok(&run(
        "cases/kgd_toughness.toml",
        &a,
        &sets,
        &["--checkpoint-every", "7"],
    ));
    let ck = a.join("checkpoints/step_14.ckpt");
    assert!(ck.exists(), "no checkpoint at step 14");
    assert!(a.join("checkpoints/step_21.ckpt").exists());
    let t_ck = checkpoint_time(&ck);
    assert!(t_ck > 0.0 && t_ck < 1.0);

    // into a new folder: history starts at the checkpoint
    let b = d.join("b");
    ok(&restart(&ck, &b, &[]));
    assert_same_history(&a, &b, t_ck);

    // into the interrupted run's own folder (default): rows after the checkpoint are rewritten
    let c = d.join("c");
    std::fs::create_dir_all(&c).unwrap();
    for f in ["history.csv", "summary.json"] {
        std::fs::copy(a.join(f), c.join(f)).unwrap();
    }
    std::fs::create_dir_all(c.join("checkpoints")).unwrap();
    let ck_c = c.join("checkpoints/step_14.ckpt");
    std::fs::copy(&ck, &ck_c).unwrap();
    ok(&monofrac(&[
        "run",
        "--restart",
        ck_c.to_str().unwrap(),
        "-q",
    ]));
    assert_same_history(&a, &c, -1.0);
    let sa: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    let sc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(c.join("summary.json")).unwrap()).unwrap();
    for k in [
        "steps",
        "newton_iterations",
        "mass_balance_error",
        "final_metrics",
    ] {
        assert_eq!(sa[k], sc[k], "summary {k}");
    }
    // the field series is continued: three output times, one file per part
    let pvd = std::fs::read_to_string(c.join("fields.pvd")).unwrap();
    assert_eq!(pvd.matches("part=\"0\"").count(), 3, "{pvd}");
}

/// The M-vertex scene with the tip asymptote (`fracture.tip_asymptote = "viscous"`): the tip's
/// track and the frozen apparent-toughness factors are history, so a restarted run takes the
/// same steps; a run from a checkpoint of the scene without the asymptote is refused.
#[test]
fn restarted_m_vertex_with_the_tip_asymptote_repeats_the_uninterrupted_run() {
    let d = tmp("kgd-tip");
    let a = d.join("a");
    let sets = [
        "time.end=4.0",
        "time.output_times=[2.0, 4.0]",
        "verify.times=[4.0]",
        "fracture.tip_asymptote=\"viscous\"",
    ];
    ok(&run(
        "cases/kgd_viscosity_short.toml",
        &a,
        &sets,
        &["--checkpoint-every", "10"],
    ));
    let ck = a.join("checkpoints/step_20.ckpt");
    assert!(ck.exists(), "no checkpoint at step 20");
    let t_ck = checkpoint_time(&ck);
    assert!(t_ck > 0.5 && t_ck < 3.0, "{t_ck}");
    let c = monofrac::checkpoint::Checkpoint::read(&ck).unwrap();
    let f = &c.sim.hist.toughness;
    assert!(
        f.iter().any(|&x| x > 2.0),
        "no apparent toughness at the checkpoint: {f:?}"
    );
    let b = d.join("b");
    ok(&restart(&ck, &b, &[]));
    assert_same_history(&a, &b, t_ck);

    // the same scene without the asymptote writes no factors; restarting it with them is refused
    let p = d.join("plain");
    ok(&run(
        "cases/kgd_viscosity_short.toml",
        &p,
        &sets[..3],
        &["--checkpoint-every", "10"],
    ));
    let o = restart(
        &p.join("checkpoints/step_10.ckpt"),
        &d.join("mixed"),
        &["--set", "fracture.tip_asymptote=\"viscous\""],
    );
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("apparent-toughness"), "{err}");
}

/// Interfaces inserted on demand (the inserted set and the unknowns it ties are state): the
/// free-path KGD on its coarse mesh, restarted after the break-out from the notch.
#[test]
fn restarted_on_demand_free_path_repeats_the_uninterrupted_run() {
    let d = tmp("on_demand");
    let a = d.join("a");
    let sets = [
        "mesh.file=\"../meshes/kgd_free_coarse.msh\"",
        "mesh.insertion=\"on_demand\"",
        "time.end=1.0",
        "time.output_times=[1.0]",
        "verify.times=[1.0]",
    ];
    ok(&run(
        "cases/kgd_free.toml",
        &a,
        &sets,
        &["--checkpoint-every", "20"],
    ));
    let ck = a.join("checkpoints/step_40.ckpt");
    assert!(ck.exists(), "no checkpoint at step 40");
    let state = monofrac::checkpoint::Checkpoint::read(&ck).unwrap().sim;
    let inserted = state.iface_on.iter().filter(|&&on| on).count();
    assert!(
        inserted > 0 && inserted < state.iface_on.len(),
        "{inserted} of {} inserted",
        state.iface_on.len()
    );
    let b = d.join("b");
    ok(&restart(&ck, &b, &[]));
    assert_same_history(&a, &b, state.t);
    let summary = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap()).unwrap()
    };
    let (sa, sb) = (summary(&a), summary(&b));
    for k in [
        "steps",
        "newton_iterations",
        "interfaces_inserted",
        "final_metrics",
    ] {
        assert_eq!(sa[k], sb[k], "summary {k}");
    }
    let ins = "inserted_interface_elements";
    assert_eq!(sa["mesh"][ins], sb["mesh"][ins], "summary mesh.{ins}");
}

/// Poroelastic Terzaghi (p_m unknowns, boundary-inflow ledger): restart halfway.
#[test]
fn restarted_terzaghi_repeats_the_uninterrupted_run() {
    let d = tmp("terzaghi");
    let a = d.join("a");
    let sets = ["mesh.file=\"../meshes/terzaghi_coarse.msh\""];
    ok(&run(
        "cases/terzaghi.toml",
        &a,
        &sets,
        &["--checkpoint-every", "50"],
    ));
    let ck = a.join("checkpoints/step_100.ckpt");
    let t_ck = checkpoint_time(&ck);
    let b = d.join("b");
    ok(&restart(&ck, &b, &[]));
    assert_same_history(&a, &b, t_ck);
}

/// `--set` on restart changes the stored case (here: run on to a later end time); a case file
/// given beside `--restart` must describe the same mesh.
#[test]
fn restart_extends_the_run_and_checks_the_case() {
    let d = tmp("extend");
    let a = d.join("a");
    let sets = [
        "time.end=0.5",
        "time.output_times=[0.5]",
        "verify.times=[0.5]",
    ];
    ok(&run(
        "cases/kgd_toughness.toml",
        &a,
        &sets,
        &["--checkpoint-every", "5"],
    ));
    let ck = a.join("checkpoints/step_10.ckpt");
    let b = d.join("b");
    ok(&restart(&ck, &b, &["--set", "time.end=0.8"]));
    let (_, cols) = read_history(&b.join("history.csv")).unwrap();
    let t_last = *cols[0].last().unwrap();
    assert!((t_last - 0.8).abs() < 1e-12, "ended at {t_last}");

    // another mesh: refused with the checkpoint named
    let o = monofrac(&[
        "run",
        "cases/kgd_toughness.toml",
        "--restart",
        ck.to_str().unwrap(),
        "--out",
        d.join("c").to_str().unwrap(),
        "-q",
        "--set",
        "mesh.refine=1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("step_10.ckpt") && e.contains("not a state of this case"),
        "{e}"
    );
}

/// A file that is not a checkpoint, and a missing one: one-line errors, exit code 2.
#[test]
fn bad_checkpoint_files_are_refused() {
    let d = tmp("bad");
    let junk = d.join("junk.ckpt");
    std::fs::write(&junk, b"definitely not msgpack").unwrap();
    for f in [junk, d.join("missing.ckpt")] {
        let o = monofrac(&["run", "--restart", f.to_str().unwrap(), "-q"]);
        assert_eq!(o.status.code(), Some(2));
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(
            e.contains(f.to_str().unwrap()) && !e.contains("panicked"),
            "{e}"
        );
    }
}

/// A step that fails leaves a checkpoint of the last converged step, from which the run goes on
/// with other solver settings.
#[test]
fn a_failed_step_leaves_a_checkpoint_to_continue_from() {
    let d = tmp("fail");
    let a = d.join("a");
    // the shipped case cuts a step early on: with no cuts allowed (and no predictor, whose
    // failure would first be retried from the converged state) the run stops there
    let o = run(
        "cases/kgd_toughness.toml",
        &a,
        &[
            "time.end=1.0",
            "time.output_times=[1.0]",
            "verify.times=[1.0]",
            "solver.max_newton_iterations=12",
            "solver.max_step_cuts=0",
            "solver.predictor=false",
        ],
        &["--checkpoint-every", "1000"],
    );
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let cks: Vec<_> = std::fs::read_dir(a.join("checkpoints"))
        .expect("checkpoints folder")
        .filter_map(|e| e.ok())
        .collect();
    assert_eq!(cks.len(), 1);
    let ck = cks[0].path();
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "failed");
    let steps = s["steps"].as_u64().unwrap();
    assert!(steps >= 1);
    assert!(
        ck.ends_with(format!("step_{steps}.ckpt")),
        "{} after {steps} steps",
        ck.display()
    );
    let o = monofrac(&[
        "run",
        "--restart",
        ck.to_str().unwrap(),
        "-q",
        "--set",
        "solver.max_newton_iterations=25",
        "--set",
        "solver.max_step_cuts=12",
    ]);
    ok(&o);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "completed");
}

/// Checkpoint versions (`monofrac::checkpoint::VERSION`): a version-1 file from before the Carter
/// leak-off state became the volume paid per element end has no leak-off entries. A case without
/// Carter leak-off continues from it and repeats the uninterrupted run (its entries are zero
/// there); a case with it is refused in one line naming the change; a version this monofrac does
/// not know is refused in one line naming both versions.
#[test]
fn older_and_unknown_checkpoint_versions() {
    use monofrac::checkpoint::{Checkpoint, VERSION};
    let d = tmp("versions");
    let refused = |ck: &Path, what: &str| {
        let o = restart(ck, &d.join("refused"), &[]);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(e.contains(ck.to_str().unwrap()) && e.contains(what), "{e}");
    };
    let sets = [
        "time.end=1.0",
        "time.output_times=[0.5, 1.0]",
        "verify.times=[1.0]",
    ];
    for carter in [false, true] {
        let a = d.join(if carter { "carter" } else { "plain" });
        let mut s = sets.to_vec();
        if carter {
            s.extend([
                "leakoff.model=\"carter\"",
                "leakoff.carter_coefficient=3e-6",
            ]);
        }
        ok(&run(
            "cases/kgd_toughness.toml",
            &a,
            &s,
            &["--checkpoint-every", "7"],
        ));
        let mut c = Checkpoint::read(&a.join("checkpoints/step_14.ckpt")).unwrap();
        assert_eq!(c.version, VERSION);
        assert!(
            !c.sim.hist.leak_paid.is_empty(),
            "the entries exist in any case with p_f"
        );
        // what a version-1 file of before the change holds
        c.version = 1;
        c.sim.hist.leak_paid.clear();
        let old = d.join(format!("old_{carter}.ckpt"));
        c.write(&old).unwrap();
        if carter {
            refused(&old, "Carter leak-off in the format before 2026-12-24");
        } else {
            let b = d.join("plain_restarted");
            ok(&restart(&old, &b, &[]));
            assert_same_history(&a, &b, c.sim.t);
            c.version = VERSION + 1;
            let new = d.join("newer.ckpt");
            c.write(&new).unwrap();
            refused(&new, &format!("checkpoint version {}", VERSION + 1));
        }
    }
}
