//! The generalised programmed motion equations, eq. (12) of the paper, and the equivalent
//! Lagrange-multiplier form.
//!
//! With `q` split into independent `q_ic` and dependent `q_dc` coordinates (eq. 2-3) and the
//! constraint rows `A qd + phi_t = 0` (eq. 10), the dependent velocities follow from the
//! independent ones by `qd_dc = -K_dc^-1 K_ic qd_ic` (eq. 11), where `K_dc` and `K_ic` are the
//! columns of `A` at the dependent and independent coordinates (the paper's `u` and `C3` rows;
//! its "c12, c14" are the C3 entries, since eq. 10.2 uses C3). Writing `D = dqd_dc/dqd_ic`, the
//! GPME are, for every independent `i`,
//!
//! `(M_i + sum_k M_k D_ki) qdd = F_i + sum_k F_k D_ki`,  with  `F = Q - h - g`,
//!
//! completed by the acceleration-level constraints `A qdd = -b` (eq. 10.3-10.4). Those give
//! `qdd_dc = D qdd_ic + c` with `c = -K_dc^-1 b`, so with `T = [I; D]` (the map of eq. 11 from
//! the independent velocities to all of them) eq. (12) is the symmetric positive definite
//! system `(T' M T) qdd_ic = T' (F - M c)` in the independent accelerations alone: it is solved
//! so, by `L P L'` ([`Ldlt`]), rather than as one `N`-by-`N` system with pivoting (the same
//! equations).
//! What a solve needs of one state, `D`, `T' M T`, `T' M` at the dependent columns and
//! `K_dc^-1`, is a [`Projected`]: a generated model with one to three constraints derives it
//! with its terms (`K_dc^-1` by its adjugate, [`crate::Model::projected_terms`]), and
//! [`project`] computes it from the terms for every other model.
//!
//! The multiplier form `[M A'; A 0][qdd; -lambda] = [F; -b]` is not in the paper; it is here as
//! an independent check of eq. (12) and for the constraint forces: `lambda` are the Lagrange
//! multipliers of the constraint rows, and `A' lambda` the generalised forces the constraints
//! exert (what actuators at the joints would have to supply to realise the programmed motion).
//!
//! Eq. (12) as printed also carries `sum_j qd_j dQ_j/dqd_i` next to `Q_i`. That term is not part
//! of the GPME: for first-order constraints they are Maggi's projected Lagrange equations, in
//! which the applied forces enter only as `Q`. Kept, it would count a viscous force twice (a
//! damper `Q = -c qd` would add `-c qd` again and decay at `2c/m`); so only `Q` is used here, and
//! regression tests check that a one-joint damper decays at `c/m` and that a damper on a
//! dependent coordinate of `paper_4link`, which acts only through `D'`, dissipates exactly its
//! power `c qd^2` (`tests/reference_dynamics.rs`).

mod response;

pub use response::Response;

use crate::linalg::{Ldlt, Lu, Singular, PIVOT_TOLERANCE};
use crate::model::{fixed_split, FixedSplit, Projected};
use crate::Terms;

/// `D[l][i] = d qd_(dependent l) / d qd_i` for independent coordinates `i` (zero elsewhere).
pub type VelocityMap<const N: usize, const M: usize> = [[f64; N]; M];

/// The split of the coordinates, as the model declares it.
#[derive(Clone, Copy, Debug)]
pub struct Split<'a> {
    pub independent: &'a [usize],
    pub dependent: &'a [usize],
}

/// `K_dc` of eq. (11), factorised. The position projection and the initial conditions need it
/// for Newton on `Phi(q) = 0` over the dependent coordinates; it takes the columns of `A` that
/// [`project`] and the generated projection take as `K_dc`, in the same order (row `l` of a
/// solve belongs to `split.dependent()[l]`), over the same [`FixedSplit`] as eq. (12)
/// ([`crate::Model::split`]). Fails when the chosen dependent coordinates cannot be solved for
/// at this configuration.
pub fn factor_kdc<const N: usize, const M: usize>(
    a: &[[f64; N]; M],
    split: &FixedSplit<N, M>,
) -> Result<Lu<M>, Singular> {
    kdc_of(a, &split.dependent)
}

