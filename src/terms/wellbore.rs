//! A wellbore feeding several perforation clusters, solved with the rest (DESIGN.md §1: "Q_c,
//! p_w"). The unknowns are each cluster's rate Q_c (m²/s, the whole fracture's rate per metre
//! of height, averaged over the step) and the wellbore pressure p_w (Pa). Rows:
//!
//! - the fracture-mass row of cluster c's pressure node: `− s Q_c` (s = `share`, the part of the
//!   fracture in the modelled domain);
//! - perforation row of cluster c: `c_r (p_w − p_f,c − a Q_c |Q_c|)`, the pressure drop through
//!   the perforations, Δp = ρ Q_c,3D² / (2 C_d² n² A²) = a Q_c |Q_c| with Q_c,3D = H Q_c
//!   ([`crate::case::Perforation::friction_coefficient`]); `c_r` = Q_ref / P_ref writes it in
//!   rate units, like the fracture-mass rows it is solved with;
//! - wellbore row: `Σ_c Q_c − Q̄`, with Q̄ the pump rate per metre of height averaged over the
//!   step (the exact pumped volume / Δt), so Σ_c s Q_c Δt is the pumped volume and the mass
//!   balance closes. After shut-in (Q̄ = 0) the clusters may still exchange fluid through the
//!   wellbore.
//!
//! Without perforation friction (a = 0) p_w is the common pressure of the cluster nodes, and
//! the split is set by the fractures alone.

use super::{injection::pumped_volume, Ctx, Term};

#[derive(Clone)]
pub struct Wellbore {
    /// Pressure variable of each cluster's node.
    pub pf_vars: Vec<usize>,
    /// Rate variable of each cluster.
    pub q_vars: Vec<usize>,
    /// Wellbore-pressure variable.
    pub pw_var: usize,
    /// Perforation friction coefficient a of each cluster (Pa s²/m⁴).
    pub friction: Vec<f64>,
    /// Part of each fracture in the modelled domain.
    pub share: f64,
    /// Pump rate per metre of height (m²/s) while pumping.
    pub rate: f64,
    pub start: f64,
    pub stop: f64,
    /// Scale of the perforation rows (Q_ref / P_ref, m²/(s·Pa)).
    pub row_scale: f64,
}

impl Wellbore {
    /// Volume pumped between `t0` and `t1` per metre of height, whole wellbore (m²).
    pub fn volume(&self, t0: f64, t1: f64) -> f64 {
        pumped_volume(self.rate, self.start, self.stop, t0, t1)
    }

    /// Cluster rates (m²/s, whole fractures) at `x`.
    pub fn rates(&self, x: &[f64]) -> Vec<f64> {
        self.q_vars.iter().map(|&v| x[v]).collect()
    }

    /// Volume entering the modelled fractures during a step of length `dt` ending at `x` (m²).
    pub fn step_volume(&self, x: &[f64], dt: f64) -> f64 {
        self.share * self.q_vars.iter().map(|&v| x[v]).sum::<f64>() * dt
    }

    /// Perforation pressure drop of cluster `c` at rate `q` (Pa).
    pub fn perforation_drop(&self, c: usize, q: f64) -> f64 {
        self.friction[c] * q * q.abs()
    }
}

impl Term for Wellbore {
    fn name(&self) -> &'static str {
        "wellbore"
    }
    fn num_elements(&self) -> usize {
        1
    }
    /// `[p_f,1 … p_f,n, Q_1 … Q_n, p_w]`.
    fn element_vars(&self, _e: usize, vars: &mut Vec<usize>) {
        vars.extend(&self.pf_vars);
        vars.extend(&self.q_vars);
        vars.push(self.pw_var);
    }
    fn evaluate(&self, _e: usize, ctx: &Ctx, vars: &[usize], r: &mut [f64], k: Option<&mut [f64]>) {
        let n = self.pf_vars.len();
        let m = vars.len();
        let pw = ctx.x[self.pw_var];
        let q_bar = self.volume(ctx.t - ctx.dt, ctx.t) / ctx.dt;
        let cr = self.row_scale;
        let mut k = k;
        for c in 0..n {
            let q = ctx.x[self.q_vars[c]];
            let pf = ctx.x[self.pf_vars[c]];
            r[c] -= self.share * q;
            r[n + c] += cr * (pw - pf - self.perforation_drop(c, q));
            r[2 * n] += q;
            if let Some(k) = k.as_deref_mut() {
                k[c * m + n + c] -= self.share;
                k[(n + c) * m + 2 * n] += cr;
                k[(n + c) * m + c] -= cr;
                k[(n + c) * m + n + c] -= cr * 2.0 * self.friction[c] * q.abs();
                k[2 * n * m + n + c] += 1.0;
            }
        }
        r[2 * n] -= q_bar;
    }
}
