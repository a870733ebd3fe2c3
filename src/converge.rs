//! `monofrac converge CASE`: a refinement ladder of a verification case, error against run time.
//!
//! `--in both` (default): level `k` sets `mesh.refine = start + k` (every triangle split in four
//! k times: h halves) and divides `time.dt_initial` and `time.dt_max` by 2^k and the step growth
//! excess `time.growth − 1` by 2^k, and `time.error_tolerance` by 4^k (the error-controlled
//! step goes as its square root; the tip-advance limit, in elements, halves the physical step
//! with the mesh by itself). `--in space` refines the mesh only, `--in time` the steps only.
//! Each rung reports dofs, steps, Newton iterations, wall time and the largest error of the
//! case's three metrics over the verification times — (ℓ, w0, p0) for KGD, the norms of
//! [`crate::verify_poro`] for Terzaghi and Mandel — with the observed order
//! `log(e_{k-1}/e_k)/log(s_{k-1}/s_k)`, `s` the mesh size or the step factor. Output:
//! `converge.md`, `converge.csv`, `error_vs_time.png`.

use std::path::Path;

use crate::case::Case;
use crate::output::plot::{line_plot, PlotSpec, Series, SeriesStyle};
use crate::run::{run_loaded, RunOptions};
use crate::verify::{compare, max_errors, METRICS};

/// What a ladder refines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Refine {
    Both,
    Space,
    Time,
}

impl std::str::FromStr for Refine {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "both" => Ok(Refine::Both),
            "space" => Ok(Refine::Space),
            "time" => Ok(Refine::Time),
            o => Err(format!("--in {o}: expected both, space or time")),
        }
    }
}

