//! The four-link manipulator of the paper "Planning Task-Based Motions of Multi-Link Manipulator
//! Models Prone to Vibration" (its section 2), with the geometry and inertia assumed in
//! `shared/models/paper_4link.json`: the paper's Fig. 1 is not reproduced in its text, so lengths,
//! masses, the ellipse's minor axis and the joint diameters are chosen, not quoted.
//!
//! Quoted from the paper: q = (psi1, psi2, psi3, z4) (eq. 1), independent psi1 and psi3
//! (eq. 3), the tip E on the ellipse `(x/a)^2 + (y/b)^2 = 1` at constant height `z_a`
//! (eq. 9), and the initial configuration (0, 270 deg, 0, 0.3 m) of Table 1.

gpme::gpme_model! {
    /// The paper's 4-link manipulator: turntable, upper arm, elbow, slider; tip E programmed on
    /// an ellipse in a horizontal plane.
    pub mod paper_4link {
        convention: standard;
        gravity: [0, 0, -9.81];
        params {
            // Ellipse semi-axes and plane height (m): a and z_a follow from the initial
            // configuration (tip at (-0.3, 0, 0.1)), b is chosen.
            a: 0.3,
            b: 0.2,
            z_a: 0.1,
        }
        coordinates { psi1, psi2, psi3, z4 }
        // Turntable and column: 15 kg, COM on the base axis (frame-1 y) 0.25 m down.
        link revolute {
            theta: psi1, d: 0.5, a: 0, alpha: 90 deg,
            mass: 15.0, com: [0, -0.25, 0],
            inertia: { xx: 0.9125, yy: 1.2, zz: 0.9125 },
        }
        // Upper arm: 3 kg solid cylinder, 0.4 m long, radius 0.03 m.
        link revolute {
            theta: psi2, d: 0, a: 0.4, alpha: 0 deg,
            mass: 3.0, com: [-0.2, 0, 0],
            inertia: { xx: 0.00135, yy: 0.040675, zz: 0.040675 },
        }
        // Elbow housing with the flexible drive's motor and gear, coaxial with joint 3.
        link revolute {
            theta: psi3, d: 0, a: 0, alpha: 90 deg,
            mass: 3.0, com: [0, 0, 0],
            inertia: { xx: 0.0037, yy: 0.0024, zz: 0.0037 },
        }
        // Slider rod: 1 kg, 0.3 m, tip E at its front end; its travel of 0.4 m is assumed.
        link prismatic {
            theta: 0 deg, d: z4, a: 0, alpha: 0 deg, range: [0, 0.4],
            mass: 1.0, com: [0, 0, -0.15],
            inertia: { xx: 0.007525, yy: 0.007525, zz: 0.00005 },
        }
        point E: link 4, [0, 0, 0];
        constraint ellipse: (E.x / a)^2 + (E.y / b)^2 - 1 = 0;
        constraint height: E.z - z_a = 0;
        independent { psi1, psi3 }
    }
}
