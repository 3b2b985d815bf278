//! Block-sparse symmetric positive definite systems, factorised with faer's supernodal
//! Cholesky or, for factors of small supernodes, posekit's own (`block_cholesky.rs`).
//!
//! The pose-graph solvers assemble normal equations `H δ = −g` whose sparsity is that of the
//! graph: one `B × B` block per free vertex on the diagonal and one per pair of free
//! vertices joined by an edge. That pattern never changes while a graph is optimised, so
//! everything structural is computed once, in [`BlockPattern::new`] and
//! [`BlockSystem::new`]:
//!
//! 1. a fill-reducing ordering of the *block* graph (faer's AMD or a nested dissection on
//!    the vertices, not on the `B·n` scalar unknowns: a smaller problem, and the blocks
//!    stay contiguous so that they form the supernodes), postordered,
//! 2. the lower-triangular scalar pattern of `H` in that order (compressed columns), with
//!    every block's offset, so that assembly writes straight into the value array that the
//!    factorisation reads (no triplets, no sort, no permutation per iteration),
//! 3. the supernodal symbolic factorisation, and every scratch buffer. Which code
//!    factorises is decided from the block structure: posekit's blocked supernodal
//!    Cholesky where supernodes are small (the 2D data sets, the initialisation's systems:
//!    up to 3× faster than faer there), faer's where they are large.
//!
//! Each iteration then only zeroes the values, adds the blocks, copies them with the
//! damping on the diagonal and runs the numeric factorisation and the two triangular solves —
//! no allocation.
//!
//! Mixed precision: a system whose factor has at least [`SINGLE_PRECISION_MIN_VALUES`]
//! values (sphere2500, torus3D, parking-garage) is factorised in single precision — 0.6 of
//! the time — and each solve is refined in double precision (x ← x + L⁻ᵀL⁻¹(b − Ax), one
//! or two corrections to a residual of 1e-10‖b‖, 1e-6‖b‖ for LM's steps). Where single
//! precision fails (not positive definite, or a refinement that does not contract:
//! condition numbers beyond ~1e7, as parking-garage's), the system switches to the
//! double-precision factor for good.

// Matrix code indexes rows and columns: range loops say what they do.
#![allow(clippy::needless_range_loop)]

use crate::block_cholesky::{elimination_tree, postorder, BlockCholesky, BlockSymbolic};
use crate::ordering;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{LltParams, LltRegularization};
use faer::sparse::linalg::cholesky::{simplicial, supernodal};
use faer::sparse::linalg::SymbolicSupernodalParams;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Spec};
use std::sync::{Arc, OnceLock};

/// Why a factorisation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SparseError {
    /// The (damped) matrix is not numerically positive definite.
    NotPositiveDefinite,
    /// faer could not allocate or the indices overflow.
    Resources,
}

/// The block structure of a symmetric matrix over `nb` block variables, in a fill-reducing
/// elimination order.
#[derive(Clone, Debug)]
pub(crate) struct BlockPattern {
    /// The number of block variables.
    nb: usize,
    /// `pos[v]`: the position of variable `v` in the elimination order.
    pos: Vec<usize>,
    /// Lower block structure in elimination order: column `q` has the off-diagonal block
    /// rows `brow[bptr[q]..bptr[q + 1]]`, sorted, all `> q`.
    bptr: Vec<usize>,
    brow: Vec<usize>,
    /// Σ over the block columns of the factor of their block counts (diagonal included), for
    /// the chosen order: the factor's size before any scalar structure exists.
    factor_blocks: f64,
    /// The block-level supernodal structure, computed when a [`BlockSystem`] first needs it
    /// and shared by every system over this pattern (clones included): it is the same for
    /// every block size.
    symbolic: Arc<OnceLock<BlockSymbolic>>,
}

impl BlockPattern {
    /// The pattern of the pairs `(a, b)` (block variables, `a ≠ b`, duplicates allowed),
    /// ordered by AMD on the block graph; returns it with each pair's slot (the argument of
    /// [`BlockSystem::add_off_diagonal`]).
    pub(crate) fn new(
        nb: usize,
        pairs: &[(usize, usize)],
    ) -> Result<(Self, Vec<usize>), SparseError> {
        let (mut pos, factor_blocks) = fill_reducing_order(nb, pairs)?;
        let (mut bptr, mut brow) = lower_pattern(nb, pairs, &pos);
        // Postorder the elimination tree (same fill): chains become consecutive columns,
        // which the supernodes of either factorisation need.
        let order = postorder(&elimination_tree(nb, &bptr, &brow));
        if order.iter().enumerate().any(|(k, &q)| k != q) {
            let mut rank = vec![0usize; nb];
            for (k, &q) in order.iter().enumerate() {
                rank[q] = k;
            }
            for p in &mut pos {
                *p = rank[*p];
            }
            (bptr, brow) = lower_pattern(nb, pairs, &pos);
        }
        let pattern = Self {
            nb,
            pos,
            bptr,
            brow,
            factor_blocks,
            symbolic: Arc::default(),
        };
        let slots = pairs.iter().map(|&(a, b)| pattern.slot(a, b)).collect();
        Ok((pattern, slots))
    }

    /// The number of block variables.
    pub(crate) fn nb(&self) -> usize {
        self.nb
    }

    /// `pos[v]`: the elimination position of variable `v`.
    pub(crate) fn positions(&self) -> &[usize] {
        &self.pos
    }

    /// The lower block structure in elimination order: column `q`'s slots are
    /// `bptr[q]..bptr[q + 1]`, slot `k`'s block row is `brow[k]`.
    pub(crate) fn columns(&self) -> (&[usize], &[usize]) {
        (&self.bptr, &self.brow)
    }

    /// The bytes of the values of the Cholesky factor with `B × B` blocks, estimated from the
    /// block column counts (faer's supernodes store the full diagonal block and may merge
    /// columns, so its `len_val` is this or somewhat more).
    pub(crate) fn estimated_factor_bytes(&self, b: usize) -> f64 {
        8.0 * (b * b) as f64 * self.factor_blocks
    }

    /// The supernodal structure of the factor (block level).
    pub(crate) fn block_symbolic(&self) -> &BlockSymbolic {
        self.symbolic
            .get_or_init(|| BlockSymbolic::new(self.nb, &self.bptr, &self.brow))
    }

    /// The slot of the off-diagonal block of variables `a ≠ b` (which must be in the pattern).
    pub(crate) fn slot(&self, a: usize, b: usize) -> usize {
        let (pa, pb) = (self.pos[a], self.pos[b]);
        let (p, q) = (pa.max(pb), pa.min(pb));
        let col = &self.brow[self.bptr[q]..self.bptr[q + 1]];
        self.bptr[q] + col.binary_search(&p).expect("pair in the pattern")
    }
}

