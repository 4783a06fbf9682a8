//! A command's model: a compiled one by name (through the registry, with its data file), or a
//! model file on the numeric path, with its sizes dispatched to const-generic code. Either way
//! a [`Job`] gets a `Model<N, M>` and the validated [`ModelFile`] of its settings.

use std::sync::Mutex;

use gpme::runtime::numeric::{Fixed, NumericModel};
use gpme::runtime::{JointKind, Model, ModelInfo, PointInfo};
use gpme_models::registry::{self, Entry, Visitor};

use crate::model_file::ModelFile;
use crate::names::unknown_model;
use crate::{fail, ToolError};

/// Where a job's model comes from.
#[derive(Clone, Copy, Debug)]
pub enum Source {
    /// Compiled in; its data file's geometry is available for the numeric path.
    Compiled(&'static Entry),
    /// A model file, evaluated on the numeric path.
    File,
}

/// Something to do with a model once its sizes are known.
pub trait Job {
    type Output;
    fn run<const N: usize, const M: usize, Mo: Model<N, M>>(
        self,
        model: Mo,
        file: &ModelFile,
        source: Source,
    ) -> Result<Self::Output, ToolError>;
}

/// Whether `model` names a model file rather than a compiled model.
pub fn is_file(model: &str) -> bool {
    model.ends_with(".json")
}

/// Runs `job` on the compiled model `name` or on the model file at that path.
pub fn run<J: Job>(model: &str, job: J) -> Result<J::Output, ToolError> {
    if is_file(model) {
        let file = ModelFile::read(model)?;
        return with_sizes(file, job, model);
    }
    registry::visit(model, Compiled(job)).unwrap_or_else(|| fail(unknown_model(model)))
}

/// The data file of a compiled model (it ships with the crate, so an error here is ours).
pub fn data_file(entry: &Entry) -> Result<ModelFile, ToolError> {
    ModelFile::parse(entry.data_json).map_err(|e| ToolError(format!("models/data/{}.json: {e}", entry.name)))
}

/// The numeric model of `model`: a model file's, or a compiled model's data file's.
pub fn numeric_model(model: &str) -> Result<NumericModel, ToolError> {
    let (file, origin) = if is_file(model) {
        (ModelFile::read(model)?, format!("model file `{model}`"))
    } else {
        let entry = registry::entry(model).ok_or_else(|| ToolError(unknown_model(model)))?;
        (data_file(entry)?, format!("models/data/{model}.json"))
    };
    file.numeric_model().map_err(|e| ToolError(format!("{origin}: {e}")))
}

/// Coordinate and point names of a model, for checking limits before a run.
pub fn names(model: &str) -> Result<(Vec<String>, Vec<String>), ToolError> {
    if is_file(model) {
        let m = numeric_model(model)?;
        return Ok((m.coordinates.clone(), m.points.iter().map(|p| p.name.clone()).collect()));
    }
    let info = registry::entry(model).ok_or_else(|| ToolError(unknown_model(model)))?.info;
    Ok((
        info.coordinates.iter().map(|c| c.to_string()).collect(),
        info.points.iter().map(|p| p.name.to_string()).collect(),
    ))
}

struct Compiled<J>(J);

impl<J: Job> Visitor for Compiled<J> {
    type Output = Result<J::Output, ToolError>;
    fn visit<const N: usize, const M: usize, Mo: Model<N, M> + Default + 'static>(
        self,
        entry: &'static Entry,
    ) -> Self::Output {
        let file = data_file(entry)?;
        self.0.run(Mo::default(), &file, Source::Compiled(entry))
    }
}

/// A static description for a model read at run time. `Model::info` is `'static` (compiled
/// models have theirs in the binary), so a model file's is leaked: once per distinct
/// description, so a sweep that loads one file for every case leaks it once, not per case.
fn leak_info(m: &NumericModel, ranges: &[Option<[f64; 2]>]) -> &'static ModelInfo {
    static LEAKED: Mutex<Vec<(String, &'static ModelInfo)>> = Mutex::new(Vec::new());
    let key = format!("{m:?}{ranges:?}");
    let mut leaked = LEAKED.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, info)) = leaked.iter().find(|(k, _)| *k == key) {
        return info;
    }
    let info = leak_new_info(m, ranges);
    leaked.push((key, info));
    info
}

