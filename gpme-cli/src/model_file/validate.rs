//! What a model file must satisfy beyond its types: sizes that agree, names that resolve and
//! appear once, numbers in range, and friction with the geometry it needs.

use super::{
    ConstraintEntry, DriveEntry, DriveKind, FileError, JointEntry, JointType, ModelFile, NumberOrName, ProfileKind,
    TargetEntry,
};

type Check = Result<(), FileError>;

fn fail(path: impl Into<String>, message: impl Into<String>) -> Check {
    Err(FileError::new(path, message))
}

fn non_negative(path: &str, x: f64) -> Check {
    if x < 0.0 {
        return fail(path, format!("must be >= 0, not {x}"));
    }
    Ok(())
}

fn positive(path: &str, x: f64) -> Check {
    if x <= 0.0 {
        return fail(path, format!("must be > 0, not {x}"));
    }
    Ok(())
}

fn length<T>(path: &str, v: &[T], n: usize) -> Check {
    if v.len() != n {
        return fail(path, format!("has {} entries, the model has {n} joints: write one per joint", v.len()));
    }
    Ok(())
}

/// The name of the coordinate a joint moves: `theta` of a revolute joint, `d` of a prismatic one.
pub(super) fn joint_coordinate(j: &JointEntry) -> Option<&str> {
    let var = match j.kind {
        JointType::Revolute => &j.theta,
        JointType::Prismatic => &j.d,
    };
    match var {
        Some(NumberOrName::Name(c)) => Some(c),
        _ => None,
    }
}

fn joint(path: &str, j: &JointEntry) -> Check {
    let both = |key: &str, plain: bool, deg: bool| {
        if plain && deg {
            return fail(path, format!("has both `{key}` and `{key}_deg`: keep one"));
        }
        Ok(())
    };
    both("theta", j.theta.is_some(), j.theta_deg.is_some())?;
    both("alpha", j.alpha.is_some(), j.alpha_deg.is_some())?;
    match j.kind {
        JointType::Revolute => {
            if joint_coordinate(j).is_none() {
                return fail(path, "a revolute joint's `theta` is its coordinate's name, e.g. \"theta\": \"q1\"");
            }
            if let Some(NumberOrName::Name(c)) = &j.d {
                return fail(format!("{path}.d"), format!("a revolute joint's `d` is a length in m, not `{c}`"));
            }
        }
        JointType::Prismatic => {
            if joint_coordinate(j).is_none() {
                return fail(path, "a prismatic joint's `d` is its coordinate's name, e.g. \"d\": \"z4\"");
            }
            if let Some(NumberOrName::Name(c)) = &j.theta {
                return fail(
                    format!("{path}.theta"),
                    format!("a prismatic joint's `theta` is an angle (`theta` in rad or `theta_deg`), not `{c}`"),
                );
            }
        }
    }
    both("range", j.range.is_some(), j.range_deg.is_some())?;
    if j.range_deg.is_some() && j.kind == JointType::Prismatic {
        return fail(format!("{path}.range_deg"), "a prismatic joint's travel is in m: write `range`");
    }
    if let Some([lo, hi]) = j.range.or(j.range_deg) {
        if lo >= hi {
            return fail(format!("{path}.range"), format!("write [min, max] with min < max, not [{lo}, {hi}]"));
        }
    }
    non_negative(&format!("{path}.mass"), j.mass)?;
    let i = j.inertia;
    for (k, x) in [("xx", i.xx), ("yy", i.yy), ("zz", i.zz)] {
        non_negative(&format!("{path}.inertia.{k}"), x)?;
    }
    Ok(())
}

fn target(path: &str, t: &TargetEntry) -> Check {
    let need = |key: &str, v: Option<f64>| -> Result<f64, FileError> {
        v.ok_or_else(|| FileError::new(path, format!("a `{:?}` profile needs `{key}`", t.profile)))
    };
    let forbid = |key: &str, v: Option<f64>| {
        if v.is_some() {
            return fail(format!("{path}.{key}"), format!("a `{:?}` profile has no `{key}`: remove it", t.profile));
        }
        Ok(())
    };
    match t.profile {
        ProfileKind::CosineRamp | ProfileKind::Ramp => {
            need("from_rad", t.from_rad)?;
            need("to_rad", t.to_rad)?;
            let (t0, t1) = (need("t_start_s", t.t_start_s)?, need("t_end_s", t.t_end_s)?);
            if t1 <= t0 {
                return fail(format!("{path}.t_end_s"), format!("must be after t_start_s ({t0} s), not {t1}"));
            }
            forbid("value", t.value)
        }
        ProfileKind::Step => {
            need("from_rad", t.from_rad)?;
            need("to_rad", t.to_rad)?;
            need("t_start_s", t.t_start_s)?;
            forbid("t_end_s", t.t_end_s)?;
            forbid("value", t.value)
        }
        ProfileKind::Constant => {
            need("value", t.value)?;
            for (k, v) in [("from_rad", t.from_rad), ("to_rad", t.to_rad), ("t_start_s", t.t_start_s)] {
                forbid(k, v)?;
            }
            forbid("t_end_s", t.t_end_s)
        }
    }
}