/// The lower block pattern of the pairs in the elimination positions `pos`: column `q`'s
/// block rows `brow[bptr[q]..bptr[q + 1]]`, sorted, deduplicated, all `> q`.
fn lower_pattern(nb: usize, pairs: &[(usize, usize)], pos: &[usize]) -> (Vec<usize>, Vec<usize>) {
    // Parallel edges share a block: duplicates merge.
    ordering::compressed_columns(nb, || {
        pairs.iter().map(|&(a, b)| {
            let (pa, pb) = (pos[a], pos[b]);
            (pa.min(pb), pa.max(pb))
        })
    })
}

/// AMD's factor must need more than this many block flops (Σ c²) per vertex for nested
/// dissection to be tried.
const ND_MIN_FLOPS_PER_VERTEX: f64 = 200.0;

/// The elimination position of every block variable: AMD or nested dissection on the block
/// graph, whichever needs fewer flops (estimated from the column counts of the factor); with
/// the factor's Σ block column counts for that order.
fn fill_reducing_order(
    nb: usize,
    pairs: &[(usize, usize)],
) -> Result<(Vec<usize>, f64), SparseError> {
    if nb == 0 {
        return Ok((Vec::new(), 0.0));
    }
    let g = ordering::Graph::new(nb, pairs);
    let amd = ordering::amd(&g).ok_or(SparseError::Resources)?;
    let positions = |order: &[usize]| {
        let mut pos = vec![0usize; nb];
        for (k, &v) in order.iter().enumerate() {
            pos[v] = k;
        }
        pos
    };
    let pos = positions(&amd);
    let (flops, blocks) = factor_flops(&g, &pos)?;
    // Nested dissection pays off on mesh-like graphs, whose AMD factors are dense per
    // vertex (sphere2500: 749 block flops per vertex, torus3D 1268; ND saves 20 % and 9 %);
    // on trajectories with few loop closures (the 2D sets: 10–73) it needs more.
    if nb > 400 && flops > ND_MIN_FLOPS_PER_VERTEX * nb as f64 {
        let nd = positions(&ordering::nested_dissection(&g).ok_or(SparseError::Resources)?);
        let (nd_flops, nd_blocks) = factor_flops(&g, &nd)?;
        if nd_flops < flops {
            return Ok((nd, nd_blocks));
        }
    }
    Ok((pos, blocks))
}

/// (Σ c_j², Σ c_j) over the columns of the block factor for the elimination positions `pos`.
fn factor_flops(g: &ordering::Graph, pos: &[usize]) -> Result<(f64, f64), SparseError> {
    let n = g.len();
    // Upper triangle of the permuted block pattern, with the diagonal.
    let (count, idx) = ordering::compressed_columns(n, || {
        (0..n).flat_map(|v| {
            let c = pos[v];
            core::iter::once((c, c)).chain(
                g.idx[g.ptr[v]..g.ptr[v + 1]]
                    .iter()
                    .filter(move |&&u| pos[u] < c)
                    .map(move |&u| (c, pos[u])),
            )
        })
    });
    let upper = SymbolicSparseColMatRef::new_checked(n, n, &count, None, &idx);
    let mut etree = vec![0isize; n];
    let mut col_counts = vec![0usize; n];
    let req = simplicial::prefactorize_symbolic_cholesky_scratch::<usize>(n, idx.len());
    let mut mem = MemBuffer::try_new(req).map_err(|_| SparseError::Resources)?;
    simplicial::prefactorize_symbolic_cholesky(
        &mut etree,
        &mut col_counts,
        upper,
        MemStack::new(&mut mem),
    );
    Ok((
        col_counts.iter().map(|&c| (c as f64) * (c as f64)).sum(),
        col_counts.iter().map(|&c| c as f64).sum(),
    ))
}

/// A zeroed buffer with transparent huge pages requested (Linux): the factor's values are
/// first touched by the first factorisation, and with 4 KiB pages that costs one page fault
/// per 512 values — a third of the first factorisation on sphere2500 (19 MB of values).
fn zeroed_with_huge_pages<T: Copy + Default>(len: usize) -> Vec<T> {
    let v = vec![T::default(); len];
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let start = v.as_ptr() as usize;
        let first = start.next_multiple_of(HUGE);
        let end = (start + core::mem::size_of_val(v.as_slice())) / HUGE * HUGE;
        if end > first {
            // SAFETY: advice only, on whole pages inside `v`'s allocation; it changes no
            // contents. A refusal (THP off) is harmless and ignored.
            unsafe {
                libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
            }
        }
    }
    v
}

/// Systems whose factor has at least this many values factorise in single precision first
/// (8 MB in double): there the numeric factorisation dominates an LM iteration, and in
/// single precision it takes ~0.6 of the time (twice the SIMD lanes, half the memory
/// traffic); below, per-supernode overheads dominate and double precision is kept.
const SINGLE_PRECISION_MIN_VALUES: usize = 1 << 20;
/// Refinement accepts x once ‖b − Ax‖ ≤ this · ‖b‖ (the default: solves to near double
/// precision; LM's steps ask for 1e-6, see `PcgTolerance`) or ≤ √n·ε·‖A‖_F·‖x‖ (LAPACK
/// dsposv's test: a double-precision factorisation would not do better) …
const REFINE_TOLERANCE: f64 = 1e-10;
/// … and gives up after this many corrections, or as soon as one fails to halve the
/// residual (each gains ~−log₁₀(cond·ε_f32) digits: no contraction means cond ≳ 1e7).
const REFINE_STEPS: usize = 6;

/// The single-precision Cholesky factor of a [`BlockSystem`] (same symbolic structure).
struct SingleFactor {
    /// `H + D` rounded to single precision.
    h: Vec<f32>,
    l: Vec<f32>,
    mem: MemBuffer,
    /// A right-hand side in single precision.
    x: Vec<f32>,
}

impl SingleFactor {
    fn new(
        symbolic: &supernodal::SymbolicSupernodalCholesky<usize>,
        nnz: usize,
        max_rhs: usize,
    ) -> Result<Self, SparseError> {
        let req = StackReq::or(
            supernodal::factorize_supernodal_numeric_llt_scratch::<usize, f32>(
                symbolic,
                Par::Seq,
                Spec::<LltParams, f32>::default(),
            ),
            symbolic.solve_in_place_scratch::<f32>(max_rhs, Par::Seq),
        );
        let n = symbolic.nrows();
        Ok(Self {
            h: vec![0.0; nnz],
            l: zeroed_with_huge_pages(symbolic.len_val()),
            mem: MemBuffer::try_new(req).map_err(|_| SparseError::Resources)?,
            x: vec![0.0; n * max_rhs],
        })
    }

