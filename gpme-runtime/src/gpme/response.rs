//! A solve of eq. (12) as an affine map of the forces, for the friction loop's Newton method.

use super::{dot, Bias, Gpme};
use crate::linalg::Ldlt;
use crate::model::FixedSplit;
#[cfg(doc)]
use crate::model::Projected;

/// Eq. (12) at one state as an affine map of forces added to `f`:
/// `qdd(f + g) = qdd + B' P^-1 B g` with `B = L^-1 T'` (`L P L' = T' M T`, [`Ldlt`]), since a solve is
/// `T (T' M T)^-1 T'` applied to the forces. `B` has `N - M` rows (the independent
/// directions), so a loop over many `g` (the friction loop) works in those few numbers and needs
/// no solve per iteration.
#[derive(Clone, Copy, Debug)]
pub struct Response<const N: usize, const M: usize> {
    /// `qdd` for the forces `f` alone.
    pub qdd: [f64; N],
    /// `B`, row `r` for independent direction `r`; rows from `N - M` on are zero.
    pub b: [[f64; N]; N],
    /// `P^-1`, the first `N - M` entries.
    pub inv_pivot: [f64; N],
    /// What `B` is made of, for [`Response::reduce_row`]: the split, `D` ([`Projected::d`]) and
    /// the factorisation of `T' M T`. `B` twice, as `b` and as its factors: a caller that changes
    /// `b` changes what [`Response::qdd_for`] and [`Response::reduce`] see, not this.
    pub(crate) split: FixedSplit<N, M>,
    pub(crate) d: [[f64; N]; M],
    pub(crate) reduced: Ldlt<N>,
}

impl<const N: usize, const M: usize> Response<N, M> {
    /// `P^-1 B g`, the coordinates of forces `g` in the independent directions.
    #[inline(always)]
    pub fn reduce(&self, g: &[f64; N]) -> [f64; N] {
        let mut y = [0.0; N];
        for r in 0..N.saturating_sub(M) {
            y[r] = self.inv_pivot[r] * dot(&self.b[r], g);
        }
        y
    }

    /// `B row'`: a linear function of `qdd` (a row of the joint-force map) as a function of the
    /// independent directions, `row qdd(g) = row qdd + (B row')' P^-1 B g`. Computed as
    /// `L^-1 T' row'`: `T'` is the identity at the independent coordinates and `D'` at the
    /// dependent ones, so entry `r` costs `M + r` multiplications (`T'`, then `L^-1`), where a
    /// product with a row of `B` costs `N`.
    #[inline(always)]
    pub fn reduce_row(&self, row: &[f64; N]) -> [f64; N] {
        let n = N.saturating_sub(M);
        let FixedSplit { independent, dependent } = &self.split;
        let mut x = [0.0; N];
        for r in 0..n {
            let mut s = row[independent[r]];
            for l in 0..M {
                s += self.d[l][r] * row[dependent[l]];
            }
            x[r] = s;
        }
        self.reduced.forward_first(&mut x, n);
        x
    }

    /// `qdd + B' y`: the accelerations for added forces whose reduction is `y`.
    #[inline(always)]
    pub fn qdd_for(&self, y: &[f64; N]) -> [f64; N] {
        let mut qdd = self.qdd;
        for r in 0..N.saturating_sub(M) {
            for k in 0..N {
                qdd[k] += self.b[r][k] * y[r];
            }
        }
        qdd
    }
}

