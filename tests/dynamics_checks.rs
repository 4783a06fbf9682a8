//! Checks of generated models on their own: finite differences, symmetry and definiteness of M,
//! energy, and the planar arm's textbook closed form.

use gpme::runtime::{Model, NormalForceMap, PointKinematics, Projected, Terms};
use gpme_models::{panda, paper_4link, planar_2r, puma560};
use gpme_tests::{rel_diff, Rng};
use nalgebra::DMatrix;

fn arr<const N: usize>(v: &[f64]) -> [f64; N] {
    std::array::from_fn(|i| v[i])
}

/// C against central differences of the position, d against differences of C qd along qd.
fn check_point<const N: usize, const M: usize>(model: &impl Model<N, M>, seed: u64) {
    let mut rng = Rng::new(seed);
    let h = 1e-6;
    for _ in 0..50 {
        let q: [f64; N] = arr(&rng.vec(N, -2.0, 2.0));
        let qd: [f64; N] = arr(&rng.vec(N, -1.0, 1.0));
        let mut p = PointKinematics::<N>::default();
        model.tip(&q, &qd, &mut p);
        let at = |q: &[f64; N]| {
            let mut o = PointKinematics::<N>::default();
            model.tip(q, &qd, &mut o);
            o
        };
        for i in 0..N {
            let (mut qp, mut qm) = (q, q);
            qp[i] += h;
            qm[i] -= h;
            let (a, b) = (at(&qp), at(&qm));
            for r in 0..3 {
                let fd = (a.position[r] - b.position[r]) / (2.0 * h);
                assert!((fd - p.jacobian[r][i]).abs() < 1e-7, "C[{r}][{i}]: {} vs difference {fd}", p.jacobian[r][i]);
            }
        }
        // d = sum_i d(C qd)/dq_i qd_i: the derivative of C qd along the direction qd.
        let cq = |o: &PointKinematics<N>, r: usize| (0..N).map(|i| o.jacobian[r][i] * qd[i]).sum::<f64>();
        let qp: [f64; N] = std::array::from_fn(|i| q[i] + h * qd[i]);
        let qm: [f64; N] = std::array::from_fn(|i| q[i] - h * qd[i]);
        let (a, b) = (at(&qp), at(&qm));
        for r in 0..3 {
            let fd = (cq(&a, r) - cq(&b, r)) / (2.0 * h);
            assert!((fd - p.drift[r]).abs() < 1e-6 * (1.0 + fd.abs()), "d[{r}]: {} vs difference {fd}", p.drift[r]);
        }
    }
}

/// M symmetric positive definite and 0.5 qd' M qd equal to the kinetic energy.
fn check_mass<const N: usize, const M: usize>(model: &impl Model<N, M>, seed: u64) {
    let mut rng = Rng::new(seed);
    for _ in 0..100 {
        let q: [f64; N] = arr(&rng.vec(N, -3.0, 3.0));
        let qd: [f64; N] = arr(&rng.vec(N, -2.0, 2.0));
        let mut m = [[0.0; N]; N];
        model.mass_matrix(&q, &mut m);
        let dm = DMatrix::from_fn(N, N, |i, j| m[i][j]);
        assert!((&dm - dm.transpose()).amax() <= 1e-14 * dm.amax(), "M not symmetric");
        assert!(dm.clone().cholesky().is_some(), "M not positive definite at {q:?}");
        let quad: f64 = (0..N).map(|i| (0..N).map(|j| 0.5 * qd[i] * m[i][j] * qd[j]).sum::<f64>()).sum();
        let ke = model.kinetic_energy(&q, &qd);
        assert!((quad - ke).abs() <= 1e-12 * ke.abs().max(1e-12), "0.5 qd'M qd = {quad} but E_k = {ke}");
    }
}

