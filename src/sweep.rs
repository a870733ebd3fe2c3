//! `monofrac sweep CASE --vary KEY=v1,v2,...`: a parametric study.
//!
//! Every `--vary` names a case key (dotted path, as `--set`) and its values; with several, the
//! sweep runs their Cartesian product. Each point runs the case with the base `--set` overrides
//! and its values into `OUT/<key>=<value>[,<key>=<value>...]/` (a full run folder: history,
//! summary, fields, figures). All points are loaded and validated before the first run, so a
//! bad key or value stops the sweep at once; a point that fails to converge is recorded with
//! what it reached and the sweep goes on. Output: `sweep.csv` and `sweep.md` (one row per
//! point: status, time reached, steps, Newton iterations, wall time, and the final metrics of
//! DESIGN.md §6), `fracture_geometries.png` (one panel per point, same frame, coloured by
//! failure mode) for scenes with fracturable regions, and `sweep.png` (lengths against the
//! value) when one numeric key is varied. Exit code 3 when a point failed. `--jobs N` runs N
//! points at once in threads (each run is single-threaded; the faer backend only); the table
//! keeps the points' order and their values do not depend on N.

use std::path::{Path, PathBuf};

use crate::case::Case;
use crate::output::plot::{line_plot, segment_grid, PlotSpec, Series, SeriesStyle};
use crate::run::{geometry_legend, plot_segments, run_case, GeometrySegment, RunOptions};

/// One `--vary KEY=v1,v2,...`.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    pub key: String,
    pub values: Vec<String>,
}

impl std::str::FromStr for Vary {
    type Err = String;
    /// `KEY=v1,v2,...`; commas inside brackets belong to a value (`time.output_times=[1,2],[3]`).
    fn from_str(s: &str) -> Result<Self, String> {
        let (key, vals) = s
            .split_once('=')
            .ok_or_else(|| format!("--vary {s}: expected KEY=v1,v2,..."))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(format!("--vary {s}: empty key"));
        }
        let mut values = Vec::new();
        let (mut depth, mut cur) = (0i32, String::new());
        for c in vals.chars() {
            match c {
                '[' | '{' => depth += 1,
                ']' | '}' => depth -= 1,
                _ => {}
            }
            if c == ',' && depth == 0 {
                values.push(std::mem::take(&mut cur));
            } else {
                cur.push(c);
            }
        }
        values.push(cur);
        let values: Vec<String> = values.into_iter().map(|v| v.trim().to_string()).collect();
        if values.iter().any(|v| v.is_empty()) {
            return Err(format!("--vary {s}: empty value"));
        }
        Ok(Vary {
            key: key.to_string(),
            values,
        })
    }
}

/// The points of the study: the Cartesian product of the varied values, as `(key, value)`
/// lists in the order the keys were given (the last key varies fastest).
pub fn points(vary: &[Vary]) -> Vec<Vec<(String, String)>> {
    let mut pts: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for v in vary {
        pts = pts
            .into_iter()
            .flat_map(|p| {
                v.values.iter().map(move |x| {
                    let mut q = p.clone();
                    q.push((v.key.clone(), x.clone()));
                    q
                })
            })
            .collect();
    }
    pts
}

/// Folder name of a point: `key=value` joined by commas, characters a file system or a shell
/// would trip on replaced by `_`.
pub fn point_dir(point: &[(String, String)]) -> String {
    point
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(",")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._=,+-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Columns of `sweep.csv` after the varied keys: (header, path in summary.json).
const COLUMNS: [(&str, &str); 16] = [
    ("status", "status"),
    ("time_reached_s", "time_reached_s"),
    ("steps", "steps"),
    ("newton_iterations", "newton_iterations"),
    ("rejected_steps", "rejected_steps"),
    ("wall_time_s", "wall_time_s"),
    ("half_length_m", "final_metrics.half_length_m"),
    ("max_aperture_m", "final_metrics.max_aperture_m"),
    ("net_pressure_pa", "final_metrics.net_pressure_pa"),
    ("network_length_m", "network_length_m"),
    ("branch_count", "branch_count"),
    ("tensile_failures", "tensile_failures"),
    ("shear_failures", "shear_failures"),
    ("final_angle_to_shmax_deg", "final_angle_to_shmax_deg"),
    ("tortuosity", "tortuosity"),
    ("mass_balance_error", "mass_balance_error"),
];

/// One point's row: the values of [`COLUMNS`] read from its `summary.json` (empty where the
/// run wrote none, e.g. it failed before its first step).
fn row(dir: &Path) -> Vec<String> {
    let v: Option<serde_json::Value> = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok());
    COLUMNS
        .iter()
        .map(|(_, path)| {
            let x = v
                .as_ref()
                .and_then(|v| path.split('.').try_fold(v, |v, k| v.get(k)));
            match x {
                Some(serde_json::Value::String(s)) => s.clone(),
                Some(serde_json::Value::Number(n)) => match n.as_f64() {
                    Some(f) if n.is_f64() => format!("{f:.6e}"),
                    _ => n.to_string(),
                },
                Some(o) => o.to_string(),
                None => String::new(),
            }
        })
        .collect()
}

