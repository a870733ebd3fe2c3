#![allow(clippy::needless_range_loop)]
//! Finite-difference checks of every term's Jacobian.
//!
//! Goal: the analytic Jacobian of each weak-form term equals central finite differences of its
//! residual, on states that visit every branch of the interface laws (intact in compression,
//! elastic opening, softening with the loading tangent, unloading, fully broken, closed broken
//! crack in contact) and with pressures and apertures varying along the fracture.
//!
//! Mesh: tests/data/msh/rect_o1_v41.msh, a 2 m × 1 m rectangle with an internal fracture path
//! "crack" from (0.5, 0.5) to (1.5, 0.5) and the injection point "inj" at (1, 0.5).
//! Tolerance 1e-6 relative to the largest scaled entry of each row: central differences with a
//! step of 1e-6 of each variable's scale have truncation error ~1e-12 relative on smooth branches;
//! 1e-6 leaves room for round-off in the penalty-stiff rows (k h / E' ~ 1e3).

use std::path::Path;

use monofrac::case::Case;
use monofrac::model::Model;
use monofrac::terms::{fd_jacobian_error, Ctx};

fn model(order: usize, extra: &str, sets: &[&str]) -> Model {
    let text = model_text(order, extra);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/case.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = Case::from_str_with(&path, &text, &sets).expect("case");
    Model::new(case).expect("model")
}

fn model_text(order: usize, extra: &str) -> String {
    format!(
        r#"
[mesh]
file = "data/msh/rect_o1_v41.msh"
element_order = {order}
fracture_paths = ["crack"]
[rock]
youngs_modulus = 10e9
poisson_ratio = 0.25
[stress]
shmin_compressive = 5e6
shmax_compressive = 8e6
shmax_azimuth_deg = 20
[fluid]
viscosity = 1e-3
compressibility = 4.5e-10
[injection]
point = "inj"
rate = 1e-4
[cohesive]
tensile_strength = 3e6
fracture_toughness = 1e6
shear_strength = 4e6
mixed_mode_exponent = 1.3
stiffness_factor = 100
[fracture]
initial_length = 0.2
[leakoff]
model = "carter"
carter_coefficient = 1e-5
[time]
end = 1.0
[[bc]]
group = "boundary"
ux = 0
uy = 0
{extra}
"#
    )
}

/// A state visiting every interface branch: the plus face moves by `a(s)` normal and `b(s)`
/// tangential relative to the minus face, with a(s) sweeping from penetration to well past
/// failure along the path; pressures vary around the closure stress.
fn rich_state(m: &Model) -> (Vec<f64>, monofrac::terms::History) {
    let mut x = m.x0.clone();
    let law = m.law.unwrap();
    let geo = &m.geo;
    let ne = geo.elems.len();
    let mut hist = m.hist0.clone();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let mut d0_min = f64::INFINITY;
    for (e, g) in geo.elems.iter().enumerate() {
        let f = e as f64 / ne as f64;
        // openings of this element's law (a heterogeneous strength scales them), so every
        // point keeps its designed distance from the kinks
        let (d0, df) = law.at(&m.strength, e).mode_i_openings();
        d0_min = d0_min.min(d0);
        for k in 0..g.npt {
            // thirds: compression → elastic → softening → broken
            let a = if f < 0.3 {
                -3.0 * d0 + f / 0.3 * 3.8 * d0
            } else if f < 0.65 {
                d0 + (f - 0.3) / 0.35 * (df - d0)
            } else {
                df * (1.0 + f)
            } + 0.05 * d0 * rnd()
                - g.delta_init[k][1];
            let b = if f < 0.3 {
                0.3 * d0 * rnd()
            } else {
                0.2 * f * df * rnd()
            } - g.delta_init[k][0];
            let (n, s) = (g.n[k], g.s[k]);
            let dj = [a * n[0] + b * s[0], a * n[1] + b * s[1]];
            let (p, q) = (g.plus[k], g.minus[k]);
            if p != q {
                x[2 * p] = 0.5 * dj[0];
                x[2 * p + 1] = 0.5 * dj[1];
                x[2 * q] = -0.5 * dj[0];
                x[2 * q + 1] = -0.5 * dj[1];
            }
            // a few points already damaged (unloading), some untouched; in the compressed third
            // every other element broken (contact, with friction where the case has it) with
            // some plastic slip already
            if e % 3 == 1 && f >= 0.3 {
                hist.damage[e][k] = 0.5;
            }
            if e % 2 == 0 && f < 0.3 {
                hist.damage[e][k] = 1.0;
                hist.slip_p[e][k] = 3.0 * d0 * rnd();
            }
        }
    }
    // the fluid acts on damaged points and on a few intact ones (wetted earlier in the step)
    hist.wet_cover = (0..hist.damage.len())
        .map(|e| match e % 4 {
            0 => [-1.0, 1.0],
            1 => [-1.0, 0.3],
            2 => [-0.6, 1.0],
            _ => [1.0, -1.0],
        })
        .collect();
    let base = 2 * m.dofs.n_nodes;
    for i in 0..m.dofs.n_pnodes {
        x[base + i] = 5e6 * (1.0 + 0.2 * rnd());
    }
    // bulk noise
    for v in 0..base {
        if x[v] == 0.0 {
            x[v] = 1e-3 * d0_min * rnd();
        }
    }
    // matrix pore pressure (scenes with matrix flow)
    for v in base + m.dofs.n_pnodes..m.dofs.well_first() {
        x[v] = 4e6 * (1.0 + 0.3 * rnd());
    }
    // cluster rates of both signs about their mean, and the wellbore pressure
    if let Some(wb) = &m.wellbore {
        for &v in &wb.q_vars {
            x[v] = m.scales.q * (0.3 + 2.0 * rnd());
        }
        x[wb.pw_var] = 5.5e6;
    }
    (x, hist)
}

