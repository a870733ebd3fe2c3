//! Fields → unknowns.
//!
//! Every scalar the model carries is a *variable*: `u_x, u_y` of each mesh node
//! (`2·node + comp`), then the fracture pressure of each pressure node (`2·n_nodes + k`), then
//! the matrix pore pressure of each matrix-pressure node (`2·n_nodes + n_pnodes + m`; the corner
//! nodes of the unsplit mesh: p_m is continuous across interfaces, linear on quadratic
//! triangles), then the wellbore's unknowns (the rate of each cluster, then the wellbore
//! pressure) when its split is solved for. Each variable is either a free unknown (an index into the Newton vector) or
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
    /// Rate of a perforation cluster (m²/s; 1 per cluster of a wellbore with a solved split).
    Qc,
    /// Wellbore pressure (1 per wellbore with a solved split).
    Pw,
}

impl Field {
    pub fn name(self) -> &'static str {
        match self {
            Field::U => "u",
            Field::Pf => "p_f",
            Field::Pm => "p_m",
            Field::Qc => "q_c",
            Field::Pw => "p_w",
        }
    }
}

/// Field of variable `v` in the layout `[u (2 per node) | p_f | p_m | Q_c (n_c) | p_w]`.
fn field_of(v: usize, n_nodes: usize, n_pnodes: usize, n_mnodes: usize, n_wvars: usize) -> Field {
    let first_w = 2 * n_nodes + n_pnodes + n_mnodes;
    if v < 2 * n_nodes {
        Field::U
    } else if v < 2 * n_nodes + n_pnodes {
        Field::Pf
    } else if v < first_w {
        Field::Pm
    } else if v + 1 < first_w + n_wvars {
        Field::Qc
    } else {
        Field::Pw
    }
}

/// Numbering of the unknowns.
#[derive(Clone, Debug)]
pub struct DofMap {
    pub n_nodes: usize,
    pub n_pnodes: usize,
    pub n_mnodes: usize,
    /// Wellbore variables: the cluster rates and the wellbore pressure (0 without).
    pub n_wvars: usize,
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
        n_wvars: usize,
        fixed: &[bool],
        ties: &[Vec<usize>],
    ) -> DofMap {
        let nv = 2 * n_nodes + n_pnodes + n_mnodes + n_wvars;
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
            let field = field_of(v, n_nodes, n_pnodes, n_mnodes, n_wvars);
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
            n_wvars,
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
        field_of(v, self.n_nodes, self.n_pnodes, self.n_mnodes, self.n_wvars)
    }

    /// First wellbore variable (the rate of cluster c1); the wellbore pressure is the last.
    #[inline]
    pub fn well_first(&self) -> usize {
        2 * self.n_nodes + self.n_pnodes + self.n_mnodes
    }

    /// Number of unknowns of each field.
    pub fn count(&self, f: Field) -> usize {
        self.dof_field.iter().filter(|&&g| g == f).count()
    }
}
