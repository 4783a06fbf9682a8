//! A planar two-link arm in a vertical plane: uniform rods, standard D-H. Every quantity is a
//! parameter, so its dynamics can be checked against the textbook closed form for any values.

gpme::gpme_model! {
    /// Planar 2R arm; gravity along -y, links are uniform rods with their centre at mid-length.
    pub mod planar_2r {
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
        point tip: link 2, [0, 0, 0];
    }
}