fn check(order: usize) {
    check_with(order, &["mesh.refine=2"]);
}

fn check_with(order: usize, sets: &[&str]) {
    check_model(order, &model(order, "", sets));
}

/// The model of [`model`] with `[wellbore]` keys from `sets` instead of its `[injection]`.
fn model_without_injection(order: usize, sets: &[&str]) -> Model {
    let text = model_text(order, "").replace(
        "[injection]\npoint = \"inj\"\nrate = 1e-4\n",
        "[wellbore]\nn_clusters = 1\ntotal_rate = 0\nheight = 1\n",
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/case.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = Case::from_str_with(&path, &text, &sets).expect("case");
    Model::new(case).expect("model")
}

/// The context of the checks: the step (0.9, 1] s from the model's initial state, every
/// interface connected to the injection point.
fn step_ctx<'a>(
    m: &'a Model,
    x: &'a [f64],
    hist: &'a monofrac::terms::History,
    t_wet: &'a [f64],
) -> Ctx<'a> {
    Ctx {
        x,
        x_old: &m.x0,
        t: 1.0,
        dt: 0.1,
        hist,
        wet: &m.hydraulic,
        pnode_wet: &m.pnode_hydraulic,
        t_wet,
        dry_scale: m.scales.q / m.scales.p,
        secant: false,
    }
}

fn check_model(order: usize, m: &Model) {
    let (x, hist) = rich_state(m);
    let t_wet: Vec<f64> = hist
        .t_wet
        .iter()
        .map(|&t| if t.is_finite() { t } else { 0.3 })
        .collect();
    let mut hist = hist;
    hist.wet = vec![true; hist.wet.len()];
    hist.t_wet = t_wet.clone();
    let ctx = step_ctx(m, &x, &hist, &t_wet);
    let scales = m.var_scales();
    // Make sure the state really visits the branches it is meant to.
    let law = m.law.unwrap();
    let mut seen = [0usize; 4]; // compression, elastic, softening (loading), broken
    for e in 0..m.geo.elems.len() {
        for k in 0..m.geo.elems[e].npt {
            let j = m.geo.jump(e, k, &x);
            let r = law.respond(j[0], j[1], hist.damage[e][k]);
            if j[1] < 0.0 {
                seen[0] += 1;
            } else if r.damage >= 1.0 {
                seen[3] += 1;
            } else if r.damage > hist.damage[e][k] {
                seen[2] += 1;
            } else {
                seen[1] += 1;
            }
        }
    }
    assert!(seen.iter().all(|&c| c > 0), "branches visited: {seen:?}");
    if law.friction > 0.0 {
        // broken points in contact: both sides of the return map
        let (mut stick, mut slip) = (0, 0);
        for e in 0..m.geo.elems.len() {
            for k in 0..m.geo.elems[e].npt {
                let j = m.geo.jump(e, k, &x);
                if j[1] < 0.0 && hist.damage[e][k] >= 1.0 {
                    let sp = hist.slip_p[e][k];
                    let r = law.respond_full(j[0], j[1], 1.0, sp, false, 1.0);
                    if r.plastic_slip == sp {
                        stick += 1;
                    } else {
                        slip += 1;
                    }
                }
            }
        }
        assert!(stick > 0 && slip > 0, "stick {stick}, slip {slip}");
    }
    for term in &m.terms {
        let elems: Vec<usize> = (0..term.num_elements()).collect();
        let err = fd_jacobian_error(term.as_ref(), &ctx, &elems, &scales);
        println!("order {order}: {:<20} max FD error {err:.2e}", term.name());
        assert!(
            err < 1e-6,
            "{}: Jacobian differs from finite differences by {err:.3e}",
            term.name()
        );
    }
}

