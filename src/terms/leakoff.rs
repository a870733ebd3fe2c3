//! Carter leak-off from wetted interfaces: `q_L = 2 C_L / sqrt(t − t0) · χ(w)` per unit fracture
//! length (both faces), `t0` the time the point was wetted (its damage became positive, or the
//! perforation opened it). Integrated exactly over the step:
//! `V_L,i = A_i · 4 C_L (sqrt(t_{n+1} − t0_i) − sqrt(τ_i − t0_i)) · χ(w_i)`, `τ_i` the time up to
//! which node i's leak-off is already counted (t_n, or t0 in the first step after wetting), with
//! `A_i` the lumped length `Σ_k W_k N_i(point k)` of the node within the element.
//!
//! `χ(w)` limits the leak-off to the fluid that is there: the smooth step `3s² − 2s³`,
//! `s = clamp(w / w_c, 0, 1)`, of the opening `w_i` at the node, with `w_c`
//! (`leakoff.closure_aperture`) small against the apertures of the fracture. Carter's law is a
//! demand of the rock; where the fracture is closed (w ≤ 0) no fluid is left to leak. The demand
//! is deferred, not lost: `τ_i` advances only by the leaked fraction (`√(τ − t0)` grows by
//! `χ (√(t − t0) − √(τ − t0))`), so a node wetted at damage onset — when its opening is still
//! nanometres — leaks its whole Carter volume once it has opened. (Dropping the throttled part
//! instead lost 20 % of the leak-off in the K̃ case: the first, singular part of every node's
//! Carter history passes while the process zone opens it.) Without
//! the limit a strongly leaking, closed notch asks for more fluid than is pumped
//! (4 C_L ℓ0 / √t > Q0 at early time), which only a negative stored volume (penetration) could
//! supply, and Newton fails. The opening enters the residual, so the term has a Jacobian (in
//! u); `t0` is a history variable.

use std::sync::Arc;

use super::{Ctx, InterfaceGeometry, Term};

#[derive(Clone)]
pub struct CarterLeakoff {
    pub geo: Arc<InterfaceGeometry>,
    pub coefficient: f64,
    /// Opening `w_c` (m) above which the leak-off is not limited.
    pub closure_aperture: f64,
}

/// Smooth step `χ(w)` and `dχ/dw`.
#[inline]
pub(crate) fn limiter(w: f64, wc: f64) -> (f64, f64) {
    if w <= 0.0 {
        (0.0, 0.0)
    } else if w >= wc {
        (1.0, 0.0)
    } else {
        let s = w / wc;
        (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s) / wc)
    }
}

impl CarterLeakoff {
    /// Carter volume (before the limiter) of element `e` per end node up to `t1` since the time
    /// already accounted for (`t_leak`), with wetting times `tw`. Summed over steps the square
    /// roots telescope, so unlimited the total is exactly `A · 4 C_L sqrt(t − t0)` however the
    /// steps fall.
    pub fn demand(&self, e: usize, t1: f64, tw: &[f64], t_leak: &[f64]) -> [f64; 2] {
        let g = &self.geo.elems[e];
        let mut out = [0.0; 2];
        for i in 0..2 {
            let (tz, ta) = (tw[g.pnodes[i]], t_leak[g.pnodes[i]]);
            if !(tz < t1) {
                continue;
            }
            let a: f64 = (0..g.npt).map(|q| g.weight[q] * g.np1[q][i]).sum();
            out[i] = a * 4.0 * self.coefficient * ((t1 - tz).sqrt() - (ta - tz).max(0.0).sqrt());
        }
        out
    }

    /// χ at every pressure node at state `x` (1 where no element ends at the node).
    pub fn node_chi(&self, x: &[f64]) -> Vec<f64> {
        let mut chi = vec![1.0; self.geo.n_pnodes];
        for (e, g) in self.geo.elems.iter().enumerate() {
            for i in 0..2 {
                chi[g.pnodes[i]] = limiter(self.geo.jump(e, i, x)[1], self.closure_aperture).0;
            }
        }
        chi
    }

    /// Volume leaked from element `e` per end node during the step ending at `t1`, at state `x`.
    pub fn volume(&self, e: usize, t1: f64, tw: &[f64], t_leak: &[f64], x: &[f64]) -> [f64; 2] {
        let d = self.demand(e, t1, tw, t_leak);
        // end points a, b are the Lobatto points 0 and 1
        [0, 1].map(|i| d[i] * limiter(self.geo.jump(e, i, x)[1], self.closure_aperture).0)
    }
}

impl Term for CarterLeakoff {
    fn name(&self) -> &'static str {
        "carter_leakoff"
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
        ctx.hist.wet[e]
    }
    fn evaluate(&self, e: usize, ctx: &Ctx, vars: &[usize], r: &mut [f64], k: Option<&mut [f64]>) {
        let g = &self.geo.elems[e];
        let npt = g.npt;
        let m = vars.len();
        let d = self.demand(e, ctx.t, ctx.t_wet, &ctx.hist.t_leak);
        let mut k = k;
        for i in 0..2 {
            if d[i] == 0.0 {
                continue;
            }
            let (chi, dchi) = limiter(self.geo.jump(e, i, ctx.x)[1], self.closure_aperture);
            let row = 4 * npt + i;
            r[row] += d[i] * chi / ctx.dt;
            if let Some(k) = k.as_deref_mut() {
                let c = d[i] * dchi / ctx.dt;
                let n = g.n[i];
                // w_i = n·(u⁺_i − u⁻_i) + δ_init
                for a in 0..2 {
                    k[row * m + 2 * i + a] += c * n[a];
                    k[row * m + 2 * npt + 2 * i + a] -= c * n[a];
                }
            }
        }
    }
}