/// g is the gradient of the potential energy.
fn check_gravity<const N: usize, const M: usize>(model: &impl Model<N, M>, seed: u64) {
    let mut rng = Rng::new(seed);
    for _ in 0..30 {
        let q: [f64; N] = arr(&rng.vec(N, -3.0, 3.0));
        let mut g = [0.0; N];
        model.gravity(&q, &mut g);
        for i in 0..N {
            let (mut qp, mut qm) = (q, q);
            qp[i] += 1e-6;
            qm[i] -= 1e-6;
            let fd = (model.potential_energy(&qp) - model.potential_energy(&qm)) / 2e-6;
            assert!((fd - g[i]).abs() < 1e-6 * (1.0 + fd.abs()), "g[{i}] = {} but dE_p/dq = {fd}", g[i]);
        }
    }
}

#[test]
fn point_jacobians_and_drifts_match_finite_differences() {
    check_point(&paper_4link::Model::default(), 21);
    check_point(&puma560::Model::default(), 22);
    check_point(&planar_2r::Model::default(), 23);
    check_point(&panda::Model::default(), 24);
}

#[test]
fn mass_matrices_are_spd_and_give_the_kinetic_energy() {
    check_mass(&paper_4link::Model::default(), 31);
    check_mass(&puma560::Model::default(), 32);
    check_mass(&planar_2r::Model::default(), 33);
    check_mass(&panda::Model::default(), 34);
}

#[test]
fn gravity_is_the_gradient_of_the_potential() {
    check_gravity(&paper_4link::Model::default(), 41);
    check_gravity(&puma560::Model::default(), 42);
    check_gravity(&planar_2r::Model::default(), 43);
    check_gravity(&panda::Model::default(), 44);
}

#[test]
fn constraint_rows_and_bias_match_finite_differences() {
    let model = paper_4link::Model::default();
    let mut rng = Rng::new(51);
    let h = 1e-6;
    for _ in 0..50 {
        let q: [f64; 4] = arr(&rng.vec(4, -2.0, 2.0));
        let qd: [f64; 4] = arr(&rng.vec(4, -1.0, 1.0));
        let mut t = Terms::<4, 2>::default();
        model.terms(&q, &qd, 0.0, &mut t);
        let phi = |q: &[f64; 4]| {
            let mut o = [0.0; 2];
            model.constraints(q, 0.0, &mut o);
            o
        };
        for i in 0..4 {
            let (mut qp, mut qm) = (q, q);
            qp[i] += h;
            qm[i] -= h;
            let (a, b) = (phi(&qp), phi(&qm));
            for k in 0..2 {
                let fd = (a[k] - b[k]) / (2.0 * h);
                assert!((fd - t.a[k][i]).abs() < 1e-6 * (1.0 + fd.abs()), "A[{k}][{i}] = {} vs {fd}", t.a[k][i]);
            }
        }
        // b = d/dt(A) qd along the motion: second difference of Phi along qd.
        let qp: [f64; 4] = std::array::from_fn(|i| q[i] + 1e-4 * qd[i]);
        let qm: [f64; 4] = std::array::from_fn(|i| q[i] - 1e-4 * qd[i]);
        let (p0, pp, pm) = (phi(&q), phi(&qp), phi(&qm));
        for k in 0..2 {
            let fd = (pp[k] - 2.0 * p0[k] + pm[k]) / 1e-8;
            assert!((fd - t.b[k]).abs() < 1e-5 * (1.0 + fd.abs()), "b[{k}] = {} vs {fd}", t.b[k]);
        }
    }
}