/// The wellbore term (cluster rates and wellbore pressure in the Newton system) with
/// perforation friction, beside every other term of a three-cluster scene: clusters at x = 0.75,
/// 1, 1.25 m on the crack, rates of both signs (cross-flow after shut-in).
#[test]
fn wellbore_term_matches_finite_differences() {
    let sets = [
        "mesh.refine=2",
        "wellbore.n_clusters=3",
        "wellbore.cluster_spacing=0.25",
        "wellbore.total_rate=1e-3",
        "wellbore.height=10",
        "wellbore.origin=[1.0, 0.5]",
        "perforation.count=4",
        "perforation.diameter=0.002",
        // short notches, so the intact elastic branch is still visited between the clusters
        "fracture.initial_length=0.02",
    ];
    let m = model_without_injection(1, &sets);
    let wb = m.wellbore.as_ref().expect("a wellbore with a solved split");
    assert_eq!(wb.q_vars.len(), 3);
    // the friction matters at the test rates: Δp at Q_ref against the pressure scale
    assert!(wb.perforation_drop(0, m.scales.q) > 1e-3 * m.scales.p);
    check_model(1, &m);
}

#[test]
fn every_term_matches_finite_differences_p1() {
    check(1);
}

#[test]
fn every_term_matches_finite_differences_p2() {
    check(2);
}

/// The cubic law with the residual aperture as a floor (`w_h = w + w_res e^(−(w/(3 w_res))²)`)
/// instead of the default offset (`w_h = w + w_res`), on the same state.
#[test]
fn floor_hydraulic_aperture_matches_finite_differences() {
    check_with(
        2,
        &["mesh.refine=2", "fracture.hydraulic_aperture=\"floor\""],
    );
}

/// Carter leak-off with the wetting time linear along each element
/// (`leakoff.wetting_profile = "linear"`), on the rich state with wetting times that differ from
/// node to node, every seventh node still dry (front elements, their far node extrapolated),
/// half of each end's demand already paid, and a limiter wide enough that the openings visit its
/// knee. The demand depends on the history only; the Jacobian is that of χ(w).
#[test]
fn linear_wetting_carter_leakoff_matches_finite_differences() {
    let m = model(
        2,
        "",
        &[
            "mesh.refine=2",
            "leakoff.wetting_profile=\"linear\"",
            "leakoff.carter_coefficient=1e-4",
            "leakoff.closure_aperture=5e-5",
        ],
    );
    let (x, mut hist) = rich_state(&m);
    hist.wet = vec![true; hist.wet.len()];
    let n = hist.t_wet.len();
    let t_wet: Vec<f64> = (0..n)
        .map(|i| {
            if i % 7 == 3 {
                f64::INFINITY
            } else {
                0.3 + 0.65 * ((i * 37) % n) as f64 / n as f64
            }
        })
        .collect();
    hist.t_wet = t_wet.clone();
    let lk = m.leakoff.as_ref().expect("Carter leak-off");
    for e in 0..hist.wet.len() {
        let v = lk.cumulative(e, 0.9, &t_wet);
        hist.leak_paid[e] = [0.5 * v[0], 0.5 * v[1]];
    }
    // ends owing a demand in the knee of χ, and front elements (one end dry) owing one
    let (mut knee, mut front) = (0, 0);
    for e in 0..hist.wet.len() {
        let d = lk.demand(e, 1.0, &t_wet, &hist.leak_paid);
        let g = &m.geo.elems[e];
        for i in 0..2 {
            let w = m.geo.jump(e, i, &x)[1];
            if d[i] > 0.0 && w > 0.0 && w < 5e-5 {
                knee += 1;
            }
            if d[i] > 0.0 && !t_wet[g.pnodes[1 - i]].is_finite() {
                front += 1;
            }
        }
    }
    assert!(knee > 0 && front > 0, "knee {knee}, front {front}");
    let ctx = step_ctx(&m, &x, &hist, &t_wet);
    let term = m
        .terms
        .iter()
        .find(|t| t.name() == "carter_leakoff")
        .expect("the Carter term");
    let elems: Vec<usize> = (0..term.num_elements()).collect();
    let err = fd_jacobian_error(term.as_ref(), &ctx, &elems, &m.var_scales());
    println!("linear-profile Carter leak-off: max FD error {err:.2e}");
    assert!(
        err < 1e-6,
        "Jacobian differs from finite differences by {err:.3e}"
    );
}

