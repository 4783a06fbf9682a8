// A timed pattern without a time law, and a time law's numbers out of range.
gpme::gpme_model! {
    pub mod arm {
        coordinates { q1, q2 }
        link revolute { theta: q1, a: 0.5, alpha: 0 deg, mass: 1.0 }
        link revolute { theta: q2, a: 0.4, alpha: 0 deg, mass: 1.0 }
        point E: link 2, [0, 0, 0];
        constraint path: E[x, y] follows line { from: [0.9, 0, 0], to: [0.5, 0.3, 0] };
        independent {}
    }
}

gpme::gpme_model! {
    pub mod arm2 {
        coordinates { q1, q2 }
        link revolute { theta: q1, a: 0.5, alpha: 0 deg, mass: 1.0 }
        link revolute { theta: q2, a: 0.4, alpha: 0 deg, mass: 1.0 }
        point E: link 2, [0, 0, 0];
        constraint path: E[x, y] follows line { from: [0.9, 0, 0], to: [0.5, 0.3, 0] };
        time_law: s_curve { T: -1, accel_fraction: 0.7, jerk: 0.1 };
        independent {}
    }
}

gpme::gpme_model! {
    pub mod arm3 {
        coordinates { q1, q2 }
        link revolute { theta: q1, a: 0.5, alpha: 0 deg, mass: 1.0 }
        link revolute { theta: q2, a: 0.4, alpha: 0 deg, mass: 1.0 }
        point E: link 2, [0, 0, 0];
        constraint path: E on circle { center: [0, 0, 0], radius: 0.6 };
        time_law: quintic { T: 1.0 };
        independent {}
    }
}

gpme::gpme_model! {
    pub mod arm4 {
        params { T: 1.0 }
        coordinates { q1, q2 }
        link revolute { theta: q1, a: 0.5, alpha: 0 deg, mass: 1.0 }
        link revolute { theta: q2, a: 0.4, alpha: 0 deg, mass: 1.0 }
        point E: link 2, [0, 0, 0];
        constraint path: E[x, y] follows circle { center: [0.5, 0, 0], radius: 0.2, radius: 0.3, x_axis: [0, 0, 2] };
        time_law: quintic { T: 1.0, T: 2.0 };
        independent {}
    }
}

gpme::gpme_model! {
    pub mod arm5 {
        coordinates { q1, q2 }
        link revolute { theta: q1, a: 0.5, alpha: 0 deg, mass: 1.0 }
        link revolute { theta: q2, a: 0.4, alpha: 0 deg, mass: 1.0 }
        point E: link 2, [0, 0, 0];
        constraint path: E[x, y] follows line { from: [0.9, 0, 0], to: [0.5, 0.3, 0] };
        time_law: quintic { T: 1.0 };
        time_law: cycloidal { T: 1.0 };
        independent {}
    }
}

fn main() {}