impl<const N: usize, const M: usize> Gpme<'_, N, M> {
    /// The solve for `f` and a prepared bias, with its response to added forces
    /// ([`Response`]).
    #[inline(always)]
    pub fn response(&self, f: &[f64; N], bias: &Bias<N, M>) -> Response<N, M> {
        let n = N.saturating_sub(M);
        let (p, FixedSplit { independent, dependent }) = (self.projected, &self.split);
        let mut b = [[0.0; N]; N];
        // Column k of B is L^-1 of column k of T': e_r at the independent coordinate i_r, row l
        // of D at the dependent coordinate k_l.
        let mut put = |k: usize, mut col: [f64; N]| {
            self.reduced.forward_first(&mut col, n);
            for r in 0..n {
                b[r][k] = col[r];
            }
        };
        for r in 0..n {
            let mut col = [0.0; N];
            col[r] = 1.0;
            put(independent[r], col);
        }
        for l in 0..M {
            let mut col = [0.0; N];
            col[..n].copy_from_slice(&p.d[l][..n]);
            put(dependent[l], col);
        }
        Response {
            qdd: self.solve_with(f, bias),
            b,
            inv_pivot: *self.reduced.inverse_pivots(),
            split: self.split,
            d: p.d,
            reduced: self.reduced,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Response;
    use crate::gpme::{project, Gpme};
    use crate::model::{fixed_split, Projected};
    use crate::Terms;

    /// `qdd(f) + B' P^-1 B g` is the solve for `f + g`, for a split whose dependent coordinate is not
    /// the last (so that `T'`'s columns are placed by the split, not by position); and
    /// [`Response::reduce_row`] is the product with `B`'s rows.
    #[test]
    fn the_response_to_added_forces_is_the_solve_for_them() {
        let mass = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let terms = Terms::<3, 1> { mass, a: [[0.3, -1.0, 0.7]], ..Default::default() };
        let split = fixed_split::<3, 1>(&[0, 2], &[1]).unwrap();
        let mut projected = Projected::default();
        project(&terms, &split, &mut projected).unwrap();
        let g = Gpme::factor(&projected, &terms.a, &split).unwrap();
        let (f, b) = ([1.0, -2.0, 0.5], [0.25]);
        let bias = g.bias(&b);
        let response = g.response(&f, &bias);
        for added in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.3, -2.0, 5.0]] {
            let direct = g.solve(&core::array::from_fn(|k| f[k] + added[k]), &b);
            let via = response.qdd_for(&response.reduce(&added));
            for k in 0..3 {
                assert!((direct[k] - via[k]).abs() < 1e-14, "{added:?}: {direct:?} vs {via:?}");
            }
        }
        assert_eq!(response.b[2], [0.0; 3], "rows from N - M on are zero");
        reduces_rows_as_b(&response);
    }

    /// `reduce_row` is the product with `B`'s rows, for one dependent coordinate of three and for
    /// two of four (`L` of 2 and 3 columns, `D` of 1 and 2 rows, dependent coordinates between
    /// independent ones), with `T' M T` far from diagonal so that every entry of `L` counts.
    #[test]
    fn a_row_is_reduced_as_the_rows_of_b_reduce_it() {
        let mass = [[5.0, 1.5, 0.5, 1.0], [1.5, 4.0, 1.2, -0.8], [0.5, 1.2, 3.0, 0.6], [1.0, -0.8, 0.6, 2.5]];
        let a = [[0.3, -1.0, 0.7, 0.4], [0.9, 0.2, -0.5, 1.1]];
        let one = Terms::<4, 1> { mass, a: [a[0]], ..Default::default() };
        let split = fixed_split::<4, 1>(&[0, 1, 3], &[2]).unwrap();
        let mut projected = Projected::default();
        project(&one, &split, &mut projected).unwrap();
        let g = Gpme::factor(&projected, &one.a, &split).unwrap();
        reduces_rows_as_b(&g.response(&[0.0; 4], &g.bias(&[0.0])));
        let two = Terms::<4, 2> { mass, a, ..Default::default() };
        let split = fixed_split::<4, 2>(&[1, 3], &[2, 0]).unwrap();
        let mut projected = Projected::default();
        project(&two, &split, &mut projected).unwrap();
        let g = Gpme::factor(&projected, &two.a, &split).unwrap();
        reduces_rows_as_b(&g.response(&[0.0; 4], &g.bias(&[0.0; 2])));
    }

    fn reduces_rows_as_b<const N: usize, const M: usize>(response: &Response<N, M>) {
        let mut rows: Vec<[f64; N]> = (0..N).map(|i| core::array::from_fn(|k| f64::from(u8::from(i == k)))).collect();
        rows.push(core::array::from_fn(|k| 0.7 - 1.3 * k as f64 + 0.4 * (k * k) as f64));
        for row in rows {
            let reduced = response.reduce_row(&row);
            for r in 0..N - M {
                let direct: f64 = (0..N).map(|k| row[k] * response.b[r][k]).sum();
                assert!((reduced[r] - direct).abs() < 1e-14, "{row:?}: {reduced:?}");
            }
        }
    }
}
