//! Fluid stored in the fracture: `(m_i − m_i^n) / Δt` on the end pressure nodes of each wetted
//! element (backward Euler), with
//! `m_i = V_i (1 + c_l (p_i − p_ref,i))`, `V_i = Σ_k W_k N_i(point k) w_k`, `w_k = <δ_n>` the
//! aperture at point k. Summed over nodes, `Σ m_i` is the fracture's fluid content, so the
//! discrete mass balance closes to the Newton tolerance. Every interface connected to an
//! injection point stores fluid in its opening; intact interfaces in compression have none.
//!
//! With a cavitation limit ([`super::Cavitation`]) a node stores its fill fraction θ(p_i) of
//! the volume, `m_i = θ_i V_i (1 + c_l (p_e,i − p_ref,i))`: below p_c the unknown says how
//! full the cavity is, so a lag behind the crack tip holds no fluid and the balance stays exact.

use std::sync::Arc;

use super::{effective_pressure, fill_fraction, Cavitation, Ctx, InterfaceGeometry, Term};

#[derive(Clone)]
pub struct FractureStorage {
    pub geo: Arc<InterfaceGeometry>,
    /// Fluid compressibility c_l (1/Pa).
    pub compressibility: f64,
    /// Reference pressure of each pressure node (the density is ρ0 there).
    pub p_ref: Vec<f64>,
    /// The cavitation limit (`fluid.cavitation_pressure`; None: none).
    pub cavitation: Option<Cavitation>,
}

impl FractureStorage {
    /// Volume and mass per end node of element `e` at state `x`.
    pub fn content(&self, e: usize, x: &[f64]) -> [f64; 2] {
        let g = &self.geo.elems[e];
        let mut v = [0.0; 2];
        for q in 0..g.npt {
            let w = self.geo.aperture(e, q, x);
            v[0] += g.weight[q] * g.np1[q][0] * w;
            v[1] += g.weight[q] * g.np1[q][1] * w;
        }
        let base = 2 * self.geo.n_nodes;
        let cav = self.cavitation.as_ref();
        let mut m = [0.0; 2];
        for i in 0..2 {
            let pn = g.pnodes[i];
            let p = x[base + pn];
            let (theta, _) = fill_fraction(cav, p);
            let (pe, _) = effective_pressure(cav, p);
            m[i] = theta * v[i] * (1.0 + self.compressibility * (pe - self.p_ref[pn]));
        }
        m
    }
}

impl Term for FractureStorage {
    fn name(&self) -> &'static str {
        "fracture_storage"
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
        let npt = g.npt;
        let m = 4 * npt + 2;
        let (ra, rb) = (4 * npt, 4 * npt + 1);
        let base = 2 * self.geo.n_nodes;
        let old = ctx.hist.mass[e];
        let mass = self.content(e, ctx.x);
        let inv_dt = 1.0 / ctx.dt;
        r[ra] += (mass[0] - old[0]) * inv_dt;
        r[rb] += (mass[1] - old[1]) * inv_dt;
        if let Some(k) = k {
            let cav = self.cavitation.as_ref();
            let mut v = [0.0; 2];
            // per end node: θ, dθ/dp, ρ = 1 + c_l (p_e − p_ref), dρ/dp
            let mut st = [[0.0; 4]; 2];
            for (i, s) in st.iter_mut().enumerate() {
                let pn = g.pnodes[i];
                let p = ctx.x[base + pn];
                let (theta, dtheta) = fill_fraction(cav, p);
                let (pe, dpe) = effective_pressure(cav, p);
                let rho = 1.0 + self.compressibility * (pe - self.p_ref[pn]);
                *s = [theta, dtheta, rho, self.compressibility * dpe];
            }
            for q in 0..npt {
                let d = self.geo.jump(e, q, ctx.x);
                let w = d[1].max(0.0);
                let n = g.n[q];
                let open = if d[1] >= 0.0 { 1.0 } else { 0.0 };
                for (i, row) in [ra, rb].into_iter().enumerate() {
                    let [theta, _, rho, _] = st[i];
                    v[i] += g.weight[q] * g.np1[q][i] * w;
                    let c = theta * rho * g.weight[q] * g.np1[q][i] * open * inv_dt;
                    for a in 0..2 {
                        k[row * m + 2 * q + a] += c * n[a];
                        k[row * m + 2 * npt + 2 * q + a] -= c * n[a];
                    }
                }
            }
            for (i, row) in [ra, rb].into_iter().enumerate() {
                let [theta, dtheta, rho, drho] = st[i];
                k[row * m + row] += (dtheta * rho + theta * drho) * v[i] * inv_dt;
            }
        }
    }
}