/// The rungs and the names of their three error metrics.
pub type Ladder = (Vec<Rung>, [&'static str; 3]);

/// One rung of the ladder.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Rung {
    pub refine: usize,
    /// Step factor 2^-k of this rung (1 when only the mesh is refined).
    pub dt_factor: f64,
    /// Length scale of the order: interface element length (KGD) or smallest mesh size.
    pub h_fracture_m: f64,
    pub dofs: usize,
    pub steps: usize,
    pub newton_iterations: usize,
    pub wall_time_s: f64,
    pub errors: [f64; 3],
}

/// Runs the ladder and returns its rungs.
#[allow(clippy::too_many_arguments)]
pub fn ladder(
    case_path: &Path,
    levels: usize,
    start: usize,
    mode: Refine,
    out: &Path,
    sets: &[String],
    quiet: bool,
) -> Result<Ladder, (i32, String)> {
    let base = Case::load(case_path, sets).map_err(|e| (2, e.to_string()))?;
    if base.verify.is_none() {
        return Err((
            2,
            format!(
                "{}: converge needs a [verify] section naming the reference solution",
                case_path.display()
            ),
        ));
    }
    let poro = base
        .verify
        .as_ref()
        .is_some_and(|v| crate::verify_poro::is_poro_solution(&v.solution));
    let mut rungs = Vec::new();
    for k in 0..levels {
        let mut case = base.clone();
        case.mesh.refine = if mode == Refine::Time {
            base.mesh.refine
        } else {
            start + k
        };
        let f = if mode == Refine::Space {
            1.0
        } else {
            0.5f64.powi(k as i32)
        };
        let span = base.time.end - base.time.start;
        let dt0 = base.time.dt_initial.unwrap_or(span / 200.0);
        case.time.dt_initial = Some(dt0 * f);
        case.time.dt_max = Some(base.time.dt_max.unwrap_or(span / 20.0) * f);
        if let Some(g) = base.time.growth {
            case.time.growth = Some(1.0 + (g - 1.0) * f);
        }
        // the error-controlled step is dt ∝ √tol (backward Euler): tol · f² scales it by f
        if let Some(tol) = base.time.error_tolerance {
            case.time.error_tolerance = Some(tol * f * f);
        }
        case.validate()
            .map_err(|e| (2, format!("{}: {e}", case_path.display())))?;
        let dir = out.join(format!("level_{}", start + k));
        if !quiet {
            eprintln!(
                "converge: level {k} (mesh.refine = {}, dt factor {f}) ...",
                case.mesh.refine
            );
        }
        let (errors, res) = if poro {
            let v = crate::verify_poro::verify_poro_case(case.clone(), case_path, &dir, true)?;
            (v.max_errors, v.run)
        } else {
            let res = run_loaded(
                case.clone(),
                case_path,
                &dir,
                &RunOptions {
                    quiet: true,
                    no_fields: true,
                    ..Default::default()
                },
            )
            .map_err(|e| (e.exit_code(), e.to_string()))?;
            let e = max_errors(&compare(&case, &res.summary.snapshots).map_err(|e| (1, e))?);
            (e, res.summary)
        };
        let s = &res;
        let r = Rung {
            refine: case.mesh.refine,
            dt_factor: f,
            h_fracture_m: if s.mesh.h_fracture_m.is_finite() {
                s.mesh.h_fracture_m
            } else {
                s.mesh.h_min_m
            },
            dofs: s.dofs.total,
            steps: s.counters.steps,
            newton_iterations: s.counters.newton_iterations,
            wall_time_s: s.wall_time_s,
            errors,
        };
        if !quiet {
            eprintln!(
                "  dofs {}  steps {}  iters {}  {:.2} s  errors {:.3} %  {:.3} %  {:.3} %",
                r.dofs,
                r.steps,
                r.newton_iterations,
                r.wall_time_s,
                100.0 * r.errors[0],
                100.0 * r.errors[1],
                100.0 * r.errors[2]
            );
        }
        rungs.push(r);
    }
    let names = if poro {
        crate::verify_poro::NORMS
    } else {
        METRICS
    };
    Ok((rungs, names))
}

/// Observed order between consecutive rungs for metric `i`, in the mesh size (space, both) or in
/// the step factor (time).
pub fn observed_order(rungs: &[Rung], k: usize, i: usize) -> Option<f64> {
    if k == 0 {
        return None;
    }
    let (a, b) = (rungs[k - 1].errors[i], rungs[k].errors[i]);
    let (r0, r1) = (&rungs[k - 1], &rungs[k]);
    let ratio = if r0.refine == r1.refine {
        r0.dt_factor / r1.dt_factor
    } else {
        r0.h_fracture_m / r1.h_fracture_m
    };
    if a > 0.0 && b > 0.0 && ratio > 1.0 {
        Some((a / b).ln() / ratio.ln())
    } else {
        None
    }
}

/// Markdown table of a ladder.
pub fn table(rungs: &[Rung]) -> String {
    let mut s = String::from(
        "| refine | dt factor | h (m) | dofs | steps | Newton it. | wall (s) | err 1 | order | err 2 | order | err 3 | order |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (k, r) in rungs.iter().enumerate() {
        let o = |i| observed_order(rungs, k, i).map_or("—".to_string(), |v| format!("{v:.2}"));
        s += &format!(
            "| {} | {} | {:.4} | {} | {} | {} | {:.2} | {:.3} % | {} | {:.3} % | {} | {:.3} % | {} |\n",
            r.refine,
            r.dt_factor,
            r.h_fracture_m,
            r.dofs,
            r.steps,
            r.newton_iterations,
            r.wall_time_s,
            100.0 * r.errors[0],
            o(0),
            100.0 * r.errors[1],
            o(1),
            100.0 * r.errors[2],
            o(2)
        );
    }
    s
}

/// `monofrac converge`.
pub fn converge_command(
    case: &Path,
    levels: usize,
    start: usize,
    mode: Refine,
    out: &Path,
    sets: &[String],
) -> Result<(), (i32, String)> {
    if levels < 2 {
        return Err((2, "--levels must be at least 2".into()));
    }
    std::fs::create_dir_all(out).map_err(|e| (4, format!("{}: {e}", out.display())))?;
    let (rungs, names) = ladder(case, levels, start, mode, out, sets, false)?;
    let mut t = format!(
        "errors: 1 = {}, 2 = {}, 3 = {}\n\n",
        names[0], names[1], names[2]
    );
    t += &table(&rungs);
    println!("{t}");
    let io = |e: std::io::Error| (4, format!("{}: {e}", out.display()));
    std::fs::write(out.join("converge.md"), &t).map_err(io)?;
    let mut csv = format!(
        "refine,dt_factor,h_m,dofs,steps,newton_iterations,wall_time_s,err_{},err_{},err_{}\n",
        names[0].split(' ').next().unwrap_or("1"),
        names[1].split(' ').next().unwrap_or("2"),
        names[2].split(' ').next().unwrap_or("3")
    );
    for r in &rungs {
        csv += &format!(
            "{},{},{:.6e},{},{},{},{:.4},{:.6e},{:.6e},{:.6e}\n",
            r.refine,
            r.dt_factor,
            r.h_fracture_m,
            r.dofs,
            r.steps,
            r.newton_iterations,
            r.wall_time_s,
            r.errors[0],
            r.errors[1],
            r.errors[2]
        );
    }
    std::fs::write(out.join("converge.csv"), csv).map_err(io)?;
    let mut spec = PlotSpec::new(
        "Error against run time",
        "wall time (s)",
        "max relative error",
    );
    spec.log_x = true;
    spec.log_y = true;
    for (i, name) in names.iter().enumerate() {
        spec.series.push(Series::new(
            *name,
            rungs.iter().map(|r| (r.wall_time_s, r.errors[i])).collect(),
            SeriesStyle::LineMarkers,
        ));
    }
    line_plot(&out.join("error_vs_time.png"), &spec).map_err(|e| (4, e.to_string()))?;
    println!("written: {}", out.join("converge.md").display());
    Ok(())
}
