//! Preconditioned conjugate gradients on the block normal equations, for the systems whose
//! Cholesky factor would not fit the memory budget ([`crate::linear`] decides).
//!
//! `H` is kept as blocks (one `B × B` block per variable, one per off-diagonal slot of the
//! [`BlockPattern`]): O(m) memory, against the factor's Ω(n log n) on mesh-like graphs.
//!
//! ## The preconditioner
//!
//! **Subgraph preconditioning** (Dellaert, Stroup, Carlone et al., "Subgraph-preconditioned
//! conjugate gradients for large scale SLAM", IROS 2010): the exact supernodal Cholesky
//! factor of `P = Σ_{e ∈ S} H_e + D`, where S is a spanning tree of the block graph plus a
//! fraction of the other edges (and every edge to a fixed vertex), `D` the system's damping
//! (from the diagonal of the whole H). `P ≤ H + D`, and the smooth (low-frequency) modes that
//! make H ill-conditioned are carried by the tree. Assembly writes each edge's blocks into
//! both systems (`add_edge_diagonal` says which edge a diagonal block comes from). Keeping
//! instead all of H's diagonal blocks and only S's off-diagonal ones is much worse: it
//! stiffens exactly those smooth modes (hundreds of iterations instead of tens).
//!
//! * The tree: Kruskal on the slots by index span `|a − b|` (odometry first on
//!   trajectories, where consecutive poses are consecutive variables).
//! * The other slots (loop closures) are taken evenly spread in trajectory order, a
//!   fraction f of them: on a mesh-like graph that keeps every omitted edge's cycle in S
//!   short (about 1/f edges), which is what bounds the condition number of P⁻¹H, while S's
//!   separators stay small enough for its factor to be cheap.
//! * f is halved from ½ until the symbolic factorisation of S fits the budget (then ¾ of
//!   that step is tried once more); if even the tree does not fit, block Jacobi.
//!
//! ## Stopping
//!
//! CG started from 0 keeps `xᵀ r = 0` (Galerkin), so every iterate's model decrease is
//! exactly `½(bᵀx + xᵀDx)`, the one LM predicts: an inexact step is a valid LM step. PCG stops
//! when the quadratic model `q(x) = ½xᵀAx − bᵀx` stalls (Nash's truncated-Newton test,
//! `k (q_{k−1} − q_k) ≤ η |q_k|`: the step then has captured all but about η of the model
//! decrease), when `‖r‖ ≤ ε‖b‖`, or at the iteration cap (the iterate so far is used).

// Matrix code indexes rows and columns: range loops say what they do.
#![allow(clippy::needless_range_loop)]

use crate::problem::NONE;
use crate::sparse::{BlockPattern, BlockSystem, SparseError};

/// When PCG stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PcgTolerance {
    /// Nash's test: stop when `k (q_{k−1} − q_k) ≤ model · |q_k|`.
    pub model: f64,
    /// Stop when `‖r‖ ≤ residual · ‖b‖`.
    pub residual: f64,
    /// The iteration cap (the iterate reached is returned).
    pub max_iterations: usize,
    /// The direct solver's single-precision refinement stops at `‖r‖ ≤ refine · ‖b‖`
    /// (`sparse.rs`).
    pub refine: f64,
}

impl PcgTolerance {
    /// LM's steps: the model decrease to ~1e-6 (LM's own test then decides convergence).
    pub(crate) const STEP: Self = Self {
        model: 1e-6,
        residual: 1e-10,
        max_iterations: 1000,
        // An inexact Newton step as accurate as the iterative path's: LM's model decrease
        // is then exact to ~1e-6, and the next linearisation corrects the rest.
        refine: 1e-6,
    };
    /// Linear least squares solved once (the chordal initialisation): residual only. The
    /// rotation relaxation's minimiser shrinks fast away from the anchor (its entries fall by
    /// orders of magnitude across a 10⁶-pose graph), and the projection onto SO(3) needs them
    /// to relative accuracy: the model test stops far too early there (10× the cost of the
    /// direct solver's initialisation at 10⁶ poses), so only a tiny residual will do.
    pub(crate) const EXACT: Self = Self {
        model: 0.0,
        residual: 1e-13,
        max_iterations: 2000,
        refine: 1e-10,
    };
}

