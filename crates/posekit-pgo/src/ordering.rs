//! Fill-reducing orderings of the block graph: approximate minimum degree (faer's AMD) and
//! a nested dissection on top of it.
//!
//! Pose graphs of surfaces and volumes (sphere2500, torus3D, grids) are mesh-like: their
//! Cholesky factors fill in like those of 2D or 3D grids, for which nested dissection — order
//! two halves first, the separator between them last, recursively — is asymptotically
//! optimal and in practice needs fewer flops than minimum degree. The separators here come
//! from breadth-first level structures (George and Liu's automatic nested dissection):
//! from a pseudo-peripheral vertex, the level that splits the vertices most evenly among the
//! few smallest near the middle, trimmed to its vertices that touch both sides. Parts below
//! [`LEAF`] vertices are ordered by AMD. Which of the two orderings is used is decided by
//! counting the factor's flops for both (a cheap symbolic pass; nested dissection is only
//! tried where AMD's factor is dense per vertex, as on meshes), see
//! [`crate::sparse::BlockPattern::new`].

// Matrix code indexes rows and columns: range loops say what they do.
#![allow(clippy::needless_range_loop)]

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::amd;
use faer::sparse::SymbolicSparseColMatRef;

/// Parts at most this large are ordered by AMD.
const LEAF: usize = 200;

/// A symmetric graph in compressed form: the neighbours of v are `idx[ptr[v]..ptr[v + 1]]`
/// (sorted, no duplicates, no self-loops).
#[derive(Clone, Debug)]
pub(crate) struct Graph {
    pub ptr: Vec<usize>,
    pub idx: Vec<usize>,
}

impl Graph {
    /// The graph of the pairs (a ≠ b; duplicates allowed).
    pub(crate) fn new(n: usize, pairs: &[(usize, usize)]) -> Self {
        let (ptr, idx) =
            compressed_columns(n, || pairs.iter().flat_map(|&(a, b)| [(a, b), (b, a)]));
        Self { ptr, idx }
    }

    pub(crate) fn len(&self) -> usize {
        self.ptr.len() - 1
    }

    fn neighbours(&self, v: usize) -> &[usize] {
        &self.idx[self.ptr[v]..self.ptr[v + 1]]
    }
}

/// The compressed columns of `n` columns holding the `(column, row)` entries that
/// `entries()` yields (it is called twice: counts, then fill): every column's rows sorted,
/// duplicates merged.
pub(crate) fn compressed_columns<I: Iterator<Item = (usize, usize)>>(
    n: usize,
    entries: impl Fn() -> I,
) -> (Vec<usize>, Vec<usize>) {
    let mut ptr = vec![0usize; n + 1];
    for (c, _) in entries() {
        ptr[c + 1] += 1;
    }
    for c in 0..n {
        ptr[c + 1] += ptr[c];
    }
    let mut fill = ptr.clone();
    let mut idx = vec![0usize; ptr[n]];
    for (c, r) in entries() {
        idx[fill[c]] = r;
        fill[c] += 1;
    }
    let mut out_ptr = vec![0usize; n + 1];
    let mut w = 0;
    for c in 0..n {
        idx[ptr[c]..ptr[c + 1]].sort_unstable();
        let start = w;
        let mut last = usize::MAX;
        for k in ptr[c]..ptr[c + 1] {
            if idx[k] != last {
                last = idx[k];
                idx[w] = last;
                w += 1;
            }
        }
        out_ptr[c] = start;
    }
    out_ptr[n] = w;
    idx.truncate(w);
    (out_ptr, idx)
}

/// AMD: the elimination order (`order[k]` = the vertex eliminated k-th), or `None` if faer
/// could not allocate.
pub(crate) fn amd(g: &Graph) -> Option<Vec<usize>> {
    let n = g.len();
    if n == 0 {
        return Some(Vec::new());
    }
    let a = SymbolicSparseColMatRef::new_checked(n, n, &g.ptr, None, &g.idx);
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    let req = amd::order_scratch::<usize>(n, g.idx.len());
    let mut mem = MemBuffer::try_new(req).ok()?;
    amd::order(
        &mut perm,
        &mut perm_inv,
        a,
        amd::Control::default(),
        MemStack::new(&mut mem),
    )
    .ok()?;
    Some(perm)
}

