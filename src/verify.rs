//! `monofrac verify`: shipped cases against their analytic solutions.
//!
//! A case names its reference in `[verify]` (`solution = "kgd_toughness" | "kgd_viscosity"` and
//! the comparison `times`). At each time the half-length ℓ, the opening at the injection point
//! w0 and the net pressure at the injection point p0 are compared with the KGD vertex solution
//! ([`crate::analytic::kgd`]); the relative error is `|numeric − analytic| / analytic`.
//! `solution = "sneddon"` is the static check of elasticity and the face load: a notch that
//! cannot grow, filled with the injected volume Q0 t, against Sneddon's pressurised crack
//! ([`sneddon_reference`]).
//! Targets (issue #2): ≤ 1 % in ℓ and w0, ≤ 3 % in p0. Which length is compared is explained in
//! [`crate::metrics`]: the LEFM-equivalent length `4V/(πw0)` for the K vertex, the cohesive tip
//! for the M vertex.

use std::path::Path;

use crate::analytic::kgd::{
    KgdParams, MT_VERTEX_OPENING_COEFFICIENT, MT_VERTEX_PRESSURE_COEFFICIENT,
};
use crate::analytic::sneddon;
use crate::case::Case;
use crate::output::plot::{line_plot, PlotSpec, Series, SeriesStyle};
use crate::run::{run_loaded, RunOptions, Snapshot};

/// Targets on the relative error of (ℓ, w0, p0).
pub const TARGETS: [f64; 3] = [0.01, 0.01, 0.03];
pub const METRICS: [&str; 3] = ["half_length", "inlet_aperture", "inlet_net_pressure"];

/// One comparison time.
#[derive(Clone, Debug, serde::Serialize)]
pub struct VerifyRow {
    pub time_s: f64,
    pub numeric: [f64; 3],
    pub analytic: [f64; 3],
    pub rel_error: [f64; 3],
}

/// The KGD parameters of a case (E', K', μ', Q0 total).
pub fn kgd_params(case: &Case) -> Result<KgdParams, String> {
    let inj = case
        .injection
        .as_ref()
        .ok_or("the case has no [injection]")?;
    let k_ic = case
        .cohesive
        .fracture_toughness
        .ok_or("the case has no cohesive.fracture_toughness")?;
    Ok(KgdParams::from_material(
        case.rock.youngs_modulus,
        case.rock.poisson_ratio,
        k_ic,
        case.fluid.viscosity,
        inj.rate,
    ))
}

/// Analytic (ℓ, w0, p0) at time t for `solution` (`c_prime` = 2 C_L for the leak-off vertices;
/// `[notch, crack]` = `fracture.initial_length` and the computed crack length, which only
/// Sneddon's static crack reads, [`sneddon_reference`]). A solution may give `NaN` for a metric
/// it has no reference for; that metric is then reported and not compared. The M̃ vertex's w0
/// and p0 are its series constants ([`crate::analytic::kgd::MT_VERTEX_OPENING_COEFFICIENT`]);
/// `verify` also prints their ratios to the M̃ scales ([`mt_scale_ratios`]).
pub fn reference(
    solution: &str,
    p: &KgdParams,
    c_prime: f64,
    [notch, crack]: [f64; 2],
    t: f64,
) -> Result<[f64; 3], String> {
    match solution {
        "sneddon" => Ok(sneddon_reference(p, notch, crack, t)),
        "kgd_leakoff_toughness" => Ok([
            p.leakoff_dominated_half_length(c_prime, t),
            p.kt_vertex_inlet_opening(c_prime, t),
            p.kt_vertex_net_pressure(c_prime, t),
        ]),
        "kgd_leakoff_viscosity" => Ok([
            p.leakoff_dominated_half_length(c_prime, t),
            p.mt_vertex_inlet_opening(c_prime, t),
            p.mt_vertex_inlet_net_pressure(c_prime, t),
        ]),
        "kgd_toughness" => Ok([
            p.k_vertex_half_length(t),
            p.k_vertex_inlet_opening(t),
            p.k_vertex_net_pressure(t),
        ]),
        "kgd_viscosity" => Ok([
            p.m_vertex_half_length(t),
            p.m_vertex_inlet_opening(t),
            p.m_vertex_inlet_net_pressure(t),
        ]),
        other => Err(format!("unknown verification solution '{other}'")),
    }
}

