//! Names a user may mistype: the nearest candidate as a suggestion, and the message for a model
//! that is not compiled in.

/// `; did you mean `X`?` for an unknown name, or nothing when no candidate is close.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    candidates
        .into_iter()
        .map(|c| (strsim::levenshtein(name, c), c))
        .filter(|(d, c)| *d <= 1.max(name.len().min(c.len()) / 3))
        .min()
        .map(|(_, c)| format!("; did you mean `{c}`?"))
        .unwrap_or_default()
}

/// The message for a model name that is not compiled in.
pub fn unknown_model(name: &str) -> String {
    format!(
        "unknown model `{name}`{} (`gpme list` names the models; a path ending in .json loads a model file)",
        did_you_mean(name, gpme_models::registry::names())
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_only_close_names() {
        assert_eq!(did_you_mean("paper4link", ["paper_4link", "puma560"]), "; did you mean `paper_4link`?");
        assert_eq!(did_you_mean("bb", ["a", "b", "z_a"]), "; did you mean `b`?");
        assert_eq!(did_you_mean("stiffness", ["a", "b"]), "");
    }
}
