//! The paper's manipulator (`paper_4link`) with its tip E timed once round the same ellipse:
//! E's motion is programmed (three equations), and only the flexible drive of link 3 is left
//! to the dynamics (psi3 the one independent coordinate).

gpme::gpme_model! {
    /// The paper's 4-link manipulator, E once round its ellipse in 1 s on a quintic law.
    pub mod paper_4link_timed {
        convention: standard;
        gravity: [0, 0, -9.81];
        params { a: 0.3, b: 0.2, z_a: 0.1 }
        coordinates { psi1, psi2, psi3, z4 }
        link revolute {
            theta: psi1, d: 0.5, a: 0, alpha: 90 deg,
            mass: 15.0, com: [0, -0.25, 0],
            inertia: { xx: 0.9125, yy: 1.2, zz: 0.9125 },
        }
        link revolute {
            theta: psi2, d: 0, a: 0.4, alpha: 0 deg,
            mass: 3.0, com: [-0.2, 0, 0],
            inertia: { xx: 0.00135, yy: 0.040675, zz: 0.040675 },
        }
        link revolute {
            theta: psi3, d: 0, a: 0, alpha: 90 deg,
            mass: 3.0, com: [0, 0, 0],
            inertia: { xx: 0.0037, yy: 0.0024, zz: 0.0037 },
        }
        link prismatic {
            theta: 0 deg, d: z4, a: 0, alpha: 0 deg, range: [0, 0.4],
            mass: 1.0, com: [0, 0, -0.15],
            inertia: { xx: 0.007525, yy: 0.007525, zz: 0.00005 },
        }
        point E: link 4, [0, 0, 0];
        // From the initial configuration's tip (-a, 0, z_a): start at 180 deg, one turn.
        constraint path: E follows ellipse { center: [0, 0, z_a], a: a, b: b, start: 180 deg };
        time_law: quintic { T: 1.0 };
        independent { psi3 }
    }
}