/// Sneddon's pressurised crack holding the injected volume V = Q0 t (both wings; the notch
/// starts closed and the fluid is incompressible or nearly so): (ℓ, w0, p0) =
/// (`notch`, 2V/(π a), V E'/(2π a²)), with a = `crack`, the crack as the mesh holds it (the
/// farthest broken point: the notch ends at the last node before `fracture.initial_length`),
/// so that w0 and p0 measure elasticity and the face load alone and ℓ shows both the meshed
/// notch and that it did not grow. `NaN` when `crack` ≤ 0.
pub fn sneddon_reference(p: &KgdParams, notch: f64, crack: f64, t: f64) -> [f64; 3] {
    let v = p.q0 * t;
    let pn = sneddon::pressure_for_volume(v, crack, p.e_prime);
    [notch, sneddon::max_opening(pn, crack, p.e_prime), pn]
}

/// Which computed length a solution's half-length is compared with: the LEFM-equivalent length
/// 4V/(π w0) for the K vertex, where the injected volume fixes V and elasticity sets the length
/// (uniform pressure, elliptic opening); the cohesive tip (the farthest damaged point) otherwise.
/// In the M vertex the process zone is a small fraction of the length; in the K̃ and M̃
/// vertices the length is set by the leak-off balance over the wetted length, and with zero lag
/// the wetted length is the damaged one, process zone included (docs/verification.md).
pub fn compares_equivalent_length(solution: &str) -> bool {
    solution == "kgd_toughness"
}

/// Compares the snapshots of a run with the case's reference at its verification times.
pub fn compare(case: &Case, snaps: &[Snapshot]) -> Result<Vec<VerifyRow>, String> {
    let v = case
        .verify
        .as_ref()
        .ok_or("the case has no [verify] section")?;
    let p = kgd_params(case)?;
    let mut rows = Vec::new();
    for &t in &v.times {
        let s = snaps
            .iter()
            .find(|s| (s.time_s - t).abs() <= 1e-9 * t.max(1.0))
            .ok_or(format!("no snapshot at t = {t}"))?;
        let len = if compares_equivalent_length(&v.solution) {
            s.metrics.equivalent_length_m
        } else {
            s.metrics.tip_length_m
        };
        let num = [len, s.metrics.inlet_aperture_m, s.metrics.net_pressure_pa];
        let ana = reference(
            &v.solution,
            &p,
            2.0 * case.leakoff.carter_coefficient,
            [case.fracture.initial_length, s.metrics.tip_length_m],
            t,
        )?;
        // NaN where the solution has no reference for the metric
        let err = [0, 1, 2].map(|i| (num[i] - ana[i]).abs() / ana[i].abs());
        rows.push(VerifyRow {
            time_s: t,
            numeric: num,
            analytic: ana,
            rel_error: err,
        });
    }
    Ok(rows)
}

