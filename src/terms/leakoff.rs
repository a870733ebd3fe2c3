//! Carter leak-off from wetted interfaces: `q_L = 2 C_L / sqrt(t − t0) · χ(w)` per unit fracture
//! length (both faces), `t0` the time the point was wetted (its damage became positive, or the
//! perforation opened it). Per element end `i` the Carter volume demanded since wetting,
//! `V_i(t) = 4 C_L ∫ N_i(s) sqrt(t − t0(s))₊ ds`, is exact in time (it telescopes over the
//! steps however they fall); how `t0(s)` varies along the element is
//! `leakoff.wetting_profile` ([`WettingProfile`]):
//! - `"nodal"`: each end's lumped length `A_i = Σ_k W_k N_i(point k)` has its node's wetting
//!   time, `V_i = A_i · 4 C_L sqrt(t − t0_i)`. The demand of a node's whole tributary length
//!   starts at once when the front reaches it, with the rate `A_i · 2 C_L / sqrt(t − t0_i)`,
//!   unbounded at wetting.
//! - `"linear"`: `t0(s)` linear between the end nodes' times, integrated exactly
//!   ([`linear_shares`]); on the front element, whose far node is still dry, the far node's
//!   time is extrapolated from the transit time of the wet element behind (the front crossing
//!   at the same speed), its share owed until the node is wet. The rate at a node's wetting is
//!   then finite, `2 C_L · L · (4/3)/sqrt(Δτ)` for the element behind it crossed in Δτ: the
//!   half element behind the front was wetted gradually as the front crossed it.
//!
//! `χ(w)` limits the leak-off to the fluid that is there: the smooth step `3s² − 2s³`,
//! `s = clamp(w / w_c, 0, 1)`, of the opening `w_i` at the node, with `w_c`
//! (`leakoff.closure_aperture`) small against the apertures of the fracture. Carter's law is a
//! demand of the rock; where the fracture is closed (w ≤ 0) no fluid is left to leak. The demand
//! is deferred, not lost: the step leaks `χ (V_i(t_{n+1}) − P_i)` at each end, `P_i` the volume
//! the end has already leaked (a history variable), so a node wetted at damage onset — when its
//! opening is still nanometres — leaks its whole Carter volume once it has opened. (Dropping
//! the throttled part instead lost 20 % of the leak-off in the K̃ case: the first, singular
//! part of every node's Carter history passes while the process zone opens it.) Without the
//! limit a strongly leaking, closed notch asks for more fluid than is pumped
//! (4 C_L ℓ0 / √t > Q0 at early time), which only a negative stored volume (penetration) could
//! supply, and Newton fails. The opening enters the residual, so the term has a Jacobian (in
//! u); `t0` and `P` are history variables.

use std::sync::Arc;

use super::{Ctx, InterfaceGeometry, Term};
use crate::case::WettingProfile;

#[derive(Clone)]
pub struct CarterLeakoff {
    pub geo: Arc<InterfaceGeometry>,
    pub coefficient: f64,
    /// Opening `w_c` (m) above which the leak-off is not limited.
    pub closure_aperture: f64,
    /// How the wetting time varies along an element.
    pub profile: WettingProfile,
    /// Pressure-node adjacency (neighbour, element), for the front element's extrapolation.
    pub padj: Arc<Vec<Vec<(usize, usize)>>>,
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

/// `[∫₀¹ (1 − s) √u(s)₊ ds, ∫₀¹ s √u(s)₊ ds]` for `u` linear from `u0` at s = 0 to `u1` at
/// s = 1 (for a wetting time linear along an element, `u = t − t0(s)`). Closed forms: with both
/// ends positive, in `a = √u0`, `b = √u1` without cancellation,
/// `2 (3a³ + 6a²b + 4ab² + 2b³) / (15 (a + b)²)` and `2 (2a³ + 4a²b + 6ab² + 3b³) / (15 (a + b)²)`;
/// with one end `≤ 0` (the wetting front inside), `G(v) = (2/3) v^{3/2}`, `H(v) = (4/15) v^{5/2}`
/// of the positive end over `δ = |u1 − u0| ≥ max(u0, u1)`: `[G/δ − H/δ², H/δ²]` and mirrored.
pub fn linear_shares(u0: f64, u1: f64) -> [f64; 2] {
    if u0 > 0.0 && u1 > 0.0 {
        let (a, b) = (u0.sqrt(), u1.sqrt());
        let d = 15.0 * (a + b) * (a + b);
        [
            2.0 * (a * (a * (3.0 * a + 6.0 * b) + 4.0 * b * b) + 2.0 * b * b * b) / d,
            2.0 * (a * (a * (2.0 * a + 4.0 * b) + 6.0 * b * b) + 3.0 * b * b * b) / d,
        ]
    } else if u0 > 0.0 {
        let d = u0 - u1;
        let g = 2.0 / 3.0 * u0 * u0.sqrt();
        let h = 4.0 / 15.0 * u0 * u0 * u0.sqrt();
        [g / d - h / (d * d), h / (d * d)]
    } else if u1 > 0.0 {
        let [s1, s0] = linear_shares(u1, u0);
        [s0, s1]
    } else {
        [0.0, 0.0]
    }
}

impl CarterLeakoff {
    /// Carter volume (before the limiter) demanded at each end of element `e` from the wetting
    /// up to `t` (m²), with wetting times `tw` (+∞ where dry). A dry end's share is 0: it is owed
    /// until the node is wet, and then part of its demand.
    pub fn cumulative(&self, e: usize, t: f64, tw: &[f64]) -> [f64; 2] {
        let g = &self.geo.elems[e];
        let tz = [tw[g.pnodes[0]], tw[g.pnodes[1]]];
        let c4 = 4.0 * self.coefficient;
        match self.profile {
            WettingProfile::Nodal => [0, 1].map(|i| {
                if tz[i] < t {
                    let a: f64 = (0..g.npt).map(|q| g.weight[q] * g.np1[q][i]).sum();
                    a * c4 * (t - tz[i]).sqrt()
                } else {
                    0.0
                }
            }),
            WettingProfile::Linear => {
                let wet = [tz[0].is_finite(), tz[1].is_finite()];
                if !wet[0] && !wet[1] {
                    return [0.0; 2];
                }
                let mut tz = tz;
                for i in 0..2 {
                    if !wet[i] {
                        let j = 1 - i;
                        tz[i] = tz[j] + self.transit_behind(e, g.pnodes[j], tz[j], tw, t);
                    }
                }
                let l: f64 = g.weight[..g.npt].iter().sum();
                let s = linear_shares(t - tz[0], t - tz[1]);
                [0, 1].map(|i| if wet[i] { l * c4 * s[i] } else { 0.0 })
            }
        }
    }

