//! Contact after failure (issue #4, verifications (c) and (d)): a block on a broken interface.
//!
//! Mesh `tests/data/msh/block.msh` (`block.geo`): the unit square cut by the full-width
//! interface "slip" on y = 0.5, pre-broken (`fracture.broken_paths`), in an in-situ stress
//! σ_xx = σ_yy = −σ (the interface starts closed, in equilibrium), bottom clamped, a shear
//! traction τ added on the top and on the sides (`traction = [tx, ty]` is added to the in-situ
//! one), so the stress is uniform, σ_xy = τ, and the interface carries exactly (τ, −σ) wherever it
//! sticks: the checks are against the Coulomb limit τ_c = c_r + tan φ · σ and the penalty
//! penetration σ/k, with tolerances from the Newton tolerance (1e-8 of the force scale), not from
//! a discretisation.

use std::path::Path;

use monofrac::case::Case;
use monofrac::model::Model;
use monofrac::solve::Simulation;

const SIGMA: f64 = 10e6;
const COHESION: f64 = 1e6;
const PHI_DEG: f64 = 30.0;

fn block(tau: f64, friction: bool) -> Simulation {
    let fr = if friction {
        format!("friction_angle_deg = {PHI_DEG}\nresidual_cohesion = {COHESION}")
    } else {
        String::new()
    };
    let text = format!(
        r#"
[mesh]
file = "data/msh/block.msh"
element_order = 2
fracture_paths = ["slip"]
[rock]
youngs_modulus = 10e9
poisson_ratio = 0.25
[cohesive]
tensile_strength = 1e6
fracture_toughness = 1e6
{fr}
[stress]
shmin_compressive = {SIGMA}
shmax_compressive = {SIGMA}
[fracture]
broken_paths = ["slip"]
[time]
end = 1.0
dt_initial = 1.0
[[bc]]
group = "bottom"
ux = 0.0
uy = 0.0
[[bc]]
group = "top"
traction = [{tau}, 0.0]
[[bc]]
group = "right"
traction = [0.0, {tau}]
[[bc]]
group = "left"
traction = [0.0, {mtau}]
"#,
        mtau = -tau
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/case.toml");
    let case = Case::from_str_with(&path, &text, &[]).expect("case");
    Simulation::new(Model::new(case).expect("model"))
}

fn limit() -> f64 {
    COHESION + PHI_DEG.to_radians().tan() * SIGMA
}

/// Interface tractions (T_s, T_n) at every point of the converged state.
fn tractions(sim: &Simulation) -> Vec<[f64; 2]> {
    let m = &sim.model;
    let law = m.law.unwrap();
    let mut out = Vec::new();
    for e in 0..m.geo.elems.len() {
        for k in 0..m.geo.elems[e].npt {
            let j = m.geo.jump(e, k, &sim.x);
            let r = law.respond_full(
                j[0],
                j[1],
                sim.hist.damage[e][k],
                sim.hist.slip_p[e][k],
                false,
                1.0,
            );
            out.push(r.traction);
        }
    }
    out
}

/// (c): below the Coulomb load the block sticks and the interface carries the applied shear; 1 %
/// above it there is no equilibrium (the block slides away) and the run stops.
#[test]
fn block_starts_sliding_at_the_coulomb_load() {
    let tc = limit();
    let mut below = block(0.99 * tc, true);
    below
        .advance_to(1.0, &mut |_, _| {})
        .expect("sticks at 0.99 τ_c");
    // the interface normal points to the plus face; the traction's sign follows it
    for t in tractions(&below) {
        assert!(
            (t[0].abs() - 0.99 * tc).abs() <= 1e-6 * tc,
            "shear traction {} against {}",
            t[0],
            0.99 * tc
        );
        assert!(
            (t[1].abs() - SIGMA).abs() <= 1e-6 * SIGMA,
            "normal {}",
            t[1]
        );
    }
    assert!(
        below.hist.slip_p.iter().flatten().all(|&s| s == 0.0),
        "no plastic slip"
    );
    let mut above = block(1.01 * tc, true);
    assert!(
        above.advance_to(1.0, &mut |_, _| {}).is_err(),
        "1 % above the Coulomb load the block must slide (no static equilibrium)"
    );
    // and without friction any shear slides
    let mut free = block(0.01 * tc, false);
    assert!(free.advance_to(1.0, &mut |_, _| {}).is_err());
}

/// (d): a closed broken crack under compression carries the far-field stress, with the
/// penetration the penalty gives, σ/k plus half the contact rounding width g.
#[test]
fn closed_crack_carries_the_far_field_stress() {
    let mut sim = block(0.0, true);
    sim.advance_to(1.0, &mut |_, _| {}).unwrap();
    let law = sim.model.law.unwrap();
    let (k, g) = (law.k, law.contact_smoothing);
    let m = &sim.model;
    for t in tractions(&sim) {
        assert!(
            (t[1] + SIGMA).abs() <= 1e-6 * SIGMA,
            "normal traction {}",
            t[1]
        );
        assert!(t[0].abs() <= 1e-6 * SIGMA, "shear traction {}", t[0]);
    }
    for e in 0..m.geo.elems.len() {
        for q in 0..m.geo.elems[e].npt {
            let dn = m.geo.jump(e, q, &sim.x)[1];
            let expected = SIGMA / k + 0.5 * g;
            assert!(
                (dn + expected).abs() <= 1e-6 * expected,
                "penetration {dn} against σ/k + g/2 = {expected}"
            );
        }
    }
}
