//! `monofrac stress-test`: stiff and extreme scenes built from the shipped cases by overrides.
//!
//! Each scene runs as its own `monofrac run` process (a panic or a stall in one scene cannot
//! take the suite down; a wall-time limit catches a silent stall) and is judged:
//! - **converged**: completed, |mass balance| ≤ 1e-8 at every step, no spurious extremum of
//!   p_f or p_m ([`crate::stability`]), no non-finite value;
//! - **stopped cleanly**: exit code 3 (a step that cannot converge) with a one-line message, a
//!   readable `history.csv` and `summary.json` with status "failed";
//! - **FAIL**: anything else (a panic, another exit code, a balance or oscillation violation, no
//!   output, the wall-time limit).
//!
//! `--quick` shortens every scene (coarse meshes, short end times) so the suite runs in the test
//! suite; the full suite runs the scenes on the shipped resolutions.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde::Serialize;

use crate::metrics::median;
use crate::output::history::read_history;
use crate::output::plot::{line_plot, PlotSpec, Series, SeriesStyle};

/// One scene: a shipped case and overrides.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: &'static str,
    /// What the scene stresses (for the table).
    pub what: &'static str,
    pub case: &'static str,
    pub sets: Vec<String>,
    /// A control scene that must be flagged by the oscillation check (proves the check works).
    pub control: bool,
}

/// Result of one scene.
#[derive(Clone, Debug, Default, Serialize)]
pub struct SceneResult {
    pub name: String,
    pub what: String,
    pub verdict: String,
    pub status: String,
    pub reason: String,
    pub exit_code: i32,
    pub wall_s: f64,
    pub time_reached_s: f64,
    pub time_end_s: f64,
    pub steps: usize,
    pub step_cuts: usize,
    pub newton_median: f64,
    pub newton_max: f64,
    pub residual_u_max: f64,
    pub residual_pf_max: f64,
    pub residual_pm_max: f64,
    pub mass_balance_max: f64,
    pub pf_extrema: usize,
    pub pm_extrema: usize,
}

const K: &str = "cases/kgd_toughness.toml";
const M: &str = "cases/kgd_viscosity_short.toml";
const KL: &str = "cases/kgd_leakoff.toml";
const T: &str = "cases/terzaghi.toml";
const MD: &str = "cases/mandel.toml";
const F: &str = "cases/kgd_free.toml";
const R: &str = "cases/reorientation.toml";

