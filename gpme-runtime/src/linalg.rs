//! LU factorisation with partial pivoting, and `L P L'` of symmetric positive definite
//! matrices, on fixed-size arrays: the dense solvers the integrator needs. Stack storage, no
//! allocation, no `std`.

/// A square matrix whose LU factorisation broke down: the largest pivot left was at most
/// `tolerance` times the largest entry of the matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Singular {
    /// Elimination step (column) where no usable pivot was left.
    pub column: usize,
}

/// `P A = L U` of an `N`-by-`N` matrix, stored in place (unit lower triangle implied).
#[derive(Clone, Copy, Debug)]
pub struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    perm: [usize; N],
    /// `1 / U[k][k]`: a solve multiplies by it, since a division per row in the chain of back
    /// substitution is the slowest part of a small solve, and the friction loop solves often.
    inv_pivot: [f64; N],
}

/// Pivots below this fraction of the largest entry count as zero.
pub const PIVOT_TOLERANCE: f64 = 1e-12;

impl<const N: usize> Lu<N> {
    /// Factorises the leading `n`-by-`n` block of `a` (`n <= N`). Inlined, so that with `n = N`
    /// known ([`Lu::new`]) the loops have constant bounds and unroll.
    #[inline(always)]
    pub fn new_partial(a: &[[f64; N]; N], n: usize) -> Result<Lu<N>, Singular> {
        let mut lu = *a;
        let mut inv_pivot = [0.0; N];
        let mut perm = [0usize; N];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        if n == 0 {
            return Ok(Lu { lu, perm, inv_pivot });
        }
        let mut scale = 0.0f64;
        for row in &a[..n] {
            for x in &row[..n] {
                scale = scale.max(x.abs());
            }
        }
        // (`f64::max` skips a NaN: a NaN entry reaches a pivot, whose test below refuses it.)
        if scale.is_nan() || scale <= 0.0 || !scale.is_finite() {
            return Err(Singular { column: 0 });
        }
        for k in 0..n {
            let mut piv = k;
            for i in k + 1..n {
                if lu[i][k].abs() > lu[piv][k].abs() {
                    piv = i;
                }
            }
            if lu[piv][k].is_nan() || lu[piv][k].abs() <= PIVOT_TOLERANCE * scale {
                return Err(Singular { column: k });
            }
            lu.swap(k, piv);
            perm.swap(k, piv);
            let inv = 1.0 / lu[k][k];
            inv_pivot[k] = inv;
            for i in k + 1..n {
                let f = lu[i][k] * inv;
                lu[i][k] = f;
                for j in k + 1..n {
                    lu[i][j] -= f * lu[k][j];
                }
            }
        }
        Ok(Lu { lu, perm, inv_pivot })
    }

    pub fn new(a: &[[f64; N]; N]) -> Result<Lu<N>, Singular> {
        Lu::new_partial(a, N)
    }

