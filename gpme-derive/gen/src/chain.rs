//! Stage 3, chain: each D-H row lowered to constant transforms around a pure joint motion.
//!
//! Both conventions become one form. Every link `i` gets a *joint frame* `J_i` whose z axis is its
//! joint axis and which moves with the link:
//!
//! `J_i = J_{i-1} * pre_i * Joint(q_i)`, `B_i = J_i * post_i`,
//!
//! where `Joint(q)` is `Rz(q)` (revolute) or `Tz(q)` (prismatic), `pre_i` and `post_i` are
//! constant, and `B_i` is the D-H link frame in which the user gave the centre of mass, inertia
//! and points. Standard rows give `pre_i = post_{i-1} Rz(theta0) Tz(d0)`, `post_i = Tx(a) Rx(alpha)`;
//! modified rows give `pre_i = Rx(alpha) Tx(a) Rz(theta0) Tz(d0)`, `post_i = I`. Constants are
//! folded exactly (90 degrees gives sines and cosines of exactly 0 and 1).

use crate::expr::{Arena, Func, Id, Node, SymKind};
use crate::linalg::{mat_mul, mat_vec, transpose, v_add, Frame, M3, V3};
use crate::model::{BinOp, Convention, CoordId, Expr, JointKind, LinkId, Model};
use crate::model::{MAX_CONSTANT, MAX_EXPONENT};
use crate::num::Num;
use proc_macro2::Span;
use std::cell::RefCell;

/// Symbols of the model, created once so that their printed names are the declared ones.
/// `q`, `qd` and `qdd` are indexed by [`crate::model::CoordId`], `params` by
/// [`crate::model::ParamId`].
#[derive(Debug, Clone)]
pub struct Symbols {
    pub q: Vec<Id>,
    pub qd: Vec<Id>,
    pub qdd: Vec<Id>,
    pub params: Vec<Id>,
}

impl Symbols {
    pub fn new(a: &mut Arena, model: &Model) -> Symbols {
        let mut s = Symbols { q: vec![], qd: vec![], qdd: vec![], params: vec![] };
        for (i, c) in model.coords.iter().enumerate() {
            let c = &c.name;
            s.q.push(a.sym(&c.to_string(), SymKind::Coord(i)));
            s.qd.push(a.sym(&format!("{c}_dot"), SymKind::Vel(i)));
            s.qdd.push(a.sym(&format!("{c}_ddot"), SymKind::Acc(i)));
        }
        for (i, p) in model.params.iter().enumerate() {
            s.params.push(a.sym(&p.name.to_string(), SymKind::Param(i)));
        }
        s
    }
}

/// Something lowering refused to build, at the span of what was written, and what to write.
pub type Problem = (Span, String);

/// How ids in an expression lower.
#[derive(Debug)]
pub struct Env<'a> {
    pub syms: &'a Symbols,
    /// Each point's coordinates (indexed by [`crate::model::PointId`]): stand-ins or world
    /// coordinates while constraints are lowered, empty for link data.
    pub points: &'a [V3],
    /// What lowering refused: a division by zero, a constant that is not finite or too large.
    /// The model stage lowers every expression once and reports these; for a validated model
    /// the list stays empty, so later stages never see a division by zero.
    pub problems: RefCell<Vec<Problem>>,
}

impl<'a> Env<'a> {
    pub fn new(syms: &'a Symbols, points: &'a [V3]) -> Env<'a> {
        Env { syms, points, problems: RefCell::new(Vec::new()) }
    }

    fn problem(&self, span: Span, msg: String) {
        self.problems.borrow_mut().push((span, msg));
    }
}

/// The numeric constants a node carries at its top: itself, a product's coefficient, a sum's
/// constant term and its terms' coefficients.
fn top_constants(a: &Arena, id: Id) -> Vec<f64> {
    let coef = |t: Id| match a.node(t) {
        Node::Num(n) => Some(n.to_f64()),
        Node::Mul(fs) => fs.first().and_then(|&f| a.as_num(f)).map(Num::to_f64),
        _ => None,
    };
    match a.node(id) {
        Node::Add(ts) => ts.iter().filter_map(|&t| coef(t)).collect(),
        _ => coef(id).into_iter().collect(),
    }
}

