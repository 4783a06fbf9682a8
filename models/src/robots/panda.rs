//! A 7-joint arm with the Franka Emika Panda's published modified (Craig) D-H kinematics.
//!
//! The inertial data below are ILLUSTRATIVE VALUES, not an identification of the real robot:
//! masses, centres of mass and inertias chosen to be physically consistent and of plausible size,
//! so that the model exercises the modified convention, seven joints and a flange point. Do not
//! use them to predict the torques of a real Panda. Data file: `models/data/panda.json`.

gpme::gpme_model! {
    /// 7-joint arm, modified D-H (Panda kinematics, illustrative inertia).
    pub mod panda {
        convention: modified;
        gravity: [0, 0, -9.81];
        coordinates { q1, q2, q3, q4, q5, q6, q7 }
        link revolute {
            theta: q1, d: 0.333, a: 0, alpha: 0 deg,
            mass: 4.0, com: [0, -0.03, -0.1],
            inertia: { xx: 0.03, yy: 0.03, zz: 0.01 },
        }
        link revolute {
            theta: q2, d: 0, a: 0, alpha: -90 deg,
            mass: 4.0, com: [0, -0.07, 0.03],
            inertia: { xx: 0.03, yy: 0.01, zz: 0.03 },
        }
        link revolute {
            theta: q3, d: 0.316, a: 0, alpha: 90 deg,
            mass: 3.0, com: [0.04, 0.03, -0.07],
            inertia: { xx: 0.02, yy: 0.02, zz: 0.01 },
        }
        link revolute {
            theta: q4, d: 0, a: 0.0825, alpha: 90 deg,
            mass: 3.0, com: [-0.05, 0.1, 0.03],
            inertia: { xx: 0.02, yy: 0.01, zz: 0.02 },
        }
        link revolute {
            theta: q5, d: 0.384, a: -0.0825, alpha: -90 deg,
            mass: 2.0, com: [0, 0.04, -0.1],
            inertia: { xx: 0.02, yy: 0.02, zz: 0.005 },
        }
        link revolute {
            theta: q6, d: 0, a: 0, alpha: 90 deg,
            mass: 1.5, com: [0.05, 0, 0],
            inertia: { xx: 0.003, yy: 0.005, zz: 0.005 },
        }
        link revolute {
            theta: q7, d: 0, a: 0.088, alpha: 90 deg,
            mass: 0.5, com: [0, 0, 0.08],
            inertia: { xx: 0.001, yy: 0.001, zz: 0.001 },
        }
        point flange: link 7, [0, 0, 0.107];
    }
}
