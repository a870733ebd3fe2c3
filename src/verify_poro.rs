//! `monofrac verify terzaghi|mandel`: the poroelastic cases against their series solutions
//! ([`crate::analytic::terzaghi`], [`crate::analytic::mandel`]).
//!
//! The run gets extra probes (names starting with `verify_`): 21 pore-pressure points along the
//! column (Terzaghi, x = mid-width) or along the symmetry line y = 0 (Mandel), and the vertical
//! displacement of the loaded top. Norms, at every verification time t (docs/verification.md):
//! - pressure profile: `max_i |p_h(x_i, t) − p(x_i, t)| / p₀` (L∞ over the 21 points, relative to
//!   the undrained pressure p₀);
//! - point pressure (Terzaghi base, Mandel centre): `|p_h − p| / p₀`;
//! - displacement (Terzaghi settlement, Mandel plate): `|u_h − u| / |u|`.
//!
//! The target is 0.5 % in each (issue #3).

use std::path::Path;

use crate::analytic::mandel::{Mandel, MandelParams};
use crate::analytic::terzaghi::TerzaghiParams;
use crate::case::{Case, Probe};
use crate::mesh::{Mesh, MeshOptions};
use crate::output::history::read_history;
use crate::output::plot::{line_plot, PlotSpec, Series, SeriesStyle};
use crate::run::{run_loaded, RunOptions};

/// Whether `solution` is one of the poroelastic references compared here.
pub fn is_poro_solution(solution: &str) -> bool {
    solution == "terzaghi" || solution == "mandel"
}

/// Target on every norm.
pub const TARGET: f64 = 0.005;
/// Points of the pressure profile.
const NPROF: usize = 21;

/// One verification time.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PoroRow {
    pub time_s: f64,
    /// Dimensionless time (T = c_v t/H² or t* = c t/a²).
    pub t_dim: f64,
    /// Pressure profile error (L∞ / p₀).
    pub profile_error: f64,
    /// Point pressure (Pa): computed, analytic, error / p₀.
    pub point_pressure: [f64; 3],
    /// Displacement (m): computed, analytic, relative error.
    pub displacement: [f64; 3],
}

/// Result of one poroelastic verification.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PoroVerification {
    pub solution: String,
    pub p0_pa: f64,
    pub rows: Vec<PoroRow>,
    pub max_errors: [f64; 3],
    pub steps: usize,
    pub wall_time_s: f64,
    pub dofs: usize,
    pub mass_balance_error: f64,
    /// Summary of the run.
    #[serde(skip)]
    pub run: crate::run::Summary,
}

fn param<T>(v: Option<T>, key: &str) -> Result<T, String> {
    v.ok_or_else(|| format!("{key} is required for this verification"))
}

enum Reference {
    Terzaghi(TerzaghiParams, f64),
    Mandel(Box<Mandel>),
}

impl Reference {
    fn p0(&self) -> f64 {
        match self {
            Reference::Terzaghi(p, _) => p.initial_pressure(),
            Reference::Mandel(m) => m.initial_pressure(),
        }
    }
    fn t_dim(&self, t: f64) -> f64 {
        match self {
            Reference::Terzaghi(p, _) => p.dimensionless_time(t),
            Reference::Mandel(m) => m.dimensionless_time(t),
        }
    }
    /// Pressure at profile coordinate s (height above the base, or x).
    fn pressure(&self, s: f64, t: f64) -> f64 {
        match self {
            Reference::Terzaghi(p, y0) => p.pressure_at_height(s - y0, t),
            Reference::Mandel(m) => m.pressure(s, t),
        }
    }
    /// Displacement of the loaded top (m, along y).
    fn top_displacement(&self, t: f64) -> f64 {
        match self {
            Reference::Terzaghi(p, _) => -p.settlement(t),
            Reference::Mandel(m) => m.plate_displacement(t),
        }
    }
}

/// Runs the case `name` of `cases` and compares it with its reference (output in `out/name`).
pub fn verify_poro(
    cases: &Path,
    name: &str,
    out: &Path,
    sets: &[String],
) -> Result<PoroVerification, (i32, String)> {
    let path = cases.join(format!("{name}.toml"));
    let case = Case::load(&path, sets).map_err(|e| (2, e.to_string()))?;
    verify_poro_case(case, &path, &out.join(name), false)
}