/// The cohesive term with a viscous damage (`cohesive.viscosity`, here η = Δt: the damage goes
/// half way to its rate-independent value), on the same state.
#[test]
fn viscous_cohesive_term_matches_finite_differences() {
    check_with(2, &["mesh.refine=2", "cohesive.viscosity=0.1"]);
}

/// The cavitation limit (`fluid.cavitation_pressure`, the fill model of `terms::Cavitation`)
/// with p_c in the middle of the state's pressures (4.5–5.5 MPa), so nodes lie on both sides: the
/// fracture pressure, storage (fill fraction θ), cubic-law flow and the coupled exchange with
/// the matrix (all driven by the effective pressure p_e) against finite differences, on a
/// scene without and one with a poroelastic matrix. Then the two limits the model is built on:
/// with every node below a 6 MPa p_c, the load is that of the uniform p_e = p_c + ε (p − p_c)
/// without the limit, and each element's stored fluid is θ times its volume.
#[test]
fn cavitation_terms_match_finite_differences() {
    let sets = [
        "mesh.refine=2",
        "fluid.cavitation_pressure=5e6",
        "leakoff.model=none",
    ];
    let m = model(2, "", &sets);
    let (x, _) = rich_state(&m);
    let p = &x[2 * m.dofs.n_nodes..2 * m.dofs.n_nodes + m.dofs.n_pnodes];
    let below = p.iter().filter(|&&v| v < 5e6).count();
    assert!(
        below > 0 && below < p.len(),
        "{below} of {} pressure nodes below p_c",
        p.len()
    );
    check_model(2, &m);
    let mp = model(
        2,
        "",
        &[
            "mesh.refine=1",
            "fluid.cavitation_pressure=5e6",
            "rock.permeability=1e-15",
            "rock.biot_coefficient=0.8",
            "rock.biot_modulus=1e10",
            "pore_pressure.initial=3e6",
            "leakoff.model=coupled",
            "leakoff.exchange_law=constant",
        ],
    );
    assert!(mp.coupled.is_some());
    check_model(2, &mp);
    // with every pressure below a 6 MPa p_c, the load is that of p_e without the limit
    let limited = model(
        2,
        "",
        &[
            "mesh.refine=2",
            "fluid.cavitation_pressure=6e6",
            "leakoff.model=none",
        ],
    );
    let plain = model(2, "", &["mesh.refine=2", "leakoff.model=none"]);
    let (x, mut hist) = rich_state(&limited);
    hist.wet = vec![true; hist.wet.len()];
    let base = 2 * plain.dofs.n_nodes;
    let np = plain.dofs.n_pnodes;
    assert!(x[base..base + np].iter().all(|&v| v < 6e6));
    let eps = monofrac::terms::Cavitation::SLOPE;
    let mut xe = x.clone();
    for v in &mut xe[base..base + np] {
        *v = 6e6 + eps * (*v - 6e6);
    }
    let residual = |m: &Model, x: &[f64], name: &str| {
        let ctx = step_ctx(m, x, &hist, &hist.t_wet);
        let term = m.terms.iter().find(|t| t.name() == name).unwrap();
        let mut out = Vec::new();
        let mut vars = Vec::new();
        for e in 0..term.num_elements() {
            vars.clear();
            term.element_vars(e, &mut vars);
            let mut r = vec![0.0; vars.len()];
            term.evaluate(e, &ctx, &vars, &mut r, None);
            out.extend(r);
        }
        out
    };
    let (a, b) = (
        residual(&limited, &x, "fracture_pressure"),
        residual(&plain, &xe, "fracture_pressure"),
    );
    let scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    assert!(scale > 0.0);
    for (i, (u, v)) in a.iter().zip(&b).enumerate() {
        assert!(
            (u - v).abs() <= 1e-12 * scale,
            "load entry {i}: {u} against {v}"
        );
    }
    // stored fluid: θ V per element end, θ = 1 + (p − p_c)/β (the state's 4.5–5.5 MPa mapped
    // into the cavity branch, θ from 0 to 1)
    let beta = monofrac::terms::Cavitation::MODULUS;
    let mut x = x;
    for v in &mut x[base..base + np] {
        *v = 6e6 - beta * (5.5e6 - *v) / 1e6;
    }
    let (st, st0) = (
        limited.storage.as_ref().unwrap(),
        plain.storage.as_ref().unwrap(),
    );
    let mut checked = 0;
    for e in 0..limited.geo.elems.len() {
        let (mc, mv) = (st.content(e, &x), st0.content(e, &x));
        for i in 0..2 {
            let pn = limited.geo.elems[e].pnodes[i];
            let theta = 1.0 + (x[base + pn] - 6e6) / beta;
            // the plain model's density at p differs from the limited one's at p_e: compare
            // volumes (compressibility × pressure change ≤ 1e-3 here)
            let rho = 1.0 + 4.5e-10 * (x[base + pn] - st0.p_ref[pn]);
            let rho_e = 1.0 + 4.5e-10 * (6e6 + eps * (x[base + pn] - 6e6) - st.p_ref[pn]);
            let v = mv[i] / rho;
            assert!(
                (mc[i] - theta * rho_e * v).abs() <= 1e-12 * v.abs().max(1e-30),
                "element {e} end {i}: stored {} against θ V ρ = {}",
                mc[i],
                theta * rho_e * v
            );
            checked += usize::from(v > 0.0);
        }
    }
    assert!(checked > 0);
}

