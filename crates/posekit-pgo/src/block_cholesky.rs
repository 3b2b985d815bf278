//! A supernodal Cholesky factorisation for block systems with small factors, where faer's
//! general supernodal code spends most of its time on per-supernode overhead.
//!
//! The 2D data sets (intel, M3500, CSAIL) and the initialisation's systems factorise
//! matrices of a few thousand 2×2 or 3×3 blocks: ~1000 supernodes of 3–15 columns, a few
//! million flops in all. faer reaches 2.4 GFlop/s there (M3500's LM system: 9.3 Mflop in
//! 3.8 ms) against 24 GFlop/s on sphere2500's large supernodes; its dense kernels are built
//! for large blocks and every supernode pays for dispatch, index maps and workspace.
//! This module does the same left-looking supernodal algorithm (George and Liu; CHOLMOD's
//! organisation) with every structural step done once per *block* pattern and with plain
//! loops the compiler vectorises:
//!
//! - [`BlockSymbolic`]: the elimination tree of the block graph (postordered by
//!   [`crate::sparse::BlockPattern`]), the block structure of every column of `L`
//!   (children's structures merged), the fundamental supernodes — consecutive block
//!   columns that form a chain with nested structures — and their relaxed amalgamation.
//!   It depends on the block pattern only, so one serves every block size (the
//!   initialisation's 1×1 and 2×2 or 3×3 systems and LM's).
//! - [`BlockCholesky`]: each supernode stored as one dense column-major panel (its own
//!   columns' rows, then the rows below them, `B` per block row); the numeric factorisation
//!   assembles `A` into the panels, applies each earlier supernode's update (`C = X·Yᵀ` in
//!   register tiles shaped by `B`, then scattered through a block-row map), then factorises
//!   the panel, blocked left-looking (the triangular solve of the rows below is fused with
//!   the diagonal block's factorisation). Triangular solves walk the panels forwards and
//!   backwards. The kernels are compiled twice, with and without AVX2 + FMA, and chosen
//!   at run time.
//!
//! Large factors (sphere2500's, torus3D's) stay with faer, whose blocked dense kernels win
//! there; see `sparse.rs` for the switch.

// Matrix code indexes rows and columns: range loops say what they do.
#![allow(clippy::needless_range_loop)]

use crate::sparse::SparseError;

const NONE: usize = usize::MAX;

/// `a·b + c` with one rounding (FMA, where the CPU has it: the kernels below are compiled
/// twice) or two.
trait Madd {
    fn madd(a: f64, b: f64, c: f64) -> f64;
}