/// The textbook planar 2R arm (uniform rods, centres at mid-length), with non-default parameters.
#[test]
fn planar_2r_matches_closed_form() {
    let mut model = planar_2r::Model::default();
    let (m1, m2, l1, l2, g0) = (2.3, 1.1, 0.9, 0.6, 9.7);
    for (name, v) in [("m1", m1), ("m2", m2), ("l1", l1), ("l2", l2), ("g0", g0)] {
        model.set_param(name, v).unwrap();
    }
    assert!(model.set_param("l3", 1.0).is_err());
    let (r1, r2) = (l1 / 2.0, l2 / 2.0);
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    let mut rng = Rng::new(61);
    for _ in 0..100 {
        let q: [f64; 2] = arr(&rng.vec(2, -3.0, 3.0));
        let qd: [f64; 2] = arr(&rng.vec(2, -2.0, 2.0));
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = i1 + i2 + m1 * r1 * r1 + m2 * (l1 * l1 + r2 * r2 + 2.0 * l1 * r2 * c2);
        let m12 = i2 + m2 * (r2 * r2 + l1 * r2 * c2);
        let m22 = i2 + m2 * r2 * r2;
        let hh = -m2 * l1 * r2 * s2;
        let h = [hh * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), -hh * qd[0] * qd[0]];
        let g = [
            (m1 * r1 + m2 * l1) * g0 * q[0].cos() + m2 * r2 * g0 * (q[0] + q[1]).cos(),
            m2 * r2 * g0 * (q[0] + q[1]).cos(),
        ];
        let mut t = Terms::<2, 0>::default();
        model.terms(&q, &qd, 0.0, &mut t);
        assert!(rel_diff(&[t.mass[0][0], t.mass[0][1], t.mass[1][0], t.mass[1][1]], &[m11, m12, m12, m22]) < 1e-13);
        assert!(rel_diff(&t.coriolis, &h) < 1e-12, "h {:?} vs {h:?}", t.coriolis);
        assert!(rel_diff(&t.gravity, &g) < 1e-12, "g {:?} vs {g:?}", t.gravity);
    }
}

#[test]
fn structural_zeros_are_exact() {
    // alpha = 90 deg must fold to exact 0 and 1: the paper model's T1 has exact zeros.
    let model = paper_4link::Model::default();
    let mut t = [[[f64::NAN; 4]; 4]; 4];
    model.transforms(&[0.7, 0.1, 0.2, 0.3], &mut t);
    assert_eq!(t[0][0][1], 0.0);
    assert_eq!(t[0][2][1], 1.0);
    assert_eq!(t[0][2][2], 0.0);
    assert!(paper_4link::INFO.equations.contains("T1[2][1] = 1\n"));
}

gpme::gpme_model! {
    /// A rheonomic test case: the planar arm's tip x programmed as a function of time.
    pub mod moving_target {
        gravity: [0, -9.81, 0];
        params { amp: 0.2 }
        coordinates { q1, q2 }
        link revolute { theta: q1, a: 1.0, alpha: 0 deg, mass: 1.0, com: [-0.5, 0, 0], inertia: { yy: 0.08, zz: 0.08 } }
        link revolute { theta: q2, a: 0.7, alpha: 0 deg, mass: 0.8, com: [-0.35, 0, 0], inertia: { yy: 0.03, zz: 0.03 } }
        point tip: link 2, [0, 0, 0];
        constraint track: tip.x = 0.5 + amp * sin(3 * t) + q2^2 / 10;
        independent { q1 }
    }
}

/// Phi_t and b of a constraint that depends on t (and on q directly) against differences of Phi
/// along the motion (q + qd s, t + s): dPhi/ds = A qd + Phi_t, d2Phi/ds2 = b at qdd = 0.
#[test]
fn time_dependent_constraint_terms_match_finite_differences() {
    let model = moving_target::Model::default();
    let mut rng = Rng::new(71);
    for _ in 0..50 {
        let q: [f64; 2] = arr(&rng.vec(2, -2.0, 2.0));
        let qd: [f64; 2] = arr(&rng.vec(2, -1.0, 1.0));
        let t = rng.uniform(0.0, 2.0);
        let phi = |s: f64| {
            let mut o = [0.0; 1];
            model.constraints(&[q[0] + s * qd[0], q[1] + s * qd[1]], t + s, &mut o);
            o[0]
        };
        let (mut a, mut phi_t, mut b) = ([[0.0; 2]; 1], [0.0; 1], [0.0; 1]);
        model.constraint_jacobian(&q, t, &mut a, &mut phi_t);
        model.constraint_bias(&q, &qd, t, &mut b);
        let h = 1e-4;
        let d1 = (phi(h) - phi(-h)) / (2.0 * h);
        let d2 = (phi(h) - 2.0 * phi(0.0) + phi(-h)) / (h * h);
        let rate = a[0][0] * qd[0] + a[0][1] * qd[1] + phi_t[0];
        assert!((d1 - rate).abs() < 1e-7, "dPhi/dt {rate} vs {d1}");
        assert!((d2 - b[0]).abs() < 1e-5 * (1.0 + d2.abs()), "b {} vs {d2}", b[0]);
        // Phi = tip.x - 0.5 - amp sin(3t) - q2^2/10, so Phi_t = -3 amp cos(3t) exactly.
        assert!((phi_t[0] + 0.6 * (3.0 * t).cos()).abs() < 1e-14, "Phi_t {}", phi_t[0]);
    }
}

