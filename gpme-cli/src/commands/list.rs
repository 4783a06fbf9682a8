//! `gpme list`: the compiled models, one line each.

use gpme::runtime::ModelInfo;
use gpme_models::registry;

use crate::time_law::describe;

/// One model's line: coordinates, constraints, the operations of its terms, and its task
/// patterns and time law when it declares them.
fn line(name: &str, width: usize, info: &ModelInfo) -> String {
    let mut s = format!(
        "{:<width$} {} coordinates ({}), {} constraints, M+h+g+A+b in {} operations",
        name,
        info.coordinates.len(),
        info.coordinates.join(", "),
        info.constraints.len(),
        info.ops_of("terms").map_or(0, |o| o.total())
    );
    if !info.tasks.is_empty() {
        s += &format!("; tasks: {}", info.tasks.join(", "));
    }
    if let Some(law) = &info.time_law {
        s += &format!("; time law: {}", describe(law));
    }
    s.push('\n');
    s
}

/// One line per compiled model.
pub fn text() -> String {
    let width = registry::ENTRIES.iter().map(|e| e.name.len()).max().unwrap_or(0);
    registry::ENTRIES.iter().map(|e| line(e.name, width, e.info)).collect()
}

#[cfg(test)]
mod tests {
    use gpme::runtime::TimeLaw;

    use super::*;

    #[test]
    fn a_line_names_the_tasks_and_the_time_law() {
        let plain = *registry::ENTRIES[0].info;
        let timed = ModelInfo {
            tasks: &["path: E follows line (timed)", "tool: link 4 z along [0, 0, 1]"],
            time_law: Some(TimeLaw::Cycloidal { duration: 0.8 }),
            ..plain
        };
        let l = line("timed", 12, &timed);
        assert!(l.ends_with("; tasks: path: E follows line (timed), tool: link 4 z along [0, 0, 1]; time law: cycloidal, T = 0.8 s\n"), "{l}");
        assert!(!line("plain", 12, &plain).contains("tasks"), "{}", line("plain", 12, &plain));
        assert_eq!(line("plain", 12, &plain).lines().count(), 1);
    }
}