#[inline(always)]
fn kdc_of<const N: usize, const M: usize>(a: &[[f64; N]; M], dependent: &[usize; M]) -> Result<Lu<M>, Singular> {
    let mut kdc = [[0.0; M]; M];
    for k in 0..M {
        for l in 0..M {
            kdc[k][l] = a[k][dependent[l]];
        }
    }
    Lu::new(&kdc)
}

/// `D = -K_dc^-1 K_ic` from the constraint rows (eq. 11). Fails when `K_dc` is singular, or
/// (as column 0) when the split does not name `N - M` independent and `M` dependent coordinates.
pub fn velocity_map<const N: usize, const M: usize>(
    a: &[[f64; N]; M],
    split: Split,
) -> Result<VelocityMap<N, M>, Singular> {
    let fixed = fixed_split::<N, M>(split.independent, split.dependent).ok_or(Singular { column: 0 })?;
    let lu = kdc_of(a, &fixed.dependent)?;
    let mut d = [[0.0; N]; M];
    for &i in fixed.independent() {
        let mut col = [0.0; M];
        for k in 0..M {
            col[k] = -a[k][i];
        }
        lu.solve(&mut col);
        for l in 0..M {
            d[l][i] = col[l];
        }
    }
    Ok(d)
}

/// Eq. (12) projected onto a split numerically from the terms, into `p` (a generated model with
/// one to three constraints computes the same with its terms, [`crate::Model::projected_terms`]).
/// Writes every entry a solve reads; fails when `K_dc` is singular.
#[inline(always)]
pub fn project<const N: usize, const M: usize>(
    terms: &Terms<N, M>,
    split: &FixedSplit<N, M>,
    p: &mut Projected<N, M>,
) -> Result<(), GpmeError> {
    let n = N.saturating_sub(M);
    let FixedSplit { independent, dependent } = *split;
    let lu = kdc_of(&terms.a, &dependent).map_err(|_| GpmeError::SingularKdc)?;
    for m in 0..M {
        let mut col = [0.0; M];
        col[m] = 1.0;
        lu.solve(&mut col);
        for l in 0..M {
            p.kdc_inv[l][m] = col[l];
        }
    }
    for r in 0..n {
        let mut col = [0.0; M];
        for k in 0..M {
            col[k] = -terms.a[k][independent[r]];
        }
        lu.solve(&mut col);
        for l in 0..M {
            p.d[l][r] = col[l];
        }
    }
    let m = &terms.mass;
    // M T, column r: M[:, i_r] + sum_l M[:, k_l] D[l][r].
    let mut mt = [[0.0; N]; N];
    for c in 0..N {
        for r in 0..n {
            let mut v = m[c][independent[r]];
            for l in 0..M {
                v += m[c][dependent[l]] * p.d[l][r];
            }
            mt[c][r] = v;
        }
    }
    // T' (M T) and T' M[:, k]: row r is row i_r plus D[l][r] times row k_l.
    for r in 0..n {
        for c in 0..=r {
            let mut v = mt[independent[r]][c];
            for l in 0..M {
                v += p.d[l][r] * mt[dependent[l]][c];
            }
            p.mass[r][c] = v;
        }
        for j in 0..M {
            let mut v = m[independent[r]][dependent[j]];
            for l in 0..M {
                v += p.d[l][r] * m[dependent[l]][dependent[j]];
            }
            p.mass_dependent[r][j] = v;
        }
    }
    Ok(())
}

