//! Reference elements and quadrature.
//!
//! Bulk elements are triangles of order 1 (3 nodes) or 2 (6 nodes, Gmsh ordering: corners 0, 1, 2,
//! then the mid-side nodes of edges 0–1, 1–2, 2–0). Interface elements are lines of order 1
//! (2 nodes) or 2 (3 nodes: ends, then middle, as Gmsh's `Line3`). Shape functions are written in
//! barycentric/area coordinates `(ξ, η)` on the reference triangle `{ξ ≥ 0, η ≥ 0, ξ + η ≤ 1}` and
//! in `s ∈ [−1, 1]` on the reference line.

pub mod quadrature;

/// Shape functions and their reference derivatives of a triangle of `order` 1 or 2 at `(xi, eta)`.
///
/// `n[i]` is N_i, `dn[i] = [∂N_i/∂ξ, ∂N_i/∂η]`. Returns the number of nodes (3 or 6).
pub fn tri_shape(
    order: usize,
    xi: f64,
    eta: f64,
    n: &mut [f64; 6],
    dn: &mut [[f64; 2]; 6],
) -> usize {
    let l0 = 1.0 - xi - eta;
    let (l1, l2) = (xi, eta);
    if order == 1 {
        n[0] = l0;
        n[1] = l1;
        n[2] = l2;
        dn[0] = [-1.0, -1.0];
        dn[1] = [1.0, 0.0];
        dn[2] = [0.0, 1.0];
        return 3;
    }
    // Quadratic Lagrange: corners L(2L−1), mid-sides 4 L_a L_b.
    n[0] = l0 * (2.0 * l0 - 1.0);
    n[1] = l1 * (2.0 * l1 - 1.0);
    n[2] = l2 * (2.0 * l2 - 1.0);
    n[3] = 4.0 * l0 * l1;
    n[4] = 4.0 * l1 * l2;
    n[5] = 4.0 * l2 * l0;
    // dL0 = (−1, −1), dL1 = (1, 0), dL2 = (0, 1)
    let d0 = 4.0 * l0 - 1.0;
    dn[0] = [-d0, -d0];
    dn[1] = [4.0 * l1 - 1.0, 0.0];
    dn[2] = [0.0, 4.0 * l2 - 1.0];
    dn[3] = [4.0 * (l0 - l1), -4.0 * l1];
    dn[4] = [4.0 * l2, 4.0 * l1];
    dn[5] = [-4.0 * l2, 4.0 * (l0 - l2)];
    6
}

/// Shape functions of a line of `order` 1 or 2 at `s ∈ [−1, 1]` with their derivative d/ds.
/// Node order: end a (s = −1), end b (s = +1), then the middle (s = 0) for order 2.
pub fn line_shape(order: usize, s: f64) -> ([f64; 3], [f64; 3]) {
    if order == 1 {
        ([0.5 * (1.0 - s), 0.5 * (1.0 + s), 0.0], [-0.5, 0.5, 0.0])
    } else {
        (
            [0.5 * s * (s - 1.0), 0.5 * s * (s + 1.0), 1.0 - s * s],
            [s - 0.5, s + 0.5, -2.0 * s],
        )
    }
}

/// Lobatto (nodal) points of a line element of `order` 1 or 2, in the element's node order, with
/// their weights on `[−1, 1]`: the trapezoid rule (order 1) and Simpson's rule (order 2).
///
/// Interface laws are integrated at the nodes: this keeps the penalty-stiff cohesive response free
/// of the traction oscillations that Gauss integration produces (Schellekens & de Borst 1993) and
/// makes the fluid storage lumped (an M-matrix for the flow), while being exact for the linear (P1)
/// or quadratic (P2) polynomials that pressure and aperture are.
pub fn line_lobatto(order: usize) -> &'static [(f64, f64)] {
    const L1: [(f64, f64); 2] = [(-1.0, 1.0), (1.0, 1.0)];
    const L2: [(f64, f64); 3] = [(-1.0, 1.0 / 3.0), (1.0, 1.0 / 3.0), (0.0, 4.0 / 3.0)];
    if order == 1 {
        &L1
    } else {
        &L2
    }
}

/// Three-point Gauss rule on `[−1, 1]` (exact to degree 5): integrals over part of a line
/// element, where nodal points do not apply (the wet part of a fracture element).
pub const LINE_GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// Area of the triangle (a, b, c), positive when counter-clockwise.
pub fn signed_area(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))
}

