//! Fields → unknowns.
//!
//! Every scalar the model carries is a *variable*: `u_x, u_y` of each mesh node
//! (`2·node + comp`), then the fracture pressure of each pressure node (`2·n_nodes + k`), then
//! the matrix pore pressure of each matrix-pressure node (`2·n_nodes + n_pnodes + m`; the corner
//! nodes of the unsplit mesh: p_m is continuous across interfaces, linear on quadratic
//! triangles). Each variable is either a free unknown (an index into the Newton vector) or
//! fixed (Dirichlet). Several variables may share one unknown (a rigid plate's `u_y`).

/// Marker of a fixed variable in [`DofMap::var_dof`].
pub const FIXED: usize = usize::MAX;

/// The fields a scene may carry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Field {
    /// Displacement (2 per bulk node).
    U,
    /// Fracture fluid pressure (1 per pressure node).
    Pf,
    /// Matrix pore pressure (1 per corner node of the unsplit mesh).
    Pm,
}

impl Field {
    pub fn name(self) -> &'static str {
        match self {
            Field::U => "u",
            Field::Pf => "p_f",
            Field::Pm => "p_m",
        }
    }
}

/// Field of variable `v` in the layout `[u (2 per node) | p_f | p_m]`.
fn field_of(v: usize, n_nodes: usize, n_pnodes: usize) -> Field {
    if v < 2 * n_nodes {
        Field::U
    } else if v < 2 * n_nodes + n_pnodes {
        Field::Pf
    } else {
        Field::Pm
    }
}

/// Numbering of the unknowns.
#[derive(Clone, Debug)]
pub struct DofMap {
    pub n_nodes: usize,
    pub n_pnodes: usize,
    pub n_mnodes: usize,
    /// Unknown of each variable, or [`FIXED`].
    pub var_dof: Vec<usize>,
    /// Field of each unknown.
    pub dof_field: Vec<Field>,
}

impl DofMap {
    /// Numbers the variables: `fixed[v]` marks Dirichlet variables; `ties` lists groups of
    /// variables that share one unknown.
    pub fn new(
        n_nodes: usize,
        n_pnodes: usize,
        n_mnodes: usize,
        fixed: &[bool],
        ties: &[Vec<usize>],
    ) -> DofMap {
        let nv = 2 * n_nodes + n_pnodes + n_mnodes;
        let mut var_dof = vec![FIXED; nv];
        let mut tie_of = vec![usize::MAX; nv];
        for (i, t) in ties.iter().enumerate() {
            for &v in t {
                tie_of[v] = i;
            }
        }
        let mut tie_dof = vec![FIXED; ties.len()];
        let mut dof_field = Vec::new();
        for v in 0..nv {
            if fixed[v] {
                continue;
            }
            let field = field_of(v, n_nodes, n_pnodes);
            if tie_of[v] != usize::MAX {
                let t = tie_of[v];
                if tie_dof[t] == FIXED {
                    tie_dof[t] = dof_field.len();
                    dof_field.push(field);
                }
                var_dof[v] = tie_dof[t];
            } else {
                var_dof[v] = dof_field.len();
                dof_field.push(field);
            }
        }
        DofMap {
            n_nodes,
            n_pnodes,
            n_mnodes,
            var_dof,
            dof_field,
        }
    }

    pub fn n_vars(&self) -> usize {
        self.var_dof.len()
    }

    pub fn n_dofs(&self) -> usize {
        self.dof_field.len()
    }

    #[inline]
    pub fn u_var(&self, node: usize, comp: usize) -> usize {
        2 * node + comp
    }

    #[inline]
    pub fn pf_var(&self, k: usize) -> usize {
        2 * self.n_nodes + k
    }

    #[inline]
    pub fn pm_var(&self, m: usize) -> usize {
        2 * self.n_nodes + self.n_pnodes + m
    }

    /// Field of variable `v`.
    pub fn var_field(&self, v: usize) -> Field {
        field_of(v, self.n_nodes, self.n_pnodes)
    }

    /// Number of unknowns of each field.
    pub fn count(&self, f: Field) -> usize {
        self.dof_field.iter().filter(|&&g| g == f).count()
    }
}
