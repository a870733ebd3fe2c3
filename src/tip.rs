//! The near-tip viscous asymptote as an apparent toughness (`fracture.tip_asymptote =
//! "viscous"`).
//!
//! A fluid-driven crack whose viscous dissipation matters has, near its tip, the opening of the
//! M asymptote `w = β_m (μ' V / E')^(1/3) s^(2/3)` (β_m = 2^(1/3) 3^(5/6), V the tip speed, s
//! the distance from the tip) and a net pressure singular as `−s^(−1/3)`. A mesh of element
//! size h cannot carry that suction in the last element: the P1 fluid pressure bounds it, the
//! cohesive tip then closes with K ≈ K_Ic ≈ 0 under a bounded load, and the crack ends in a
//! smooth wedge that runs ahead of the vertex solution (docs/verification.md, "M vertex").
//! The error falls only as (h/ℓ)^(≈0.6): 3.6 % in ℓ at ℓ/h = 130, 1.9 % at 380 on
//! `meshes/kgd_half_lp40.msh`. Lecampion et al. (2013, "The impact of the near-tip logic on
//! the accuracy and convergence rate of hydraulic fracture simulators compared to reference
//! solutions", InTech, doi:10.5772/56212) found the same for LEFM and cohesive-zone tips and
//! that tips carrying the multi-scale asymptote match the solution on coarse meshes.
//!
//! Here the asymptote enters through the propagation condition at the element scale (as in
//! the apparent toughness of Dontsov & Peirce's pseudo-3D and ILSA models): an element the
//! tip has not yet reached gets the toughness whose square-root opening equals the asymptote's
//! at the element's centre, half an element length from the tip once the element has broken
//! ([`MATCH_FRACTION`]; the tip element of the ILSA scheme is sampled at its centre the same way),
//!
//! `K'_app³ = K'³ + β_m³ E'² μ' V √(h/2)`, K' = 4 √(2/π) K_Ic, μ' = 12 μ,
//!
//! the sum of cubes of the toughness (K) and viscosity (M) openings, exact in both limits (an
//! interpolation between them; the universal K–M asymptote of Garagash is not reproduced in
//! the transition). The leak-off (M̃) asymptote is not in it: added as a third cube it
//! over-corrected the M̃ vertex's opening (+3 … +4 %) and left its crack in the softening branch
//! (docs/verification.md, "M̃ vertex"). The element's strength is scaled with it
//! (`CohesiveLaw::with_strength`), so its process zone keeps the length of the physical law's.
//! The factor is frozen once any point of the element is damaged (the law of a softening point
//! does not change under it), and V is the speed of the cohesive tip over the last few elements
//! of growth, lagged by one step (so the law of a step is fixed and Newton's tangent is the
//! law's own).
//!
//! Measured (docs/verification.md, "M vertex"): the shipped M case (`cases/kgd_viscosity.toml`,
//! h = 0.16 m) is within 0.42 / 0.21 / 0.73 % in ℓ / w0 / p0 with its own steps (0.27 / 0.20 /
//! 0.70 % at h = 0.08 m), by a cancellation of two errors. With steps of at most 0.2 s and 0.1 s
//! the match over-corrects, at h = 0.08 m −0.71 / +0.58 / +1.15 % and −1.10 / +0.81 / +1.48 %
//! (about −1.5 % in ℓ as dt → 0), against −1.50 / +1.17 / +2.01 % at 0.2 s for the match at
//! s = h (the first version, to 2026-12-25); at h = 0.16 m −1.20 % and −1.43 % in ℓ (−2.69 %
//! at 0.2 s matched at s = h). The over-correction falls with h: the match
//! counts the asymptote's suction from the tip on, where the P1 pressure of the mesh already
//! carries part of it; the share to count was not derived, and the centre is a convention, not
//! a fit (the one other match tried); backward Euler's time error of the case's steps, which
//! lengthens the crack by 0.7–1.2 %, cancels the rest.

use std::f64::consts::PI;

/// β_m³ of the M asymptote `w = β_m (μ'V/E')^(1/3) s^(2/3)`, β_m = 2^(1/3) 3^(5/6).
pub fn beta_m_cubed() -> f64 {
    2.0 * 3f64.powf(2.5)
}

/// Where the asymptote's opening is matched, as a fraction of the element length: at the
/// element's centre.
pub const MATCH_FRACTION: f64 = 0.5;

/// Elements of growth over which the tip speed is measured (the tip moves by integration
/// points, so a shorter window sees the quantisation).
pub const SPEED_WINDOW_ELEMENTS: f64 = 4.0;

/// The apparent-toughness model of one scene.
#[derive(Clone, Debug)]
pub struct ApparentToughness {
    /// Plane-strain modulus E' (Pa).
    pub e_prime: f64,
    /// μ' = 12 μ (Pa·s).
    pub mu_prime: f64,
    /// K' = 4 √(2/π) K_Ic of the mean law (Pa·m^½).
    pub k_prime: f64,
    /// Length of each interface element (m).
    pub h: Vec<f64>,
    /// Element length the tip speed window is measured in (m): the median element length.
    pub h_tip: f64,
}

