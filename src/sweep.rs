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

/// One named combination of a `--schedule` file.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleEntry {
    /// The point's name: its folder and its row label.
    pub name: String,
    /// Case keys (dotted paths, as `--set`) and their values.
    pub set: toml::Table,
}

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ScheduleFile {
    schedule: Vec<ScheduleEntry>,
}

/// Reads a schedule file: `[[schedule]]` tables with a `name` and a `set` table of dotted keys,
/// e.g. `set = { "wellbore.cluster_spacing" = 10, "fluid.viscosity" = 1e-3 }`.
///
/// # Errors
/// A one-line message naming the file (and the TOML line), an empty schedule, a repeated name or
/// one that is not a plain folder name.
pub fn read_schedule(path: &Path) -> Result<Vec<ScheduleEntry>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let f: ScheduleFile = toml::from_str(&text).map_err(|e| {
        let line = e
            .span()
            .map(|sp| text[..sp.start.min(text.len())].matches('\n').count() + 1);
        let msg = e.message().trim().replace('\n', " ");
        match line {
            Some(l) => format!("{}: line {l}: {msg}", path.display()),
            None => format!("{}: {msg}", path.display()),
        }
    })?;
    if f.schedule.is_empty() {
        return Err(format!("{}: no [[schedule]] entries", path.display()));
    }
    for (i, e) in f.schedule.iter().enumerate() {
        if e.name.is_empty()
            || e.name
                .chars()
                .any(|c| !(c.is_ascii_alphanumeric() || "._+-".contains(c)))
        {
            return Err(format!(
                "{}: schedule[{i}].name = \"{}\": use letters, digits and . _ + - only (it names a folder)",
                path.display(),
                e.name
            ));
        }
        if f.schedule[..i].iter().any(|o| o.name == e.name) {
            return Err(format!(
                "{}: schedule[{i}].name = \"{}\" repeats an earlier entry",
                path.display(),
                e.name
            ));
        }
    }
    Ok(f.schedule)
}

/// One point of a sweep: its folder name and its `(key, value)` overrides.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub name: String,
    pub cells: Vec<(String, String)>,
}

/// The points of a sweep: every schedule entry (or one empty entry) times the Cartesian product
/// of the `--vary` values.
pub fn sweep_points(schedule: &[ScheduleEntry], vary: &[Vary]) -> Vec<Point> {
    let grid = points(vary);
    // (name, overrides) of each schedule entry; one unnamed, empty entry without a schedule
    type Entry = (Option<String>, Vec<(String, String)>);
    let base: Vec<Entry> = if schedule.is_empty() {
        vec![(None, Vec::new())]
    } else {
        schedule
            .iter()
            .map(|e| {
                let cells = e
                    .set
                    .iter()
                    .map(|(k, v)| {
                        let v = match v {
                            toml::Value::String(s) => s.clone(),
                            other => other.to_string(),
                        };
                        (k.clone(), v)
                    })
                    .collect();
                (Some(e.name.clone()), cells)
            })
            .collect()
    };
    let mut out = Vec::new();
    for (name, cells) in &base {
        for g in &grid {
            let mut c = cells.clone();
            c.extend(g.iter().cloned());
            let name = match (name, g.is_empty()) {
                (Some(n), true) => n.clone(),
                (Some(n), false) => format!("{n},{}", point_dir(g)),
                (None, _) => point_dir(g),
            };
            out.push(Point { name, cells: c });
        }
    }
    out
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
const COLUMNS: [(&str, &str); 17] = [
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
    ("deflection_deg", "final_metrics.deflection_deg"),
    ("mass_balance_error", "mass_balance_error"),
];

/// One point's row: the values of [`COLUMNS`] read from its `summary.json` (empty where the
/// run wrote none, e.g. it failed before its first step), then the whole-fracture length of
/// each of `clusters`, the middle cluster's share of their sum (odd cluster counts) and the
/// clusters' mean deflection (degrees from S_Hmax).
fn row(dir: &Path, clusters: &[String]) -> Vec<String> {
    let v: Option<serde_json::Value> = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok());
    let mut r = fixed_columns(v.as_ref());
    if clusters.is_empty() {
        return r;
    }
    let per = |key: &str| -> Vec<Option<f64>> {
        clusters
            .iter()
            .map(|c| {
                v.as_ref()?
                    .get("final_metrics")?
                    .get("clusters")?
                    .as_array()?
                    .iter()
                    .find(|x| x.get("name").and_then(|n| n.as_str()) == Some(c))?
                    .get(key)?
                    .as_f64()
            })
            .collect()
    };
    let lengths = per("length_m");
    r.extend(
        lengths
            .iter()
            .map(|l| l.map_or(String::new(), |l| format!("{l:.6e}"))),
    );
    let present: Vec<f64> = lengths.iter().flatten().copied().collect();
    let total: f64 = present.iter().sum();
    r.push(
        if present.len() % 2 == 1 && present.len() == lengths.len() && total > 0.0 {
            format!("{:.6e}", present[present.len() / 2] / total)
        } else {
            String::new()
        },
    );
    let defl: Vec<f64> = per("deflection_deg").into_iter().flatten().collect();
    r.push(if defl.len() == clusters.len() {
        format!("{:.6e}", defl.iter().sum::<f64>() / defl.len() as f64)
    } else {
        String::new()
    });
    r
}