/// Runs an already loaded poroelastic case into `dir` and compares it with its reference.
pub fn verify_poro_case(
    mut case: Case,
    path: &Path,
    dir: &Path,
    no_fields: bool,
) -> Result<PoroVerification, (i32, String)> {
    let fail = |m: String| (2, format!("{}: {m}", path.display()));
    let solution = case
        .verify
        .as_ref()
        .map(|v| v.solution.clone())
        .ok_or_else(|| fail("no [verify] section".into()))?;
    let mesh = Mesh::build(
        &case.mesh.file,
        &MeshOptions {
            order: case.mesh.element_order,
            refine: case.mesh.refine,
            fracture_paths: Vec::new(),
            fracturable_regions: Vec::new(),
        },
    )
    .map_err(|e| (2, e.to_string()))?;
    let bb = mesh.bbox();
    let r = &case.rock;
    let alpha = param(r.biot_coefficient, "rock.biot_coefficient").map_err(fail)?;
    let mb = param(r.biot_modulus, "rock.biot_modulus").map_err(fail)?;
    let k = param(r.permeability.as_ref(), "rock.permeability")
        .map_err(fail)?
        .tensor();
    if (k[0] - k[1]).abs() > 1e-12 * k[0] || k[2] != 0.0 {
        return Err(fail(
            "the analytic solutions assume an isotropic permeability".into(),
        ));
    }
    let kappa = k[0] / case.fluid.viscosity;
    let (e, nu) = (r.youngs_modulus, r.poisson_ratio);
    // profile points and the reference
    let (reference, prof_pts, top_pt): (Reference, Vec<[f64; 2]>, [f64; 2]) =
        match solution.as_str() {
            "terzaghi" => {
                let load = param(
                    case.loads.top_traction_compressive,
                    "loads.top_traction_compressive",
                )
                .map_err(fail)?;
                let h = bb[3] - bb[1];
                let xm = 0.5 * (bb[0] + bb[2]);
                let p = TerzaghiParams {
                    h,
                    load,
                    biot_alpha: alpha,
                    biot_modulus: mb,
                    k_over_mu: kappa,
                    drained_bulk: e / (3.0 * (1.0 - 2.0 * nu)),
                    shear: e / (2.0 * (1.0 + nu)),
                };
                let pts = (0..NPROF)
                    .map(|i| [xm, bb[1] + h * i as f64 / (NPROF - 1) as f64])
                    .collect();
                (Reference::Terzaghi(p, bb[1]), pts, [xm, bb[3]])
            }
            "mandel" => {
                let f2 = param(case.loads.plate_force, "loads.plate_force").map_err(fail)?;
                // quarter model with its corner at the origin
                if bb[0].abs() > 1e-9 * bb[2] || bb[1].abs() > 1e-9 * bb[3] {
                    return Err(fail(
                        "the Mandel verification expects the quarter model [0, a] x [0, b]".into(),
                    ));
                }
                let (a, b) = (bb[2], bb[3]);
                let mp = MandelParams::from_biot(a, b, 0.5 * f2, e, nu, alpha, mb, kappa);
                let pts = (0..NPROF)
                    .map(|i| [a * i as f64 / (NPROF - 1) as f64, 0.0])
                    .collect();
                (Reference::Mandel(Box::new(Mandel::new(mp))), pts, [0.0, b])
            }
            other => {
                return Err(fail(format!(
                    "verify.solution = \"{other}\" is not a poroelastic solution"
                )))
            }
        };
    for (i, p) in prof_pts.iter().enumerate() {
        case.probes.push(Probe {
            name: format!("verify_p_{i:02}"),
            point: *p,
            field: "p_m".into(),
        });
    }
    case.probes.push(Probe {
        name: "verify_uy_top".into(),
        point: top_pt,
        field: "uy".into(),
    });
    let times = case
        .verify
        .as_ref()
        .map(|v| v.times.clone())
        .unwrap_or_default();
    let p_init = case.pore_pressure.initial;
    let res = run_loaded(
        case.clone(),
        path,
        dir,
        &RunOptions {
            quiet: no_fields,
            no_fields,
            ..Default::default()
        },
    )
    .map_err(|e| (e.exit_code(), e.to_string()))?;
    let (head, cols) = read_history(&dir.join("history.csv")).map_err(|e| (4, e))?;
    let col = |n: &str| {
        head.iter()
            .position(|h| h == n)
            .map(|i| &cols[i])
            .ok_or((4, format!("history.csv has no column {n}")))
    };
    let tcol = col("time_s")?;
    let p0 = reference.p0();
    let mut rows = Vec::new();
    let mut fig = PlotSpec::new(
        format!("{solution}: pore pressure, computed (lines) and exact (dashed)"),
        if solution == "terzaghi" {
            "height above the base (m)"
        } else {
            "x (m)"
        },
        "p / p0",
    );
    for &t in &times {
        let row = tcol
            .iter()
            .position(|&v| (v - t).abs() <= 1e-9 * t.max(1.0))
            .ok_or((1, format!("{}: no history row at t = {t}", path.display())))?;
        let mut prof_err: f64 = 0.0;
        let (mut num, mut ana) = (Vec::new(), Vec::new());
        for (i, pt) in prof_pts.iter().enumerate() {
            let s = if solution == "terzaghi" { pt[1] } else { pt[0] };
            let ph = col(&format!("verify_p_{i:02}"))?[row] - p_init;
            let pa = reference.pressure(s, t);
            prof_err = prof_err.max((ph - pa).abs() / p0);
            num.push((s, ph / p0));
        }
        let smax = prof_pts
            .last()
            .map(|p| if solution == "terzaghi" { p[1] } else { p[0] })
            .unwrap_or(1.0);
        for j in 0..=200 {
            let s = smax * j as f64 / 200.0;
            ana.push((s, reference.pressure(s, t) / p0));
        }
        // point pressure: Terzaghi base (first profile point), Mandel centre (first point)
        let ph = col("verify_p_00")?[row] - p_init;
        let pa = reference.pressure(
            if solution == "terzaghi" {
                prof_pts[0][1]
            } else {
                0.0
            },
            t,
        );
        let uh = col("verify_uy_top")?[row];
        let ua = reference.top_displacement(t);
        rows.push(PoroRow {
            time_s: t,
            t_dim: reference.t_dim(t),
            profile_error: prof_err,
            point_pressure: [ph, pa, (ph - pa).abs() / p0],
            displacement: [uh, ua, (uh - ua).abs() / ua.abs()],
        });
        fig.series
            .push(Series::new(format!("t = {t} s"), num, SeriesStyle::Line));
        fig.series.push(Series::new("", ana, SeriesStyle::Dashed));
    }
    let mut maxe = [0.0f64; 3];
    for r in &rows {
        maxe[0] = maxe[0].max(r.profile_error);
        maxe[1] = maxe[1].max(r.point_pressure[2]);
        maxe[2] = maxe[2].max(r.displacement[2]);
    }
    if let Err(e) = line_plot(&dir.join("profile_vs_analytic.png"), &fig) {
        eprintln!(
            "warning: {}: profile figure not written: {e}",
            dir.display()
        );
    }
    let v = PoroVerification {
        solution,
        p0_pa: p0,
        rows,
        max_errors: maxe,
        steps: res.summary.counters.steps,
        wall_time_s: res.summary.wall_time_s,
        dofs: res.summary.dofs.total,
        mass_balance_error: res.summary.mass_balance_error,
        run: res.summary.clone(),
    };
    let t = table(&v);
    std::fs::write(dir.join("verification.md"), &t)
        .map_err(|e| (4, format!("{}: {e}", dir.display())))?;
    let json = serde_json::to_string_pretty(&v).unwrap_or_default();
    std::fs::write(dir.join("verification.json"), json)
        .map_err(|e| (4, format!("{}: {e}", dir.display())))?;
    Ok(v)
}