fn sets(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// Overrides that shorten a case for `--quick`.
fn quick_sets(case: &str) -> Vec<String> {
    match case {
        K => sets(&[
            "time.end=0.4",
            "time.output_times=[0.4]",
            "verify.times=[0.4]",
        ]),
        M => sets(&[
            "time.end=1.0",
            "time.output_times=[1.0]",
            "verify.times=[1.0]",
        ]),
        KL => sets(&[
            "time.end=4.0",
            "time.output_times=[4.0]",
            "verify.times=[4.0]",
        ]),
        T => sets(&[
            "mesh.file=\"../meshes/terzaghi_coarse.msh\"",
            "time.end=1300",
            "time.output_times=[1300]",
            "verify.times=[1300]",
        ]),
        F => sets(&[
            "time.end=1.0",
            "time.output_times=[1.0]",
            "verify.times=[1.0]",
        ]),
        R => sets(&[
            "mesh.file=\"../meshes/reorientation_small.msh\"",
            "time.end=0.8",
            "time.output_times=[0.8]",
        ]),
        MD => sets(&[
            "mesh.file=\"../meshes/mandel_coarse.msh\"",
            "time.end=13",
            "time.output_times=[13]",
            "verify.times=[13]",
        ]),
        _ => Vec::new(),
    }
}

/// Matrix flow added to a KGD case, with coupled leak-off.
fn coupled(k: &str) -> Vec<String> {
    vec![
        format!("rock.permeability={k}"),
        "rock.biot_coefficient=0.7".into(),
        "rock.biot_modulus=20e9".into(),
        "leakoff.model=\"coupled\"".into(),
    ]
}

/// The scene matrix (the order of the table).
pub fn scenes() -> Vec<Scene> {
    let s = |name, what, case, v: Vec<String>| Scene {
        name,
        what,
        case,
        sets: v,
        control: false,
    };
    let fixed_dt = |dt: &str, end: &str| {
        vec![
            format!("time.dt_initial={dt}"),
            format!("time.dt_max={dt}"),
            "time.growth=1.0".into(),
            format!("time.end={end}"),
            format!("time.output_times=[{end}]"),
            format!("verify.times=[{end}]"),
        ]
    };
    let mut v = vec![
        s(
            "stiff-10",
            "cohesive stiffness 10 E'/h",
            K,
            sets(&["cohesive.stiffness_factor=10"]),
        ),
        s(
            "stiff-1e4",
            "cohesive stiffness 1e4 E'/h",
            K,
            sets(&["cohesive.stiffness_factor=1e4"]),
        ),
        s(
            "visc-1e-4",
            "viscosity 1e-4 Pa s",
            M,
            sets(&["fluid.viscosity=1e-4"]),
        ),
        s(
            "visc-1e-4-error-control",
            "viscosity 1e-4 Pa s, time.error_tolerance 1e-3",
            M,
            sets(&["fluid.viscosity=1e-4", "time.error_tolerance=1e-3"]),
        ),
        s(
            "cavitation-m-2.5",
            "M case at S = 2.5 MPa, steps <= 0.01 s: the tip suction would put the fluid in tension; fluid.cavitation_pressure = 0 leaves a cavity (fluid lag) instead (without it: stops at 8.86 s)",
            M,
            sets(&[
                "stress.shmin_compressive=2.5e6",
                "stress.shmax_compressive=2.5e6",
                "time.dt_max=0.01",
                "fluid.cavitation_pressure=0",
            ]),
        ),
        s(
            "cavitation-m-1",
            "M case at S = 1 MPa (t_om = 136 s): a fluid lag of a quarter of the length behind the tip, at fluid.cavitation_pressure = 0 (without it: stops at 0.87 s)",
            M,
            sets(&[
                "stress.shmin_compressive=1e6",
                "stress.shmax_compressive=1e6",
                "fluid.cavitation_pressure=0",
            ]),
        ),
        s(
            "tip-asymptote-m",
            "M case with fracture.tip_asymptote = \"viscous\": the apparent toughness of the M asymptote ahead of the tip (K_Ic × 19 at 20 s)",
            M,
            sets(&["fracture.tip_asymptote=\"viscous\""]),
        ),
        s(
            "tip-asymptote-visc-1",
            "the same at viscosity 1 Pa s (gel): K_app/K_Ic grows as μ^(1/3)",
            M,
            sets(&["fracture.tip_asymptote=\"viscous\"", "fluid.viscosity=1.0"]),
        ),
        s(
            "visc-1",
            "viscosity 1 Pa s (gel)",
            M,
            sets(&["fluid.viscosity=1.0"]),
        ),
        s(
            "visc-1-stress",
            "viscosity 1 Pa s, S_hmin 10 MPa",
            M,
            sets(&[
                "fluid.viscosity=1.0",
                "stress.shmin_compressive=10e6",
                "stress.shmax_compressive=10e6",
            ]),
        ),
        s(
            "perm-1e-22-terzaghi",
            "k = 1e-22 m² (undrained throughout)",
            T,
            sets(&["rock.permeability=1e-22"]),
        ),
        s(
            "perm-1e-12-terzaghi",
            "k = 1e-12 m² (drains in the first steps)",
            T,
            sets(&["rock.permeability=1e-12"]),
        ),
        s(
            "perm-1e-22-mandel",
            "k = 1e-22 m²",
            MD,
            sets(&["rock.permeability=1e-22"]),
        ),
        s(
            "perm-1e-22-kgd",
            "KGD, coupled leak-off, k = 1e-22 m²",
            K,
            coupled("1e-22"),
        ),
        s(
            "perm-1e-12-kgd",
            "KGD, coupled leak-off, k = 1e-12 m²",
            K,
            coupled("1e-12"),
        ),
        s(
            "nu-0.495-kgd",
            "Poisson 0.495",
            K,
            sets(&["rock.poisson_ratio=0.495"]),
        ),
        s(
            "nu-0.495-mandel",
            "Poisson 0.495, poroelastic",
            MD,
            sets(&["rock.poisson_ratio=0.495"]),
        ),
        s(
            "mb-1e20-terzaghi",
            "Biot modulus 1e20 Pa, alpha = 1 (incompressible)",
            T,
            sets(&["rock.biot_modulus=1e20", "rock.biot_coefficient=1.0"]),
        ),
        s(
            "mb-1e20-mandel",
            "Biot modulus 1e20 Pa, alpha = 1 (incompressible)",
            MD,
            sets(&["rock.biot_modulus=1e20", "rock.biot_coefficient=1.0"]),
        ),
        s(
            "dt-1e-6-terzaghi",
            "fixed dt = 1e-6 s",
            T,
            fixed_dt("1e-6", "2e-4"),
        ),
        s(
            "dt-1e3-terzaghi",
            "fixed dt = 1e3 s",
            T,
            fixed_dt("1e3", "13000"),
        ),
        s(
            "dt-65-mandel",
            "fixed dt = 65 s (t* = 0.5)",
            MD,
            fixed_dt("65", "130"),
        ),
        s(
            "dt-1e-6-kgd",
            "adaptive from dt = 1e-6 s",
            K,
            sets(&["time.dt_initial=1e-6"]),
        ),
        s("dt-0.2-kgd", "fixed dt = 0.2 s", K, fixed_dt("0.2", "1.0")),
        s(
            "sdiff-0",
            "S_hmin = S_Hmax = 10 MPa",
            K,
            sets(&[
                "stress.shmin_compressive=10e6",
                "stress.shmax_compressive=10e6",
            ]),
        ),
        s(
            "sdiff-30",
            "S_Hmax - S_hmin = 30 MPa",
            K,
            sets(&[
                "stress.shmin_compressive=5e6",
                "stress.shmax_compressive=35e6",
            ]),
        ),
        s(
            "rate-1e-5",
            "injection 1e-5 m²/s (x0.01)",
            K,
            sets(&["injection.rate=1e-5"]),
        ),
        s(
            "rate-1e-1",
            "injection 1e-1 m²/s (x100)",
            K,
            sets(&["injection.rate=1e-1"]),
        ),
        s(
            "tough-1e4",
            "K_Ic = 1e4 Pa m^0.5, sigma_t = 0.1 MPa (K_m = 0.09: near zero)",
            K,
            sets(&[
                "cohesive.fracture_toughness=1e4",
                "cohesive.tensile_strength=1e5",
            ]),
        ),
        s(
            "tough-1e4-visc",
            "as tough-1e4, damage viscosity 1e-3 s (Gao-Bower regularisation)",
            K,
            sets(&[
                "cohesive.fracture_toughness=1e4",
                "cohesive.tensile_strength=1e5",
                "cohesive.viscosity=1e-3",
            ]),
        ),
        s(
            "free-path",
            "fracture path chosen among the edges of an unstructured zone (coarse)",
            F,
            sets(&[
                "mesh.file=\"../meshes/kgd_free_coarse.msh\"",
                "cohesive.tensile_strength=0.5e6",
            ]),
        ),
        s(
            "tough-1e8",
            "K_Ic = 1e8 Pa m^0.5 (no growth)",
            K,
            sets(&["cohesive.fracture_toughness=1e8"]),
        ),
        s(
            "leak-stall",
            "Carter C_L = 1e-2 (stalls)",
            K,
            sets(&[
                "leakoff.model=\"carter\"",
                "leakoff.carter_coefficient=1e-2",
            ]),
        ),
        s(
            "leak-stall-ktilde",
            "K~ case with C_L x10",
            KL,
            sets(&["leakoff.carter_coefficient=3e-3"]),
        ),
        s(
            "graded-kgd",
            "mesh size ratio 1333 (0.03 m to 40 m)",
            K,
            sets(&["mesh.file=\"../meshes/kgd_half_graded.msh\""]),
        ),
        s(
            "graded-visc",
            "graded mesh, viscosity 0.1 Pa s",
            M,
            sets(&["mesh.file=\"../meshes/kgd_half_graded.msh\""]),
        ),
        s(
            "undrained-terzaghi",
            "k = 1e-19, dt/T_c = 1e-5 (undrained first step)",
            T,
            sets(&["rock.permeability=1e-19"]),
        ),
        s(
            "coupled-nu-0.495",
            "coupled leak-off, Poisson 0.495",
            K,
            [coupled("1e-18"), sets(&["rock.poisson_ratio=0.495"])].concat(),
        ),
        s(
            "pore-near-closure",
            "pore pressure 2.9 MPa on the faces of intact interfaces under 3 MPa closure (0.1 MPa effective compression at rest), coupled leak-off",
            K,
            [
                coupled("1e-17"),
                sets(&[
                    "stress.shmin_compressive=3e6",
                    "stress.shmax_compressive=3e6",
                    "pore_pressure.initial=2.9e6",
                ]),
            ]
            .concat(),
        ),
        s(
            "reorientation",
            "45° notch in a fracturable zone, S_Hmax − S_hmin = 2 MPa: the notch slips, its wings kink towards S_Hmax",
            R,
            Vec::new(),
        ),
        s(
            "reorientation-on-demand",
            "the reorientation notch with the zone's interfaces inserted on demand (faces tied until reached)",
            R,
            sets(&["mesh.insertion=\"on_demand\""]),
        ),
        s(
            "free-path-on-demand",
            "the free path (coarse) with interfaces inserted on demand: unknowns renumbered as the crack goes",
            F,
            sets(&[
                "mesh.file=\"../meshes/kgd_free_coarse.msh\"",
                "cohesive.tensile_strength=0.5e6",
                "mesh.insertion=\"on_demand\"",
            ]),
        ),
    ];
    v.push(Scene {
        name: "control-unstabilized",
        what: "control: Terzaghi without pressure stabilisation (must be flagged)",
        case: T,
        sets: sets(&[
            "solver.pressure_stabilization=false",
            "rock.permeability=1e-19",
        ]),
        control: true,
    });
    v
}

/// Runs the scenes (those whose name contains `only`, if given) into `out`.
pub fn run_stress(
    exe: &Path,
    root: &Path,
    out: &Path,
    quick: bool,
    only: Option<&str>,
    wall_limit: Duration,
) -> Result<Vec<SceneResult>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: cannot create: {e}", out.display()))?;
    let mut results = Vec::new();
    let list: Vec<Scene> = scenes()
        .into_iter()
        .filter(|s| only.is_none_or(|o| s.name.contains(o)))
        .collect();
    if list.is_empty() {
        return Err(format!("--only {only:?}: no scene matches"));
    }
    for (i, sc) in list.iter().enumerate() {
        let dir = out.join(sc.name);
        let _ = std::fs::remove_dir_all(&dir);
        let mut args: Vec<String> = vec![
            "run".into(),
            sc.case.into(),
            "--out".into(),
            dir.to_string_lossy().into_owned(),
            "-q".into(),
            "--set".into(),
            "output.figures=false".into(),
        ];
        let mut all_sets = if quick {
            quick_sets(sc.case)
        } else {
            Vec::new()
        };
        all_sets.extend(sc.sets.iter().cloned());
        for s in &all_sets {
            args.push("--set".into());
            args.push(s.clone());
        }
        // stderr goes to a file: a pipe read only after the exit would fill up and hang a
        // chatty run (MONOFRAC_DEBUG)
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
        let err_path = dir.join("stderr.txt");
        let err_file = std::fs::File::create(&err_path)
            .map_err(|e| format!("{}: cannot create: {e}", err_path.display()))?;
        let t0 = Instant::now();
        let mut child = Command::new(exe)
            .args(&args)
            .current_dir(root)
            .stdout(Stdio::null())
            .stderr(err_file)
            .spawn()
            .map_err(|e| format!("{}: cannot start: {e}", exe.display()))?;
        let mut timed_out = false;
        let status = loop {
            if let Some(st) = child.try_wait().map_err(|e| e.to_string())? {
                break Some(st);
            }
            if t0.elapsed() > wall_limit {
                let _ = child.kill();
                let _ = child.wait();
                timed_out = true;
                break None;
            }
            std::thread::sleep(Duration::from_millis(50));
        };
        let wall = t0.elapsed().as_secs_f64();
        let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
        let r = judge(
            sc,
            &dir,
            status.and_then(|s| s.code()),
            timed_out,
            &stderr,
            wall,
        );
        eprintln!(
            "[{:2}/{}] {:24} {:16} {:6.1} s  steps {:5}  cuts {:3}  Newton med/max {:4.1}/{:3.0}  {}",
            i + 1,
            list.len(),
            r.name,
            r.verdict,
            r.wall_s,
            r.steps,
            r.step_cuts,
            r.newton_median,
            r.newton_max,
            if r.reason.is_empty() { "" } else { &r.reason }
        );
        results.push(r);
    }
    write_tables(out, &results, quick)?;
    Ok(results)
}