/// `f0 + f1 qdd` reproduces the Newton-Euler joint forces; the one-pass
/// `terms_and_normal_force_map` gives what `terms` and `joint_force_map` give apart.
fn check_force_map<const N: usize, const M: usize>(model: &impl Model<N, M>, seed: u64) {
    let mut rng = Rng::new(seed);
    for _ in 0..50 {
        let q: [f64; N] = arr(&rng.vec(N, -3.0, 3.0));
        let qd: [f64; N] = arr(&rng.vec(N, -2.0, 2.0));
        let qdd: [f64; N] = arr(&rng.vec(N, -5.0, 5.0));
        let (mut f0, mut f1) = ([[0.0; 3]; N], [[[0.0; N]; 3]; N]);
        model.joint_force_map(&q, &qd, &mut f0, &mut f1);
        let (mut terms, mut both) = (Terms::<N, M>::default(), Terms::<N, M>::default());
        model.terms(&q, &qd, 0.3, &mut terms);
        let mut normal = nan_normal_map::<N>();
        model.terms_and_normal_force_map(&q, &qd, 0.3, &mut both, &mut normal);
        let flat = |t: &Terms<N, M>| -> Vec<f64> {
            let rows = t.mass.iter().flatten().chain(t.a.iter().flatten());
            rows.chain(&t.coriolis).chain(&t.gravity).chain(&t.b).copied().collect()
        };
        assert!(rel_diff(&flat(&both), &flat(&terms)) < 1e-13, "terms in one pass with the force map");
        let apart = NormalForceMap::from_joint_force_map(&f0, &f1);
        assert!(
            rel_diff(&flat_map(&normal), &flat_map(&apart)) < 1e-13,
            "the normal-force map in one pass with the terms"
        );
        let mut w = [gpme::Wrench::default(); N];
        model.joint_wrenches(&q, &qd, &qdd, &mut w);
        for i in 0..N {
            let f: Vec<f64> = (0..3).map(|r| f0[i][r] + (0..N).map(|c| f1[i][r][c] * qdd[c]).sum::<f64>()).collect();
            assert!(rel_diff(&f, &w[i].force) < 1e-12, "joint {i}: {f:?} vs {:?}", w[i].force);
        }
    }
}

#[test]
fn joint_force_maps_reproduce_newton_euler() {
    check_force_map(&paper_4link::Model::default(), 91);
    check_force_map(&puma560::Model::default(), 92);
    check_force_map(&planar_2r::Model::default(), 93);
    check_force_map(&panda::Model::default(), 94);
    check_force_map(&gpme_cli::study::numeric_paper_model().unwrap(), 95);
}