impl ApparentToughness {
    /// K' = 4 √(2/π) K_Ic.
    pub fn k_prime_of(k_ic: f64) -> f64 {
        4.0 * (2.0 / PI).sqrt() * k_ic
    }

    /// Toughness factor K_app/K_Ic of element `e` (whose own law has the strength factor
    /// `f_w`, 1 on a homogeneous interface) for a tip moving at `v` (m/s): ≥ 1, 1 at rest.
    pub fn factor(&self, e: usize, v: f64, f_w: f64) -> f64 {
        if !(v > 0.0) {
            return 1.0;
        }
        let kp = self.k_prime * f_w;
        let s = MATCH_FRACTION * self.h[e];
        let m = beta_m_cubed() * self.e_prime * self.e_prime * self.mu_prime * v * s.sqrt();
        (1.0 + m / (kp * kp * kp)).cbrt()
    }

    /// Speed (m/s) of the tip from its track of `[t, length]` entries (one per converged step,
    /// oldest first): the growth over the last [`SPEED_WINDOW_ELEMENTS`] elements divided by
    /// its time, or the mean speed since the first entry while the tip has grown less than
    /// that. 0 with fewer than two entries or no growth.
    pub fn tip_speed(&self, track: &[[f64; 2]]) -> f64 {
        let Some(&[tn, ln]) = track.last() else {
            return 0.0;
        };
        let reach = SPEED_WINDOW_ELEMENTS * self.h_tip;
        let start = track[..track.len() - 1]
            .iter()
            .rev()
            .find(|p| ln - p[1] >= reach)
            .or_else(|| track.first())
            .copied();
        match start {
            Some([t0, l0]) if tn > t0 && ln > l0 => (ln - l0) / (tn - t0),
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(h: f64) -> ApparentToughness {
        ApparentToughness {
            e_prime: 1.0667e10,
            mu_prime: 1.2,
            k_prime: ApparentToughness::k_prime_of(0.1e6),
            h: vec![h],
            h_tip: h,
        }
    }

    #[test]
    fn factor_has_the_toughness_and_viscosity_limits() {
        let a = model(0.08);
        // at rest, and for a vanishing viscosity: the physical toughness
        assert_eq!(a.factor(0, 0.0, 1.0), 1.0);
        let inviscid = ApparentToughness {
            mu_prime: 1e-30,
            ..a.clone()
        };
        assert!((inviscid.factor(0, 0.1, 1.0) - 1.0).abs() < 1e-12);
        // viscosity-dominated: the square-root opening K'_app √s / E' equals the M asymptote's
        // β_m (μ'V/E')^(1/3) s^(2/3) at the element's centre s = h/2, to the share of K'³ in
        // the sum
        let (v, h): (f64, f64) = (0.12, 0.08);
        let s = 0.5 * h;
        let k_app = a.factor(0, v, 1.0) * a.k_prime;
        let w_k = k_app * s.sqrt() / a.e_prime;
        let w_m = beta_m_cubed().cbrt() * (a.mu_prime * v / a.e_prime).cbrt() * s.powf(2.0 / 3.0);
        let share = (a.k_prime / k_app).powi(3);
        assert!(share < 1e-3, "{share}");
        assert!((w_k / w_m - 1.0).abs() < share, "{w_k} {w_m}");
        // β_m = 2^(1/3) 3^(5/6) = 3.1473
        assert!((beta_m_cubed().cbrt() - 3.1473).abs() < 1e-4);
        // a weaker element (Weibull factor 0.5) gets a larger factor of its own toughness
        assert!(a.factor(0, v, 0.5) > a.factor(0, v, 1.0));
    }

    #[test]
    fn tip_speed_is_measured_over_the_window() {
        let a = model(0.1);
        assert_eq!(a.tip_speed(&[]), 0.0);
        assert_eq!(a.tip_speed(&[[0.0, 1.0]]), 0.0);
        // steady growth at 0.2 m/s with steps of 0.1 s (0.02 m a step)
        let track: Vec<[f64; 2]> = (0..100)
            .map(|i| [0.1 * i as f64, 1.0 + 0.02 * i as f64])
            .collect();
        assert!((a.tip_speed(&track) - 0.2).abs() < 1e-12);
        // quantised growth (an element every 5 steps) still averages to the mean speed over
        // the window of 4 elements
        let q: Vec<[f64; 2]> = (0..100)
            .map(|i| [0.1 * i as f64, 1.0 + 0.1 * (i / 5) as f64])
            .collect();
        let v = a.tip_speed(&q);
        assert!((v - 0.2).abs() < 0.2 * 0.25, "{v}");
        // no growth yet: at rest
        assert_eq!(a.tip_speed(&[[0.0, 1.0], [0.5, 1.0]]), 0.0);
        // less growth than the window: the mean speed since the start
        let short = [[0.0, 1.0], [0.5, 1.1], [1.0, 1.2]];
        assert!((a.tip_speed(&short) - 0.2).abs() < 1e-12);
    }
}
