//! Cubic-law flow along wetted interfaces: `∫ (w_h³ / 12μ) ∂p/∂s ∂N_i/∂s ds` with P1 pressure,
//! `w_h = <δ_n> + w_res` (the residual hydraulic aperture keeps the conductivity positive).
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

pub struct FractureFlow {
    pub geo: Arc<InterfaceGeometry>,
    pub viscosity: f64,
    pub residual_aperture: f64,
    /// The cavitation limit (`fluid.cavitation_pressure`; None: none).
    pub cavitation: Option<Cavitation>,
}

impl FractureFlow {
    /// Conductance G (m³/(Pa·s) per m... i.e. m²/(Pa·s)) of element `e` at state `x`.
    pub fn conductance(&self, e: usize, x: &[f64]) -> f64 {
        let g = &self.geo.elems[e];
        let mut c = 0.0;
        for q in 0..g.npt {
            let wh = self.geo.aperture(e, q, x) + self.residual_aperture;
            c += g.weight[q] * wh * wh * wh;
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
                let wh = d[1].max(0.0) + self.residual_aperture;
                let c = f * g.weight[qp] * 3.0 * wh * wh;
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
