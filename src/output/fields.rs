//! Field output for ParaView: per output time a bulk `.vtu` (displacement, total stress, pore
//! pressure where the scene has matrix flow, region) and a
//! fracture `.vtu` (the interface elements as lines carrying aperture, pressure, damage), both
//! listed in `fields.pvd` as parts 0 and 1 of each time step.

use std::path::{Path, PathBuf};

use super::pvd::PvdWriter;
use super::vtu::{write_vtu, CellKind, Field, FieldData, OutputError, VtuMesh};
use crate::fem::tri_gradients;
use crate::solve::Simulation;

pub struct FieldWriter {
    dir: PathBuf,
    pvd: PvdWriter,
    count: usize,
}

impl FieldWriter {
    pub fn new(out: &Path) -> Result<FieldWriter, OutputError> {
        let dir = out.join("fields");
        std::fs::create_dir_all(&dir).map_err(|e| OutputError::Io {
            path: dir.clone(),
            source: e,
        })?;
        let pvd = PvdWriter::new(out.join("fields.pvd"))?;
        Ok(FieldWriter { dir, pvd, count: 0 })
    }

    /// Continues the series of a restarted run: `count` outputs written, listed in `entries`
    /// as (time, part, file relative to `out`).
    pub fn resume(
        out: &Path,
        count: usize,
        entries: &[(f64, usize, String)],
    ) -> Result<FieldWriter, OutputError> {
        let dir = out.join("fields");
        std::fs::create_dir_all(&dir).map_err(|e| OutputError::Io {
            path: dir.clone(),
            source: e,
        })?;
        let entries = entries
            .iter()
            .map(|(time, part, file)| super::pvd::PvdEntry {
                time: *time,
                part: *part,
                file: file.clone(),
            })
            .collect();
        let pvd = PvdWriter::resume(out.join("fields.pvd"), entries)?;
        Ok(FieldWriter { dir, pvd, count })
    }

    /// Outputs written and their (time, part, file) entries (for a checkpoint).
    pub fn written(&self) -> (usize, Vec<(f64, usize, String)>) {
        (
            self.count,
            self.pvd
                .entries()
                .iter()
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
        let mut stress = Vec::with_capacity(mesh.num_cells());
        for t in 0..mesh.num_cells() {
            let xy = mesh.cell_coords(t);
            let mut nn = [0.0; 6];
            let mut g = [[0.0; 2]; 6];
            tri_gradients(
                mesh.order,
                &xy[..npe],
                1.0 / 3.0,
                1.0 / 3.0,
                &mut nn,
                &mut g,
            );
            let mut eps = [0.0; 3];
            for (k, &n) in mesh.cell(t).iter().enumerate() {
                eps[0] += g[k][0] * x[2 * n];
                eps[1] += g[k][1] * x[2 * n + 1];
                eps[2] += g[k][1] * x[2 * n] + g[k][0] * x[2 * n + 1];
            }
            let d = &m.d_regions[mesh.cell_region[t].min(m.d_regions.len() - 1)];
            let mut s = m.sigma0;
            for i in 0..3 {
                for j in 0..3 {
                    s[i] += d[i][j] * eps[j];
                }
            }
            if let Some(pe) = &m.poro {
                // total stress: − α (p_m − p_m0) at the centroid
                let c = mesh.cell(t);
                let alpha = m.poro_materials[mesh.cell_region[t]].alpha;
                let dp: f64 = (0..3)
                    .map(|k| x[m.pm_var_of_node[c[k]]] - pe.p0[t][k])
                    .sum::<f64>()
                    / 3.0;
                s[0] -= alpha * dp;
                s[1] -= alpha * dp;
            }
            stress.push(s);
        }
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
        let name = format!("bulk_{:04}.vtu", self.count);
        write_vtu(
            &self.dir.join(&name),
            &VtuMesh {
                points: &mesh.nodes,
                cells: &cells,
            },
            &point_fields,
            &[
                Field {
                    name: "stress",
                    data: FieldData::Tensor2Sym(&stress),
                },
                Field {
                    name: "region",
                    data: FieldData::Int(&region),
                },
            ],
            Some(sim.t),
        )?;
        self.pvd.add_part(sim.t, 0, format!("fields/{name}"))?;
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
            for (e, g) in geo.elems.iter().enumerate() {
                let first = pts.len();
                for k in 0..g.npt {
                    pts.push(g.x[k]);
                    let j = geo.jump(e, k, x);
                    ap.push(j[1].max(0.0));
                    slip.push(j[0] - g.delta_init[k][0]);
                    pf.push(if has_p { geo.pressure(e, k, x) } else { 0.0 });
                    dmg.push(sim.hist.damage[e][k]);
                }
                lines.push((lkind, (first..first + g.npt).collect()));
                wet.push(i32::from(sim.hist.wet.get(e).copied().unwrap_or(false)));
                let broken = (0..g.npt).all(|k| sim.hist.ratio[e][k] >= 1.0);
                let sh: f64 = (0..g.npt)
                    .map(|k| sim.hist.failure_shear[e][k])
                    .sum::<f64>()
                    / g.npt as f64;
                failure.push(if !broken {
                    0
                } else if sh > 0.5 {
                    2
                } else {
                    1
                });
            }
            let name = format!("fracture_{:04}.vtu", self.count);
            write_vtu(
                &self.dir.join(&name),
                &VtuMesh {
                    points: &pts,
                    cells: &lines,
                },
                &[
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
                ],
                &[
                    Field {
                        name: "wet",
                        data: FieldData::Int(&wet),
                    },
                    Field {
                        name: "failure",
                        data: FieldData::Int(&failure),
                    },
                ],
                Some(sim.t),
            )?;
            self.pvd.add_part(sim.t, 1, format!("fields/{name}"))?;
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
