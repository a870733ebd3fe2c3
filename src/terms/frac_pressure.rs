//! Fluid pressure on the crack faces: `−∫ ω p_f n · [[δu]] ds`.
//!
//! The pressure pushes the plus face along `+n` and the minus face along `−n` wherever the fluid
//! is: ω = 1 on the elements the perforation opens into and at every interface point whose
//! damage has started (D > 0), ω = 0 on intact rock. So the fluid fills the whole process zone,
//! as it must for the toughness-dominated limit (zero lag): a process zone left dry, or only
//! partly pressurised (ω ramped with the opening), carries the in-situ closure stress σ_0 over
//! the softening opening and raises the apparent fracture energy by ~σ_0/σ_t — a factor 3–4 in
//! the KGD length and pressure at σ_0/σ_t = 5, measured before this choice.
//!
//! The front (the onset point of the process zone) lies inside an element in general: the solver
//! locates it from the interpolated jump and stores the wet part `[lo, hi]` of each element
//! ([`super::History::wet_cover`]); this term integrates `p N_i n` over that part with a
//! three-point Gauss rule, exact for P1 pressure × P2 shape on a straight element (so on fully
//! wet elements it equals the Simpson rule of the other interface terms). The wet part is held
//! fixed while the Jacobian is formed (its dependence on u is a moving integration limit, left
//! to the Newton iteration).
//!
//! With `fluid.cavitation_pressure` the load is the cavitation model's pressure p_e of the
//! interpolated unknown at each Gauss point ([`super::Cavitation`]: p_c, to within the slope ε,
//! where the fluid would be in tension): the suction of a viscous tip, resolved on a fine path,
//! does not pull the faces shut, which left the front point of a fine-path M-vertex run without
//! a consistent wet or dry state (docs/stability.md "What fails today"). With the fill model of
//! the storage and flow terms the part below p_c is a cavity: a dry fluid lag.

use std::sync::Arc;

use super::{effective_pressure, Cavitation, Ctx, IfaceGeom, InterfaceGeometry, Term};
use crate::fem::{line_shape, LINE_GAUSS3};

pub struct FracturePressure {
    pub geo: Arc<InterfaceGeometry>,
    /// Elements with ω = 1 whatever their damage (opened by the perforation).
    pub perforated: Arc<Vec<bool>>,
    /// The cavitation limit (`fluid.cavitation_pressure`; None: none).
    pub cavitation: Option<Cavitation>,
}

/// Wetted part `[lo, hi]` of element `e` in ξ ∈ [−1, 1] (empty when `lo ≥ hi`): nothing off
/// the network connected to an injection point, the whole element where the perforation opens
/// it, else the damaged part the solver's front tracking found. The one definition of where
/// p_f acts; the pore pressure on dry faces ([`super::pore_faces`]) acts on the rest.
pub(crate) fn wet_part(perforated: &[bool], e: usize, ctx: &Ctx) -> [f64; 2] {
    if !ctx.wet.get(e).copied().unwrap_or(false) {
        [1.0, -1.0]
    } else if perforated[e] {
        [-1.0, 1.0]
    } else {
        ctx.hist.wet_cover.get(e).copied().unwrap_or([1.0, -1.0])
    }
}

impl Term for FracturePressure {
    fn name(&self) -> &'static str {
        "fracture_pressure"
    }
    fn per_interface(&self) -> bool {
        true
    }
    fn num_elements(&self) -> usize {
        self.geo.elems.len()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        self.geo.vars(e, true, vars);
    }
    fn is_active(&self, e: usize, ctx: &Ctx) -> bool {
        ctx.wet[e]
    }
    fn evaluate(&self, e: usize, ctx: &Ctx, _vars: &[usize], r: &mut [f64], k: Option<&mut [f64]>) {
        let g = &self.geo.elems[e];
        let [lo, hi] = wet_part(&self.perforated, e, ctx);
        if lo >= hi {
            return;
        }
        let base = 2 * self.geo.n_nodes;
        let p = [ctx.x[base + g.pnodes[0]], ctx.x[base + g.pnodes[1]]];
        pressure_on_faces(g, [lo, hi], p, self.cavitation.as_ref(), r, k);
    }
}

/// The load of a fluid pressure, P1 between the end values `p` and limited by the cavitation
/// model `cav` (None for none), on both faces of element `g` over its part `[lo, hi]`
/// (ξ ∈ [−1, 1]): `−∫ p_e(p) N_i n` on the plus face, `+∫` on the minus face, in the
/// local layout of [`InterfaceGeometry::vars`] with the two pressures last (the columns of
/// `k`). Three Gauss points on the part: exact for P1 pressure × P2 shape on a
/// straight element. Shared by the fracture pressure and the pore pressure on dry faces
/// ([`super::pore_faces`]).
pub(crate) fn pressure_on_faces(
    g: &IfaceGeom,
    [lo, hi]: [f64; 2],
    p: [f64; 2],
    cav: Option<&Cavitation>,
    r: &mut [f64],
    mut k: Option<&mut [f64]>,
) {
    let npt = g.npt;
    let order = npt - 1;
    let m = 4 * npt + 2;
    let (pa, pb) = (4 * npt, 4 * npt + 1);
    let n = g.n[if npt == 3 { 2 } else { 0 }];
    // straight element: ds = (length / 2) dξ; sub-interval [lo, hi] mapped to [−1, 1]
    let jac = 0.5 * g.length * 0.5 * (hi - lo);
    for &(xg, wg) in &LINE_GAUSS3 {
        let xi = 0.5 * (lo + hi) + 0.5 * (hi - lo) * xg;
        let (nv, _) = line_shape(order, xi);
        let np = [0.5 * (1.0 - xi), 0.5 * (1.0 + xi)];
        let pv = np[0] * p[0] + np[1] * p[1];
        // below the cavitation pressure the load is p_c's, to within the slope ε
        let (pv, on) = effective_pressure(cav, pv);
        let w = wg * jac;
        for q in 0..npt {
            let (ip, im) = (2 * q, 2 * npt + 2 * q);
            for a in 0..2 {
                r[ip + a] -= w * nv[q] * pv * n[a];
                r[im + a] += w * nv[q] * pv * n[a];
                if let Some(k) = k.as_deref_mut() {
                    for (col, s) in [(pa, np[0]), (pb, np[1])] {
                        k[(ip + a) * m + col] -= on * w * nv[q] * s * n[a];
                        k[(im + a) * m + col] += on * w * nv[q] * s * n[a];
                    }
                }
            }
        }
    }
}
