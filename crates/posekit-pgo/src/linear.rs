//! The linear solve of each (damped) system: a sparse Cholesky (`sparse.rs`) when its factor fits
//! the memory budget, else preconditioned conjugate gradients (`pcg.rs`).
//!
//! The choice is made from the block factor's column counts, which the fill-reducing
//! ordering computes anyway (`BlockPattern`): no scalar structure of a factor that would not
//! fit is ever built.

use crate::pcg::{PcgSystem, PcgTolerance, PreconditionerKind};
use crate::sparse::{BlockPattern, BlockSystem, SparseError};

/// How the normal equations (and the chordal initialisation's systems) are solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LinearSolver {
    /// Direct when the Cholesky factor fits [`Options::factor_memory_budget`], else
    /// iterative (the default).
    ///
    /// [`Options::factor_memory_budget`]: crate::Options::factor_memory_budget
    #[default]
    Auto,
    /// Sparse supernodal Cholesky (posekit's blocked one where supernodes are small, faer's
    /// where they are large), whatever its size.
    Direct,
    /// Preconditioned conjugate gradients with a subgraph preconditioner whose factor fits
    /// the budget (block Jacobi if not even a spanning tree's does).
    Iterative,
}

/// The solver choice and the budget, as passed down from the options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LinearConfig {
    pub solver: LinearSolver,
    /// Bytes of factor values allowed.
    pub budget: usize,
}

/// A block system solved directly or iteratively, with one API.
pub(crate) enum LinearSystem<const B: usize> {
    Direct(Box<BlockSystem<B>>),
    Iterative(Box<PcgSystem<B>>),
}

impl<const B: usize> LinearSystem<B> {
    /// The system over `pattern` for up to `max_rhs` right-hand sides, direct or iterative
    /// as `config` says; `tol` is PCG's stopping rule.
    pub(crate) fn new(
        pattern: &BlockPattern,
        max_rhs: usize,
        config: LinearConfig,
        tol: PcgTolerance,
    ) -> Result<Self, SparseError> {
        let budget = config.budget as f64;
        let direct = match config.solver {
            LinearSolver::Direct => true,
            LinearSolver::Iterative => false,
            LinearSolver::Auto => pattern.estimated_factor_bytes(B) <= budget,
        };
        if direct {
            let mut sys = BlockSystem::<B>::new(pattern.clone(), max_rhs)?;
            sys.set_refine_tolerance(tol.refine);
            // The estimate ignores supernode merging: check the real size once more.
            if config.solver == LinearSolver::Direct || sys.factor_bytes() as f64 <= budget {
                return Ok(Self::Direct(Box::new(sys)));
            }
        }
        Ok(Self::Iterative(Box::new(PcgSystem::new(
            pattern, max_rhs, budget, tol,
        )?)))
    }

    /// Which solver this is ([`LinearSolver::Direct`] or [`LinearSolver::Iterative`]).
    pub(crate) fn kind(&self) -> LinearSolver {
        match self {
            Self::Direct(_) => LinearSolver::Direct,
            Self::Iterative(_) => LinearSolver::Iterative,
        }
    }

    /// The iterative system's preconditioner (`None` for the direct solver).
    #[allow(dead_code)]
    pub(crate) fn preconditioner(&self) -> Option<PreconditionerKind> {
        match self {
            Self::Direct(_) => None,
            Self::Iterative(s) => Some(s.preconditioner()),
        }
    }

    /// The number of scalar unknowns.
    #[allow(dead_code)]
    pub(crate) fn dim(&self) -> usize {
        match self {
            Self::Direct(s) => s.dim(),
            Self::Iterative(s) => s.dim(),
        }
    }

    /// Zeroes `H` and the right-hand sides.
    pub(crate) fn clear(&mut self) {
        match self {
            Self::Direct(s) => s.clear(),
            Self::Iterative(s) => s.clear(),
        }
    }

    /// `H[v, v] += m` (only the lower triangle of `m` is read) from the edge whose
    /// off-diagonal block is at `slot` ([`crate::problem::NONE`] for an edge to a fixed
    /// vertex): the iterative solver's subgraph preconditioner needs to know which edge.
    #[inline]
    pub(crate) fn add_edge_diagonal(&mut self, v: usize, slot: usize, m: &[[f64; B]; B]) {
        match self {
            Self::Direct(s) => s.add_diagonal(v, m),
            Self::Iterative(s) => s.add_edge_diagonal(v, slot, m),
        }
    }

    /// `H[a, b] += m` (and `H[b, a] += mᵀ`) for the pair at `slot`.
    #[inline]
    pub(crate) fn add_off_diagonal(&mut self, slot: usize, a: usize, b: usize, m: &[[f64; B]; B]) {
        match self {
            Self::Direct(s) => s.add_off_diagonal(slot, a, b, m),
            Self::Iterative(s) => s.add_off_diagonal(slot, a, b, m),
        }
    }

    /// `rhs[v] += g` (right-hand side column `col`).
    #[inline]
    pub(crate) fn add_rhs(&mut self, v: usize, col: usize, g: &[f64; B]) {
        match self {
            Self::Direct(s) => s.add_rhs(v, col, g),
            Self::Iterative(s) => s.add_rhs(v, col, g),
        }
    }

    /// The undamped diagonal entry `H[vB + r, vB + r]`.
    #[inline]
    pub(crate) fn diagonal_entry(&self, v: usize, r: usize) -> f64 {
        match self {
            Self::Direct(s) => s.diagonal_entry(v, r),
            Self::Iterative(s) => s.diagonal_entry(v, r),
        }
    }

    /// Prepares the solve of `(H + D)`, `d_k = damping(H_kk)`: the factorisation, or PCG's
    /// damping and preconditioner.
    pub(crate) fn factor(&mut self, damping: impl Fn(f64) -> f64) -> Result<(), SparseError> {
        match self {
            Self::Direct(s) => s.factor(damping),
            Self::Iterative(s) => s.factor(damping),
        }
    }

    /// A chord step: `(H' + D')⁻¹ rhs` (column 0) with the previous factorisation, kept
    /// from before `H` was assembled again, into `out[v]`; `false` where there is none
    /// (the iterative solver keeps no factor of `H`).
    pub(crate) fn solve_with_previous_factor(&mut self, out: &mut [[f64; B]]) -> bool {
        match self {
            Self::Direct(s) => s.solve_with_previous_factor(out),
            Self::Iterative(_) => false,
        }
    }

    /// Solves `(H + D) x = rhs` for the first `ncols` right-hand sides into `out[col][v]`;
    /// returns the PCG iterations (0 for the direct solver).
    pub(crate) fn solve(
        &mut self,
        ncols: usize,
        out: &mut [&mut [[f64; B]]],
    ) -> Result<usize, SparseError> {
        match self {
            Self::Direct(s) => {
                s.solve(ncols, out);
                Ok(0)
            }
            Self::Iterative(s) => s.solve(ncols, out),
        }
    }
}