/// Whether `x` is NaN or larger than `limit` in magnitude.
fn exceeds(x: f64, limit: f64) -> bool {
    x.is_nan() || x.abs() > limit
}

/// The largest exponent among a node's top-level powers.
fn top_exponent(a: &Arena, id: Id) -> i64 {
    let exp = |t: Id| match a.node(t) {
        Node::Pow(_, k) => i64::from(*k).abs(),
        _ => 1,
    };
    match a.node(id) {
        Node::Mul(fs) => fs.iter().map(|&f| exp(f)).max().unwrap_or(1),
        _ => exp(id),
    }
}

/// Lowers a validated expression into the arena. Angles in degrees become radians.
///
/// Every operation that could leave the finite numbers is guarded: instead of dividing by a
/// zero, raising zero to a negative power or folding a constant beyond [`MAX_CONSTANT`], it
/// records a [`Problem`] and builds something finite in its place.
pub fn lower(a: &mut Arena, env: &Env, e: &Expr) -> Id {
    let id = lower_unchecked(a, env, e);
    let out_of_range = |v: &f64| exceeds(*v, MAX_CONSTANT) || (*v != 0.0 && v.abs() < 1.0 / MAX_CONSTANT);
    match top_constants(a, id).into_iter().find(out_of_range) {
        Some(v) if v.abs() > 1.0 => {
            env.problem(
                e.span(),
                format!(
                    "this expression folds to a constant of about {v:.1e}, beyond {MAX_CONSTANT:e}: change units, or make one of its factors a parameter"
                ),
            );
            a.one()
        }
        Some(v) => {
            env.problem(
                e.span(),
                format!(
                    "this expression folds to a constant of about {v:.1e}, below {:e} (its reciprocal would overflow): write 0 if it is zero, or change units",
                    1.0 / MAX_CONSTANT
                ),
            );
            a.one()
        }
        None => id,
    }
}