/// PNG of the computed aperture profiles (lines) against the analytic ones (dashed) at the
/// verification times.
pub fn profile_figure(case: &Case, snaps: &[Snapshot], path: &Path) -> Result<(), String> {
    let v = case
        .verify
        .as_ref()
        .ok_or("the case has no [verify] section")?;
    let p = kgd_params(case)?;
    let mut spec = PlotSpec::new(
        match v.solution.as_str() {
            "kgd_toughness" => "Aperture: computed (lines) and K vertex (dashed)",
            "kgd_leakoff_toughness" => "Aperture: computed (lines) and K~ vertex (dashed)",
            "kgd_viscosity" => "Aperture: computed (lines) and M vertex (dashed)",
            "sneddon" => "Aperture: computed (lines) and Sneddon (dashed)",
            _ => "Aperture: computed (the M~ vertex profile is not kept)",
        },
        "distance from the injection point (m)",
        "aperture (mm)",
    );
    for &t in &v.times {
        let Some(s) = snaps
            .iter()
            .find(|s| (s.time_s - t).abs() <= 1e-9 * t.max(1.0))
        else {
            continue;
        };
        let xmax = s.profile.iter().map(|q| q.0).fold(0.0, f64::max);
        let num: Vec<(f64, f64)> = s.profile.iter().map(|&(d, w)| (d, w * 1e3)).collect();
        // the analytic opening, where the solution has one (not the M~ vertex)
        let opening = |x: f64| match v.solution.as_str() {
            "kgd_toughness" => Some(p.k_vertex_opening(x, t)),
            "kgd_leakoff_toughness" => {
                Some(p.kt_vertex_opening(2.0 * case.leakoff.carter_coefficient, x, t))
            }
            "kgd_viscosity" => Some(p.m_vertex_opening(x, t)),
            "sneddon" => {
                let a = s.metrics.tip_length_m;
                let pn = sneddon_reference(&p, case.fracture.initial_length, a, t)[2];
                Some(sneddon::opening(pn, a, p.e_prime, x))
            }
            _ => None,
        };
        let ana: Option<Vec<(f64, f64)>> = (0..=400)
            .map(|i| {
                let x = xmax * i as f64 / 400.0;
                opening(x).map(|w| (x, w * 1e3))
            })
            .collect();
        spec.series
            .push(Series::new(format!("t = {t} s"), num, SeriesStyle::Line));
        if let Some(ana) = ana {
            spec.series.push(Series::new("", ana, SeriesStyle::Dashed));
        }
    }
    line_plot(path, &spec).map_err(|e| e.to_string())
}

/// Largest relative error of each metric over the rows; `NaN` for a metric without a
/// reference (see [`reference`]).
pub fn max_errors(rows: &[VerifyRow]) -> [f64; 3] {
    let mut m = [0.0f64; 3];
    for i in 0..3 {
        if rows.iter().any(|r| r.rel_error[i].is_nan()) {
            m[i] = f64::NAN;
            continue;
        }
        for r in rows {
            m[i] = m[i].max(r.rel_error[i]);
        }
    }
    m
}

/// w0 / w* and p0 / p* at each row for the M̃ vertex (the scales of
/// [`KgdParams::mt_opening_scale`] and [`KgdParams::mt_pressure_scale`]): on the vertex both
/// are constants, so their spread over the verification times measures how self-similar the
/// computed fracture is (the check the M̃ vertex allows without its constants).
pub fn mt_scale_ratios(p: &KgdParams, c_prime: f64, rows: &[VerifyRow]) -> Vec<[f64; 3]> {
    rows.iter()
        .map(|r| {
            [
                r.time_s,
                r.numeric[1] / p.mt_opening_scale(c_prime, r.time_s),
                r.numeric[2] / p.mt_pressure_scale(c_prime, r.time_s),
            ]
        })
        .collect()
}

/// Relative spread (max − min) / mean of a positive series.
pub fn relative_spread(v: &[f64]) -> f64 {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    (hi - lo) / mean
}

/// A relative error as a percentage with `decimals` digits, or "—" for `NaN` (a metric the
/// solution has no reference for).
pub fn percent_or_dash(v: f64, decimals: usize) -> String {
    if v.is_nan() {
        "—".to_string()
    } else {
        format!("{:.*} %", decimals, 100.0 * v)
    }
}

