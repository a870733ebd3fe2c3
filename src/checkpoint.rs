//! Checkpoint and restart: the whole evolving state of a run in one file.
//!
//! `monofrac run CASE --checkpoint-every N` writes `OUT/checkpoints/step_<N>.ckpt` after every
//! N-th accepted step (and once more at the last converged step when a step fails);
//! `monofrac run --restart FILE` continues from it.
//!
//! # File
//! A MessagePack document (self-describing, field names stored; any MessagePack reader, e.g.
//! Python's `msgpack`, opens it) holding:
//! - `format` = `"monofrac-checkpoint"` and `version` (refused if unknown; see [`VERSION`]),
//! - the case as TOML text (after `--set`, mesh path absolute), re-validated on restart,
//! - [`SimState`]: unknowns of this and the previous step, the history variables (damage,
//!   loading ratio, failure mode, wetting and leak-off times, stored fluid), time, step sizes,
//!   counters and the volume ledgers of the mass balance,
//! - the run loop's own state: snapshots at stop times, field files written, history rows
//!   written.
//!
//! MessagePack keeps every `f64` bit for bit (JSON has no ∞, which dry nodes' wetting times are),
//! so a restarted run repeats the uninterrupted one exactly: `tests/restart.rs` requires the
//! history after the restart to match to 1e-10 relative.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::case::Case;
use crate::solve::SimState;

const FORMAT: &str = "monofrac-checkpoint";
/// Version written. History of the format:
/// - 1 (2026-12-15): the first;
/// - 2 (2026-12-24): Carter leak-off keeps the volume paid per interface element end
///   (`leak_paid`) instead of a clock per pressure node. Version-1 files written before that
///   change have no such entries: they restart a case without Carter leak-off (the entries
///   start at zero, which is what such a run holds), and are refused, with a message naming
///   the change, for a case with it (the old clocks do not convert exactly). Version-1 files
///   written after it (it came before the version was raised) carry the entries and restart
///   as version 2.
pub const VERSION: u32 = 2;
/// Oldest version read.
const OLDEST: u32 = 1;

/// State of the run loop (besides the simulation) needed to continue its output.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RunState {
    /// Stop times already reached (metrics), with their aperture profiles.
    pub snapshots: Vec<crate::run::Snapshot>,
    pub snapshot_profiles: Vec<Vec<(f64, f64)>>,
    /// Largest process zone seen (elements).
    pub process_zone_max: usize,
    /// Time of the last field output.
    pub last_field_time: f64,
    /// Field files written: (time, part, file relative to the output folder).
    pub field_entries: Vec<(f64, usize, String)>,
    /// Field outputs written (numbering of the next file).
    pub field_count: usize,
    /// Data rows of history.csv written (without the header).
    pub history_rows: usize,
}

/// One checkpoint file.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    pub format: String,
    pub version: u32,
    pub monofrac_version: String,
    /// Case file the run started from (for messages and the summary).
    pub case_path: PathBuf,
    /// The resolved case as TOML.
    pub case_toml: String,
    pub sim: SimState,
    pub run: RunState,
}

impl Checkpoint {
    pub fn new(
        case: &Case,
        case_path: &Path,
        sim: SimState,
        run: RunState,
    ) -> Result<Self, String> {
        let mut case = case.clone();
        if let Ok(abs) = std::fs::canonicalize(&case.mesh.file) {
            case.mesh.file = abs;
        }
        let case_toml =
            toml::to_string(&case).map_err(|e| format!("cannot serialize the case: {e}"))?;
        Ok(Checkpoint {
            format: FORMAT.into(),
            version: VERSION,
            monofrac_version: crate::BUILD.into(),
            case_path: case_path.to_path_buf(),
            case_toml,
            sim,
            run,
        })
    }

    /// Path of the checkpoint after accepted step `step` in output folder `out`.
    pub fn path_for(out: &Path, step: usize) -> PathBuf {
        out.join("checkpoints").join(format!("step_{step}.ckpt"))
    }

    /// Writes atomically (temporary file and rename): a run killed while writing leaves the
    /// previous checkpoints intact.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
        }
        let bytes = rmp_serde::to_vec_named(self)
            .map_err(|e| format!("{}: cannot encode checkpoint: {e}", path.display()))?;
        crate::output::vtu::write_atomic(path, &bytes).map_err(|e| e.to_string())
    }

    /// Reads and checks a checkpoint file.
    pub fn read(path: &Path) -> Result<Checkpoint, String> {
        let bytes =
            std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        let c: Checkpoint = rmp_serde::from_slice(&bytes).map_err(|e| {
            format!(
                "{}: not a monofrac checkpoint ({e}) (hint: pass a checkpoints/step_<N>.ckpt file written by --checkpoint-every)",
                path.display()
            )
        })?;
        if c.format != FORMAT {
            return Err(format!(
                "{}: not a monofrac checkpoint (format \"{}\")",
                path.display(),
                c.format
            ));
        }
        if !(OLDEST..=VERSION).contains(&c.version) {
            return Err(format!(
                "{}: checkpoint version {} (written by monofrac {}); this monofrac ({}) reads versions {OLDEST} to {VERSION}",
                path.display(),
                c.version,
                c.monofrac_version,
                crate::BUILD
            ));
        }
        Ok(c)
    }

    /// The case stored in the checkpoint, with `sets` applied (e.g. a later `time.end`).
    pub fn case(&self, path: &Path, sets: &[String]) -> Result<Case, String> {
        Case::from_str_with(path, &self.case_toml, sets).map_err(|e| e.to_string())
    }
}
