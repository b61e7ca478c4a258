//! Solves with matrices of the bladed system's "arrow" pattern: a rotor block (n_r × n_r)
//! coupled to blade diagonal blocks that do not couple to each other, by the Schur
//! complement on the rotor coordinates. All buffers are allocated at construction.
//!
//! For A = [A_rr A_rb; A_br A_bb] with A_bb = diag(A_1, …, A_p):
//! X_i = A_i⁻¹ A_{i r}, S = A_rr − Σ A_{r i} X_i; A x = b is then y_i = A_i⁻¹ b_i,
//! S x_r = b_r − Σ A_{r i} y_i, x_i = y_i − X_i x_r.

use faer::Mat;

use crate::assembly::bladed::{BladedSystem, PeriodicMatrices};

/// Dense LU with partial pivoting of a small square matrix, column-major.
#[derive(Debug, Clone)]
pub(super) struct SmallLu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
}

impl SmallLu {
    /// An n × n factorisation buffer.
    pub fn new(n: usize) -> SmallLu {
        SmallLu {
            n,
            a: vec![0.0; n * n],
            piv: vec![0; n],
        }
    }

    /// Factorises the matrix in the buffer in place; `Err((k, p))`: pivot `k` (value p) is
    /// zero or not finite.
    pub fn factor(&mut self) -> Result<(), (usize, f64)> {
        let n = self.n;
        for k in 0..n {
            let (mut p, mut best) = (k, self.a[k + k * n].abs());
            for i in k + 1..n {
                let v = self.a[i + k * n].abs();
                if v > best {
                    (p, best) = (i, v);
                }
            }
            self.piv[k] = p;
            if !(best.is_finite() && best > 0.0) {
                return Err((k, self.a[k + k * n]));
            }
            if p != k {
                for j in 0..n {
                    self.a.swap(k + j * n, p + j * n);
                }
            }
            let inv = 1.0 / self.a[k + k * n];
            for x in &mut self.a[k * n + k + 1..(k + 1) * n] {
                *x *= inv;
            }
            let (left, right) = self.a.split_at_mut((k + 1) * n);
            let lk = &left[k * n + k + 1..(k + 1) * n];
            for col in right.chunks_exact_mut(n) {
                let akj = col[k];
                if akj != 0.0 {
                    for (x, &l) in col[k + 1..].iter_mut().zip(lk) {
                        *x -= l * akj;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves with the factorisation, `b` in and out (length n).
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                b.swap(k, p);
            }
        }
        for j in 0..n {
            let bj = b[j];
            if bj != 0.0 {
                let col = &self.a[j * n + j + 1..(j + 1) * n];
                for (x, &l) in b[j + 1..].iter_mut().zip(col) {
                    *x -= l * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] /= self.a[j + j * n];
            let bj = b[j];
            if bj != 0.0 {
                let col = &self.a[j * n..j * n + j];
                for (x, &u) in b[..j].iter_mut().zip(col) {
                    *x -= u * bj;
                }
            }
        }
    }
}

/// Block layout of the bladed coordinates: rotor block size and (offset, size) of each
/// blade block.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Layout {
    /// Rotor coordinates (the first n_r).
    pub nr: usize,
    /// (first coordinate, size) of each blade, in coordinate order.
    pub blocks: Vec<(usize, usize)>,
}

impl Layout {
    /// The layout of `sys` (from its stages' blade sizes and offsets).
    pub fn of(sys: &BladedSystem) -> Layout {
        let mut blocks = Vec::new();
        for (s, st) in sys.stages.iter().enumerate() {
            for (b, bl) in st.blades.iter().enumerate() {
                if bl.n() > 0 {
                    blocks.push((sys.blade_offset(s, b), bl.n()));
                }
            }
        }
        Layout {
            nr: sys.n_rotor(),
            blocks,
        }
    }

    /// Total number of coordinates.
    pub fn n(&self) -> usize {
        self.blocks.last().map_or(self.nr, |&(o, m)| o + m)
    }

    /// Block index of coordinate `i` (`None` for a rotor coordinate).
    pub fn block_of(&self, i: usize) -> Option<usize> {
        if i < self.nr {
            return None;
        }
        self.blocks.iter().position(|&(o, m)| i >= o && i < o + m)
    }

    /// For each column j, the rows beyond the rotor rows that may be nonzero: all of them
    /// for a rotor column, the own block for a blade column.
    pub fn column_rows(&self) -> Vec<(usize, usize)> {
        let n = self.n();
        let mut rows = vec![(self.nr, n); n];
        for &(o, m) in &self.blocks {
            for r in &mut rows[o..o + m] {
                *r = (o, o + m);
            }
        }
        rows
    }

    /// Whether `pm` has the arrow pattern: no entry of M, C, K couples two blades.
    pub fn is_arrow(&self, pm: &PeriodicMatrices) -> bool {
        let rows = self.column_rows();
        [&pm.m, &pm.c, &pm.k].iter().all(|a| {
            (self.nr..self.n()).all(|j| {
                let col = a.col_as_slice(j);
                let (lo, hi) = rows[j];
                col[self.nr..lo].iter().all(|&x| x == 0.0) && col[hi..].iter().all(|&x| x == 0.0)
            })
        })
    }

    /// Whether the blade diagonal blocks of `a` and `b` are equal.
    pub fn same_blade_blocks(&self, a: &Mat<f64>, b: &Mat<f64>) -> bool {
        self.blocks.iter().all(|&(o, m)| {
            (o..o + m).all(|j| a.col_as_slice(j)[o..o + m] == b.col_as_slice(j)[o..o + m])
        })
    }
}

/// LU of an arrow-pattern matrix by the Schur complement on the rotor block.
#[derive(Debug, Clone)]
pub(super) struct ArrowLu {
    layout: Layout,
    /// LU of each blade block A_i.
    blades: Vec<SmallLu>,
    /// A_i⁻¹ explicitly, m_i × m_i column-major (a product vectorises, substitution not).
    inv: Vec<Vec<f64>>,
    /// The blade blocks A_i behind `inv` (m_i × m_i column-major), if `valid`: an unchanged
    /// block keeps its inverse, a block equal to an earlier blade's copies it.
    blk: Vec<Vec<f64>>,
    valid: Vec<bool>,
    /// Work vector of the largest blade size.
    tmp: Vec<f64>,
    /// X_i = A_i⁻¹ A_{i r}, m_i × n_r column-major (columns with `nz` false unused).
    x: Vec<Vec<f64>>,
    /// Which columns of A_{i r} are nonzero.
    nz: Vec<Vec<bool>>,
    /// The rotor rows where A_{r i} has nonzeros.
    rrows: Vec<Vec<usize>>,
    /// Those rows of A_{r i}, each of length m_i, flat.
    rb: Vec<Vec<f64>>,
    /// LU of the Schur complement S.
    s: SmallLu,
}

impl ArrowLu {
    /// Buffers for matrices of `layout`.
    pub fn new(layout: &Layout) -> ArrowLu {
        let nr = layout.nr;
        let bl = &layout.blocks;
        ArrowLu {
            blades: bl.iter().map(|&(_, m)| SmallLu::new(m)).collect(),
            inv: bl.iter().map(|&(_, m)| vec![0.0; m * m]).collect(),
            blk: bl.iter().map(|&(_, m)| vec![0.0; m * m]).collect(),
            valid: vec![false; bl.len()],
            tmp: vec![0.0; bl.iter().map(|b| b.1).max().unwrap_or(0)],
            x: bl.iter().map(|&(_, m)| vec![0.0; m * nr]).collect(),
            nz: bl.iter().map(|_| vec![false; nr]).collect(),
            rrows: bl.iter().map(|_| Vec::with_capacity(nr)).collect(),
            rb: bl.iter().map(|&(_, m)| vec![0.0; m * nr]).collect(),
            s: SmallLu::new(nr),
            layout: layout.clone(),
        }
    }

    /// Factorises `a`, reading only its rotor rows and columns and its blade diagonal
    /// blocks; with `blades` false the blade blocks keep their previous factorisation
    /// (they are constant). `Err((i, p))`: zero or non-finite pivot p at coordinate i.
    pub fn factor(&mut self, a: &Mat<f64>, blades: bool) -> Result<(), (usize, f64)> {
        let nr = self.layout.nr;
        for (k, o) in self.s.a.chunks_exact_mut(nr.max(1)).zip(0..nr) {
            k.copy_from_slice(&a.col_as_slice(o)[..nr]);
        }
        for bi in 0..self.layout.blocks.len() {
            let (off, m) = self.layout.blocks[bi];
            if blades {
                self.blade_inverse(a, bi).map_err(|(k, p)| (off + k, p))?;
            }
            let inv = &self.inv[bi];
            let (rrows, rb) = (&mut self.rrows[bi], &mut self.rb[bi]);
            rrows.clear();
            for i in 0..nr {
                if (off..off + m).any(|j| a[(i, j)] != 0.0) {
                    for (dst, j) in rb[rrows.len() * m..].iter_mut().zip(off..off + m) {
                        *dst = a[(i, j)];
                    }
                    rrows.push(i);
                }
            }
            let x = &mut self.x[bi];
            for j in 0..nr {
                let col = &a.col_as_slice(j)[off..off + m];
                let nz = col.iter().any(|&v| v != 0.0);
                self.nz[bi][j] = nz;
                if !nz {
                    continue;
                }
                let xj = &mut x[j * m..(j + 1) * m];
                mat_vec(inv, col, xj);
                // S[:, j] −= A_{r i} X_i[:, j].
                let sj = &mut self.s.a[j * nr..(j + 1) * nr];
                for (&i, rk) in rrows.iter().zip(rb.chunks_exact(m)) {
                    sj[i] -= dot(rk, xj);
                }
            }
        }
        self.s.factor()
    }

    /// A_i⁻¹ of blade `bi` of `a` into `inv[bi]`, unless its block is unchanged since the
    /// last call or equal to that of an earlier blade (then copied). `Err((k, p))`: zero or
    /// non-finite pivot p at the blade's coordinate k.
    fn blade_inverse(&mut self, a: &Mat<f64>, bi: usize) -> Result<(), (usize, f64)> {
        let (off, m) = self.layout.blocks[bi];
        let col = |j: usize| &a.col_as_slice(off + j)[off..off + m];
        let blk = &self.blk[bi];
        if self.valid[bi] && (0..m).all(|j| col(j) == &blk[j * m..(j + 1) * m]) {
            return Ok(());
        }
        self.valid[bi] = false;
        for (dst, j) in self.blk[bi].chunks_exact_mut(m).zip(0..m) {
            dst.copy_from_slice(col(j));
        }
        let (before, rest) = self.inv.split_at_mut(bi);
        let inv = &mut rest[0];
        let blk = &self.blk[bi];
        let twin = (0..bi).find(|&j| self.valid[j] && self.blk[j] == *blk);
        if let Some(j) = twin {
            inv.copy_from_slice(&before[j]);
        } else {
            let lu = &mut self.blades[bi];
            lu.a.copy_from_slice(blk);
            lu.factor()?;
            inv.fill(0.0);
            for (k, col) in inv.chunks_exact_mut(m).enumerate() {
                col[k] = 1.0;
                lu.solve(col);
            }
        }
        self.valid[bi] = true;
        Ok(())
    }

    /// Solves A x = b with the last factorisation, `b` in and out.
    pub fn solve(&mut self, b: &mut [f64]) {
        let nr = self.layout.nr;
        let (br, rest) = b.split_at_mut(nr);
        for (bi, &(off, m)) in self.layout.blocks.iter().enumerate() {
            let y = &mut rest[off - nr..off - nr + m];
            let tmp = &mut self.tmp[..m];
            mat_vec(&self.inv[bi], y, tmp);
            y.copy_from_slice(tmp);
            for (&i, rk) in self.rrows[bi].iter().zip(self.rb[bi].chunks_exact(m)) {
                br[i] -= dot(rk, y);
            }
        }
        self.s.solve(br);
        for (bi, &(off, m)) in self.layout.blocks.iter().enumerate() {
            let y = &mut rest[off - nr..off - nr + m];
            let cols = self.x[bi].chunks_exact(m.max(1)).zip(&self.nz[bi]);
            for ((xj, &nz), &xr) in cols.zip(br.iter()) {
                if nz {
                    for (v, &x) in y.iter_mut().zip(xj) {
                        *v -= x * xr;
                    }
                }
            }
        }
    }
}

/// a · b.
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// y = A x for a square column-major A.
fn mat_vec(a: &[f64], x: &[f64], y: &mut [f64]) {
    y.fill(0.0);
    for (col, &xk) in a.chunks_exact(y.len().max(1)).zip(x) {
        for (yi, &aik) in y.iter_mut().zip(col) {
            *yi += aik * xk;
        }
    }
}
