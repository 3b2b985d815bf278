//! Initial values: the graph's own, a spanning tree of the measurements (odometry first),
//! and the chordal relaxation of Carlone et al. (ICRA 2015, the note's ref \[2\]).
//!
//! Every method starts from the gauge: the fixed vertices (the graph's `FIX` vertices and
//! the first vertex of each connected component that has none) at their initial value, or
//! at the identity when they have none.
//!
//! ## Chordal initialisation
//!
//! 1. **Rotations, relaxed.** Minimise `Σ κ ‖R_j − R_i R̃_ij‖²_F` over *unconstrained* 3×3
//!    matrices with the gauge's rotations fixed. The objective separates by rows: row a of
//!    `R_j − R_i R̃` is `x_jᵃ − R̃ᵀ x_iᵃ` for the column vectors `xᵃ` = row a of R, so the
//!    three rows are three linear least-squares problems with one matrix — a
//!    connection-Laplacian-like `3n × 3n` system with 3×3 blocks `κI` (diagonal) and `−κR̃`
//!    (off-diagonal) — and three right-hand sides from the gauge. In 2D the rotation
//!    `[[c, −s], [s, c]]` is linear in `z = (c, s)` and `R_i R̃` is the complex product
//!    `z̃ z_i`: one right-hand side, 2×2 blocks.
//! 2. **Projection** of each solution onto SO(3) ([`posekit::Rot3::nearest`], the
//!    Frobenius-nearest rotation), in 2D the normalisation of z.
//! 3. **Translations** by weighted linear least squares with the rotations fixed:
//!    `Σ τ ‖t_j − t_i − R_i t̃_ij‖²`, a graph Laplacian with one right-hand side per axis.
//!
//! Both systems are solved by the supernodal Cholesky factorisation on the graph's
//! (AMD-ordered) block pattern, the one the optimizer uses later.

// Matrix code indexes rows and columns: range loops say what they do.
#![allow(clippy::needless_range_loop)]

use crate::group::Group;
use crate::linear::{LinearConfig, LinearSystem};
use crate::pcg::PcgTolerance;
use crate::problem::{Problem, Structure, NONE};
use crate::solver::SolveError;
use posekit::Rot3;
use std::collections::VecDeque;

/// Where the optimizer starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Initialization {
    /// The chordal relaxation (Carlone et al. 2015): rotations by a linear least-squares
    /// relaxation projected onto SO(3), then translations by linear least squares. GTSAM's
    /// `InitializePose3` computes the same kind of start.
    #[default]
    Chordal,
    /// The composition of the measurements along a spanning tree grown from the gauge:
    /// first along odometry edges (consecutive ids, in either direction), then breadth first
    /// along any edge for the vertices the odometry does not reach — for the benchmark
    /// files exactly the odometry composition.
    SpanningTree,
    /// The graph's initial values; vertices without one (a file without `VERTEX` lines) get
    /// theirs from the spanning tree grown from those that have one (or from the gauge).
    Graph,
}

/// Initial poses by `method`.
pub(crate) fn initialize<G: Group<N>, const N: usize>(
    problem: &Problem<G, N>,
    structure: &Structure,
    ids: &[u64],
    given: &[Option<G>],
    method: Initialization,
    linear: LinearConfig,
) -> Result<Vec<G>, SolveError> {
    let n = problem.n;
    // The gauge's poses.
    let mut poses = vec![G::identity(); n];
    let mut known = vec![false; n];
    for &a in &structure.anchors {
        poses[a] = given[a].unwrap_or_else(G::identity);
        known[a] = true;
    }
    match method {
        Initialization::Graph => {
            for v in 0..n {
                if let Some(p) = given[v] {
                    poses[v] = p;
                    known[v] = true;
                }
            }
            spanning_tree(problem, ids, &mut poses, &mut known);
        }
        Initialization::SpanningTree => spanning_tree(problem, ids, &mut poses, &mut known),
        Initialization::Chordal => chordal(problem, structure, &mut poses, linear)?,
    }
    if poses.iter().any(|p| !p.is_finite()) {
        return Err(SolveError::NonFinite {
            stage: "initialization",
        });
    }
    Ok(poses)
}