    /// The time the front took to cross the wet element behind node `p` (wetted at `tp`) as
    /// seen from the front element `e`: the shortest positive `tp − t0(other end)` over the other
    /// elements at `p` with both ends wet. Without one (a notch wetted at one time), `t − tp`:
    /// the front element taken as wetted linearly from `tp` to now.
    fn transit_behind(&self, e: usize, p: usize, tp: f64, tw: &[f64], t: f64) -> f64 {
        let behind = self.padj[p]
            .iter()
            .filter(|&&(_, f)| f != e)
            .map(|&(q, _)| tp - tw[q])
            .filter(|&d| d > 0.0)
            .fold(f64::INFINITY, f64::min);
        if behind.is_finite() {
            behind
        } else {
            (t - tp).max(0.0)
        }
    }

    /// Carter volume (before the limiter) of element `e` per end node owed at `t1`: the
    /// demand since wetting less what the end has already leaked (`paid`).
    pub fn demand(&self, e: usize, t1: f64, tw: &[f64], paid: &[[f64; 2]]) -> [f64; 2] {
        let v = self.cumulative(e, t1, tw);
        [0, 1].map(|i| (v[i] - paid[e][i]).max(0.0))
    }

    /// χ at both ends of element `e` at state `x`.
    pub fn end_chi(&self, e: usize, x: &[f64]) -> [f64; 2] {
        [0, 1].map(|i| limiter(self.geo.jump(e, i, x)[1], self.closure_aperture).0)
    }

