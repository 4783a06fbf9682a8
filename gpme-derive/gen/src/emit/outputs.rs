//! The outputs of every generated function: Rust place, printed name and arena node.

use crate::dynamics::{Equations, ProjectionExpr};
use crate::expr::Id;
use crate::model::Model;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// One generated function: its outputs (Rust place, printed name, node).
pub(super) struct Function {
    pub(super) name: String,
    pub(super) outputs: Vec<(TokenStream, String, Id)>,
}

pub(super) fn functions(eq: &Equations, model: &Model) -> Vec<Function> {
    let n = eq.n;
    let mut fs = Vec::new();
    let mut transforms = Vec::new();
    for (l, t) in eq.transforms.iter().enumerate() {
        for r in 0..3 {
            for c in 0..4 {
                let id = if c < 3 { t.r[r][c] } else { t.p[r] };
                transforms.push((quote! { out[#l][#r][#c] }, format!("T{}[{r}][{c}]", l + 1), id));
            }
        }
    }
    fs.push(Function { name: "transforms".into(), outputs: transforms });
    let mass: Vec<_> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (quote! { out[#i][#j] }, format!("M[{i}][{j}]"), eq.mass[i][j]))
        .collect();
    fs.push(Function { name: "mass_matrix".into(), outputs: mass });
    let vector = |name: &str, v: &[Id]| -> Vec<(TokenStream, String, Id)> {
        v.iter().enumerate().map(|(i, &id)| (quote! { out[#i] }, format!("{name}[{i}]"), id)).collect()
    };
    fs.push(Function { name: "coriolis".into(), outputs: vector("h", &eq.coriolis) });
    fs.push(Function { name: "gravity".into(), outputs: vector("g", &eq.gravity) });
    let mut terms = Vec::new();
    for (i, j) in (0..n).flat_map(|i| (0..n).map(move |j| (i, j))) {
        terms.push((quote! { out.mass[#i][#j] }, format!("M[{i}][{j}]"), eq.mass[i][j]));
    }
    for i in 0..n {
        terms.push((quote! { out.coriolis[#i] }, format!("h[{i}]"), eq.coriolis[i]));
    }
    for i in 0..n {
        terms.push((quote! { out.gravity[#i] }, format!("g[{i}]"), eq.gravity[i]));
    }
    let m = eq.phi.len();
    for k in 0..m {
        for i in 0..n {
            terms.push((quote! { out.a[#k][#i] }, format!("A[{k}][{i}]"), eq.a[k][i]));
        }
    }
    for k in 0..m {
        terms.push((quote! { out.b[#k] }, format!("b[{k}]"), eq.b[k]));
    }
    fs.push(Function { name: "terms".into(), outputs: terms.clone() });
    fs.push(Function { name: "constraints".into(), outputs: vector("Phi", &eq.phi) });
    let mut jac = Vec::new();
    for k in 0..m {
        for i in 0..n {
            jac.push((quote! { a[#k][#i] }, format!("A[{k}][{i}]"), eq.a[k][i]));
        }
        jac.push((quote! { phi_t[#k] }, format!("Phi_t[{k}]"), eq.phi_t[k]));
    }
    fs.push(Function { name: "constraint_jacobian".into(), outputs: jac.clone() });
    fs.push(Function { name: "constraint_bias".into(), outputs: vector("b", &eq.b) });
    for (k, p) in eq.points.iter().enumerate() {
        let name = model.points[k].name.to_string();
        let mut outs = Vec::new();
        for r in 0..3 {
            outs.push((quote! { out.position[#r] }, format!("{name}.r[{r}]"), p.position[r]));
        }
        for r in 0..3 {
            for i in 0..n {
                outs.push((quote! { out.jacobian[#r][#i] }, format!("{name}.C[{r}][{i}]"), p.jacobian[i][r]));
            }
        }
        for r in 0..3 {
            outs.push((quote! { out.drift[#r] }, format!("{name}.d[{r}]"), p.drift[r]));
        }
        fs.push(Function { name: format!("point_{name}"), outputs: outs });
    }
    fs.push(Function { name: "kinetic_energy".into(), outputs: vec![(quote! { out }, "E_k".into(), eq.kinetic)] });
    fs.push(Function { name: "potential_energy".into(), outputs: vec![(quote! { out }, "E_p".into(), eq.potential)] });
    // What a recorded sample reads: one pass computes the angles' sines and cosines and the
    // links' rotations once for the residuals, the constraint Jacobian and both energies.
    let mut sample: Vec<_> =
        eq.phi.iter().enumerate().map(|(k, &id)| (quote! { phi[#k] }, format!("Phi[{k}]"), id)).collect();
    sample.extend(jac);
    sample.push((quote! { energy[0] }, "E_k".into(), eq.kinetic));
    sample.push((quote! { energy[1] }, "E_p".into(), eq.potential));
    fs.push(Function { name: "sample_terms".into(), outputs: sample });
    fs.push(Function { name: "inverse_dynamics".into(), outputs: vector("tau", &eq.torques) });
    let mut wr = Vec::new();
    for (i, w) in eq.wrenches.iter().enumerate() {
        for r in 0..3 {
            wr.push((quote! { out[#i].force[#r] }, format!("f{}[{r}]", i + 1), w.force[r]));
        }
        for r in 0..3 {
            wr.push((quote! { out[#i].moment[#r] }, format!("n{}[{r}]", i + 1), w.moment[r]));
        }
    }
    fs.push(Function { name: "joint_wrenches".into(), outputs: wr });
    let mut fm = Vec::new();
    for i in 0..n {
        for r in 0..3 {
            fm.push((quote! { f0[#i][#r] }, format!("f{}_0[{r}]", i + 1), eq.force0[i][r]));
            for c in 0..n {
                fm.push((quote! { f1[#i][#r][#c] }, format!("f{}_1[{r}][{c}]", i + 1), eq.force1[i][r][c]));
            }
        }
    }
    // A stage with friction needs the terms and the forces across the joint axes (not the axial
    // ones, which no friction reads): one pass computes what they share (the angles' sines and
    // cosines, the links' rotations and velocities) once.
    let mut normal = Vec::new();
    for i in 0..n {
        for r in 0..2 {
            normal.push((quote! { map.f0[#i][#r] }, format!("f{}_0[{r}]", i + 1), eq.force0[i][r]));
            for c in 0..n {
                normal.push((quote! { map.f1[#i][#r][#c] }, format!("f{}_1[{r}][{c}]", i + 1), eq.force1[i][r][c]));
            }
        }
    }
    let both: Vec<_> = terms.iter().chain(&normal).cloned().collect();
    // A stage solves with the projection of eq. (12), which shares the terms' work.
    if let Some(pr) = &eq.projection {
        let projected = projection(pr);
        let with_terms = terms.iter().chain(&projected).cloned().collect();
        let with_both = both.iter().chain(&projected).cloned().collect();
        fs.push(Function { name: "projected_terms".into(), outputs: with_terms });
        fs.push(Function { name: "projected_terms_and_normal_force_map".into(), outputs: with_both });
    }
    fs.push(Function { name: "joint_force_map".into(), outputs: fm });
    fs.push(Function { name: "terms_and_normal_force_map".into(), outputs: both });
    fs
}

/// The fields of the runtime's `Projected`, written through `projected`.
fn projection(pr: &ProjectionExpr) -> Vec<(TokenStream, String, Id)> {
    let fields = [
        ("kdc_inv", "Kdc_inv", &pr.kdc_inv),
        ("d", "D", &pr.d),
        ("mass", "TMT", &pr.mass),
        ("mass_dependent", "TM_dc", &pr.mass_dependent),
    ];
    let mut out = Vec::new();
    for (field, printed, rows) in fields {
        let field = format_ident!("{field}");
        for (i, row) in rows.iter().enumerate() {
            for (j, &id) in row.iter().enumerate() {
                out.push((quote! { projected.#field[#i][#j] }, format!("{printed}[{i}][{j}]"), id));
            }
        }
    }
    out
}
