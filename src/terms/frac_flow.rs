//! Cubic-law flow along wetted interfaces: `∫ (w_h³ / 12μ) ∂p/∂s ∂N_i/∂s ds` with P1 pressure,
//! `w_h = w + w_res` (`fracture.hydraulic_aperture = "offset"`, the default) or
//! `w_h = w + w_res e^(−(w/(3 w_res))²)` (`"floor"`), `w = <δ_n>`; the residual hydraulic
//! aperture keeps the conductivity positive where the path is closed. The floor is the offset up
//! to a few w_res (to (w/(3 w_res))²: the same Newton behaviour where elements open) and the
//! opening itself beyond ten (w_h − w = 1.5e-5 w_res at w = 10 w_res); the offset raises an open
//! crack's conductance by 3 w_res/w, which cost the M̃ vertex 2 % of its inlet opening. Floors
//! that leave the offset sooner made Newton stall where elements open: w_h³ = w³ + w_res³ (no
//! slope at w = 0) and w + w_res e^(−w/(2 w_res)) in first steps into closed notches,
//! w + w_res e^(−(w/w_res)²) on the coarse free path at 0.45 s (docs/stability.md, fix 9).
//!
//! With P1 pressure the element reduces to a conductance between its end nodes,
//! `q = G (p_a − p_b)`, `G = (1/L²) Σ_k W_k w_h,k³ / (12μ)`; `q` leaves node a and enters b.
//! A two-point flux with a positive conductance: the discrete flow operator is an M-matrix, so
//! no spurious pressure oscillation at the front.
//!
//! With a cavitation limit ([`super::Cavitation`]) the flux is driven by the effective pressure,
//! `q = G (p_e(p_a) − p_e(p_b))`: a cavity (a node below p_c) holds the vapour pressure, so it
//! draws fluid from a full neighbour but passes none on (up to the regularising slope ε).

use std::sync::Arc;

use super::{effective_pressure, Cavitation, Ctx, InterfaceGeometry, Term};
use crate::case::HydraulicAperture;

/// Width, in w_res, of the band near closure where the floor follows the offset.
pub const FLOOR_WIDTH: f64 = 3.0;

pub struct FractureFlow {
    pub geo: Arc<InterfaceGeometry>,
    pub viscosity: f64,
    pub residual_aperture: f64,
    /// How `residual_aperture` combines with the opening (`fracture.hydraulic_aperture`).
    pub law: HydraulicAperture,
    /// The cavitation limit (`fluid.cavitation_pressure`; None: none).
    pub cavitation: Option<Cavitation>,
}

impl FractureFlow {
    /// `w_h³` and `d(w_h³)/dw` at the opening `w ≥ 0`.
    #[inline]
    pub fn cube(&self, w: f64) -> (f64, f64) {
        let r = self.residual_aperture;
        match self.law {
            HydraulicAperture::Floor => {
                // w_h = w + w_res e^(−(w/3w_res)²): the offset's w_res + w up to a few w_res
                // (to (w/3w_res)²), the opening itself beyond ten
                let s = w / (FLOOR_WIDTH * r);
                let e = (-s * s).exp();
                let wh = w + r * e;
                (
                    wh * wh * wh,
                    3.0 * wh * wh * (1.0 - 2.0 * s * e / FLOOR_WIDTH),
                )
            }
            HydraulicAperture::Offset => {
                let wh = w + r;
                (wh * wh * wh, 3.0 * wh * wh)
            }
        }
    }

    /// Conductance G (m²/(Pa·s)) of element `e` at state `x`.
    pub fn conductance(&self, e: usize, x: &[f64]) -> f64 {
        let g = &self.geo.elems[e];
        let mut c = 0.0;
        for q in 0..g.npt {
            c += g.weight[q] * self.cube(self.geo.aperture(e, q, x)).0;
        }
        c / (12.0 * self.viscosity * g.length * g.length)
    }
}

impl Term for FractureFlow {
    fn name(&self) -> &'static str {
        "fracture_flow"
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
    fn evaluate(&self, e: usize, ctx: &Ctx, vars: &[usize], r: &mut [f64], k: Option<&mut [f64]>) {
        let g = &self.geo.elems[e];
        let npt = g.npt;
        let m = 4 * npt + 2;
        let (ra, rb) = (4 * npt, 4 * npt + 1);
        let cav = self.cavitation.as_ref();
        let (pa, da) = effective_pressure(cav, ctx.x[vars[ra]]);
        let (pb, db) = effective_pressure(cav, ctx.x[vars[rb]]);
        let dp = pa - pb;
        let gc = self.conductance(e, ctx.x);
        let q = gc * dp;
        r[ra] += q;
        r[rb] -= q;
        if let Some(k) = k {
            k[ra * m + ra] += gc * da;
            k[ra * m + rb] -= gc * db;
            k[rb * m + ra] -= gc * da;
            k[rb * m + rb] += gc * db;
            let f = dp / (12.0 * self.viscosity * g.length * g.length);
            for qp in 0..npt {
                let d = self.geo.jump(e, qp, ctx.x);
                if d[1] < 0.0 {
                    continue;
                }
                let c = f * g.weight[qp] * self.cube(d[1]).1;
                let n = g.n[qp];
                for a in 0..2 {
                    let (cp, cm) = (2 * qp + a, 2 * npt + 2 * qp + a);
                    k[ra * m + cp] += c * n[a];
                    k[ra * m + cm] -= c * n[a];
                    k[rb * m + cp] -= c * n[a];
                    k[rb * m + cm] += c * n[a];
                }
            }
        }
    }
}
