//! ParaView collection (`.pvd`) writer for time series.
//!
//! # Format written
//!
//! ```text
//! <?xml version="1.0"?>
//! <VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
//!   <Collection>
//!     <DataSet timestep="0" group="" part="0" file="out/bulk_0000.vtu"/>
//!     <DataSet timestep="0" group="" part="1" file="out/frac_0000.vtu"/>
//!     <DataSet timestep="0.5" group="" part="0" file="out/bulk_0001.vtu"/>
//!     ...
//!   </Collection>
//! </VTKFile>
//! ```
//!
//! `file` is stored as given; ParaView resolves relative paths against the
//! directory of the `.pvd`, so pass paths relative to it. Several *parts* per
//! timestep (e.g. part 0 = bulk triangles, part 1 = fracture lines) are shown
//! by ParaView as one multiblock dataset per time.
//!
//! The whole file is rewritten atomically (temp file + rename) by
//! [`PvdWriter::new`] (empty collection) and after every
//! [`add`](PvdWriter::add)/[`add_part`](PvdWriter::add_part), so the `.pvd`
//! on disk is always a complete, valid document even if the run is killed.
//! Entries are kept in insertion order.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::vtu::{fmt_f64, write_atomic, xml_escape, OutputError};

/// One `<DataSet>` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    pub time: f64,
    pub part: usize,
    pub file: String,
}

/// Incrementally written ParaView collection file.
#[derive(Debug, Clone)]
pub struct PvdWriter {
    path: PathBuf,
    entries: Vec<PvdEntry>,
}

impl PvdWriter {
    /// Create the writer and immediately write an empty (valid) collection.
    pub fn new(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        let w = PvdWriter {
            path: path.as_ref().to_path_buf(),
            entries: Vec::new(),
        };
        w.flush()?;
        Ok(w)
    }

    /// A writer that continues a collection from `entries` (a restarted run) and rewrites the
    /// file with them.
    pub fn resume(path: impl AsRef<Path>, entries: Vec<PvdEntry>) -> Result<Self, OutputError> {
        let w = PvdWriter {
            path: path.as_ref().to_path_buf(),
            entries,
        };
        w.flush()?;
        Ok(w)
    }

    /// Add a dataset for part 0 at `time` and rewrite the file.
    pub fn add(&mut self, time: f64, file: impl AsRef<Path>) -> Result<(), OutputError> {
        self.add_part(time, 0, file)
    }

    /// Add a dataset for part `part` at `time` and rewrite the file.
    /// `file` should be relative to the `.pvd`'s directory.
    pub fn add_part(
        &mut self,
        time: f64,
        part: usize,
        file: impl AsRef<Path>,
    ) -> Result<(), OutputError> {
        if !time.is_finite() {
            return Err(OutputError::invalid(
                &self.path,
                format!("timestep {time} is not finite"),
            ));
        }
        let file = file.as_ref().to_string_lossy().replace('\\', "/");
        if file.is_empty() {
            return Err(OutputError::invalid(&self.path, "empty dataset file name"));
        }
        if self
            .entries
            .iter()
            .any(|e| e.time == time && e.part == part)
        {
            return Err(OutputError::invalid(
                &self.path,
                format!("timestep {time} already has a dataset for part {part}"),
            ));
        }
        self.entries.push(PvdEntry { time, part, file });
        if let Err(e) = self.flush() {
            self.entries.pop();
            return Err(e);
        }
        Ok(())
    }

    /// The `.pvd` path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Entries written so far.
    pub fn entries(&self) -> &[PvdEntry] {
        &self.entries
    }

    /// The document as it is (and will be) on disk.
    pub fn to_xml(&self) -> String {
        let mut s = String::with_capacity(128 + 80 * self.entries.len());
        s.push_str("<?xml version=\"1.0\"?>\n");
        s.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
        s.push_str("  <Collection>\n");
        for e in &self.entries {
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>",
                fmt_f64(e.time),
                e.part,
                xml_escape(&e.file)
            );
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }

    fn flush(&self) -> Result<(), OutputError> {
        write_atomic(&self.path, self.to_xml().as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("mf_output_pvd_{tag}_{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Crude structural validation: header, balanced Collection, one
    /// self-closed DataSet per expected entry, each with all attributes.
    fn check_valid(xml: &str, expected: &[(&str, usize, &str)]) {
        assert!(xml.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\""));
        assert_eq!(xml.matches("<Collection>").count(), 1);
        assert_eq!(xml.matches("</Collection>").count(), 1);
        assert!(xml.trim_end().ends_with("</VTKFile>"));
        let sets: Vec<&str> = xml.lines().filter(|l| l.contains("<DataSet")).collect();
        assert_eq!(sets.len(), expected.len(), "{xml}");
        for (line, (t, part, file)) in sets.iter().zip(expected) {
            assert!(line.trim_end().ends_with("/>"), "{line}");
            assert!(line.contains(&format!("timestep=\"{t}\"")), "{line}");
            assert!(line.contains(&format!("part=\"{part}\"")), "{line}");
            assert!(line.contains(&format!("file=\"{file}\"")), "{line}");
        }
    }

    #[test]
    fn valid_after_every_add() {
        let d = tmpdir("valid");
        let p = d.join("run.pvd");
        let mut w = PvdWriter::new(&p).unwrap();
        check_valid(&std::fs::read_to_string(&p).unwrap(), &[]);

        let mut expected: Vec<(&str, usize, &str)> = Vec::new();
        let steps = [
            (0.0, 0, "bulk_0000.vtu", "0"),
            (0.0, 1, "frac_0000.vtu", "0"),
            (0.5, 0, "bulk_0001.vtu", "0.5"),
            (0.5, 1, "frac_0001.vtu", "0.5"),
            (1e-7, 0, "sub/bulk_0002.vtu", "1e-7"),
        ];
        for (t, part, file, ts) in steps {
            if part == 0 && file.starts_with("bulk_0000") {
                w.add(t, file).unwrap();
            } else {
                w.add_part(t, part, file).unwrap();
            }
            expected.push((ts, part, file));
            let on_disk = std::fs::read_to_string(&p).unwrap();
            check_valid(&on_disk, &expected);
            assert_eq!(on_disk, w.to_xml());
        }
        assert_eq!(w.entries().len(), 5);
        // Timesteps parse back exactly.
        let xml = w.to_xml();
        let ts: Vec<f64> = xml
            .split("timestep=\"")
            .skip(1)
            .map(|s| s.split('"').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(ts, [0.0, 0.0, 0.5, 0.5, 1e-7]);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn rejects_bad_entries_and_keeps_file_valid() {
        let d = tmpdir("bad");
        let p = d.join("run.pvd");
        let mut w = PvdWriter::new(&p).unwrap();
        w.add(1.0, "a.vtu").unwrap();
        let e = w.add(f64::NAN, "b.vtu").unwrap_err().to_string();
        assert!(e.contains("run.pvd") && e.contains("not finite"), "{e}");
        let e = w.add(1.0, "c.vtu").unwrap_err().to_string();
        assert!(e.contains("already"), "{e}");
        w.add_part(1.0, 1, "a&b \"q\".vtu").unwrap();
        let xml = std::fs::read_to_string(&p).unwrap();
        check_valid(
            &xml,
            &[("1", 0, "a.vtu"), ("1", 1, "a&amp;b &quot;q&quot;.vtu")],
        );

        let e = PvdWriter::new(d.join("missing").join("x.pvd")).unwrap_err();
        assert!(matches!(e, OutputError::Io { .. }));
        assert!(e.to_string().contains("x.pvd"));
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn meshio_reads_collection_members() {
        // ParaView is not available here; check that every referenced file
        // is a .vtu meshio can read when resolved relative to the .pvd.
        let ok = std::process::Command::new("python3")
            .args(["-c", "import meshio"])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false);
        if !ok {
            eprintln!("NOTE: python3/meshio not available; skipping");
            return;
        }
        use super::super::vtu::{write_vtu, CellKind, VtuMesh};
        let d = tmpdir("members");
        std::fs::create_dir_all(d.join("steps")).unwrap();
        let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let cells = [(CellKind::Triangle, vec![0, 1, 2])];
        let lines = [(CellKind::Line, vec![0, 1])];
        let mut w = PvdWriter::new(d.join("run.pvd")).unwrap();
        for k in 0..3 {
            let t = k as f64 * 0.1;
            let bulk = format!("steps/bulk_{k:04}.vtu");
            let frac = format!("steps/frac_{k:04}.vtu");
            let m = VtuMesh {
                points: &pts,
                cells: &cells,
            };
            write_vtu(&d.join(&bulk), &m, &[], &[], Some(t)).unwrap();
            let m = VtuMesh {
                points: &pts,
                cells: &lines,
            };
            write_vtu(&d.join(&frac), &m, &[], &[], Some(t)).unwrap();
            w.add_part(t, 0, &bulk).unwrap();
            w.add_part(t, 1, &frac).unwrap();
        }
        let script = r#"
import sys, os, meshio
import xml.etree.ElementTree as ET
pvd = sys.argv[1]
root = ET.parse(pvd).getroot()
n = 0
for ds in root.iter("DataSet"):
    m = meshio.read(os.path.join(os.path.dirname(pvd), ds.get("file")))
    n += len(m.cells)
print(len(list(root.iter("DataSet"))), n)
"#;
        let out = std::process::Command::new("python3")
            .args(["-c", script])
            .arg(d.join("run.pvd"))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "6 6");
        let _ = std::fs::remove_dir_all(&d);
    }
}