    /// Factorises `h` rounded to single precision; false if that is not positive definite
    /// or leaves single precision's range.
    fn factor(
        &mut self,
        col_ptr: &[usize],
        row_idx: &[usize],
        h: &[f64],
        symbolic: &supernodal::SymbolicSupernodalCholesky<usize>,
    ) -> bool {
        for (s, &d) in self.h.iter_mut().zip(h) {
            *s = d as f32;
        }
        if !self.h.iter().all(|v| v.is_finite()) {
            return false;
        }
        let n = col_ptr.len() - 1;
        let sym = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
        let a = SparseColMatRef::new(sym, &self.h);
        supernodal::factorize_supernodal_numeric_llt(
            &mut self.l,
            a,
            LltRegularization::default(),
            symbolic,
            Par::Seq,
            MemStack::new(&mut self.mem),
            Spec::<LltParams, f32>::default(),
        )
        .is_ok()
    }

    /// `x ← (LLᵀ)⁻¹ x` for `ncols` columns, in single precision.
    fn solve(
        &mut self,
        symbolic: &supernodal::SymbolicSupernodalCholesky<usize>,
        x: &mut [f64],
        ncols: usize,
    ) {
        let n = symbolic.nrows();
        let xs = &mut self.x[..n * ncols];
        for (s, &d) in xs.iter_mut().zip(x.iter()) {
            *s = d as f32;
        }
        let m = MatMut::from_column_major_slice_mut(xs, n, ncols);
        supernodal::SupernodalLltRef::new(symbolic, &self.l).solve_in_place_with_conj(
            Conj::No,
            m,
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
        for (d, &s) in x.iter_mut().zip(xs.iter()) {
            *d = f64::from(s);
        }
    }
}

/// `r = b − A x` for the symmetric `A` stored as its lower triangle in compressed columns.
fn symmetric_residual(
    col_ptr: &[usize],
    row_idx: &[usize],
    a: &[f64],
    b: &[f64],
    x: &[f64],
    r: &mut [f64],
) {
    r.copy_from_slice(b);
    for c in 0..x.len() {
        let xc = x[c];
        let mut dot = 0.0;
        for k in col_ptr[c]..col_ptr[c + 1] {
            let i = row_idx[k];
            r[i] -= a[k] * xc;
            if i != c {
                dot += a[k] * x[i];
            }
        }
        r[c] -= dot;
    }
}

/// A symmetric positive definite system over a [`BlockPattern`] with `B × B` blocks: the
/// lower triangle of `H` (values in place), a right-hand side, and the Cholesky
/// factorisation of `H + D` for a diagonal damping `D`.
pub(crate) struct BlockSystem<const B: usize> {
    pattern: BlockPattern,
    /// Scalar lower CSC of `H` in elimination order.
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// The values of `H` (assembled); once factorised, `H + D` (damped in place: one copy of
    /// `H` instead of two, which is 0.7 GB at 10⁶ poses).
    h: Vec<f64>,
    /// The undamped diagonal of `H` while `h` holds `H + D` (in elimination order).
    hdiag: Vec<f64>,
    /// Whether `h`'s diagonal is damped (the undamped one is in `hdiag`).
    damped: bool,
    /// The index in `h` of each diagonal entry, in elimination order.
    diag: Vec<usize>,
    factor: Factorization<B>,
    /// The relative residual the refinement must reach (`REFINE_TOLERANCE` unless set).
    refine_tolerance: f64,
    /// The right-hand side, in elimination order.
    rhs: Vec<f64>,
    /// The solution, in elimination order (the solve works in place).
    x: Vec<f64>,
    /// The largest number of right-hand sides the scratch is sized for.
    max_rhs: usize,
}

/// Which code factorises a [`BlockSystem`].
enum Factorization<const B: usize> {
    /// Factors below [`BLOCKED_MAX_VALUES`] values: `block_cholesky.rs`.
    Blocked(Box<BlockCholesky<B>>),
    /// Larger ones: faer's supernodal Cholesky, in single precision first if large enough.
    Supernodal(Box<SupernodalFactor>),
}

/// faer's supernodal factor of a [`BlockSystem`], with the single-precision variant.
struct SupernodalFactor {
    symbolic: supernodal::SymbolicSupernodalCholesky<usize>,
    /// The double-precision factor's values (allocated when first needed: large systems
    /// start with the single-precision factor).
    l: Vec<f64>,
    mem: MemBuffer,
    /// The single-precision factor of large systems, refined to double precision.
    single: Option<SingleFactor>,
    /// Whether the last factorisation is the single-precision one.
    in_single: bool,
    /// Whether the last factorisation succeeded (single or double).
    factored: bool,
    /// The right-hand side and the residual of the refinement.
    refine_b: Vec<f64>,
    refine_r: Vec<f64>,
}

/// Factors with fewer values than this (8 MB in double precision) and at most
/// [`BLOCKED_MAX_WORK`] multiply-adds use [`BlockCholesky`] …
const BLOCKED_MAX_VALUES: usize = SINGLE_PRECISION_MIN_VALUES;
/// … where faer's per-supernode overhead outweighs its blocked dense kernels. Measured per
/// factorisation (first / later ones; blocked against faer): M3500's LM system (3×3
/// blocks, 6.7 M multiply-adds) 1.5 / 1.2–1.4 ms against 3.4–3.8 / 2.5–2.8 ms, its
/// initialisation's 1.0 / 0.37 ms against 2.2 / 1.0 ms; smallGrid3D's 6×6 system (6.7 M)
/// 0.70 / 0.36 ms against 0.80 / 0.42 ms; parking-garage's 6×6 (10.5 M) 5.6 / 2.7 ms
/// against 5.2 / 3.4 ms (faer's single precision fails there first); sphere2500's 3×3
/// (28 M) 5.0–9.8 against 6.1–8.1 ms, a tie (left to faer); torus3D's 3×3 (112 M, large supernodes at
/// the top) 14.2 ms against 10.8–13.4 ms, faer's.
const BLOCKED_MAX_WORK: f64 = 2e7;

impl<const B: usize> BlockSystem<B> {
    /// The structure, the symbolic factorisation and the scratch for up to `max_rhs`
    /// right-hand sides.
    pub(crate) fn new(pattern: BlockPattern, max_rhs: usize) -> Result<Self, SparseError> {
        Self::with_precision(pattern, max_rhs, SINGLE_PRECISION_MIN_VALUES)
    }

    /// [`BlockSystem::new`], factorising in single precision first when the factor has at
    /// least `single_min_values` values.
    pub(crate) fn with_precision(
        pattern: BlockPattern,
        max_rhs: usize,
        single_min_values: usize,
    ) -> Result<Self, SparseError> {
        let values = pattern.estimated_factor_bytes(B) / 8.0;
        let blocked = values < BLOCKED_MAX_VALUES as f64 && values < single_min_values as f64 && {
            let symbolic = pattern.block_symbolic();
            symbolic.multiply_adds(B) <= BLOCKED_MAX_WORK
        };
        Self::with_factorization(pattern, max_rhs, single_min_values, blocked)
    }

