//! A model file's geometry and inertia as a [`NumericModel`], the engine for models that are not
//! compiled in.

use gpme::runtime::numeric::{Chain, Expr, Joint, NumericConstraint, NumericModel, NumericPoint};
use gpme::runtime::{Convention as ChainConvention, JointKind};
use nalgebra::{Matrix3, Vector3};

use super::{ConstraintEntry, Convention, FileError, JointType, ModelFile, NumberOrName};

fn number(v: &Option<NumberOrName>) -> Option<f64> {
    match v {
        Some(NumberOrName::Number(x)) => Some(*x),
        _ => None,
    }
}

impl ModelFile {
    /// The chain, points and constraints on the numeric path. The file is validated, so only a
    /// constraint equation that does not parse can fail here (and, for a file built in code
    /// without [`ModelFile::parse`], the pattern entries' checks).
    pub fn numeric_model(&self) -> Result<NumericModel, FileError> {
        let convention = match self.convention {
            Convention::Standard => ChainConvention::Standard,
            Convention::Modified => ChainConvention::Modified,
        };
        let joints = self
            .joints
            .iter()
            .map(|j| {
                let angle = |rad: Option<f64>, deg: Option<f64>| rad.or(deg.map(f64::to_radians)).unwrap_or(0.0);
                let i = j.inertia;
                Joint {
                    kind: match j.kind {
                        JointType::Revolute => JointKind::Revolute,
                        JointType::Prismatic => JointKind::Prismatic,
                    },
                    theta: angle(number(&j.theta), j.theta_deg),
                    d: number(&j.d).unwrap_or(0.0),
                    a: j.a.unwrap_or(0.0),
                    alpha: angle(j.alpha, j.alpha_deg),
                    offset: 0.0,
                    mass: j.mass,
                    com: Vector3::from(j.com),
                    inertia: Matrix3::new(i.xx, i.xy, i.xz, i.xy, i.yy, i.yz, i.xz, i.yz, i.zz),
                }
            })
            .collect();
        let chain = Chain { convention, joints, gravity: Vector3::from(self.gravity) };
        let lowered = self.lower_constraints()?;
        let declared = self.points.len();
        // The declared points, then the ones axis entries add.
        let points: Vec<NumericPoint> = self
            .points
            .iter()
            .map(|(name, p)| NumericPoint { name: name.clone(), link: p.link - 1, position: Vector3::from(p.position) })
            .chain(lowered.points.iter().map(|p| NumericPoint {
                name: p.name.clone(),
                link: p.link,
                position: Vector3::from(p.position),
            }))
            .collect();
        // The constraints' variables: x, y, z of every point in order, then t, then s.
        let nv = 3 * points.len() + 2;
        let constants: Vec<(&str, f64)> = self
            .constraints
            .iter()
            .filter_map(|(k, v)| match v {
                ConstraintEntry::Value(x) => Some((k.as_str(), *x)),
                _ => None,
            })
            .collect();
        let point = |name: &str| -> Option<usize> {
            let (axis, point) = name.split_once('_')?;
            let r = ["x", "y", "z"].iter().position(|a| *a == axis)?;
            let k = points.iter().position(|p| p.name == point)?;
            Some(3 * k + r)
        };
        let text_names = |name: &str| -> Option<Result<usize, f64>> {
            if name == "t" {
                return Some(Ok(nv - 2));
            }
            if let Some((_, c)) = constants.iter().find(|(k, _)| *k == name) {
                return Some(Err(*c));
            }
            point(name).map(Ok)
        };
        // A pattern's equations hold its numbers folded: only coordinates and `s` are names.
        let pattern_names = |name: &str| -> Option<Result<usize, f64>> {
            if name == "s" {
                return Some(Ok(nv - 1));
            }
            point(name).map(Ok)
        };
        let constraints = lowered
            .equations
            .iter()
            .map(|e| {
                let resolve: &dyn Fn(&str) -> Option<Result<usize, f64>> =
                    if e.pattern { &pattern_names } else { &text_names };
                let phi = Expr::parse_equation(&e.text, nv, resolve)
                    .map_err(|err| FileError::new(format!("constraints.{}", e.name), err.to_string()))?;
                Ok(NumericConstraint { name: e.name.clone(), phi })
            })
            .collect::<Result<Vec<_>, FileError>>()?;
        let coordinates = self.coordinate_names();
        let independent = match &self.independent {
            Some(list) => list.iter().filter_map(|c| coordinates.iter().position(|x| x == c)).collect(),
            None => (0..self.dof()).collect(),
        };
        // The tip is the first declared point a constraint uses, as for generated models (an
        // axis entry's points are not the tool's).
        let tip = constraints.iter().find_map(|c| (0..declared).find(|&k| (0..3).any(|r| c.phi.uses(3 * k + r))));
        Ok(NumericModel {
            name: self.name.clone(),
            coordinates,
            chain,
            points,
            constraints,
            independent,
            tip,
            time_law: self.time_law()?,
            tasks: lowered.tasks,
        })
    }
}