/// Nested dissection with AMD on the leaves: the elimination order.
pub(crate) fn nested_dissection(g: &Graph) -> Option<Vec<usize>> {
    let n = g.len();
    let mut order = Vec::with_capacity(n);
    // part[v]: the id of the part v currently belongs to; parts are processed from a stack.
    let mut part = vec![0usize; n];
    let mut next_part = 1;
    let mut level = vec![usize::MAX; n];
    let mut local = vec![usize::MAX; n];
    // (part id, vertices, separator to emit after the part's children)
    enum Task {
        Split(usize, Vec<usize>),
        Emit(Vec<usize>),
    }
    let mut stack = vec![Task::Split(0, (0..n).collect())];
    while let Some(task) = stack.pop() {
        let (pid, verts) = match task {
            Task::Emit(sep) => {
                order.extend(sep);
                continue;
            }
            Task::Split(pid, verts) => (pid, verts),
        };
        if verts.len() <= LEAF {
            order.extend(amd_subgraph(g, &verts, &part, pid, &mut local)?);
            continue;
        }
        match bisect(g, &verts, &part, pid, &mut level) {
            None => order.extend(amd_subgraph(g, &verts, &part, pid, &mut local)?),
            Some((a, b, sep)) => {
                let (pa, pb) = (next_part, next_part + 1);
                next_part += 2;
                for &v in &a {
                    part[v] = pa;
                }
                for &v in &b {
                    part[v] = pb;
                }
                for &v in &sep {
                    part[v] = usize::MAX;
                }
                stack.push(Task::Emit(sep));
                stack.push(Task::Split(pb, b));
                stack.push(Task::Split(pa, a));
            }
        }
    }
    debug_assert_eq!(order.len(), n);
    Some(order)
}

/// AMD on the subgraph induced by `verts` (those with `part[v] == pid`).
fn amd_subgraph(
    g: &Graph,
    verts: &[usize],
    part: &[usize],
    pid: usize,
    local: &mut [usize],
) -> Option<Vec<usize>> {
    for (k, &v) in verts.iter().enumerate() {
        local[v] = k;
    }
    let mut ptr = Vec::with_capacity(verts.len() + 1);
    let mut idx = Vec::new();
    ptr.push(0);
    for &v in verts {
        let start = idx.len();
        for &u in g.neighbours(v) {
            if part[u] == pid {
                idx.push(local[u]);
            }
        }
        idx[start..].sort_unstable();
        ptr.push(idx.len());
    }
    let sub = Graph { ptr, idx };
    let o = amd(&sub)?;
    Some(o.into_iter().map(|k| verts[k]).collect())
}

/// BFS from `start` within the part; fills `level` for the reached vertices and returns them
/// in BFS order with the number of levels.
fn bfs(
    g: &Graph,
    start: usize,
    part: &[usize],
    pid: usize,
    level: &mut [usize],
    reached: &mut Vec<usize>,
) -> usize {
    reached.clear();
    level[start] = 0;
    reached.push(start);
    let mut head = 0;
    let mut depth = 0;
    while head < reached.len() {
        let v = reached[head];
        head += 1;
        let lv = level[v];
        depth = depth.max(lv + 1);
        for &u in g.neighbours(v) {
            if part[u] == pid && level[u] == usize::MAX {
                level[u] = lv + 1;
                reached.push(u);
            }
        }
    }
    depth
}