/// The preconditioner.
enum Preconditioner<const B: usize> {
    /// The subgraph's system (assembled alongside H) and, per slot of H, its slot in the
    /// subgraph's pattern or `NONE`.
    Subgraph {
        sys: Box<BlockSystem<B>>,
        sub_slot: Vec<usize>,
        kept: usize,
    },
    /// The lower Cholesky factor of each damped diagonal block.
    Jacobi { chol: Vec<[[f64; B]; B]> },
}

/// What the preconditioner is, for reports and tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum PreconditionerKind {
    /// A subgraph with this fraction of the non-tree slots.
    Subgraph { fraction: f64, factor_bytes: usize },
    /// Block Jacobi.
    Jacobi,
}

/// `H` in blocks, its damping, right-hand sides and the PCG state.
pub(crate) struct PcgSystem<const B: usize> {
    nb: usize,
    /// `var_at[q]`: the variable at elimination position q (the pattern's column order).
    var_at: Vec<usize>,
    /// `pos[v]`: the elimination position of variable v.
    pos: Vec<usize>,
    bptr: Vec<usize>,
    brow: Vec<usize>,
    /// Diagonal blocks by variable (lower triangle assembled; symmetrised by `factor`).
    diag: Vec<[[f64; B]; B]>,
    /// Off-diagonal blocks by slot: `off[k] = H[var_at[brow[k]], var_at[q]]`.
    off: Vec<[[f64; B]; B]>,
    /// The damping's diagonal, by variable.
    damp: Vec<[f64; B]>,
    rhs: Vec<[f64; B]>,
    precond: Preconditioner<B>,
    tol: PcgTolerance,
    max_rhs: usize,
    // PCG work vectors (ncols columns of nb blocks each).
    x: Vec<[f64; B]>,
    r: Vec<[f64; B]>,
    z: Vec<[f64; B]>,
    p: Vec<[f64; B]>,
    w: Vec<[f64; B]>,
}

fn dot<const B: usize>(a: &[[f64; B]], b: &[[f64; B]]) -> f64 {
    let mut s = [0.0; B];
    for (x, y) in a.iter().zip(b) {
        for r in 0..B {
            s[r] += x[r] * y[r];
        }
    }
    s.iter().sum()
}

/// Union–find with path halving.
fn find(parent: &mut [usize], mut v: usize) -> usize {
    while parent[v] != v {
        parent[v] = parent[parent[v]];
        v = parent[v];
    }
    v
}

impl<const B: usize> PcgSystem<B> {
    /// The system over `pattern`, with a preconditioner whose factor takes at most
    /// `budget` bytes, for up to `max_rhs` right-hand sides.
    pub(crate) fn new(
        pattern: &BlockPattern,
        max_rhs: usize,
        budget: f64,
        tol: PcgTolerance,
    ) -> Result<Self, SparseError> {
        Self::with_first_fraction(pattern, max_rhs, budget, tol, 0.5)
    }

    /// [`Self::new`] with the halving started at `first` (1: the whole graph, for tests).
    pub(crate) fn with_first_fraction(
        pattern: &BlockPattern,
        max_rhs: usize,
        budget: f64,
        tol: PcgTolerance,
        first: f64,
    ) -> Result<Self, SparseError> {
        let nb = pattern.nb();
        let max_rhs = max_rhs.max(1);
        let mut var_at = vec![0usize; nb];
        for (v, &q) in pattern.positions().iter().enumerate() {
            var_at[q] = v;
        }
        let (bptr, brow) = pattern.columns();
        let (bptr, brow) = (bptr.to_vec(), brow.to_vec());
        let precond = Self::subgraph(nb, &var_at, &bptr, &brow, budget, max_rhs, first)?
            .map_or_else(
                || Preconditioner::Jacobi {
                    chol: vec![[[0.0; B]; B]; nb],
                },
                |(sys, sub_slot, kept)| Preconditioner::Subgraph {
                    sys: Box::new(sys),
                    sub_slot,
                    kept,
                },
            );
        let z = || vec![[0.0; B]; nb * max_rhs];
        Ok(Self {
            nb,
            var_at,
            pos: pattern.positions().to_vec(),
            diag: vec![[[0.0; B]; B]; nb],
            off: vec![[[0.0; B]; B]; brow.len()],
            bptr,
            brow,
            damp: vec![[0.0; B]; nb],
            rhs: z(),
            precond,
            tol,
            max_rhs,
            x: z(),
            r: z(),
            z: z(),
            p: z(),
            w: z(),
        })
    }

