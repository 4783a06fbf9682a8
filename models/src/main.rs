//! `gpme`: evaluate and inspect the reference dynamics of the model library.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gpme::runtime::eval::DynModel;
use gpme::runtime::numeric::NumericModel;
use gpme_models::registry;

#[derive(Parser, Debug)]
#[command(name = "gpme", version, about = "Reference dynamics of serial manipulators (GPME)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Name the compiled models.
    List,
    /// Evaluate every term at the states of a JSON file and print them as JSON.
    Eval {
        /// A compiled model's name, or a model file in the schema of models/data/*.json.
        model: String,
        /// JSON array of {"q": [...], "qd": [...], "qdd": [...]} (qdd optional, zero if absent).
        #[arg(long)]
        states: String,
        /// Evaluate with the independent numeric path instead of the generated code.
        #[arg(long)]
        numeric: bool,
    },
    /// Print a model's generated equations.
    Equations {
        model: String,
        /// LaTeX instead of text.
        #[arg(long)]
        latex: bool,
    },
}

/// A failure to report as one line with exit code 2.
struct Fail(String);

impl<E: std::fmt::Display> From<E> for Fail {
    fn from(e: E) -> Fail {
        Fail(e.to_string())
    }
}

fn unknown_model(name: &str) -> Fail {
    let near = registry::NAMES
        .iter()
        .map(|n| (strsim(name, n), *n))
        .min()
        .filter(|(d, _)| *d <= 3)
        .map(|(_, n)| format!("; did you mean `{n}`?"))
        .unwrap_or_default();
    Fail(format!(
        "unknown model `{name}`{near} (`gpme list` names the models; a path ending in .json loads a model file)"
    ))
}

/// Edit distance, for suggestions.
fn strsim(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            cur.push((prev[j] + usize::from(ca != *cb)).min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

fn load(model: &str, numeric: bool) -> Result<Box<dyn DynModel>, Fail> {
    if model.ends_with(".json") {
        let text =
            std::fs::read_to_string(model).map_err(|e| Fail(format!("cannot read model file `{model}`: {e}")))?;
        let m = NumericModel::from_json_str(&text).map_err(|e| Fail(format!("model file `{model}`: {e}")))?;
        return Ok(Box::new(m));
    }
    if numeric {
        let text = registry::data_json(model).ok_or_else(|| unknown_model(model))?;
        let m = NumericModel::from_json_str(text).map_err(|e| Fail(format!("data of `{model}`: {e}")))?;
        return Ok(Box::new(m));
    }
    registry::by_name(model).map(|(m, _)| m).ok_or_else(|| unknown_model(model))
}

fn read_states(path: &str, n: usize) -> Result<Vec<[Vec<f64>; 3]>, Fail> {
    let text = std::fs::read_to_string(path).map_err(|e| Fail(format!("cannot read states file `{path}`: {e}")))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Fail(format!("states file `{path}` is not valid JSON: {e}")))?;
    let Some(items) = v.as_array() else {
        return Err(Fail(format!("states file `{path}`: expected a JSON array of {{\"q\": [...], \"qd\": [...]}}")));
    };
    let mut out = Vec::new();
    for (k, s) in items.iter().enumerate() {
        let get = |key: &str, required: bool| -> Result<Vec<f64>, Fail> {
            match s.get(key) {
                None if !required => Ok(vec![0.0; n]),
                None => Err(Fail(format!("states file `{path}`: state {k} has no `{key}`"))),
                Some(x) => {
                    let arr = x
                        .as_array()
                        .ok_or_else(|| Fail(format!("states file `{path}`: state {k}: `{key}` is not an array")))?;
                    if arr.len() != n {
                        return Err(Fail(format!(
                            "states file `{path}`: state {k}: `{key}` has {} entries, the model has {n} coordinates",
                            arr.len()
                        )));
                    }
                    arr.iter().map(|e| e.as_f64().filter(|x| x.is_finite())).collect::<Option<Vec<f64>>>().ok_or_else(
                        || {
                            Fail(format!(
                                "states file `{path}`: state {k}: `{key}` has an entry that is not a finite number"
                            ))
                        },
                    )
                }
            }
        };
        out.push([get("q", true)?, get("qd", true)?, get("qdd", false)?]);
    }
    Ok(out)
}

/// Prints to stdout; a closed pipe (`gpme ... | head`) ends the output quietly.
fn emit(text: &str) -> Result<(), Fail> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(Fail(format!("cannot write output: {e}"))),
        _ => Ok(()),
    }
}

fn run(cli: Cli) -> Result<(), Fail> {
    match cli.command {
        Command::List => {
            let mut text = String::new();
            for name in registry::NAMES {
                let (_, info) = registry::by_name(name).expect("registered");
                let t = |f: &str| info.ops_of(f).map_or(0, |o| o.total());
                text += &format!(
                    "{name:<12} {} coordinates ({}), {} constraints, M+h+g+A+b in {} operations\n",
                    info.coordinates.len(),
                    info.coordinates.join(", "),
                    info.constraints.len(),
                    t("terms")
                );
            }
            emit(&text)?;
        }
        Command::Eval { model, states, numeric } => {
            let m = load(&model, numeric)?;
            let states = read_states(&states, m.dof())?;
            let out: Vec<_> = states.iter().map(|[q, qd, qdd]| m.evaluate(q, qd, qdd, 0.0)).collect();
            for e in &out {
                let finite = serde_json::to_value(e)?.to_string();
                if finite.contains("null") {
                    return Err(Fail("a term is not finite at one of the states (singular configuration?)".into()));
                }
            }
            emit(&(serde_json::to_string_pretty(&out)? + "\n"))?;
        }
        Command::Equations { model, latex } => {
            let (_, info) = registry::by_name(&model).ok_or_else(|| unknown_model(&model))?;
            emit(if latex { info.equations_latex } else { info.equations })?;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let msg = e.to_string();
            eprintln!("gpme: {}", msg.lines().next().unwrap_or("bad arguments").trim_start_matches("error: "));
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Fail(msg)) => {
            eprintln!("gpme: {msg}");
            ExitCode::from(2)
        }
    }
}