/// The cohesive term with Coulomb friction and residual cohesion on the broken points in
/// contact (stick and slip both occur on this state).
#[test]
fn frictional_cohesive_term_matches_finite_differences() {
    check_with(
        2,
        &[
            "mesh.refine=2",
            "cohesive.friction_angle_deg=30",
            "cohesive.residual_cohesion=2e5",
            "cohesive.elastic_slip=0",
        ],
    );
}

/// A heterogeneous interface (Weibull strength factors of modulus 3, one per element, down
/// to 0.06 here): each element's law is the mean law scaled by its factor, and the state
/// is scaled with it, so every point keeps its designed distance from the kinks.
#[test]
fn heterogeneous_cohesive_term_matches_finite_differences() {
    check_with(
        2,
        &[
            "mesh.refine=2",
            "cohesive.weibull_modulus=3",
            "cohesive.random_seed=7",
        ],
    );
}

/// The same with the soft stick branch of an allowable elastic slip (stick stiffness
/// limit/γ_c, coupled to the normal opening): γ_c = 1e-7 m is of the order of the state's
/// slips and of limit/k, so stick and slip are both visited (asserted in `check_with`).
#[test]
fn soft_stick_frictional_cohesive_term_matches_finite_differences() {
    check_with(
        2,
        &[
            "mesh.refine=2",
            "cohesive.friction_angle_deg=30",
            "cohesive.residual_cohesion=2e5",
            "cohesive.elastic_slip=1e-7",
        ],
    );
}

