//! What every model provides: the [`Model`] trait, implemented by `gpme_model!` for generated
//! models and by [`crate::numeric::NumericModel`] for chains evaluated at run time.
//!
//! Names follow the paper (eq. numbers refer to it): `M` the mass matrix and `h` the velocity
//! terms of eq. (12), `C` and `d` the Jacobian and drift of a point (eq. 10), `A` and `b` the
//! constraint rows with `A qdd + b = 0` (eq. 10.3-10.4: the paper's `u, v` and `C3, d3`).

/// A joint of a serial chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
}

/// D-H convention of a chain. Next to [`JointKind`] and outside `numeric` so that the core
/// (`no_std`) has the one D-H vocabulary that both the numeric path and model descriptions use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// `T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)`.
    Standard,
    /// Craig: `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta) Tz(d)`.
    Modified,
}

/// Operation counts of one generated function, after common-subexpression elimination.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    pub adds: usize,
    pub muls: usize,
    pub divs: usize,
    /// sin, cos, sqrt, ... (`sin_cos` of one argument counts two).
    pub calls: usize,
}

impl OpCounts {
    pub const fn total(&self) -> usize {
        self.adds + self.muls + self.divs + self.calls
    }
}

/// A model parameter: a field of the generated `Params`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamInfo {
    pub name: &'static str,
    pub default: f64,
}

/// A named point on a link.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PointInfo {
    pub name: &'static str,
    /// 0-based link index.
    pub link: usize,
}

/// Static description of a model.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    pub name: &'static str,
    /// `"standard"` or `"modified"` D-H.
    pub convention: &'static str,
    pub coordinates: &'static [&'static str],
    pub joints: &'static [JointKind],
    /// Each joint's travel `[min, max]` (rad or m), where the model declares one.
    pub ranges: &'static [Option<[f64; 2]>],
    pub params: &'static [ParamInfo],
    pub points: &'static [PointInfo],
    pub constraints: &'static [&'static str],
    pub independent: &'static [usize],
    pub dependent: &'static [usize],
    /// The declared task patterns, one line each (`"path: E follows line (timed)"`).
    pub tasks: &'static [&'static str],
    /// The declared time law of the timed patterns; `None`: the model has none.
    pub time_law: Option<crate::TimeLaw>,
    /// The point the constraints use (`None`: the tip is the origin of the last link frame).
    pub tip: Option<usize>,
    /// How the mass matrix was generated.
    pub mass_algorithm: &'static str,
    /// Operation counts per generated function.
    pub ops: &'static [(&'static str, OpCounts)],
    /// The generated equations as text, one assignment per line, function by function; empty
    /// when the facade's `equations` feature is off.
    pub equations: &'static str,
    /// The same as LaTeX `aligned` blocks.
    pub equations_latex: &'static str,
}

impl ModelInfo {
    pub fn ops_of(&self, function: &str) -> Option<OpCounts> {
        self.ops.iter().find(|(f, _)| *f == function).map(|(_, o)| *o)
    }
}

/// The split of the coordinates into independent and dependent ones (eq. 2-3) as arrays of fixed
/// size, so that loops over it have constant trip counts: the first `N - M` entries of
/// `independent` are used (the rest are zero). Only [`fixed_split`] builds one, so a
/// `FixedSplit` is always a split and eq. (12) indexes with it without checking it again.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FixedSplit<const N: usize, const M: usize> {
    pub(crate) independent: [usize; N],
    pub(crate) dependent: [usize; M],
}

impl<const N: usize, const M: usize> FixedSplit<N, M> {
    /// The `N - M` independent coordinates, in the declared order.
    pub fn independent(&self) -> &[usize] {
        &self.independent[..N.saturating_sub(M)]
    }

    /// The `M` dependent coordinates; row `l` of `K_dc` belongs to `dependent()[l]`.
    pub fn dependent(&self) -> &[usize; M] {
        &self.dependent
    }
}