/// Separate multiply and add (every target).
struct Plain;
impl Madd for Plain {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// Fused multiply-add (only called inside functions compiled with FMA enabled).
#[cfg(target_arch = "x86_64")]
struct Fused;
#[cfg(target_arch = "x86_64")]
impl Madd for Fused {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

/// Whether the CPU runs the AVX2 + FMA variants.
fn fused_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Relaxed amalgamation: a merged supernode of at most `.0` block columns may hold up to
/// `.1` of its entries as zeros. Merging saves per-update overhead and costs multiply-adds
/// on zeros; tuned on the 2D sets (min of 9 interleaved runs, against these): faer's
/// defaults counted in blocks, [(4, 1), (16, 0.8), (48, 0.1), (∞, 0.05)], 3–8 % slower;
/// [(8, 1), (16, 0.5), (32, 0.2), (∞, 0.1)] 6–10 %; no merging 1–5 %.
const RELAX: [(usize, f64); 4] = [(2, 1.0), (4, 0.5), (16, 0.2), (usize::MAX, 0.05)];

/// The supernodal structure of the Cholesky factor of a block pattern (block level: the
/// same for every block size).
#[derive(Clone, Debug)]
pub(crate) struct BlockSymbolic {
    /// Supernode `s` holds the block columns `first[s]..first[s + 1]`.
    first: Vec<usize>,
    /// The block rows below supernode `s`'s own columns: `rows[row_ptr[s]..row_ptr[s + 1]]`,
    /// sorted.
    row_ptr: Vec<usize>,
    rows: Vec<usize>,
    /// The supernode of every block column.
    supernode_of: Vec<usize>,
}

impl BlockSymbolic {
    /// The structure for the lower block pattern `brow[bptr[q]..bptr[q + 1]]` (the block
    /// rows `> q` of block column `q`, sorted, in elimination order) over `nb` columns.
    pub(crate) fn new(nb: usize, bptr: &[usize], brow: &[usize]) -> Self {
        let parent = elimination_tree(nb, bptr, brow);
        // Children lists.
        let mut child_start = vec![0usize; nb + 1];
        for &p in &parent {
            if p != NONE {
                child_start[p + 1] += 1;
            }
        }
        for p in 0..nb {
            child_start[p + 1] += child_start[p];
        }
        let mut fill = child_start.clone();
        let mut children = vec![0usize; child_start[nb]];
        for (c, &p) in parent.iter().enumerate() {
            if p != NONE {
                children[fill[p]] = c;
                fill[p] += 1;
            }
        }
        // Column structures of L (strictly below the diagonal): struct(j) = A's column j ∪
        // the children's structures without j.
        let mut col_ptr = vec![0usize; nb + 1];
        let mut col_rows: Vec<usize> = Vec::with_capacity(2 * brow.len());
        let mut mark = vec![NONE; nb];
        for j in 0..nb {
            let start = col_rows.len();
            mark[j] = j;
            for &p in &brow[bptr[j]..bptr[j + 1]] {
                mark[p] = j;
                col_rows.push(p);
            }
            for &c in &children[child_start[j]..child_start[j + 1]] {
                for t in col_ptr[c]..col_ptr[c + 1] {
                    let p = col_rows[t];
                    if mark[p] != j {
                        mark[p] = j;
                        col_rows.push(p);
                    }
                }
            }
            col_rows[start..].sort_unstable();
            col_ptr[j + 1] = col_rows.len();
        }
        // Fundamental supernodes: j joins j − 1's when j is its parent and struct(j − 1) =
        // {j} ∪ struct(j) (equal counts suffice: the parent's structure contains the rest).
        let count = |j: usize| col_ptr[j + 1] - col_ptr[j];
        let mut fundamental = Vec::new();
        for j in 0..nb {
            if !(j > 0 && parent[j - 1] == j && count(j - 1) == count(j) + 1) {
                fundamental.push(j);
            }
        }
        fundamental.push(nb);
        // Relaxed amalgamation (Ashcraft and Grimes; CHOLMOD's and faer's rule): a
        // supernode whose last column's parent is the next column merges into the
        // supernode that follows, storing some zeros, if the merged one stays small or
        // mostly nonzero. Fewer, larger supernodes: fewer updates, longer loops. Walking
        // backwards, `group_*` describe the group that starts right after s (its block
        // columns, stored zeros, and block rows below it: those of its last column).
        let nf = fundamental.len() - 1;
        let mut starts_group = vec![true; nf];
        let (mut group_cols, mut group_zeros, mut group_below) = (0usize, 0usize, 0usize);
        for s in (0..nf).rev() {
            let (f, e) = (fundamental[s], fundamental[s + 1]);
            let (w, below) = (e - f, count(e - 1));
            if s + 1 < nf && parent[e - 1] == e {
                let zeros = group_zeros + w * (group_cols + group_below - below);
                let merged = w + group_cols;
                let entries = merged * (merged + 1) / 2 + merged * group_below;
                if RELAX.iter().any(|&(size, fraction)| {
                    merged <= size && zeros as f64 <= fraction * entries as f64
                }) {
                    starts_group[s + 1] = false;
                    group_cols = merged;
                    group_zeros = zeros;
                    continue;
                }
            }
            (group_cols, group_zeros, group_below) = (w, 0, below);
        }
        let mut first = Vec::new();
        let mut supernode_of = vec![0usize; nb];
        for s in 0..nf {
            if starts_group[s] {
                first.push(fundamental[s]);
            }
            for j in fundamental[s]..fundamental[s + 1] {
                supernode_of[j] = first.len() - 1;
            }
        }
        first.push(nb);
        let ns = first.len() - 1;
        let mut row_ptr = Vec::with_capacity(ns + 1);
        row_ptr.push(0);
        let mut rows = Vec::new();
        for s in 0..ns {
            let last = first[s + 1] - 1;
            rows.extend_from_slice(&col_rows[col_ptr[last]..col_ptr[last + 1]]);
            row_ptr.push(rows.len());
        }
        Self {
            first,
            row_ptr,
            rows,
            supernode_of,
        }
    }

    /// The number of supernodes.
    pub(crate) fn len(&self) -> usize {
        self.first.len() - 1
    }

