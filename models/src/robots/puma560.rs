//! Puma 560, standard D-H. Kinematic and inertial parameters as collected in the Robotics
//! Toolbox's Puma 560 model (Corke), from published measurements (Armstrong, Khatib and Burdick,
//! 1986); without motor inertia and joint friction. Data file: `models/data/puma560.json`.

gpme::gpme_model! {
    /// Puma 560 (no programmed constraints; the tip is the origin of frame 6).
    pub mod puma560 {
        convention: standard;
        gravity: [0, 0, -9.81];
        coordinates { q1, q2, q3, q4, q5, q6 }
        // Link 1 is given only by its inertia about the joint-1 axis, 0.35 kg m^2, which no
        // rigid body has on its own: accepted on purpose.
        link revolute {
            theta: q1, d: 0.67183, a: 0, alpha: 90 deg,
            mass: 0, inertia: { yy: 0.35 },
            unphysical_inertia: allowed,
        }
        link revolute {
            theta: q2, d: 0, a: 0.4318, alpha: 0 deg,
            mass: 17.4, com: [-0.3638, 0.006, 0.2275],
            inertia: { xx: 0.13, yy: 0.524, zz: 0.539 },
        }
        link revolute {
            theta: q3, d: 0.15005, a: 0.0203, alpha: -90 deg,
            mass: 4.8, com: [-0.0203, -0.0141, 0.07],
            inertia: { xx: 0.066, yy: 0.086, zz: 0.0125 },
            // As published, these moments break the triangle inequality (0.086 > 0.066 +
            // 0.0125): kept as measured, accepted on purpose.
            unphysical_inertia: allowed,
        }
        link revolute {
            theta: q4, d: 0.4318, a: 0, alpha: 90 deg,
            mass: 0.82, com: [0, 0.019, 0],
            inertia: { xx: 0.0018, yy: 0.0013, zz: 0.0018 },
        }
        link revolute {
            theta: q5, d: 0, a: 0, alpha: -90 deg,
            mass: 0.34, com: [0, 0, 0],
            inertia: { xx: 0.0003, yy: 0.0004, zz: 0.0003 },
        }
        link revolute {
            theta: q6, d: 0, a: 0, alpha: 0 deg,
            mass: 0.09, com: [0, 0, 0.032],
            inertia: { xx: 0.00015, yy: 0.00015, zz: 0.00004 },
        }
    }
}