fn judge(
    sc: &Scene,
    dir: &Path,
    code: Option<i32>,
    timed_out: bool,
    stderr: &str,
    wall: f64,
) -> SceneResult {
    let mut r = SceneResult {
        name: sc.name.into(),
        what: sc.what.into(),
        exit_code: code.unwrap_or(-1),
        wall_s: wall,
        ..Default::default()
    };
    let mut problems: Vec<String> = Vec::new();
    if timed_out {
        problems.push(format!("wall-time limit ({wall:.0} s)"));
    }
    if stderr.contains("panicked") {
        problems.push("panic".into());
    }
    let summary: Option<serde_json::Value> = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    match &summary {
        Some(s) => {
            r.status = s["status"].as_str().unwrap_or("?").into();
            r.time_reached_s = s["time_reached_s"].as_f64().unwrap_or(0.0);
            r.time_end_s = s["time_end_s"].as_f64().unwrap_or(0.0);
            r.steps = s["steps"].as_u64().unwrap_or(0) as usize;
            r.step_cuts = s["rejected_steps"].as_u64().unwrap_or(0) as usize;
            r.pf_extrema = s["stability"]["pf_extrema"].as_u64().unwrap_or(0) as usize;
            r.pm_extrema = s["stability"]["pm_extrema"].as_u64().unwrap_or(0) as usize;
            if s["stability"]["nonfinite"].as_bool() == Some(true) {
                problems.push("non-finite state".into());
            }
        }
        None if !timed_out => problems.push("no readable summary.json".into()),
        None => {}
    }
    match read_history(&dir.join("history.csv")) {
        Ok((head, cols)) => {
            let col = |n: &str| head.iter().position(|h| h == n).map(|i| &cols[i]);
            if let Some(c) = col("newton_iters") {
                // the first row is the initial state
                let it: Vec<f64> = c.iter().skip(1).copied().collect();
                r.newton_max = it.iter().copied().fold(0.0, f64::max);
                r.newton_median = median(it).unwrap_or(0.0);
            }
            let max_abs =
                |n: &str| col(n).map_or(0.0, |c| c.iter().fold(0.0f64, |m, v| m.max(v.abs())));
            r.residual_u_max = max_abs("residual_u");
            r.residual_pf_max = max_abs("residual_pf");
            r.residual_pm_max = max_abs("residual_pm");
            r.mass_balance_max = max_abs("mass_balance_error");
            if cols.iter().any(|c| c.iter().any(|v| !v.is_finite())) {
                problems.push("non-finite value in history.csv".into());
            }
        }
        Err(e) if !timed_out => problems.push(format!("history.csv unreadable: {e}")),
        Err(_) => {}
    }
    let err_line = stderr
        .lines()
        .rfind(|l| l.starts_with("error:"))
        .unwrap_or("")
        .trim_start_matches("error: ")
        .to_string();
    let oscillates = r.pf_extrema > 0 || r.pm_extrema > 0;
    let verdict = if !problems.is_empty() {
        "FAIL"
    } else if sc.control {
        if oscillates {
            "flagged (control)"
        } else {
            problems.push("control scene not flagged".into());
            "FAIL"
        }
    } else if code == Some(0) && r.status == "completed" {
        if r.mass_balance_max > 1e-8 {
            problems.push(format!("mass balance {:.1e}", r.mass_balance_max));
            "FAIL"
        } else if oscillates {
            problems.push(format!(
                "oscillation: {} p_f, {} p_m extrema",
                r.pf_extrema, r.pm_extrema
            ));
            "FAIL"
        } else {
            "converged"
        }
    } else if code == Some(3) && r.status == "failed" && stderr.trim().lines().count() == 1 {
        "stopped cleanly"
    } else {
        problems.push(format!("exit code {code:?}, status {}", r.status));
        "FAIL"
    };
    r.verdict = verdict.into();
    r.reason = if problems.is_empty() {
        if verdict == "stopped cleanly" {
            shorten(&err_line)
        } else {
            String::new()
        }
    } else {
        problems.join("; ")
    };
    r
}

