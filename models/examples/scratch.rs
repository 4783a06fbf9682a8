fn main() {
    for name in gpme_models::registry::NAMES {
        let (_, info) = gpme_models::registry::by_name(name).unwrap();
        let t = |f: &str| info.ops_of(f).map(|o| o.total()).unwrap_or(0);
        println!("{name}: M {} h {} g {} M+h+g {} terms {} bias {} alg {}", t("mass_matrix"), t("coriolis"), t("gravity"), t("mass_matrix")+t("coriolis")+t("gravity"), t("terms"), t("constraint_bias"), info.mass_algorithm);
    }
}