/// Fills the poses of the vertices not `known` by composing measurements outward from the
/// known ones: odometry edges first, then any edge.
fn spanning_tree<G: Group<N>, const N: usize>(
    problem: &Problem<G, N>,
    ids: &[u64],
    poses: &mut [G],
    known: &mut [bool],
) {
    let n = problem.n;
    // Adjacency (CSR): (neighbour, edge, forward?).
    let mut count = vec![0usize; n + 1];
    for e in &problem.edges {
        count[e.i] += 1;
        count[e.j] += 1;
    }
    let mut ptr = vec![0usize; n + 1];
    for v in 0..n {
        ptr[v + 1] = ptr[v] + count[v];
    }
    let mut fill = ptr.clone();
    let mut adj = vec![(0usize, 0usize, true); ptr[n]];
    for (k, e) in problem.edges.iter().enumerate() {
        adj[fill[e.i]] = (e.j, k, true);
        fill[e.i] += 1;
        adj[fill[e.j]] = (e.i, k, false);
        fill[e.j] += 1;
    }
    let odometry = |k: usize| {
        let e = &problem.edges[k];
        ids[e.i].abs_diff(ids[e.j]) == 1
    };
    for pass_odometry_only in [true, false] {
        let mut queue: VecDeque<usize> = (0..n).filter(|&v| known[v]).collect();
        while let Some(v) = queue.pop_front() {
            for &(u, k, forward) in &adj[ptr[v]..ptr[v + 1]] {
                if known[u] || (pass_odometry_only && !odometry(k)) {
                    continue;
                }
                let e = &problem.edges[k];
                poses[u] = if forward {
                    poses[v].compose(&e.z)
                } else {
                    poses[v].compose(&e.zinv)
                };
                known[u] = true;
                queue.push_back(u);
            }
        }
    }
}

/// The chordal initialisation (see the module docs); the anchors' poses are set.
fn chordal<G: Group<N>, const N: usize>(
    problem: &Problem<G, N>,
    structure: &Structure,
    poses: &mut [G],
    linear: LinearConfig,
) -> Result<(), SolveError> {
    let nf = structure.free.len();
    if nf == 0 {
        return Ok(());
    }
    let rotations: Vec<[[f64; 3]; 3]> = if G::ROT_DOF == 3 {
        relax_rotations_3d(problem, structure, poses, linear)?
    } else {
        relax_rotations_2d(problem, structure, poses, linear)?
    };
    // Translations with the rotations fixed.
    let mut r_all: Vec<[[f64; 3]; 3]> = poses.iter().map(|p| p.rotation_matrix()).collect();
    for (k, &v) in structure.free.iter().enumerate() {
        r_all[v] = rotations[k];
    }
    let mut sys = LinearSystem::<1>::new(&structure.pattern, 3, linear, PcgTolerance::EXACT)?;
    sys.clear();
    for (k, e) in problem.edges.iter().enumerate() {
        let (a, b) = (structure.var_of[e.i], structure.var_of[e.j]);
        let tau = e.w.tau;
        // r = t_j − t_i − R_i t̃
        let tm = e.z.translation();
        let ri = &r_all[e.i];
        let mut d = [0.0; 3];
        for (row, dv) in d.iter_mut().enumerate() {
            *dv = ri[row][0] * tm[0] + ri[row][1] * tm[1] + ri[row][2] * tm[2];
        }
        let ti = if a == NONE {
            poses[e.i].translation()
        } else {
            [0.0; 3]
        };
        let tj = if b == NONE {
            poses[e.j].translation()
        } else {
            [0.0; 3]
        };
        for axis in 0..G::DIM {
            let r0 = tj[axis] - ti[axis] - d[axis];
            if b != NONE {
                sys.add_rhs(b, axis, &[-tau * r0]);
            }
            if a != NONE {
                sys.add_rhs(a, axis, &[tau * r0]);
            }
        }
        if a != NONE {
            sys.add_edge_diagonal(a, structure.slots[k], &[[tau]]);
        }
        if b != NONE {
            sys.add_edge_diagonal(b, structure.slots[k], &[[tau]]);
        }
        if a != NONE && b != NONE {
            sys.add_off_diagonal(structure.slots[k], a, b, &[[-tau]]);
        }
    }
    sys.factor(|_| 0.0).map_err(|_| SolveError::Singular {
        stage: "chordal initialization (translations)",
    })?;
    let mut cols = vec![vec![[0.0f64; 1]; nf]; 3];
    {
        let [c0, c1, c2] = &mut cols[..] else {
            unreachable!()
        };
        sys.solve(G::DIM, &mut [&mut c0[..], &mut c1[..], &mut c2[..]])
            .map_err(|_| SolveError::Singular {
                stage: "chordal initialization (translations)",
            })?;
    }
    for (k, &v) in structure.free.iter().enumerate() {
        let t = [
            cols[0][k][0],
            cols[1][k][0],
            if G::DIM == 3 { cols[2][k][0] } else { 0.0 },
        ];
        poses[v] = G::from_rotation_translation(&rotations[k], &t);
    }
    Ok(())
}