fn drive(path: &str, d: &DriveEntry, kind: JointType) -> Check {
    let (force_key, stiffness_key) = match kind {
        JointType::Revolute => ("torque_Nm", "stiffness_Nm_per_rad"),
        JointType::Prismatic => ("force_N", "stiffness_N_per_m"),
    };
    let wrong_unit = match kind {
        JointType::Revolute => d.force_n.map(|_| "force_N").or(d.stiffness_n_per_m.map(|_| "stiffness_N_per_m")),
        JointType::Prismatic => {
            d.torque_nm.map(|_| "torque_Nm").or(d.stiffness_nm_per_rad.map(|_| "stiffness_Nm_per_rad"))
        }
    };
    if let Some(k) = wrong_unit {
        return fail(
            format!("{path}.{k}"),
            format!("this joint is {kind:?}: write `{force_key}` or `{stiffness_key}`"),
        );
    }
    let force = d.torque_nm.or(d.force_n);
    let stiffness = d.stiffness_nm_per_rad.or(d.stiffness_n_per_m);
    match d.kind {
        DriveKind::Constant => {
            if force.is_none() {
                return fail(path, format!("a constant drive needs `{force_key}`"));
            }
            if stiffness.is_some() || d.damping.is_some() || d.target.is_some() {
                return fail(path, "a constant drive has no stiffness, damping or target: use `\"kind\": \"spring\"`");
            }
        }
        DriveKind::Spring => {
            let Some(s) = stiffness else {
                return fail(path, format!("a spring drive needs `{stiffness_key}`"));
            };
            non_negative(&format!("{path}.{stiffness_key}"), s)?;
            if let Some(c) = d.damping {
                non_negative(&format!("{path}.damping"), c)?;
            }
            if force.is_some() {
                return fail(
                    format!("{path}.{force_key}"),
                    "a spring drive's force comes from its stiffness: remove it",
                );
            }
            let Some(t) = &d.target else {
                return fail(path, "a spring drive needs a `target` profile");
            };
            target(&format!("{path}.target"), t)?;
        }
    }
    Ok(())
}

/// `Some(i)` for `jointI` with `1 <= I <= n`.
pub(super) fn joint_index(key: &str, n: usize) -> Option<usize> {
    key.strip_prefix("joint").and_then(|k| k.parse::<usize>().ok()).filter(|j| (1..=n).contains(j)).map(|j| j - 1)
}

impl ModelFile {
    /// The coordinate names: the `coordinates` list, or the joints' variables.
    pub fn coordinate_names(&self) -> Vec<String> {
        match &self.coordinates {
            Some(c) => c.clone(),
            None => self.joints.iter().map(|j| joint_coordinate(j).unwrap_or_default().to_string()).collect(),
        }
    }

