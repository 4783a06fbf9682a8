// The declaration is wrong, but the module and its `Params` and `Model` still exist, so the
// code below adds no errors of its own.
gpme::gpme_model! {
    pub mod arm {
        params { a: 0.3, b: 0.2 }
        coordinates { q1 }
        link revolute { theta: q1, a: lenght, alpha: 0 deg, mass: 1.0 }
    }
}

fn main() {
    let model = arm::Model::default();
    let params = arm::Params { a: 0.4, ..model.params };
    println!("{:?} {} {}", model, params.b, arm::INFO.name);
}