    /// Volume leaked from element `e` per end node during the step ending at `t1`, at state `x`.
    pub fn volume(&self, e: usize, t1: f64, tw: &[f64], paid: &[[f64; 2]], x: &[f64]) -> [f64; 2] {
        let d = self.demand(e, t1, tw, paid);
        // end points a, b are the Lobatto points 0 and 1
        let chi = self.end_chi(e, x);
        [d[0] * chi[0], d[1] * chi[1]]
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
        let d = self.demand(e, ctx.t, ctx.t_wet, &ctx.hist.leak_paid);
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

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::{linear_shares, CarterLeakoff};
    use crate::case::WettingProfile;
    use crate::terms::{IfaceGeom, InterfaceGeometry};

    /// `n` straight P1 interface elements of length `h` in a line, pressure nodes `0..=n`.
    fn line(n: usize, h: f64, profile: WettingProfile) -> CarterLeakoff {
        let elems = (0..n)
            .map(|e| IfaceGeom {
                npt: 2,
                plus: [e, e + 1, 0],
                minus: [e, e + 1, 0],
                pnodes: [e, e + 1],
                weight: [0.5 * h, 0.5 * h, 0.0],
                s: [[1.0, 0.0]; 3],
                n: [[0.0, 1.0]; 3],
                np1: [[1.0, 0.0], [0.0, 1.0], [0.0; 2]],
                length: h,
                delta_init: [[0.0; 2]; 3],
                x: [[e as f64 * h, 0.0], [(e + 1) as f64 * h, 0.0], [0.0; 2]],
            })
            .collect();
        let mut padj = vec![Vec::new(); n + 1];
        for e in 0..n {
            padj[e].push((e + 1, e));
            padj[e + 1].push((e, e));
        }
        CarterLeakoff {
            geo: Arc::new(InterfaceGeometry {
                elems,
                n_nodes: n + 1,
                n_pnodes: n + 1,
            }),
            coefficient: 1e-3,
            closure_aperture: 1e-6,
            profile,
            padj: Arc::new(padj),
        }
    }

    /// A front moving at a constant speed v from node 0: the linear profile's demand of the
    /// wetted elements plus the front element (its far node extrapolated from the element behind)
    /// is the exact Carter volume `4 C_L ∫₀^{vt} √(t − x/v) dx = (8/3) C_L v t^{3/2}`, at any
    /// instant, the front between nodes or on one, less the dry far node's share, which is owed
    /// (1e-6: the midpoint quadrature of that share). The nodal profile is exact only when the front
    /// is on a node and overstates it in between (the front node's whole tributary length counted
    /// from its wetting).
    #[test]
    fn linear_profile_demand_of_a_steady_front_is_the_exact_carter_volume() {
        let (n, h, v) = (12, 0.1, 0.2);
        let tw: Vec<f64> = (0..=n)
            .map(|k| k as f64 * h / v)
            .map(|t| if t <= 3.25 { t } else { f64::INFINITY })
            .collect();
        let total = |lk: &CarterLeakoff, t: f64| -> f64 {
            (0..n)
                .map(|e| lk.cumulative(e, t, &tw).iter().sum::<f64>())
                .sum()
        };
        let (lin, nodal) = (
            line(n, h, WettingProfile::Linear),
            line(n, h, WettingProfile::Nodal),
        );
        // the front at node 6 (t = 3), and half way to node 7 (3.25 s, node 6 the last wet one):
        // there the dry far node's share of the wetted half, by quadrature, is owed
        for (t, owed) in [(3.0, 0.0), (3.25, h * 4e-3 * quadrature(0.25, -0.25)[1])] {
            let exact = 8.0 / 3.0 * 1e-3 * v * t * t.sqrt();
            let l = total(&lin, t) + owed;
            assert!(
                (l / exact - 1.0).abs() < 1e-6,
                "t = {t}: linear {l} against {exact}"
            );
        }
        // the nodal profile between nodes: the front node's forward half counted from its wetting
        let t = 3.25;
        let exact = 8.0 / 3.0 * 1e-3 * v * t * t.sqrt();
        let nd = total(&nodal, t);
        assert!(nd > exact * 1.001, "nodal {nd} against {exact}");
    }

    /// The shares by the midpoint rule on 200 000 cells (error ~1e-8 relative at a square-root
    /// end, far below the 1e-6 asked).
    fn quadrature(u0: f64, u1: f64) -> [f64; 2] {
        let n = 200_000;
        let mut s = [0.0; 2];
        for k in 0..n {
            let x = (k as f64 + 0.5) / n as f64;
            let v = (u0 + (u1 - u0) * x).max(0.0).sqrt() / n as f64;
            s[0] += (1.0 - x) * v;
            s[1] += x * v;
        }
        s
    }

    #[test]
    fn linear_shares_match_quadrature() {
        let cases = [
            (1.0, 1.0),
            (1.0, 1.0 + 1e-9),
            (2.0, 0.5),
            (0.3, 4.0),
            (1e-6, 3.0),
            (2.0, 0.0),
            (2.0, -1.0),
            (-0.5, 1.5),
            (-1.0, -2.0),
        ];
        for (u0, u1) in cases {
            let s = linear_shares(u0, u1);
            let q = quadrature(u0, u1);
            let scale = u0.abs().max(u1.abs()).sqrt();
            for i in 0..2 {
                assert!(
                    (s[i] - q[i]).abs() <= 1e-6 * scale,
                    "u = ({u0}, {u1}): share {i} {} against {}",
                    s[i],
                    q[i]
                );
            }
        }
    }

    #[test]
    fn linear_shares_are_continuous_where_the_front_reaches_a_node() {
        // equal wetting times: half the element's √u to each end
        let s = linear_shares(4.0, 4.0);
        assert!((s[0] - 1.0).abs() < 1e-15 && (s[1] - 1.0).abs() < 1e-15);
        // the far end wetted just now, from either side of u1 = 0
        let (a, b) = (linear_shares(1.0, 1e-14), linear_shares(1.0, -1e-14));
        assert!((a[0] - 0.4).abs() < 1e-6 && (a[1] - 4.0 / 15.0).abs() < 1e-6);
        assert!((a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6);
        // nearly equal times without cancellation
        let c = linear_shares(1.0, 1.0 + 1e-12);
        assert!((c[0] - 0.5).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12);
    }
}
