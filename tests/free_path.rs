//! Fracturable regions (interfaces on every internal edge of a zone): the KGD scene on a free
//! path (`cases/kgd_free.toml`).

mod common;
use std::path::Path;

use monofrac::case::Case;
use monofrac::model::Model;
use monofrac::solve::Simulation;
use monofrac::terms::{fd_jacobian_error, Ctx};

fn free_case(sets: &[&str]) -> Case {
    common::case("kgd_free", sets)
}

/// Every term's Jacobian against central differences on the initial state of the free-path
/// scene (in-situ stress on interfaces in every direction, the notch opened by 10 µm, the
/// active ring around it), with a small perturbation so no point sits exactly on a kink.
#[test]
fn free_path_terms_match_finite_differences_at_the_start() {
    fd_check_at_start(&[]);
}

/// The same under a confining S_hmin (the stress-difference study's stresses): every zone edge
/// starts compressed and every pressure node at its own closure stress.
#[test]
fn confined_free_path_terms_match_finite_differences_at_the_start() {
    fd_check_at_start(&[
        "stress.shmin_compressive=10e6",
        "stress.shmax_compressive=12e6",
        "fluid.viscosity=1e-3",
    ]);
}

fn fd_check_at_start(sets: &[&str]) {
    let sim = Simulation::new(Model::new(free_case(sets)).unwrap());
    let m = &sim.model;
    let mut x = sim.x.clone();
    let mut seed = 99u64;
    let scales = m.var_scales();
    for (v, xv) in x.iter_mut().enumerate() {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let r = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
        *xv += 1e-4 * scales[v] * r;
    }
    // open the notch clear of the contact kink at zero opening
    for (e, g) in m.geo.elems.iter().enumerate() {
        if sim.hist.wet[e] {
            for k in 0..g.npt {
                let (p, q, n) = (g.plus[k], g.minus[k], g.n[k]);
                for a in 0..2 {
                    x[2 * p + a] = sim.x[2 * p + a] + 0.5e-5 * n[a];
                    x[2 * q + a] = sim.x[2 * q + a] - 0.5e-5 * n[a];
                }
            }
        }
    }
    let ctx = Ctx {
        x: &x,
        x_old: &sim.x,
        t: 1e-3,
        dt: 1e-3,
        hist: &sim.hist,
        wet: &sim.active,
        pnode_wet: &sim.pnode_active,
        t_wet: &sim.hist.t_wet,
        dry_scale: m.scales.q / m.scales.p,
        secant: false,
    };
    for term in &m.terms {
        let elems: Vec<usize> = (0..term.num_elements())
            .filter(|&e| term.is_active(e, &ctx))
            .collect();
        let err = fd_jacobian_error(term.as_ref(), &ctx, &elems, &scales);
        println!(
            "{:<20} {} elements, max FD error {err:.2e}",
            term.name(),
            elems.len()
        );
        assert!(err < 1e-6, "{}: FD error {err:.3e}", term.name());
    }
}

/// Verification (a) of issue #4 at coarse resolution: the toughness KGD on the unstructured
/// fracturable zone grows like the same fracture on a prescribed straight line. Zone and line
/// both h = 0.3 m (`meshes/kgd_free_coarse.msh`, `meshes/kgd_half_h03.msh`), σ_t = 0.5 MPa so
/// the process zone (l_cz = 1.57 m) spans 5 elements, to t = 2 s. Compared: the K-vertex
/// length measure (LEFM-equivalent half-length 4V/(π w0)) and the inlet opening, within the
/// issue's 2 % (measured: −1.5 % and +1.5 %); the path must stay straight on average
/// (tortuosity ≤ 1.05: a crack wandering off along the edges would exceed it).
#[test]
fn free_path_grows_like_the_prescribed_line() {
    let common = [
        "cohesive.tensile_strength=0.5e6",
        "time.end=2.0",
        "time.output_times=[2.0]",
        "verify.times=[2.0]",
    ];
    let run = |case: &str, mesh: &str| {
        let mut sets: Vec<String> = common.iter().map(|s| s.to_string()).collect();
        sets.push(format!("mesh.file=\"../meshes/{mesh}\""));
        if case == "kgd_toughness" {
            // the free case's stresses and law, on the line
            sets.extend(
                [
                    "stress.shmax_compressive=10e6",
                    "cohesive.shear_strength=20e6",
                    "cohesive.viscosity=1e-5",
                ]
                .map(String::from),
            );
        }
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("cases")
            .join(format!("{case}.toml"));
        let c = Case::load(&path, &sets).unwrap();
        let mut sim = Simulation::new(Model::new(c).unwrap());
        sim.advance_to(2.0, &mut |_, _| {}).unwrap();
        monofrac::metrics::fracture_metrics(&sim.model, &sim.x, &sim.hist)
    };
    let free = run("kgd_free", "kgd_free_coarse.msh");
    let line = run("kgd_toughness", "kgd_half_h03.msh");
    let el = free.equivalent_length_m / line.equivalent_length_m - 1.0;
    let ew = free.inlet_aperture_m / line.inlet_aperture_m - 1.0;
    println!(
        "free: l_eq {:.4} m, w0 {:.4e} m, chord {:.4} m, tortuosity {:.4}; line: l_eq {:.4} m, w0 {:.4e} m",
        free.equivalent_length_m,
        free.inlet_aperture_m,
        free.chord_length_m,
        free.tortuosity,
        line.equivalent_length_m,
        line.inlet_aperture_m
    );
    assert!(el.abs() <= 0.02, "length differs by {:.2} %", 100.0 * el);
    assert!(
        ew.abs() <= 0.02,
        "inlet opening differs by {:.2} %",
        100.0 * ew
    );
    assert!(
        free.tortuosity >= 1.0 - 1e-9 && free.tortuosity <= 1.05,
        "{}",
        free.tortuosity
    );
    assert_eq!(
        free.branch_count, 1,
        "one wing, no branch under this anisotropy"
    );
    assert_eq!(
        free.shear_failures, 0,
        "mode I: every broken element tensile"
    );
}