    /// The subgraph preconditioner's system for the largest fraction of non-tree slots
    /// whose factor fits `budget` (`None`: not even the tree fits).
    #[allow(clippy::type_complexity)]
    fn subgraph(
        nb: usize,
        var_at: &[usize],
        bptr: &[usize],
        brow: &[usize],
        budget: f64,
        max_rhs: usize,
        first: f64,
    ) -> Result<Option<(BlockSystem<B>, Vec<usize>, usize)>, SparseError> {
        // Every slot's variables (min, max).
        let mut ends = vec![(0usize, 0usize); brow.len()];
        for q in 0..nb {
            for k in bptr[q]..bptr[q + 1] {
                let (a, b) = (var_at[brow[k]], var_at[q]);
                ends[k] = (a.min(b), a.max(b));
            }
        }
        // Kruskal by index span: odometry first on trajectories.
        let mut order: Vec<usize> = (0..ends.len()).collect();
        order.sort_unstable_by_key(|&k| (ends[k].1 - ends[k].0, ends[k].0));
        let mut parent: Vec<usize> = (0..nb).collect();
        let mut tree = Vec::with_capacity(nb);
        let mut rest = Vec::with_capacity(ends.len().saturating_sub(nb));
        for k in order {
            let (a, b) = ends[k];
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra == rb {
                rest.push(k);
            } else {
                parent[ra] = rb;
                tree.push(k);
            }
        }
        drop(parent);
        // The others in trajectory order, so that an evenly spread subset is evenly spread
        // along the trajectory.
        rest.sort_unstable_by_key(|&k| ends[k]);
        let attempt = |fraction: f64| -> Result<Option<_>, SparseError> {
            let mut kept: Vec<usize> = tree.clone();
            if fraction > 0.0 {
                for (t, &k) in rest.iter().enumerate() {
                    if ((t + 1) as f64 * fraction).floor() > (t as f64 * fraction).floor() {
                        kept.push(k);
                    }
                }
            }
            let pairs: Vec<(usize, usize)> = kept.iter().map(|&k| ends[k]).collect();
            let (pattern, slots) = BlockPattern::new(nb, &pairs)?;
            drop(pairs);
            if pattern.estimated_factor_bytes(B) > budget {
                return Ok(None);
            }
            // Double precision: a preconditioner is applied many times per step, and its
            // budget is counted in double-precision bytes.
            let sys = BlockSystem::<B>::with_precision(pattern, max_rhs, usize::MAX)?;
            if sys.factor_bytes() as f64 > budget {
                return Ok(None);
            }
            let mut sub_slot = vec![NONE; ends.len()];
            for (&k, s) in kept.iter().zip(slots) {
                sub_slot[k] = s;
            }
            Ok(Some((sys, sub_slot, kept.len())))
        };
        // Not even the tree fits: block Jacobi, without trying more edges.
        {
            let pairs: Vec<(usize, usize)> = tree.iter().map(|&k| ends[k]).collect();
            if BlockPattern::new(nb, &pairs)?.0.estimated_factor_bytes(B) > budget {
                return Ok(None);
            }
        }
        let mut fraction = first;
        while fraction * rest.len() as f64 >= 1.0 {
            if let Some(found) = attempt(fraction)? {
                // One step back up: ¾ of the last fraction that did not fit.
                if fraction < first {
                    if let Some(better) = attempt(1.5 * fraction)? {
                        return Ok(Some(better));
                    }
                }
                return Ok(Some(found));
            }
            fraction *= 0.5;
        }
        attempt(0.0)
    }

    /// What the preconditioner is.
    pub(crate) fn preconditioner(&self) -> PreconditionerKind {
        match &self.precond {
            Preconditioner::Subgraph { sys, kept, .. } => PreconditionerKind::Subgraph {
                fraction: (kept + 1).saturating_sub(self.nb) as f64
                    / (self.off.len() + 1).saturating_sub(self.nb).max(1) as f64,
                factor_bytes: sys.factor_bytes(),
            },
            Preconditioner::Jacobi { .. } => PreconditionerKind::Jacobi,
        }
    }