/// A split as [`FixedSplit`]; `None` unless it names `N - M` independent and `M` dependent
/// coordinates, each of the `N` once. A `const fn`: a generated model builds its split with it
/// in a constant, where a declared split that is no split would stop the build (the macro has
/// already refused it with a span).
pub const fn fixed_split<const N: usize, const M: usize>(
    independent: &[usize],
    dependent: &[usize],
) -> Option<FixedSplit<N, M>> {
    let n = N.saturating_sub(M);
    if independent.len() != n || dependent.len() != M {
        return None;
    }
    let mut seen = [false; N];
    let mut out = FixedSplit { independent: [0; N], dependent: [0; M] };
    let mut k = 0;
    // Every entry named, `n + M` of them: more than `N` (when `M > N`) repeats or overruns one.
    while k < n + M {
        let i = if k < n { independent[k] } else { dependent[k - n] };
        if i >= N || seen[i] {
            return None;
        }
        seen[i] = true;
        if k < n {
            out.independent[k] = i;
        } else {
            out.dependent[k - n] = i;
        }
        k += 1;
    }
    Some(out)
}

/// Position, Jacobian `C` and drift `d = Cdot qd` of a point (eq. 10), in base coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointKinematics<const N: usize> {
    pub position: [f64; 3],
    pub jacobian: [[f64; N]; 3],
    pub drift: [f64; 3],
}

impl<const N: usize> Default for PointKinematics<N> {
    fn default() -> Self {
        PointKinematics { position: [0.0; 3], jacobian: [[0.0; N]; 3], drift: [0.0; 3] }
    }
}

/// Force and moment exerted on link `i` by link `i-1` at joint `i`, in the joint's frame: its z
/// axis is the joint axis, its origin on that axis (for standard D-H, frame `i-1` turned by
/// `theta_i` and moved by `d_i`; for modified D-H, frame `i`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    pub force: [f64; 3],
    pub moment: [f64; 3],
}

impl Wrench {
    /// The magnitude of the reaction force perpendicular to the joint axis: `f_n` of eq. (8).
    pub fn normal_force(&self) -> f64 {
        crate::math::sqrt(self.force[0] * self.force[0] + self.force[1] * self.force[1])
    }
}

/// The joint forces' components across the joint axes (x and y of [`Wrench::force`]) as an
/// affine map of `qdd` at one state: joint `i`'s normal force `f_n` of eq. (8) is `|f0[i] +
/// f1[i] qdd|`. What the friction loop reads of Newton-Euler: the axial component, which no
/// friction reads, is left out, so that a stage's generated call does not compute it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalForceMap<const N: usize> {
    pub f0: [[f64; 2]; N],
    pub f1: [[[f64; N]; 2]; N],
}

impl<const N: usize> Default for NormalForceMap<N> {
    fn default() -> Self {
        NormalForceMap { f0: [[0.0; 2]; N], f1: [[[0.0; N]; 2]; N] }
    }
}

impl<const N: usize> NormalForceMap<N> {
    /// The components across the joint axes of a joint-force map ([`Model::joint_force_map`]).
    pub fn from_joint_force_map(f0: &[[f64; 3]; N], f1: &[[[f64; N]; 3]; N]) -> Self {
        let mut map = NormalForceMap::default();
        for i in 0..N {
            for r in 0..2 {
                map.f0[i][r] = f0[i][r];
                map.f1[i][r] = f1[i][r];
            }
        }
        map
    }
}

/// The terms of eq. (12) at one state: `M qdd + h + g = Q` and `A qdd + b = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Terms<const N: usize, const M: usize> {
    pub mass: [[f64; N]; N],
    /// `h = C(q, qd) qd`, on the same side as `M qdd`.
    pub coriolis: [f64; N],
    pub gravity: [f64; N],
    pub a: [[f64; N]; M],
    pub b: [f64; M],
}

impl<const N: usize, const M: usize> Default for Terms<N, M> {
    fn default() -> Self {
        Terms { mass: [[0.0; N]; N], coriolis: [0.0; N], gravity: [0.0; N], a: [[0.0; N]; M], b: [0.0; M] }
    }
}

/// Eq. (12) projected onto the declared split at one state (see [`crate::gpme`]): what a stage
/// factorises and solves with. Row and column `r < N - M` stand for the independent coordinate
/// `split.independent()[r]`, `l < M` for the dependent `split.dependent()[l]`; entries past
/// those are not read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projected<const N: usize, const M: usize> {
    /// `K_dc^-1`, which turns the constraint bias (with whatever a stabilisation adds to it)
    /// into the dependent accelerations `c = -K_dc^-1 b`.
    pub kdc_inv: [[f64; M]; M],
    /// `D[l][r] = d qd_l / d qd_r` (eq. 11).
    pub d: [[f64; N]; M],
    /// `T' M T` with `T = [I; D]`: the lower triangle (`c <= r`) of its leading `N - M` block.
    pub mass: [[f64; N]; N],
    /// `(T' M)[r][l]`, the projected mass matrix's columns at the dependent coordinates, which
    /// give the bias's part `T' M c`.
    pub mass_dependent: [[f64; M]; N],
}

