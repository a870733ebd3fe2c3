//! Field output for ParaView: per output time a bulk grid (displacement, total stress, pore
//! pressure where the scene has matrix flow, region) and a fracture grid (the interface elements
//! as lines carrying aperture, pressure, damage), written in the formats of `output.formats`:
//!
//! * `"vtu"`: `fields/bulk_NNNN.vtu` and `fields/fracture_NNNN.vtu`, both listed in `fields.pvd`
//!   as parts 0 and 1 of each time step;
//! * `"xdmf"` (cargo feature `hdf5`): one `fields.xdmf` + `fields.h5` holding the same fields
//!   (same names and components) as two temporal collections, `bulk` and `fracture`
//!   ([`super::xdmf`]).

use std::path::{Path, PathBuf};

use super::pvd::PvdWriter;
use super::vtu::{write_vtu, CellKind, Field, FieldData, OutputError, VtuMesh};
#[cfg(feature = "hdf5")]
use super::xdmf::Part;
use crate::solve::Simulation;

pub struct FieldWriter {
    dir: PathBuf,
    /// VTU + PVD output, when `"vtu"` is among the formats.
    pvd: Option<PvdWriter>,
    #[cfg(feature = "hdf5")]
    xdmf: Option<super::xdmf::XdmfWriter>,
    count: usize,
}

impl FieldWriter {
    /// Starts the field output in `out` for the given `output.formats` (`"vtu"`, `"xdmf"`).
    pub fn new(out: &Path, formats: &[String]) -> Result<FieldWriter, OutputError> {
        let has = |f: &str| formats.iter().any(|g| g == f);
        if let Some(f) = formats.iter().find(|f| *f != "vtu" && *f != "xdmf") {
            return Err(OutputError::invalid(
                out,
                format!("unknown field format \"{f}\" (expected \"vtu\" or \"xdmf\")"),
            ));
        }
        let dir = out.join("fields");
        let pvd = if has("vtu") {
            std::fs::create_dir_all(&dir).map_err(|e| OutputError::Io {
                path: dir.clone(),
                source: e,
            })?;
            Some(PvdWriter::new(out.join("fields.pvd"))?)
        } else {
            None
        };
        #[cfg(feature = "hdf5")]
        let xdmf = if has("xdmf") {
            Some(super::xdmf::XdmfWriter::new(out.join("fields.xdmf"))?)
        } else {
            None
        };
        #[cfg(not(feature = "hdf5"))]
        if has("xdmf") {
            return Err(OutputError::invalid(
                &out.join("fields.xdmf"),
                "the \"xdmf\" format needs the `hdf5` cargo feature (cargo build --release --features hdf5)",
            ));
        }
        Ok(FieldWriter {
            dir,
            pvd,
            #[cfg(feature = "hdf5")]
            xdmf,
            count: 0,
        })
    }

    /// Continues the series of a restarted run at accepted step `step`: `count` outputs
    /// written, the VTU ones listed in `entries` as (time, part, file relative to `out`). The
    /// `.pvd` keeps those entries and goes on; an XDMF series starts a new pair
    /// `fields_restart_<step>.xdmf` / `.h5` (the interrupted run's `fields.xdmf` stays as it was).
    pub fn resume(
        out: &Path,
        formats: &[String],
        step: usize,
        count: usize,
        entries: &[(f64, usize, String)],
    ) -> Result<FieldWriter, OutputError> {
        let vtu: Vec<String> = formats.iter().filter(|f| *f == "vtu").cloned().collect();
        let mut w = Self::new(out, &vtu)?;
        if w.pvd.is_some() {
            let entries = entries
                .iter()
                .map(|(time, part, file)| super::pvd::PvdEntry {
                    time: *time,
                    part: *part,
                    file: file.clone(),
                })
                .collect();
            w.pvd = Some(PvdWriter::resume(out.join("fields.pvd"), entries)?);
        }
        #[cfg(feature = "hdf5")]
        if formats.iter().any(|f| f == "xdmf") {
            w.xdmf = Some(super::xdmf::XdmfWriter::new(
                out.join(format!("fields_restart_{step}.xdmf")),
            )?);
        }
        #[cfg(not(feature = "hdf5"))]
        let _ = step;
        w.count = count;
        Ok(w)
    }

