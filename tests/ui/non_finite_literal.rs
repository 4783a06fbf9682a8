gpme::gpme_model! {
    pub mod arm {
        coordinates { q1 }
        link revolute { theta: q1, a: 0.5, alpha: 0 deg, mass: 1e400 }
    }
}

fn main() {}