    /// The number of scalar unknowns.
    pub(crate) fn dim(&self) -> usize {
        self.nb * B
    }

    /// Zeroes `H` and the right-hand sides.
    pub(crate) fn clear(&mut self) {
        self.diag.fill([[0.0; B]; B]);
        self.off.fill([[0.0; B]; B]);
        self.rhs.fill([0.0; B]);
        if let Preconditioner::Subgraph { sys, .. } = &mut self.precond {
            sys.clear();
        }
    }

    /// `H[v, v] += m` (lower triangle of `m` read), a contribution of the edge at `slot`
    /// ([`NONE`] for an edge to a fixed vertex, or a prior: always in the
    /// subgraph).
    #[inline]
    pub(crate) fn add_edge_diagonal(&mut self, v: usize, slot: usize, m: &[[f64; B]; B]) {
        let d = &mut self.diag[v];
        for c in 0..B {
            for r in c..B {
                d[r][c] += m[r][c];
            }
        }
        if let Preconditioner::Subgraph { sys, sub_slot, .. } = &mut self.precond {
            if slot == NONE || sub_slot[slot] != NONE {
                sys.add_diagonal(v, m);
            }
        }
    }

    /// `H[a, b] += m` for the pair at `slot` (as [`BlockSystem::add_off_diagonal`]).
    #[inline]
    pub(crate) fn add_off_diagonal(&mut self, slot: usize, a: usize, b: usize, m: &[[f64; B]; B]) {
        if let Preconditioner::Subgraph { sys, sub_slot, .. } = &mut self.precond {
            if sub_slot[slot] != NONE {
                sys.add_off_diagonal(sub_slot[slot], a, b, m);
            }
        }
        let o = &mut self.off[slot];
        // off[slot] holds H[row variable, column variable]; the row is the later one in
        // elimination order.
        if self.pos[a] > self.pos[b] {
            for r in 0..B {
                for c in 0..B {
                    o[r][c] += m[r][c];
                }
            }
        } else {
            for r in 0..B {
                for c in 0..B {
                    o[r][c] += m[c][r];
                }
            }
        }
    }

    /// `rhs[v] += g` (column `col`).
    #[inline]
    pub(crate) fn add_rhs(&mut self, v: usize, col: usize, g: &[f64; B]) {
        let t = &mut self.rhs[col * self.nb + v];
        for r in 0..B {
            t[r] += g[r];
        }
    }

    /// The (undamped) diagonal entry `H[vB + r, vB + r]`.
    pub(crate) fn diagonal_entry(&self, v: usize, r: usize) -> f64 {
        self.diag[v][r][r]
    }

    /// Sets the damping `d_k = damping(H_kk)` and factorises the preconditioner.
    pub(crate) fn factor(&mut self, damping: impl Fn(f64) -> f64) -> Result<(), SparseError> {
        for (d, dm) in self.diag.iter_mut().zip(&mut self.damp) {
            for c in 0..B {
                for r in c + 1..B {
                    d[c][r] = d[r][c];
                }
                dm[c] = damping(d[c][c]);
            }
        }
        match &mut self.precond {
            Preconditioner::Subgraph { sys, .. } => {
                // The damping of the whole H, not of the subgraph's diagonal.
                let damp = &self.damp;
                sys.factor_shifted(|v, r, _| damp[v][r])
            }
            Preconditioner::Jacobi { chol } => {
                for ((l, d), dm) in chol.iter_mut().zip(&self.diag).zip(&self.damp) {
                    let mut a = *d;
                    for r in 0..B {
                        a[r][r] += dm[r];
                    }
                    *l = cholesky(&a).ok_or(SparseError::NotPositiveDefinite)?;
                }
                Ok(())
            }
        }
    }

