//! The pore pressure on the faces of dry interfaces (`cohesive.effective_stress`, default true
//! in scenes with matrix flow): the cohesive law acts on the effective traction T + p_m n.
//!
//! The check is an exact identity of superposition. With a uniform pore pressure p_0 on every
//! dry face, the fluid pressure p_f on the wet ones and the in-situ closure S, subtracting p_0
//! everywhere (faces and an isotropic p_0 from the stress, which loads nothing) leaves the
//! total-stress problem with closure S − p_0 and fluid pressure p_f − p_0. So the fracture of
//! the effective-stress scene (S, p_0) grows exactly as the total-stress one with closure
//! S − p_0, at the same net pressure p_f − S. The pore pressure stays p_0 if the solid does not
//! drive it: with α = 1e-3 the undrained change is α M ε_v ≈ 300 Pa (ε_v ~ p_net/E ≈ 3e-5)
//! and its load on the solid α² M ε_v ≈ 0.3 Pa, 1e-6 of the net pressure; with Newton's
//! relative tolerance the identity must hold to 1e-4 (measured 3e-6). The total-stress law
//! with closure S is measurably different (the closure stress enters through the front jump of
//! the face load and the cohesive onset).

use std::path::PathBuf;

use monofrac::case::Case;
use monofrac::model::Model;
use monofrac::solve::Simulation;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

struct Outcome {
    half_length: f64,
    net_pressure: f64,
    opening: f64,
}

fn run(sets: &[&str]) -> Outcome {
    let mut all = vec![
        "rock.permeability=1e-18",
        "rock.biot_coefficient=1e-3",
        "rock.biot_modulus=1e10",
        "pore_pressure.initial=2e6",
        "leakoff.model=none",
        "time.end=3",
        "time.output_times=[3]",
        "verify.times=[3]",
    ];
    all.extend_from_slice(sets);
    let sets: Vec<String> = all.iter().map(|s| s.to_string()).collect();
    let case = Case::load(&root().join("cases/kgd_toughness.toml"), &sets).expect("case");
    let mut sim = Simulation::new(Model::new(case).expect("model"));
    sim.advance_to(3.0, &mut |_, _| {}).expect("run");
    assert!(sim.mass_balance_error() <= 1e-8);
    let m = &sim.model;
    let fm = monofrac::metrics::fracture_metrics(m, &sim.x, &sim.hist);
    Outcome {
        half_length: fm.half_length_m,
        net_pressure: fm.net_pressure_pa,
        opening: fm.inlet_aperture_m,
    }
}

#[test]
fn pore_pressure_on_dry_faces_lowers_the_closure_by_p0() {
    let eff = run(&["stress.shmin_compressive=3e6"]);
    let shifted = run(&[
        "stress.shmin_compressive=1e6",
        "cohesive.effective_stress=false",
    ]);
    let total = run(&[
        "stress.shmin_compressive=3e6",
        "cohesive.effective_stress=false",
    ]);
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    for (name, o) in [("effective", &eff), ("S − p0", &shifted), ("total", &total)] {
        println!(
            "{name}: half-length {:.5} m, opening {:.5e} m, net pressure {:.5e} Pa",
            o.half_length, o.opening, o.net_pressure
        );
    }
    // the identity, to the α² the solid feels of p_m and Newton's tolerance
    for (a, b, what) in [
        (eff.half_length, shifted.half_length, "half-length"),
        (eff.opening, shifted.opening, "opening"),
        (eff.net_pressure, shifted.net_pressure, "net pressure"),
    ] {
        assert!(
            rel(a, b) < 1e-4,
            "{what}: effective {a:.6e}, total with S − p0 {b:.6e}"
        );
    }
    // and the law on the total traction is not the same scene
    let d = rel(total.net_pressure, eff.net_pressure).max(rel(total.half_length, eff.half_length));
    assert!(d > 1e-2, "the total-stress law differs by only {d:.2e}");
}

/// A pore pressure above the closure plus the tensile strength would break the rock at t = 0:
/// a one-line error naming the key and the case file.
#[test]
fn pore_pressure_beyond_the_strength_is_an_error() {
    let sets: Vec<String> = [
        "rock.permeability=1e-18",
        "rock.biot_coefficient=0.7",
        "rock.biot_modulus=1e10",
        "stress.shmin_compressive=3e6",
        "pore_pressure.initial=4.5e6",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let case = Case::load(&root().join("cases/kgd_toughness.toml"), &sets).expect("case");
    let msg = match Model::new(case) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted"),
    };
    println!("{msg}");
    assert!(msg.contains("pore_pressure.initial") && msg.contains("kgd_toughness"));
    assert!(!msg.contains('\n'));
}