/// Markdown table of a poroelastic verification.
pub fn table(v: &PoroVerification) -> String {
    let (pname, uname) = if v.solution == "terzaghi" {
        ("p base", "settlement")
    } else {
        ("p centre", "plate u_y")
    };
    let mut s = format!(
        "| t (s) | T | profile err | {pname} / p0 | exact | err | {uname} (mm) | exact | err |\n|---|---|---|---|---|---|---|---|---|\n"
    );
    for r in &v.rows {
        s += &format!(
            "| {:.4e} | {:.4} | {:.3} % | {:.5} | {:.5} | {:.3} % | {:.5} | {:.5} | {:.3} % |\n",
            r.time_s,
            r.t_dim,
            100.0 * r.profile_error,
            r.point_pressure[0] / v.p0_pa,
            r.point_pressure[1] / v.p0_pa,
            100.0 * r.point_pressure[2],
            r.displacement[0] * 1e3,
            r.displacement[1] * 1e3,
            100.0 * r.displacement[2]
        );
    }
    s
}

/// Names of the three norms.
pub const NORMS: [&str; 3] = [
    "pressure profile (Linf/p0)",
    "point pressure (/p0)",
    "displacement (rel)",
];

/// Prints the result and returns the misses.
pub fn report(name: &str, v: &PoroVerification) -> Vec<String> {
    println!(
        "\n## {name}  p0 = {:.6e} Pa, {} dofs, {} steps, {:.2} s, mass balance {:.1e}",
        v.p0_pa, v.dofs, v.steps, v.wall_time_s, v.mass_balance_error
    );
    print!("{}", table(v));
    let names = [
        "pressure profile (Linf/p0)",
        "point pressure (/p0)",
        "displacement (rel)",
    ];
    let mut failed = Vec::new();
    for i in 0..3 {
        let ok = v.max_errors[i] <= TARGET;
        println!(
            "max error {:<28} {:6.3} %  (target {:.1} %)  {}",
            names[i],
            100.0 * v.max_errors[i],
            100.0 * TARGET,
            if ok { "PASS" } else { "FAIL" }
        );
        if !ok {
            failed.push(format!(
                "{name}: {} {:.3} %",
                names[i],
                100.0 * v.max_errors[i]
            ));
        }
    }
    failed
}