/// Markdown table of the rows.
pub fn table(rows: &[VerifyRow]) -> String {
    let mut s = String::from("| t (s) | ℓ (m) | ℓ ref | err | w0 (mm) | w0 ref | err | p0 (MPa) | p0 ref | err |\n|---|---|---|---|---|---|---|---|---|---|\n");
    // "—" where the solution has no reference for the metric
    let cell = |v: f64, scale: f64| {
        if v.is_nan() {
            "—".to_string()
        } else {
            format!("{:.4}", v * scale)
        }
    };
    let pct = |v: f64| percent_or_dash(v, 2);
    for r in rows {
        s += &format!(
            "| {:.4} | {:.4} | {} | {} | {:.4} | {} | {} | {:.4} | {} | {} |\n",
            r.time_s,
            r.numeric[0],
            cell(r.analytic[0], 1.0),
            pct(r.rel_error[0]),
            r.numeric[1] * 1e3,
            cell(r.analytic[1], 1e3),
            pct(r.rel_error[1]),
            r.numeric[2] * 1e-6,
            cell(r.analytic[2], 1e-6),
            pct(r.rel_error[2])
        );
    }
    s
}

/// `monofrac verify <which>`.
pub fn verify_command(
    which: &str,
    cases: &Path,
    out: &Path,
    sets: &[String],
) -> Result<(), (i32, String)> {
    let list: Vec<&str> = match which {
        "kgd" => vec!["kgd_toughness", "kgd_viscosity"],
        "sneddon" => vec!["sneddon"],
        "kgd-toughness" | "kgd_toughness" => vec!["kgd_toughness"],
        "kgd-free" | "kgd_free" => vec!["kgd_free"],
        "kgd-viscosity" | "kgd_viscosity" => vec!["kgd_viscosity"],
        // the short scene of the stress suite and the sweeps, without the tip asymptote
        "kgd-viscosity-short" | "kgd_viscosity_short" => vec!["kgd_viscosity_short"],
        "kgd-leakoff" | "kgd_leakoff" => vec!["kgd_leakoff"],
        "kgd-leakoff-viscosity" | "kgd_leakoff_viscosity" => vec!["kgd_leakoff_viscosity"],
        "reorientation" => return verify_reorientation(cases, out, sets),
        "terzaghi" | "mandel" | "poro" => {
            let names: Vec<&str> = if which == "poro" {
                vec!["terzaghi", "mandel"]
            } else {
                vec![which]
            };
            let mut failed = Vec::new();
            for n in names {
                let v = crate::verify_poro::verify_poro(cases, n, out, sets)?;
                failed.extend(crate::verify_poro::report(n, &v));
            }
            return if failed.is_empty() {
                Ok(())
            } else {
                Err((
                    1,
                    format!("verification targets missed: {}", failed.join("; ")),
                ))
            };
        }
        other => {
            return Err((
                2,
                format!(
                    "unknown verification '{other}' (expected sneddon, kgd, kgd-toughness, kgd-free, kgd-viscosity, kgd-viscosity-short, kgd-leakoff, kgd-leakoff-viscosity, reorientation, terzaghi, mandel, poro)"
                ),
            ));
        }
    };
    let mut failed = Vec::new();
    for name in list {
        let path = cases.join(format!("{name}.toml"));
        let case = Case::load(&path, sets).map_err(|e| (2, e.to_string()))?;
        let dir = out.join(name);
        let res = run_loaded(
            case.clone(),
            &path,
            &dir,
            &RunOptions {
                quiet: false,
                no_fields: false,
                ..Default::default()
            },
        )
        .map_err(|e| (e.exit_code(), e.to_string()))?;
        let rows = compare(&case, &res.summary.snapshots)
            .map_err(|e| (1, format!("{}: {e}", path.display())))?;
        let p = kgd_params(&case).map_err(|e| (2, e))?;
        let maxe = max_errors(&rows);
        let sneddon = case
            .verify
            .as_ref()
            .is_some_and(|v| v.solution == "sneddon");
        println!(
            "\n## {name} ({}){}, {} steps, {} Newton iterations, {:.2} s",
            case.title,
            if sneddon {
                String::new()
            } else {
                format!("  K_m = {:.3}", p.k_m())
            },
            res.summary.counters.steps,
            res.summary.counters.newton_iterations,
            res.summary.wall_time_s
        );
        if let Some(c) = res.summary.cohesive.as_ref().filter(|_| !sneddon) {
            println!(
                "process zone: l_cz = {:.4} m = {:.1} interface elements (estimate), {} elements measured",
                c.process_zone_length_m, c.process_zone_elements_estimate, c.process_zone_elements_measured
            );
        }
        println!(
            "length compared: {}",
            if sneddon {
                "the notch (fracture.initial_length) with the crack as meshed, the farthest broken point; w0 and p0 against Sneddon for that crack and the injected volume"
            } else if case
                .verify
                .as_ref()
                .is_some_and(|v| compares_equivalent_length(&v.solution))
            {
                "LEFM-equivalent half-length 4V/(pi w0) (history column equivalent_length_m)"
            } else {
                "cohesive tip, the farthest damaged point (history column tip_length_m)"
            }
        );
        let mut t = table(&rows);
        if case
            .verify
            .as_ref()
            .is_some_and(|v| v.solution == "kgd_leakoff_viscosity")
        {
            let cp = 2.0 * case.leakoff.carter_coefficient;
            let ratios = mt_scale_ratios(&p, cp, &rows);
            t += &format!(
                "\nM~ vertex: w0 and p0 against the M~ scales w* = (mu' Q0^3 t / (E' C'^2))^(1/4), \
                 p* = E' w* C' / (Q0 sqrt t): constants on the vertex, {MT_VERTEX_OPENING_COEFFICIENT} \
                 and {MT_VERTEX_PRESSURE_COEFFICIENT} (series solution, scripts/kgd-vertex-series; \
                 t_mm~ = mu' Q0^3 / (E' C'^6) = {:.3e} s):\n\n\
                 | t (s) | w0 / w* | p0 / p* |\n|---|---|---|\n",
                p.mt_transition_time(cp)
            );
            for r in &ratios {
                t += &format!("| {:.4} | {:.4} | {:.4} |\n", r[0], r[1], r[2]);
            }
            let w: Vec<f64> = ratios.iter().map(|r| r[1]).collect();
            let q: Vec<f64> = ratios.iter().map(|r| r[2]).collect();
            t += &format!(
                "\nspread (max - min) / mean: w0 / w* {:.2} %, p0 / p* {:.2} %\n",
                100.0 * relative_spread(&w),
                100.0 * relative_spread(&q)
            );
        }
        print!("{t}");
        for i in 0..3 {
            if maxe[i].is_nan() {
                println!(
                    "max error {:<20}    —     (no closed form: not compared)",
                    METRICS[i]
                );
                continue;
            }
            let ok = maxe[i] <= TARGETS[i];
            println!(
                "max error {:<20} {:6.3} %  (target {:.0} %)  {}",
                METRICS[i],
                100.0 * maxe[i],
                100.0 * TARGETS[i],
                if ok { "PASS" } else { "FAIL" }
            );
            if !ok {
                failed.push(format!("{name}: {} {:.3} %", METRICS[i], 100.0 * maxe[i]));
            }
        }
        if let Err(e) = profile_figure(
            &case,
            &res.summary.snapshots,
            &dir.join("profile_vs_analytic.png"),
        ) {
            eprintln!(
                "warning: {}: profile figure not written: {e}",
                dir.display()
            );
        }
        std::fs::write(dir.join("verification.md"), &t)
            .map_err(|e| (4, format!("{}: {e}", dir.display())))?;
        let json = serde_json::to_string_pretty(&rows).unwrap_or_default();
        std::fs::write(dir.join("verification.json"), json)
            .map_err(|e| (4, format!("{}: {e}", dir.display())))?;
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err((
            1,
            format!("verification targets missed: {}", failed.join("; ")),
        ))
    }
}

