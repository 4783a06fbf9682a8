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

use crate::expr::{Arena, Func, Id, SymKind};
use crate::linalg::{mat_mul, mat_vec, transpose, v_add, Frame, M3, V3};
use crate::model::{Convention, JointKind, Model};
use crate::num::Num;
use crate::syntax::{BinOp, Ex, Unit};
use std::collections::HashMap;

/// Symbols of the model, created once so that their printed names are the declared ones.
#[derive(Debug, Clone)]
pub struct Symbols {
    pub q: Vec<Id>,
    pub qd: Vec<Id>,
    pub qdd: Vec<Id>,
    pub params: HashMap<String, Id>,
}

impl Symbols {
    pub fn new(a: &mut Arena, model: &Model) -> Symbols {
        let mut s = Symbols { q: vec![], qd: vec![], qdd: vec![], params: HashMap::new() };
        for (i, c) in model.coords.iter().enumerate() {
            s.q.push(a.sym(&c.to_string(), SymKind::Coord(i)));
            s.qd.push(a.sym(&format!("{c}_dot"), SymKind::Vel(i)));
            s.qdd.push(a.sym(&format!("{c}_ddot"), SymKind::Acc(i)));
        }
        for p in &model.params {
            let name = p.name.to_string();
            let id = a.sym(&name, SymKind::Param(name.clone()));
            s.params.insert(name, id);
        }
        s
    }
}

/// How names in an expression resolve while lowering.
#[derive(Debug)]
pub struct Env<'a> {
    pub syms: &'a Symbols,
    pub coords: &'a [String],
    /// World coordinates of each named point (constraints only).
    pub points: &'a HashMap<String, V3>,
}

/// Lowers a validated expression into the arena. Angles in degrees become radians.
pub fn lower(a: &mut Arena, env: &Env, e: &Ex) -> Id {
    match e {
        Ex::Num(n, _) => a.num(*n),
        Ex::Name(id) => {
            let s = id.to_string();
            if s == "pi" {
                return a.float(std::f64::consts::PI);
            }
            if s == "t" {
                return a.sym("t", SymKind::Time);
            }
            if let Some(&p) = env.syms.params.get(&s) {
                return p;
            }
            let i = env.coords.iter().position(|c| *c == s).expect("validated name");
            env.syms.q[i]
        }
        Ex::Field(p, f) => {
            let v = env.points[&p.to_string()];
            v[match f.to_string().as_str() {
                "x" => 0,
                "y" => 1,
                _ => 2,
            }]
        }
        Ex::Call(f, args) => {
            let func = Func::ALL.iter().find(|(n, _)| *f == n).expect("validated function").1;
            let x = lower(a, env, &args[0]);
            a.call(func, x)
        }
        Ex::Neg(x, _) => {
            let x = lower(a, env, x);
            a.neg(x)
        }
        Ex::Bin(l, op, r) => {
            let (l, r) = (lower(a, env, l), lower(a, env, r));
            match op {
                BinOp::Add => a.add2(l, r),
                BinOp::Sub => a.sub(l, r),
                BinOp::Mul => a.mul2(l, r),
                BinOp::Div => a.div(l, r),
            }
        }
        Ex::Pow(x, k, _) => {
            let x = lower(a, env, x);
            a.pow(x, *k)
        }
        Ex::Angle(x, Unit::Rad, _) => lower(a, env, x),
        Ex::Angle(x, Unit::Deg, _) => {
            let x = lower(a, env, x);
            let k = a.float(std::f64::consts::PI / 180.0);
            a.mul2(x, k)
        }
    }
}

/// Sine and cosine of a constant angle; exact for multiples of 90 degrees.
pub fn angle_sin_cos(a: &mut Arena, env: &Env, e: &Ex) -> (Id, Id) {
    let (inner, negate) = match e {
        Ex::Neg(x, _) => (&**x, true),
        x => (x, false),
    };
    if let Ex::Angle(x, Unit::Deg, _) = inner {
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
    pub coord: usize,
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
    let coords: Vec<String> = model.coords.iter().map(|c| c.to_string()).collect();
    let no_points = HashMap::new();
    let env = Env { syms, coords: &coords, points: &no_points };
    let mut links = Vec::new();
    let mut prev_post = Frame::identity(a);
    for l in &model.links {
        let (sa, ca) = angle_sin_cos(a, &env, &l.alpha);
        let len = lower(a, &env, &l.a);
        let offset = l.offset.clone().unwrap_or(Ex::Num(Num::ZERO, proc_macro2::Span::call_site()));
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
    Chain { links, gravity }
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
        let x = l.joint_transform(a, syms.q[l.coord]);
        w = w.then(a, &x);
        out.push(w);
    }
    out
}

/// A point given in link frame `B_l` coordinates, in world coordinates.
pub fn point_world(a: &mut Arena, chain: &Chain, world: &[Frame], link: usize, r: V3) -> V3 {
    let in_j = chain.links[link].post.apply(a, r);
    let rw = mat_vec(a, &world[link].r, in_j);
    v_add(a, rw, world[link].p)
}