    /// The multiply-adds of a numeric factorisation with `b × b` blocks (panels and
    /// updates, as [`BlockCholesky`] does them: the stored zeros included).
    pub(crate) fn multiply_adds(&self, b: usize) -> f64 {
        let mut total = 0.0;
        for s in 0..self.len() {
            let w = (self.first[s + 1] - self.first[s]) as f64;
            let below = self.below(s);
            let p = below.len();
            let b = b as f64;
            total += (w * b) * (w * b) * ((w + p as f64) * b) / 2.0;
            for (k1, k2) in self.update_runs(s) {
                total += ((p - k1) * (k2 - k1)) as f64 * w * b * b * b;
            }
        }
        total
    }

    /// Supernode `s`'s updates, one per run `k1..k2` of its rows below that lie in one
    /// supernode's columns (the order [`BlockCholesky`] applies them in).
    fn update_runs(&self, s: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        let below = self.below(s);
        let mut k1 = 0;
        core::iter::from_fn(move || {
            let t = self.supernode_of[*below.get(k1)?];
            let k2 = k1
                + below[k1..]
                    .iter()
                    .take_while(|&&r| self.supernode_of[r] == t)
                    .count();
            let run = (k1, k2);
            k1 = k2;
            Some(run)
        })
    }

    fn below(&self, s: usize) -> &[usize] {
        &self.rows[self.row_ptr[s]..self.row_ptr[s + 1]]
    }
}

/// The elimination tree of the lower block pattern `brow[bptr[q]..bptr[q + 1]]` (block rows
/// `> q` of column `q`): `parent[q]`, `NONE` for roots (Liu's algorithm with path
/// compression).
pub(crate) fn elimination_tree(nb: usize, bptr: &[usize], brow: &[usize]) -> Vec<usize> {
    // Rows of the lower pattern: row p lists the columns q < p with a block (p, q).
    let mut row_start = vec![0usize; nb + 1];
    for &p in brow {
        row_start[p + 1] += 1;
    }
    for p in 0..nb {
        row_start[p + 1] += row_start[p];
    }
    let mut fill = row_start.clone();
    let mut row_cols = vec![0usize; brow.len()];
    for q in 0..nb {
        for &p in &brow[bptr[q]..bptr[q + 1]] {
            row_cols[fill[p]] = q;
            fill[p] += 1;
        }
    }
    let mut parent = vec![NONE; nb];
    let mut ancestor = vec![NONE; nb];
    for k in 0..nb {
        for &q in &row_cols[row_start[k]..row_start[k + 1]] {
            let mut i = q;
            while ancestor[i] != NONE && ancestor[i] != k {
                let next = ancestor[i];
                ancestor[i] = k;
                i = next;
            }
            if ancestor[i] == NONE {
                ancestor[i] = k;
                parent[i] = k;
            }
        }
    }
    parent
}

/// A postorder of the forest `parent` (`NONE` for roots): `order[k]` is the k-th node, every
/// subtree is contiguous and ends with its root, children in increasing order. Eliminating
/// in this order leaves the factor's fill unchanged and makes chains of the tree
/// consecutive columns, which supernodes need.
pub(crate) fn postorder(parent: &[usize]) -> Vec<usize> {
    let n = parent.len();
    // Children lists (increasing order), then an explicit-stack depth-first search.
    let mut head = vec![NONE; n];
    let mut next = vec![NONE; n];
    for c in (0..n).rev() {
        if parent[c] != NONE {
            next[c] = head[parent[c]];
            head[parent[c]] = c;
        }
    }
    let mut order = Vec::with_capacity(n);
    let mut stack = Vec::new();
    for root in 0..n {
        if parent[root] != NONE {
            continue;
        }
        stack.push(root);
        while let Some(&v) = stack.last() {
            let c = head[v];
            if c == NONE {
                stack.pop();
                order.push(v);
            } else {
                head[v] = next[c];
                stack.push(c);
            }
        }
    }
    order
}

/// Columns of a panel factorised together (one [`subtract_product_lower`] per group),
/// rounded down to whole blocks.
const PANEL_COLUMNS: usize = 8;

/// Cholesky of a supernode's panel (`w` columns, `ld` rows, column-major, already updated by
/// every descendant): blocked left-looking — each group of [`PANEL_COLUMNS`] columns first
/// receives the product of the columns before it, then is factorised column by column;
/// the rows below the diagonal block are solved along (L₂₁ = A₂₁ L₁₁⁻ᵀ).
#[inline(always)]
fn factor_panel<A: Madd, const B: usize>(
    panel: &mut [f64],
    inv_diag: &mut [f64],
    w: usize,
    ld: usize,
) -> Result<(), SparseError> {
    let group = (PANEL_COLUMNS / B).max(1) * B;
    for j0 in (0..w).step_by(group) {
        let nb = group.min(w - j0);
        let (done, rest) = panel.split_at_mut(j0 * ld);
        if j0 > 0 {
            let x = &done[j0..];
            subtract_product_lower::<A, B>(&mut rest[j0..], ld, ld - j0, nb, x, ld, x, ld, j0);
        }
        for j in j0..j0 + nb {
            let (left, col) = rest.split_at_mut((j - j0) * ld);
            let col = &mut col[j..ld];
            for k in j0..j {
                let src = &left[(k - j0) * ld + j..(k - j0 + 1) * ld];
                let l_jk = src[0];
                for (x, &y) in col.iter_mut().zip(src) {
                    *x = A::madd(-l_jk, y, *x);
                }
            }
            let pivot = col[0];
            if !(pivot > 0.0 && pivot.is_finite()) {
                return Err(SparseError::NotPositiveDefinite);
            }
            let diag = pivot.sqrt();
            col[0] = diag;
            let inv = 1.0 / diag;
            inv_diag[j] = inv;
            for x in &mut col[1..] {
                *x *= inv;
            }
        }
    }
    Ok(())
}

/// `C[i, j] −= Σ_l X[i, l]·Y[j, l]` for the `m × n` column-major `C` (leading dimension
/// `ldc`), `X[i, l] = x[i + l·ldx]`, `Y[j, l] = y[j + l·ldy]`, `l < kdim`, on the tiles that
/// reach the lower triangle (`i ≥ j`; entries above it in a tile that crosses the diagonal
/// are updated too, and never read). `m` and `n` are multiples of `B`.
///
/// Register tiles: `R × C` accumulators, one load of X's `R` rows and `C` broadcasts of Y
/// per `R·C` multiply-adds (column axpys need a load and a store of C per multiply-add).
/// The shapes follow the block size, so that every row and column count is a whole number
/// of tiles: `C` divides `B` and the smallest row tile divides every `m − j₀`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn subtract_product_lower<A: Madd, const B: usize>(
    c: &mut [f64],
    ldc: usize,
    m: usize,
    n: usize,
    x: &[f64],
    ldx: usize,
    y: &[f64],
    ldy: usize,
    kdim: usize,
) {
    let args = (c, ldc, m, n, x, ldx, y, ldy, kdim);
    match B {
        1 => tiled::<A, 1, 8, 4, 1>(args),
        2 => tiled::<A, 2, 8, 4, 2>(args),
        4 => tiled::<A, 4, 8, 4, 4>(args),
        _ if B.is_multiple_of(3) => tiled::<A, 3, 12, 6, 3>(args),
        _ => tiled::<A, 1, 8, 4, 1>(args),
    }
}

type ProductArgs<'a> = (
    &'a mut [f64],
    usize,
    usize,
    usize,
    &'a [f64],
    usize,
    &'a [f64],
    usize,
    usize,
);