/// Stress differences of `monofrac verify reorientation` (Pa, S_Hmax − S_hmin).
pub const REORIENTATION_DS: [f64; 3] = [0.5e6, 2e6, 10e6];

/// One point of the reorientation ladder.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ReorientationRow {
    pub stress_difference_pa: f64,
    pub wing_turn_deg: Option<f64>,
    pub final_angle_to_shmax_deg: f64,
    pub network_length_m: f64,
    pub branch_count: usize,
    pub tensile_failures: usize,
    pub shear_failures: usize,
    pub steps: usize,
    pub newton_iterations: usize,
    pub wall_time_s: f64,
}

/// Runs `cases/reorientation.toml` (with `sets`) at each stress difference of `ds` (S_hmin
/// kept) into `out/ds_<MPa>`, and returns the rows.
pub fn reorientation_ladder(
    case_path: &Path,
    out: &Path,
    sets: &[String],
    ds: &[f64],
    quiet: bool,
) -> Result<Vec<ReorientationRow>, (i32, String)> {
    let case = Case::load(case_path, sets).map_err(|e| (2, e.to_string()))?;
    let sh = case.stress.shmin_compressive;
    let mut rows = Vec::new();
    for &d in ds {
        let mut s = sets.to_vec();
        s.push(format!("stress.shmax_compressive={}", sh + d));
        let dir = out.join(format!("ds_{}", d * 1e-6));
        let res = crate::run::run_case(
            case_path,
            &s,
            &dir,
            &RunOptions {
                quiet,
                ..Default::default()
            },
        )
        .map_err(|e| (e.exit_code(), e.to_string()))?;
        let fm = &res.summary.final_metrics;
        rows.push(ReorientationRow {
            stress_difference_pa: d,
            wing_turn_deg: fm.wing_turn_deg,
            final_angle_to_shmax_deg: fm.final_angle_to_shmax_deg,
            network_length_m: fm.network_length_m,
            branch_count: fm.branch_count,
            tensile_failures: fm.tensile_failures,
            shear_failures: fm.shear_failures,
            steps: res.summary.counters.steps,
            newton_iterations: res.summary.counters.newton_iterations,
            wall_time_s: res.summary.wall_time_s,
        });
    }
    Ok(rows)
}

