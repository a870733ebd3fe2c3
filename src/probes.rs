//! Point probes (`[[probes]]`): the value of one field at a fixed point, one history.csv column
//! each. Bulk fields are interpolated with the element's own shape functions (quadratic u,
//! linear p_m), p_f linearly between the pressure nodes of the nearest interface element.

use crate::case::Probe;
use crate::fem::tri_shape;
use crate::model::Model;

/// Where a probe sits.
#[derive(Clone, Debug)]
enum Site {
    /// Triangle and reference coordinates.
    Bulk { cell: usize, xi: f64, eta: f64 },
    /// Interface element and the fraction along it (0 at end a).
    Fracture { elem: usize, s: f64 },
}

/// A probe located in the mesh.
#[derive(Clone, Debug)]
pub struct Located {
    pub name: String,
    field: String,
    site: Site,
}

/// Locates every probe of the case.
///
/// # Errors
/// A message naming the probe whose point lies outside the mesh, or that asks for p_f in a scene
/// without fracture pressure.
pub fn locate(model: &Model, probes: &[Probe]) -> Result<Vec<Located>, String> {
    let mesh = &model.mesh;
    let mut out = Vec::with_capacity(probes.len());
    for (i, p) in probes.iter().enumerate() {
        let site = if p.field == "p_f" {
            if model.dofs.n_pnodes == 0 {
                return Err(format!(
                    "probes[{i}] ('{}'): field p_f, but the scene has no fracture pressure",
                    p.name
                ));
            }
            let mut best = (f64::INFINITY, 0, 0.0);
            for (e, g) in model.geo.elems.iter().enumerate() {
                let (a, b) = (g.x[0], g.x[1]);
                let d = [b[0] - a[0], b[1] - a[1]];
                let l2 = d[0] * d[0] + d[1] * d[1];
                let s = (((p.point[0] - a[0]) * d[0] + (p.point[1] - a[1]) * d[1]) / l2)
                    .clamp(0.0, 1.0);
                let q = [a[0] + s * d[0] - p.point[0], a[1] + s * d[1] - p.point[1]];
                let dist = (q[0] * q[0] + q[1] * q[1]).sqrt();
                if dist < best.0 {
                    best = (dist, e, s);
                }
            }
            Site::Fracture {
                elem: best.1,
                s: best.2,
            }
        } else {
            let mut found = None;
            let tol = 1e-9;
            for t in 0..mesh.num_cells() {
                let xy = mesh.cell_coords(t);
                let (a, b, c) = (xy[0], xy[1], xy[2]);
                let det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
                let px = [p.point[0] - a[0], p.point[1] - a[1]];
                let xi = (px[0] * (c[1] - a[1]) - (c[0] - a[0]) * px[1]) / det;
                let eta = ((b[0] - a[0]) * px[1] - px[0] * (b[1] - a[1])) / det;
                if xi >= -tol && eta >= -tol && xi + eta <= 1.0 + tol {
                    found = Some(Site::Bulk { cell: t, xi, eta });
                    break;
                }
            }
            found.ok_or_else(|| {
                format!(
                    "probes[{i}] ('{}'): point [{}, {}] is outside the mesh",
                    p.name, p.point[0], p.point[1]
                )
            })?
        };
        out.push(Located {
            name: p.name.clone(),
            field: p.field.clone(),
            site,
        });
    }
    Ok(out)
}

/// Value of a located probe at state `x`.
pub fn value(model: &Model, x: &[f64], p: &Located) -> f64 {
    match p.site {
        Site::Bulk { cell, xi, eta } => {
            let nodes = model.mesh.cell(cell);
            let mut n = [0.0; 6];
            let mut dn = [[0.0; 2]; 6];
            match p.field.as_str() {
                "p_m" => {
                    tri_shape(1, xi, eta, &mut n, &mut dn);
                    (0..3)
                        .map(|k| n[k] * x[model.pm_var_of_node[nodes[k]]])
                        .sum()
                }
                f => {
                    let comp = usize::from(f == "uy");
                    let nn = tri_shape(model.mesh.order, xi, eta, &mut n, &mut dn);
                    (0..nn).map(|k| n[k] * x[2 * nodes[k] + comp]).sum()
                }
            }
        }
        Site::Fracture { elem, s } => {
            let g = &model.geo.elems[elem];
            let base = 2 * model.dofs.n_nodes;
            let raw = (1.0 - s) * x[base + g.pnodes[0]] + s * x[base + g.pnodes[1]];
            // the fluid's pressure (p_c in a cavity), as in the fracture output
            model.fluid_pressure(raw)
        }
    }
}
