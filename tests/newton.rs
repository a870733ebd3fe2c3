//! Newton converges quadratically where the problem is smooth: the pressurised notch of the KGD
//! case under a confining stress, before breakdown (no point changes branch, the wet set is
//! fixed), is a smooth nonlinear problem (cubic-law conductance, storage, elasticity). With the
//! consistent Jacobian the observed order log r_{k+1} / log r_k must be about 2 once r_k is small;
//! a wrong Jacobian block drops it to 1.

use std::path::Path;

use monofrac::case::Case;
use monofrac::model::Model;
use monofrac::solve::Simulation;

/// The shipped toughness case with overrides.
fn toughness_case(sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Case::load(
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/cases/kgd_toughness.toml"
        )),
        &sets,
    )
    .unwrap()
}

#[test]
fn newton_is_quadratic_on_a_smooth_step() {
    let case = toughness_case(&[
        "stress.shmin_compressive=5e6",
        "stress.shmax_compressive=5e6",
    ]);
    let model = Model::new(case).unwrap();
    let mut sim = Simulation::new(model);
    // leave the start-up (the notch leaving the closed state), then one smooth inflation step
    sim.advance_to(2.5e-4, &mut |_, _| {}).unwrap();
    let rep = sim.try_step(1.25e-4).unwrap();
    let r: Vec<f64> = rep
        .residual_history
        .iter()
        .map(|v| v[0].max(v[1]))
        .collect();
    let mut checked = 0;
    for w in r.windows(2) {
        // asymptotic range: below 1e-2 and the next iterate above round-off
        if w[0] < 1e-2 && w[1] > 1e-14 {
            let order = w[1].ln() / w[0].ln();
            assert!(order > 1.8, "order {order:.2} in residual history {r:?}");
            checked += 1;
        }
    }
    assert!(
        checked >= 2,
        "too few iterates in the asymptotic range: {r:?}"
    );
}

/// The front-load-jump warning appears when the closure stress makes the estimated toughness
/// error exceed 1 % and not without confinement.
#[test]
fn confining_stress_error_is_warned_about() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/kgd_toughness.toml"
    ));
    let warned = |sets: &[String]| {
        let m = Model::new(Case::load(path, sets).unwrap()).unwrap();
        m.warnings
            .iter()
            .any(|w| w.contains("pressure jump at the front"))
    };
    assert!(!warned(&[]));
    assert!(warned(&[
        "stress.shmin_compressive=5e6".into(),
        "stress.shmax_compressive=5e6".into()
    ]));
}

/// A fast injection (100× the shipped rate) drives the front several elements per step, where
/// the secant tangent Newton falls back on while points switch branch is often not a descent
/// direction. Newton then repeats the iteration with the consistent tangent instead of failing
/// the step. Measured to t = 0.05 s (first step 2.5e-4 s): 138 steps and 26 rejected (every one
/// "line search found no descent") before, 80 steps and 2 rejected after (docs/stability.md);
/// the bound 5 leaves room for round-off-level changes of the path while failing clearly if the
/// retry is lost.
#[test]
fn secant_without_descent_is_retried_with_the_consistent_tangent() {
    let case = toughness_case(&[
        "injection.rate=1e-1",
        "time.end=0.05",
        "time.output_times=[0.05]",
        "verify.times=[0.05]",
    ]);
    let mut sim = Simulation::new(Model::new(case).unwrap());
    sim.advance_to(0.05, &mut |_, _| {}).unwrap();
    let c = &sim.counters;
    assert!(c.secant_retries > 0, "the retry path was not exercised");
    assert!(
        c.rejected_steps <= 5,
        "{} steps rejected in {} ({} without descent)",
        c.rejected_steps,
        c.steps,
        c.cuts_no_descent
    );
}