/// [`subtract_product_lower`] with column tiles of `C` and row tiles of `R1`, `R2` or `R3`
/// (the largest that fits; `C` divides `n`, `R3` divides `m − j₀` for every tile column j₀).
#[inline(always)]
fn tiled<A: Madd, const C: usize, const R1: usize, const R2: usize, const R3: usize>(
    (c, ldc, m, n, x, ldx, y, ldy, kdim): ProductArgs<'_>,
) {
    debug_assert!(n.is_multiple_of(C));
    for j0 in (0..n).step_by(C) {
        let mut i0 = j0;
        while i0 < m {
            let left = m - i0;
            i0 += if left >= R1 {
                tile::<A, R1, C>(c, ldc, i0, j0, x, ldx, y, ldy, kdim)
            } else if left >= R2 {
                tile::<A, R2, C>(c, ldc, i0, j0, x, ldx, y, ldy, kdim)
            } else if left >= R3 {
                tile::<A, R3, C>(c, ldc, i0, j0, x, ldx, y, ldy, kdim)
            } else {
                // Not reached for the shapes above; exact for any shape all the same.
                for i in i0..m {
                    for jj in 0..C {
                        let mut sum = 0.0;
                        for l in 0..kdim {
                            sum = A::madd(x[i + l * ldx], y[j0 + jj + l * ldy], sum);
                        }
                        c[i + (j0 + jj) * ldc] -= sum;
                    }
                }
                left
            };
        }
    }
}

