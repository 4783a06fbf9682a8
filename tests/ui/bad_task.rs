// Task constraints: every field checked, every error at its span.
gpme::gpme_model! {
    pub mod arm {
        params { r: 0.1 }
        coordinates { q1, q2 }
        link revolute { theta: q1, a: 0.5, alpha: 90 deg, mass: 1.0 }
        link revolute { theta: q2, a: 0.4, alpha: 0 deg, mass: 1.0 }
        point E: link 2, [0, 0, 0];
        constraint a: E follows circel { center: [0, 0, 0], radius: r };
        constraint b: E on circle { center: [0, 0, 0], radius: [1, 2, 3], colour: 1 };
        constraint c: E on ellipse { center: [0, 0, 0], a: 0.3 };
        constraint d: F on line { from: [0, 0, 0], to: [1, 0, 0] };
        constraint e: E[x, w] follows line { from: [0, 0, 0], to: [0, 0, 0] };
        constraint f: E[x] on helix { radius: 0.1, pitch: 0 };
        constraint g: link 3 q along [0, 0, 0];
        time_law: trapezoid { T: 1.0 };
    }
}

fn main() {}