/// The one-pass `sample_terms` gives what `constraints`, `constraint_jacobian` and the energies
/// give apart (timed models too, where `Phi` and `phi_t` depend on `t`).
fn check_sample_terms<const N: usize, const M: usize>(model: &impl Model<N, M>, seed: u64) {
    let mut rng = Rng::new(seed);
    for _ in 0..50 {
        let q: [f64; N] = arr(&rng.vec(N, -3.0, 3.0));
        let qd: [f64; N] = arr(&rng.vec(N, -2.0, 2.0));
        let t = rng.vec(1, 0.0, 1.0)[0];
        let (mut phi, mut a, mut phi_t) = ([0.0; M], [[0.0; N]; M], [0.0; M]);
        model.constraints(&q, t, &mut phi);
        model.constraint_jacobian(&q, t, &mut a, &mut phi_t);
        let apart = [model.kinetic_energy(&q, &qd), model.potential_energy(&q)];
        let (mut phi1, mut a1, mut phi_t1) = ([0.0; M], [[0.0; N]; M], [0.0; M]);
        let (ek, ep) = model.sample_terms(&q, &qd, t, &mut phi1, &mut a1, &mut phi_t1);
        let flat = |phi: &[f64; M], a: &[[f64; N]; M], phi_t: &[f64; M], e: [f64; 2]| -> Vec<f64> {
            phi.iter().chain(a.iter().flatten()).chain(phi_t).chain(&e).copied().collect()
        };
        let (one, two) = (flat(&phi1, &a1, &phi_t1, [ek, ep]), flat(&phi, &a, &phi_t, apart));
        assert!(rel_diff(&one, &two) < 1e-13, "{one:?} vs {two:?}");
    }
}

#[test]
fn sample_terms_in_one_pass_give_what_the_functions_give_apart() {
    check_sample_terms(&paper_4link::Model::default(), 101);
    check_sample_terms(&gpme_models::paper_4link_timed::Model::default(), 102);
    check_sample_terms(&gpme_models::puma560_circle::Model::default(), 103);
    check_sample_terms(&panda::Model::default(), 104);
}

fn nan_terms<const N: usize, const M: usize>() -> Terms<N, M> {
    let nan = f64::NAN;
    Terms { mass: [[nan; N]; N], coriolis: [nan; N], gravity: [nan; N], a: [[nan; N]; M], b: [nan; M] }
}

/// A map every entry of which a call must write (a stage keeps it from one state to the next).
fn nan_normal_map<const N: usize>() -> NormalForceMap<N> {
    NormalForceMap { f0: [[f64::NAN; 2]; N], f1: [[[f64::NAN; N]; 2]; N] }
}

fn flat_map<const N: usize>(map: &NormalForceMap<N>) -> Vec<f64> {
    map.f0.iter().flatten().chain(map.f1.iter().flatten().flatten()).copied().collect()
}