/// The relaxed rotations of the free vertices, projected onto SO(3).
fn relax_rotations_3d<G: Group<N>, const N: usize>(
    problem: &Problem<G, N>,
    structure: &Structure,
    poses: &[G],
    linear: LinearConfig,
) -> Result<Vec<[[f64; 3]; 3]>, SolveError> {
    let nf = structure.free.len();
    let mut sys = LinearSystem::<3>::new(&structure.pattern, 3, linear, PcgTolerance::EXACT)?;
    sys.clear();
    let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for (k, e) in problem.edges.iter().enumerate() {
        let (a, b) = (structure.var_of[e.i], structure.var_of[e.j]);
        let kappa = e.w.kappa;
        let rm = e.z.rotation_matrix(); // R̃
                                        // residual (per row index `row`): x_j − R̃ᵀ x_i, x = that row of R, as a column
        let scaled = |m: &[[f64; 3]; 3], s: f64| m.map(|r| r.map(|v| v * s));
        if a != NONE {
            sys.add_edge_diagonal(a, structure.slots[k], &scaled(&id, kappa));
        }
        if b != NONE {
            sys.add_edge_diagonal(b, structure.slots[k], &scaled(&id, kappa));
        }
        if a != NONE && b != NONE {
            // H[i, j] = (−R̃ᵀ)ᵀ κ = −κ R̃
            sys.add_off_diagonal(structure.slots[k], a, b, &scaled(&rm, -kappa));
        } else if a == NONE && b != NONE {
            // x_i known: b_j += κ R̃ᵀ x_i
            let ri = poses[e.i].rotation_matrix();
            for row in 0..3 {
                let x = ri[row];
                let mut g = [0.0; 3];
                for (c, gc) in g.iter_mut().enumerate() {
                    *gc = kappa * (rm[0][c] * x[0] + rm[1][c] * x[1] + rm[2][c] * x[2]);
                }
                sys.add_rhs(b, row, &g);
            }
        } else if a != NONE && b == NONE {
            // x_j known: b_i += κ R̃ x_j
            let rj = poses[e.j].rotation_matrix();
            for row in 0..3 {
                let x = rj[row];
                let mut g = [0.0; 3];
                for (c, gc) in g.iter_mut().enumerate() {
                    *gc = kappa * (rm[c][0] * x[0] + rm[c][1] * x[1] + rm[c][2] * x[2]);
                }
                sys.add_rhs(a, row, &g);
            }
        }
    }
    sys.factor(|_| 0.0).map_err(|_| SolveError::Singular {
        stage: "chordal initialization (rotations)",
    })?;
    let mut rows = vec![vec![[0.0f64; 3]; nf]; 3];
    {
        let [r0, r1, r2] = &mut rows[..] else {
            unreachable!()
        };
        sys.solve(3, &mut [&mut r0[..], &mut r1[..], &mut r2[..]])
            .map_err(|_| SolveError::Singular {
                stage: "chordal initialization (rotations)",
            })?;
    }
    let mut out = Vec::with_capacity(nf);
    for k in 0..nf {
        let m = [rows[0][k], rows[1][k], rows[2][k]];
        let r = Rot3::nearest(m).map_err(|_| SolveError::Singular {
            stage: "chordal initialization (projection onto SO(3))",
        })?;
        out.push(r.to_rows());
    }
    Ok(out)
}