/// Reads `fracture_geometry.csv` of a run: segments and the zone's bounding box.
pub fn read_geometry(path: &Path) -> Option<(Vec<GeometrySegment>, Option<[f64; 4]>)> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut bbox = None;
    let mut segs = Vec::new();
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("# zone bbox ") {
            let v: Vec<f64> = rest
                .split([' ', ';'])
                .take(4)
                .filter_map(|x| x.parse().ok())
                .collect();
            if v.len() == 4 {
                bbox = Some([v[0], v[1], v[2], v[3]]);
            }
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 5 || f[0] == "x0_m" {
            continue;
        }
        let n: Vec<f64> = f[..4].iter().filter_map(|x| x.parse().ok()).collect();
        let k = crate::run::GEOMETRY_COLORS
            .iter()
            .position(|(name, _)| *name == f[4])?;
        if n.len() == 4 {
            segs.push(([n[0], n[1]], [n[2], n[3]], k));
        }
    }
    Some((segs, bbox))
}

/// A finished point: its table row and whether it failed.
type Finished = (Vec<String>, bool);

/// `monofrac sweep`: `jobs` points run at once (each run is single-threaded).
pub fn sweep_command(
    case: &Path,
    vary: &[Vary],
    sets: &[String],
    out: &Path,
    opts: &RunOptions,
    jobs: usize,
) -> Result<(), (i32, String)> {
    if vary.is_empty() {
        return Err((2, "sweep: give at least one --vary KEY=v1,v2,...".into()));
    }
    if jobs == 0 {
        return Err((2, "sweep: --jobs must be at least 1".into()));
    }
    let pts = points(vary);
    // validate every point before running any
    let point_sets = |p: &[(String, String)]| -> Vec<String> {
        let mut s = sets.to_vec();
        s.extend(p.iter().map(|(k, v)| format!("{k}={v}")));
        s
    };
    for p in &pts {
        let c = Case::load(case, &point_sets(p)).map_err(|e| (2, e.to_string()))?;
        if jobs > 1 && c.linear_solver.backend() != "faer" {
            return Err((
                2,
                format!(
                    "{}: --jobs {jobs} runs points in threads of one process, which the {} backend does not support; use --jobs 1",
                    case.display(),
                    c.linear_solver.backend()
                ),
            ));
        }
    }
    let io = |e: std::io::Error| (4, format!("{}: {e}", out.display()));
    std::fs::create_dir_all(out).map_err(io)?;
    let mut header: Vec<String> = vary.iter().map(|v| v.key.clone()).collect();
    header.extend(COLUMNS.iter().map(|(h, _)| h.to_string()));
    let dirs: Vec<PathBuf> = pts.iter().map(|p| out.join(point_dir(p))).collect();
    // per point: its row once it finished, and whether it failed
    let done: std::sync::Mutex<Vec<Option<Finished>>> =
        std::sync::Mutex::new(vec![None; pts.len()]);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let wall = std::time::Instant::now();
    let n = pts.len();
    let write_err: std::sync::Mutex<Option<(i32, String)>> = std::sync::Mutex::new(None);
    std::thread::scope(|sc| {
        for _ in 0..jobs.min(n) {
            sc.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                if i >= n {
                    break;
                }
                let (p, dir) = (&pts[i], &dirs[i]);
                let name = point_dir(p);
                println!(
                    "sweep [{}/{n}] {name} (elapsed {:.0} s)",
                    i + 1,
                    wall.elapsed().as_secs_f64()
                );
                // a stale summary from an earlier sweep must not stand in for this run's
                let _ = std::fs::remove_file(dir.join("summary.json"));
                let _ = std::fs::remove_file(dir.join("fracture_geometry.csv"));
                let failed = match run_case(case, &point_sets(p), dir, opts) {
                    Ok(_) => false,
                    Err(e) => {
                        println!("sweep [{}/{n}] {name}: {e}", i + 1);
                        true
                    }
                };
                let mut r: Vec<String> = p.iter().map(|(_, v)| v.clone()).collect();
                r.extend(row(dir));
                let mut d = done.lock().unwrap_or_else(|e| e.into_inner());
                d[i] = Some((r, failed));
                // the table so far, so an interrupted sweep keeps what it computed
                let rows: Vec<Vec<String>> = d.iter().flatten().map(|(r, _)| r.clone()).collect();
                if let Err(e) = write_tables(out, &header, &rows) {
                    *write_err.lock().unwrap_or_else(|e| e.into_inner()) = Some(io(e));
                }
            });
        }
    });
    if let Some(e) = write_err.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e);
    }
    let done = done.into_inner().unwrap_or_else(|e| e.into_inner());
    let rows: Vec<Vec<String>> = done.iter().flatten().map(|(r, _)| r.clone()).collect();
    let failed: Vec<String> = done
        .iter()
        .zip(&pts)
        .filter(|(d, _)| d.as_ref().is_some_and(|(_, f)| *f))
        .map(|(_, p)| point_dir(p))
        .collect();
    let md = write_tables(out, &header, &rows).map_err(io)?;
    println!("{md}");
    figures(out, vary, &pts, &dirs, &rows).map_err(|e| (4, e))?;
    println!("written: {}", out.join("sweep.csv").display());
    if failed.is_empty() {
        Ok(())
    } else {
        Err((
            3,
            format!(
                "sweep: {} of {} points did not reach time.end ({}); their rows in {} show how far they got",
                failed.len(),
                pts.len(),
                failed.join("; "),
                out.join("sweep.csv").display()
            ),
        ))
    }
}