fn fixed_columns(v: Option<&serde_json::Value>) -> Vec<String> {
    COLUMNS
        .iter()
        .map(|(_, path)| {
            let x = v.and_then(|v| path.split('.').try_fold(v, |v, k| v.get(k)));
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

/// The record of what a point ran (`sweep_point.json` in its folder): a later sweep with the
/// same record and a `summary.json` beside it reuses the point instead of running it again.
#[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct PointRecord {
    case: String,
    /// FNV-1a hash of the case file and its mesh file (hex).
    inputs_hash: String,
    sets: Vec<String>,
}

/// FNV-1a (64 bit) over the case file's and the mesh file's bytes: a change of either makes a
/// finished point stale. Written here: one hash does not justify a crate.
pub(crate) fn inputs_hash(case: &Path, mesh: &Path) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in [case, mesh] {
        for b in std::fs::read(p).unwrap_or_default() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        h ^= 0xff;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Whether `dir` holds a finished run of exactly `rec` (its record matches and it wrote its
/// summary, completed or failed; an interrupted point is not finished).
fn finished_earlier(dir: &Path, rec: &PointRecord) -> bool {
    same_record(dir, rec) && dir.join("summary.json").exists() && row_status(dir) != "interrupted"
}

/// Whether `dir` last ran the point `rec` (its `sweep_point.json` matches).
fn same_record(dir: &Path, rec: &PointRecord) -> bool {
    std::fs::read_to_string(dir.join("sweep_point.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<PointRecord>(&t).ok())
        .is_some_and(|r| r == *rec)
}

/// The last checkpoint (`checkpoints/step_<N>.ckpt`, largest N) of an unfinished point whose
/// record is `rec`: a sweep run with `--checkpoint-every` and stopped continues from it.
fn resumable_checkpoint(dir: &Path, rec: &PointRecord) -> Option<PathBuf> {
    if !same_record(dir, rec) {
        return None;
    }
    std::fs::read_dir(dir.join("checkpoints"))
        .ok()?
        .filter_map(|e| {
            let p = e.ok()?.path();
            let n = p
                .file_name()?
                .to_str()?
                .strip_prefix("step_")?
                .strip_suffix(".ckpt")?
                .parse::<usize>()
                .ok()?;
            Some((n, p))
        })
        .max_by_key(|(n, _)| *n)
        .map(|(_, p)| p)
}

/// What to sweep: the `--vary` keys, a `--schedule` file, whether to rerun finished points.
#[derive(Clone, Debug, Default)]
pub struct SweepSpec {
    pub vary: Vec<Vary>,
    pub schedule: Option<PathBuf>,
    /// Run every point again, even those a previous sweep into the same folder finished.
    pub fresh: bool,
}

/// `monofrac sweep`: `jobs` points run at once (each run is single-threaded). A point whose
/// folder holds a finished run of the same case, mesh and overrides is not run again (an
/// interrupted sweep resumes where it stopped) unless `spec.fresh`.
pub fn sweep_command(
    case: &Path,
    spec: &SweepSpec,
    sets: &[String],
    out: &Path,
    opts: &RunOptions,
    jobs: usize,
) -> Result<(), (i32, String)> {
    let vary = &spec.vary;
    let schedule = match &spec.schedule {
        Some(p) => read_schedule(p).map_err(|e| (2, e))?,
        None => Vec::new(),
    };
    if vary.is_empty() && schedule.is_empty() {
        return Err((
            2,
            "sweep: give at least one --vary KEY=v1,v2,... or a --schedule FILE".into(),
        ));
    }
    if jobs == 0 {
        return Err((2, "sweep: --jobs must be at least 1".into()));
    }
    for (i, v) in vary.iter().enumerate() {
        if vary[..i].iter().any(|w| w.key == v.key) {
            return Err((
                2,
                format!(
                    "sweep: --vary {} is given twice; list all its values in one --vary {}=v1,v2,...",
                    v.key, v.key
                ),
            ));
        }
    }
    let pts = sweep_points(&schedule, vary);
    // validate every point before running any
    let point_sets = |p: &Point| -> Vec<String> {
        let mut s = sets.to_vec();
        s.extend(p.cells.iter().map(|(k, v)| format!("{k}={v}")));
        s
    };
    let mut records = Vec::new();
    let mut n_clusters = 0;
    for p in &pts {
        let c = Case::load(case, &point_sets(p)).map_err(|e| {
            let e = e.to_string();
            (
                2,
                if schedule.is_empty() {
                    e
                } else {
                    format!("{e} (point {})", p.name)
                },
            )
        })?;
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
        n_clusters = n_clusters.max(c.wellbore.as_ref().map_or(0, |w| w.n_clusters));
        records.push(PointRecord {
            case: case.display().to_string(),
            inputs_hash: inputs_hash(case, &c.mesh.file),
            sets: point_sets(p),
        });
    }
    let io = |e: std::io::Error| (4, format!("{}: {e}", out.display()));
    std::fs::create_dir_all(out).map_err(io)?;
    // the key columns: the schedule's name, then every key a point sets, in order of appearance
    let mut keys: Vec<String> = Vec::new();
    for p in &pts {
        for (k, _) in &p.cells {
            if !keys.contains(k) {
                keys.push(k.clone());
            }
        }
    }
    let mut header: Vec<String> = Vec::new();
    if !schedule.is_empty() {
        header.push("schedule".into());
    }
    header.extend(keys.iter().cloned());
    let nk = header.len();
    header.extend(COLUMNS.iter().map(|(h, _)| h.to_string()));
    let clusters: Vec<String> = if n_clusters > 1 {
        (1..=n_clusters).map(|c| format!("c{c}")).collect()
    } else {
        Vec::new()
    };
    header.extend(clusters.iter().map(|c| format!("length_m_{c}")));
    if n_clusters > 1 {
        header.push("middle_share".into());
        header.push("mean_deflection_deg".into());
    }
    let key_cells = |p: &Point| -> Vec<String> {
        let mut r = Vec::new();
        if !schedule.is_empty() {
            r.push(p.name.split(',').next().unwrap_or("").to_string());
        }
        r.extend(keys.iter().map(|k| {
            p.cells
                .iter()
                .rev()
                .find(|(kk, _)| kk == k)
                .map_or(String::new(), |(_, v)| v.clone())
        }));
        r
    };
    let dirs: Vec<PathBuf> = pts.iter().map(|p| out.join(&p.name)).collect();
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
                // after a stop signal no new point starts (the running ones stop at their
                // next Newton iteration and keep their output)
                if crate::interrupt::requested().is_some() {
                    break;
                }
                let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                if i >= n {
                    break;
                }
                let (p, dir, rec) = (&pts[i], &dirs[i], &records[i]);
                let name = &p.name;
                let failed = if !spec.fresh && finished_earlier(dir, rec) {
                    println!(
                        "sweep [{}/{n}] {name}: finished earlier, not run again",
                        i + 1
                    );
                    row_status(dir) != "completed"
                } else {
                    // an interrupted point of the same inputs continues from its last checkpoint
                    let resume = (!spec.fresh && opts.checkpoint_every > 0)
                        .then(|| resumable_checkpoint(dir, rec))
                        .flatten();
                    match &resume {
                        Some(ck) => println!(
                            "sweep [{}/{n}] {name} (elapsed {:.0} s): continuing from {}",
                            i + 1,
                            wall.elapsed().as_secs_f64(),
                            ck.display()
                        ),
                        None => println!(
                            "sweep [{}/{n}] {name} (elapsed {:.0} s)",
                            i + 1,
                            wall.elapsed().as_secs_f64()
                        ),
                    }
                    // a stale summary from an earlier sweep must not stand in for this run's
                    let _ = std::fs::remove_file(dir.join("summary.json"));
                    let _ = std::fs::remove_file(dir.join("fracture_geometry.csv"));
                    let _ = std::fs::create_dir_all(dir);
                    if resume.is_none() {
                        // checkpoints of other inputs or of a fresh rerun must not be resumed
                        let _ = std::fs::remove_dir_all(dir.join("checkpoints"));
                    }
                    let _ = std::fs::write(
                        dir.join("sweep_point.json"),
                        serde_json::to_string_pretty(rec).unwrap_or_default(),
                    );
                    let res = match &resume {
                        Some(ck) => {
                            match crate::run::restart_case(ck, Some(case), &rec.sets, Some(dir), opts)
                            {
                                // a checkpoint this build cannot read: the point runs again
                                Err(crate::run::RunError::Input(e)) => {
                                    println!(
                                        "sweep [{}/{n}] {name}: cannot continue ({e}); running it again",
                                        i + 1
                                    );
                                    let _ = std::fs::remove_dir_all(dir.join("checkpoints"));
                                    run_case(case, &rec.sets, dir, opts)
                                }
                                r => r,
                            }
                        }
                        None => run_case(case, &rec.sets, dir, opts),
                    };
                    match res {
                        Ok(_) => false,
                        Err(e) => {
                            println!("sweep [{}/{n}] {name}: {e}", i + 1);
                            true
                        }
                    }
                };
                let mut r = key_cells(p);
                r.extend(row(dir, &clusters));
                let mut d = done.lock().unwrap_or_else(|e| e.into_inner());
                d[i] = Some((r, failed));
                // the table so far, so an interrupted sweep keeps what it computed
                let rows: Vec<Vec<String>> = d.iter().flatten().map(|(r, _)| r.clone()).collect();
                if let Err(e) = write_tables(out, &header, nk, &rows) {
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
        .map(|(_, p)| p.name.clone())
        .collect();
    let md = write_tables(out, &header, nk, &rows).map_err(io)?;
    println!("{md}");
    let single_key = if schedule.is_empty() && vary.len() == 1 {
        Some(&vary[0])
    } else {
        None
    };
    figures(out, single_key, &pts, &dirs, &rows, nk).map_err(|e| (4, e))?;
    println!("written: {}", out.join("sweep.csv").display());
    if let Some(sig) = crate::interrupt::requested() {
        let stopped = dirs
            .iter()
            .zip(&done)
            .filter(|(d, f)| f.is_some() && row_status(d) == "interrupted")
            .count();
        let finished = done.iter().flatten().count() - stopped;
        return Err((
            crate::interrupt::exit_code(sig),
            format!(
                "sweep interrupted by {}: {finished} of {} points finished, {stopped} stopped at their last converged step, rows in {}; the same command reruns the stopped ones and runs the rest",
                crate::interrupt::name(sig),
                pts.len(),
                out.join("sweep.csv").display()
            ),
        ));
    }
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

/// The `status` of a run folder's summary.
fn row_status(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
        .and_then(|v| v.get("status").and_then(|s| s.as_str()).map(String::from))
        .unwrap_or_default()
}

/// Writes `sweep.csv` and `sweep.md`; returns the Markdown table.
fn write_tables(
    out: &Path,
    header: &[String],
    nk: usize,
    rows: &[Vec<String>],
) -> std::io::Result<String> {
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
    single_key: Option<&Vary>,
    pts: &[Point],
    dirs: &[PathBuf],
    rows: &[Vec<String>],
    nk: usize,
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
            let label = if p.name.contains('=') {
                p.cells
                    .iter()
                    .map(|(k, v)| format!("{}={v}", k.rsplit('.').next().unwrap_or(k)))
                    .collect::<Vec<_>>()
                    .join(", ")
            } else {
                p.name.clone()
            };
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
    if let Some(key) = single_key {
        let xs: Option<Vec<f64>> = key.values.iter().map(|v| v.parse().ok()).collect();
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
            let mut spec = PlotSpec::new(format!("Sweep over {}", key.key), &key.key, "length (m)");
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