    /// `y = (H + D) x` for `ncols` columns.
    fn apply(&self, ncols: usize, x: &[[f64; B]], y: &mut [[f64; B]]) {
        let nb = self.nb;
        for col in 0..ncols {
            let xs = &x[col * nb..(col + 1) * nb];
            let ys = &mut y[col * nb..(col + 1) * nb];
            for v in 0..nb {
                let (d, dm, xv) = (&self.diag[v], &self.damp[v], &xs[v]);
                let mut acc = [0.0; B];
                for r in 0..B {
                    let mut s = dm[r] * xv[r];
                    for c in 0..B {
                        s += d[r][c] * xv[c];
                    }
                    acc[r] = s;
                }
                ys[v] = acc;
            }
            for q in 0..nb {
                let vq = self.var_at[q];
                let xq = xs[vq];
                let mut accq = [0.0; B];
                for k in self.bptr[q]..self.bptr[q + 1] {
                    let vp = self.var_at[self.brow[k]];
                    let o = &self.off[k];
                    let xp = xs[vp];
                    let yp = &mut ys[vp];
                    for r in 0..B {
                        let mut s = 0.0;
                        for c in 0..B {
                            s += o[r][c] * xq[c];
                            accq[c] += o[r][c] * xp[r];
                        }
                        yp[r] += s;
                    }
                }
                for c in 0..B {
                    ys[vq][c] += accq[c];
                }
            }
        }
    }

    /// `z = P⁻¹ r` for `ncols` columns.
    fn precondition(
        precond: &mut Preconditioner<B>,
        nb: usize,
        ncols: usize,
        r: &[[f64; B]],
        z: &mut [[f64; B]],
    ) {
        match precond {
            Preconditioner::Subgraph { sys, .. } => sys.solve_blocks(ncols, r, z),
            Preconditioner::Jacobi { chol } => {
                for col in 0..ncols {
                    for v in 0..nb {
                        z[col * nb + v] = cholesky_solve(&chol[v], &r[col * nb + v]);
                    }
                }
            }
        }
    }

    /// Solves `(H + D) x = rhs` for the first `ncols` right-hand sides by PCG; `out[col][v]`
    /// receives variable v's block. Returns the iterations (the most of any column).
    ///
    /// # Errors
    /// [`SparseError::NotPositiveDefinite`] if the first direction has no positive curvature
    /// (later breakdowns stop at the last good iterate).
    pub(crate) fn solve(
        &mut self,
        ncols: usize,
        out: &mut [&mut [[f64; B]]],
    ) -> Result<usize, SparseError> {
        let nb = self.nb;
        assert!(ncols <= self.max_rhs && out.len() >= ncols);
        let len = ncols * nb;
        let tol = self.tol;
        self.x[..len].fill([0.0; B]);
        self.r[..len].copy_from_slice(&self.rhs[..len]);
        let mut active = vec![false; ncols];
        let mut bnorm = vec![0.0; ncols];
        let mut rz = vec![0.0; ncols];
        let mut q = vec![0.0; ncols];
        for c in 0..ncols {
            let b = &self.rhs[c * nb..(c + 1) * nb];
            bnorm[c] = dot(b, b).sqrt();
            active[c] = bnorm[c] > 0.0 && bnorm[c].is_finite();
        }
        let mut iterations = 0;
        if active.iter().any(|&a| a) {
            Self::precondition(
                &mut self.precond,
                nb,
                ncols,
                &self.r[..len],
                &mut self.z[..len],
            );
            self.p[..len].copy_from_slice(&self.z[..len]);
            for c in 0..ncols {
                let s = c * nb..(c + 1) * nb;
                rz[c] = dot(&self.r[s.clone()], &self.z[s]);
                if !(rz[c] > 0.0 && rz[c].is_finite()) && active[c] {
                    return Err(SparseError::NotPositiveDefinite);
                }
            }
        }
        while active.iter().any(|&a| a) && iterations < tol.max_iterations {
            iterations += 1;
            let mut w = core::mem::take(&mut self.w);
            self.apply(ncols, &self.p[..len], &mut w[..len]);
            self.w = w;
            for c in 0..ncols {
                if !active[c] {
                    continue;
                }
                let s = c * nb..(c + 1) * nb;
                let pap = dot(&self.p[s.clone()], &self.w[s.clone()]);
                if !(pap > 0.0 && pap.is_finite()) {
                    if iterations == 1 {
                        return Err(SparseError::NotPositiveDefinite);
                    }
                    active[c] = false;
                    continue;
                }
                let alpha = rz[c] / pap;
                for ((x, r), (p, w)) in self.x[s.clone()]
                    .iter_mut()
                    .zip(&mut self.r[s.clone()])
                    .zip(self.p[s.clone()].iter().zip(&self.w[s.clone()]))
                {
                    for i in 0..B {
                        x[i] += alpha * p[i];
                        r[i] -= alpha * w[i];
                    }
                }
                let dq = 0.5 * alpha * rz[c];
                q[c] -= dq;
                let rnorm = dot(&self.r[s.clone()], &self.r[s]).sqrt();
                if rnorm <= tol.residual * bnorm[c]
                    || iterations as f64 * dq <= tol.model * q[c].abs()
                {
                    active[c] = false;
                }
            }
            if !active.iter().any(|&a| a) {
                break;
            }
            Self::precondition(
                &mut self.precond,
                nb,
                ncols,
                &self.r[..len],
                &mut self.z[..len],
            );
            for c in 0..ncols {
                if !active[c] {
                    continue;
                }
                let s = c * nb..(c + 1) * nb;
                let rz_new = dot(&self.r[s.clone()], &self.z[s.clone()]);
                if !(rz_new.is_finite() && rz_new > 0.0) {
                    active[c] = false;
                    continue;
                }
                let beta = rz_new / rz[c];
                rz[c] = rz_new;
                for (p, z) in self.p[s.clone()].iter_mut().zip(&self.z[s]) {
                    for i in 0..B {
                        p[i] = z[i] + beta * p[i];
                    }
                }
            }
        }
        for (col, o) in out.iter_mut().enumerate().take(ncols) {
            o[..nb].copy_from_slice(&self.x[col * nb..(col + 1) * nb]);
        }
        Ok(iterations)
    }
}

