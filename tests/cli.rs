//! The `monofrac` binary as a user drives it: the KGD toughness verification at the shipped
//! resolution (shortened to 2 s), and bad input that must give a one-line error naming the file
//! and key or line with a non-zero exit code, never a panic. Run in release mode (`cargo test
//! --release`): the debug build of faer is ~12x slower.

mod common;
use common::{monofrac, root, tmp};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `monofrac run cases/kgd_toughness.toml --out DIR -q --set S...`.
fn run_toughness(out: &Path, sets: &[&str]) -> Output {
    let mut args = vec![
        "run",
        "cases/kgd_toughness.toml",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ];
    for s in sets {
        args.extend(["--set", s]);
    }
    monofrac(&args)
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// `monofrac verify WHICH --out OUT --set SETS...` succeeds and each of its `rows` rows in
/// `OUT/DIR/verification.json` meets the KGD targets of issues #2 and #3: 1 % in length and
/// inlet opening, 3 % in net pressure.
fn assert_verify_meets_targets(which: &str, dir: &str, out: &Path, sets: &[&str], rows: usize) {
    let mut args = vec!["verify", which, "--out", out.to_str().unwrap()];
    for s in sets {
        args.extend(["--set", s]);
    }
    let o = monofrac(&args);
    assert!(
        o.status.success(),
        "verify failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        stderr(&o)
    );
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join(dir).join("verification.json")).unwrap(),
    )
    .unwrap();
    let v = v.as_array().unwrap();
    assert_eq!(v.len(), rows);
    for r in v {
        let e = r["rel_error"].as_array().unwrap();
        assert!(
            e[0].as_f64().unwrap() <= 0.01
                && e[1].as_f64().unwrap() <= 0.01
                && e[2].as_f64().unwrap() <= 0.03,
            "{r}"
        );
    }
}

/// The K~ vertex (leak-off dominated, toughness dominated) at the shipped resolution, t = 40 s
/// (l = 10 m, the first of the case's verification times). Targets of issue #3 (1 % in length
/// and inlet opening, 3 % in pressure); `monofrac verify kgd-leakoff` runs to 100 s. The margin
/// is set by the process zone: at l_pz/l = 3 % (40 s) the opening is 0.4-0.9 % low from step to
/// step, the cohesive crack's share of LEFM error (at 20 s, l_pz/l = 4 %, it is 1.2 % low).
#[test]
fn kgd_leakoff_verifies_at_the_shipped_resolution() {
    let out = tmp("kgd-leakoff");
    let sets = [
        "time.end=40.0",
        "time.output_times=[20.0, 40.0]",
        "verify.times=[40.0]",
    ];
    assert_verify_meets_targets("kgd-leakoff", "kgd_leakoff", &out, &sets, 1);
    // every accepted step from 20 s on: the opening within 2 % of the K~ one. The step-to-step
    // scatter of a front that advances element by element is 0.4-1.2 % (process zone); without
    // implicit wetting the step after a burst of the front paid the previous step's leak-off
    // and the opening fell 30 % (7.8 % at 40 s)
    let (e1, k1) = (
        40e9 / (1.0 - 0.25f64.powi(2)),
        4.0 * (2.0 / PI).sqrt() * 0.1e6,
    );
    let mut rd = csv::Reader::from_path(out.join("kgd_leakoff/history.csv")).unwrap();
    let head = rd.headers().unwrap().clone();
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (it, iw) = (col("time_s"), col("inlet_aperture_m"));
    let mut checked = 0;
    for r in rd.records().map(|r| r.unwrap()) {
        let t: f64 = r[it].parse().unwrap();
        if t < 20.0 {
            continue;
        }
        let l = 3e-3 * t.sqrt() / (PI * 6e-4);
        let w_ref = k1 * l.sqrt() / (2f64.sqrt() * e1);
        let w: f64 = r[iw].parse().unwrap();
        assert!(
            (w / w_ref - 1.0).abs() <= 0.02,
            "t = {t}: w0 {w} against {w_ref}"
        );
        checked += 1;
    }
    assert!(checked >= 10, "{checked} steps from 20 s on");
    let s = summary(&out.join("kgd_leakoff"));
    assert!(
        s["mass_balance_error"].as_f64().unwrap().abs() <= 1e-8,
        "{}",
        s["mass_balance_error"]
    );
}

