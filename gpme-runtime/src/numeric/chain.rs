//! A run-time D-H chain and its world-frame kinematics, written without the symbolic engine.
//!
//! Independent of the generator on purpose: it composes full D-H transforms row by row (the
//! generator splits them into constant parts around the joint motion) and works in world axes
//! (the generator works in joint frames).

use nalgebra::{Matrix3, Matrix4, Vector3};

use crate::{Convention, JointKind};

/// One D-H row with its link's inertia. For a revolute joint `theta = q + offset`; for a
/// prismatic joint `d = q + offset`; the other entry is the constant given.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub kind: JointKind,
    pub theta: f64,
    pub d: f64,
    pub a: f64,
    pub alpha: f64,
    pub offset: f64,
    pub mass: f64,
    /// Centre of mass in the D-H link frame.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, in link-frame axes.
    pub inertia: Matrix3<f64>,
}

/// A serial chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    pub convention: Convention,
    pub joints: Vec<Joint>,
    pub gravity: Vector3<f64>,
}

/// World-frame geometry of one link at a configuration.
#[derive(Clone, Copy, Debug)]
pub struct LinkPose {
    /// The D-H link frame `T^(l)`.
    pub frame: Matrix4<f64>,
    /// Joint axis (unit) in world axes.
    pub axis: Vector3<f64>,
    /// Origin of the joint frame: on the joint axis.
    pub joint_origin: Vector3<f64>,
    /// Rotation of the joint frame (z = axis).
    pub joint_rotation: Matrix3<f64>,
    /// Centre of mass in world coordinates.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass in world axes.
    pub inertia: Matrix3<f64>,
}

fn rot_z(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
}

fn rot_x(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0)
}

fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    Matrix4::new(1.0, 0.0, 0.0, x, 0.0, 1.0, 0.0, y, 0.0, 0.0, 1.0, z, 0.0, 0.0, 0.0, 1.0)
}

fn rotation(t: &Matrix4<f64>) -> Matrix3<f64> {
    t.fixed_view::<3, 3>(0, 0).into_owned()
}

fn origin(t: &Matrix4<f64>) -> Vector3<f64> {
    Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)])
}

impl Chain {
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// World geometry of every link at `q`.
    pub fn poses(&self, q: &[f64]) -> Vec<LinkPose> {
        let mut prev = Matrix4::identity();
        let mut out = Vec::with_capacity(self.joints.len());
        for (j, qj) in self.joints.iter().zip(q) {
            let (theta, d) = match j.kind {
                JointKind::Revolute => (qj + j.offset, j.d),
                JointKind::Prismatic => (j.theta, qj + j.offset),
            };
            let (joint_frame, frame) = match self.convention {
                Convention::Standard => {
                    let jf = prev * rot_z(theta) * trans(0.0, 0.0, d);
                    (jf, jf * trans(j.a, 0.0, 0.0) * rot_x(j.alpha))
                }
                Convention::Modified => {
                    let f = prev * rot_x(j.alpha) * trans(j.a, 0.0, 0.0) * rot_z(theta) * trans(0.0, 0.0, d);
                    (f, f)
                }
            };
            let r = rotation(&frame);
            let jr = rotation(&joint_frame);
            out.push(LinkPose {
                frame,
                axis: jr.column(2).into_owned(),
                joint_origin: origin(&joint_frame),
                joint_rotation: jr,
                com: r * j.com + origin(&frame),
                inertia: r * j.inertia * r.transpose(),
            });
            prev = frame;
        }
        out
    }

    /// Geometric Jacobian (linear rows, angular rows) of the point `p` (world) carried by link
    /// `link`.
    pub fn point_jacobian(
        &self,
        poses: &[LinkPose],
        link: usize,
        p: &Vector3<f64>,
    ) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
        let n = self.dof();
        let mut lin = vec![Vector3::zeros(); n];
        let mut ang = vec![Vector3::zeros(); n];
        for j in 0..=link {
            let z = poses[j].axis;
            match self.joints[j].kind {
                JointKind::Revolute => {
                    lin[j] = z.cross(&(p - poses[j].joint_origin));
                    ang[j] = z;
                }
                JointKind::Prismatic => lin[j] = z,
            }
        }
        (lin, ang)
    }
}
