//! Matrix pore pressure on the faces of dry interfaces: `−∫ (1 − ω) p_m n · [[δu]] ds`.
//!
//! An interface inside a saturated rock has the pore fluid on both faces: where the fracturing
//! fluid has not arrived (intact rock ahead of the front, and broken interfaces no injection
//! point reaches) the pressure on the faces is the matrix pressure p_m, and the cohesive law
//! ([`super::cohesive`]) then acts on the effective traction `T' = T + p_m n` (Terzaghi's
//! effective stress, α = 1 on the interface, as in the poroelastic cohesive zones of Carrier &
//! Granet 2012 and GEOS). Where the fracturing fluid is (ω = 1, the part of the element
//! [`super::frac_pressure`] integrates) p_f acts instead, so every point of an interface has
//! exactly one fluid pressure on its faces. Without this term the law of a dry interface would
//! act on the total traction: a pore pressure p_0 would not lower the confinement the rock must
//! overcome to break, and the leak-off that raises p_m ahead of the fracture would not help it
//! grow.
//!
//! Integration as in [`super::frac_pressure`]: three Gauss points on each dry sub-interval of
//! `[−1, 1]` (the complement of the wetted part), exact for P1 pressure × P2 shape. The wetted
//! part is held fixed while the Jacobian is formed (the same moving-limit approximation).

use std::sync::Arc;

use super::{Ctx, InterfaceGeometry, Term};
use crate::fem::{line_shape, LINE_GAUSS3};

pub struct PorePressureOnFaces {
    pub geo: Arc<InterfaceGeometry>,
    /// p_m variables of each element's two end (vertex) nodes, in the order of its pressure
    /// nodes (`a`, `b`).
    pub pm: Vec<[usize; 2]>,
    /// Elements with ω = 1 whatever their damage (opened by the perforation).
    pub perforated: Vec<bool>,
}

impl PorePressureOnFaces {
    /// Dry sub-intervals of element `e` (at most two; empty ones have `lo ≥ hi`).
    fn dry_parts(&self, e: usize, ctx: &Ctx) -> [[f64; 2]; 2] {
        if self.perforated[e] {
            return [[1.0, -1.0]; 2];
        }
        let wet = if ctx.wet.get(e).copied().unwrap_or(false) {
            ctx.hist.wet_cover.get(e).copied().unwrap_or([1.0, -1.0])
        } else {
            [1.0, -1.0]
        };
        if wet[0] >= wet[1] {
            [[-1.0, 1.0], [1.0, -1.0]]
        } else {
            [[-1.0, wet[0]], [wet[1], 1.0]]
        }
    }
}

impl Term for PorePressureOnFaces {
    fn name(&self) -> &'static str {
        "pore_pressure_on_faces"
    }
    fn num_elements(&self) -> usize {
        self.geo.elems.len()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        self.geo.vars(e, false, vars);
        vars.extend_from_slice(&self.pm[e]);
    }
    fn is_active(&self, e: usize, _ctx: &Ctx) -> bool {
        !self.perforated[e]
    }
    fn evaluate(
        &self,
        e: usize,
        ctx: &Ctx,
        _vars: &[usize],
        r: &mut [f64],
        mut k: Option<&mut [f64]>,
    ) {
        let g = &self.geo.elems[e];
        let npt = g.npt;
        let order = npt - 1;
        let m = 4 * npt + 2;
        let (pa, pb) = (4 * npt, 4 * npt + 1);
        let n = g.n[if npt == 3 { 2 } else { 0 }];
        let (p0, p1) = (ctx.x[self.pm[e][0]], ctx.x[self.pm[e][1]]);
        for [lo, hi] in self.dry_parts(e, ctx) {
            if lo >= hi {
                continue;
            }
            let jac = 0.5 * g.length * 0.5 * (hi - lo);
            for &(xg, wg) in &LINE_GAUSS3 {
                let xi = 0.5 * (lo + hi) + 0.5 * (hi - lo) * xg;
                let (nv, _) = line_shape(order, xi);
                let np = [0.5 * (1.0 - xi), 0.5 * (1.0 + xi)];
                let p = np[0] * p0 + np[1] * p1;
                let w = wg * jac;
                for q in 0..npt {
                    let (ip, im) = (2 * q, 2 * npt + 2 * q);
                    for a in 0..2 {
                        r[ip + a] -= w * nv[q] * p * n[a];
                        r[im + a] += w * nv[q] * p * n[a];
                        if let Some(k) = k.as_deref_mut() {
                            for (col, pv) in [(pa, np[0]), (pb, np[1])] {
                                k[(ip + a) * m + col] -= w * nv[q] * pv * n[a];
                                k[(im + a) * m + col] += w * nv[q] * pv * n[a];
                            }
                        }
                    }
                }
            }
        }
    }
}
