//! The "physics" expansion: a scene's keys → the fields and terms it needs, and nothing else
//! (DESIGN.md §1; the MOOSE "action" idea). A KGD scene with an impermeable rock carries
//! (u, p_f); a scene without fracture paths carries u only.

use super::{Case, LeakoffModel};
use crate::dof::Field;

/// Fields and terms of a scene.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Physics {
    pub fields: Vec<Field>,
    pub terms: Vec<&'static str>,
}

/// Expands the case into its fields and terms.
pub fn expand(case: &Case) -> Physics {
    let mut fields = vec![Field::U];
    let mut terms = vec!["stress_divergence"];
    if case.bc.iter().any(|b| b.traction.is_some()) {
        terms.push("boundary_traction");
    }
    let fractures =
        !case.mesh.fracture_paths.is_empty() || !case.mesh.fracturable_regions.is_empty();
    if fractures {
        terms.push("cohesive");
    }
    if fractures && case.pumped() {
        fields.push(Field::Pf);
        terms.extend([
            "fracture_pressure",
            "fracture_storage",
            "fracture_flow",
            "dry_pressure",
        ]);
        // a wellbore whose rates are unknowns feeds its clusters through the wellbore term
        let wellbore_unknowns = case
            .wellbore
            .as_ref()
            .is_some_and(|w| w.split == super::Split::Friction);
        terms.push(if wellbore_unknowns {
            "wellbore"
        } else {
            "injection"
        });
        if case.leakoff.model == LeakoffModel::Carter {
            terms.push("carter_leakoff");
        }
    }
    if case.rock.permeability.is_some() {
        fields.push(Field::Pm);
        terms.extend(["biot_coupling", "matrix_storage", "darcy_flow"]);
        if case.bc.iter().any(|b| b.inflow.is_some()) {
            terms.push("matrix_inflow");
        }
        if fractures && case.pumped() && case.leakoff.model == LeakoffModel::Coupled {
            terms.push("coupled_leakoff");
        }
    }
    if case.loads.top_traction_compressive.is_some() && !terms.contains(&"boundary_traction") {
        terms.push("boundary_traction");
    }
    if case.loads.plate_force.is_some() {
        terms.push("plate_force");
    }
    Physics { fields, terms }
}