/// The poroelastic terms (Biot coupling, storage, anisotropic Darcy with gravity) and the coupled
/// leak-off exchange, on the same rich interface state with a varying pore pressure.
#[test]
fn poroelastic_terms_match_finite_differences() {
    check_with(
        2,
        &[
            "mesh.refine=1",
            "rock.permeability=[1e-15, 3e-16, 1e-16]",
            "rock.biot_coefficient=0.8",
            "rock.biot_modulus=1e10",
            "pore_pressure.gravity=[0, -9.81]",
            "pore_pressure.initial=3e6",
            "leakoff.model=coupled",
            "leakoff.exchange_law=constant",
        ],
    );
}

/// Coupled leak-off through a diffusion layer the mesh does not resolve (the default exchange
/// law) on a tight matrix (c ≈ 1e-5 m²/s), where the layer is thin against the elements at the
/// state's times (t = 1 s, wetted at 0.3 s: ℓ_d = √(π c τ) ≈ 5 mm): the step's λ depends on the
/// wetting times, not on the unknowns, so the exchange stays linear in (p_f, p_m).
#[test]
fn boundary_layer_leakoff_matches_finite_differences() {
    check_with(
        2,
        &[
            "mesh.refine=1",
            "rock.permeability=1e-18",
            "rock.biot_coefficient=0.8",
            "rock.biot_modulus=1e10",
            "pore_pressure.initial=3e6",
            "leakoff.model=coupled",
        ],
    );
}

/// u = 0 with the in-situ stress, interfaces carrying σ0·n: residual zero to round-off. With a
/// poroelastic matrix (P2 only: Taylor–Hood) the dry interfaces carry the effective traction
/// σ0·n + p_m0 n, the pore pressure on their faces the rest; gravity along the path makes p_m0
/// vary along it (3 MPa + 0.5 MPa/m · x,
/// under the closure stress of 5 MPa), and the notch is wet at the closure pressure.
#[test]
fn initial_state_is_in_equilibrium() {
    let poro = [
        "rock.permeability=1e-15",
        "rock.biot_coefficient=0.8",
        "rock.biot_modulus=1e10",
        "pore_pressure.initial=3e6",
        "pore_pressure.gravity=[500, 0]",
        "stress.shmax_azimuth_deg=0",
        "leakoff.model=coupled",
    ];
    let with = |extra: &[&'static str]| {
        let mut v = poro.to_vec();
        v.extend_from_slice(extra);
        v
    };
    let scenes: [(usize, Vec<&str>); 5] = [
        // no notch: a broken, frictionless notch could not carry the in-situ shear of the
        // inclined stress (azimuth 20°) and would rightly slip.
        (1, vec!["fracture.initial_length=0"]),
        (2, vec!["fracture.initial_length=0"]),
        (2, poro.to_vec()),
        (2, with(&["cohesive.effective_stress=false"])),
        (2, with(&["fracture.initial_length=0"])),
    ];
    for (order, sets) in scenes {
        let m = model(order, "", &sets);
        if sets.len() > 1 && !sets.contains(&"cohesive.effective_stress=false") {
            assert!(m.terms.iter().any(|t| t.name() == "pore_pressure_on_faces"));
        }
        let mut asm = monofrac::assembly::Assembler::new(&m.terms, &m.dofs);
        let t_wet = m.hist0.t_wet.clone();
        // the fluid covers the broken notch (the solver's front tracking gives the whole of a
        // fully broken element)
        let mut hist = m.hist0.clone();
        hist.wet_cover = hist
            .damage
            .iter()
            .map(|d| {
                if d[0] >= 1.0 {
                    [-1.0, 1.0]
                } else {
                    [1.0, -1.0]
                }
            })
            .collect();
        let ctx = Ctx {
            x: &m.x0,
            x_old: &m.x0,
            t: 1e-3,
            dt: 1e-3,
            hist: &hist,
            wet: &m.hydraulic,
            pnode_wet: &m.pnode_hydraulic,
            t_wet: &t_wet,
            dry_scale: 1.0,
            secant: false,
        };
        // Only mechanics: the injection term would add Q to the fluid rows.
        asm.assemble(&m.terms, &m.dofs, &ctx, false);
        let mut worst: f64 = 0.0;
        for (d, f) in m.dofs.dof_field.iter().enumerate() {
            if *f == monofrac::dof::Field::U {
                worst = worst.max(asm.residual[d].abs() / m.scales.force);
            }
        }
        assert!(
            worst < 1e-10,
            "order {order}, {sets:?}: initial momentum residual {worst:.3e}"
        );
    }
}