/// The M~ vertex (leak-off and viscosity dominated, K_m = 0.1) at the shipped resolution, to
/// 10 s (l = 3.2 m; `monofrac verify kgd-leakoff-viscosity` runs to 100 s, l = 10 m), against
/// the M~ vertex (the leak-off balance for l, the series constants of `scripts/kgd-vertex-series`
/// for w0 and p0). At 10 s the length and the pressure meet their targets (1 % and 3 %; measured
/// -0.52 % and +1.5 %); the inlet opening does not (measured -3.5 ... -4.0 % with the cubic law's
/// floor, depending on the output times the steps meet; -6.2 % with the offset law before it:
/// the viscous tip at l / h = 39 and the leak-off limiter's band w_c / w0 = 11 %,
/// docs/verification.md; -1.2 % at 100 s), so verify reports a miss (exit 1) and the opening is
/// held to 5 %, the measured error with a margin for step scatter (the offset law fails it).
/// At every step from 1.5 s the cohesive tip follows the leak-off balance: the volume balance
/// gives l_bal = Q0 sqrt(t) / (pi C') (1 - eta) with eta the fraction
/// of the injection the fracture stores (the leak-off vertex has eta -> 0); the tip (the farthest
/// damaged Lobatto point) is quantised to half an element, so it lies within an element of l_bal:
/// on the 100 s run between 0.39 elements ahead and 0.46 behind (with the default leak-off limiter
/// w_c = 1e-6 m, which stalled Newton at the front node, it was 1.37 behind ... 0.59 ahead). A
/// wrong leak-off balance (a missing face, C_L for C', the notch's history) moves the tip by many
/// elements (C_L for C' doubles the length: 40 elements at 10 s).
#[test]
fn kgd_leakoff_viscosity_tip_follows_the_leakoff_balance() {
    let out = tmp("kgd-leakoff-viscosity");
    let o = monofrac(&[
        "verify",
        "kgd-leakoff-viscosity",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "time.end=10",
        "--set",
        "time.output_times=[5.0, 10.0]",
        "--set",
        "verify.times=[10.0]",
    ]);
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "verify failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        stderr(&o)
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("w0 / w*"), "{stdout}");
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("kgd_leakoff_viscosity/verification.json")).unwrap(),
    )
    .unwrap();
    let e = &v[0]["rel_error"];
    let err = |i: usize| e[i].as_f64().unwrap().abs();
    assert!(err(0) <= 0.01, "length error {} at 10 s", err(0));
    assert!(err(1) <= 0.05, "inlet opening error {} at 10 s", err(1));
    assert!(err(2) <= 0.03, "inlet pressure error {} at 10 s", err(2));
    let dir = out.join("kgd_leakoff_viscosity");
    // the 40 m path in 490 elements
    let (q0, cp, h) = (1.13e-2, 3.6e-3, 40.0 / 490.0);
    let mut rd = csv::Reader::from_path(dir.join("history.csv")).unwrap();
    let head = rd.headers().unwrap().clone();
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (it, il, iv, ii) = (
        col("time_s"),
        col("tip_length_m"),
        col("fracture_volume_m3"),
        col("injected_volume_m3"),
    );
    let mut checked = 0;
    for r in rd.records().map(|r| r.unwrap()) {
        let v = |i: usize| r[i].parse::<f64>().unwrap();
        let t = v(it);
        if t < 1.5 {
            continue;
        }
        let eta = v(iv) / v(ii);
        assert!(eta > 0.0 && eta < 0.03, "t = {t}: stored fraction {eta}");
        let l_bal = q0 * t.sqrt() / (PI * cp) * (1.0 - eta);
        let behind = (l_bal - v(il)) / h;
        assert!(
            (-1.0..=1.0).contains(&behind),
            "t = {t}: tip {} m, {behind:.2} elements behind the balance length {l_bal:.4} m",
            v(il)
        );
        checked += 1;
    }
    assert!(checked >= 20, "{checked} steps from 1.5 s");
    let s = summary(&dir);
    assert!(
        s["mass_balance_error"].as_f64().unwrap().abs() <= 1e-8,
        "{}",
        s["mass_balance_error"]
    );
}

/// The K vertex at the shipped resolution, t = 1 and 2 s. Targets of issue #2 (1 % in length
/// and inlet opening, 3 % in pressure); `monofrac verify kgd-toughness` runs the full 5 s.
#[test]
fn kgd_toughness_verifies_at_the_shipped_resolution() {
    let out = tmp("kgd");
    let sets = [
        "time.end=2.0",
        "time.output_times=[1.0, 2.0]",
        "verify.times=[1.0, 2.0]",
    ];
    assert_verify_meets_targets("kgd-toughness", "kgd_toughness", &out, &sets, 2);
    // the run's outputs are there and readable
    for f in [
        "history.csv",
        "summary.json",
        "fields.pvd",
        "aperture_profiles.png",
    ] {
        assert!(out.join("kgd_toughness").join(f).exists(), "missing {f}");
    }
    let s = summary(&out.join("kgd_toughness"));
    assert_eq!(s["status"], "completed");
    assert!(s["mass_balance_error"].as_f64().unwrap().abs() < 1e-8);
    // the network metrics at the top level: one straight tensile wing along S_Hmax (x)
    assert_eq!(s["branch_count"], 1);
    assert_eq!(s["shear_failures"], 0);
    assert!(s["tensile_failures"].as_u64().unwrap() > 0);
    assert!(s["network_length_m"].as_f64().unwrap() > 1.0);
    assert!(s["final_angle_to_shmax_deg"].as_f64().unwrap() < 1e-6);
    assert!((s["tortuosity"].as_f64().unwrap() - 1.0).abs() < 1e-6);
}

