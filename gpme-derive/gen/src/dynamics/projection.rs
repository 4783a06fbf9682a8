//! Eq. (12) projected onto the declared split, as expressions, so that a stage receives the
//! projected system with its terms instead of assembling it from them at run time.
//!
//! With `K_dc`, `K_ic` the columns of `A` at the dependent and independent coordinates,
//! `D = -K_dc^-1 K_ic` (eq. 11) and `T = [I; D]`, a stage solves `(T' M T) qdd_ic = T' (F - M c)`
//! with `c = -K_dc^-1 b` (see the runtime's `gpme` module). Here `K_dc^-1` is its adjugate over
//! its determinant, one division for the whole projection, which stays small for up to three
//! constraints; a model with more (or none) is projected by the runtime from its terms. `c` is
//! left to the run time, since a stabilisation adds to `b`: the projection gives `K_dc^-1` and
//! `T' M` at the dependent columns for it.

use crate::expr::{Arena, Id};

/// The most constraints whose `K_dc` is inverted by its adjugate (a 3-by-3 adjugate is nine
/// 2-by-2 determinants; a 4-by-4 one would be sixteen 3-by-3 ones).
pub const MAX_CONSTRAINTS: usize = 3;

/// The runtime's `Projected`: indices `r` over the independent coordinates in the declared
/// order, `l` over the dependent ones.
#[derive(Debug)]
pub struct ProjectionExpr {
    /// `kdc_inv[l][j]`.
    pub kdc_inv: Vec<Vec<Id>>,
    /// `d[l][r] = d qd_l / d qd_r`.
    pub d: Vec<Vec<Id>>,
    /// `(T' M T)[r][c]` for `c <= r`.
    pub mass: Vec<Vec<Id>>,
    /// `(T' M)[r][dependent l]`.
    pub mass_dependent: Vec<Vec<Id>>,
}

/// The projection of `M` and the constraint rows `A` onto a split, or `None` when the split has
/// no dependent coordinates or more than [`MAX_CONSTRAINTS`], or `K_dc` is zero whatever `q`.
pub fn projection(
    a: &mut Arena,
    mass: &[Vec<Id>],
    rows: &[Vec<Id>],
    independent: &[usize],
    dependent: &[usize],
) -> Option<ProjectionExpr> {
    let m = dependent.len();
    if m == 0 || m > MAX_CONSTRAINTS || rows.len() != m {
        return None;
    }
    let kdc: Vec<Vec<Id>> = rows.iter().map(|row| dependent.iter().map(|&j| row[j]).collect()).collect();
    let kdc_det = determinant(a, &kdc);
    // Structurally singular: no state solves eq. (11) over this split, which the run time
    // reports at the first stage (the numeric projection's LU fails there).
    if a.is_zero(kdc_det) {
        return None;
    }
    let inv_det = a.pow(kdc_det, -1);
    // adj(K)[l][j] = (-1)^(l + j) det(K without row j and column l).
    let adjugate: Vec<Vec<Id>> = (0..m)
        .map(|l| {
            (0..m)
                .map(|j| {
                    let minor = determinant(a, &without(&kdc, j, l));
                    signed(a, minor, l + j)
                })
                .collect()
        })
        .collect();
    let kdc_inv: Vec<Vec<Id>> = adjugate.iter().map(|row| row.iter().map(|&x| a.mul2(x, inv_det)).collect()).collect();
    // D[l][r] = -(adj K_ic)[l][r] / det: one product with 1 / det per entry, after the sum.
    let d: Vec<Vec<Id>> = (0..m)
        .map(|l| {
            independent
                .iter()
                .map(|&i| {
                    let terms: Vec<Id> = (0..m).map(|j| a.mul2(adjugate[l][j], rows[j][i])).collect();
                    let sum = a.add(&terms);
                    let scaled = a.mul2(sum, inv_det);
                    a.neg(scaled)
                })
                .collect()
        })
        .collect();
    // Row k of T' M: row i_r of M plus D[l][r] times row k_l, for the columns asked.
    let t_m = |a: &mut Arena, r: usize, column: &dyn Fn(usize) -> Id| -> Id {
        let mut terms = vec![column(independent[r])];
        for l in 0..m {
            let x = column(dependent[l]);
            terms.push(a.mul2(d[l][r], x));
        }
        a.add(&terms)
    };
    let n = mass.len();
    // M T, column c: M[:, i_c] + sum_l M[:, k_l] D[l][c].
    let mt: Vec<Vec<Id>> = (0..n)
        .map(|row| {
            (0..independent.len())
                .map(|c| {
                    let mut terms = vec![mass[row][independent[c]]];
                    for l in 0..m {
                        terms.push(a.mul2(mass[row][dependent[l]], d[l][c]));
                    }
                    a.add(&terms)
                })
                .collect()
        })
        .collect();
    let reduced: Vec<Vec<Id>> =
        (0..independent.len()).map(|r| (0..=r).map(|c| t_m(a, r, &|row| mt[row][c])).collect()).collect();
    let mass_dependent: Vec<Vec<Id>> =
        (0..independent.len()).map(|r| (0..m).map(|j| t_m(a, r, &|row| mass[row][dependent[j]])).collect()).collect();
    Some(ProjectionExpr { kdc_inv, d, mass: reduced, mass_dependent })
}

/// `k` without row `row` and column `col`.
fn without(k: &[Vec<Id>], row: usize, col: usize) -> Vec<Vec<Id>> {
    k.iter()
        .enumerate()
        .filter(|(i, _)| *i != row)
        .map(|(_, r)| r.iter().enumerate().filter(|(j, _)| *j != col).map(|(_, &x)| x).collect())
        .collect()
}

/// The determinant by expansion along the first row (at most 3-by-3 here; one for 0-by-0).
fn determinant(a: &mut Arena, k: &[Vec<Id>]) -> Id {
    match k.len() {
        0 => a.one(),
        1 => k[0][0],
        _ => {
            let terms: Vec<Id> = (0..k.len())
                .map(|j| {
                    let minor = determinant(a, &without(k, 0, j));
                    let term = a.mul2(k[0][j], minor);
                    signed(a, term, j)
                })
                .collect();
            a.add(&terms)
        }
    }
}

/// `(-1)^k x`, the cofactor's sign.
fn signed(a: &mut Arena, x: Id, k: usize) -> Id {
    if k.is_multiple_of(2) {
        x
    } else {
        a.neg(x)
    }
}