/// `solver.reuse_factorization`: GCR on the current Jacobian, preconditioned with the LU of
/// an earlier one, replaces most factorizations without changing the Newton iterates beyond
/// the Krylov tolerance (1e-10 relative): the same steps, the same Newton iteration count to
/// within 1 + 2 % (a step whose residual ends next to the Newton tolerance can take one
/// iteration more or less), the same fracture to 1e-8 (the Newton tolerance is 1e-8 on the
/// scaled residual; the differences are the round-off of two convergent solves of one system).
/// With one Krylov iteration allowed most solves fall back to a factorization, which must give
/// the same answer again.
#[test]
fn a_reused_factorization_gives_the_same_iterates_with_fewer_factorizations() {
    let run = |mode: &str, max_krylov: &str| {
        let case = toughness_case(&[
            &format!("solver.reuse_factorization=\"{mode}\""),
            &format!("solver.reuse_max_krylov={max_krylov}"),
            "time.end=0.02",
            "time.output_times=[0.02]",
            "verify.times=[0.02]",
        ]);
        let mut sim = Simulation::new(Model::new(case).unwrap());
        sim.advance_to(0.02, &mut |_, _| {}).unwrap();
        sim
    };
    let never = run("never", "20");
    assert_eq!(never.counters.krylov_solves, 0);
    assert_eq!(
        never.counters.factorizations + never.counters.reused_factorizations,
        never.counters.newton_iterations
    );
    let xmax = never.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (mode, k) in [("step", "20"), ("run", "20"), ("step", "1")] {
        let s = run(mode, k);
        let c = &s.counters;
        assert_eq!(
            (c.steps, c.rejected_steps),
            (never.counters.steps, never.counters.rejected_steps),
            "{mode}/{k}: steps and cuts"
        );
        // a step that ends at the tolerance can take one iteration more or less
        let dn = c
            .newton_iterations
            .abs_diff(never.counters.newton_iterations);
        assert!(
            dn <= 1 + never.counters.newton_iterations / 50,
            "{mode}/{k}: {} Newton iterations against {}",
            c.newton_iterations,
            never.counters.newton_iterations
        );
        assert!(c.krylov_solves > 0, "{mode}/{k}: GCR never used");
        assert_eq!(
            c.factorizations + c.reused_factorizations + c.krylov_solves - c.krylov_fallbacks,
            c.newton_iterations,
            "{mode}/{k}: every iteration either factorizes or solves by GCR"
        );
        if k == "1" {
            assert!(
                c.krylov_fallbacks > 0,
                "a single GCR iteration never fell short"
            );
        } else {
            assert!(
                2 * c.factorizations < never.counters.factorizations,
                "{mode}: {} factorizations against {}",
                c.factorizations,
                never.counters.factorizations
            );
        }
        let dmax =
            s.x.iter()
                .zip(&never.x)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(
            dmax <= 1e-8 * xmax,
            "{mode}/{k}: max |Δx| {dmax:e} of {xmax:e}"
        );
    }
}

/// `solver.secant_after_cut = false` (keep the consistent tangent after a cut step unless the
/// loading pattern changed; docs/stability.md) on the shipped M case, to 8 s: the same crack
/// to a tenth of the 1 % target (measured: the same to 5 digits) in fewer Newton iterations
/// than the default (measured: 409 against 442), so the key does act.
#[test]
fn keeping_the_consistent_tangent_after_a_cut_gives_the_same_crack() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let run = |flag: &str| {
        let out = std::env::temp_dir().join(format!("monofrac-sac-{}-{flag}", std::process::id()));
        let sets: Vec<String> = [
            format!("solver.secant_after_cut={flag}"),
            "time.end=8".into(),
            "time.output_times=[8.0]".into(),
            "verify.times=[8.0]".into(),
        ]
        .to_vec();
        let opts = monofrac::run::RunOptions {
            quiet: true,
            no_fields: true,
            ..Default::default()
        };
        let r = monofrac::run::run_case(
            &root.join("cases/kgd_viscosity_short.toml"),
            &sets,
            &out,
            &opts,
        )
        .unwrap_or_else(|e| panic!("{flag}: {e}"));
        let _ = std::fs::remove_dir_all(&out);
        r.summary
    };
    let (secant, consistent) = (run("true"), run("false"));
    let (a, b) = (&secant.final_metrics, &consistent.final_metrics);
    for (name, x, y) in [
        ("tip length", a.tip_length_m, b.tip_length_m),
        ("inlet aperture", a.inlet_aperture_m, b.inlet_aperture_m),
        ("net pressure", a.net_pressure_pa, b.net_pressure_pa),
    ] {
        assert!(
            (x - y).abs() <= 1e-3 * x.abs(),
            "{name}: {x} with the secant after a cut, {y} without"
        );
    }
    assert!(
        consistent.counters.newton_iterations < secant.counters.newton_iterations,
        "{} Newton iterations without the secant after a cut, {} with",
        consistent.counters.newton_iterations,
        secant.counters.newton_iterations
    );
}