/// Eq. (12) factorised at one state: the projected mass matrix by `L P L'` over a
/// [`Projected`]; the right-hand side can be re-solved for different forces (the friction loop
/// changes only `Q`).
#[derive(Clone, Copy, Debug)]
pub struct Gpme<'a, const N: usize, const M: usize> {
    split: FixedSplit<N, M>,
    projected: &'a Projected<N, M>,
    /// `T' M T` over the independent coordinates, factorised.
    reduced: Ldlt<N>,
}

/// Why eq. (12) could not be solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GpmeError {
    /// `K_dc` is singular: the dependent coordinates are not determined by the constraints here.
    SingularKdc,
    /// The assembled system is singular (rank-deficient constraint rows, or a degenerate M).
    SingularSystem,
    /// `A A'` is singular, so [`multipliers`] cannot determine `lambda` (rank-deficient `A`).
    SingularMultipliers,
    /// The split does not name `N - M` independent and `M` dependent coordinates, each once.
    Split,
}

impl<'a, const N: usize, const M: usize> Gpme<'a, N, M> {
    /// Factorises a projection of eq. (12) over `split` at a state whose constraint rows are
    /// `a`. `K_dc` counts as singular where its condition number, estimated from above within a
    /// factor `M^2` (the infinity norms by the sums of all entries' magnitudes), exceeds
    /// `1 / PIVOT_TOLERANCE`, which refuses about what the LU of [`project`] refuses (a pivot at
    /// most [`PIVOT_TOLERANCE`] times the largest entry); NaN and infinite inverses are refused
    /// too. Inlined, so that a split known at compile time ([`crate::Model::split`] of a
    /// generated model) indexes with constants.
    #[inline(always)]
    pub fn factor(
        projected: &'a Projected<N, M>,
        a: &[[f64; N]; M],
        split: &FixedSplit<N, M>,
    ) -> Result<Gpme<'a, N, M>, GpmeError> {
        // The sums of the entries' magnitudes bound the infinity norms from above by at most a
        // factor `M` each, and carry a NaN through.
        let (mut norm, mut inv_norm) = (0.0f64, 0.0f64);
        for k in 0..M {
            for l in 0..M {
                norm += a[k][split.dependent[l]].abs();
                inv_norm += projected.kdc_inv[k][l].abs();
            }
        }
        let condition = norm * inv_norm;
        if condition.is_nan() || condition * PIVOT_TOLERANCE > 1.0 {
            return Err(GpmeError::SingularKdc);
        }
        let n = N.saturating_sub(M);
        let reduced = Ldlt::new_partial(&projected.mass, n).map_err(|_| GpmeError::SingularSystem)?;
        Ok(Gpme { split: *split, projected, reduced })
    }

    /// `qdd` for generalised forces `f = Q - h - g` and constraint bias `b`.
    pub fn solve(&self, f: &[f64; N], b: &[f64; M]) -> [f64; N] {
        self.solve_with(f, &self.bias(b))
    }

    /// What a solve needs of the bias `b` alone, for a loop that re-solves with one `b` and
    /// new forces (the friction loop): `c = -K_dc^-1 b` and `T' M c`.
    #[inline(always)]
    pub fn bias(&self, b: &[f64; M]) -> Bias<N, M> {
        let p = self.projected;
        let mut c = [0.0; M];
        for l in 0..M {
            for k in 0..M {
                c[l] -= p.kdc_inv[l][k] * b[k];
            }
        }
        let mut tmc = [0.0; N];
        for r in 0..N.saturating_sub(M) {
            for l in 0..M {
                tmc[r] += p.mass_dependent[r][l] * c[l];
            }
        }
        Bias { c, tmc }
    }

    /// `qdd` for forces `f` and a prepared bias ([`Gpme::bias`]).
    #[inline(always)]
    pub fn solve_with(&self, f: &[f64; N], bias: &Bias<N, M>) -> [f64; N] {
        let n = N.saturating_sub(M);
        let (p, FixedSplit { independent, dependent }) = (self.projected, &self.split);
        // T' (f - M c) over the independent coordinates, then the reduced system.
        let mut x = [0.0; N];
        for r in 0..n {
            let mut v = f[independent[r]] - bias.tmc[r];
            for l in 0..M {
                v += p.d[l][r] * f[dependent[l]];
            }
            x[r] = v;
        }
        self.reduced.solve_first(&mut x, n);
        let mut qdd = [0.0; N];
        for r in 0..n {
            qdd[independent[r]] = x[r];
        }
        for l in 0..M {
            let mut v = bias.c[l];
            for r in 0..n {
                v += p.d[l][r] * x[r];
            }
            qdd[dependent[l]] = v;
        }
        qdd
    }
}

