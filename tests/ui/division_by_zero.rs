gpme::gpme_model! {
    pub mod arm {
        params { l: 0.5 }
        coordinates { q1 }
        link revolute { theta: q1, a: l, alpha: 0 deg, mass: 2.0 / (l - l) }
    }
}

fn main() {}