fn write_case(dir: &Path, body: &str) -> PathBuf {
    let p = dir.join("case.toml");
    std::fs::write(&p, body).unwrap();
    p
}

fn base_case(mesh: &Path) -> String {
    std::fs::read_to_string(root().join("cases/kgd_toughness.toml"))
        .unwrap()
        .replace(
            "\"../meshes/kgd_half_h015.msh\"",
            &format!("{:?}", mesh.to_str().unwrap()),
        )
}

fn assert_input_error(o: &Output, needles: &[&str]) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "expected exit 2, stderr: {}",
        stderr(o)
    );
    let e = stderr(o);
    assert!(!e.contains("panicked"), "{e}");
    let last = e.lines().last().unwrap_or("");
    for n in needles {
        assert!(last.contains(n), "'{n}' not in error line: {last}");
    }
}

#[test]
fn unknown_key_is_rejected_by_name() {
    let d = tmp("unknown");
    let mesh = root().join("meshes/kgd_half.msh");
    let p = write_case(
        &d,
        &base_case(&mesh).replace("viscosity = 1e-6", "viscosity = 1e-6\nviscosty = 2.0"),
    );
    let o = monofrac(&[
        "run",
        p.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
        "-q",
    ]);
    assert_input_error(&o, &["case.toml", "viscosty"]);
}

#[test]
fn out_of_range_value_names_the_key() {
    let d = tmp("range");
    let o = run_toughness(&d, &["rock.poisson_ratio=0.6"]);
    assert_input_error(&o, &["kgd_toughness.toml", "rock.poisson_ratio"]);
}

#[test]
fn missing_physical_group_is_named() {
    let d = tmp("group");
    let o = run_toughness(&d, &["mesh.fracture_paths=[\"crak\"]"]);
    assert_input_error(&o, &["crak"]);
}

#[test]
fn malformed_mesh_line_is_reported_with_file_and_line() {
    let d = tmp("mesh");
    let good = std::fs::read_to_string(root().join("meshes/kgd_half.msh")).unwrap();
    let mut lines: Vec<&str> = good.lines().collect();
    let at = lines.iter().position(|l| *l == "$Nodes").unwrap() + 3;
    lines[at] = "not-a-number";
    let mesh = d.join("bad.msh");
    std::fs::write(&mesh, lines.join("\n")).unwrap();
    let p = write_case(&d, &base_case(&mesh));
    let o = monofrac(&[
        "run",
        p.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
        "-q",
    ]);
    assert_input_error(&o, &["bad.msh", &format!(":{}", at + 1)]);
}

