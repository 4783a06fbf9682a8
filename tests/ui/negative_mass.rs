gpme::gpme_model! {
    pub mod arm {
        params { a: 0.3 }
        coordinates { q1, q2 }
        link revolute { theta: q1, d: 0, a: 0.5, alpha: 90 deg, mass: -1.0, inertia: { xx: 0.1, yy: 0.1, zz: 0.1 } }
        link revolute { theta: q2, a: 0.4, alpha: 0 deg, mass: 1.0 }
        point E: link 2, [0, 0, 0];
        constraint c: E.x - a = 0;
        independent { q1 }
    }
}

fn main() {}
