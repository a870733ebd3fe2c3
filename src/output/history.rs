//! `history.csv`: one row per accepted step, flushed as it is written so a run that stops keeps
//! every converged step. Volumes are m³ per metre of out-of-plane height, for the whole
//! (symmetric) fracture: modelled volume / `injection.share`.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::vtu::OutputError;

/// One row.
#[derive(Clone, Debug, Default)]
pub struct Row {
    pub time_s: f64,
    pub dt_s: f64,
    pub newton_iters: usize,
    pub step_cuts: usize,
    pub inj_pressure_pa: f64,
    pub net_pressure_pa: f64,
    pub injected_volume_m3: f64,
    pub fracture_volume_m3: f64,
    pub leakoff_volume_m3: f64,
    pub mass_balance_error: f64,
    pub half_length_m: f64,
    pub max_aperture_m: f64,
    pub inlet_aperture_m: f64,
    pub process_zone_elements: usize,
    pub process_zone_length_m: f64,
    pub network_length_m: f64,
    /// Cohesive tip (farthest damaged point) and LEFM-equivalent length 4V/(πw0) (m).
    pub tip_length_m: f64,
    pub equivalent_length_m: f64,
    pub residual_u: f64,
    pub residual_pf: f64,
    pub factor_s: f64,
    /// Estimated local time error of the step (`Simulation::time_error`, the larger of the u and
    /// p_m estimates; 0 on the first step).
    pub time_error: f64,
    /// Per-cluster lengths, in cluster order.
    pub cluster_lengths: Vec<f64>,
    /// Values of the extra columns (matrix-flow volumes, probes), in header order.
    pub extra: Vec<f64>,
}

pub const COLUMNS: [&str; 22] = [
    "time_s",
    "dt_s",
    "newton_iters",
    "step_cuts",
    "inj_pressure_pa",
    "net_pressure_pa",
    "injected_volume_m3",
    "fracture_volume_m3",
    "leakoff_volume_m3",
    "mass_balance_error",
    "half_length_m",
    "max_aperture_m",
    "inlet_aperture_m",
    "process_zone_elements",
    "process_zone_length_m",
    "network_length_m",
    "tip_length_m",
    "equivalent_length_m",
    "residual_u",
    "residual_pf",
    "factor_s",
    "time_error",
];

pub struct HistoryWriter {
    path: PathBuf,
    w: csv::Writer<BufWriter<File>>,
    /// Data rows in the file (without the header).
    rows: usize,
}

fn io(path: &Path, e: impl std::fmt::Display) -> OutputError {
    OutputError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl HistoryWriter {
    /// Creates the file with its header; `clusters` names the per-cluster length columns, `extra`
    /// the columns after them.
    pub fn create(
        path: &Path,
        clusters: &[String],
        extra: &[String],
    ) -> Result<HistoryWriter, OutputError> {
        let f = File::create(path).map_err(|e| OutputError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        let mut w = csv::Writer::from_writer(BufWriter::new(f));
        let mut head: Vec<String> = COLUMNS.iter().map(|s| s.to_string()).collect();
        head.extend(clusters.iter().map(|c| format!("length_m_{c}")));
        head.extend(extra.iter().cloned());
        w.write_record(&head).map_err(|e| io(path, e))?;
        w.flush().map_err(|e| io(path, e))?;
        Ok(HistoryWriter {
            path: path.to_path_buf(),
            w,
            rows: 0,
        })
    }

    /// Continues the history of a restarted run: when `path` has this header and at least `rows`
    /// data rows, keeps the first `rows` of them (dropping what an interrupted run wrote after
    /// its checkpoint) and appends; otherwise starts a new file. Returns whether the old rows
    /// were kept.
    pub fn resume(
        path: &Path,
        clusters: &[String],
        extra: &[String],
        rows: usize,
    ) -> Result<(HistoryWriter, bool), OutputError> {
        let mut head: Vec<String> = COLUMNS.iter().map(|s| s.to_string()).collect();
        head.extend(clusters.iter().map(|c| format!("length_m_{c}")));
        head.extend(extra.iter().cloned());
        let header = head.join(",");
        let kept = std::fs::read_to_string(path).ok().and_then(|text| {
            let lines: Vec<&str> = text.lines().collect();
            (lines.first() == Some(&header.as_str()) && lines.len() > rows)
                .then(|| lines[..=rows].join("\n") + "\n")
        });
        let Some(text) = kept else {
            return Ok((Self::create(path, clusters, extra)?, false));
        };
        std::fs::write(path, text).map_err(|e| OutputError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        let f = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| OutputError::Io {
                path: path.to_path_buf(),
                source: e,
            })?;
        let w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(BufWriter::new(f));
        Ok((
            HistoryWriter {
                path: path.to_path_buf(),
                w,
                rows,
            },
            true,
        ))
    }

    pub fn write(&mut self, r: &Row) -> Result<(), OutputError> {
        let f = |v: f64| format!("{v:.10e}");
        let mut rec = vec![
            f(r.time_s),
            f(r.dt_s),
            r.newton_iters.to_string(),
            r.step_cuts.to_string(),
            f(r.inj_pressure_pa),
            f(r.net_pressure_pa),
            f(r.injected_volume_m3),
            f(r.fracture_volume_m3),
            f(r.leakoff_volume_m3),
            f(r.mass_balance_error),
            f(r.half_length_m),
            f(r.max_aperture_m),
            f(r.inlet_aperture_m),
            r.process_zone_elements.to_string(),
            f(r.process_zone_length_m),
            f(r.network_length_m),
            f(r.tip_length_m),
            f(r.equivalent_length_m),
            f(r.residual_u),
            f(r.residual_pf),
            f(r.factor_s),
            f(r.time_error),
        ];
        rec.extend(r.cluster_lengths.iter().map(|&v| f(v)));
        rec.extend(r.extra.iter().map(|&v| f(v)));
        self.w.write_record(&rec).map_err(|e| io(&self.path, e))?;
        self.w.flush().map_err(|e| io(&self.path, e))?;
        self.rows += 1;
        Ok(())
    }

    /// Data rows in the file.
    pub fn rows(&self) -> usize {
        self.rows
    }
}

/// Reads a history file back as columns (used by `verify`, `converge` and tests).
pub fn read_history(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let mut rd = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let head: Vec<String> = rd
        .headers()
        .map_err(|e| format!("{}: {e}", path.display()))?
        .iter()
        .map(String::from)
        .collect();
    let mut cols = vec![Vec::new(); head.len()];
    for (i, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| format!("{}: row {}: {e}", path.display(), i + 2))?;
        for (j, v) in rec.iter().enumerate() {
            let x: f64 = v
                .parse()
                .map_err(|_| format!("{}: row {}: '{v}' is not a number", path.display(), i + 2))?;
            if let Some(c) = cols.get_mut(j) {
                c.push(x);
            }
        }
    }
    Ok((head, cols))
}