impl<const N: usize, const M: usize> Default for Projected<N, M> {
    fn default() -> Self {
        Projected { kdc_inv: [[0.0; M]; M], d: [[0.0; N]; M], mass: [[0.0; N]; N], mass_dependent: [[0.0; M]; N] }
    }
}

/// A time law was given to a model without timed patterns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Untimed;

/// A parameter name the model does not have.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownParam;

/// The dynamics of a serial chain with `N` coordinates and `M` programmed constraints.
///
/// All methods write into caller-owned fixed-size arrays and never allocate. They write every
/// entry (zeros too; of a [`Projected`], every entry a solve reads): a run keeps the terms, the
/// projection and the joint-force map in its workspace from one stage to the next rather than
/// clearing them. A model is plain data read through `&self`, so it is `Sync`: a study runs its
/// friction cases on threads that share it.
pub trait Model<const N: usize, const M: usize>: Sync {
    fn info(&self) -> &'static ModelInfo;
    /// Sets a parameter by name.
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), UnknownParam>;
    fn param(&self, name: &str) -> Option<f64>;
    /// `T^(l)` of eq. (4): the pose of every link frame in the base.
    fn transforms(&self, q: &[f64; N], out: &mut [[[f64; 4]; 4]; N]);
    fn mass_matrix(&self, q: &[f64; N], out: &mut [[f64; N]; N]);
    /// `h = C(q, qd) qd`.
    fn coriolis(&self, q: &[f64; N], qd: &[f64; N], out: &mut [f64; N]);
    /// `g(q)`, the gradient of the potential energy.
    fn gravity(&self, q: &[f64; N], out: &mut [f64; N]);
    /// M, h, g, A and b in one pass (shared subexpressions computed once).
    fn terms(&self, q: &[f64; N], qd: &[f64; N], t: f64, out: &mut Terms<N, M>);
    /// `Phi(q, t)`, the constraint residuals (eq. 9).
    fn constraints(&self, q: &[f64; N], t: f64, out: &mut [f64; M]);
    /// `A = dPhi/dq` and `dPhi/dt` at fixed q, so that `dPhi/dt = A qd + phi_t`.
    fn constraint_jacobian(&self, q: &[f64; N], t: f64, a: &mut [[f64; N]; M], phi_t: &mut [f64; M]);
    /// `b` in `A qdd + b = 0`.
    fn constraint_bias(&self, q: &[f64; N], qd: &[f64; N], t: f64, b: &mut [f64; M]);
    /// The time law that moves `s` of the timed patterns (`None`: the model has none). Its
    /// numbers are also parameters: `set_param("T", ..)` sets its duration.
    fn time_law(&self) -> Option<crate::TimeLaw> {
        None
    }
    /// Chooses the time law of a timed model at run time.
    fn set_time_law(&mut self, law: crate::TimeLaw) -> Result<(), Untimed> {
        let _ = law;
        Err(Untimed)
    }
    /// The declared split ([`ModelInfo::independent`], [`ModelInfo::dependent`]) by
    /// [`fixed_split`]. Generated models return a constant, so that eq. (12), inlined into a
    /// stage, indexes with constants.
    #[inline]
    fn split(&self) -> Option<FixedSplit<N, M>> {
        let info = self.info();
        fixed_split(info.independent, info.dependent)
    }
    /// Kinematics of the declared point `k`.
    fn point(&self, k: usize, q: &[f64; N], qd: &[f64; N], out: &mut PointKinematics<N>);
    /// Kinematics of the tip (see [`ModelInfo::tip`]).
    fn tip(&self, q: &[f64; N], qd: &[f64; N], out: &mut PointKinematics<N>);
    fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64;
    /// `-sum_l m_l g . c_l`.
    fn potential_energy(&self, q: &[f64; N]) -> f64;
    /// `M qdd + h + g` by Newton-Euler.
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], tau: &mut [f64; N]);
    /// The joint forces of [`Model::joint_wrenches`] as an affine map of `qdd`:
    /// `force_i = f0[i] + f1[i] qdd`. Newton-Euler is linear in `qdd`, so a loop that varies
    /// only `qdd` (the friction loop, through its rows across the joint axes:
    /// [`NormalForceMap`]) evaluates this once per state.
    fn joint_force_map(&self, q: &[f64; N], qd: &[f64; N], f0: &mut [[f64; 3]; N], f1: &mut [[[f64; N]; 3]; N]);
    /// [`Model::terms`] and the [`NormalForceMap`] of [`Model::joint_force_map`] at one state,
    /// what a stage with friction needs; generated models compute both in one pass, sharing what
    /// they have in common.
    fn terms_and_normal_force_map(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        t: f64,
        out: &mut Terms<N, M>,
        map: &mut NormalForceMap<N>,
    ) {
        self.terms(q, qd, t, out);
        let (mut f0, mut f1) = ([[0.0; 3]; N], [[[0.0; N]; 3]; N]);
        self.joint_force_map(q, qd, &mut f0, &mut f1);
        *map = NormalForceMap::from_joint_force_map(&f0, &f1);
    }
    /// What a recorded sample reads at one state: [`Model::constraints`],
    /// [`Model::constraint_jacobian`] and the kinetic and potential energies (returned in that
    /// order); generated models compute them in one pass, sharing the angles' sines and cosines
    /// and the links' rotations.
    fn sample_terms(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        t: f64,
        phi: &mut [f64; M],
        a: &mut [[f64; N]; M],
        phi_t: &mut [f64; M],
    ) -> (f64, f64) {
        self.constraints(q, t, phi);
        self.constraint_jacobian(q, t, a, phi_t);
        (self.kinetic_energy(q, qd), self.potential_energy(q))
    }
    /// [`Model::terms`] and eq. (12) projected onto [`Model::split`] ([`Projected`]), what a
    /// stage solves with: what [`crate::gpme::project`] makes of [`Model::terms`] (so a model
    /// that overrides either must override this too). `false` when the model does not compute
    /// the projection (the default): the caller then projects the terms itself. Generated models
    /// with one to three constraints (and a `K_dc` that is not zero whatever `q`) compute it in
    /// the same pass as the terms, `K_dc^-1` by its adjugate.
    fn projected_terms(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        t: f64,
        out: &mut Terms<N, M>,
        projected: &mut Projected<N, M>,
    ) -> bool {
        let _ = (q, qd, t, out, projected);
        false
    }
    /// [`Model::projected_terms`] and the [`NormalForceMap`] in one pass, what a stage with
    /// friction needs; `false` as there.
    fn projected_terms_and_normal_force_map(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        t: f64,
        out: &mut Terms<N, M>,
        projected: &mut Projected<N, M>,
        map: &mut NormalForceMap<N>,
    ) -> bool {
        let _ = (q, qd, t, out, projected, map);
        false
    }
    /// Joint wrenches by Newton-Euler at `(q, qd, qdd)` with gravity.
    fn joint_wrenches(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], out: &mut [Wrench; N]);
}

#[cfg(test)]
mod tests {
    use super::{fixed_split, FixedSplit};

    #[test]
    fn a_fixed_split_keeps_the_declared_order_and_refuses_what_is_no_split() {
        let split = FixedSplit { independent: [3, 1, 0, 0], dependent: [2, 0] };
        assert_eq!(fixed_split::<4, 2>(&[3, 1], &[2, 0]), Some(split));
        assert_eq!(fixed_split::<4, 2>(&[3, 1], &[2, 3]), None, "a coordinate twice");
        assert_eq!(fixed_split::<4, 2>(&[3], &[2, 0]), None, "too few independent");
        assert_eq!(fixed_split::<4, 2>(&[3, 1, 0], &[2]), None, "too few dependent");
        assert_eq!(fixed_split::<4, 2>(&[3, 4], &[2, 0]), None, "past the last coordinate");
        assert_eq!(fixed_split::<2, 0>(&[1, 0], &[]), Some(FixedSplit { independent: [1, 0], dependent: [] }));
        assert_eq!(fixed_split::<2, 3>(&[], &[0, 1, 0]), None, "more constraints than coordinates");
        assert_eq!(fixed_split::<1, 2>(&[], &[0, 1]), None, "more constraints than coordinates");
    }
}