/// The bias's part of a solve of eq. (12) (see [`Gpme::bias`]).
#[derive(Clone, Copy, Debug)]
pub struct Bias<const N: usize, const M: usize> {
    c: [f64; M],
    tmc: [f64; N],
}

/// The multiplier form, solved by block elimination through the Schur complement `A M^-1 A'`:
/// the factorisations stay of size `N` and `M`, since stable Rust cannot name an `Lu<{N + M}>`
/// for generic sizes. Returns `(qdd, lambda)`.
pub fn multiplier_form<const N: usize, const M: usize>(
    terms: &Terms<N, M>,
    f: &[f64; N],
    b: &[f64; M],
) -> Result<([f64; N], [f64; M]), GpmeError> {
    let lu = Lu::new(&terms.mass).map_err(|_| GpmeError::SingularSystem)?;
    let mut y = *f;
    lu.solve(&mut y);
    // X = M^-1 A', column k in x[k].
    let mut x = [[0.0; N]; M];
    for k in 0..M {
        x[k] = terms.a[k];
        lu.solve(&mut x[k]);
    }
    let mut s = [[0.0; M]; M];
    let mut rhs = [0.0; M];
    for i in 0..M {
        for j in 0..M {
            s[i][j] = dot(&terms.a[i], &x[j]);
        }
        rhs[i] = -b[i] - dot(&terms.a[i], &y);
    }
    let slu = Lu::new(&s).map_err(|_| GpmeError::SingularSystem)?;
    slu.solve(&mut rhs);
    let mut qdd = y;
    for k in 0..M {
        for c in 0..N {
            qdd[c] += x[k][c] * rhs[k];
        }
    }
    Ok((qdd, rhs))
}

/// The multipliers that go with an acceleration: least squares of `A' lambda = M qdd - F`
/// (exact when `qdd` satisfies the constrained equations).
pub fn multipliers<const N: usize, const M: usize>(
    terms: &Terms<N, M>,
    f: &[f64; N],
    qdd: &[f64; N],
) -> Result<[f64; M], GpmeError> {
    let mut r = [0.0; N];
    for i in 0..N {
        r[i] = dot(&terms.mass[i], qdd) - f[i];
    }
    let mut aat = [[0.0; M]; M];
    let mut rhs = [0.0; M];
    for i in 0..M {
        for j in 0..M {
            aat[i][j] = dot(&terms.a[i], &terms.a[j]);
        }
        rhs[i] = dot(&terms.a[i], &r);
    }
    let lu = Lu::new(&aat).map_err(|_| GpmeError::SingularMultipliers)?;
    lu.solve(&mut rhs);
    Ok(rhs)
}

