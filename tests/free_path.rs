//! Fracturable regions (interfaces on every internal edge of a zone): the KGD scene on a free
//! path (`cases/kgd_free.toml`).

use std::path::Path;

use monofrac::case::Case;
use monofrac::model::Model;
use monofrac::solve::Simulation;
use monofrac::terms::{fd_jacobian_error, Ctx};

fn free_case(sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Case::load(
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/kgd_free.toml")),
        &sets,
    )
    .unwrap()
}

/// Every term's Jacobian against central differences on the initial state of the free-path
/// scene (in-situ stress on interfaces in every direction, the notch opened by 10 µm, the
/// active ring around it), with a small perturbation so no point sits exactly on a kink.
#[test]
fn free_path_terms_match_finite_differences_at_the_start() {
    let sim = Simulation::new(Model::new(free_case(&[])).unwrap());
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