/// One `R × C` tile of [`subtract_product_lower`] at rows `i0..`, columns `j0..`; returns `R`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn tile<A: Madd, const R: usize, const C: usize>(
    c: &mut [f64],
    ldc: usize,
    i0: usize,
    j0: usize,
    x: &[f64],
    ldx: usize,
    y: &[f64],
    ldy: usize,
    kdim: usize,
) -> usize {
    let mut acc = [[0.0f64; R]; C];
    for l in 0..kdim {
        let xl: &[f64; R] = x[i0 + l * ldx..i0 + l * ldx + R].try_into().unwrap();
        let yl: &[f64; C] = y[j0 + l * ldy..j0 + l * ldy + C].try_into().unwrap();
        for jj in 0..C {
            for ii in 0..R {
                acc[jj][ii] = A::madd(xl[ii], yl[jj], acc[jj][ii]);
            }
        }
    }
    for jj in 0..C {
        let at = i0 + (j0 + jj) * ldc;
        let cc: &mut [f64; R] = (&mut c[at..at + R]).try_into().unwrap();
        for ii in 0..R {
            cc[ii] -= acc[jj][ii];
        }
    }
    R
}

/// `Σ aᵢ bᵢ` over the shorter length, in eight interleaved partial sums (one chain of
/// dependent multiply-adds would wait on each one's latency; the compiler may not
/// reassociate a float sum by itself).
#[inline(always)]
fn dot<A: Madd>(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let (ac, bc) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for k in 0..8 {
            acc[k] = A::madd(x[k], y[k], acc[k]);
        }
    }
    let mut tail = 0.0;
    for (&x, &y) in ar.iter().zip(br) {
        tail = A::madd(x, y, tail);
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// The numeric factor `L` (`H = L Lᵀ`) over a [`BlockSymbolic`], with `B × B` blocks and the
/// scalar unknowns of block `q` at `qB .. qB + B` (elimination order).
pub(crate) struct BlockCholesky<const B: usize> {
    symbolic: BlockSymbolic,
    /// Supernode `s`'s panel: `values[val_ptr[s]..val_ptr[s + 1]]`, column-major with
    /// leading dimension `ld(s)` = (own block columns + block rows below) · B.
    val_ptr: Vec<usize>,
    values: Vec<f64>,
    /// The local block row of every block row of the supernode being assembled.
    map: Vec<usize>,
    /// The update `X·Yᵀ` of one descendant, column-major.
    update: Vec<f64>,
    /// Per supernode: the next supernode it updates (linked lists headed by `head`) and
    /// the position in its block rows where that supernode's rows begin.
    head: Vec<usize>,
    next: Vec<usize>,
    cursor: Vec<usize>,
    /// Gathered rows below a supernode in the solves.
    gathered: Vec<f64>,
    /// 1 / L[k, k] (the solves multiply: a division in their dependent chains costs ~4
    /// multiply-adds).
    inv_diag: Vec<f64>,
    /// Whether the AVX2 + FMA variants of the kernels run on this CPU.
    fused: bool,
    /// Whether `values` holds the factor of the last matrix (the last factorisation
    /// succeeded).
    factored: bool,
}

impl<const B: usize> BlockCholesky<B> {
    /// The factor's storage and scratch for `symbolic`.
    pub(crate) fn new(symbolic: BlockSymbolic) -> Self {
        let ns = symbolic.len();
        let mut val_ptr = Vec::with_capacity(ns + 1);
        val_ptr.push(0);
        let (mut max_update, mut max_below) = (0, 0);
        for s in 0..ns {
            let w = symbolic.first[s + 1] - symbolic.first[s];
            let below = symbolic.below(s);
            let p = below.len();
            val_ptr.push(val_ptr[s] + (w + p) * w * B * B);
            max_below = max_below.max(p * B);
            // s's updates: (rows from the run on) × (the run).
            for (k1, k2) in symbolic.update_runs(s) {
                max_update = max_update.max((p - k1) * (k2 - k1) * B * B);
            }
        }
        let nb = symbolic.supernode_of.len();
        Self {
            values: vec![0.0; val_ptr[ns]],
            val_ptr,
            map: vec![0; nb],
            update: vec![0.0; max_update],
            head: vec![NONE; ns],
            next: vec![NONE; ns],
            cursor: vec![0; ns],
            gathered: vec![0.0; max_below],
            inv_diag: vec![0.0; nb * B],
            fused: fused_available(),
            factored: false,
            symbolic,
        }
    }

    /// Runs the portable kernels from now on (tests: the CPU picks the fused ones).
    #[cfg(test)]
    pub(crate) fn use_portable_kernels(&mut self) {
        self.fused = false;
    }

    /// Whether the last factorisation succeeded.
    pub(crate) fn is_factored(&self) -> bool {
        self.factored
    }

    /// The number of values of the factor.
    pub(crate) fn len_val(&self) -> usize {
        self.values.len()
    }

    /// (first scalar column, width, leading dimension) of supernode `s`.
    fn shape(&self, s: usize) -> (usize, usize, usize) {
        let sym = &self.symbolic;
        let w = (sym.first[s + 1] - sym.first[s]) * B;
        let ld = w + (sym.row_ptr[s + 1] - sym.row_ptr[s]) * B;
        (sym.first[s] * B, w, ld)
    }

    /// Factorises the symmetric matrix whose lower triangle is the compressed-column
    /// `(col_ptr, row_idx, values)` (scalar, elimination order, rows sorted within the
    /// pattern of the symbolic structure).
    pub(crate) fn factor(
        &mut self,
        col_ptr: &[usize],
        row_idx: &[usize],
        a: &[f64],
    ) -> Result<(), SparseError> {
        self.factored = false;
        #[cfg(target_arch = "x86_64")]
        if self.fused {
            #[target_feature(enable = "avx2,fma")]
            fn fused<const B: usize>(
                f: &mut BlockCholesky<B>,
                col_ptr: &[usize],
                row_idx: &[usize],
                a: &[f64],
            ) -> Result<(), SparseError> {
                f.factor_with::<Fused>(col_ptr, row_idx, a)
            }
            // SAFETY: the CPU has AVX2 and FMA (`fused_available`).
            unsafe { fused(self, col_ptr, row_idx, a) }?;
        } else {
            self.factor_with::<Plain>(col_ptr, row_idx, a)?;
        }
        #[cfg(not(target_arch = "x86_64"))]
        self.factor_with::<Plain>(col_ptr, row_idx, a)?;
        self.factored = true;
        Ok(())
    }

    #[inline(always)]
    fn factor_with<A: Madd>(
        &mut self,
        col_ptr: &[usize],
        row_idx: &[usize],
        a: &[f64],
    ) -> Result<(), SparseError> {
        let ns = self.symbolic.len();
        self.head.fill(NONE);
        for s in 0..ns {
            let (c0, w, ld) = self.shape(s);
            let (v0, v1) = (self.val_ptr[s], self.val_ptr[s + 1]);
            // Local block rows: own block columns first, then the rows below.
            let sym = &self.symbolic;
            let own = sym.first[s];
            for (t, q) in (own..sym.first[s + 1]).enumerate() {
                self.map[q] = t;
            }
            let wb = w / B;
            for (t, &p) in sym.below(s).iter().enumerate() {
                self.map[p] = wb + t;
            }
            // Assemble A's columns.
            let panel = &mut self.values[v0..v1];
            panel.fill(0.0);
            for c in 0..w {
                let col = &mut panel[c * ld..(c + 1) * ld];
                for k in col_ptr[c0 + c]..col_ptr[c0 + c + 1] {
                    let r = row_idx[k];
                    col[self.map[r / B] * B + r % B] = a[k];
                }
            }
            // Updates from the descendants whose rows reach this supernode's columns.
            let mut d = core::mem::replace(&mut self.head[s], NONE);
            while d != NONE {
                let next_d = self.next[d];
                self.apply_update::<A>(d, s);
                d = next_d;
            }
            // The panel itself.
            factor_panel::<A, B>(
                &mut self.values[v0..v1],
                &mut self.inv_diag[c0..c0 + w],
                w,
                ld,
            )?;
            // s updates the supernode of its first row below next.
            if let Some(&p) = self.symbolic.below(s).first() {
                let t = self.symbolic.supernode_of[p];
                self.cursor[s] = 0;
                self.next[s] = self.head[t];
                self.head[t] = s;
            }
        }
        Ok(())
    }

    /// Subtracts descendant `d`'s contribution `X·Yᵀ` from supernode `s`'s panel (`Y`: `d`'s
    /// rows in `s`'s columns, `X`: those and every row of `d` below them), then moves `d` on
    /// to the next supernode it updates.
    #[inline(always)]
    fn apply_update<A: Madd>(&mut self, d: usize, s: usize) {
        let (_, wd, ldd) = self.shape(d);
        let (c0, _, lds) = self.shape(s);
        let sym = &self.symbolic;
        let rows_d = sym.below(d);
        let end = sym.first[s + 1];
        let k1 = self.cursor[d];
        let mut k2 = k1;
        while k2 < rows_d.len() && rows_d[k2] < end {
            k2 += 1;
        }
        // Scalar extents: m rows of X (from d's local row r1), k columns of Y.
        let r1 = wd + k1 * B;
        let m = ldd - r1;
        let k = (k2 - k1) * B;
        let xd = &self.values[self.val_ptr[d]..self.val_ptr[d + 1]];
        let c = &mut self.update[..m * k];
        // C = −X·Yᵀ (lower part: C's rows are d's rows from r1 on, its columns the first k
        // of them).
        c.fill(0.0);
        let x = &xd[r1..];
        subtract_product_lower::<A, B>(c, m, m, k, x, ldd, x, ldd, wd);
        // Scatter through the block-row map.
        let panel = &mut self.values[self.val_ptr[s]..self.val_ptr[s + 1]];
        let nblocks = rows_d.len() - k1;
        for jb in 0..k2 - k1 {
            let tcol = (rows_d[k1 + jb] * B - c0) * lds;
            for cc in 0..B {
                let j = jb * B + cc;
                let cj = &c[j * m..(j + 1) * m];
                let target = &mut panel[tcol + cc * lds..tcol + (cc + 1) * lds];
                for ib in jb..nblocks {
                    let tr = self.map[rows_d[k1 + ib]] * B;
                    for r in 0..B {
                        target[tr + r] += cj[ib * B + r];
                    }
                }
            }
        }
        // On to the supernode of d's next row below s.
        if k2 < rows_d.len() {
            let t = sym.supernode_of[rows_d[k2]];
            self.cursor[d] = k2;
            self.next[d] = self.head[t];
            self.head[t] = d;
        }
    }

    /// `x ← (L Lᵀ)⁻¹ x` for the `ncols` columns of `x` (`n` = the scalar dimension each).
    pub(crate) fn solve_in_place(&mut self, x: &mut [f64], ncols: usize) {
        #[cfg(target_arch = "x86_64")]
        if self.fused {
            #[target_feature(enable = "avx2,fma")]
            fn fused<const B: usize>(f: &mut BlockCholesky<B>, x: &mut [f64], ncols: usize) {
                f.solve_with::<Fused>(x, ncols);
            }
            // SAFETY: the CPU has AVX2 and FMA (`fused_available`).
            return unsafe { fused(self, x, ncols) };
        }
        self.solve_with::<Plain>(x, ncols);
    }

    #[inline(always)]
    fn solve_with<A: Madd>(&mut self, x: &mut [f64], ncols: usize) {
        let n = self.symbolic.supernode_of.len() * B;
        let ns = self.symbolic.len();
        for xc in x.chunks_exact_mut(n).take(ncols) {
            // L y = b: each panel's own rows, then its rows below.
            for s in 0..ns {
                let (c0, w, ld) = self.shape(s);
                let panel = &self.values[self.val_ptr[s]..self.val_ptr[s + 1]];
                let below = &mut self.gathered[..ld - w];
                below.fill(0.0);
                for j in 0..w {
                    let col = &panel[j * ld..(j + 1) * ld];
                    let xj = xc[c0 + j] * self.inv_diag[c0 + j];
                    xc[c0 + j] = xj;
                    for i in j + 1..w {
                        xc[c0 + i] = A::madd(-col[i], xj, xc[c0 + i]);
                    }
                    for (g, &l) in below.iter_mut().zip(&col[w..]) {
                        *g = A::madd(l, xj, *g);
                    }
                }
                for (t, &p) in self.symbolic.below(s).iter().enumerate() {
                    for r in 0..B {
                        xc[p * B + r] -= below[t * B + r];
                    }
                }
            }
            // Lᵀ x = y, backwards.
            for s in (0..ns).rev() {
                let (c0, w, ld) = self.shape(s);
                let panel = &self.values[self.val_ptr[s]..self.val_ptr[s + 1]];
                let below = &mut self.gathered[..ld - w];
                for (t, &p) in self.symbolic.below(s).iter().enumerate() {
                    below[t * B..(t + 1) * B].copy_from_slice(&xc[p * B..(p + 1) * B]);
                }
                for j in (0..w).rev() {
                    let col = &panel[j * ld..(j + 1) * ld];
                    let sum = xc[c0 + j]
                        - dot::<A>(&col[w..], below)
                        - dot::<A>(&col[j + 1..w], &xc[c0 + j + 1..c0 + w]);
                    xc[c0 + j] = sum * self.inv_diag[c0 + j];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// A random lower block pattern (a chain plus random pairs), sorted and deduplicated.
    fn random_pattern(nb: usize, extra: usize, seed: u64) -> (Vec<usize>, Vec<usize>) {
        let mut rng = Rng::new(seed);
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); nb];
        for q in 1..nb {
            if rng.uniform() < 0.8 {
                cols[q - 1].push(q);
            }
        }
        for _ in 0..extra {
            let (a, b) = (rng.below(nb), rng.below(nb));
            if a != b {
                cols[a.min(b)].push(a.max(b));
            }
        }
        let mut bptr = vec![0];
        let mut brow = Vec::new();
        for c in &mut cols {
            c.sort_unstable();
            c.dedup();
            brow.extend_from_slice(c);
            bptr.push(brow.len());
        }
        (bptr, brow)
    }

    /// The block pattern of `L` by dense symbolic elimination (the reference).
    fn dense_fill(nb: usize, bptr: &[usize], brow: &[usize]) -> Vec<Vec<bool>> {
        let mut l = vec![vec![false; nb]; nb];
        for q in 0..nb {
            for &p in &brow[bptr[q]..bptr[q + 1]] {
                l[p][q] = true;
            }
        }
        for j in 0..nb {
            let rows: Vec<usize> = (j + 1..nb).filter(|&i| l[i][j]).collect();
            for &a in &rows {
                for &b in &rows {
                    if a > b {
                        l[a][b] = true;
                    }
                }
            }
        }
        l
    }

    #[test]
    fn elimination_tree_postorder_and_supernodes_match_dense_elimination() {
        for (seed, (nb, extra)) in [(1, 0), (30, 10), (80, 40), (120, 400), (200, 150)]
            .into_iter()
            .enumerate()
        {
            let (bptr, brow) = random_pattern(nb, extra, seed as u64);
            let fill = dense_fill(nb, &bptr, &brow);
            // parent(j) = the first row below j in column j of L.
            let parent = elimination_tree(nb, &bptr, &brow);
            for j in 0..nb {
                let want = (j + 1..nb).find(|&i| fill[i][j]).unwrap_or(NONE);
                assert_eq!(parent[j], want, "parent of {j}");
            }
            // A postorder: a permutation with every node after its descendants, every
            // subtree contiguous.
            let order = postorder(&parent);
            let mut rank = vec![NONE; nb];
            for (k, &v) in order.iter().enumerate() {
                assert_eq!(rank[v], NONE);
                rank[v] = k;
            }
            let mut size = vec![1usize; nb];
            for j in 0..nb {
                if parent[j] != NONE {
                    size[parent[j]] += size[j];
                }
            }
            for j in 0..nb {
                if parent[j] != NONE {
                    assert!(rank[j] < rank[parent[j]]);
                    assert!(rank[parent[j]] - rank[j] < size[parent[j]]);
                }
            }
            // Every nonzero of L lies in its supernode's panel: own columns, or a row
            // listed below them.
            let sym = BlockSymbolic::new(nb, &bptr, &brow);
            for j in 0..nb {
                let s = sym.supernode_of[j];
                assert!(sym.first[s] <= j && j < sym.first[s + 1]);
                for i in j + 1..nb {
                    if fill[i][j] {
                        assert!(
                            i < sym.first[s + 1] || sym.below(s).contains(&i),
                            "L[{i}, {j}] outside supernode {s}"
                        );
                    }
                }
                let below = sym.below(s);
                assert!(below.windows(2).all(|w| w[0] < w[1]));
                assert!(below.iter().all(|&i| i >= sym.first[s + 1]));
            }
        }
    }
}
