//! The planar 2R arm of `planar_2r` with its tip E on a timed straight line in its plane: two
//! equations on two coordinates, so nothing is left to the dynamics and a run is inverse
//! dynamics along the path (the torques that make E follow the line).

gpme::gpme_model! {
    /// Planar 2R arm (as `planar_2r`), E along a 0.85 m line in 1 s on a quintic law.
    pub mod planar_2r_line {
        convention: standard;
        gravity: [0, -g0, 0];
        params { m1: 1.0, m2: 0.8, l1: 1.0, l2: 0.7, g0: 9.81 }
        coordinates { q1, q2 }
        link revolute {
            theta: q1, d: 0, a: l1, alpha: 0 deg,
            mass: m1, com: [-l1 / 2, 0, 0],
            inertia: { yy: m1 * l1^2 / 12, zz: m1 * l1^2 / 12 },
        }
        link revolute {
            theta: q2, d: 0, a: l2, alpha: 0 deg,
            mass: m2, com: [-l2 / 2, 0, 0],
            inertia: { yy: m2 * l2^2 / 12, zz: m2 * l2^2 / 12 },
        }
        point E: link 2, [0, 0, 0];
        // In the arm's plane only: z is zero whatever q, so it is not an equation.
        constraint path: E[x, y] follows line { from: [1.2, 0.4, 0], to: [0.6, 1.0, 0] };
        time_law: quintic { T: 1.0 };
        independent {}
    }
}
