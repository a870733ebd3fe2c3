//! Matrix pore pressure on the faces of dry interfaces: `−∫ (1 − ω) p_m n · [[δu]] ds`.
//!
//! An interface inside a saturated rock has the pore fluid on both faces: where the fracturing
//! fluid has not arrived (intact rock ahead of the front, and broken interfaces no injection
//! point reaches) the pressure on the faces is the matrix pressure p_m, and the cohesive law
//! ([`super::cohesive`]) then acts on the effective traction `T' = T + p_m n` (Terzaghi's
//! effective stress, α = 1 on the interface, as in the poroelastic cohesive zone of Carrier &
//! Granet 2012). Where the fracturing fluid is (ω = 1, the part of the element
//! [`super::frac_pressure`] integrates) p_f acts instead, so every point of an interface has
//! exactly one fluid pressure on its faces. Without this term the law of a dry interface would
//! act on the total traction: a pore pressure p_0 would not lower the confinement the rock must
//! overcome to break, and the leak-off that raises p_m ahead of the fracture would not help it
//! grow.
//!
//! Integrated by [`super::frac_pressure::pressure_on_faces`] on each dry sub-interval of
//! `[−1, 1]` (the complement of the wetted part). The wetted part is held fixed while the
//! Jacobian is formed (the same moving-limit approximation).

use std::sync::Arc;

use super::frac_pressure::{pressure_on_faces, wet_part};
use super::{Ctx, InterfaceGeometry, Term};

pub struct PorePressureOnFaces {
    pub geo: Arc<InterfaceGeometry>,
    /// p_m variables of each element's two end (vertex) nodes, in the order of its pressure
    /// nodes (`a`, `b`).
    pub pm: Vec<[usize; 2]>,
    /// Elements with ω = 1 whatever their damage (shared with [`super::frac_pressure`]).
    pub perforated: Arc<Vec<bool>>,
}

impl PorePressureOnFaces {
    /// Dry sub-intervals of element `e`, the complement of [`wet_part`] (at most two; empty
    /// ones have `lo ≥ hi`).
    fn dry_parts(&self, e: usize, ctx: &Ctx) -> [[f64; 2]; 2] {
        let [lo, hi] = wet_part(&self.perforated, e, ctx);
        if lo >= hi {
            [[-1.0, 1.0], [1.0, -1.0]]
        } else {
            [[-1.0, lo], [hi, 1.0]]
        }
    }
}

impl Term for PorePressureOnFaces {
    fn name(&self) -> &'static str {
        "pore_pressure_on_faces"
    }
    fn per_interface(&self) -> bool {
        true
    }
    fn num_elements(&self) -> usize {
        self.geo.elems.len()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        self.geo.vars(e, false, vars);
        vars.extend_from_slice(&self.pm[e]);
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
        let p = [ctx.x[self.pm[e][0]], ctx.x[self.pm[e][1]]];
        for part in self.dry_parts(e, ctx) {
            if part[0] < part[1] {
                pressure_on_faces(g, part, p, None, r, k.as_deref_mut());
            }
        }
    }
}