fn shorten(s: &str) -> String {
    // drop the case path and the output folder: the reason itself
    let s = s.split_once(": ").map_or(s, |(_, rest)| rest);
    let s = s.split("; output up to").next().unwrap_or(s);
    s.chars().take(160).collect()
}

fn write_tables(out: &Path, rs: &[SceneResult], quick: bool) -> Result<(), String> {
    let csv_path = out.join("stress.csv");
    let mut w =
        csv::Writer::from_path(&csv_path).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    for r in rs {
        w.serialize(r)
            .map_err(|e| format!("{}: {e}", csv_path.display()))?;
    }
    w.flush()
        .map_err(|e| format!("{}: {e}", csv_path.display()))?;
    let mut md = String::from(
        "| scene | stresses | verdict | t reached / end (s) | steps | cuts | Newton med / max | max residual u, p_f, p_m | max mass balance | extrema p_f, p_m | wall (s) | reason |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rs {
        md.push_str(&format!(
            "| {} | {} | {} | {:.4e} / {:.4e} | {} | {} | {:.0} / {:.0} | {:.1e}, {:.1e}, {:.1e} | {:.1e} | {}, {} | {:.1} | {} |\n",
            r.name,
            r.what,
            r.verdict,
            r.time_reached_s,
            r.time_end_s,
            r.steps,
            r.step_cuts,
            r.newton_median,
            r.newton_max,
            r.residual_u_max,
            r.residual_pf_max,
            r.residual_pm_max,
            r.mass_balance_max,
            r.pf_extrema,
            r.pm_extrema,
            r.wall_s,
            r.reason.replace('|', "/")
        ));
    }
    let md_path = out.join("stress.md");
    std::fs::write(
        &md_path,
        format!(
            "# Stress suite{}\n\n{md}",
            if quick { " (--quick)" } else { "" }
        ),
    )
    .map_err(|e| format!("{}: {e}", md_path.display()))?;
    // overview: max and median Newton iterations per scene
    let xs: Vec<f64> = (0..rs.len()).map(|i| i as f64 + 1.0).collect();
    let pts = |f: &dyn Fn(&SceneResult) -> f64| -> Vec<(f64, f64)> {
        xs.iter().zip(rs).map(|(&x, r)| (x, f(r))).collect()
    };
    let png = out.join("stress.png");
    line_plot(
        &png,
        &PlotSpec {
            title: "stress suite: Newton effort per scene (order of stress.md)".into(),
            x_label: "scene".into(),
            y_label: "count".into(),
            log_x: false,
            log_y: true,
            series: vec![
                Series::new(
                    "max Newton iterations",
                    pts(&|r| r.newton_max.max(0.5)),
                    SeriesStyle::Markers,
                ),
                Series::new(
                    "median Newton iterations",
                    pts(&|r| r.newton_median.max(0.5)),
                    SeriesStyle::Markers,
                ),
                Series::new(
                    "step cuts + 1",
                    pts(&|r| r.step_cuts as f64 + 1.0),
                    SeriesStyle::Markers,
                ),
            ],
            width: 1000,
            height: 600,
        },
    )
    .map_err(|e| format!("{}: {e}", png.display()))
}

/// `monofrac stress-test`: runs the suite with the current executable; exit 1 if a scene fails.
pub fn stress_command(quick: bool, only: Option<&str>, out: &Path) -> Result<(), (i32, String)> {
    let exe = std::env::current_exe().map_err(|e| (4, format!("cannot locate monofrac: {e}")))?;
    let root = PathBuf::from(".");
    let limit = Duration::from_secs(if quick { 120 } else { 3600 });
    let rs = run_stress(&exe, &root, out, quick, only, limit).map_err(|e| (2, e))?;
    let failed: Vec<&str> = rs
        .iter()
        .filter(|r| r.verdict == "FAIL")
        .map(|r| r.name.as_str())
        .collect();
    println!(
        "stress suite: {} scenes, {} converged, {} stopped cleanly, {} failed; table in {}",
        rs.len(),
        rs.iter().filter(|r| r.verdict == "converged").count(),
        rs.iter().filter(|r| r.verdict == "stopped cleanly").count(),
        failed.len(),
        out.join("stress.md").display()
    );
    if failed.is_empty() {
        Ok(())
    } else {
        Err((
            1,
            format!("stress suite: failed scenes: {}", failed.join(", ")),
        ))
    }
}
