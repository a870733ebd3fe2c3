//! Interfaces inserted on demand in fracturable regions (`mesh.insertion = "on_demand"`,
//! `src/insertion.rs`) against the same scene with every interface inserted from the start.

mod common;

use monofrac::case::Case;
use monofrac::dof::Field;
use monofrac::metrics::{fracture_metrics, FractureMetrics};
use monofrac::model::Model;
use monofrac::solve::Simulation;

fn free_case(sets: &[&str]) -> Case {
    common::case("kgd_free", sets)
}

/// With every edge of the zone tied (no rings, nothing at the threshold under the in-situ
/// stress) the displacement unknowns are exactly those of the mesh split along the notch alone:
/// the tied copies of a node share one unknown and a crack tip stays whole.
#[test]
fn tied_faces_leave_the_unknowns_of_the_unsplit_mesh() {
    let mesh = "mesh.file=\"../meshes/kgd_free_coarse.msh\"";
    let tied = Simulation::new(
        Model::new(free_case(&[
            mesh,
            "mesh.insertion=\"on_demand\"",
            "mesh.insertion_rings=0",
        ]))
        .unwrap(),
    );
    let line = Model::new(free_case(&[mesh, "mesh.fracturable_regions=[]"])).unwrap();
    let all = Model::new(free_case(&[mesh])).unwrap();
    let (nt, nl, na) = (
        tied.model.dofs.count(Field::U),
        line.dofs.count(Field::U),
        all.dofs.count(Field::U),
    );
    println!("u unknowns: tied zone {nt}, notch only {nl}, every edge inserted {na}");
    assert_eq!(nt, nl);
    assert!(
        na > nl + nl / 2,
        "the zone's copies add unknowns when inserted"
    );
    let inserted = tied.iface_on.iter().filter(|&&on| on).count();
    let lines = (0..tied.model.geo.elems.len())
        .filter(|&e| tied.model.mesh.interfaces.on_line(e))
        .count();
    assert_eq!(inserted, lines, "only the notch is inserted at t = 0");
}

fn run(sets: &[&str]) -> (FractureMetrics, usize, usize) {
    let mut all = vec![
        "mesh.file=\"../meshes/kgd_free_coarse.msh\"",
        "time.end=2.0",
        "time.output_times=[2.0]",
        "verify.times=[2.0]",
    ];
    all.extend_from_slice(sets);
    let mut sim = Simulation::new(Model::new(free_case(&all)).unwrap());
    sim.advance_to(2.0, &mut |_, _| {}).unwrap();
    assert!(sim.mass_balance_error() < 1e-8);
    let inserted = sim.iface_on.iter().filter(|&&on| on).count();
    (
        fracture_metrics(&sim.model, &sim.x, &sim.hist),
        sim.model.dofs.n_dofs(),
        inserted,
    )
}

/// The same answer with fewer unknowns: the free-path KGD on its coarse mesh (h = 0.3 m) to
/// t = 2 s, on demand and with every edge inserted. The same edges break (equal broken length,
/// failure counts and branches); the LEFM-equivalent length, the inlet opening and pressure
/// agree within 0.5 % / 0.5 % / 1 %. The tied edges lack the elastic compliance of intact
/// penalty interfaces (h/k per edge, 1e-3 of an element's at k = 1000 E'/h), a difference of
/// that order in the stiffness the crack sees; measured 0.008 %, 0.008 %, 0.02 %.
#[test]
fn on_demand_insertion_gives_the_answer_of_all_interfaces_with_fewer_unknowns() {
    let (od, n_od, ins) = run(&["mesh.insertion=\"on_demand\""]);
    let (all, n_all, ins_all) = run(&[]);
    let rel = |a: f64, b: f64| a / b - 1.0;
    let (el, ew, ep) = (
        rel(od.equivalent_length_m, all.equivalent_length_m),
        rel(od.inlet_aperture_m, all.inlet_aperture_m),
        rel(od.inlet_pressure_pa, all.inlet_pressure_pa),
    );
    println!(
        "on demand: {n_od} unknowns at the end, {ins} of {ins_all} interfaces; all: {n_all}; \
         l_eq {:+.4} %, w0 {:+.4} %, p0 {:+.4} %",
        100.0 * el,
        100.0 * ew,
        100.0 * ep
    );
    assert!(el.abs() < 5e-3 && ew.abs() < 5e-3 && ep.abs() < 1e-2);
    assert!(
        (od.network_length_m / all.network_length_m - 1.0).abs() < 1e-9,
        "broken length {} vs {}",
        od.network_length_m,
        all.network_length_m
    );
    assert_eq!(od.tensile_failures, all.tensile_failures);
    assert_eq!(od.shear_failures, all.shear_failures);
    assert_eq!(od.branch_count, all.branch_count);
    assert!(n_od < 3 * n_all / 4, "{n_od} unknowns against {n_all}");
    // on this coarse zone the band of two vertex rings along 2.7 m of crack is a third of it
    assert!(ins < ins_all / 2, "{ins} of {ins_all} inserted");
}
