//! gpme: reference dynamics of serial manipulators.
//!
//! `gpme_model!` turns a Denavit-Hartenberg table, link inertia, points and programmed
//! constraints into flat, allocation-free Rust for the terms of the generalised programmed motion
//! equations (GPME) of the reference-dynamics method: the mass matrix
//! `M`, velocity terms `h`, gravity `g`, constraint rows `A` and convective terms `b`, point
//! Jacobians and drifts, energies and Newton-Euler joint wrenches.
//!
//! # Declaring a model
//!
//! ```
//! gpme::gpme_model! {
//!     /// Planar 2R arm in a vertical plane, its tip kept at height 0.5 m.
//!     pub mod arm {
//!         convention: standard;
//!         gravity: [0, -g0, 0];
//!         params { m2: 0.8, l2: 0.7, g0: 9.81 }
//!         coordinates { q1, q2 }
//!         link revolute {
//!             theta: q1, d: 0, a: 1.0, alpha: 0 deg,
//!             mass: 1.0, com: [-0.5, 0, 0],
//!             inertia: { yy: 0.0833, zz: 0.0833 },
//!         }
//!         link revolute {
//!             theta: q2, a: l2, alpha: 0 deg,
//!             mass: m2, com: [-l2 / 2, 0, 0],
//!             inertia: { yy: m2 * l2^2 / 12, zz: m2 * l2^2 / 12 },
//!         }
//!         point tip: link 2, [0, 0, 0];
//!         constraint height: tip.y - 0.5 = 0;
//!         independent { q1 }
//!     }
//! }
//!
//! use gpme::Model;
//! let model = arm::Model::default();
//! let mut terms = gpme::Terms::<2, 1>::default();
//! model.terms(&[0.3, 0.4], &[0.1, -0.2], 0.0, &mut terms);
//! assert!(terms.mass[0][0] > terms.mass[1][1]);
//! println!("{}", arm::INFO.equations);
//! ```
//!
//! The sections: `convention:` (`standard` or `modified`, Craig), `gravity:` (default
//! `[0, 0, -9.81]`), `params { name: default, .. }` (symbols in the code, fields of `Params`),
//! `coordinates { .. }`, one `link revolute { .. }` or `link prismatic { .. }` per joint with keys
//! `theta`, `d`, `a`, `alpha`, `offset`, `mass`, `com`, `inertia { xx, yy, zz, xy, xz, yz }`
//! (about the centre of mass, link-frame axes; omitted entries are 0) and
//! `unphysical_inertia: allowed`; `point NAME: link K, [x, y, z];`;
//! `constraint NAME: lhs = rhs;` over point coordinates (`E.x`), coordinates, parameters and `t`;
//! `independent { .. }`. Angles need a unit (`90 deg`, `1.2 rad`). Functions: sin, cos, tan,
//! sqrt, exp, ln; `^` takes an integer exponent.
//!
//! # Declaring a task
//!
//! A constraint can also be a task pattern on a point (`gpme patterns` lists the patterns, their
//! fields, units and defaults), in one of two modes, or a held axis:
//! - `constraint NAME: E follows SHAPE { .. };` (timed): `E = p(s(t))`, three equations
//!   `NAME_x, NAME_y, NAME_z` (or the components listed, `E[x, y] follows ..`), with `s` moved
//!   from 0 to 1 by the model's `time_law: KIND { T: .. };` (`trapezoidal`, `quintic`,
//!   `cycloidal`, `s_curve`), which can be changed at run time ([`Model::set_time_law`],
//!   `set_param("T", ..)`) with no recompile;
//! - `constraint NAME: E on SHAPE { .. };` (path only): E stays on the curve, two equations
//!   `NAME_1, NAME_2`, and the motion along it is left to the dynamics, as in the paper;
//! - `constraint NAME: link K AXIS along [x, y, z];`: link K's frame axis held along a
//!   direction, two equations (the points `NAME_origin` and `NAME_axis` on link K stand for it).
//!
//! Shapes: `line { from, to }`, `circle { center, radius, normal, x_axis, start, end }`,
//! `ellipse { center, a, b, normal, x_axis, start, end }`, `helix { center, radius, pitch,
//! normal, x_axis, start, end }`; fields are expressions of literals and parameters.
//!
//! ```
//! gpme::gpme_model! {
//!     /// Planar 2R arm, its tip E along a timed line: pure inverse dynamics along the path.
//!     pub mod arm_line {
//!         gravity: [0, -9.81, 0];
//!         coordinates { q1, q2 }
//!         link revolute { theta: q1, a: 1.0, alpha: 0 deg, mass: 1.0, com: [-0.5, 0, 0] }
//!         link revolute { theta: q2, a: 0.7, alpha: 0 deg, mass: 0.8, com: [-0.35, 0, 0] }
//!         point E: link 2, [0, 0, 0];
//!         constraint path: E[x, y] follows line { from: [1.2, 0.4, 0], to: [0.6, 1.0, 0] };
//!         time_law: quintic { T: 1.0 };
//!         independent {}
//!     }
//! }
//!
//! use gpme::Model;
//! let mut model = arm_line::Model::default();
//! model.set_time_law(gpme::runtime::TimeLaw::Cycloidal { duration: 0.8 }).unwrap();
//! let mut phi = [0.0; 2];
//! model.constraints(&[-0.26263589198648196, 1.4921438297562457], 0.0, &mut phi);
//! assert!(phi[0].abs() < 1e-12 && phi[1].abs() < 1e-12);
//! ```
#![cfg_attr(not(feature = "std"), no_std)]

pub use gpme_derive::gpme_model;
pub use gpme_runtime as runtime;
pub use gpme_runtime::{Model, ModelInfo, PointKinematics, Terms, Wrench};
