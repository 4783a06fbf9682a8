//! The Puma 560 of `puma560` with its flange origin E on a timed circle in a vertical plane and the tool
//! axis (frame 6's z) held vertical, pointing down: five equations on six coordinates, the
//! flange's roll q6 left to the dynamics.

gpme::gpme_model! {
    /// Puma 560, E once round a circle of radius 0.12 m in the plane x = 0.5 m in 2 s (cycloidal), tool held down.
    pub mod puma560_circle {
        convention: standard;
        gravity: [0, 0, -9.81];
        coordinates { q1, q2, q3, q4, q5, q6 }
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
        point E: link 6, [0, 0, 0];
        constraint rim: E follows circle { center: [0.5, 0, 0.75], radius: 0.12, normal: [1, 0, 0] };
        constraint tool: link 6 z along [0, 0, -1];
        time_law: cycloidal { T: 2.0 };
        independent { q6 }
    }
}