/// `monofrac verify reorientation`: a fracture started from a notch at an angle to S_Hmax
/// turns towards S_Hmax, the more sharply the larger S_Hmax − S_hmin. PASS when every wing
/// turns towards S_Hmax (a positive turn from the notch direction over the first notch length
/// beyond the notch, [`crate::metrics::wing_turn_deg`]) and the turn grows strictly with the
/// stress difference.
fn verify_reorientation(cases: &Path, out: &Path, sets: &[String]) -> Result<(), (i32, String)> {
    let path = cases.join("reorientation.toml");
    let dir = out.join("reorientation");
    let rows = reorientation_ladder(&path, &dir, sets, &REORIENTATION_DS, false)?;
    let mut t = String::from(
        "| S_Hmax − S_hmin (MPa) | wing turn from the notch (°) | final angle (°) | network (m) | branches | tensile / shear | steps | Newton it | wall (s) |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in &rows {
        t += &format!(
            "| {:.1} | {} | {:.1} | {:.2} | {} | {} / {} | {} | {} | {:.0} |\n",
            r.stress_difference_pa * 1e-6,
            r.wing_turn_deg
                .map_or("—".to_string(), |a| format!("{a:.1}")),
            r.final_angle_to_shmax_deg,
            r.network_length_m,
            r.branch_count,
            r.tensile_failures,
            r.shear_failures,
            r.steps,
            r.newton_iterations,
            r.wall_time_s
        );
    }
    println!("\n## reorientation ({})\n{t}", path.display());
    std::fs::create_dir_all(&dir).map_err(|e| (4, format!("{}: {e}", dir.display())))?;
    std::fs::write(dir.join("verification.md"), &t)
        .map_err(|e| (4, format!("{}: {e}", dir.display())))?;
    let json = serde_json::to_string_pretty(&rows).unwrap_or_default();
    std::fs::write(dir.join("verification.json"), json)
        .map_err(|e| (4, format!("{}: {e}", dir.display())))?;
    let a: Vec<f64> = rows
        .iter()
        .map(|r| r.wing_turn_deg.unwrap_or(f64::NAN))
        .collect();
    let notch = notch_angle_deg(&path, sets)?;
    let turns = a.iter().all(|&x| x > 0.0);
    let sharper = a.windows(2).all(|w| w[1] > w[0]);
    println!(
        "notch at {notch:.1}° to S_Hmax (a turn of {notch:.1}° aligns a wing with S_Hmax); wings turn towards S_Hmax: {}; more sharply as the stress difference grows: {}",
        if turns { "PASS" } else { "FAIL" },
        if sharper { "PASS" } else { "FAIL" }
    );
    if turns && sharper {
        Ok(())
    } else {
        Err((
            1,
            format!(
                "verification targets missed: reorientation wing turns {a:?} (notch {notch:.1}°)"
            ),
        ))
    }
}

