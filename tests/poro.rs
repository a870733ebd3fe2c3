//! The poroelastic matrix (issue #3): the undrained first step of Terzaghi, Terzaghi and Mandel
//! against their series solutions, the fluid mass balance, probes, and bad poroelastic input.

use std::path::PathBuf;

mod common;

use monofrac::case::Case;
use monofrac::model::Model;
use monofrac::solve::Simulation;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn load(case: &str, sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Case::load(&root().join(case), &sets).expect("case loads")
}

/// Corner nodes of the column's left side, sorted by height: (y, p_m).
fn column_profile(sim: &Simulation) -> Vec<(f64, f64)> {
    let m = &sim.model;
    let mut v: Vec<(f64, f64)> = (0..m.mesh.nodes.len())
        .filter(|&n| m.pm_var_of_node[n] != usize::MAX && m.mesh.nodes[n][0].abs() < 1e-12)
        .map(|n| (m.mesh.nodes[n][1], sim.x[m.pm_var_of_node[n]]))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    v
}

/// The analytic parameters of the Terzaghi case (column height 10 m).
fn terzaghi_params(case: &Case) -> monofrac::analytic::terzaghi::TerzaghiParams {
    let r = &case.rock;
    let perm = r.permeability.as_ref().unwrap().tensor()[0];
    monofrac::analytic::terzaghi::TerzaghiParams {
        h: 10.0,
        load: case.loads.top_traction_compressive.unwrap(),
        biot_alpha: r.biot_coefficient.unwrap(),
        biot_modulus: r.biot_modulus.unwrap(),
        k_over_mu: perm / case.fluid.viscosity,
        drained_bulk: r.youngs_modulus / (3.0 * (1.0 - 2.0 * r.poisson_ratio)),
        shear: r.youngs_modulus / (2.0 * (1.0 + r.poisson_ratio)),
    }
}

/// Oscillation measure of a pressure profile: sign changes of the increment p_{i+1} − p_i along
/// the column (increments below 1e-9 p0 count as zero), and the overshoot max p / p0 − 1.
fn oscillation(profile: &[(f64, f64)], p0: f64) -> (usize, f64) {
    let mut changes = 0;
    let mut last = 0.0f64;
    for w in profile.windows(2) {
        let d = w[1].1 - w[0].1;
        if d.abs() <= 1e-9 * p0 {
            continue;
        }
        if last != 0.0 && d.signum() != last.signum() {
            changes += 1;
        }
        last = d;
    }
    let pmax = profile.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    (changes, pmax / p0 - 1.0)
}

/// The first step of Terzaghi in the undrained limit (Δt/T_c = 1e-5 with the shipped k, and
/// 1e-9 with k lowered to 1e-19 m²): Taylor–Hood gives the undrained pressure
/// p0 = α M σ / K_vu in the column with no spurious oscillation — a monotone profile (no sign
/// change of the increment along the column) and no overshoot above p0.
#[test]
fn terzaghi_first_step_is_undrained_without_oscillation() {
    for k in ["1e-15", "1e-19"] {
        let case = load("cases/terzaghi.toml", &[&format!("rock.permeability={k}")]);
        let p = terzaghi_params(&case);
        let tc = 100.0 / p.consolidation_coefficient();
        let dt = case.time.dt_initial.unwrap();
        assert!(dt / tc <= 1e-4, "dt/T_c = {:.2e}", dt / tc);
        let mut sim = Simulation::new(Model::new(case).expect("model"));
        sim.try_step(dt).expect("first step converges");
        let prof = column_profile(&sim);
        let p0 = p.initial_pressure();
        let (changes, over) = oscillation(&prof, p0);
        println!(
            "k = {k}: dt/T_c = {:.1e}, sign changes {changes}, overshoot {over:.2e}",
            dt / tc
        );
        assert_eq!(
            changes, 0,
            "pressure increment changes sign along the column: {prof:?}"
        );
        assert!(
            over <= 1e-9,
            "overshoot {over:.3e} above the undrained pressure"
        );
        // below the drained boundary layer the pressure is the undrained one: the layer is
        // √(c_v Δt) ≤ 3 cm thick; one backward-Euler step spreads the drop over a few nodes
        // (about a factor 10 per 0.1 m element), so 1 m below the top it is below 1e-4 p0
        let interior = prof.iter().filter(|q| q.0 < 9.0);
        for &(y, pv) in interior {
            assert!(
                (pv - p0).abs() <= 1e-4 * p0,
                "k = {k}: p({y}) = {pv:.6e}, undrained {p0:.6e}"
            );
        }
    }
}