/// A model read at run time as a `'static` description ([`Model::info`]): leaked once per
/// distinct description.
pub fn static_info(m: &NumericModel, ranges: &[Option<[f64; 2]>]) -> &'static ModelInfo {
    leak_info(m, ranges)
}

fn leak_new_info(m: &NumericModel, ranges: &[Option<[f64; 2]>]) -> &'static ModelInfo {
    fn leak<T>(v: Vec<T>) -> &'static [T] {
        Box::leak(v.into_boxed_slice())
    }
    let s = |x: &str| -> &'static str { Box::leak(x.to_string().into_boxed_str()) };
    let n = m.dof();
    Box::leak(Box::new(ModelInfo {
        name: s(&m.name),
        convention: "numeric",
        coordinates: leak(m.coordinates.iter().map(|c| s(c)).collect()),
        joints: leak(m.chain.joints.iter().map(|j| j.kind).collect::<Vec<JointKind>>()),
        ranges: leak(ranges.to_vec()),
        params: &[],
        points: leak(m.points.iter().map(|p| PointInfo { name: s(&p.name), link: p.link }).collect()),
        constraints: leak(m.constraints.iter().map(|c| s(&c.name)).collect()),
        independent: leak(m.independent.clone()),
        dependent: leak((0..n).filter(|i| !m.independent.contains(i)).collect()),
        tip: m.tip,
        tasks: leak(m.tasks.iter().map(|t| s(t)).collect()),
        time_law: m.time_law,
        mass_algorithm: "numeric path (Jacobians)",
        ops: &[],
        equations: "",
        equations_latex: "",
    }))
}

fn sized<const N: usize, const M: usize, J: Job>(file: ModelFile, job: J, path: &str) -> Result<J::Output, ToolError> {
    let m = file.numeric_model().map_err(|e| ToolError(format!("model file `{path}`: {e}")))?;
    let info = leak_info(&m, &file.ranges());
    let fixed = Fixed::<N, M>::new(m, info).map_err(|e| ToolError(e.0))?;
    job.run(fixed, &file, Source::File)
}

/// Dispatches a model file's sizes to const-generic code.
macro_rules! sizes {
    ($n:expr, $m:expr, $file:expr, $job:expr, $path:expr; $(($nn:literal, $mm:literal)),*) => {
        match ($n, $m) {
            $(($nn, $mm) => sized::<$nn, $mm, _>($file, $job, $path),)*
            (n, m) => fail(format!("model files with {n} coordinates and {m} constraints are not supported (up to 7 coordinates and 3 constraints; all of 2 or 3 coordinates; 5 or 6 of 6, a timed point with a held axis or a full pose)")),
        }
    };
}

fn with_sizes<J: Job>(file: ModelFile, job: J, path: &str) -> Result<J::Output, ToolError> {
    let equations = file.equations().map_err(|e| ToolError(format!("model file `{path}`: {e}")))?;
    let (n, m) = (file.dof(), equations.len());
    sizes!(n, m, file, job, path;
        (1, 0), (2, 0), (3, 0), (4, 0), (5, 0), (6, 0), (7, 0),
        (2, 1), (3, 1), (4, 1), (5, 1), (6, 1), (7, 1),
        (3, 2), (4, 2), (5, 2), (6, 2), (7, 2),
        (4, 3), (5, 3), (6, 3), (7, 3),
        // Timed patterns may fix every coordinate: a point in a plane, in space, or with an axis.
        (2, 2), (3, 3), (6, 5), (6, 6))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_files_description_is_leaked_once_per_content() {
        let file = ModelFile::parse(include_str!("../../models/data/planar_2r.json")).unwrap();
        let m = file.numeric_model().unwrap();
        let a = leak_info(&m, &file.ranges());
        assert!(std::ptr::eq(a, leak_info(&m, &file.ranges())));
        let mut other = m.clone();
        other.name = "another".into();
        let b = leak_info(&other, &file.ranges());
        assert!(!std::ptr::eq(a, b) && b.name == "another");
    }
}
