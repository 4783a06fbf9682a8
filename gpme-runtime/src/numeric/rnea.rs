//! Recursive Newton-Euler in world axes: joint torques and joint wrenches.
//!
//! Velocities and accelerations are propagated from the centre of mass of one link to the next
//! through a point on each joint axis; gravity enters as an upward acceleration of the base.

use nalgebra::Vector3;

use super::chain::{Chain, LinkPose};
use crate::{JointKind, Wrench};

/// Motion of every link: angular velocity and acceleration, and the acceleration of its centre
/// of mass (world axes).
#[derive(Clone, Debug)]
pub struct LinkMotion {
    pub omega: Vec<Vector3<f64>>,
    pub alpha: Vec<Vector3<f64>>,
    pub com_acc: Vec<Vector3<f64>>,
}

/// A point on joint `l`'s axis fixed in link `l - 1` (for a prismatic joint the joint-frame
/// origin slides along the axis, so step back by `q`).
pub(crate) fn axis_anchor(chain: &Chain, poses: &[LinkPose], q: &[f64], l: usize) -> Vector3<f64> {
    match chain.joints[l].kind {
        JointKind::Revolute => poses[l].joint_origin,
        JointKind::Prismatic => poses[l].joint_origin - poses[l].axis * q[l],
    }
}

/// Forward pass. `base_acc` is the acceleration of the base (`-gravity` to include gravity).
pub fn motion(
    chain: &Chain,
    poses: &[LinkPose],
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    base_acc: Vector3<f64>,
) -> LinkMotion {
    let n = chain.dof();
    let mut m =
        LinkMotion { omega: Vec::with_capacity(n), alpha: Vec::with_capacity(n), com_acc: Vec::with_capacity(n) };
    let (mut w, mut wd) = (Vector3::zeros(), Vector3::zeros());
    // Reference point of the previous body and its acceleration.
    let (mut ref_p, mut ref_a) = (Vector3::zeros(), base_acc);
    for l in 0..n {
        let z = poses[l].axis;
        let o = axis_anchor(chain, poses, q, l);
        let r = o - ref_p;
        let mut a_o = ref_a + wd.cross(&r) + w.cross(&w.cross(&r));
        match chain.joints[l].kind {
            JointKind::Revolute => {
                let w_new = w + z * qd[l];
                wd = wd + z * qdd[l] + w.cross(&(z * qd[l]));
                w = w_new;
            }
            JointKind::Prismatic => {
                // The slider's point at the anchor moves along the axis relative to link l-1.
                a_o += z * qdd[l] + 2.0 * w.cross(&(z * qd[l]));
            }
        }
        let rc = poses[l].com - o;
        let a_c = a_o + wd.cross(&rc) + w.cross(&w.cross(&rc));
        m.omega.push(w);
        m.alpha.push(wd);
        m.com_acc.push(a_c);
        ref_p = poses[l].com;
        ref_a = a_c;
    }
    m
}

/// Backward pass: torques (or forces) at every joint and the joint wrenches in joint frames.
pub fn forces(chain: &Chain, poses: &[LinkPose], motion: &LinkMotion) -> (Vec<f64>, Vec<Wrench>) {
    let n = chain.dof();
    let mut tau = vec![0.0; n];
    let mut wrenches = vec![Wrench::default(); n];
    let (mut f_next, mut n_next, mut o_next) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for l in (0..n).rev() {
        let p = &poses[l];
        let big_f = motion.com_acc[l] * chain.joints[l].mass;
        let w = motion.omega[l];
        let big_n = p.inertia * motion.alpha[l] + w.cross(&(p.inertia * w));
        let o = p.joint_origin;
        let f = big_f + f_next;
        let nm = big_n + n_next + (p.com - o).cross(&big_f) + (o_next - o).cross(&f_next);
        tau[l] = match chain.joints[l].kind {
            JointKind::Revolute => p.axis.dot(&nm),
            JointKind::Prismatic => p.axis.dot(&f),
        };
        let rt = p.joint_rotation.transpose();
        let (fl, nl) = (rt * f, rt * nm);
        wrenches[l] = Wrench { force: [fl.x, fl.y, fl.z], moment: [nl.x, nl.y, nl.z] };
        f_next = f;
        n_next = nm;
        o_next = o;
    }
    (tau, wrenches)
}
