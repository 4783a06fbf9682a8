//! A recorded run with its sizes erased: the common input of the CSV writer, the analyses and
//! the figures.

use gpme::runtime::{ModelInfo, VecRecorder};

/// Column-major record of a run: `q[j][i]` is coordinate `j` at sample `i`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    pub coordinates: Vec<String>,
    pub points: Vec<String>,
    pub constraints: Vec<String>,
    pub t: Vec<f64>,
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    pub qdd: Vec<Vec<f64>>,
    pub z: Vec<Vec<f64>>,
    pub friction: Vec<Vec<f64>>,
    pub normal_force: Vec<Vec<f64>>,
    pub required: Vec<Vec<f64>>,
    pub power: Vec<Vec<f64>>,
    pub total_power: Vec<f64>,
    pub lambda: Vec<Vec<f64>>,
    pub phi: Vec<Vec<f64>>,
    pub phi_dot: Vec<Vec<f64>>,
    /// `point_position[k][axis][i]`, likewise velocity and acceleration.
    pub point_position: Vec<[Vec<f64>; 3]>,
    pub point_velocity: Vec<[Vec<f64>; 3]>,
    pub point_acceleration: Vec<[Vec<f64>; 3]>,
    pub kinetic_energy: Vec<f64>,
    pub potential_energy: Vec<f64>,
    pub friction_iterations: Vec<f64>,
    /// Why the run stopped early, if it did.
    pub stopped: Option<String>,
}

impl Trajectory {
    pub fn from_recorder<const N: usize, const M: usize>(
        info: &ModelInfo,
        r: &VecRecorder<N, M>,
        stopped: Option<String>,
    ) -> Trajectory {
        let s = &r.samples;
        let per_joint = |f: &dyn Fn(&gpme::runtime::Sample<N, M>, usize) -> f64| -> Vec<Vec<f64>> {
            (0..N).map(|j| s.iter().map(|x| f(x, j)).collect()).collect()
        };
        let per_constraint = |f: &dyn Fn(&gpme::runtime::Sample<N, M>, usize) -> f64| -> Vec<Vec<f64>> {
            (0..M).map(|k| s.iter().map(|x| f(x, k)).collect()).collect()
        };
        let n_points = info.points.len();
        let axes = |f: &dyn Fn(&gpme::runtime::PointMotion) -> [f64; 3], k: usize| -> [Vec<f64>; 3] {
            // (A recorder that saw no reservation and no sample has no series.)
            let series = r.point_series.get(k).map_or(&[][..], Vec::as_slice);
            std::array::from_fn(|a| series.iter().map(|p| f(p)[a]).collect())
        };
        Trajectory {
            coordinates: info.coordinates.iter().map(|c| c.to_string()).collect(),
            points: info.points.iter().map(|p| p.name.to_string()).collect(),
            constraints: info.constraints.iter().map(|c| c.to_string()).collect(),
            t: s.iter().map(|x| x.t).collect(),
            q: per_joint(&|x, j| x.q[j]),
            qd: per_joint(&|x, j| x.qd[j]),
            qdd: per_joint(&|x, j| x.qdd[j]),
            z: per_joint(&|x, j| x.z[j]),
            friction: per_joint(&|x, j| x.friction[j]),
            normal_force: per_joint(&|x, j| x.normal_force[j]),
            required: per_joint(&|x, j| x.required[j]),
            power: per_joint(&|x, j| x.power[j]),
            total_power: s.iter().map(|x| x.total_power).collect(),
            lambda: per_constraint(&|x, k| x.lambda[k]),
            phi: per_constraint(&|x, k| x.phi[k]),
            phi_dot: per_constraint(&|x, k| x.phi_dot[k]),
            point_position: (0..n_points).map(|k| axes(&|p| p.position, k)).collect(),
            point_velocity: (0..n_points).map(|k| axes(&|p| p.velocity, k)).collect(),
            point_acceleration: (0..n_points).map(|k| axes(&|p| p.acceleration, k)).collect(),
            kinetic_energy: s.iter().map(|x| x.kinetic_energy).collect(),
            potential_energy: s.iter().map(|x| x.potential_energy).collect(),
            friction_iterations: s.iter().map(|x| x.friction_iterations as f64).collect(),
            stopped,
        }
    }

    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Every recorded quantity as `(name, unit, values)`, in CSV order: `t`, then each
    /// coordinate by name, its rates, LuGre states, then the rest. `revolute[j]` selects the
    /// units of coordinate `j` (rad and N m, or m and N).
    pub fn columns(&self, revolute: &[bool]) -> Vec<(String, &'static str, &[f64])> {
        let mut out: Vec<(String, &'static str, &[f64])> = vec![("t".into(), "s", &self.t)];
        let unit = |j: usize, k: usize| -> &'static str {
            let r = revolute[j];
            match (k, r) {
                (0, true) => "rad",
                (0, false) => "m",
                (1, true) => "rad/s",
                (1, false) => "m/s",
                (2, true) => "rad/s^2",
                (2, false) => "m/s^2",
                (3, true) => "rad",
                (3, false) => "m",
                (4, true) => "N m",
                _ => "N",
            }
        };
        let c = &self.coordinates;
        for (j, name) in c.iter().enumerate() {
            out.push((name.clone(), unit(j, 0), &self.q[j]));
        }
        for (j, name) in c.iter().enumerate() {
            out.push((format!("{name}_dot"), unit(j, 1), &self.qd[j]));
        }
        for (j, name) in c.iter().enumerate() {
            out.push((format!("{name}_ddot"), unit(j, 2), &self.qdd[j]));
        }
        for (j, name) in c.iter().enumerate() {
            out.push((format!("z_{name}"), unit(j, 3), &self.z[j]));
        }
        for (j, name) in c.iter().enumerate() {
            out.push((format!("friction_{name}"), unit(j, 4), &self.friction[j]));
        }
        for (j, name) in c.iter().enumerate() {
            out.push((format!("normal_force_{name}"), "N", &self.normal_force[j]));
        }
        for (j, name) in c.iter().enumerate() {
            out.push((format!("torque_{name}"), unit(j, 4), &self.required[j]));
        }
        for (j, name) in c.iter().enumerate() {
            out.push((format!("power_{name}"), "W", &self.power[j]));
        }
        out.push(("power_total".into(), "W", &self.total_power));
        for (k, name) in self.constraints.iter().enumerate() {
            out.push((format!("lambda_{name}"), "-", &self.lambda[k]));
        }
        for (k, name) in self.points.iter().enumerate() {
            for (a, ax) in ["x", "y", "z"].iter().enumerate() {
                out.push((format!("{name}_{ax}"), "m", &self.point_position[k][a]));
            }
            for (a, ax) in ["x", "y", "z"].iter().enumerate() {
                out.push((format!("{name}_v{ax}"), "m/s", &self.point_velocity[k][a]));
            }
            for (a, ax) in ["x", "y", "z"].iter().enumerate() {
                out.push((format!("{name}_a{ax}"), "m/s^2", &self.point_acceleration[k][a]));
            }
        }
        for (k, name) in self.constraints.iter().enumerate() {
            out.push((format!("phi_{name}"), "-", &self.phi[k]));
        }
        for (k, name) in self.constraints.iter().enumerate() {
            out.push((format!("phi_dot_{name}"), "1/s", &self.phi_dot[k]));
        }
        out.push(("kinetic_energy".into(), "J", &self.kinetic_energy));
        out.push(("potential_energy".into(), "J", &self.potential_energy));
        out.push(("friction_iterations".into(), "-", &self.friction_iterations));
        out
    }
}