/// A vertex separator of the part: `(A, B, S)`, or `None` when no useful split exists.
fn bisect(
    g: &Graph,
    verts: &[usize],
    part: &[usize],
    pid: usize,
    level: &mut [usize],
) -> Option<(Vec<usize>, Vec<usize>, Vec<usize>)> {
    let reset = |level: &mut [usize], vs: &[usize]| {
        for &v in vs {
            level[v] = usize::MAX;
        }
    };
    let mut reached = Vec::with_capacity(verts.len());
    // Disconnected part: split off the first component (no separator needed).
    let mut start = verts[0];
    bfs(g, start, part, pid, level, &mut reached);
    if reached.len() < verts.len() {
        let comp: Vec<usize> = reached.clone();
        let rest: Vec<usize> = verts
            .iter()
            .copied()
            .filter(|&v| level[v] == usize::MAX)
            .collect();
        reset(level, &comp);
        return Some((comp, rest, Vec::new()));
    }
    // Pseudo-peripheral vertex: repeat BFS from the last vertex reached (of least degree in
    // the last level) while the eccentricity grows.
    let mut depth = 0;
    for _ in 0..4 {
        let last_level = level[*reached.last()?];
        let far = reached
            .iter()
            .rev()
            .take_while(|&&v| level[v] == last_level)
            .min_by_key(|&&v| g.neighbours(v).len())
            .copied()?;
        reset(level, verts);
        let d = bfs(g, far, part, pid, level, &mut reached);
        if d <= depth {
            start = far;
            depth = d;
            break;
        }
        start = far;
        depth = d;
    }
    let _ = start;
    if depth < 3 {
        reset(level, verts);
        return None;
    }
    // Level sizes and the level that splits evenly, among the smallest near the middle.
    let mut size = vec![0usize; depth];
    for &v in verts {
        size[level[v]] += 1;
    }
    let n = verts.len();
    let mut below = 0;
    let mut best = None;
    let mut best_score = f64::INFINITY;
    for (l, &s) in size.iter().enumerate() {
        let above = n - below - s;
        if l > 0 && l + 1 < depth {
            let (lo, hi) = (below.min(above), below.max(above));
            if lo * 3 >= hi / 2 {
                // separator size, penalised by imbalance
                let score = s as f64 * (1.0 + (hi - lo) as f64 / n as f64);
                if score < best_score {
                    best_score = score;
                    best = Some(l);
                }
            }
        }
        below += s;
    }
    let Some(m) = best else {
        reset(level, verts);
        return None;
    };
    // A: levels < m, B: levels > m, S: level m; trim S to the vertices that touch B (the
    // others join A).
    let mut a = Vec::new();
    let mut b = Vec::new();
    let mut s = Vec::new();
    for &v in verts {
        let l = level[v];
        if l < m {
            a.push(v);
        } else if l > m {
            b.push(v);
        } else if g
            .neighbours(v)
            .iter()
            .any(|&u| part[u] == pid && level[u] == m + 1)
        {
            s.push(v);
        } else {
            a.push(v);
        }
    }
    reset(level, verts);
    if a.is_empty() || b.is_empty() {
        return None;
    }
    Some((a, b, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn is_permutation(o: &[usize], n: usize) -> bool {
        let mut seen = vec![false; n];
        o.len() == n
            && o.iter()
                .all(|&v| v < n && !std::mem::replace(&mut seen[v], true))
    }

    #[test]
    fn orders_a_grid_and_a_disconnected_graph() {
        let k = 40;
        let mut pairs = Vec::new();
        for r in 0..k {
            for c in 0..k {
                let v = r * k + c;
                if c + 1 < k {
                    pairs.push((v, v + 1));
                }
                if r + 1 < k {
                    pairs.push((v, v + k));
                }
            }
        }
        // a second, disjoint chain
        for v in k * k..k * k + 300 {
            pairs.push((v, v + 1));
        }
        let n = k * k + 301;
        let g = Graph::new(n, &pairs);
        let nd = nested_dissection(&g).unwrap();
        assert!(is_permutation(&nd, n));
        let a = amd(&g).unwrap();
        assert!(is_permutation(&a, n));
    }
}