/// Terzaghi and Mandel with the shipped cases (40- and 192-cell meshes, ~2 s together):
/// the norms of `monofrac verify` within the 0.5 % target, and the mass balance closed.
/// The errors (0.35 % and 0.44 % at worst) come from backward Euler at 5 % step growth
/// (halving the growth halves them; refining the mesh does not change them), so the test
/// runs exactly what the verification command runs.
#[test]
fn terzaghi_and_mandel_match_the_series_solutions() {
    let out = std::env::temp_dir().join(format!("monofrac_poro_{}", std::process::id()));
    for name in ["terzaghi", "mandel"] {
        let v = monofrac::verify_poro::verify_poro(&root().join("cases"), name, &out, &[])
            .unwrap_or_else(|e| panic!("{name}: {}", e.1));
        println!("{name}: {:?}", v.max_errors);
        for (i, e) in v.max_errors.iter().enumerate() {
            assert!(
                *e <= monofrac::verify_poro::TARGET,
                "{name}: norm {i} = {:.3} %",
                100.0 * e
            );
        }
        assert!(
            v.mass_balance_error <= 1e-8,
            "{name}: {:.2e}",
            v.mass_balance_error
        );
        if name == "mandel" {
            // Mandel–Cryer: the centre pressure rises above its undrained value
            let peak = v
                .rows
                .iter()
                .map(|r| r.point_pressure[0])
                .fold(f64::MIN, f64::max);
            assert!(
                peak > 1.02 * v.p0_pa,
                "no Mandel–Cryer rise: peak {peak:.4e}"
            );
        }
        // the probes the issue names are history columns
        let (head, _) =
            monofrac::output::history::read_history(&out.join(name).join("history.csv")).unwrap();
        let want = if name == "terzaghi" {
            ["p_base", "uy_top"]
        } else {
            ["p_center", "uy_top"]
        };
        for w in want {
            assert!(head.iter().any(|h| h == w), "{name}: no column {w}");
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// A hydraulic fracture in undrained poroelastic rock is the elastic one with the undrained
/// moduli: with k = 0 the matrix content α ε_v + p_m/M_b cannot change, so p_m = −α M_b ε_v and
/// the total stress is that of an elastic solid with λ_u = λ + α² M_b (K_u = K + α² M_b, the
/// same shear modulus). The toughness KGD scene (`cases/kgd_toughness.toml`, h = 0.15 m on the
/// path) with α = 0.61 and M_b = 20 GPa (ν_u = 0.370, E'_u = 1.19 E') must then meet the K vertex
/// of E'_u and of the toughness its cohesive law carries, K = √(G_c E'_u) with G_c = K_Ic²/E'
/// (the law derives G_c from the drained E'), to the verification targets of the elastic case:
/// 1 % in length and inlet opening, 3 % in net pressure, at t = 1…5 s. Measured: 0.92, 0.92,
/// 2.66 % (the drained elastic case on this mesh: 0.57, 0.57, 1.07 %; the matrix differs from
/// the equivalent elastic rock by 0.3–1.6 % here, 0.4–0.65 % on the h = 0.05 m path, likely the
/// P1 pore pressure near the tip; not isolated). Against the drained vertex the length is 5.0–5.8 % long, so a
/// coupling that left the crack drained fails the test.
#[test]
fn undrained_matrix_kgd_is_the_k_vertex_of_the_undrained_moduli() {
    let sets = [
        "rock.permeability=0",
        "rock.biot_coefficient=0.61",
        "rock.biot_modulus=20e9",
    ];
    let c = common::case("kgd_toughness", &sets);
    let (r, out) = common::run_quiet("kgd_toughness", &sets, "undrained-kgd");
    assert!(r.summary.mass_balance_error <= 1e-8);
    use monofrac::constitutive::elastic::plane_modulus;
    let (e, nu) = (c.rock.youngs_modulus, c.rock.poisson_ratio);
    // G and ν_u of K_u = K + α² M_b (the conversion the Mandel solution uses; k/μ plays no part)
    let biot = monofrac::analytic::mandel::biot_to_mandel(
        e,
        nu,
        c.rock.biot_coefficient.unwrap(),
        c.rock.biot_modulus.unwrap(),
        0.0,
    );
    let (nu_u, e_u) = (biot.nu_u, 2.0 * biot.shear * (1.0 + biot.nu_u));
    let k_ic = c.cohesive.fracture_toughness.unwrap();
    let g_c = k_ic * k_ic / plane_modulus(e, nu);
    let k_eff = (g_c * plane_modulus(e_u, nu_u)).sqrt();
    let undrained = monofrac::analytic::kgd::KgdParams::from_material(
        e_u,
        nu_u,
        k_eff,
        c.fluid.viscosity,
        c.injection.as_ref().unwrap().rate,
    );
    let drained = monofrac::analytic::kgd::KgdParams::from_material(
        e,
        nu,
        k_ic,
        c.fluid.viscosity,
        c.injection.as_ref().unwrap().rate,
    );
    let (head, cols) = monofrac::output::history::read_history(&out.join("history.csv")).unwrap();
    let col = |name: &str| &cols[head.iter().position(|h| h == name).unwrap()];
    let (time, len, w0, p0) = (
        col("time_s"),
        col("equivalent_length_m"),
        col("inlet_aperture_m"),
        col("net_pressure_pa"),
    );
    for t in [1.0, 2.0, 3.0, 4.0, 5.0] {
        let i = time
            .iter()
            .position(|&x| (x - t).abs() < 1e-9)
            .expect("output time");
        let err = |v: f64, r: f64| (v / r - 1.0).abs();
        let (el, ew, ep) = (
            err(len[i], undrained.k_vertex_half_length(t)),
            err(w0[i], undrained.k_vertex_inlet_opening(t)),
            err(p0[i], undrained.k_vertex_net_pressure(t)),
        );
        println!(
            "t = {t}: {:.2} / {:.2} / {:.2} %, drained vertex length {:.2} %",
            100.0 * el,
            100.0 * ew,
            100.0 * ep,
            100.0 * err(len[i], drained.k_vertex_half_length(t))
        );
        assert!(
            el <= 0.01 && ew <= 0.01 && ep <= 0.03,
            "t = {t}: {el:.4} {ew:.4} {ep:.4}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

fn setup_error(case: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match Case::load(&root().join(case), &sets) {
        Err(e) => e.to_string(),
        Ok(c) => match Model::new(c) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{case} {sets:?}: accepted"),
        },
    }
}

/// Bad poroelastic input: one line naming the key.
#[test]
fn bad_poroelastic_input_names_the_key() {
    let cases = [
        (vec!["rock.porosity=1.2"], "rock.porosity"),
        (vec!["rock.porosity=0"], "rock.porosity"),
        (
            vec!["rock.porosity=0.3", "rock.biot_coefficient=0.2"],
            "rock.biot_coefficient",
        ),
        (vec!["rock.biot_coefficient=1.5"], "rock.biot_coefficient"),
        (vec!["rock.permeability=-1e-15"], "rock.permeability"),
        (
            vec!["rock.permeability=[1e-15, 1e-15, 2e-15]"],
            "rock.permeability",
        ),
        (vec!["rock.biot_modulus=0"], "rock.biot_modulus"),
        (vec!["bc.3.group=nowhere"], "bc[3].group"),
        (vec!["mesh.element_order=1"], "element_order"),
        (vec!["probes.0.point=[5, 50]"], "probes[0]"),
        (vec!["probes.0.field=pressure"], "probes[0].field"),
        (vec!["loads.top_group=lid"], "loads.top_group"),
        (
            vec!["solver.front_freeze_iterations=0"],
            "solver.front_freeze_iterations",
        ),
    ];
    for (sets, key) in cases {
        let msg = setup_error("cases/terzaghi.toml", &sets);
        println!("{sets:?}: {msg}");
        assert!(
            msg.contains(key),
            "{sets:?}: message does not name {key}: {msg}"
        );
        assert!(
            msg.contains("terzaghi"),
            "{sets:?}: message does not name the file: {msg}"
        );
        assert!(!msg.contains('\n'), "{sets:?}: not one line: {msg}");
    }
}

/// A KGD scene with an impermeable matrix keeps no p_m unknowns; switching the permeability on
/// adds exactly one p_m per corner node of the unsplit mesh.
#[test]
fn matrix_pressure_only_where_the_scene_has_matrix_flow() {
    let m = Model::new(load("cases/kgd_toughness.toml", &[])).unwrap();
    assert_eq!(m.dofs.count(monofrac::dof::Field::Pm), 0);
    assert!(m.poro.is_none());
    let m = Model::new(load(
        "cases/kgd_toughness.toml",
        &["rock.permeability=1e-18", "rock.biot_modulus=1e10"],
    ))
    .unwrap();
    let corners: std::collections::BTreeSet<usize> = (0..m.mesh.num_cells())
        .flat_map(|t| m.mesh.cell(t)[..3].to_vec())
        .map(|n| m.mesh.base_of[n])
        .collect();
    assert_eq!(m.dofs.count(monofrac::dof::Field::Pm), corners.len());
    assert!(m.physics.terms.contains(&"biot_coupling"));
}

/// Coupled leak-off on the K-vertex scene with a permeable matrix (k = 1e-17 m², 1 s): fluid
/// moves from the fracture into the matrix through the wetted faces, the whole-model balance
/// (injected = Δ fracture + Δ matrix) closes to 1e-8, the matrix gains exactly what left the
/// fracture (no drained boundary here), and with the constant exchange law p_m follows p_f at
/// the injection point to within the exchange's share of the drop (λ = 100 k/(μ h): ~1 % of the
/// net pressure; 5 % allowed).
/// Carter leak-off works beside the poroelastic matrix too (the leaked fluid leaves the model).
#[test]
fn coupled_and_carter_leakoff_with_a_poroelastic_matrix() {
    let base = [
        "rock.permeability=1e-17",
        "rock.biot_modulus=1e10",
        "rock.biot_coefficient=0.8",
        "time.end=1",
        "time.output_times=[1]",
        "verify.times=[1]",
    ];
    let mut sets: Vec<&str> = base.to_vec();
    sets.extend(["leakoff.model=coupled", "leakoff.exchange_law=constant"]);
    let mut sim = Simulation::new(Model::new(load("cases/kgd_toughness.toml", &sets)).unwrap());
    sim.advance_to(1.0, &mut |_, _| {}).expect("coupled run");
    let mb = sim.mass_balance_error();
    let dm = sim.matrix_volume();
    println!(
        "coupled: injected {:.4e}, leaked {:.4e}, matrix {dm:.4e}, balance {mb:.2e}",
        sim.injected, sim.leaked_coupled
    );
    assert!(mb <= 1e-8, "mass balance {mb:.3e}");
    assert!(
        sim.leaked_coupled > 0.05 * sim.injected,
        "little leak-off: {:.3e}",
        sim.leaked_coupled
    );
    assert!(
        (dm - sim.leaked_coupled).abs() <= 1e-8 * sim.injected,
        "matrix gained {dm:.6e}, fracture lost {:.6e}",
        sim.leaked_coupled
    );
    let m = &sim.model;
    let ip = m.clusters.first().unwrap();
    let pf = sim.x[ip.var];
    let base_node = m.mesh.interfaces.pnode_base[ip.pnode];
    let pm = sim.x[m.pm_var_of_node[base_node]];
    assert!(
        (pf - pm).abs() <= 0.05 * pf.abs(),
        "p_f = {pf:.4e}, p_m = {pm:.4e} at the injection point"
    );
    // Carter beside the matrix
    let mut sets: Vec<&str> = base.to_vec();
    sets.extend(["leakoff.model=carter", "leakoff.carter_coefficient=1e-6"]);
    let mut sim = Simulation::new(Model::new(load("cases/kgd_toughness.toml", &sets)).unwrap());
    sim.advance_to(1.0, &mut |_, _| {}).expect("carter run");
    assert!(sim.leaked > 0.0);
    assert!(
        sim.mass_balance_error() <= 1e-8,
        "{:.3e}",
        sim.mass_balance_error()
    );
}

/// Without the storage stabilization the first undrained step of Terzaghi overshoots below the
/// drained top (Δt < h²/(6 c_v)): the measure above detects it, so the stabilization test is not
/// vacuous.
#[test]
fn terzaghi_first_step_oscillates_without_stabilization() {
    let case = load(
        "cases/terzaghi.toml",
        &["solver.pressure_stabilization=false"],
    );
    let p0 = terzaghi_params(&case).initial_pressure();
    let dt = case.time.dt_initial.unwrap();
    let mut sim = Simulation::new(Model::new(case).expect("model"));
    sim.try_step(dt).expect("first step converges");
    let (changes, over) = oscillation(&column_profile(&sim), p0);
    println!("unstabilized: sign changes {changes}, overshoot {over:.2e}");
    assert!(changes > 0 && over > 1e-4);
}

/// A prescribed inflow through the base of the Terzaghi column (drained top, no load) with
/// gravity: the balance counts the fluid entering
/// through the flux boundary and leaving through the drained one, and closes to 1e-8.
#[test]
fn flux_boundary_and_gravity_close_the_balance() {
    let case = load(
        "cases/terzaghi.toml",
        &[
            "loads.top_traction_compressive=0",
            "bc.0.inflow=1e-7",
            "pore_pressure.gravity=[0, -9.81]",
            "pore_pressure.datum=[0, 10]",
            "time.end=2000",
            "time.output_times=[2000]",
            "verify.times=[2000]",
        ],
    );
    let mut sim = Simulation::new(Model::new(case).unwrap());
    // hydrostatic start: no flow, zero residual in the p_m rows
    let p_base0 = sim.x[sim.model.pm_var_of_node[0]];
    sim.advance_to(2000.0, &mut |_, _| {}).unwrap();
    let mb = sim.mass_balance_error();
    println!(
        "inflow: boundary {:.4e}, matrix {:.4e}, balance {mb:.2e}, p at node 0 {p_base0:.4e}",
        sim.boundary_inflow,
        sim.matrix_volume()
    );
    assert!(mb <= 1e-8, "{mb:.3e}");
    assert!(sim.matrix_volume() > 0.0);
}

/// `[[regions]]` overrides the rock's keys in one physical surface; a name the mesh lacks is an
/// error naming the key.
#[test]
fn region_materials_override_the_rock() {
    let path = root().join("cases/terzaghi.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let with = format!(
        "{text}\n[[regions]]\nname = \"rock\"\npermeability = [4e-16, 1e-16]\nbiot_modulus = 5e9\n"
    );
    let m = Model::new(Case::from_str_with(&path, &with, &[]).unwrap()).unwrap();
    let pm = m.poro_materials[0];
    let want = [4e-13, 1e-13, 0.0];
    for (got, w) in pm.mobility.iter().zip(want) {
        assert!((got - w).abs() <= 1e-12 * 4e-13, "{:?}", pm.mobility);
    }
    assert_eq!(pm.biot_modulus, 5e9);
    assert_eq!(pm.alpha, 0.6);
    let bad = with.replace("name = \"rock\"", "name = \"shale\"");
    let e = Model::new(Case::from_str_with(&path, &bad, &[]).unwrap())
        .err()
        .expect("unknown region rejected")
        .to_string();
    assert!(e.contains("regions[0].name") && e.contains("shale"), "{e}");
}

/// Strong Carter leak-off (C_L = 1e-5 m/s^½) from the closed, unconfined notch of the K-vertex
/// scene: before the opening limiter the first step could not converge (the demand exceeds the
/// pumped volume). Now it runs; the balance closes; the leaked volume never exceeds the Carter
/// volume of the committed wetting times (χ ≤ 1: exact bound), and most of it has been paid
/// (the rest is owed by the nodes of the process zone that are not open yet; 1/2 is a loose
/// sanity bound, measured 0.91).
#[test]
fn strong_carter_leakoff_starts_from_a_closed_notch() {
    let case = load(
        "cases/kgd_toughness.toml",
        &[
            "leakoff.model=carter",
            "leakoff.carter_coefficient=1e-5",
            "time.end=2",
            "time.output_times=[2]",
            "verify.times=[2]",
        ],
    );
    let mut sim = Simulation::new(Model::new(case).unwrap());
    sim.advance_to(2.0, &mut |_, _| {})
        .expect("strong Carter run");
    let ideal = sim.carter_volume_unlimited();
    println!("leaked {:.4e}, Carter by t0 {ideal:.4e}", sim.leaked);
    assert!(sim.mass_balance_error() <= 1e-8);
    assert!(sim.leaked <= ideal * (1.0 + 1e-12));
    assert!(sim.leaked >= 0.5 * ideal);
}

/// A boundary pore pressure other than the initial one (0.2 MPa on the top of the Terzaghi
/// column, initially at 0): it loads the solid through the Biot coupling (the column swells
/// against the settlement of the load alone), the fluid balance counts what enters through it,
/// and after one consolidation time the base pressure is the load's 0.042 MPa (p/p0 = 0.108 at
/// T = 1) plus most of the 0.2 MPa boundary rise (measured 0.220 MPa; the diffusion of the
/// boundary value to the base at T = 1 is 1 − 0.108 = 89 %, so the test asks for > 0.1 MPa more).
#[test]
fn prescribed_boundary_pressure_loads_the_solid_and_closes_the_balance() {
    let run = |sets: &[&str]| {
        let mut sim = Simulation::new(Model::new(load("cases/terzaghi.toml", sets)).unwrap());
        let t = sim.model.case.time.end;
        sim.advance_to(t, &mut |_, _| {}).unwrap();
        let m = &sim.model;
        let base = m.probes.iter().find(|p| p.name == "p_base").unwrap();
        let top = m.probes.iter().find(|p| p.name == "uy_top").unwrap();
        (
            monofrac::probes::value(m, &sim.x, base),
            monofrac::probes::value(m, &sim.x, top),
            sim.mass_balance_error(),
        )
    };
    let (p_load, u_load, _) = run(&[]);
    let (p_bc, u_bc, mb) = run(&["bc.3.drained=false", "bc.3.p_m=2e5"]);
    println!("load only: p_base {p_load:.4e} uy {u_load:.4e}; with p_m = 0.2 MPa: {p_bc:.4e} {u_bc:.4e}, balance {mb:.1e}");
    assert!(mb <= 1e-8, "{mb:.3e}");
    assert!(u_bc > u_load, "no swelling from the boundary pressure");
    assert!(
        p_bc > p_load + 0.1e6,
        "boundary pressure did not diffuse in: {p_bc:.4e}"
    );
}

/// Coupled leak-off when the pressure diffusion layer beside the faces is thinner than the
/// elements (k = 1e-18 m², μ = 1e-6 Pa·s, M_b = 1e8 Pa: c = 1.0e-4 m²/s, ℓ_d = √(π c t) = 4 cm
/// at 5 s against 15 cm elements on the path), on the K-vertex scene. The reference is the
/// default law (`exchange_law = "boundary_layer"`) on a 3.75 cm path (measured 0.235 of the
/// injected fluid, 0.235 on a 2 cm path too; the constant law comes down to 0.252 there,
/// `scripts/exchange-ladder`). On the 15 cm
/// path the layer law must be within 20 %: it is exact to first order in the layer's share of
/// the node's patch, which reaches ~0.6 at the end of this run, and the ladder measures −16 %
/// there. Its error must also be under a quarter of the constant law's, which fills the patch
/// of every wetted node at once (measured +130 %).
#[test]
fn coupled_leakoff_of_an_unresolved_layer_hardly_depends_on_the_mesh() {
    let run = |mesh: &str, law: &str| {
        let file = format!("mesh.file=../meshes/{mesh}");
        let law = format!("leakoff.exchange_law={law}");
        let sets = [
            "rock.permeability=1e-18",
            "rock.biot_coefficient=0.7",
            "rock.biot_modulus=1e8",
            "leakoff.model=coupled",
            &file,
            &law,
        ];
        let mut sim = Simulation::new(Model::new(load("cases/kgd_toughness.toml", &sets)).unwrap());
        sim.advance_to(5.0, &mut |_, _| {}).expect("coupled run");
        assert!(sim.mass_balance_error() <= 1e-8);
        sim.leaked_coupled / sim.injected
    };
    let fine = run("kgd_half_lp6_h00375.msh", "boundary_layer");
    let coarse = run("kgd_half_h015.msh", "boundary_layer");
    let constant = run("kgd_half_h015.msh", "constant");
    println!("leaked fraction: layer law {coarse:.4} (15 cm), {fine:.4} (3.75 cm); constant {constant:.4} (15 cm)");
    assert!(
        (coarse / fine - 1.0).abs() < 0.2,
        "layer law: {coarse:.4} on 15 cm against {fine:.4} on 3.75 cm"
    );
    assert!(
        (coarse - fine).abs() < 0.25 * (constant - fine).abs(),
        "on 15 cm the layer law leaks {coarse:.4}, the constant law {constant:.4}; resolved {fine:.4}"
    );
}

/// RMS over the matrix-pressure unknowns of `a − b`, over the RMS of `x − x0` (the norm of
/// `Simulation::time_error`).
fn pm_relative(sim: &Simulation, a: &[f64], b: &[f64], x: &[f64]) -> f64 {
    let d = &sim.model.dofs;
    let (mut e, mut s) = (0.0, 0.0);
    for m in 0..d.n_mnodes {
        let v = d.pm_var(m);
        if d.var_dof[v] == usize::MAX {
            continue;
        }
        e += (a[v] - b[v]).powi(2);
        s += (x[v] - sim.model.x0[v]).powi(2);
    }
    (e / s).sqrt()
}

/// The time-error estimate (predictor distance × dt/(dt + dt_prev)) against the local error
/// of one backward-Euler step on Terzaghi, measured from the same state against 32 steps of a
/// 32nd of its size. Tolerance 25 %: the estimate takes x'' from the previous step and the
/// actual error from this one (dt/t = 0.05 here, so x'' ∝ t^(-3/2) changes by ~8 % between
/// them), and the 32 small steps keep 1/32 of the big step's error.
#[test]
fn time_error_estimate_matches_the_local_error_of_one_step() {
    let case = load("cases/terzaghi.toml", &[]);
    let mut sim = Simulation::new(Model::new(case).expect("model"));
    sim.try_step(0.13).expect("undrained first step");
    let dt = 2.5;
    for _ in 0..20 {
        sim.try_step(dt).expect("step");
    }
    let start = sim.state();
    let rep = sim.try_step(dt).expect("big step");
    let estimate = rep.time_error.expect("estimate after two steps")[2];
    let big = sim.x.clone();
    sim.restore(start).expect("restore");
    for _ in 0..32 {
        sim.try_step(dt / 32.0).expect("small step");
    }
    let actual = pm_relative(&sim, &big, &sim.x, &sim.x);
    println!(
        "t = {:.2} s: estimate {estimate:.4e}, actual {actual:.4e}",
        sim.t
    );
    assert!(
        (0.75..=1.33).contains(&(estimate / actual)),
        "estimate {estimate:.4e} against the local error {actual:.4e}"
    );
}

/// `time.error_tolerance` sets the step: on Terzaghi with the growth and the largest step
/// left free (growth 2, dt_max = the whole run) the steps the control limits keep their
/// estimate below twice the tolerance, and tightening the tolerance 10× multiplies the steps
/// by √10 ≈ 3.2 (backward Euler: local error ∝ dt², so dt ∝ tol^½); accepted 2.5–4.
#[test]
fn the_time_error_tolerance_sets_the_step() {
    let mut steps = Vec::new();
    for tol in [1e-3, 1e-4] {
        let case = load(
            "cases/terzaghi.toml",
            &[
                "time.growth=2",
                "time.dt_max=13000",
                &format!("time.error_tolerance={tol}"),
            ],
        );
        let mut sim = Simulation::new(Model::new(case).expect("model"));
        let mut worst: f64 = 0.0;
        sim.advance_to(13000.0, &mut |s, rep| {
            if s.counters.steps > 2 {
                worst = worst.max(rep.time_error.map_or(0.0, |e| e[2]));
            }
        })
        .expect("run completes");
        println!(
            "tol {tol:.0e}: {} steps, {} limited by the error, worst estimate {worst:.3e}",
            sim.counters.steps, sim.counters.error_limited_steps
        );
        assert!(worst <= 2.0 * tol, "estimate {worst:.3e} at tol {tol:.0e}");
        assert!(
            sim.counters.error_limited_steps * 2 > sim.counters.steps,
            "the tolerance limited only {} of {} steps",
            sim.counters.error_limited_steps,
            sim.counters.steps
        );
        steps.push(sim.counters.steps as f64);
    }
    let ratio = steps[1] / steps[0];
    assert!(
        (2.5..=4.0).contains(&ratio),
        "steps ×{ratio:.2} for tol / 10"
    );
}