fn lower_unchecked(a: &mut Arena, env: &Env, e: &Expr) -> Id {
    match e {
        Expr::Num(n, _) => a.num(*n),
        Expr::Pi(_) => a.float(std::f64::consts::PI),
        Expr::Time(_) => a.sym("t", SymKind::Time),
        Expr::PathParam(_) => a.sym("s", SymKind::Path(0)),
        Expr::Param(p, _) => env.syms.params.get(p.index()).copied().unwrap_or_else(|| a.zero()),
        Expr::Coord(c, _) => env.syms.q.get(c.index()).copied().unwrap_or_else(|| a.zero()),
        Expr::PointCoord(p, axis, _) => match env.points.get(p.index()) {
            Some(v) => v[axis.index()],
            None => a.zero(),
        },
        Expr::Call(f, x, span) => {
            let x = lower(a, env, x);
            if let Some(n) = a.as_num(x) {
                let v = f.apply(n.to_f64());
                if exceeds(v, MAX_CONSTANT) {
                    let name = f.name();
                    env.problem(*span, format!("`{name}({n})` is not a finite number of magnitude at most {MAX_CONSTANT:e}: give `{name}` an argument in its domain"));
                    return a.one();
                }
                if n.is_zero() && matches!(f, Func::Sqrt) {
                    env.problem(
                        *span,
                        "`sqrt` of an expression that is zero here has an infinite derivative: write `0` instead"
                            .to_string(),
                    );
                    return a.zero();
                }
            }
            a.call(*f, x)
        }
        Expr::Neg(x, _) => {
            let x = lower(a, env, x);
            a.neg(x)
        }
        Expr::Bin(l, op, r, _) => {
            let (lv, rv) = (lower(a, env, l), lower(a, env, r));
            match op {
                BinOp::Add => a.add2(lv, rv),
                BinOp::Sub => a.sub(lv, rv),
                BinOp::Mul => a.mul2(lv, rv),
                BinOp::Div => {
                    if a.is_zero(rv) {
                        env.problem(r.span(), "division by zero: this denominator is zero here; remove the division or change the denominator".to_string());
                        return lv;
                    }
                    if top_constants(a, rv).iter().any(|c| exceeds(1.0 / c.abs(), MAX_CONSTANT)) {
                        env.problem(r.span(), format!("dividing by this overflows: its constant factor is smaller than 1/{MAX_CONSTANT:e}; change units"));
                        return lv;
                    }
                    a.div(lv, rv)
                }
            }
        }
        Expr::Pow(x, k, span) => {
            let xv = lower(a, env, x);
            let k = *k;
            if k < 0 && a.is_zero(xv) {
                env.problem(
                    x.span(),
                    format!(
                        "zero raised to the negative power {k} is a division by zero: change the base or the exponent"
                    ),
                );
                return xv;
            }
            let log_limit = MAX_CONSTANT.ln();
            let overflows =
                top_constants(a, xv).iter().any(|c| *c != 0.0 && exceeds(c.abs().ln() * f64::from(k), log_limit));
            if overflows {
                env.problem(
                    *span,
                    format!(
                        "`^{k}` makes a constant beyond {MAX_CONSTANT:e}: change units, or make the base a parameter"
                    ),
                );
                return xv;
            }
            if top_exponent(a, xv).saturating_mul(i64::from(k).abs()) > i64::from(MAX_EXPONENT) {
                env.problem(
                    *span,
                    format!("nested powers multiply to an exponent beyond {MAX_EXPONENT}: write a smaller power"),
                );
                return xv;
            }
            a.pow(xv, k)
        }
        Expr::Deg(x, _) => {
            let x = lower(a, env, x);
            let k = a.float(std::f64::consts::PI / 180.0);
            a.mul2(x, k)
        }
    }
}

/// Sine and cosine of a constant angle; exact for multiples of 90 degrees.
pub fn angle_sin_cos(a: &mut Arena, env: &Env, e: &Expr) -> (Id, Id) {
    let (inner, negate) = match e {
        Expr::Neg(x, _) => (&**x, true),
        x => (x, false),
    };
    if let Expr::Deg(x, _) = inner {
        let deg = lower(a, env, x);
        if let Some(Num::Rat(n, 1)) = a.as_num(deg) {
            let n = if negate { -n } else { n };
            if n % 90 == 0 {
                let (s, c) = match (n / 90).rem_euclid(4) {
                    0 => (0, 1),
                    1 => (1, 0),
                    2 => (0, -1),
                    _ => (-1, 0),
                };
                return (a.int(s), a.int(c));
            }
        }
    }
    let theta = lower(a, env, e);
    (a.sin(theta), a.cos(theta))
}

/// One link of the lowered chain.
#[derive(Debug, Clone)]
pub struct ChainLink {
    pub kind: JointKind,
    pub coord: CoordId,
    /// Constant transform from `J_{i-1}` (or the base) to `J_i` at `q_i = 0`.
    pub pre: Frame,
    /// Constant transform from `J_i` to the D-H link frame `B_i`.
    pub post: Frame,
    pub mass: Id,
    /// Centre of mass in `J_i`.
    pub com: V3,
    /// Inertia about the centre of mass in `J_i` axes.
    pub inertia: M3,
}

#[derive(Debug, Clone)]
pub struct Chain {
    pub links: Vec<ChainLink>,
    pub gravity: V3,
}

fn rx_tx(a: &mut Arena, sa: Id, ca: Id, len: Id) -> Frame {
    let rx = Frame::rot_x(a, sa, ca);
    let z = a.zero();
    let tx = Frame::trans(a, len, z, z);
    rx.then(a, &tx)
}

/// Lowers the D-H rows of a validated model.
pub fn build(a: &mut Arena, model: &Model, syms: &Symbols) -> Chain {
    build_checked(a, model, syms).0
}

