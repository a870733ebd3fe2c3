//! Several perforation clusters on one wellbore (issue #6): the split of the pump rate (equal,
//! or solved from a common wellbore pressure with perforation friction), the stress shadow that
//! suppresses the middle fracture, the trend of the paper's cluster-spacing study and the
//! viscosity dependence of the leak-off into the poroelastic matrix, on the coarse version of
//! `cases/multicluster.toml` (meshes/multicluster_coarse.msh: h = 2 m on the paths, 40 m long)
//! over the first 20 s.
//!
//! On this mesh the process zone spans 1.1 elements and the breakdown of each cluster is a
//! knife edge: which cluster breaks down first, and whether a squeezed middle cluster breaks
//! down at all within 20 s, follows the mesh's round-off asymmetry and the step sequence. With
//! the poroelastic matrix such a lag is frozen in instead of closing (with or without leak-off;
//! with leak-off a waiting cluster also leaks its notch pressure into the matrix). The tests
//! assert what does not hang on that edge.

mod common;

use std::path::{Path, PathBuf};

use monofrac::run::{run_case, RunOptions, RunResult};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run(name: &str, extra: &[&str]) -> (RunResult, PathBuf) {
    let out = std::env::temp_dir().join(format!("monofrac-mc-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut sets: Vec<String> = [
        "mesh.file=../meshes/multicluster_coarse.msh",
        "time.end=20",
        "time.output_times=[10.0, 20.0]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    sets.extend(extra.iter().map(|s| s.to_string()));
    let opts = RunOptions {
        quiet: true,
        no_fields: true,
        ..Default::default()
    };
    let r = run_case(&root().join("cases/multicluster.toml"), &sets, &out, &opts)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    (r, out)
}

/// Columns of history.csv by name.
fn history(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (head, rows)
}

fn lengths(r: &RunResult) -> Vec<f64> {
    r.summary
        .final_metrics
        .clusters
        .iter()
        .map(|c| c.length_m)
        .collect()
}

/// The paper's split: every cluster gets a third of the pump rate, at every step; the outer
/// fractures stay mirror images of each other (the mesh is symmetric about x = 0 up to the
/// mesher's round-off: equal to one element, both wings) and the middle one, in the stress
/// shadow of both, opens wider at the wellbore. Its length is not asserted: under an equal
/// split it changes little with the shadow and its sign depends on the mesh (docs/study.md).
/// Mass balance to 1e-8 (issue #6, item 2); the unused [perforation] is reported. The outer
/// fractures are mirror images up to the breakdown lag of this mesh (module note): with the
/// poroelastic matrix c3 breaks down ~3 s after c1 and stays two elements per wing behind
/// (32 against 24 m at 20 s, with or without leak-off; an impermeable matrix kept them within
/// one element), so two elements per wing are allowed.
#[test]
fn equal_split_gives_every_cluster_a_third() {
    let (r, dir) = run("equal", &["wellbore.split=equal"]);
    let l = lengths(&r);
    assert_eq!(l.len(), 3);
    let h = 2.0; // element size on the paths (m); two per wing is 4 h of the whole length
    assert!((l[0] - l[2]).abs() <= 4.0 * h + 1e-9, "outer lengths {l:?}");
    let c = &r.summary.final_metrics.clusters;
    assert!(c[1].inlet_aperture_m > c[0].inlet_aperture_m, "{c:?}");
    assert!(r.summary.mass_balance_error < 1e-8);
    assert!(
        r.summary
            .warnings
            .iter()
            .any(|w| w.contains("[perforation] is not used")),
        "{:?}",
        r.summary.warnings
    );
    let (head, rows) = history(&dir);
    let col = |n: &str| {
        head.iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    for row in rows.iter().skip(1) {
        for k in ["rate_m3s_c1", "rate_m3s_c2", "rate_m3s_c3"] {
            assert!(
                (row[col(k)] - 0.1 / 3.0).abs() < 1e-12,
                "{k}: {}",
                row[col(k)]
            );
        }
    }
    // the history's per-cluster lengths are those of the summary
    let last = rows.last().unwrap();
    assert!((last[col("length_m_c2")] - l[1]).abs() < 1e-9);
}

/// A common wellbore pressure, solved with the fractures: the cluster rates sum to the pump rate
/// at every step, each cluster's perforation drop closes p_w − p_f = ρ Q_3D²/(2 C_d² n² A²),
/// and limited entry (8 perforations of 1 cm: Δp ≈ 2 MPa at a third of the rate) evens the
/// clusters out compared with frictionless perforations, where the first fracture to break
/// down takes most of the fluid. Evenness is the coefficient of variation of the lengths (on
/// this mesh, at 10 m spacing, the squeezed middle one does not break down within 20 s with
/// either perforation, so max − min is the longest length in both: measured [28, 0, 28] m
/// against [40, 0, 0] m).
#[test]
fn friction_split_sums_the_pump_rate_and_limited_entry_evens_the_clusters() {
    // frictionless: 1000 perforations of 5 cm drop 1e-7 of the limited-entry Δp
    let (free, dir_free) = run(
        "frictionless",
        &["perforation.count=1000", "perforation.diameter=0.05"],
    );
    let (le, dir) = run("limited", &[]);
    for (r, d) in [(&free, &dir_free), (&le, &dir)] {
        assert!(r.summary.mass_balance_error < 1e-8);
        let (head, rows) = history(d);
        let col = |n: &str| {
            head.iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("{n}"))
        };
        for row in rows.iter().skip(1) {
            let q: f64 = ["rate_m3s_c1", "rate_m3s_c2", "rate_m3s_c3"]
                .iter()
                .map(|k| row[col(k)])
                .sum();
            // the wellbore row converges with the p_f rows: to the solver tolerance of Q_ref
            assert!((q - 0.1).abs() < 1e-6 * 0.1, "sum of rates {q}");
        }
    }
    // the perforation drop at the last state
    let (head, rows) = history(&dir);
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let last = rows.last().unwrap();
    let area = std::f64::consts::PI * 0.01f64.powi(2) / 4.0;
    for c in 1..=3 {
        let q = last[col(&format!("rate_m3s_c{c}"))];
        let dp = 1000.0 * q * q.abs() / (2.0 * 0.8f64.powi(2) * 64.0 * area * area);
        let pf = last[col(&format!("net_pressure_pa_c{c}"))] + 10e6;
        let pw = last[col("wellbore_pressure_pa")];
        assert!(
            (pw - pf - dp).abs() < 1e-4 * dp.max(1e5),
            "cluster c{c}: p_w − p_f = {} against Δp = {dp}",
            pw - pf
        );
    }
    let spread = |r: &RunResult| {
        let l = lengths(r);
        let n = l.len() as f64;
        let mean = l.iter().sum::<f64>() / n;
        (l.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt() / mean
    };
    assert!(
        spread(&le) < spread(&free),
        "limited entry {:?} against frictionless {:?}",
        lengths(&le),
        lengths(&free)
    );
}

/// The paper's cluster-spacing study (Table 3), with the shipped wellbore (common pressure, 8
/// perforations of 1 cm per cluster): the closer the clusters, the more the middle fracture is
/// starved by its neighbours' stress shadows. On the coarse mesh over 20 s the lengths are
/// multiples of 4 m (two wings of 2 m elements), so a share moves in steps of 0.05–0.07 at
/// the ~56 m total of 20 m spacing. Asserted: at 5 and 10 m the middle share is below the
/// 20 m share by at least one such step (0.05), and below an even third. Measured (effective
/// stress on the dry interfaces): lengths 32/16/32, 28/12/28, 20/16/20 m, shares 0.200, 0.176,
/// 0.286 at 5, 10, 20 m (with the total-stress law before it 0.16, 0, 0.29). The order of 5 and
/// 10 m hangs on the breakdown edge (module note). At 5 m the scene is bistable: the middle
/// share is 16–20 % or 43–47 %, and which one a run takes flips with the mesh (suppressed here,
/// leading on the default 1 m mesh) and between equivalent descriptions of the rock (on 0.5 m
/// the scene leads and its undrained variant is suppressed), and on the 0.5 m mesh the 10 m
/// point leads as well (docs/study.md "Cluster spacing"); this asserts the coarse scene's
/// state, the paper's, not a converged one. (With K_Ic = 10.6 MPa·m^½, a process zone of 1.1 m,
/// the 0.5 m mesh gives the paper's suppression at 5, 10 and 20 m: 16.5, 17.8, 21.4 %.)
#[test]
fn the_middle_fracture_is_suppressed_at_close_spacing() {
    let share = |s: &str| {
        let (r, _) = run(
            &format!("spacing-{s}"),
            &[&format!("wellbore.cluster_spacing={s}")],
        );
        let l = lengths(&r);
        l[1] / l.iter().sum::<f64>()
    };
    let shares: Vec<f64> = ["5", "10", "20"].iter().map(|s| share(s)).collect();
    assert!(
        shares[0].max(shares[1]) < shares[2] - 0.05 && shares[2] < 1.0 / 3.0,
        "middle shares at 5, 10, 20 m: {shares:?}"
    );
}

/// Leak-off into the poroelastic matrix depends on the fluid (the paper's viscosity study):
/// the exchange is driven by the mobility k/μ, and through a diffusion layer the leak-off of a
/// face goes as √(k/μ) Δp, so a hundredfold viscosity leaks about a tenth as much. Asserted:
/// under a fifth (the net pressure of the viscous fluid is higher and its fractures differ), with
/// the matrix gaining exactly what left the fractures (no drained boundary in the scene) and the
/// whole balance closed to 1e-8.
#[test]
fn viscous_fluid_leaks_less_into_the_matrix() {
    let leak = |mu: &str| {
        let (r, _) = run(&format!("mu-{mu}"), &[&format!("fluid.viscosity={mu}")]);
        let s = &r.summary;
        assert!(s.mass_balance_error < 1e-8, "{}", s.mass_balance_error);
        assert!(
            (s.matrix_volume_m3 - s.coupled_leakoff_m3).abs() <= 1e-8 * s.injected_volume_m3,
            "matrix gained {}, fractures lost {}",
            s.matrix_volume_m3,
            s.coupled_leakoff_m3
        );
        s.coupled_leakoff_m3 / s.injected_volume_m3
    };
    let (thin, thick) = (leak("0.001"), leak("0.1"));
    assert!(thin > 0.0, "no leak-off at 1 mPa·s");
    assert!(
        thick < 0.2 * thin,
        "leaked fraction {thin:.4} at 1 mPa·s, {thick:.4} at 100 mPa·s"
    );
}

/// The paper's injection-rate study: the fracture network grows with the pump rate. (The
/// paper's other claim, a maximum aperture growing with the rate, holds from 3 to 9 m³/min at
/// the default resolution but not at 12, where the stronger perforation friction spreads the
/// fluid over all three fractures: docs/study.md. It is not asserted.)
#[test]
fn the_network_grows_with_the_pump_rate() {
    let net = |q: &str| {
        let (r, _) = run(&format!("rate-{q}"), &[&format!("wellbore.total_rate={q}")]);
        r.summary.network.network_length_m
    };
    let (lo, hi) = (net("0.1"), net("0.2"));
    assert!(hi > lo, "network {lo} m at 6 m³/min, {hi} m at 12 m³/min");
}

/// Free paths (cases/multicluster_free.toml on its coarse mesh, h = 2 m, the first 6 s, with the
/// equal split so that every cluster is fed; poroelastic matrix with coupled leak-off and the
/// pore pressure on the dry interfaces' faces): every cluster's fracture breaks beyond its 2 m
/// notch into the fracturable zone (its broken tip at least half an element past the notch;
/// measured half-lengths 4.03, 3.07, 4.03 m with the default cubic law, 4.04, 2.82, 4.01 m with
/// `fracture.hydraulic_aperture = "floor"`, the same elements broken: the middle one lies inside
/// its element; with the law on the total traction the middle one had not left its notch after
/// 6 s), the outer fractures mirror each other (within one element: the mesh is not exactly
/// symmetric), the mass balance closes. The run itself checks that the unused notch lines inside
/// the zone stay dry until the fluid reaches them: assembled from the start they would leave their
/// pressures floating (a singular first step).
#[test]
fn free_paths_from_three_clusters_break_out_of_their_notches() {
    let r = run_free(
        "free",
        &[
            "time.end=6",
            "time.output_times=[6.0]",
            "wellbore.split=equal",
        ],
    );
    let c = &r.summary.final_metrics.clusters;
    let half: Vec<f64> = c.iter().map(|c| c.half_length_m).collect();
    assert!(
        half.iter().all(|&x| x >= 3.0),
        "half-lengths {half:?} (notches 2 m, h = 2 m)"
    );
    assert!(
        (half[0] - half[2]).abs() <= 2.0,
        "outer half-lengths {half:?}"
    );
    assert!(r.summary.mass_balance_error < 1e-8);
}

/// `cases/multicluster_free.toml` on its coarse mesh (h = 2 m) with the overrides `extra`, in a
/// folder of its own (`tag`), removed afterwards.
fn run_free(tag: &str, extra: &[&str]) -> RunResult {
    let mut sets = vec!["mesh.file=../meshes/multicluster_free_coarse.msh"];
    sets.extend_from_slice(extra);
    let (r, out) = common::run_quiet("multicluster_free", &sets, tag);
    let _ = std::fs::remove_dir_all(&out);
    r
}

/// The paper's stress-difference trend on free paths (docs/study.md "Free-path studies"):
/// `cases/multicluster_free.toml` on its coarse mesh (h = 2 m), 30 s, on-demand insertion, at
/// S_Hmax − S_hmin = 2 MPa and at the baseline's 7 MPa. At low anisotropy the stress shadows of
/// the neighbours turn the fractures away from S_Hmax; at 7 MPa the in-situ stress holds them to
/// it. Measured: the clusters' chords are 26°, 23.5° and 31.6° from S_Hmax at 2 MPa, 5.8°, 0°
/// (the middle one has not left its notch) and 5.8° at 7 MPa. Asserted: the mean deflection
/// at 2 MPa exceeds the one at 7 MPa by more than 12°, twice the direction a 2 m element
/// resolves over a 20 m fracture (atan(2/20) ≈ 6°); the two runs go in parallel.
#[test]
fn free_paths_deflect_more_at_low_stress_difference() {
    let deflection = |shmax: &str| {
        let r = run_free(
            &format!("defl-{shmax}"),
            &[
                "mesh.insertion=\"on_demand\"",
                &format!("stress.shmax_compressive={shmax}"),
                "time.end=30",
                "time.output_times=[30.0]",
            ],
        );
        let d: Vec<f64> = r
            .summary
            .final_metrics
            .clusters
            .iter()
            .map(|c| c.deflection_deg)
            .collect();
        (d.iter().sum::<f64>() / d.len() as f64, d)
    };
    let ((low, dl), (base, db)) = std::thread::scope(|s| {
        let a = s.spawn(|| deflection("12e6"));
        let b = s.spawn(|| deflection("17e6"));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(
        low - base > 12.0,
        "deflections {dl:?} at 2 MPa, {db:?} at 7 MPa (degrees from S_Hmax)"
    );
}

/// The paper's rate and viscosity trends on free paths (docs/study.md "Free-path studies"):
/// `cases/multicluster_free.toml` on its coarse mesh (h = 2 m), 30 s, on-demand insertion, four
/// runs two at a time: 3 and 9 m³/min at 1 mPa·s, and 1 and 100 mPa·s at the baseline's
/// 6 m³/min. Measured (2026-12-24): max aperture 3.13 → 6.05 mm and network 26.4 → 74.8 m from
/// 3 to 9 m³/min; leaked 7.8 → 0.27 % of the pumped volume from 1 to 100 mPa·s.
/// Asserted, from the scalings of a plane-strain fracture at a fixed time: tripling the rate
/// multiplies the opening by 3^(1/3) = 1.44 (toughness-dominated) to 3^(1/2) = 1.73 (viscosity-
/// or leak-off-dominated) and the length by 3^(1/2) = 1.73 to 3; the asserted ratios, 1.3 for the
/// max aperture and 1.45 for the network, take off the quantization of one 2 m element per
/// wing of a ~25 m network (8 % each end) from the smallest. Leak-off through the matrix's
/// diffusion layer goes as √(k/μ) Δp: a hundredfold viscosity leaks about a tenth; asserted a
/// fifth (as on the lines, `viscous_fluid_leaks_less_into_the_matrix`). Balance to 1e-8 in all.
#[test]
fn free_paths_follow_the_rate_and_viscosity_trends() {
    let go = |sets: [&str; 2]| {
        let tag = sets[1].replace(['.', '='], "-");
        let r = run_free(
            &format!("trend-{tag}"),
            &[
                "mesh.insertion=\"on_demand\"",
                "time.end=30",
                "time.output_times=[30.0]",
                sets[0],
                sets[1],
            ],
        );
        let s = &r.summary;
        assert!(
            s.mass_balance_error < 1e-8,
            "{tag}: {}",
            s.mass_balance_error
        );
        (
            s.final_metrics.max_aperture_m,
            s.network.network_length_m,
            s.coupled_leakoff_m3 / s.injected_volume_m3,
        )
    };
    let base = "fluid.viscosity=0.001";
    let ((lo, hi), (thin, thick)) = std::thread::scope(|s| {
        let a = s.spawn(|| go([base, "wellbore.total_rate=0.05"]));
        let b = s.spawn(|| go([base, "wellbore.total_rate=0.15"]));
        let rate = (a.join().unwrap(), b.join().unwrap());
        let c = s.spawn(|| go(["wellbore.total_rate=0.1", base]));
        let d = s.spawn(|| go(["wellbore.total_rate=0.1", "fluid.viscosity=0.1"]));
        (rate, (c.join().unwrap(), d.join().unwrap()))
    });
    assert!(
        hi.0 > 1.3 * lo.0,
        "max aperture {:.3} mm at 3 m³/min, {:.3} mm at 9",
        lo.0 * 1e3,
        hi.0 * 1e3
    );
    assert!(
        hi.1 > 1.45 * lo.1,
        "network {:.1} m at 3 m³/min, {:.1} m at 9",
        lo.1,
        hi.1
    );
    assert!(thin.2 > 0.0, "no leak-off at 1 mPa·s");
    assert!(
        thick.2 < 0.2 * thin.2,
        "leaked fraction {:.4} at 1 mPa·s, {:.4} at 100 mPa·s",
        thin.2,
        thick.2
    );
}

/// The model of the coarse free-path scene and the shortest chain of interface elements from
/// the right cluster's injection node to the middle one's (ordered from the right cluster).
fn middle_to_right_path() -> (monofrac::model::Model, Vec<usize>) {
    let case = common::case(
        "multicluster_free",
        &["mesh.file=\"../meshes/multicluster_free_coarse.msh\""],
    );
    let model = monofrac::model::Model::new(case).unwrap();
    let (a, b) = (model.clusters[1].pnode, model.clusters[2].pnode);
    let (dist, prev) = monofrac::model::network_distances(&model.padj, &model.geo, &[a], |_| true);
    assert!(dist[b].is_finite());
    let mut v = b;
    let mut path = Vec::new();
    while v != a {
        let u = prev[v];
        let &(_, e) = model.padj[v].iter().find(|&&(w, _)| w == u).unwrap();
        path.push(e);
        v = u;
    }
    (model, path)
}

/// Metrics of coalesced fractures (docs/study.md: at 5 m spacing on free paths the middle and
/// the right fracture join): each cluster's length is its part of the merged network, the
/// elements nearest to it along the network, so the clusters' lengths add up to the broken
/// network instead of crediting the merged part to every cluster it reaches. No solve: on the
/// coarse free-path mesh (every edge of the zone an interface) a broken path is laid along the
/// shortest chain of interfaces from the middle cluster to the right one, on top of the
/// notches. Counted whole per cluster, the middle and the right one would each get all of it.
#[test]
fn coalesced_fractures_share_their_network_length() {
    let (model, path) = middle_to_right_path();
    let mut h = model.hist0.clone();
    for &e in &path {
        for k in 0..model.geo.elems[e].npt {
            h.damage[e][k] = 1.0;
            h.ratio[e][k] = 1.0;
        }
    }
    let m = monofrac::metrics::fracture_metrics(&model, &model.x0, &h);
    let share = model.share();
    let lengths: Vec<f64> = m.clusters.iter().map(|c| c.length_m * share).collect();
    let sum: f64 = lengths.iter().sum();
    assert!(
        (sum - m.network_length_m).abs() <= 1e-9 * m.network_length_m,
        "cluster lengths (modelled) {lengths:?} sum to {sum}, network {} m",
        m.network_length_m
    );
    let path_length: f64 = path.iter().map(|&e| model.geo.elems[e].length).sum();
    // the path is split between its two ends: each keeps at least a quarter of it (with the
    // per-cluster reach counted whole the two were credited 15.5 m each of a 17.5 m network)
    assert!(
        lengths[1] > 0.25 * path_length && lengths[2] > 0.25 * path_length,
        "the joining path ({path_length} m) split as {lengths:?}"
    );
}

/// A cluster's fluid volume is counted over the elements its length is: a stub laid from the
/// middle cluster towards the right one, stopping two elements short of it, is the middle
/// cluster's alone, volume and length (before, the volume went to the cluster nearest over all
/// edges, so the stub's end was the right cluster's fluid while its length was the middle's).
#[test]
fn a_clusters_volume_is_counted_over_its_own_network() {
    let (model, path) = middle_to_right_path();
    let mut h = model.hist0.clone();
    let mut x = model.x0.clone();
    // `path` runs from the right cluster to the middle one; the stub leaves out the two
    // elements at the right one
    assert!(path.len() >= 6, "path of {} elements", path.len());
    let stub = &path[2..];
    let w = 1e-3;
    for &e in stub {
        let g = &model.geo.elems[e];
        for k in 0..g.npt {
            h.damage[e][k] = 1.0;
            h.ratio[e][k] = 1.0;
            x[2 * g.plus[k]] += g.n[k][0] * w;
            x[2 * g.plus[k] + 1] += g.n[k][1] * w;
        }
        h.wet[e] = true;
    }
    let m = monofrac::metrics::fracture_metrics(&model, &x, &h);
    let share = model.share();
    let volumes: Vec<f64> = m.clusters.iter().map(|c| c.volume_m2 * share).collect();
    let lengths: Vec<f64> = m.clusters.iter().map(|c| c.length_m * share).collect();
    let total = m.fracture_volume_model;
    assert!(total > 0.0);
    let sum: f64 = volumes.iter().sum();
    assert!(
        (sum - total).abs() <= 1e-12 * total,
        "cluster volumes {volumes:?} sum to {sum}, fractures hold {total}"
    );
    // the other clusters keep their dry notches: no fluid, and the length they had before
    let m0 = monofrac::metrics::fracture_metrics(&model, &model.x0, &model.hist0);
    let notches: Vec<f64> = m0.clusters.iter().map(|c| c.length_m * share).collect();
    assert!(
        volumes[0] == 0.0 && volumes[2] == 0.0,
        "the stub's fluid is the middle cluster's: volumes {volumes:?}"
    );
    assert!(
        lengths[0] == notches[0] && lengths[2] == notches[2] && lengths[1] > notches[1],
        "the stub's length is the middle cluster's: lengths {lengths:?}, notches {notches:?}"
    );
}
