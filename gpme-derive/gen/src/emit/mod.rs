//! Emit: the generated module as Rust tokens, one straight-line function per term.
//!
//! Output is deterministic: statement order is arena order (the products and sums that sharing
//! adds, and what they read, just before their first reader), which depends only on the
//! declaration. Factoring adds to one arena shared by all the functions, so a function's order
//! also depends on the functions emitted before it (`outputs.rs` fixes their order). Paths into
//! the runtime are absolute (`::gpme::runtime`), so the expansion works wherever the facade
//! crate is a dependency.

use crate::dynamics::{Equations, MassAlgorithm};
use crate::expr::{Arena, SymKind};
use crate::model::{Convention, JointKind, Model};
use outputs::{functions, Function};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

mod outputs;
mod stmts;

use stmts::body;

fn sym_tokens(model: &Model, kind: &SymKind) -> TokenStream {
    match kind {
        SymKind::Coord(i) => quote! { q[#i] },
        SymKind::Vel(i) => quote! { qd[#i] },
        SymKind::Acc(i) => quote! { qdd[#i] },
        SymKind::Param(i) => match model.params.get(*i) {
            Some(p) => {
                let f = &p.name;
                quote! { p.#f }
            }
            None => quote! { 0.0f64 },
        },
        SymKind::Time => quote! { t },
        SymKind::Path(0) => quote! { path.s },
        SymKind::Path(1) => quote! { path.ds },
        SymKind::Path(_) => quote! { path.dds },
        // Placeholders are substituted before emission; nothing reaches here.
        SymKind::Placeholder(_) => quote! { 0.0f64 },
    }
}

/// What the expansion carries besides the generated functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// The equations as text and LaTeX in `INFO` (`gpme equations`, the snapshots); a `no_std`
    /// controller leaves them out (the facade's `equations` feature), and `INFO.equations` and
    /// `INFO.equations_latex` are then empty.
    pub equations: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options { equations: true }
    }
}

/// Everything `gpme_model!` emits for a validated model.
pub fn generate(model: &Model, eq: &Equations, options: Options) -> TokenStream {
    let n = eq.n;
    let m = eq.phi.len();
    let name = &model.name;
    let vis = &model.vis;
    let attrs = &model.attrs;
    let name_str = name.to_string();

    let (mut fn_items, mut portable_items, mut avx2_items) = (Vec::new(), Vec::new(), Vec::new());
    let mut ops_items = Vec::new();
    let mut text = String::new();
    let mut latex = String::new();
    let mut arena = eq.arena.clone();
    for f in functions(eq, model) {
        let (b, ops, t, l) = body(model, &mut arena, &f, options.equations);
        let ident = format_ident!("{}", f.name);
        let (adds, muls, divs, calls) = (ops.adds, ops.muls, ops.divs, ops.calls);
        let fname = f.name.as_str();
        ops_items.push(quote! {
            (#fname, ::gpme::runtime::OpCounts { adds: #adds, muls: #muls, divs: #divs, calls: #calls })
        });
        // Unions of functions printed above, counted and not printed again; the projection's
        // formulas (`dynamics/projection.rs`) are not printed, only counted.
        let printed = !matches!(
            fname,
            "terms_and_normal_force_map" | "sample_terms" | "projected_terms" | "projected_terms_and_normal_force_map"
        );
        if options.equations && printed {
            text.push_str(&format!("## {fname} ({adds} adds, {muls} muls, {divs} divs, {calls} calls)\n{t}\n"));
            latex.push_str(&format!("% {fname}\n\\begin{{aligned}}\n{l}\\end{{aligned}}\n\n"));
        }
        let sig = match f.name.as_str() {
            "transforms" => quote! { (p: &Params, q: &[f64; N], out: &mut [[[f64; 4]; 4]; N]) },
            "mass_matrix" => quote! { (p: &Params, q: &[f64; N], out: &mut [[f64; N]; N]) },
            "coriolis" => quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], out: &mut [f64; N]) },
            "gravity" => quote! { (p: &Params, q: &[f64; N], out: &mut [f64; N]) },
            "terms" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], t: f64, path: &::gpme::runtime::PathParameter, out: &mut ::gpme::runtime::Terms<N, M>) }
            }
            "constraints" => {
                quote! { (p: &Params, q: &[f64; N], t: f64, path: &::gpme::runtime::PathParameter, out: &mut [f64; M]) }
            }
            "constraint_jacobian" => {
                quote! { (p: &Params, q: &[f64; N], t: f64, path: &::gpme::runtime::PathParameter, a: &mut [[f64; N]; M], phi_t: &mut [f64; M]) }
            }
            "constraint_bias" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], t: f64, path: &::gpme::runtime::PathParameter, out: &mut [f64; M]) }
            }
            "kinetic_energy" => quote! { (p: &Params, q: &[f64; N], qd: &[f64; N]) -> f64 },
            "potential_energy" => quote! { (p: &Params, q: &[f64; N]) -> f64 },
            "inverse_dynamics" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], out: &mut [f64; N]) }
            }
            "terms_and_normal_force_map" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], t: f64, path: &::gpme::runtime::PathParameter, out: &mut ::gpme::runtime::Terms<N, M>, map: &mut ::gpme::runtime::NormalForceMap<N>) }
            }
            "projected_terms" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], t: f64, path: &::gpme::runtime::PathParameter, out: &mut ::gpme::runtime::Terms<N, M>, projected: &mut ::gpme::runtime::Projected<N, M>) }
            }
            "projected_terms_and_normal_force_map" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], t: f64, path: &::gpme::runtime::PathParameter, out: &mut ::gpme::runtime::Terms<N, M>, projected: &mut ::gpme::runtime::Projected<N, M>, map: &mut ::gpme::runtime::NormalForceMap<N>) }
            }
            "sample_terms" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], t: f64, path: &::gpme::runtime::PathParameter, phi: &mut [f64; M], a: &mut [[f64; N]; M], phi_t: &mut [f64; M], energy: &mut [f64; 2]) }
            }
            "joint_force_map" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], f0: &mut [[f64; 3]; N], f1: &mut [[[f64; N]; 3]; N]) }
            }
            "joint_wrenches" => {
                quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], out: &mut [::gpme::runtime::Wrench; N]) }
            }
            _ => quote! { (p: &Params, q: &[f64; N], qd: &[f64; N], out: &mut ::gpme::runtime::PointKinematics<N>) },
        };
        let is_scalar = matches!(f.name.as_str(), "kinetic_energy" | "potential_energy");
        let doc = format!("Generated `{}`: {} operations after CSE.", f.name, ops.total());
        let block = if is_scalar {
            quote! { { let mut out = 0.0f64; #b out } }
        } else {
            quote! { { #b } }
        };
        let args = argument_names(&sig);
        // One body, compiled twice: for the x86-64 baseline and, chosen at run time, for AVX2,
        // whose three-operand instructions drop the baseline's register copies (without FMA,
        // so that both compute the same bits: `tests/dynamics_checks.rs`).
        fn_items.push(quote! {
            #[doc = #doc]
            #[inline]
            pub fn #ident #sig {
                #[cfg(target_arch = "x86_64")]
                if ::gpme::runtime::cpu::avx2() {
                    // SAFETY: the CPU has AVX2, the one feature `avx2::` is compiled for.
                    return unsafe { avx2::#ident(#(#args),*) };
                }
                portable::#ident(#(#args),*)
            }
        });
        portable_items.push(quote! {
            #[allow(unused_variables, unused_mut, clippy::all)]
            #[inline(always)]
            pub fn #ident #sig #block
        });
        avx2_items.push(quote! {
            #[target_feature(enable = "avx2")]
            pub(super) unsafe fn #ident #sig { super::portable::#ident(#(#args),*) }
        });
    }

    let params = &model.params;
    let pnames: Vec<_> = params.iter().map(|p| &p.name).collect();
    let pdefaults: Vec<Literal> = params.iter().map(|p| Literal::f64_suffixed(p.default)).collect();
    let pstrs: Vec<String> = params.iter().map(|p| p.name.to_string()).collect();
    let coords: Vec<String> = model.coords.iter().map(|c| c.name.to_string()).collect();
    let joints = model.links.iter().map(|l| match l.kind {
        JointKind::Revolute => quote! { ::gpme::runtime::JointKind::Revolute },
        JointKind::Prismatic => quote! { ::gpme::runtime::JointKind::Prismatic },
    });
    let ranges = model.links.iter().map(|l| match l.range {
        Some([lo, hi]) => {
            let (lo, hi) = (proc_macro2::Literal::f64_unsuffixed(lo), proc_macro2::Literal::f64_unsuffixed(hi));
            quote! { ::core::option::Option::Some([#lo, #hi]) }
        }
        None => quote! { ::core::option::Option::None },
    });
    let point_names: Vec<String> = model.points.iter().map(|p| p.name.to_string()).collect();
    let point_links: Vec<usize> = model.points.iter().map(|p| p.link.index()).collect();
    let point_fns: Vec<_> = model.points.iter().map(|p| format_ident!("point_{}", p.name)).collect();
    let point_idx: Vec<usize> = (0..model.points.len()).collect();
    let cnames: Vec<String> = model.constraints.iter().map(|c| c.name.to_string()).collect();
    // Where the generator projects eq. (12) itself, the stage takes the projection with the terms.
    let projected_items = match eq.projection {
        Some(_) => quote! {
            #[inline] fn projected_terms(&self, q: &[f64; N], qd: &[f64; N], t: f64, out: &mut ::gpme::runtime::Terms<N, M>, projected: &mut ::gpme::runtime::Projected<N, M>) -> bool {
                projected_terms(&self.params, q, qd, t, &self.path(t), out, projected);
                true
            }
            #[inline] fn projected_terms_and_normal_force_map(&self, q: &[f64; N], qd: &[f64; N], t: f64, out: &mut ::gpme::runtime::Terms<N, M>, projected: &mut ::gpme::runtime::Projected<N, M>, map: &mut ::gpme::runtime::NormalForceMap<N>) -> bool {
                projected_terms_and_normal_force_map(&self.params, q, qd, t, &self.path(t), out, projected, map);
                true
            }
        },
        None => quote! {},
    };
    let indep: Vec<usize> = model.independent.iter().map(|c| c.index()).collect();
    let dep: Vec<usize> = model.dependent.iter().map(|c| c.index()).collect();
    let tip_point = model.tip.map(|k| k.index());
    let tip_info = match tip_point {
        Some(k) => quote! { Some(#k) },
        None => quote! { None },
    };
    let tip_body = match tip_point {
        Some(k) => {
            let f = &point_fns[k];
            quote! { #f(p, q, qd, out) }
        }
        None => quote! { last_frame_origin(p, q, qd, out) },
    };
    let convention = match model.convention {
        Convention::Standard => "standard",
        Convention::Modified => "modified",
    };
    let mass_alg = match eq.mass_algorithm {
        MassAlgorithm::CompositeRigidBody => "composite rigid body",
        MassAlgorithm::NewtonEulerColumns => "Newton-Euler columns",
    };
    let last_origin = last_frame_origin(model, eq, &mut arena);
    let tasks = &model.tasks;
    let time_law = match &model.time_law {
        None => quote! { ::core::option::Option::None },
        Some(l) => {
            let t = Literal::f64_suffixed(l.duration);
            let (fa, fj) = (Literal::f64_suffixed(l.accel_fraction), Literal::f64_suffixed(l.jerk_fraction));
            let law = match l.kind {
                "trapezoidal" => quote! { Trapezoidal { duration: #t, accel_fraction: #fa } },
                "quintic" => quote! { Quintic { duration: #t } },
                "cycloidal" => quote! { Cycloidal { duration: #t } },
                _ => quote! { SCurve { duration: #t, accel_fraction: #fa, jerk_fraction: #fj } },
            };
            quote! { ::core::option::Option::Some(::gpme::runtime::TimeLaw::#law) }
        }
    };
    let params_doc =
        format!("Parameters of `{name_str}` (defaults as declared); all other constants are folded into the code.");

    quote! {
        #(#attrs)*
        #[allow(non_snake_case, clippy::all)]
        #vis mod #name {
            /// Number of generalised coordinates.
            pub const N: usize = #n;
            /// Number of programmed constraints.
            pub const M: usize = #m;

            #[doc = #params_doc]
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Params { #(pub #pnames: f64,)* }

            impl ::core::default::Default for Params {
                fn default() -> Self { Params { #(#pnames: #pdefaults,)* } }
            }

            /// The model: its parameters and the time law of its timed patterns, and through
            /// [`::gpme::runtime::Model`] its dynamics.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Model {
                pub params: Params,
                /// Moves `s` of the timed patterns (`None` when the model has none).
                pub time_law: ::core::option::Option<::gpme::runtime::TimeLaw>,
            }

            impl ::core::default::Default for Model {
                fn default() -> Self { Model { params: Params::default(), time_law: INFO.time_law } }
            }

            impl Model {
                /// `s` and its rates at `t` (zero for a model without timed patterns).
                #[inline]
                pub fn path(&self, t: f64) -> ::gpme::runtime::PathParameter {
                    match &self.time_law {
                        ::core::option::Option::Some(l) => l.at(t),
                        ::core::option::Option::None => ::gpme::runtime::PathParameter::default(),
                    }
                }
            }

            /// Static description, operation counts and equations of this model.
            pub static INFO: ::gpme::runtime::ModelInfo = ::gpme::runtime::ModelInfo {
                name: #name_str,
                convention: #convention,
                coordinates: &[#(#coords),*],
                joints: &[#(#joints),*],
                ranges: &[#(#ranges),*],
                params: &[#(::gpme::runtime::ParamInfo { name: #pstrs, default: #pdefaults }),*],
                points: &[#(::gpme::runtime::PointInfo { name: #point_names, link: #point_links }),*],
                constraints: &[#(#cnames),*],
                independent: &[#(#indep),*],
                dependent: &[#(#dep),*],
                tip: #tip_info,
                tasks: &[#(#tasks),*],
                time_law: #time_law,
                mass_algorithm: #mass_alg,
                ops: &[#(#ops_items),*],
                equations: #text,
                equations_latex: #latex,
            };

            #(#fn_items)*

            /// The generated functions for the x86-64 baseline (what the functions above run
            /// where the CPU lacks AVX2, and on other targets).
            #[doc(hidden)]
            pub mod portable {
                use super::*;
                #(#portable_items)*
            }

            #[cfg(target_arch = "x86_64")]
            mod avx2 {
                use super::*;
                #(#avx2_items)*
            }

            #last_origin

            impl ::gpme::runtime::Model<#n, #m> for Model {
                fn info(&self) -> &'static ::gpme::runtime::ModelInfo { &INFO }
                fn set_param(&mut self, name: &str, value: f64) -> ::core::result::Result<(), ::gpme::runtime::UnknownParam> {
                    match name {
                        #(#pstrs => { self.params.#pnames = value; Ok(()) })*
                        _ => match &mut self.time_law {
                            ::core::option::Option::Some(l) => l.set_param(name, value).map_err(|_| ::gpme::runtime::UnknownParam),
                            ::core::option::Option::None => { let _ = value; Err(::gpme::runtime::UnknownParam) }
                        },
                    }
                }
                fn param(&self, name: &str) -> ::core::option::Option<f64> {
                    match name {
                        #(#pstrs => Some(self.params.#pnames),)*
                        _ => self.time_law.and_then(|l| l.param(name)),
                    }
                }
                fn time_law(&self) -> ::core::option::Option<::gpme::runtime::TimeLaw> { self.time_law }
                fn set_time_law(&mut self, law: ::gpme::runtime::TimeLaw) -> ::core::result::Result<(), ::gpme::runtime::Untimed> {
                    match &mut self.time_law {
                        ::core::option::Option::Some(l) => { *l = law; Ok(()) }
                        ::core::option::Option::None => Err(::gpme::runtime::Untimed),
                    }
                }
                #[inline(always)] fn split(&self) -> ::core::option::Option<::gpme::runtime::FixedSplit<N, M>> {
                    // The model stage validated the split; a slip past it stops the build here.
                    const SPLIT: ::gpme::runtime::FixedSplit<N, M> = match ::gpme::runtime::fixed_split(&[#(#indep),*], &[#(#dep),*]) {
                        ::core::option::Option::Some(s) => s,
                        ::core::option::Option::None => panic!("the declared split is not a split of the coordinates"),
                    };
                    ::core::option::Option::Some(SPLIT)
                }
                #[inline] fn transforms(&self, q: &[f64; N], out: &mut [[[f64; 4]; 4]; N]) {
                    transforms(&self.params, q, out);
                    for t in out.iter_mut() { t[3] = [0.0, 0.0, 0.0, 1.0]; }
                }
                #[inline] fn mass_matrix(&self, q: &[f64; N], out: &mut [[f64; N]; N]) { mass_matrix(&self.params, q, out) }
                #[inline] fn coriolis(&self, q: &[f64; N], qd: &[f64; N], out: &mut [f64; N]) { coriolis(&self.params, q, qd, out) }
                #[inline] fn gravity(&self, q: &[f64; N], out: &mut [f64; N]) { gravity(&self.params, q, out) }
                #[inline] fn terms(&self, q: &[f64; N], qd: &[f64; N], t: f64, out: &mut ::gpme::runtime::Terms<N, M>) { terms(&self.params, q, qd, t, &self.path(t), out) }
                #[inline] fn constraints(&self, q: &[f64; N], t: f64, out: &mut [f64; M]) { constraints(&self.params, q, t, &self.path(t), out) }
                #[inline] fn constraint_jacobian(&self, q: &[f64; N], t: f64, a: &mut [[f64; N]; M], phi_t: &mut [f64; M]) { constraint_jacobian(&self.params, q, t, &self.path(t), a, phi_t) }
                #[inline] fn constraint_bias(&self, q: &[f64; N], qd: &[f64; N], t: f64, out: &mut [f64; M]) { constraint_bias(&self.params, q, qd, t, &self.path(t), out) }
                fn point(&self, k: usize, q: &[f64; N], qd: &[f64; N], out: &mut ::gpme::runtime::PointKinematics<N>) {
                    let p = &self.params;
                    match k {
                        #(#point_idx => #point_fns(p, q, qd, out),)*
                        _ => panic!("point index {} out of range: the model has {} points", k, INFO.points.len()),
                    }
                }
                #[inline] fn tip(&self, q: &[f64; N], qd: &[f64; N], out: &mut ::gpme::runtime::PointKinematics<N>) { let p = &self.params; #tip_body }
                #[inline] fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 { kinetic_energy(&self.params, q, qd) }
                #[inline] fn potential_energy(&self, q: &[f64; N]) -> f64 { potential_energy(&self.params, q) }
                #[inline] fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], tau: &mut [f64; N]) { inverse_dynamics(&self.params, q, qd, qdd, tau) }
                #[inline] fn joint_force_map(&self, q: &[f64; N], qd: &[f64; N], f0: &mut [[f64; 3]; N], f1: &mut [[[f64; N]; 3]; N]) { joint_force_map(&self.params, q, qd, f0, f1) }
                #[inline] fn terms_and_normal_force_map(&self, q: &[f64; N], qd: &[f64; N], t: f64, out: &mut ::gpme::runtime::Terms<N, M>, map: &mut ::gpme::runtime::NormalForceMap<N>) { terms_and_normal_force_map(&self.params, q, qd, t, &self.path(t), out, map) }
                #[inline] fn sample_terms(&self, q: &[f64; N], qd: &[f64; N], t: f64, phi: &mut [f64; M], a: &mut [[f64; N]; M], phi_t: &mut [f64; M]) -> (f64, f64) {
                    let mut energy = [0.0; 2];
                    sample_terms(&self.params, q, qd, t, &self.path(t), phi, a, phi_t, &mut energy);
                    (energy[0], energy[1])
                }
                #[inline] fn joint_wrenches(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], out: &mut [::gpme::runtime::Wrench; N]) { joint_wrenches(&self.params, q, qd, qdd, out) }
                #projected_items
            }
        }
    }
}

/// Kinematics of the origin of the last link frame, for models without a constrained point.
fn last_frame_origin(model: &Model, eq: &Equations, arena: &mut Arena) -> TokenStream {
    // The origin is the translation of T^(n); its C and d were derived with the other points.
    // A validated model has at least one link.
    let Some(t) = eq.transforms.last() else { return TokenStream::new() };
    let n = eq.n;
    let mut outs = Vec::new();
    for r in 0..3 {
        outs.push((quote! { out.position[#r] }, format!("o.r[{r}]"), t.p[r]));
    }
    let jd = &eq.tip_origin;
    for r in 0..3 {
        for i in 0..n {
            outs.push((quote! { out.jacobian[#r][#i] }, format!("o.C[{r}][{i}]"), jd.jacobian[i][r]));
        }
    }
    for r in 0..3 {
        outs.push((quote! { out.drift[#r] }, format!("o.d[{r}]"), jd.drift[r]));
    }
    let (b, ..) = body(model, arena, &Function { name: "last_frame_origin".into(), outputs: outs }, false);
    quote! {
        /// Kinematics of the origin of the last link frame.
        #[allow(unused_variables, clippy::all)]
        pub fn last_frame_origin(p: &Params, q: &[f64; N], qd: &[f64; N], out: &mut ::gpme::runtime::PointKinematics<N>) { #b }
    }
}

/// The argument names of a generated function's signature `(name: type, ...) -> ...`: the
/// identifiers followed by a lone `:` at the top level of its first group.
fn argument_names(sig: &TokenStream) -> Vec<proc_macro2::Ident> {
    use proc_macro2::{Spacing, TokenTree};
    let Some(TokenTree::Group(g)) = sig.clone().into_iter().next() else { return Vec::new() };
    let tokens: Vec<TokenTree> = g.stream().into_iter().collect();
    let mut names = Vec::new();
    for (i, t) in tokens.iter().enumerate() {
        let after_comma = i == 0 || matches!(&tokens[i - 1], TokenTree::Punct(p) if p.as_char() == ',');
        let colon_next = matches!(tokens.get(i + 1), Some(TokenTree::Punct(p)) if p.as_char() == ':' && p.spacing() == Spacing::Alone);
        if let (TokenTree::Ident(name), true, true) = (t, after_comma, colon_next) {
            names.push(name.clone());
        }
    }
    names
}