    /// Solves `A x = b` for the leading `n` entries, in place.
    #[inline(always)]
    pub fn solve_partial(&self, b: &mut [f64; N], n: usize) {
        let mut x = [0.0; N];
        for i in 0..n {
            let mut s = b[self.perm[i]];
            for j in 0..i {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for j in i + 1..n {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s * self.inv_pivot[i];
        }
        b[..n].copy_from_slice(&x[..n]);
    }

    pub fn solve(&self, b: &mut [f64; N]) {
        self.solve_partial(b, N)
    }
}

/// `A = L P L'` (unit lower `L`, diagonal `P` of pivots) of the leading `n`-by-`n` block of a
/// symmetric positive definite matrix (the projected mass matrix of eq. 12), stored in place;
/// half the work of an LU, no pivoting, and unlike Cholesky's `L L'` no square root, whose
/// latency would sit on the stage's critical path between the terms and `qdd`.
#[derive(Clone, Copy, Debug)]
pub struct Ldlt<const N: usize> {
    /// `L` below the diagonal.
    l: [[f64; N]; N],
    /// `1 / P`: a solve multiplies by it (see [`Lu`]).
    inv_pivot: [f64; N],
    n: usize,
}

impl<const N: usize> Ldlt<N> {
    /// Fails at the first column whose pivot `P_j` is not positive beyond [`PIVOT_TOLERANCE`] of
    /// the largest diagonal entry (not positive definite, or NaN).
    #[inline(always)]
    pub fn new_partial(a: &[[f64; N]; N], n: usize) -> Result<Ldlt<N>, Singular> {
        let (mut l, mut inv_pivot, mut d) = ([[0.0; N]; N], [0.0; N], [0.0; N]);
        let mut scale = 0.0f64;
        for (i, row) in a[..n].iter().enumerate() {
            scale = scale.max(row[i].abs());
        }
        for j in 0..n {
            // `ld[k] = L[j][k] P[k]`, shared by the pivot and the column below it.
            let mut ld = [0.0; N];
            let mut dj = a[j][j];
            for k in 0..j {
                ld[k] = l[j][k] * d[k];
                dj -= l[j][k] * ld[k];
            }
            if dj.is_nan() || dj <= PIVOT_TOLERANCE * scale {
                return Err(Singular { column: j });
            }
            d[j] = dj;
            inv_pivot[j] = 1.0 / dj;
            for i in j + 1..n {
                let mut v = a[i][j];
                for k in 0..j {
                    v -= l[i][k] * ld[k];
                }
                l[i][j] = v * inv_pivot[j];
            }
        }
        Ok(Ldlt { l, inv_pivot, n })
    }

    /// Solves `A x = b` for the leading `n` entries, in place.
    #[inline(always)]
    pub fn solve(&self, b: &mut [f64; N]) {
        self.solve_first(b, self.n);
    }

    /// [`Ldlt::solve`] for a caller that knows the size `n` it factorised (a constant there,
    /// so that the loops unroll).
    #[inline]
    pub(crate) fn solve_first(&self, b: &mut [f64; N], n: usize) {
        self.forward_first(b, n);
        for i in 0..n {
            b[i] *= self.inv_pivot[i];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n {
                s -= self.l[k][i] * b[k];
            }
            b[i] = s;
        }
    }

    /// The first part of a solve, `L x = b` for the leading `n` entries, in place: `x' P^-1 x`
    /// is `b' A^-1 b`, which is how the friction loop's Newton method writes a solve's response.
    #[inline]
    pub(crate) fn forward_first(&self, b: &mut [f64; N], n: usize) {
        debug_assert_eq!(n, self.n);
        for i in 0..n {
            let mut s = b[i];
            for k in 0..i {
                s -= self.l[i][k] * b[k];
            }
            b[i] = s;
        }
    }

    /// `1 / P`.
    pub(crate) fn inverse_pivots(&self) -> &[f64; N] {
        &self.inv_pivot
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_detects_singular() {
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let lu = Lu::new(&a).unwrap();
        let mut b = [5.0, 3.0, 5.0];
        lu.solve(&mut b);
        for (i, row) in a.iter().enumerate() {
            let r: f64 = row.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((r - [5.0, 3.0, 5.0][i]).abs() < 1e-14);
        }
        assert!(Lu::new(&[[1.0, 2.0], [2.0, 4.0]]).is_err());
        let lu = Lu::new_partial(&[[2.0, 9.0], [9.0, 9.0]], 1).unwrap();
        let mut b = [4.0, 7.0];
        lu.solve_partial(&mut b, 1);
        assert_eq!(b, [2.0, 7.0]);
    }

    #[test]
    fn ldlt_solves_and_refuses_what_is_not_positive_definite() {
        let a = [[4.0, 2.0, 0.6, 9.0], [2.0, 5.0, 1.0, 9.0], [0.6, 1.0, 3.0, 9.0], [9.0, 9.0, 9.0, 9.0]];
        let c = Ldlt::new_partial(&a, 3).unwrap();
        let mut b = [1.0, -2.0, 0.5, 7.0];
        c.solve(&mut b);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| a[i][j] * b[j]).sum();
            assert!((r - [1.0, -2.0, 0.5][i]).abs() < 1e-14, "{i}: {r}");
        }
        assert_eq!(b[3], 7.0, "entries past n are left alone");
        assert!(Ldlt::new_partial(&[[1.0, 2.0], [2.0, 1.0]], 2).is_err());
        assert!(Ldlt::new_partial(&[[f64::NAN, 0.0], [0.0, 1.0]], 2).is_err());
    }
}
