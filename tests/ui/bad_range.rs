gpme::gpme_model! {
    pub mod arm {
        coordinates { q1, q2 }
        link revolute { theta: q1, a: 0.5, alpha: 0 deg, mass: 1.0, range: [-170, 170] }
        link prismatic { theta: 0 deg, d: q2, alpha: 0 deg, mass: 1.0, range: [0.4, 0] }
    }
}

fn main() {}