/// The projection of eq. (12) a generated model computes with its terms (`K_dc^-1` by its
/// adjugate) is the runtime's numeric projection of those terms (by LU), field by field; the
/// one-pass versions give what `terms` and `terms_and_normal_force_map` give; and whichever
/// projection a stage uses, its solve is the multiplier form's `qdd` (block elimination on the
/// terms, no split). `projects` says whether the model computes the projection (one to three
/// constraints) or leaves it to the runtime.
fn check_projection<const N: usize, const M: usize>(model: &impl Model<N, M>, projects: bool, seed: u64) {
    use gpme::runtime::gpme::{multiplier_form, project, Gpme};
    let split = model.split().unwrap();
    let n = N - M;
    let mut rng = Rng::new(seed);
    let mut checked = 0;
    for _ in 0..200 {
        let q: [f64; N] = arr(&rng.vec(N, -3.0, 3.0));
        let qd: [f64; N] = arr(&rng.vec(N, -2.0, 2.0));
        let t = rng.vec(1, 0.0, 1.0)[0];
        // The terms start as NaN: a stage keeps them in its workspace from one state to the
        // next, so every entry must be written by every call.
        let mut terms = nan_terms::<N, M>();
        model.terms(&q, &qd, t, &mut terms);
        let flat_terms = |t: &Terms<N, M>| -> Vec<f64> {
            let rows = t.mass.iter().flatten().chain(t.a.iter().flatten());
            rows.chain(&t.coriolis).chain(&t.gravity).chain(&t.b).copied().collect()
        };
        assert!(flat_terms(&terms).iter().all(|x| x.is_finite()), "terms left an entry unwritten");
        let (mut one, mut generated) = (nan_terms::<N, M>(), Projected::<N, M>::default());
        assert_eq!(model.projected_terms(&q, &qd, t, &mut one, &mut generated), projects);
        let (mut two, mut with_map) = (nan_terms::<N, M>(), Projected::<N, M>::default());
        let mut normal = nan_normal_map::<N>();
        let claimed = model.projected_terms_and_normal_force_map(&q, &qd, t, &mut two, &mut with_map, &mut normal);
        assert_eq!(claimed, projects);
        if projects {
            assert!(rel_diff(&flat_terms(&one), &flat_terms(&terms)) < 1e-13, "terms with the projection");
            assert!(rel_diff(&flat_terms(&two), &flat_terms(&terms)) < 1e-13, "terms with projection and map");
            let (mut apart, mut three) = (nan_normal_map::<N>(), nan_terms::<N, M>());
            model.terms_and_normal_force_map(&q, &qd, t, &mut three, &mut apart);
            assert!(rel_diff(&flat_terms(&three), &flat_terms(&terms)) < 1e-13, "terms with the map");
            assert!(flat_map(&normal).iter().all(|x| x.is_finite()), "the map left an entry unwritten");
            assert!(
                rel_diff(&flat_map(&normal), &flat_map(&apart)) < 1e-13,
                "the normal-force map with the projection"
            );
        }
        let mut numeric = Projected::<N, M>::default();
        if project(&terms, &split, &mut numeric).is_err() {
            continue;
        }
        // A K_dc close to singular amplifies the round-off of every way; those states say
        // nothing about the formulas.
        let norm = |rows: &mut dyn Iterator<Item = Vec<f64>>| {
            rows.map(|r| r.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max)
        };
        let kdc = norm(&mut terms.a.iter().map(|row| split.dependent().map(|l| row[l]).to_vec()));
        if kdc * norm(&mut numeric.kdc_inv.iter().map(|r| r.to_vec())) > 1e3 {
            continue;
        }
        checked += 1;
        // The entries a solve reads, one field at a time.
        let fields = |p: &Projected<N, M>| -> [Vec<f64>; 4] {
            [
                p.kdc_inv.iter().flatten().copied().collect(),
                p.d.iter().flat_map(|row| row[..n].to_vec()).collect(),
                (0..n).flat_map(|r| p.mass[r][..=r].to_vec()).collect(),
                p.mass_dependent[..n].iter().flatten().copied().collect(),
            ]
        };
        let used = if projects { generated } else { numeric };
        if projects {
            let names = ["K_dc^-1", "D", "T'MT", "T'M_dc"];
            for (k, ((g, w), x)) in fields(&generated).iter().zip(&fields(&with_map)).zip(&fields(&numeric)).enumerate()
            {
                if g.is_empty() {
                    continue;
                }
                assert!(rel_diff(g, x) < 1e-9, "{} at q = {q:?}: {g:?} vs {x:?}", names[k]);
                assert!(rel_diff(w, g) < 1e-13, "{} in one pass with the force map", names[k]);
            }
        }
        let f: [f64; N] = arr(&rng.vec(N, -20.0, 20.0));
        let qdd = Gpme::factor(&used, &terms.a, &split).unwrap().solve(&f, &terms.b);
        let (by_multipliers, _) = multiplier_form(&terms, &f, &terms.b).unwrap();
        assert!(rel_diff(&qdd, &by_multipliers) < 1e-8, "at q = {q:?}: {qdd:?} vs {by_multipliers:?}");
    }
    assert!(checked >= 150, "only {checked} of 200 states were well conditioned");
}

gpme::gpme_model! {
    /// One constraint (the tip's height), the smallest `K_dc` the generator inverts.
    pub mod one_constraint {
        gravity: [0, -9.81, 0];
        coordinates { q1, q2, q3 }
        link revolute { theta: q1, a: 1.0, alpha: 0 deg, mass: 1.0, com: [-0.5, 0, 0], inertia: { yy: 0.08, zz: 0.08 } }
        link revolute { theta: q2, a: 0.7, alpha: 0 deg, mass: 0.8, com: [-0.35, 0, 0], inertia: { yy: 0.03, zz: 0.03 } }
        link revolute { theta: q3, a: 0.4, alpha: 0 deg, mass: 0.5, com: [-0.2, 0, 0], inertia: { yy: 0.01, zz: 0.01 } }
        point tip: link 3, [0, 0, 0];
        constraint height: tip.y - 0.5 = 0;
        independent { q1, q2 }
    }
}