/// [`build`], and what lowering refused on the way (empty for a validated model).
pub fn build_checked(a: &mut Arena, model: &Model, syms: &Symbols) -> (Chain, Vec<Problem>) {
    let env = Env::new(syms, &[]);
    let mut links = Vec::new();
    let mut prev_post = Frame::identity(a);
    for l in &model.links {
        let (sa, ca) = angle_sin_cos(a, &env, &l.alpha);
        let len = lower(a, &env, &l.a);
        let offset = l.offset.clone().unwrap_or_else(Expr::zero);
        let (theta0, d0) = match l.kind {
            JointKind::Revolute => (angle_sin_cos(a, &env, &offset), lower(a, &env, &l.fixed)),
            JointKind::Prismatic => (angle_sin_cos(a, &env, &l.fixed), lower(a, &env, &offset)),
        };
        let rz = Frame::rot_z(a, theta0.0, theta0.1);
        let z = a.zero();
        let tz = Frame::trans(a, z, z, d0);
        let joint_const = rz.then(a, &tz);
        let (pre, post) = match model.convention {
            Convention::Standard => {
                let pre = prev_post.then(a, &joint_const);
                let tx = Frame::trans(a, len, z, z);
                let rx = Frame::rot_x(a, sa, ca);
                (pre, tx.then(a, &rx))
            }
            Convention::Modified => {
                let rt = rx_tx(a, sa, ca, len);
                (rt.then(a, &joint_const), Frame::identity(a))
            }
        };
        prev_post = post;
        let mass = lower(a, &env, &l.mass);
        let com_b: V3 = [lower(a, &env, &l.com[0]), lower(a, &env, &l.com[1]), lower(a, &env, &l.com[2])];
        let com = post.apply(a, com_b);
        let i: Vec<Id> = l.inertia.iter().map(|e| lower(a, &env, e)).collect();
        let ib: M3 = [[i[0], i[3], i[4]], [i[3], i[1], i[5]], [i[4], i[5], i[2]]];
        let ri = mat_mul(a, &post.r, &ib);
        let inertia = mat_mul(a, &ri, &transpose(&post.r));
        links.push(ChainLink { kind: l.kind, coord: l.coord, pre, post, mass, com, inertia });
    }
    let gravity =
        [lower(a, &env, &model.gravity[0]), lower(a, &env, &model.gravity[1]), lower(a, &env, &model.gravity[2])];
    (Chain { links, gravity }, env.problems.into_inner())
}

impl ChainLink {
    /// `(R_i, p_i)`: `J_i` in `J_{i-1}` for the symbolic coordinate `q` (its sine and cosine for a
    /// revolute joint).
    pub fn joint_transform(&self, a: &mut Arena, q: Id) -> Frame {
        match self.kind {
            JointKind::Revolute => {
                let (s, c) = (a.sin(q), a.cos(q));
                let rz = Frame::rot_z(a, s, c);
                self.pre.then(a, &rz)
            }
            JointKind::Prismatic => {
                let z = a.zero();
                let tz = Frame::trans(a, z, z, q);
                self.pre.then(a, &tz)
            }
        }
    }
}

/// World poses of every joint frame `J_i`.
pub fn world_frames(a: &mut Arena, chain: &Chain, syms: &Symbols) -> Vec<Frame> {
    let mut w = Frame::identity(a);
    let mut out = Vec::new();
    for l in &chain.links {
        let x = l.joint_transform(a, syms.q[l.coord.index()]);
        w = w.then(a, &x);
        out.push(w);
    }
    out
}

/// A point given in link frame `B_l` coordinates, in world coordinates.
pub fn point_world(a: &mut Arena, chain: &Chain, world: &[Frame], link: LinkId, r: V3) -> V3 {
    let (Some(l), Some(w)) = (chain.links.get(link.index()), world.get(link.index())) else { return r };
    let in_j = l.post.apply(a, r);
    let rw = mat_vec(a, &w.r, in_j);
    v_add(a, rw, w.p)
}
