//! Properties of the symbolic engine on random expressions and random chains.

use gpme_gen::diff::Differ;
use gpme_gen::expr::{eval, Arena, Func, Id, SymKind};
use gpme_gen::num::Num;
use gpme_gen::schedule::{factor_roots, Program};
use gpme_runtime::numeric::{Chain, Joint, NumericModel};
use gpme_runtime::{Convention, JointKind};
use gpme_tests::{rel_diff, Rng};
use nalgebra::{Matrix3, Vector3};

/// A random expression over three coordinates, and the same expression evaluated directly in
/// floating point (the reference that construction-time simplification must preserve).
fn random_expr(a: &mut Arena, rng: &mut Rng, x: &[f64; 3], depth: u32) -> (Id, f64) {
    let pick = rng.next_u64() % if depth == 0 { 2 } else { 9 };
    match pick {
        0 => {
            let i = (rng.next_u64() % 3) as usize;
            (a.sym(&format!("q{i}"), SymKind::Coord(i)), x[i])
        }
        1 => {
            let n = (rng.next_u64() % 7) as i64 - 3;
            let d = (rng.next_u64() % 4) as i64 + 1;
            (a.num(Num::rat(n as i128, d as i128)), n as f64 / d as f64)
        }
        2 | 3 => {
            let (l, lv) = random_expr(a, rng, x, depth - 1);
            let (r, rv) = random_expr(a, rng, x, depth - 1);
            (a.add(&[l, r]), lv + rv)
        }
        4 | 5 => {
            let (l, lv) = random_expr(a, rng, x, depth - 1);
            let (r, rv) = random_expr(a, rng, x, depth - 1);
            (a.mul(&[l, r]), lv * rv)
        }
        6 => {
            let (b, bv) = random_expr(a, rng, x, depth - 1);
            let k = (rng.next_u64() % 3) as i32 + 1;
            (a.pow(b, k), bv.powi(k))
        }
        7 => {
            let (b, bv) = random_expr(a, rng, x, depth - 1);
            (a.call(Func::Sin, b), bv.sin())
        }
        _ => {
            let (b, bv) = random_expr(a, rng, x, depth - 1);
            (a.call(Func::Cos, b), bv.cos())
        }
    }
}

fn bind(x: [f64; 3]) -> impl Fn(&SymKind) -> Option<f64> {
    move |k: &SymKind| match k {
        SymKind::Coord(i) => Some(x[*i]),
        _ => None,
    }
}

#[test]
fn simplification_and_schedule_preserve_values() {
    let mut rng = Rng::new(11);
    for case in 0..500 {
        let x = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let mut a = Arena::new();
        let (e, direct) = random_expr(&mut a, &mut rng, &x, 5);
        let (f, direct_f) = random_expr(&mut a, &mut rng, &x, 4);
        let built = eval(&a, &[e, f], &bind(x)).unwrap();
        let scheduled = Program::new(&a, &[e, f]).eval(&a, &bind(x)).unwrap();
        let d = rel_diff(&[direct, direct_f], &built);
        assert!(d < 1e-12, "case {case}: simplified value {built:?} vs direct {direct}, {direct_f}");
        assert!(rel_diff(&built, &scheduled) < 1e-13, "case {case}: schedule {scheduled:?} vs {built:?}");
        // Factored, both ways, and the program the emitter keeps (which names its pairs past
        // the arena as factoring left it).
        for own_terms_only in [false, true] {
            let roots = factor_roots(&mut a, &[e, f], own_terms_only);
            let factored = eval(&a, &roots, &bind(x)).unwrap();
            assert!(rel_diff(&built, &factored) < 1e-12, "case {case}: factored {factored:?} vs {built:?}");
        }
        let program = Program::cheapest(&mut a, &[e, f]);
        let kept = program.eval(&a, &bind(x)).unwrap();
        assert!(rel_diff(&built, &kept) < 1e-12, "case {case}: the cheapest program {kept:?} vs {built:?}");
    }
}