/// A step that cannot converge exits with the solver code and keeps what was computed.
#[test]
fn failed_step_keeps_the_output() {
    let d = tmp("fail");
    let o = run_toughness(
        &d,
        &["solver.max_newton_iterations=1", "solver.max_step_cuts=0"],
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
    let s = summary(&d);
    assert_eq!(s["status"], "failed");
    // one line naming the case, the failed step and where the output is
    let e = stderr(&o);
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(
        e.contains("kgd_toughness.toml") && e.contains("did not converge"),
        "{e}"
    );
    // what was computed is readable: the history parses, the collection is a complete document
    // listing files that exist
    let (_, cols) = monofrac::output::history::read_history(&d.join("history.csv")).unwrap();
    assert!(!cols[0].is_empty());
    assert_eq!(
        *cols[0].last().unwrap(),
        s["time_reached_s"].as_f64().unwrap()
    );
    let pvd = std::fs::read_to_string(d.join("fields.pvd")).unwrap();
    assert!(pvd.trim_end().ends_with("</VTKFile>"), "{pvd}");
    for f in pvd.split("file=\"").skip(1) {
        let f = &f[..f.find('"').unwrap()];
        assert!(d.join(f).exists(), "{f} listed but missing");
    }
}

/// Carter leak-off: the fluid balance closes (injected = stored + leaked to round-off) and the
/// leaked volume per wing lies between the Carter volume of the initial notch alone, wetted from
/// t = 0 (∫ 2 C_L/√t dt = 4 C_L √t per unit length, both faces), and that of the final wetted
/// length as if it had all been wetted from t = 0. The first step is the shipped case's (0.025 s): from
/// a closed notch with no confinement, much smaller first steps with leak-off do not start
/// (see docs/verification.md).
#[test]
fn carter_leakoff_closes_the_balance_and_is_bounded() {
    let d = tmp("carter");
    let c_l = 3e-6;
    let coefficient = format!("leakoff.carter_coefficient={c_l}");
    let o = run_toughness(
        &d,
        &[
            "leakoff.model=carter",
            &coefficient,
            "time.end=1.0",
            "time.dt_initial=0.025",
            "time.output_times=[1.0]",
            "verify.times=[1.0]",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&d);
    assert!(s["mass_balance_error"].as_f64().unwrap() < 1e-8);
    // volumes are reported for both wings
    let leaked = s["leakoff_volume_m3"].as_f64().unwrap() / 2.0;
    // leak-off acts on whole wetted elements: the wetted length reaches up to one element beyond
    // the cohesive tip; the 1 m notch is rounded down to whole elements
    let h = s["mesh"]["h_fracture_m"].as_f64().unwrap();
    let l_final = s["final_metrics"]["tip_length_m"].as_f64().unwrap() + h;
    let l_notch = (1.0 / h + 1e-9).floor() * h;
    let per_length = 4.0 * c_l * 1.0f64.sqrt();
    assert!(
        leaked > per_length * l_notch && leaked < per_length * l_final,
        "leaked {leaked}, bounds {} .. {}",
        per_length * l_notch,
        per_length * l_final
    );
}

/// `monofrac sweep`: one row per point in sweep.csv with the run's status and metrics, one run
/// folder each, the table's values those of the point's summary.json; twice the rate must give
/// a longer fracture; with `--jobs 2` the same table. A bad key stops the sweep before any run with a one-line input error; a point
/// that cannot converge is recorded as failed and the exit code is 3.
#[test]
fn sweep_runs_every_point_and_tabulates_them() {
    let d = tmp("sweep");
    let out = d.join("s");
    // the shipped toughness case on the coarse line mesh to t = 0.5 s, tables only
    let sweep = |vary: &str, extra: &[&str], out: &Path, flags: &[&str]| {
        let mut args = vec!["sweep", "cases/kgd_toughness.toml", "--vary", vary];
        for s in [
            "mesh.file=../meshes/kgd_half_h03.msh",
            "time.end=0.5",
            "time.output_times=[0.5]",
            "verify.times=[0.5]",
        ]
        .iter()
        .chain(extra)
        {
            args.extend(["--set", s]);
        }
        args.extend(["--out", out.to_str().unwrap(), "-q", "--no-fields"]);
        args.extend(flags);
        monofrac(&args)
    };
    let o = sweep("injection.rate=1e-3,2e-3", &[], &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    let head: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(head[0], "injection.rate");
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let cells = |i: usize| -> Vec<String> { lines[i].split(',').map(String::from).collect() };
    let (a, b) = (cells(1), cells(2));
    assert_eq!(a[col("status")], "completed");
    assert_eq!(b[col("status")], "completed");
    let l = |r: &[String]| r[col("half_length_m")].parse::<f64>().unwrap();
    assert!(l(&b) > l(&a), "{csv}");
    let s = summary(&out.join("injection.rate=2e-3"));
    let own = s["final_metrics"]["half_length_m"].as_f64().unwrap();
    assert!((l(&b) - own).abs() <= 1e-6 * own, "{} vs {own}", l(&b));
    assert!(out.join("sweep.md").exists());

    // two points at once: the same table, in the same order, but for the wall times
    let par = d.join("par");
    let o = sweep("injection.rate=1e-3,2e-3", &[], &par, &["--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv2 = std::fs::read_to_string(par.join("sweep.csv")).unwrap();
    let strip = |c: &str| -> Vec<Vec<String>> {
        c.lines()
            .map(|l| {
                l.split(',')
                    .enumerate()
                    .filter(|(i, _)| *i != col("wall_time_s"))
                    .map(|(_, v)| v.to_string())
                    .collect()
            })
            .collect()
    };
    assert_eq!(strip(&csv), strip(&csv2));

    // a bad key: nothing runs
    let bad = d.join("bad");
    let o = monofrac(&[
        "sweep",
        "cases/kgd_toughness.toml",
        "--vary",
        "injection.rat=1e-3,2e-3",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_input_error(&o, &["injection.rat"]);
    assert!(!bad.join("sweep.csv").exists());

    // the same key varied twice (a grid of a key against itself): nothing runs
    let o = monofrac(&[
        "sweep",
        "cases/kgd_toughness.toml",
        "--vary",
        "injection.rate=1e-3,2e-3",
        "--vary",
        "injection.rate=3e-3",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_input_error(&o, &["--vary injection.rate is given twice"]);
    assert!(!bad.join("sweep.csv").exists());

    // a point that cannot converge (2 Newton iterations allowed, no step cuts): failed row
    let f = d.join("fail");
    let o = sweep(
        "solver.max_newton_iterations=2",
        &["solver.max_step_cuts=0"],
        &f,
        &[],
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let csv = std::fs::read_to_string(f.join("sweep.csv")).unwrap();
    assert!(csv.lines().nth(1).unwrap().contains("failed"), "{csv}");
}

/// `--schedule FILE`: named combinations, one point each, labelled by name; a second sweep into
/// the same folder reuses the finished points (an interrupted sweep resumes) unless `--fresh`,
/// and a changed override reruns that point only; a schedule with an unknown key stops before
/// any run.
#[test]
fn sweep_schedule_runs_named_points_and_resumes() {
    let d = tmp("schedule");
    let sched = d.join("s.toml");
    std::fs::write(
        &sched,
        "[[schedule]]\nname = \"slow\"\nset = { \"injection.rate\" = 1e-3 }\n\n\
         [[schedule]]\nname = \"fast\"\nset = { \"injection.rate\" = 2e-3, \"fluid.viscosity\" = 1e-6 }\n",
    )
    .unwrap();
    let out = d.join("out");
    let sweep = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "cases/kgd_toughness.toml",
            "--schedule",
            sched.to_str().unwrap(),
        ];
        for s in [
            "mesh.file=../meshes/kgd_half_h03.msh",
            "time.end=0.5",
            "time.output_times=[0.5]",
            "verify.times=[0.5]",
        ] {
            args.extend(["--set", s]);
        }
        args.extend(["--out", out.to_str().unwrap(), "-q", "--no-fields"]);
        args.extend(extra);
        monofrac(&args)
    };
    let o = sweep(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(
        lines[0].starts_with("schedule,injection.rate,fluid.viscosity,status"),
        "{csv}"
    );
    let cells = |i: usize| -> Vec<&str> { lines[i].split(',').collect() };
    let num = |c: &str| c.parse::<f64>().unwrap();
    let (a, b) = (cells(1), cells(2));
    assert_eq!((a[0], a[2], a[3]), ("slow", "", "completed"), "{csv}");
    assert_eq!((b[0], b[3]), ("fast", "completed"), "{csv}");
    assert_eq!(
        (num(a[1]), num(b[1]), num(b[2])),
        (1e-3, 2e-3, 1e-6),
        "{csv}"
    );
    assert!(out.join("slow/summary.json").exists() && out.join("fast/summary.json").exists());

    // again: nothing runs, the same table
    let o = sweep(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let so = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(
        so.matches("finished earlier, not run again").count(),
        2,
        "{so}"
    );
    assert_eq!(std::fs::read_to_string(out.join("sweep.csv")).unwrap(), csv);

    // a changed base override makes both stale; --fresh reruns even unchanged ones
    let o = sweep(&["--set", "cohesive.stiffness_factor=500"]);
    let so = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success() && !so.contains("finished earlier"),
        "{so}"
    );
    let o = sweep(&["--set", "cohesive.stiffness_factor=500", "--fresh"]);
    let so = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success() && !so.contains("finished earlier"),
        "{so}"
    );

    // an unknown key in the schedule: exit 2 naming it, nothing written
    let bad = d.join("bad.toml");
    std::fs::write(
        &bad,
        "[[schedule]]\nname = \"x\"\nset = { \"injection.rat\" = 1e-3 }\n",
    )
    .unwrap();
    let bad_out = d.join("bad_out");
    let o = monofrac(&[
        "sweep",
        "cases/kgd_toughness.toml",
        "--schedule",
        bad.to_str().unwrap(),
        "--out",
        bad_out.to_str().unwrap(),
    ]);
    assert_input_error(&o, &["injection.rat", "point x"]);
    assert!(!bad_out.join("sweep.csv").exists());
}

/// Starts the binary with `args` and sends it SIGTERM once the file `watch` has at least `rows`
/// lines; returns its output.
fn terminate_when(args: &[&str], watch: &Path, rows: usize) -> Output {
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_monofrac"))
        .args(args)
        .current_dir(root())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(watch).map_or(0, |t| t.lines().count()) < rows {
        assert!(
            t0.elapsed().as_secs() < 120,
            "{} never grew",
            watch.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    child.wait_with_output().unwrap()
}

/// SIGTERM (a scheduler's time limit) or Ctrl-C in the middle of a run: the step in progress is
/// abandoned, the output up to the last converged step is written as on a failure (history,
/// complete field collection, a checkpoint, summary.json with status "interrupted"), the exit
/// code is 128 + 15, and the run continues from the checkpoint to the end.
#[test]
fn a_stop_signal_keeps_the_output_and_the_run_continues_from_it() {
    let d = tmp("sigterm");
    let ds = d.to_str().unwrap();
    let o = terminate_when(
        &[
            "run",
            "cases/kgd_viscosity_short.toml",
            "--out",
            ds,
            "-q",
            "--checkpoint-every",
            "1000",
        ],
        &d.join("history.csv"),
        4,
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(143), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(
        e.contains("kgd_viscosity_short.toml")
            && e.contains("interrupted by SIGTERM")
            && e.contains("--restart"),
        "{e}"
    );
    let s = summary(&d);
    assert_eq!(s["status"], "interrupted", "{s}");
    let reached = s["time_reached_s"].as_f64().unwrap();
    assert!(reached > 0.0 && reached < s["time_end_s"].as_f64().unwrap());
    let (_, cols) = monofrac::output::history::read_history(&d.join("history.csv")).unwrap();
    // the last history row is the state reached (history.csv prints 11 significant digits)
    let last = *cols[0].last().unwrap();
    assert!(
        (last - reached).abs() <= 1e-10 * reached,
        "history ends at {last}, summary at {reached}"
    );
    let pvd = std::fs::read_to_string(d.join("fields.pvd")).unwrap();
    assert!(pvd.trim_end().ends_with("</VTKFile>"), "{pvd}");
    // the checkpoint of the interrupted state (none was due every 1000 steps) continues it
    let ck: Vec<PathBuf> = std::fs::read_dir(d.join("checkpoints"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(ck.len(), 1, "{ck:?}");
    let o = monofrac(&["run", "--restart", ck[0].to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&d);
    assert_eq!(s["status"], "completed");
    assert_eq!(s["time_reached_s"], s["time_end_s"]);
}

/// `monofrac sweep cases/kgd_viscosity_short.toml --vary VARY` over the first 4 s into `out`, quiet,
/// without fields, with `extra` options.
fn short_viscosity_sweep(vary: &str, out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "sweep",
        "cases/kgd_viscosity_short.toml",
        "--vary",
        vary,
        "--set",
        "time.end=4",
        "--set",
        "time.output_times=[4]",
        "--set",
        "verify.times=[4]",
        "--out",
        out.to_str().unwrap(),
        "-q",
        "--no-fields",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

/// A sweep stopped by SIGTERM starts no further point, tabulates the interrupted one as such
/// and exits with 143; the same command afterwards runs the interrupted point again and then
/// the rest, instead of taking the interrupted one as finished.
#[test]
fn an_interrupted_sweep_resumes_with_the_interrupted_point() {
    let d = tmp("sweep-sigterm");
    let out = d.join("out");
    let args = short_viscosity_sweep("injection.rate=1e-3,1.2e-3", &out, &["--jobs", "1"]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let first = out.join("injection.rate=1e-3");
    let o = terminate_when(&args, &first.join("history.csv"), 4);
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(stderr(&o).contains("sweep interrupted by SIGTERM"));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2, "one point tabulated: {csv}");
    assert!(csv.contains(",interrupted,"), "{csv}");
    let o = monofrac(&args);
    let so = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!so.contains("finished earlier"), "{so}");
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.matches(",completed,").count(), 2, "{csv}");
}

/// `monofrac converge --meshes`: one rung per mesh (Terzaghi on the coarse and the shipped
/// mesh, same steps), the finer rung has the smaller pressure-profile error (P1 pressure, h
/// 0.16 → 0.04 m: the Linf error of the profile falls with h; measured 0.98 → 0.35 %), a second
/// ladder into the same folder reuses both rungs (same table), a changed override reruns them,
/// and a single mesh or a missing one is a one-line error with exit code 2.
#[test]
fn converge_over_a_list_of_meshes_resumes_finished_rungs() {
    let out = tmp("converge-meshes");
    let o = out.to_str().unwrap();
    let meshes = "meshes/terzaghi_coarse.msh,meshes/terzaghi.msh";
    let args = [
        "converge",
        "cases/terzaghi.toml",
        "--meshes",
        meshes,
        "--in",
        "space",
        "--out",
        o,
    ];
    let r1 = monofrac(&args);
    assert!(r1.status.success(), "{}", stderr(&r1));
    let csv = std::fs::read_to_string(out.join("converge.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0][1], "meshes/terzaghi_coarse.msh");
    let h: Vec<f64> = rows.iter().map(|r| r[3].parse().unwrap()).collect();
    let e: Vec<f64> = rows.iter().map(|r| r[8].parse().unwrap()).collect();
    assert!(h[1] < 0.5 * h[0], "h {h:?}");
    assert!(e[1] < e[0], "pressure-profile errors {e:?}");
    assert!(out.join("error_vs_time.png").exists());
    let r2 = monofrac(&args);
    assert!(r2.status.success(), "{}", stderr(&r2));
    assert_eq!(stderr(&r2).matches("not run again").count(), 2);
    assert_eq!(
        std::fs::read_to_string(out.join("converge.md")).unwrap(),
        String::from_utf8_lossy(&r1.stdout)
            .trim_end()
            .trim_end_matches(&format!("written: {}", out.join("converge.md").display()))
            .trim_end()
            .to_string()
            + "\n"
    );
    let mut changed = args.to_vec();
    changed.extend(["--set", "fluid.viscosity=2e-3"]);
    let r3 = monofrac(&changed);
    assert!(r3.status.success(), "{}", stderr(&r3));
    assert_eq!(stderr(&r3).matches("not run again").count(), 0);
    for bad in [
        "meshes/terzaghi.msh",
        "meshes/terzaghi_coarse.msh,meshes/nope.msh",
    ] {
        let r = monofrac(&[
            "converge",
            "cases/terzaghi.toml",
            "--meshes",
            bad,
            "--out",
            o,
        ]);
        assert_eq!(r.status.code(), Some(2), "{bad}: {}", stderr(&r));
        let e = stderr(&r);
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(!e.contains("panicked"), "{e}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `sweep --checkpoint-every N`: a point stopped by SIGTERM leaves a checkpoint of its last
/// converged step, and the same command continues it from there instead of from t = 0; a
/// restart repeats the uninterrupted run bit for bit (tests/restart.rs), so the continued
/// point's row equals that of an uninterrupted sweep in every column but the wall time and the
/// Newton iterations, which include those of the attempt the signal abandoned.
#[test]
fn an_interrupted_sweep_continues_its_point_from_the_checkpoint() {
    let d = tmp("sweep-ckpt");
    let args = |out: &Path| {
        short_viscosity_sweep("injection.rate=1e-3", out, &["--checkpoint-every", "1000"])
    };
    let (out, whole) = (d.join("stopped"), d.join("whole"));
    let a = args(&out);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    let point = out.join("injection.rate=1e-3");
    let o = terminate_when(&a, &point.join("history.csv"), 6);
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(point.join("checkpoints").read_dir().unwrap().count() >= 1);
    let o = monofrac(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    let so = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(so.contains("continuing from"), "{so}");
    let b = args(&whole);
    let b: Vec<&str> = b.iter().map(String::as_str).collect();
    let o = monofrac(&b);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = |dir: &Path| -> (Vec<String>, Vec<String>) {
        let t = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
        let mut l = t.lines();
        let head: Vec<String> = l.next().unwrap().split(',').map(String::from).collect();
        let row: Vec<String> = l.next().unwrap().split(',').map(String::from).collect();
        (head, row)
    };
    let ((head, r1), (_, r2)) = (rows(&out), rows(&whole));
    assert_eq!(
        r1[head.iter().position(|h| h == "status").unwrap()],
        "completed"
    );
    let differ: Vec<String> = head
        .iter()
        .enumerate()
        .filter(|(k, h)| {
            !matches!(h.as_str(), "wall_time_s" | "newton_iterations") && r1[*k] != r2[*k]
        })
        .map(|(k, h)| format!("{h}: {} vs {}", r1[k], r2[k]))
        .collect();
    assert!(differ.is_empty(), "{differ:?}");
    // the iterations count the work done, the abandoned attempt's included (at most one
    // attempt's worth: solver.max_newton_iterations = 25)
    let it = head.iter().position(|h| h == "newton_iterations").unwrap();
    let (i1, i2): (usize, usize) = (r1[it].parse().unwrap(), r2[it].parse().unwrap());
    assert!(
        i1 >= i2 && i1 <= i2 + 25,
        "Newton iterations {i1} continued, {i2} whole"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// `monofrac verify sneddon`: the static notch of `cases/sneddon.toml` against Sneddon's
/// pressurised crack, on its mesh (h = 0.1 m, ℓ/h = 24) and on the rung at h = 0.2 m. Analysis:
/// P2 elements at an unenriched square-root tip converge in energy as h^½, so the compliance of
/// the crack, and with it the inlet pressure at a given volume and the inlet opening, as h
/// (measured 0.78 / 0.37 % at h = 0.1 m, 1.56 / 0.76 % at 0.2 m, 0.42 / 0.19 % at 0.05 m:
/// docs/verification.md "Sneddon"). Asserted: the discrete crack is the stiffer one (errors
/// positive), p0 within 1 % and w0 within 0.5 % at h = 0.1 m (the measured errors with ~30 %
/// margin: they belong to the mesh and the element, the same at 0.5, 1, 2 and 4 s to 0.02 %),
/// and an observed order in h of at least 0.8 in both. The length is the meshed notch exactly
/// (the path never fails).
#[test]
fn sneddon_crack_converges_at_first_order() {
    let out = tmp("sneddon");
    let errs = |mesh: Option<&str>, dir: &Path| {
        let mut args = vec!["verify", "sneddon", "--out", dir.to_str().unwrap()];
        let set;
        if let Some(m) = mesh {
            set = format!("mesh.file=\"../meshes/{m}\"");
            args.extend(["--set", &set]);
        }
        let o = monofrac(&args);
        assert!(o.status.success(), "verify sneddon failed: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("sneddon/verification.json")).unwrap(),
        )
        .unwrap();
        let r = &v.as_array().unwrap()[1];
        let f = |k: &str, i: usize| r[k][i].as_f64().unwrap();
        assert!(
            (f("numeric", 0) - f("analytic", 0)).abs() < 1e-4,
            "the notch grew or moved: {r}"
        );
        // signed errors of w0 and p0
        [1, 2].map(|i| f("numeric", i) / f("analytic", i) - 1.0)
    };
    let fine = errs(None, &out.join("h01"));
    // the summary names the build that made it
    assert_eq!(
        summary(&out.join("h01/sneddon"))["monofrac_version"],
        monofrac::BUILD
    );
    let coarse = errs(Some("kgd_half_gr025_h02.msh"), &out.join("h02"));
    assert!(
        fine[0] > 0.0 && fine[1] > 0.0,
        "the crack is not the stiffer: {fine:?}"
    );
    assert!(
        fine[0] <= 0.005 && fine[1] <= 0.01,
        "h = 0.1 m: w0, p0 errors {fine:?}"
    );
    for i in 0..2 {
        let order = (coarse[i] / fine[i]).log2();
        assert!(
            order >= 0.8,
            "order {order} (errors {coarse:?} at h = 0.2, {fine:?} at 0.1)"
        );
    }
}

/// `monofrac verify kgd-viscosity` (the M vertex with `fracture.tip_asymptote = "viscous"`,
/// cases/kgd_viscosity.toml: h = 0.16 m on the path, R = 800 m) to 100 s instead of 200 s
/// (ℓ/h = 40–120). Measured (2026-12-25, the asymptote matched at the element's centre): ℓ, w0,
/// p0 within 0.42 / 0.18 / 0.50 % at every time; on the same mesh to 200 s the match at one
/// element length (the first version) gives 1.13 / 0.64 / 1.38 %, and without the tip asymptote
/// the crack is 6.3 % long at 20 s and 3.4 % at 100 s, the O((h/ℓ)^0.6) error of a cohesive tip
/// that cannot carry the viscous suction (docs/verification.md "M vertex").
/// Asserted: the 1 % in ℓ and w0, and 1 % (not the 3 %) in p0: in this domain
/// the clamped boundary no longer stiffens the crack (at R = 200 m it added 0.5 % at 80 s and
/// 2.4 % at ℓ = 30 m), so the pressure carries the same tip error as the length (the first
/// version's 1.38 % above would fail it). The space error of the match (−1.43 % in ℓ with steps of at
/// most 0.1 s) and the time error of the case's steps (about +1.5 %) partly cancel: the test
/// guards the shipped combination, not either alone.
#[test]
fn m_vertex_with_the_tip_asymptote_to_100_s() {
    let out = tmp("kgd-viscosity-tip");
    let o = monofrac(&[
        "verify",
        "kgd-viscosity",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "time.end=100",
        "--set",
        "time.output_times=[20, 40, 60, 80, 100]",
        "--set",
        "verify.times=[20, 40, 60, 80, 100]",
    ]);
    // exit 1 where a 1 % target is missed on this coarse rung; the table is written either way
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(1),
        "verify failed: {}",
        stderr(&o)
    );
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("kgd_viscosity/verification.json")).unwrap(),
    )
    .unwrap();
    let v = v.as_array().unwrap();
    assert_eq!(v.len(), 5);
    for r in v {
        let e = r["rel_error"].as_array().unwrap();
        let e = [0, 1, 2].map(|i| e[i].as_f64().unwrap());
        assert!(e[0] <= 0.01 && e[1] <= 0.01 && e[2] <= 0.01, "{r}");
    }
}

/// `--version` names the build: the crate version and, in a git checkout, the commit
/// (`+changes` when the binary's sources differ from it; build.rs).
#[test]
fn version_names_the_build() {
    let o = monofrac(&["--version"]);
    assert!(o.status.success());
    let v = String::from_utf8_lossy(&o.stdout).trim().to_string();
    assert_eq!(v, format!("monofrac {}", monofrac::BUILD));
    assert!(
        monofrac::BUILD.starts_with(env!("CARGO_PKG_VERSION")),
        "{v}"
    );
    if root().join(".git").exists() {
        assert!(monofrac::BUILD.contains(" (git "), "{v}");
    }
}