    fn with_factorization(
        pattern: BlockPattern,
        max_rhs: usize,
        single_min_values: usize,
        blocked: bool,
    ) -> Result<Self, SparseError> {
        let nb = pattern.nb;
        let n = nb * B;
        let max_rhs = max_rhs.max(1);
        // Scalar lower CSC: column qB + c holds the diagonal block's rows qB + c .. qB + B,
        // then, for each off-diagonal block row p of block column q, rows pB .. pB + B.
        let mut col_ptr = vec![0usize; n + 1];
        for q in 0..nb {
            let off = pattern.bptr[q + 1] - pattern.bptr[q];
            for c in 0..B {
                let k = q * B + c;
                col_ptr[k + 1] = col_ptr[k] + (B - c) + B * off;
            }
        }
        let nnz = col_ptr[n];
        let mut row_idx = Vec::with_capacity(nnz);
        let mut diag = Vec::with_capacity(n);
        for q in 0..nb {
            for c in 0..B {
                diag.push(row_idx.len());
                for r in c..B {
                    row_idx.push(q * B + r);
                }
                for &p in &pattern.brow[pattern.bptr[q]..pattern.bptr[q + 1]] {
                    for r in 0..B {
                        row_idx.push(p * B + r);
                    }
                }
            }
        }
        debug_assert_eq!(row_idx.len(), nnz);
        let factor = if blocked {
            Factorization::Blocked(Box::new(BlockCholesky::new(
                pattern.block_symbolic().clone(),
            )))
        } else {
            Factorization::Supernodal(Box::new(SupernodalFactor::new(
                &col_ptr,
                &row_idx,
                max_rhs,
                single_min_values,
            )?))
        };
        Ok(Self {
            pattern,
            col_ptr,
            row_idx,
            h: vec![0.0; nnz],
            hdiag: vec![0.0; n],
            damped: false,
            diag,
            factor,
            refine_tolerance: REFINE_TOLERANCE,
            rhs: vec![0.0; n * max_rhs],
            x: vec![0.0; n * max_rhs],
            max_rhs,
        })
    }

    /// The number of scalar unknowns.
    pub(crate) fn dim(&self) -> usize {
        self.pattern.nb * B
    }

    /// The relative residual `‖b − Ax‖ / ‖b‖` a solve through the single-precision factor
    /// must reach (default `REFINE_TOLERANCE`).
    pub(crate) fn set_refine_tolerance(&mut self, tolerance: f64) {
        self.refine_tolerance = tolerance;
    }

    /// Zeroes `H` and the right-hand side.
    pub(crate) fn clear(&mut self) {
        self.h.fill(0.0);
        self.rhs.fill(0.0);
        self.damped = false;
    }

    /// The bytes of the factor's values.
    pub(crate) fn factor_bytes(&self) -> usize {
        match &self.factor {
            Factorization::Blocked(c) => 8 * c.len_val(),
            // the double-precision factor, allocated or not (it is the fallback)
            Factorization::Supernodal(f) => 8 * f.symbolic.len_val(),
        }
    }

    /// `H[v, v] += m` (only the lower triangle of `m` is read).
    #[inline]
    pub(crate) fn add_diagonal(&mut self, v: usize, m: &[[f64; B]; B]) {
        debug_assert!(!self.damped, "assembly after a factorisation needs clear()");
        let q = self.pattern.pos[v];
        for c in 0..B {
            let base = self.col_ptr[q * B + c] - c;
            for r in c..B {
                self.h[base + r] += m[r][c];
            }
        }
    }

    /// `H[a, b] += m` (and, implicitly, `H[b, a] += mᵀ`) for the pair at `slot`.
    #[inline]
    pub(crate) fn add_off_diagonal(&mut self, slot: usize, a: usize, b: usize, m: &[[f64; B]; B]) {
        let (pa, pb) = (self.pattern.pos[a], self.pattern.pos[b]);
        if pa > pb {
            // rows of a (block row pa), columns of b (block column pb)
            let k = slot - self.pattern.bptr[pb];
            for c in 0..B {
                let base = self.col_ptr[pb * B + c] + (B - c) + B * k;
                for r in 0..B {
                    self.h[base + r] += m[r][c];
                }
            }
        } else {
            // stored transposed: rows of b, columns of a
            let k = slot - self.pattern.bptr[pa];
            for c in 0..B {
                let base = self.col_ptr[pa * B + c] + (B - c) + B * k;
                for r in 0..B {
                    self.h[base + r] += m[c][r];
                }
            }
        }
    }

    /// `rhs[v] += g` (right-hand side column `col`).
    #[inline]
    pub(crate) fn add_rhs(&mut self, v: usize, col: usize, g: &[f64; B]) {
        let n = self.dim();
        let q = self.pattern.pos[v];
        let base = col * n + q * B;
        for r in 0..B {
            self.rhs[base + r] += g[r];
        }
    }

    /// The diagonal entry `H[vB + r, vB + r]`.
    pub(crate) fn diagonal_entry(&self, v: usize, r: usize) -> f64 {
        let q = self.pattern.pos[v];
        if self.damped {
            self.hdiag[q * B + r]
        } else {
            self.h[self.diag[q * B + r]]
        }
    }

    /// Factorises `H + diag(d)` where `d_k = damping(H_kk)`.
    pub(crate) fn factor(&mut self, damping: impl Fn(f64) -> f64) -> Result<(), SparseError> {
        self.factor_shifted(|_, _, d| damping(d))
    }

    /// Factorises `H + diag(d)` where `d` of variable v's row r is `shift(v, r, H_kk)`.
    pub(crate) fn factor_shifted(
        &mut self,
        shift: impl Fn(usize, usize, f64) -> f64,
    ) -> Result<(), SparseError> {
        if !self.damped {
            for (d, &k) in self.hdiag.iter_mut().zip(&self.diag) {
                *d = self.h[k];
            }
            self.damped = true;
        }
        for v in 0..self.pattern.nb {
            let q = self.pattern.pos[v];
            for r in 0..B {
                let i = q * B + r;
                self.h[self.diag[i]] = self.hdiag[i] + shift(v, r, self.hdiag[i]);
            }
        }
        if self.dim() == 0 {
            return Ok(());
        }
        match &mut self.factor {
            Factorization::Blocked(c) => c.factor(&self.col_ptr, &self.row_idx, &self.h),
            Factorization::Supernodal(f) => f.factor(&self.col_ptr, &self.row_idx, &self.h),
        }
    }

    /// Solves in place: `self.x[..n·ncols]` holds the right-hand sides (elimination order)
    /// and receives the solutions.
    fn solve_in_place(&mut self, ncols: usize) {
        let n = self.dim();
        let x = &mut self.x[..n * ncols];
        match &mut self.factor {
            Factorization::Blocked(c) => c.solve_in_place(x, ncols),
            Factorization::Supernodal(f) => f.solve_in_place(
                &self.col_ptr,
                &self.row_idx,
                &self.h,
                self.refine_tolerance,
                x,
                ncols,
            ),
        }
    }