/// Reference coordinates `(ξ, η)` of the nodes of a triangle, in Gmsh order: corners, then the
/// mid-sides 0–1, 1–2, 2–0 (order 1 uses the first three).
pub const TRI_REF_NODES: [[f64; 2]; 6] = [
    [0.0, 0.0],
    [1.0, 0.0],
    [0.0, 1.0],
    [0.5, 0.0],
    [0.5, 0.5],
    [0.0, 0.5],
];

/// Cartesian gradients of the shape functions of one triangle at a reference point.
///
/// Returns `det J` (twice the area for straight P1 triangles) and fills `grad[i] = ∇N_i`.
pub fn tri_gradients(
    order: usize,
    xy: &[[f64; 2]],
    xi: f64,
    eta: f64,
    n: &mut [f64; 6],
    grad: &mut [[f64; 2]; 6],
) -> f64 {
    let mut dn = [[0.0; 2]; 6];
    let nn = tri_shape(order, xi, eta, n, &mut dn);
    let mut j = [[0.0; 2]; 2]; // j[a][b] = ∂x_a/∂ξ_b
    for i in 0..nn {
        for a in 0..2 {
            for b in 0..2 {
                j[a][b] += xy[i][a] * dn[i][b];
            }
        }
    }
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let inv = [
        [j[1][1] / det, -j[0][1] / det],
        [-j[1][0] / det, j[0][0] / det],
    ]; // ∂ξ_b/∂x_a = inv[b][a]
    for i in 0..nn {
        grad[i] = [
            dn[i][0] * inv[0][0] + dn[i][1] * inv[1][0],
            dn[i][0] * inv[0][1] + dn[i][1] * inv[1][1],
        ];
    }
    det
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_gauss3_is_exact_to_degree_five() {
        for d in 0..=6 {
            let q: f64 = LINE_GAUSS3.iter().map(|&(x, w)| w * x.powi(d)).sum();
            let exact = if d % 2 == 1 {
                0.0
            } else {
                2.0 / (d as f64 + 1.0)
            };
            if d <= 5 {
                assert!((q - exact).abs() < 1e-14, "degree {d}: {q} vs {exact}");
            } else {
                assert!((q - exact).abs() > 1e-3, "degree 6 must not be exact");
            }
        }
    }

    #[test]
    fn shape_functions_partition_unity_and_are_nodal() {
        let nodes = TRI_REF_NODES;
        for order in [1, 2] {
            let nn = if order == 1 { 3 } else { 6 };
            for (k, p) in nodes.iter().take(nn).enumerate() {
                let mut n = [0.0; 6];
                let mut dn = [[0.0; 2]; 6];
                tri_shape(order, p[0], p[1], &mut n, &mut dn);
                for i in 0..nn {
                    let expect = if i == k { 1.0 } else { 0.0 };
                    assert!(
                        (n[i] - expect).abs() < 1e-14,
                        "order {order} N{i} at node {k}"
                    );
                }
                let sx: f64 = dn.iter().take(nn).map(|d| d[0]).sum();
                let sy: f64 = dn.iter().take(nn).map(|d| d[1]).sum();
                assert!(sx.abs() < 1e-13 && sy.abs() < 1e-13);
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let (xi, eta, h) = (0.21, 0.33, 1e-6);
        for order in [1, 2] {
            let mut n0 = [0.0; 6];
            let mut d0 = [[0.0; 2]; 6];
            let nn = tri_shape(order, xi, eta, &mut n0, &mut d0);
            let (mut np, mut nm, mut dd) = ([0.0; 6], [0.0; 6], [[0.0; 2]; 6]);
            for dir in 0..2 {
                let (dx, dy) = if dir == 0 { (h, 0.0) } else { (0.0, h) };
                tri_shape(order, xi + dx, eta + dy, &mut np, &mut dd);
                tri_shape(order, xi - dx, eta - dy, &mut nm, &mut dd);
                for i in 0..nn {
                    let fd = (np[i] - nm[i]) / (2.0 * h);
                    assert!((fd - d0[i][dir]).abs() < 1e-8);
                }
            }
        }
    }

    #[test]
    fn lobatto_rules_integrate_their_polynomials_exactly() {
        for order in [1usize, 2] {
            let rule = line_lobatto(order);
            for p in 0..=order {
                let q: f64 = rule.iter().map(|&(s, w)| w * s.powi(p as i32)).sum();
                let exact = if p % 2 == 1 {
                    0.0
                } else {
                    2.0 / (p as f64 + 1.0)
                };
                assert!((q - exact).abs() < 1e-14, "order {order} monomial {p}");
            }
            // Simpson is exact up to cubics.
            if order == 2 {
                let q: f64 = rule.iter().map(|&(s, w)| w * s.powi(3)).sum();
                assert!(q.abs() < 1e-14);
            }
        }
    }
}