/// The relaxed planar rotations of the free vertices, normalised (as 3×3 embeddings).
fn relax_rotations_2d<G: Group<N>, const N: usize>(
    problem: &Problem<G, N>,
    structure: &Structure,
    poses: &[G],
    linear: LinearConfig,
) -> Result<Vec<[[f64; 3]; 3]>, SolveError> {
    let nf = structure.free.len();
    let mut sys = LinearSystem::<2>::new(&structure.pattern, 1, linear, PcgTolerance::EXACT)?;
    sys.clear();
    let z_of = |r: &[[f64; 3]; 3]| [r[0][0], r[1][0]];
    for (k, e) in problem.edges.iter().enumerate() {
        let (a, b) = (structure.var_of[e.i], structure.var_of[e.j]);
        let kappa = e.w.kappa;
        let [c, s] = z_of(&e.z.rotation_matrix());
        // residual z_j − M z_i, M = [[c, −s], [s, c]] (the complex product z̃ z_i)
        let m = [[c, -s], [s, c]];
        if a != NONE {
            sys.add_edge_diagonal(a, structure.slots[k], &[[kappa, 0.0], [0.0, kappa]]);
        }
        if b != NONE {
            sys.add_edge_diagonal(b, structure.slots[k], &[[kappa, 0.0], [0.0, kappa]]);
        }
        if a != NONE && b != NONE {
            // H[i, j] = −κ Mᵀ
            sys.add_off_diagonal(
                structure.slots[k],
                a,
                b,
                &[
                    [-kappa * m[0][0], -kappa * m[1][0]],
                    [-kappa * m[0][1], -kappa * m[1][1]],
                ],
            );
        } else if a == NONE && b != NONE {
            let zi = z_of(&poses[e.i].rotation_matrix());
            let g = [
                kappa * (m[0][0] * zi[0] + m[0][1] * zi[1]),
                kappa * (m[1][0] * zi[0] + m[1][1] * zi[1]),
            ];
            sys.add_rhs(b, 0, &g);
        } else if a != NONE && b == NONE {
            let zj = z_of(&poses[e.j].rotation_matrix());
            let g = [
                kappa * (m[0][0] * zj[0] + m[1][0] * zj[1]),
                kappa * (m[0][1] * zj[0] + m[1][1] * zj[1]),
            ];
            sys.add_rhs(a, 0, &g);
        }
    }
    sys.factor(|_| 0.0).map_err(|_| SolveError::Singular {
        stage: "chordal initialization (rotations)",
    })?;
    let mut z = vec![[0.0f64; 2]; nf];
    sys.solve(1, &mut [&mut z[..]])
        .map_err(|_| SolveError::Singular {
            stage: "chordal initialization (rotations)",
        })?;
    Ok(z.iter()
        .map(|&[c, s]| {
            let n = c.hypot(s);
            let (c, s) = if n > 0.0 && n.is_finite() {
                (c / n, s / n)
            } else {
                (1.0, 0.0)
            };
            [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        })
        .collect())
}