/// Writes `sweep.csv` and `sweep.md`; returns the Markdown table.
fn write_tables(out: &Path, header: &[String], rows: &[Vec<String>]) -> std::io::Result<String> {
    let mut csv = header.join(",") + "\n";
    for r in rows {
        csv += &(r
            .iter()
            .map(|c| {
                if c.contains(',') {
                    format!("\"{c}\"")
                } else {
                    c.clone()
                }
            })
            .collect::<Vec<_>>()
            .join(",")
            + "\n");
    }
    std::fs::write(out.join("sweep.csv"), csv)?;
    let mut md = format!("| {} |\n", header.join(" | "));
    md += &format!("|{}\n", "---|".repeat(header.len()));
    let nk = header.len() - COLUMNS.len();
    for r in rows {
        let cells: Vec<String> = r
            .iter()
            .enumerate()
            .map(|(i, c)| match c.parse::<f64>() {
                Ok(f) if i >= nk && c.contains('e') => {
                    if f != 0.0 && !(1e-2..1e4).contains(&f.abs()) {
                        format!("{f:.4e}")
                    } else {
                        format!("{f:.4}")
                    }
                }
                _ => c.clone(),
            })
            .collect();
        md += &format!("| {} |\n", cells.join(" | "));
    }
    std::fs::write(out.join("sweep.md"), &md)?;
    Ok(md)
}