    /// Solves `(H + D) x = rhs` with the last factorisation for the first `ncols` right-hand
    /// sides (which are kept: a rejected step solves again with another damping);
    /// `out[col][v]` receives the block of variable `v` (in variable order).
    pub(crate) fn solve(&mut self, ncols: usize, out: &mut [&mut [[f64; B]]]) {
        let n = self.dim();
        assert!(ncols <= self.max_rhs && out.len() >= ncols);
        if n == 0 {
            return;
        }
        self.x[..n * ncols].copy_from_slice(&self.rhs[..n * ncols]);
        self.solve_in_place(ncols);
        for (col, o) in out.iter_mut().enumerate().take(ncols) {
            for (v, block) in o.iter_mut().enumerate().take(self.pattern.nb) {
                let base = col * n + self.pattern.pos[v] * B;
                block.copy_from_slice(&self.x[base..base + B]);
            }
        }
    }

    /// Solves `(H' + D') x = rhs` for the assembled right-hand side (column 0) with the
    /// factor of the *previous* matrix `H' + D'`, assembled again since (a chord step:
    /// no factorisation, and no refinement against the new `H`); `out[v]` receives the
    /// block of variable `v`. `false` if there is no such factor (none yet, or the last
    /// attempt failed).
    pub(crate) fn solve_with_previous_factor(&mut self, out: &mut [[f64; B]]) -> bool {
        let n = self.dim();
        if n == 0 || self.damped {
            return false;
        }
        self.x[..n].copy_from_slice(&self.rhs[..n]);
        let x = &mut self.x[..n];
        let solved = match &mut self.factor {
            Factorization::Blocked(c) => {
                c.is_factored() && {
                    c.solve_in_place(x, 1);
                    true
                }
            }
            Factorization::Supernodal(f) => f.solve_unrefined(x),
        };
        if solved {
            for (v, block) in out.iter_mut().enumerate().take(self.pattern.nb) {
                let base = self.pattern.pos[v] * B;
                block.copy_from_slice(&self.x[base..base + B]);
            }
        }
        solved
    }

    /// Solves `(H + D) x = rhs` with the last factorisation for the `ncols` right-hand sides
    /// `rhs` (column `c` is `rhs[c·nb..(c + 1)·nb]`, blocks in variable order) into `out`
    /// (same layout); the assembled right-hand side is not used.
    pub(crate) fn solve_blocks(&mut self, ncols: usize, rhs: &[[f64; B]], out: &mut [[f64; B]]) {
        let n = self.dim();
        let nb = self.pattern.nb;
        assert!(ncols <= self.max_rhs && rhs.len() >= ncols * nb && out.len() >= ncols * nb);
        if n == 0 {
            return;
        }
        for col in 0..ncols {
            for v in 0..nb {
                let base = col * n + self.pattern.pos[v] * B;
                self.x[base..base + B].copy_from_slice(&rhs[col * nb + v]);
            }
        }
        self.solve_in_place(ncols);
        for col in 0..ncols {
            for v in 0..nb {
                let base = col * n + self.pattern.pos[v] * B;
                out[col * nb + v].copy_from_slice(&self.x[base..base + B]);
            }
        }
    }

    /// `xᵀ H x` for `x` in variable order (the model's curvature along a step).
    #[cfg(test)]
    pub(crate) fn quadratic_form(&self, x: &[[f64; B]]) -> f64 {
        // Walk the lower CSC: off-diagonal entries count twice.
        let n = self.dim();
        let mut xs = vec![0.0; n];
        for (v, b) in x.iter().enumerate().take(self.pattern.nb) {
            let q = self.pattern.pos[v];
            xs[q * B..q * B + B].copy_from_slice(b);
        }
        let mut sum = 0.0;
        for c in 0..n {
            let xc = xs[c];
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = self.row_idx[k];
                let v = self.h[k] * xs[r] * xc;
                sum += if r == c { v } else { 2.0 * v };
            }
        }
        sum
    }

    /// faer's factor, if this system uses it (tests of the mixed precision).
    #[cfg(test)]
    fn supernodal(&self) -> &SupernodalFactor {
        match &self.factor {
            Factorization::Supernodal(f) => f,
            Factorization::Blocked(_) => panic!("a blocked factorisation"),
        }
    }
}

impl SupernodalFactor {
    /// The symbolic factorisation of the scalar lower CSC `(col_ptr, row_idx)` and the
    /// buffers for up to `max_rhs` right-hand sides.
    fn new(
        col_ptr: &[usize],
        row_idx: &[usize],
        max_rhs: usize,
        single_min_values: usize,
    ) -> Result<Self, SparseError> {
        let n = col_ptr.len() - 1;
        let nnz = row_idx.len();
        // The symbolic analysis reads the upper triangle: the transpose of the pattern.
        let mut ucount = vec![0usize; n + 1];
        for &r in row_idx {
            ucount[r + 1] += 1;
        }
        for k in 0..n {
            ucount[k + 1] += ucount[k];
        }
        let mut ufill = ucount.clone();
        let mut urow = vec![0usize; nnz];
        for c in 0..n {
            for &r in &row_idx[col_ptr[c]..col_ptr[c + 1]] {
                urow[ufill[r]] = c;
                ufill[r] += 1;
            }
        }
        let upper = SymbolicSparseColMatRef::new_checked(n, n, &ucount, None, &urow);
        let mut etree = vec![0isize; n];
        let mut col_counts = vec![0usize; n];
        let symbolic = {
            let req = StackReq::or(
                simplicial::prefactorize_symbolic_cholesky_scratch::<usize>(n, nnz),
                supernodal::factorize_supernodal_symbolic_cholesky_scratch::<usize>(n),
            );
            let mut mem = MemBuffer::try_new(req).map_err(|_| SparseError::Resources)?;
            let stack = MemStack::new(&mut mem);
            let etree_ref = simplicial::prefactorize_symbolic_cholesky(
                &mut etree,
                &mut col_counts,
                upper,
                stack,
            );
            supernodal::factorize_supernodal_symbolic_cholesky(
                upper,
                etree_ref,
                &col_counts,
                stack,
                SymbolicSupernodalParams::default(),
            )
            .map_err(|_| SparseError::Resources)?
        };
        drop((urow, ucount, ufill));
        let par = Par::Seq;
        let req = StackReq::or(
            supernodal::factorize_supernodal_numeric_llt_scratch::<usize, f64>(
                &symbolic,
                par,
                Spec::<LltParams, f64>::default(),
            ),
            symbolic.solve_in_place_scratch::<f64>(max_rhs, par),
        );
        let mem = MemBuffer::try_new(req).map_err(|_| SparseError::Resources)?;
        let single = if symbolic.len_val() >= single_min_values {
            Some(SingleFactor::new(&symbolic, nnz, max_rhs)?)
        } else {
            None
        };
        let l = if single.is_some() {
            Vec::new()
        } else {
            zeroed_with_huge_pages(symbolic.len_val())
        };
        let refine = if single.is_some() { n * max_rhs } else { 0 };
        Ok(Self {
            symbolic,
            l,
            mem,
            single,
            in_single: false,
            factored: false,
            refine_b: vec![0.0; refine],
            refine_r: vec![0.0; refine],
        })
    }