pub(crate) fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        s += a[i] * b[i];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two unit masses held at equal speed (`A = [1, -1]`) and pushed by `f = (3, 1)`: the
    /// constraint force is internal, so the accelerations sum to 4, and `A qdd = -b`.
    #[test]
    fn the_reduced_system_solves_eq_12_and_a_split_of_the_wrong_size_is_refused_by_eq_11() {
        let terms = Terms::<2, 1> { mass: [[1.0, 0.0], [0.0, 1.0]], a: [[1.0, -1.0]], ..Default::default() };
        let split = fixed_split::<2, 1>(&[0], &[1]).unwrap();
        let mut projected = Projected::default();
        project(&terms, &split, &mut projected).unwrap();
        let g = Gpme::factor(&projected, &terms.a, &split).unwrap();
        let qdd = g.solve(&[3.0, 1.0], &[0.5]);
        assert!((qdd[0] - qdd[1] + 0.5).abs() < 1e-15, "{qdd:?}");
        assert!((qdd[0] + qdd[1] - 4.0).abs() < 1e-15, "{qdd:?}");
        let refused = |independent: &'static [usize], dependent: &'static [usize]| {
            velocity_map(&terms.a, Split { independent, dependent }).is_err()
        };
        assert!(refused(&[0, 1], &[]) && refused(&[0], &[2]) && refused(&[0], &[0]));
    }

    /// A `K_dc` that is zero is refused by the numeric projection's LU, and a projection whose
    /// `K_dc^-1` makes `K_dc`'s condition number exceed `1 / PIVOT_TOLERANCE` (or is NaN) by the
    /// factorisation; badly scaled but well conditioned, it is not.
    #[test]
    fn a_singular_kdc_is_refused_by_the_projection_and_by_the_factorisation() {
        let split = fixed_split::<2, 1>(&[0], &[1]).unwrap();
        let flat = Terms::<2, 1> { mass: [[1.0, 0.0], [0.0, 1.0]], a: [[1.0, 0.0]], ..Default::default() };
        let mut p = Projected::default();
        assert_eq!(project(&flat, &split, &mut p).err(), Some(GpmeError::SingularKdc));
        let terms = Terms::<2, 1> { a: [[1.0, -1e-9]], ..flat };
        project(&terms, &split, &mut p).unwrap();
        assert!((p.kdc_inv[0][0] + 1e9).abs() < 1e-3, "{p:?}");
        assert!(Gpme::factor(&p, &terms.a, &split).is_ok(), "1 by 1: a small entry is no singularity");
        for inverse in [-1e22, f64::NAN, f64::INFINITY] {
            let bad = Projected { kdc_inv: [[inverse]], ..p };
            assert_eq!(Gpme::factor(&bad, &terms.a, &split).err(), Some(GpmeError::SingularKdc), "{inverse}");
        }
        let split = fixed_split::<3, 2>(&[0], &[1, 2]).unwrap();
        let mass = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let scaled = Terms::<3, 2> { mass, a: [[0.0, 1e-7, 0.0], [0.0, 0.0, 1e-7]], ..Default::default() };
        let mut p = Projected::default();
        project(&scaled, &split, &mut p).unwrap();
        assert!(Gpme::factor(&p, &scaled.a, &split).is_ok(), "diag(1e-7, 1e-7) is well conditioned");
        // The LU's last pivot, 2e-12, passes its test; the condition number, about 2e12, does not.
        let near = Terms::<3, 2> { a: [[0.0, 1.0, 1.0], [0.0, 1.0, 1.0 + 2e-12]], ..scaled };
        project(&near, &split, &mut p).unwrap();
        assert_eq!(Gpme::factor(&p, &near.a, &split).err(), Some(GpmeError::SingularKdc));
    }

    /// `K_dc` is the dependent columns of `A`, in the split's order.
    #[test]
    fn factor_kdc_takes_the_dependent_columns_in_order() {
        let a = [[1.0, -4.0, 0.5], [0.0, 2.0, 3.0]];
        let split = fixed_split::<3, 2>(&[0], &[2, 1]).unwrap();
        let mut x = [0.5 * 2.0 - 4.0 * 1.0, 3.0 * 2.0 + 2.0 * 1.0];
        factor_kdc(&a, &split).unwrap().solve(&mut x);
        assert!((x[0] - 2.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15, "{x:?}");
        let singular = fixed_split::<3, 2>(&[1], &[0, 0]);
        assert_eq!(singular, None, "a repeat is no split, so no K_dc is built for it");
    }
}