/// The lower Cholesky factor of a small SPD matrix.
fn cholesky<const B: usize>(a: &[[f64; B]; B]) -> Option<[[f64; B]; B]> {
    let mut l = [[0.0; B]; B];
    for j in 0..B {
        let mut d = a[j][j];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        l[j][j] = d;
        for i in j + 1..B {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s / d;
        }
    }
    Some(l)
}

/// `(L Lᵀ)⁻¹ b`.
fn cholesky_solve<const B: usize>(l: &[[f64; B]; B], b: &[f64; B]) -> [f64; B] {
    let mut y = *b;
    for i in 0..B {
        for k in 0..i {
            y[i] -= l[i][k] * y[k];
        }
        y[i] /= l[i][i];
    }
    for i in (0..B).rev() {
        for k in i + 1..B {
            y[i] -= l[k][i] * y[k];
        }
        y[i] /= l[i][i];
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// The pattern, the pairs, their slots and one random block per pair.
    type Random = (
        BlockPattern,
        Vec<(usize, usize)>,
        Vec<usize>,
        Vec<[[f64; 3]; 3]>,
    );

    /// A random SPD block system on a chain with chords; PCG against the direct solve.
    fn random_system(nb: usize, seed: u64) -> Random {
        let mut rng = Rng::new(seed);
        let mut pairs: Vec<(usize, usize)> = (0..nb - 1).map(|v| (v, v + 1)).collect();
        for v in 0..nb {
            let u = rng.below(nb);
            if u != v {
                pairs.push((v, u));
            }
        }
        let (pattern, slots) = BlockPattern::new(nb, &pairs).unwrap();
        // Each pair: J = [A, −I]-like random coupling, H_e = Jᵀ J (PSD).
        let blocks = (0..pairs.len())
            .map(|_| {
                let mut m = [[0.0; 3]; 3];
                for r in 0..3 {
                    for c in 0..3 {
                        m[r][c] = rng.uniform() - 0.5 + if r == c { 1.0 } else { 0.0 };
                    }
                }
                m
            })
            .collect();
        (pattern, pairs, slots, blocks)
    }

    fn assemble<S>(
        s: &mut S,
        nb: usize,
        pairs: &[(usize, usize)],
        slots: &[usize],
        blocks: &[[[f64; 3]; 3]],
        add: impl Fn(&mut S, Option<(usize, usize, usize)>, usize, &[[f64; 3]; 3]),
    ) {
        // Edge e between a, b: residual A x_a − x_b, H_aa += AᵀA, H_bb += I, H_ab += −Aᵀ.
        for (e, &(a, b)) in pairs.iter().enumerate() {
            let m = &blocks[e];
            let mut ata = [[0.0; 3]; 3];
            let mut neg_at = [[0.0; 3]; 3];
            for r in 0..3 {
                for c in 0..3 {
                    ata[r][c] = (0..3).map(|k| m[k][r] * m[k][c]).sum();
                    neg_at[r][c] = -m[c][r];
                }
            }
            add(s, Some((slots[e], a, b)), a, &ata);
            add(
                s,
                Some((slots[e], a, b)),
                b,
                &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            );
            add(s, Some((slots[e], a, b)), usize::MAX, &neg_at);
        }
        // The gauge: a weak prior on every variable keeps H definite.
        for v in 0..nb {
            add(
                s,
                None,
                v,
                &[[1e-3, 0.0, 0.0], [0.0, 1e-3, 0.0], [0.0, 0.0, 1e-3]],
            );
        }
    }

    fn check(first: f64, budget: f64, max_iterations_expected: usize) {
        let nb = 60;
        let (pattern, pairs, slots, blocks) = random_system(nb, 7);
        let mut direct = BlockSystem::<3>::new(pattern.clone(), 2).unwrap();
        let tol = PcgTolerance {
            model: 0.0,
            residual: 1e-12,
            max_iterations: 2000,
            refine: 1e-10,
        };
        let mut pcg = PcgSystem::<3>::with_first_fraction(&pattern, 2, budget, tol, first).unwrap();
        direct.clear();
        pcg.clear();
        // `v == usize::MAX`: the edge's off-diagonal block, else its diagonal block at v.
        assemble(
            &mut direct,
            nb,
            &pairs,
            &slots,
            &blocks,
            |s, e, v, m| match (e, v) {
                (Some((k, a, b)), usize::MAX) => s.add_off_diagonal(k, a, b, m),
                _ => s.add_diagonal(v, m),
            },
        );
        assemble(&mut pcg, nb, &pairs, &slots, &blocks, |s, e, v, m| {
            match (e, v) {
                (Some((k, a, b)), usize::MAX) => s.add_off_diagonal(k, a, b, m),
                (Some((k, _, _)), v) => s.add_edge_diagonal(v, k, m),
                (None, v) => s.add_edge_diagonal(v, NONE, m),
            }
        });
        for v in 0..nb {
            let g0 = [1.0, v as f64 * 0.1, -0.5];
            let g1 = [(v % 7) as f64, 1.0, 2.0];
            direct.add_rhs(v, 0, &g0);
            direct.add_rhs(v, 1, &g1);
            pcg.add_rhs(v, 0, &g0);
            pcg.add_rhs(v, 1, &g1);
        }
        for lambda in [0.0, 1e-2] {
            direct.factor(|d| lambda * d).unwrap();
            pcg.factor(|d| lambda * d).unwrap();
            let (mut a0, mut a1) = (vec![[0.0; 3]; nb], vec![[0.0; 3]; nb]);
            let (mut b0, mut b1) = (vec![[0.0; 3]; nb], vec![[0.0; 3]; nb]);
            direct.solve(2, &mut [&mut a0, &mut a1]);
            let it = pcg.solve(2, &mut [&mut b0, &mut b1]).unwrap();
            assert!(it <= max_iterations_expected, "{it} iterations");
            let scale = a0
                .iter()
                .chain(&a1)
                .flatten()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            for (x, y) in a0.iter().chain(&a1).zip(b0.iter().chain(&b1)) {
                for r in 0..3 {
                    assert!((x[r] - y[r]).abs() <= 1e-8 * scale, "{} vs {}", x[r], y[r]);
                }
            }
        }
    }

    #[test]
    fn the_whole_graph_as_subgraph_is_exact() {
        check(1.0, f64::INFINITY, 2);
    }

    #[test]
    fn subgraph_preconditioned_cg_matches_the_direct_solve() {
        check(0.5, f64::INFINITY, 200);
        check(0.5, 0.0, 2000); // block Jacobi
    }
}