    pub(super) fn validate(&self) -> Check {
        let n = self.joints.len();
        if n == 0 {
            return fail("joints", "a model needs at least one joint");
        }
        for (i, j) in self.joints.iter().enumerate() {
            joint(&format!("joints[{i}]"), j)?;
        }
        if let Some(c) = &self.coordinates {
            length("coordinates", c, n)?;
        }
        let coords = self.coordinate_names();
        for (i, j) in self.joints.iter().enumerate() {
            let moved = joint_coordinate(j).unwrap_or_default();
            if moved != coords[i] {
                return fail(format!("joints[{i}]"), format!("moves `{moved}`, but coordinate {i} is `{}`", coords[i]));
            }
            if coords[..i].contains(&coords[i]) {
                return fail(format!("joints[{i}]"), format!("coordinate `{}` is moved by two joints", coords[i]));
            }
        }
        for (name, p) in self.points.iter() {
            if p.link == 0 || p.link > n {
                return fail(format!("points.{name}.link"), format!("must be 1 to {n}, not {}", p.link));
            }
        }
        if let Some(ConstraintEntry::Value(_) | ConstraintEntry::Task(_)) = self.constraints.get("about") {
            return fail("constraints.about", "is free text: write a string");
        }
        let lowered = self.lower_constraints()?;
        self.check_time_law(&lowered)?;
        let m = lowered.equations.len();
        if m > n {
            return fail("constraints", format!("{m} equations on {n} coordinates leave no motion"));
        }
        let position = |list: &str, k: usize, c: &String| {
            coords.iter().position(|x| x == c).ok_or_else(|| {
                FileError::new(
                    format!("{list}[{k}]"),
                    format!(
                        "`{c}` is not a coordinate{}",
                        crate::names::did_you_mean(c, coords.iter().map(|s| s.as_str()))
                    ),
                )
            })
        };
        let independent: Vec<usize> = match &self.independent {
            Some(list) => {
                list.iter().enumerate().map(|(k, c)| position("independent", k, c)).collect::<Result<_, _>>()?
            }
            None => (0..n).collect(),
        };
        for (k, i) in independent.iter().enumerate() {
            if independent[..k].contains(i) {
                return fail(format!("independent[{k}]"), format!("`{}` is listed twice", coords[*i]));
            }
        }
        if independent.len() + m != n {
            return fail(
                "independent",
                format!(
                    "{n} coordinates and {m} constraints leave {} independent, but {} are listed",
                    n - m,
                    independent.len()
                ),
            );
        }
        if let Some(list) = &self.dependent {
            let dependent: Vec<usize> =
                list.iter().enumerate().map(|(k, c)| position("dependent", k, c)).collect::<Result<_, _>>()?;
            let mut expected: Vec<usize> = (0..n).filter(|i| !independent.contains(i)).collect();
            let mut given = dependent.clone();
            expected.sort_unstable();
            given.sort_unstable();
            if given != expected {
                let names: Vec<&str> = expected.iter().map(|&i| coords[i].as_str()).collect();
                return fail(
                    "dependent",
                    format!("must be the coordinates that are not independent: [{}]", names.join(", ")),
                );
            }
        }
        for (key, d) in self.drives.iter() {
            let Some(j) = joint_index(key, n) else {
                return fail(format!("drives.{key}"), format!("name a joint: `joint1` to `joint{n}`"));
            };
            drive(&format!("drives.{key}"), d, self.joints[j].kind)?;
        }
        if let Some(f) = &self.friction_lugre {
            let p = "friction_lugre";
            for (k, v) in [
                ("mu_s", &f.mu_s),
                ("mu_k", &f.mu_k),
                ("sigma0", &f.sigma0),
                ("sigma1", &f.sigma1),
                ("sigma2", &f.sigma2),
                ("stribeck_velocity", &f.stribeck_velocity),
            ] {
                length(&format!("{p}.{k}"), v, n)?;
                for (j, &x) in v.iter().enumerate() {
                    let path = format!("{p}.{k}[{j}]");
                    // g(v) of eq. (6) divides: the coefficients and the Stribeck velocity are positive.
                    if matches!(k, "mu_s" | "mu_k" | "stribeck_velocity") {
                        positive(&path, x)?;
                    } else {
                        non_negative(&path, x)?;
                    }
                }
            }
            length(&format!("{p}.joint_diameter_m"), &f.joint_diameter_m, n)?;
            for (j, (d, joint)) in f.joint_diameter_m.iter().zip(&self.joints).enumerate() {
                let path = format!("{p}.joint_diameter_m[{j}]");
                match (joint.kind, d) {
                    (JointType::Revolute, None) => {
                        return fail(
                            path,
                            "a revolute joint's friction torque is mu f_n d / 2 (eq. 8.1): give its diameter in m",
                        )
                    }
                    (JointType::Revolute, Some(d)) => positive(&path, *d)?,
                    (JointType::Prismatic, Some(_)) => {
                        return fail(path, "a prismatic joint has no diameter (eq. 8.2): write null")
                    }
                    (JointType::Prismatic, None) => {}
                }
            }
        }
        if let Some(i) = &self.integration {
            if let Some(m) = &i.method {
                if !(m == "RK4, fixed step" || m.eq_ignore_ascii_case("rk4")) {
                    return fail("integration.method", format!("`{m}`: only \"RK4, fixed step\" is available"));
                }
            }
            if let Some(h) = i.h_s {
                positive("integration.h_s", h)?;
            }
            if let Some(t) = i.t_end_s {
                positive("integration.t_end_s", t)?;
            }
            if let (Some(h), Some(t)) = (i.h_s, i.t_end_s) {
                if h > t {
                    return fail("integration.h_s", format!("{h} s is longer than the run ({t} s)"));
                }
            }
            if let Some(cases) = &i.cases {
                if cases.is_empty() {
                    return fail(
                        "integration.cases",
                        "name at least one case: \"with friction\", \"without friction\"",
                    );
                }
                for (k, c) in cases.iter().enumerate() {
                    if *c == super::CaseKind::WithFriction && self.friction_lugre.is_none() {
                        return fail(
                            format!("integration.cases[{k}]"),
                            "there is no `friction_lugre` section to run it with",
                        );
                    }
                    if cases[..k].contains(c) {
                        return fail(format!("integration.cases[{k}]"), "is listed twice");
                    }
                }
            }
        }
        if let Some(init) = &self.initial {
            for (k, v) in [("q", &init.q), ("qd", &init.qd), ("lugre_z", &init.lugre_z)] {
                if let Some(v) = v {
                    length(&format!("initial.{k}"), v, n)?;
                }
            }
        }
        Ok(())
    }
}