/// Angle (degrees, 0…90) between S_Hmax and the case's prescribed notch.
fn notch_angle_deg(path: &Path, sets: &[String]) -> Result<f64, (i32, String)> {
    let case = Case::load(path, sets).map_err(|e| (2, e.to_string()))?;
    let az = case.stress.shmax_azimuth_deg;
    let m = crate::model::Model::new(case).map_err(|e| (2, e.to_string()))?;
    let ifs = &m.mesh.interfaces;
    let e = (0..m.geo.elems.len())
        .find(|&e| ifs.on_line(e))
        .ok_or((2, format!("{}: no prescribed notch line", path.display())))?;
    let s = m.geo.elems[e].s[0];
    let a = (s[1].atan2(s[0]).to_degrees() - az).rem_euclid(180.0);
    Ok(a.min(180.0 - a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_solution_without_a_reference_for_a_metric_is_not_compared_on_it() {
        let p = KgdParams::from_material(40e9, 0.25, 0.05e6, 0.615e-6, 1.13e-2);
        let (c, t) = (3.6e-3, 40.0);
        // the M~ vertex: the leak-off balance and the series constants times the M~ scales
        let r = reference("kgd_leakoff_viscosity", &p, c, [0.0; 2], t).unwrap();
        assert_eq!(r[0], p.leakoff_dominated_half_length(c, t));
        assert!((r[1] / p.mt_opening_scale(c, t) - 0.8165).abs() < 1e-12);
        assert!((r[2] / p.mt_pressure_scale(c, t) - 0.7515).abs() < 1e-12);
        // a metric without a reference (NaN) is reported, not compared
        let r = [r[0], f64::NAN, f64::NAN];
        let row = |e: [f64; 3]| VerifyRow {
            time_s: t,
            numeric: [r[0] * (1.0 - e[0]), 1e-4, 1e5],
            analytic: r,
            rel_error: e,
        };
        let rows = [
            row([0.004, f64::NAN, f64::NAN]),
            row([0.008, f64::NAN, f64::NAN]),
        ];
        let m = max_errors(&rows);
        // the length's largest error; NaN (not 0, which would pass) where nothing is compared
        assert_eq!(m[0], 0.008);
        assert!(m[1].is_nan() && m[2].is_nan());
        let md = table(&rows);
        assert!(md.contains("| — | — |"), "{md}");
        // the M~ ratios are constant when w0 and p0 follow the M~ scaling
        let mk = |t: f64| VerifyRow {
            time_s: t,
            numeric: [
                0.0,
                1.7 * p.mt_opening_scale(c, t),
                0.6 * p.mt_pressure_scale(c, t),
            ],
            analytic: [f64::NAN; 3],
            rel_error: [f64::NAN; 3],
        };
        let q = mt_scale_ratios(&p, c, &[mk(40.0), mk(100.0)]);
        for x in &q {
            assert!((x[1] - 1.7).abs() < 1e-12 && (x[2] - 0.6).abs() < 1e-12);
        }
        assert!((relative_spread(&[1.0, 1.1, 0.9]) - 0.2).abs() < 1e-12);
    }
}