#[test]
fn derivatives_match_central_differences() {
    let mut rng = Rng::new(12);
    for case in 0..300 {
        let x = [rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)];
        let mut a = Arena::new();
        let (e, _) = random_expr(&mut a, &mut rng, &x, 4);
        let mut differ = Differ::new();
        for i in 0..3 {
            let q = a.sym(&format!("q{i}"), SymKind::Coord(i));
            let de = differ.diff(&mut a, e, q);
            let exact = eval(&a, &[de], &bind(x)).unwrap()[0];
            let h = 1e-5;
            let (mut xp, mut xm) = (x, x);
            xp[i] += h;
            xm[i] -= h;
            let fd = (eval(&a, &[e], &bind(xp)).unwrap()[0] - eval(&a, &[e], &bind(xm)).unwrap()[0]) / (2.0 * h);
            let scale = 1.0 + exact.abs().max(fd.abs());
            assert!((exact - fd).abs() < 1e-5 * scale, "case {case}, d/dq{i}: symbolic {exact} vs difference {fd}");
        }
    }
}

/// A number as declaration tokens (unsuffixed, sign as a separate token).
fn lit(x: f64) -> proc_macro2::TokenStream {
    let l = proc_macro2::Literal::f64_unsuffixed(x.abs());
    if x < 0.0 {
        quote::quote! { -#l }
    } else {
        quote::quote! { #l }
    }
}

/// A random chain, declared through the macro's front end and evaluated through the arena, against
/// the numeric path with the same data.
fn random_chain(rng: &mut Rng, n: usize, modified: bool) -> (proc_macro2::TokenStream, NumericModel) {
    let mut links = Vec::new();
    let mut joints = Vec::new();
    let coords: Vec<proc_macro2::Ident> = (0..n).map(|i| quote::format_ident!("q{}", i)).collect();
    for c in &coords {
        let prismatic = rng.next_u64().is_multiple_of(4);
        let alpha_deg = [0i64, 90, -90, 180, 30][(rng.next_u64() % 5) as usize];
        let (a, d) = (rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
        let theta_deg = [0i64, 90, -45][(rng.next_u64() % 3) as usize];
        let mass = rng.uniform(0.1, 3.0);
        let com = [rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)];
        // A box's principal moments, then rotated by a random angle about z: physical, non-diagonal.
        let (bx, by, bz) = (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
        let (ix, iy, iz) =
            (mass * (by * by + bz * bz) / 12.0, mass * (bx * bx + bz * bz) / 12.0, mass * (bx * bx + by * by) / 12.0);
        let phi: f64 = rng.uniform(0.0, 3.0);
        let (s, cs) = phi.sin_cos();
        let r = Matrix3::new(cs, -s, 0.0, s, cs, 0.0, 0.0, 0.0, 1.0);
        let inertia = r * Matrix3::from_diagonal(&Vector3::new(ix, iy, iz)) * r.transpose();
        let (xx, yy, zz, xy) = (inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)], inertia[(0, 1)]);
        let [cx, cy, cz] = com;
        let (la, ld, lm, lcx, lcy, lcz) = (lit(a), lit(d), lit(mass), lit(cx), lit(cy), lit(cz));
        let (lxx, lyy, lzz, lxy) = (lit(xx), lit(yy), lit(zz), lit(xy));
        let alpha = lit(alpha_deg as f64);
        let theta = lit(theta_deg as f64);
        let tokens = if prismatic {
            quote::quote! { link prismatic { theta: #theta deg, d: #c, a: #la, alpha: #alpha deg, mass: #lm,
            com: [#lcx, #lcy, #lcz], inertia: { xx: #lxx, yy: #lyy, zz: #lzz, xy: #lxy } } }
        } else {
            quote::quote! { link revolute { theta: #c, d: #ld, a: #la, alpha: #alpha deg, mass: #lm,
            com: [#lcx, #lcy, #lcz], inertia: { xx: #lxx, yy: #lyy, zz: #lzz, xy: #lxy } } }
        };
        links.push(tokens);
        let kind = if prismatic { JointKind::Prismatic } else { JointKind::Revolute };
        let mut j = Joint::new(kind, (theta_deg as f64).to_radians(), d, a, (alpha_deg as f64).to_radians());
        if prismatic {
            j.d = 0.0;
        } else {
            j.theta = 0.0;
        }
        j.mass = mass;
        j.com = Vector3::new(cx, cy, cz);
        j.inertia = inertia;
        joints.push(j);
    }
    let conv = if modified { quote::quote!(modified) } else { quote::quote!(standard) };
    let decl = quote::quote! { pub mod random { convention: #conv; coordinates { #(#coords),* } #(#links)* } };
    let chain = Chain {
        convention: if modified { Convention::Modified } else { Convention::Standard },
        joints,
        gravity: Vector3::new(0.0, 0.0, -9.81),
    };
    let numeric = NumericModel {
        name: "random".into(),
        coordinates: coords.iter().map(|c| c.to_string()).collect(),
        chain,
        points: vec![],
        constraints: vec![],
        independent: (0..n).collect(),
        tip: None,
        time_law: None,
        tasks: vec![],
    };
    (decl, numeric)
}

#[test]
fn random_chains_of_1_to_7_joints_match_numeric_path() {
    let mut rng = Rng::new(13);
    for case in 0..42 {
        let n = case % 7 + 1;
        let modified = case % 2 == 1;
        let (decl, numeric) = random_chain(&mut rng, n, modified);
        let model = gpme_gen::parse(decl).unwrap_or_else(|e| panic!("case {case}: {e}"));
        let eq = gpme_gen::dynamics::derive(&model);
        for _ in 0..5 {
            let q = rng.vec(n, -3.0, 3.0);
            let qd = rng.vec(n, -2.0, 2.0);
            let qdd = rng.vec(n, -4.0, 4.0);
            let b = |k: &SymKind| match k {
                SymKind::Coord(i) => Some(q[*i]),
                SymKind::Vel(i) => Some(qd[*i]),
                SymKind::Acc(i) => Some(qdd[*i]),
                _ => None,
            };
            let mass: Vec<Id> = eq.mass.iter().flatten().copied().collect();
            let m = eval(&eq.arena, &mass, &b).unwrap();
            let mn = numeric.mass_matrix(&q);
            let mn: Vec<f64> = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| mn[(i, j)]).collect();
            assert!(rel_diff(&m, &mn) < 1e-10, "case {case} ({n} joints, modified {modified}): M {m:?} vs {mn:?}");
            let h = eval(&eq.arena, &eq.coriolis, &b).unwrap();
            assert!(
                rel_diff(&h, &numeric.coriolis(&q, &qd)) < 1e-10,
                "case {case}: h {h:?} vs {:?}",
                numeric.coriolis(&q, &qd)
            );
            let g = eval(&eq.arena, &eq.gravity, &b).unwrap();
            assert!(rel_diff(&g, &numeric.gravity(&q)) < 1e-10, "case {case}: g {g:?} vs {:?}", numeric.gravity(&q));
            let tau = eval(&eq.arena, &eq.torques, &b).unwrap();
            let (tn, wn) = numeric.inverse_dynamics(&q, &qd, &qdd);
            assert!(rel_diff(&tau, &tn) < 1e-10, "case {case}: tau");
            let wf: Vec<Id> = eq.wrenches.iter().flat_map(|w| w.force.into_iter().chain(w.moment)).collect();
            let w = eval(&eq.arena, &wf, &b).unwrap();
            let wnf: Vec<f64> = wn.iter().flat_map(|w| w.force.into_iter().chain(w.moment)).collect();
            assert!(rel_diff(&w, &wnf) < 1e-10, "case {case}: wrenches {w:?} vs {wnf:?}");
            let tip = eval(&eq.arena, &eq.tip_origin.drift, &b).unwrap();
            assert!(rel_diff(&tip, &numeric.tip(&q, &qd).drift) < 1e-10, "case {case}: tip drift");
        }
    }
}