    /// Factorises `a` (the lower CSC), in single precision first where that is enabled.
    fn factor(
        &mut self,
        col_ptr: &[usize],
        row_idx: &[usize],
        a: &[f64],
    ) -> Result<(), SparseError> {
        if let Some(single) = &mut self.single {
            if single.factor(col_ptr, row_idx, a, &self.symbolic) {
                self.in_single = true;
                self.factored = true;
                return Ok(());
            }
            // Not positive definite in single precision: double from now on (and the
            // single-precision buffers freed before the double factor is allocated).
            self.single = None;
        }
        self.factor_double(col_ptr, row_idx, a)
    }

    /// Factorises `a` in double precision.
    fn factor_double(
        &mut self,
        col_ptr: &[usize],
        row_idx: &[usize],
        a: &[f64],
    ) -> Result<(), SparseError> {
        self.in_single = false;
        self.factored = false;
        let n = col_ptr.len() - 1;
        if self.l.is_empty() {
            self.l = zeroed_with_huge_pages(self.symbolic.len_val());
        }
        // SAFETY of the view: the pattern was built sorted, in bounds, without duplicates.
        let sym = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
        let a = SparseColMatRef::new(sym, a);
        supernodal::factorize_supernodal_numeric_llt(
            &mut self.l,
            a,
            LltRegularization::default(),
            &self.symbolic,
            Par::Seq,
            MemStack::new(&mut self.mem),
            Spec::<LltParams, f64>::default(),
        )
        .map_err(|_| SparseError::NotPositiveDefinite)?;
        self.factored = true;
        Ok(())
    }

    /// `x ← (L Lᵀ)⁻¹ x` with the last factor as it is (single or double precision, no
    /// refinement); false if there is none.
    fn solve_unrefined(&mut self, x: &mut [f64]) -> bool {
        if !self.factored {
            return false;
        }
        if self.in_single {
            if let Some(single) = &mut self.single {
                single.solve(&self.symbolic, x, 1);
                return true;
            }
        }
        self.solve_double(x, 1);
        true
    }

    /// `x ← (A)⁻¹ x` for the `ncols` columns of `x`, with `a` the lower CSC of the matrix
    /// last factorised. With the single-precision factor, iterative refinement in double
    /// precision: x ← x + L⁻ᵀL⁻¹(b − Ax) until the residual is at `tolerance` (or rounding
    /// level); if it does not contract, the double-precision factor is made and used
    /// instead.
    fn solve_in_place(
        &mut self,
        col_ptr: &[usize],
        row_idx: &[usize],
        a: &[f64],
        tolerance: f64,
        x: &mut [f64],
        ncols: usize,
    ) {
        let n = col_ptr.len() - 1;
        if self.in_single {
            if self.refine(col_ptr, row_idx, a, tolerance, x, ncols) {
                return;
            }
            self.single = None;
            x.copy_from_slice(&self.refine_b[..n * ncols]);
            if self.factor_double(col_ptr, row_idx, a).is_err() {
                // The refinement already failed on this matrix, and so does the double
                // factorisation: hand LM a non-finite step, which it rejects.
                x.fill(f64::NAN);
                return;
            }
        }
        self.solve_double(x, ncols);
    }