    /// Outputs written and their VTU (time, part, file) entries (for a checkpoint).
    pub fn written(&self) -> (usize, Vec<(f64, usize, String)>) {
        (
            self.count,
            self.pvd
                .iter()
                .flat_map(|p| p.entries())
                .map(|e| (e.time, e.part, e.file.clone()))
                .collect(),
        )
    }

    /// Writes the current state of `sim`.
    pub fn write(&mut self, sim: &Simulation) -> Result<(), OutputError> {
        let m = &sim.model;
        let mesh = &m.mesh;
        let x = &sim.x;
        let npe = mesh.npe();
        let kind = if npe == 6 {
            CellKind::QuadraticTriangle
        } else {
            CellKind::Triangle
        };
        let cells: Vec<(CellKind, Vec<usize>)> = (0..mesh.num_cells())
            .map(|t| (kind, mesh.cell(t).to_vec()))
            .collect();
        let disp: Vec<[f64; 2]> = (0..mesh.nodes.len())
            .map(|n| [x[2 * n], x[2 * n + 1]])
            .collect();
        // pore pressure at every node: corners carry p_m, mid-side nodes the mean of their edge
        let mut pore = vec![0.0; mesh.nodes.len()];
        if m.poro.is_some() {
            for t in 0..mesh.num_cells() {
                let c = mesh.cell(t);
                let pc = [0, 1, 2].map(|k| x[m.pm_var_of_node[c[k]]]);
                for k in 0..3 {
                    pore[c[k]] = pc[k];
                }
                if npe == 6 {
                    for (k, (a, b)) in [(0, 1), (1, 2), (2, 0)].into_iter().enumerate() {
                        pore[c[3 + k]] = 0.5 * (pc[a] + pc[b]);
                    }
                }
            }
        }
        // total stress at the centroid
        let stress: Vec<[f64; 3]> = (0..mesh.num_cells())
            .map(|t| m.total_stress(t, 1.0 / 3.0, 1.0 / 3.0, x).0)
            .collect();
        let region: Vec<i32> = mesh.cell_region.iter().map(|&r| r as i32).collect();
        let mut point_fields = vec![Field {
            name: "displacement",
            data: FieldData::Vector2(&disp),
        }];
        if m.poro.is_some() {
            point_fields.push(Field {
                name: "pore_pressure",
                data: FieldData::Scalar(&pore),
            });
        }
        let bulk_cells = [
            Field {
                name: "stress",
                data: FieldData::Tensor2Sym(&stress),
            },
            Field {
                name: "region",
                data: FieldData::Int(&region),
            },
        ];
        let bulk_mesh = VtuMesh {
            points: &mesh.nodes,
            cells: &cells,
        };
        if let Some(pvd) = self.pvd.as_mut() {
            let name = format!("bulk_{:04}.vtu", self.count);
            write_vtu(
                &self.dir.join(&name),
                &bulk_mesh,
                &point_fields,
                &bulk_cells,
                Some(sim.t),
            )?;
            pvd.add_part(sim.t, 0, format!("fields/{name}"))?;
        }
        #[cfg(feature = "hdf5")]
        let bulk_part = Part {
            name: "bulk",
            mesh: bulk_mesh,
            point_data: &point_fields,
            cell_data: &bulk_cells,
        };
        #[cfg(feature = "hdf5")]
        let mut xdmf_done = false;
        // Fracture lines.
        let geo = &m.geo;
        if !geo.elems.is_empty() {
            let mut pts = Vec::new();
            let mut lines = Vec::new();
            let (mut ap, mut pf, mut dmg, mut slip) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let (mut wet, mut failure) = (Vec::new(), Vec::new());
            let lkind = if geo.elems[0].npt == 3 {
                CellKind::QuadraticLine
            } else {
                CellKind::Line
            };
            let has_p = m.dofs.n_pnodes > 0;
            // with a cavitation limit: the fluid's pressure (p_c in a cavity) and the fill
            let cav = m.cavitation();
            let mut fill = Vec::new();
            for (e, g) in geo.elems.iter().enumerate() {
                let first = pts.len();
                for k in 0..g.npt {
                    pts.push(g.x[k]);
                    let j = geo.jump(e, k, x);
                    ap.push(j[1].max(0.0));
                    slip.push(j[0] - g.delta_init[k][0]);
                    let raw = if has_p { geo.pressure(e, k, x) } else { 0.0 };
                    pf.push(m.fluid_pressure(raw));
                    fill.push(crate::terms::fill_fraction(cav.as_ref(), raw).0);
                    dmg.push(sim.hist.damage[e][k]);
                }
                lines.push((lkind, (first..first + g.npt).collect()));
                wet.push(i32::from(sim.hist.wet.get(e).copied().unwrap_or(false)));
                failure.push(crate::metrics::failure(&sim.hist, e, g.npt) as i32);
            }
            let frac_mesh = VtuMesh {
                points: &pts,
                cells: &lines,
            };
            let mut frac_points = vec![
                Field {
                    name: "aperture",
                    data: FieldData::Scalar(&ap),
                },
                Field {
                    name: "p_f",
                    data: FieldData::Scalar(&pf),
                },
                Field {
                    name: "damage",
                    data: FieldData::Scalar(&dmg),
                },
                Field {
                    name: "slip",
                    data: FieldData::Scalar(&slip),
                },
            ];
            if cav.is_some() {
                frac_points.push(Field {
                    name: "fill",
                    data: FieldData::Scalar(&fill),
                });
            }
            let frac_cells = [
                Field {
                    name: "wet",
                    data: FieldData::Int(&wet),
                },
                Field {
                    name: "failure",
                    data: FieldData::Int(&failure),
                },
            ];
            if let Some(pvd) = self.pvd.as_mut() {
                let name = format!("fracture_{:04}.vtu", self.count);
                write_vtu(
                    &self.dir.join(&name),
                    &frac_mesh,
                    &frac_points,
                    &frac_cells,
                    Some(sim.t),
                )?;
                pvd.add_part(sim.t, 1, format!("fields/{name}"))?;
            }
            #[cfg(feature = "hdf5")]
            if let Some(x) = self.xdmf.as_mut() {
                x.write_step(
                    sim.t,
                    &[
                        Part {
                            name: "fracture",
                            mesh: frac_mesh,
                            point_data: &frac_points,
                            cell_data: &frac_cells,
                        },
                        bulk_part,
                    ],
                )?;
                xdmf_done = true;
            }
        }
        #[cfg(feature = "hdf5")]
        if let (Some(x), false) = (self.xdmf.as_mut(), xdmf_done) {
            x.write_step(sim.t, &[bulk_part])?;
        }
        self.count += 1;
        Ok(())
    }
}

/// Aperture profile along the fracture: (distance from the injection point, aperture) of every
/// interface point, sorted by distance.
pub fn aperture_profile(sim: &Simulation) -> Vec<(f64, f64)> {
    let m = &sim.model;
    let geo = &m.geo;
    let mut out = Vec::new();
    for (e, g) in geo.elems.iter().enumerate() {
        let (da, db) = (m.dist_inj[g.pnodes[0]], m.dist_inj[g.pnodes[1]]);
        if !da.is_finite() || !db.is_finite() {
            continue;
        }
        for k in 0..g.npt {
            let s = g.np1[k][0] * da + g.np1[k][1] * db;
            out.push((s, geo.aperture(e, k, &sim.x)));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    out
}