#[test]
fn generated_projections_of_eq_12_are_the_numeric_projections_of_the_terms() {
    check_projection(&paper_4link::Model::default(), true, 111);
    check_projection(&gpme_models::paper_4link_timed::Model::default(), true, 112);
    check_projection(&gpme_models::planar_2r_line::Model::default(), true, 113);
    check_projection(&one_constraint::Model::default(), true, 116);
    check_projection(&moving_target::Model::default(), true, 117);
    check_projection(&puma560::Model::default(), false, 114);
    check_projection(&gpme_models::puma560_circle::Model::default(), false, 115);
}

/// Every generated function runs one of two copies of its body, for the x86-64 baseline or, where
/// the CPU has it, for AVX2 (`gpme::runtime::cpu`): both compute the same bits (no FMA is
/// enabled, and the compiler does not reorder floating-point operations), so which copy a
/// machine runs changes no result. Where the CPU lacks AVX2 both sides are the baseline copy
/// and the test can only pass.
#[test]
fn the_avx2_copy_computes_the_baseline_copys_bits() {
    eprintln!("AVX2 here: {}", gpme::runtime::cpu::avx2());
    macro_rules! same {
        ($model:ident, $n:expr, $m:expr) => {{
            let p = $model::Params::default();
            let path = gpme::runtime::PathParameter::default();
            let mut rng = Rng::new(0x5eed);
            for _ in 0..200 {
                let q: [f64; $n] = arr(&rng.vec($n, -4.0, 4.0));
                let qd: [f64; $n] = arr(&rng.vec($n, -3.0, 3.0));
                let qdd: [f64; $n] = arr(&rng.vec($n, -9.0, 9.0));
                let t = rng.uniform(0.0, 1.0);
                let (mut a, mut b) = (Terms::<$n, $m>::default(), Terms::<$n, $m>::default());
                let (mut fa, mut fb) = (NormalForceMap::<$n>::default(), NormalForceMap::<$n>::default());
                $model::terms_and_normal_force_map(&p, &q, &qd, t, &path, &mut a, &mut fa);
                $model::portable::terms_and_normal_force_map(&p, &q, &qd, t, &path, &mut b, &mut fb);
                assert_eq!(format!("{a:?} {fa:?}"), format!("{b:?} {fb:?}"), "{} at {q:?}", stringify!($model));
                let (mut ia, mut ib) = ([0.0; $n], [0.0; $n]);
                $model::inverse_dynamics(&p, &q, &qd, &qdd, &mut ia);
                $model::portable::inverse_dynamics(&p, &q, &qd, &qdd, &mut ib);
                assert_eq!(format!("{ia:?}"), format!("{ib:?}"));
            }
        }};
    }
    same!(paper_4link, 4, 2);
    same!(puma560, 6, 0);
    same!(panda, 7, 0);
    same!(planar_2r, 2, 0);
    // And the projection the paper's stage takes.
    let p = paper_4link::Params::default();
    let path = gpme::runtime::PathParameter::default();
    let mut rng = Rng::new(7);
    for _ in 0..200 {
        let q: [f64; 4] = arr(&rng.vec(4, -4.0, 4.0));
        let qd: [f64; 4] = arr(&rng.vec(4, -3.0, 3.0));
        let (mut a, mut b) =
            ((Terms::<4, 2>::default(), Projected::<4, 2>::default()), (Terms::default(), Projected::default()));
        paper_4link::projected_terms(&p, &q, &qd, 0.0, &path, &mut a.0, &mut a.1);
        paper_4link::portable::projected_terms(&p, &q, &qd, 0.0, &path, &mut b.0, &mut b.1);
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "at {q:?}");
    }
}