fn figures(
    out: &Path,
    vary: &[Vary],
    pts: &[Vec<(String, String)>],
    dirs: &[PathBuf],
    rows: &[Vec<String>],
) -> Result<(), String> {
    // fracture geometries side by side, one frame for all
    let mut panels = Vec::new();
    let mut bbox: Option<[f64; 4]> = None;
    for (p, d) in pts.iter().zip(dirs) {
        if let Some((segs, bb)) = read_geometry(&d.join("fracture_geometry.csv")) {
            if let Some(b) = bb {
                bbox = Some(match bbox {
                    None => b,
                    Some(a) => [
                        a[0].min(b[0]),
                        a[1].min(b[1]),
                        a[2].max(b[2]),
                        a[3].max(b[3]),
                    ],
                });
            }
            let label = p
                .iter()
                .map(|(k, v)| format!("{}={v}", k.rsplit('.').next().unwrap_or(k)))
                .collect::<Vec<_>>()
                .join(", ");
            panels.push((label, plot_segments(&segs)));
        }
    }
    if !panels.is_empty() {
        let ncols = if panels.len() == 4 { 2 } else { 3 };
        segment_grid(
            &out.join("fracture_geometries.png"),
            &panels,
            ncols,
            bbox,
            &geometry_legend(),
        )
        .map_err(|e| e.to_string())?;
    }
    // lengths against the value of a single numeric key
    if vary.len() == 1 {
        let xs: Option<Vec<f64>> = vary[0].values.iter().map(|v| v.parse().ok()).collect();
        let nk = 1;
        let col = |name: &str| COLUMNS.iter().position(|(h, _)| *h == name).map(|i| i + nk);
        if let (Some(xs), Some(ih), Some(inet)) =
            (xs, col("half_length_m"), col("network_length_m"))
        {
            let series = |i: usize| -> Vec<(f64, f64)> {
                xs.iter()
                    .zip(rows)
                    .filter_map(|(&x, r)| r[i].parse::<f64>().ok().map(|y| (x, y)))
                    .collect()
            };
            let mut spec = PlotSpec::new(
                format!("Sweep over {}", vary[0].key),
                &vary[0].key,
                "length (m)",
            );
            spec.series.push(Series::new(
                "half-length",
                series(ih),
                SeriesStyle::LineMarkers,
            ));
            let net = series(inet);
            if net.iter().any(|&(_, y)| y > 0.0) {
                spec.series
                    .push(Series::new("network length", net, SeriesStyle::LineMarkers));
            }
            if spec.series.iter().any(|s| s.points.len() >= 2) {
                line_plot(&out.join("sweep.png"), &spec).map_err(|e| e.to_string())?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vary_splits_values_outside_brackets_only() {
        let v: Vary = "stress.shmax_compressive=12e6, 16e6,20e6".parse().unwrap();
        assert_eq!(v.key, "stress.shmax_compressive");
        assert_eq!(v.values, ["12e6", "16e6", "20e6"]);
        let v: Vary = "time.output_times=[1.0,2.0],[3.0]".parse().unwrap();
        assert_eq!(v.values, ["[1.0,2.0]", "[3.0]"]);
        assert!("novalue".parse::<Vary>().is_err());
        assert!("a.b=1,,2".parse::<Vary>().is_err());
        assert!("=1".parse::<Vary>().is_err());
    }

    #[test]
    fn points_are_the_cartesian_product_last_key_fastest() {
        let v = [
            Vary {
                key: "a".into(),
                values: vec!["1".into(), "2".into()],
            },
            Vary {
                key: "b".into(),
                values: vec!["x".into(), "y".into(), "z".into()],
            },
        ];
        let p = points(&v);
        assert_eq!(p.len(), 6);
        assert_eq!(point_dir(&p[0]), "a=1,b=x");
        assert_eq!(point_dir(&p[5]), "a=2,b=z");
        let q = vec![("mesh.fracture_paths".to_string(), "[\"c a\"]".to_string())];
        assert_eq!(point_dir(&q), "mesh.fracture_paths=__c_a__");
    }

    #[test]
    fn geometry_csv_reads_back_segments_states_and_frame() {
        let d = std::env::temp_dir().join(format!("monofrac-geom-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("fracture_geometry.csv");
        std::fs::write(
            &p,
            "# zone bbox 0.0e0 -1.0e0 1.0e1 1.0e0; t = 5.0e0 s\nx0_m,y0_m,x1_m,y1_m,state\n\
             0.0e0,0.0e0,1.5e-1,0.0e0,tensile\n1.5e-1,0.0e0,3.0e-1,1.0e-2,shear\n\
             3.0e-1,1.0e-2,4.5e-1,1.0e-2,damaged\n",
        )
        .unwrap();
        let (segs, bb) = read_geometry(&p).unwrap();
        assert_eq!(bb, Some([0.0, -1.0, 10.0, 1.0]));
        assert_eq!(segs.len(), 3);
        assert_eq!(segs[1], ([0.15, 0.0], [0.3, 0.01], 1));
        assert_eq!(segs[2].2, 2);
        assert!(read_geometry(&d.join("missing.csv")).is_none());
        let _ = std::fs::remove_dir_all(&d);
    }
}