    /// `x ← (L Lᵀ)⁻¹ x` with the double-precision factor, for the `ncols` columns of `x`.
    fn solve_double(&mut self, x: &mut [f64], ncols: usize) {
        let n = x.len() / ncols.max(1);
        let x = MatMut::from_column_major_slice_mut(x, n, ncols);
        supernodal::SupernodalLltRef::new(&self.symbolic, &self.l).solve_in_place_with_conj(
            Conj::No,
            x,
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
    }

    /// Iterative refinement with the single-precision factor (`tolerance`, `REFINE_STEPS`);
    /// false if it does not converge.
    fn refine(
        &mut self,
        col_ptr: &[usize],
        row_idx: &[usize],
        a: &[f64],
        tolerance: f64,
        x: &mut [f64],
        ncols: usize,
    ) -> bool {
        let n = col_ptr.len() - 1;
        let Some(single) = &mut self.single else {
            return false;
        };
        let (b, r) = (
            &mut self.refine_b[..n * ncols],
            &mut self.refine_r[..n * ncols],
        );
        b.copy_from_slice(x);
        single.solve(&self.symbolic, x, ncols);
        // ‖A‖_F of the symmetric matrix from its lower triangle.
        let mut a_frob2 = 0.0;
        for c in 0..n {
            for k in col_ptr[c]..col_ptr[c + 1] {
                let v = a[k] * a[k];
                a_frob2 += if row_idx[k] == c { v } else { 2.0 * v };
            }
        }
        let floor = (n as f64).sqrt() * f64::EPSILON * a_frob2.sqrt();
        for col in 0..ncols {
            let (bc, rc, xc) = (
                &b[col * n..(col + 1) * n],
                &mut r[col * n..(col + 1) * n],
                &mut x[col * n..(col + 1) * n],
            );
            let bnorm = bc.iter().map(|v| v * v).sum::<f64>().sqrt();
            let mut converged = false;
            let mut previous = f64::INFINITY;
            for _ in 0..=REFINE_STEPS {
                symmetric_residual(col_ptr, row_idx, a, bc, xc, rc);
                let rnorm = rc.iter().map(|v| v * v).sum::<f64>().sqrt();
                let xnorm = xc.iter().map(|v| v * v).sum::<f64>().sqrt();
                if !(rnorm.is_finite() && xnorm.is_finite()) || rnorm > 0.5 * previous {
                    return false;
                }
                if rnorm <= (tolerance * bnorm).max(floor * xnorm) {
                    converged = true;
                    break;
                }
                previous = rnorm;
                single.solve(&self.symbolic, rc, 1);
                for (xi, ri) in xc.iter_mut().zip(rc.iter()) {
                    *xi += ri;
                }
            }
            if !converged {
                return false;
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1D chain with a loop: solve against a dense reference.
    #[test]
    fn solves_a_small_block_system() {
        let pairs = [(0, 1), (1, 2), (2, 3), (3, 0), (1, 3), (1, 3)];
        let (pattern, slots) = BlockPattern::new(4, &pairs).unwrap();
        let mut s = BlockSystem::<2>::new(pattern, 2).unwrap();
        s.clear();
        // Dense reference 8×8.
        let mut dense = [[0.0f64; 8]; 8];
        for v in 0..4 {
            let m = [[4.0 + v as f64, 0.5], [0.5, 3.0]];
            s.add_diagonal(v, &m);
            for r in 0..2 {
                for c in 0..2 {
                    dense[2 * v + r][2 * v + c] += m[r][c];
                }
            }
        }
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let m = [[-0.3, 0.1 * k as f64], [0.2, -0.4]];
            s.add_off_diagonal(slots[k], a, b, &m);
            for r in 0..2 {
                for c in 0..2 {
                    dense[2 * a + r][2 * b + c] += m[r][c];
                    dense[2 * b + c][2 * a + r] += m[r][c];
                }
            }
        }
        for v in 0..4 {
            s.add_rhs(v, 0, &[1.0, v as f64]);
            s.add_rhs(v, 1, &[-(v as f64), 2.0]);
        }
        s.factor(|_| 0.0).unwrap();
        let mut x0 = vec![[0.0; 2]; 4];
        let mut x1 = vec![[0.0; 2]; 4];
        s.solve(2, &mut [&mut x0, &mut x1]);
        for (col, x) in [x0, x1].iter().enumerate() {
            for r in 0..8 {
                let hx: f64 = (0..8).map(|c| dense[r][c] * x[c / 2][c % 2]).sum();
                let b = if col == 0 {
                    [1.0, (r / 2) as f64][r % 2]
                } else {
                    [-((r / 2) as f64), 2.0][r % 2]
                };
                assert!((hx - b).abs() < 1e-12, "row {r}: {hx} vs {b}");
            }
        }
        let xq: f64 = {
            let x = vec![[1.0, 2.0], [0.0, -1.0], [0.5, 0.5], [1.0, 0.0]];
            let flat: Vec<f64> = x.iter().flatten().copied().collect();
            let dense_q: f64 = (0..8)
                .map(|r| (0..8).map(|c| flat[r] * dense[r][c] * flat[c]).sum::<f64>())
                .sum();
            (s.quadratic_form(&x) - dense_q).abs()
        };
        assert!(xq < 1e-12);
    }

    /// A chain of `nb` 3×3 blocks with loop closures, `H` = its weighted graph Laplacian ⊗ I
    /// with the first block anchored, every other edge's weight scaled by `weak`; returns the
    /// system (single precision forced if `single`) and its dense copy.
    fn chain_system(nb: usize, weak: f64, single: bool) -> (BlockSystem<3>, Vec<Vec<f64>>) {
        let mut pairs: Vec<(usize, usize)> = (1..nb).map(|v| (v - 1, v)).collect();
        pairs.extend((7..nb).step_by(5).map(|v| (v - 7, v)));
        let (pattern, slots) = BlockPattern::new(nb, &pairs).unwrap();
        let mut s =
            BlockSystem::<3>::with_precision(pattern, 1, if single { 0 } else { usize::MAX })
                .unwrap();
        let n = 3 * nb;
        let mut dense = vec![vec![0.0; n]; n];
        s.clear();
        let mut deg = vec![0.0; nb];
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let w = (1.0 + 0.1 * (k % 7) as f64) * if k % 2 == 1 { weak } else { 1.0 };
            let m = [[-w, 0.0, 0.0], [0.0, -w, 0.0], [0.0, 0.0, -w]];
            s.add_off_diagonal(slots[k], a, b, &m);
            for r in 0..3 {
                dense[3 * a + r][3 * b + r] -= w;
                dense[3 * b + r][3 * a + r] -= w;
            }
            deg[a] += w;
            deg[b] += w;
        }
        for v in 0..nb {
            let e = deg[v] + if v == 0 { 1.0 } else { 0.0 };
            let m = [[e, 0.0, 0.0], [0.0, e, 0.0], [0.0, 0.0, e]];
            s.add_diagonal(v, &m);
            for r in 0..3 {
                for c in 0..3 {
                    dense[3 * v + r][3 * v + c] += m[r][c];
                }
            }
            s.add_rhs(v, 0, &[1.0, (v % 3) as f64, -0.5]);
        }
        (s, dense)
    }

    /// The normwise backward error ‖Hx − b‖∞ / (‖H‖∞‖x‖∞ + ‖b‖∞) of a solution.
    fn residual(dense: &[Vec<f64>], x: &[[f64; 3]]) -> f64 {
        let n = dense.len();
        let b = |r: usize| [1.0, ((r / 3) % 3) as f64, -0.5][r % 3];
        let h_norm = dense
            .iter()
            .map(|row| row.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let x_norm = x.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
        let r = (0..n)
            .map(|r| {
                let hx: f64 = (0..n).map(|c| dense[r][c] * x[c / 3][c % 3]).sum();
                (hx - b(r)).abs()
            })
            .fold(0.0, f64::max);
        r / (h_norm * x_norm + 2.0)
    }

    #[test]
    fn single_precision_factor_is_refined_to_double() {
        // Well conditioned: the single-precision factor plus refinement.
        let (mut s, dense) = chain_system(60, 0.5, true);
        s.factor(|_| 0.0).unwrap();
        assert!(s.supernodal().in_single);
        let mut x = vec![[0.0; 3]; 60];
        s.solve(1, &mut [&mut x]);
        assert!(s.supernodal().in_single, "the refinement converged");
        let r = residual(&dense, &x);
        assert!(r < 1e-9, "backward error {r}");
        // The same system in double precision: a smaller residual, but the same solution
        // to the refinement's accuracy.
        let (mut d, _) = chain_system(60, 0.5, false);
        d.factor(|_| 0.0).unwrap();
        let mut y = vec![[0.0; 3]; 60];
        d.solve(1, &mut [&mut y]);
        assert!(residual(&dense, &y) < 1e-15);
    }

    #[test]
    fn ill_conditioned_systems_fall_back_to_double_precision() {
        // Every other edge 1e-9 as stiff as the rest (parking-garage's information spans
        // 1e-10): condition number ~1e12, beyond single precision's reach (not positive
        // definite there, or a refinement that does not contract); the double-precision
        // factor takes over, and the system stays there.
        let (mut s, dense) = chain_system(60, 1e-9, true);
        s.factor(|_| 0.0).unwrap();
        let mut x = vec![[0.0; 3]; 60];
        s.solve(1, &mut [&mut x]);
        assert!(!s.supernodal().in_single && s.supernodal().single.is_none());
        assert!(
            residual(&dense, &x) < 1e-9,
            "residual {}",
            residual(&dense, &x)
        );
        s.factor(|_| 0.0).unwrap();
        assert!(
            !s.supernodal().in_single,
            "a failed single-precision factor is not tried again"
        );
    }

    /// A random block system: a chain (trajectory) plus random loop closures over `nb`
    /// variables, every edge's block `−JᵀJ`-like (random), each diagonal block the sum of
    /// its edges' plus a shift: symmetric positive definite. Returns the system (blocked or
    /// faer's factorisation) with `ncols` right-hand sides, the dense matrix and the
    /// right-hand sides (variable order, scalar).
    fn random_system<const B: usize>(
        nb: usize,
        loops: usize,
        seed: u64,
        blocked: bool,
        ncols: usize,
    ) -> (BlockSystem<B>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let mut rng = crate::rng::Rng::new(seed);
        let mut pairs: Vec<(usize, usize)> = (1..nb).map(|v| (v - 1, v)).collect();
        for _ in 0..loops {
            let (a, b) = (rng.below(nb), rng.below(nb));
            if a != b {
                pairs.push((a, b));
            }
        }
        let (pattern, slots) = BlockPattern::new(nb, &pairs).unwrap();
        let mut s =
            BlockSystem::<B>::with_factorization(pattern, ncols, usize::MAX, blocked).unwrap();
        let n = B * nb;
        let mut dense = vec![vec![0.0; n]; n];
        s.clear();
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let mut m = [[0.0; B]; B];
            for row in &mut m {
                for v in row.iter_mut() {
                    *v = rng.normal();
                }
            }
            s.add_off_diagonal(slots[k], a, b, &m);
            // Gershgorin: the diagonal blocks below dominate every off-diagonal row sum.
            for r in 0..B {
                for c in 0..B {
                    dense[B * a + r][B * b + c] += m[r][c];
                    dense[B * b + c][B * a + r] += m[r][c];
                }
            }
        }
        for v in 0..nb {
            let row_sum = |r: usize| -> f64 { (0..n).map(|c| dense[B * v + r][c].abs()).sum() };
            let mut m = [[0.0; B]; B];
            for r in 0..B {
                m[r][r] = row_sum(r) + 0.5 + rng.uniform();
            }
            s.add_diagonal(v, &m);
            for r in 0..B {
                dense[B * v + r][B * v + r] += m[r][r];
            }
        }
        let mut rhs = vec![vec![0.0; n]; ncols];
        for (col, b) in rhs.iter_mut().enumerate() {
            for v in 0..nb {
                let mut g = [0.0; B];
                for r in 0..B {
                    g[r] = rng.normal();
                    b[B * v + r] = g[r];
                }
                s.add_rhs(v, col, &g);
            }
        }
        (s, dense, rhs)
    }

    /// Textbook dense Cholesky solve (the reference).
    fn dense_solve(a: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
        let n = a.len();
        let mut l = vec![vec![0.0; n]; n];
        for j in 0..n {
            let d = a[j][j] - (0..j).map(|k| l[j][k] * l[j][k]).sum::<f64>();
            l[j][j] = d.sqrt();
            for i in j + 1..n {
                l[i][j] = (a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>()) / l[j][j];
            }
        }
        let mut y = b.to_vec();
        for i in 0..n {
            y[i] = (y[i] - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
        }
        for i in (0..n).rev() {
            y[i] = (y[i] - (i + 1..n).map(|k| l[k][i] * y[k]).sum::<f64>()) / l[i][i];
        }
        y
    }

    fn check_against_dense<const B: usize>(nb: usize, loops: usize, seed: u64) {
        // blocked with the CPU's kernels, blocked with the portable ones, faer's
        for (blocked, portable) in [(true, false), (true, true), (false, false)] {
            let (mut s, dense, rhs) = random_system::<B>(nb, loops, seed, blocked, 2);
            if portable {
                match &mut s.factor {
                    Factorization::Blocked(c) => c.use_portable_kernels(),
                    Factorization::Supernodal(_) => unreachable!(),
                }
            }
            s.factor(|_| 0.0).unwrap();
            let mut x0 = vec![[0.0; B]; nb];
            let mut x1 = vec![[0.0; B]; nb];
            s.solve(2, &mut [&mut x0, &mut x1]);
            for (x, b) in [x0, x1].iter().zip(&rhs) {
                let want = dense_solve(&dense, b);
                let scale = want.iter().map(|v| v.abs()).fold(0.0, f64::max);
                let err = x
                    .iter()
                    .flatten()
                    .zip(&want)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(
                    err <= 1e-12 * scale,
                    "B = {B}, nb = {nb}, blocked = {blocked}, portable = {portable}: error \
                     {err:e} (scale {scale:e})"
                );
            }
        }
    }

    /// Both factorisations against a dense Cholesky, on chains with random loop closures
    /// (sparse to nearly dense factors, every block size the solvers use).
    #[test]
    fn factorisations_agree_with_dense_cholesky() {
        for (seed, (nb, loops)) in [(3, 0), (40, 8), (90, 30), (70, 300), (150, 60)]
            .into_iter()
            .enumerate()
        {
            let seed = seed as u64;
            check_against_dense::<1>(nb, loops, seed);
            check_against_dense::<2>(nb, loops, seed);
            check_against_dense::<3>(nb, loops, seed);
            check_against_dense::<6>(nb, loops, seed);
        }
    }

    /// An indefinite or non-finite matrix is refused, not factorised into NaNs.
    #[test]
    fn blocked_factorisation_refuses_indefinite_and_non_finite_matrices() {
        let (mut s, _, _) = random_system::<3>(50, 20, 7, true, 1);
        assert_eq!(
            s.factor(|d| -2.0 * d),
            Err(SparseError::NotPositiveDefinite)
        );
        let (mut s, _, _) = random_system::<3>(50, 20, 7, true, 1);
        s.add_diagonal(
            17,
            &[[f64::NAN, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        );
        assert_eq!(s.factor(|_| 0.0), Err(SparseError::NotPositiveDefinite));
        // A damping that restores definiteness: factorises again.
        let (mut s, _, _) = random_system::<3>(50, 20, 7, true, 1);
        assert!(s.factor(|d| -2.0 * d).is_err());
        assert!(s.factor(|_| 0.0).is_ok());
    }

    /// The chord solve uses the factor of the matrix before the last assembly, and only a
    /// factor that exists.
    #[test]
    fn chord_solves_use_the_previous_factor() {
        for blocked in [true, false] {
            let (mut s, dense, rhs) = random_system::<3>(40, 15, 11, blocked, 1);
            let mut x = vec![[0.0; 3]; 40];
            assert!(!s.solve_with_previous_factor(&mut x), "no factor yet");
            s.factor(|_| 0.0).unwrap();
            // Assemble another matrix (every diagonal doubled) with the same right-hand side.
            s.clear();
            let (_, dense2, _) = random_system::<3>(40, 15, 11, blocked, 1);
            for v in 0..40 {
                let mut m = [[0.0; 3]; 3];
                for r in 0..3 {
                    m[r][r] = 2.0 * dense2[3 * v + r][3 * v + r];
                    let g = [rhs[0][3 * v], rhs[0][3 * v + 1], rhs[0][3 * v + 2]];
                    s.add_rhs(v, 0, &if r == 0 { g } else { [0.0; 3] });
                }
                s.add_diagonal(v, &m);
            }
            assert!(s.solve_with_previous_factor(&mut x));
            let want = dense_solve(&dense, &rhs[0]);
            let scale = want.iter().map(|v| v.abs()).fold(0.0, f64::max);
            for (a, b) in x.iter().flatten().zip(&want) {
                assert!(
                    (a - b).abs() <= 1e-12 * scale,
                    "blocked = {blocked}: {a} vs {b}"
                );
            }
            // After a failed factorisation there is nothing to reuse.
            assert!(s.factor(|d| -3.0 * d).is_err());
            s.clear();
            assert!(!s.solve_with_previous_factor(&mut x));
        }
    }
}
