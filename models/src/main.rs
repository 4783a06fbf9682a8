//! `gpme`: evaluate and inspect the reference dynamics of the model library.

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use gpme::runtime::eval::DynModel;
use gpme::runtime::numeric::NumericModel;
use gpme::runtime::Stabilization;
use gpme_models::limits::Limits;
use gpme_models::registry;
use gpme_models::tool::{self, FrictionChoice, Options};

#[derive(Parser, Debug)]
#[command(name = "gpme", version, about = "Reference dynamics of serial manipulators (GPME)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Friction {
    On,
    Off,
    Both,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Stabilize {
    None,
    Baumgarte,
    Projection,
}

/// What a study runs: shared by `simulate` and `check`.
#[derive(Args, Debug)]
struct StudyArgs {
    /// A compiled model's name, or a model file in the schema of models/data/*.json.
    model: String,
    /// Which cases to run (default: both when the model has friction data).
    #[arg(long, value_enum)]
    friction: Option<Friction>,
    /// End time in s (default: the data file's, 1 s for the paper).
    #[arg(long, allow_hyphen_values = true)]
    t_end: Option<f64>,
    /// Step in s (default: the data file's, 1e-4 s for the paper).
    #[arg(long, allow_hyphen_values = true)]
    h: Option<f64>,
    /// Set a model parameter, NAME=VALUE (repeatable).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    params: Vec<String>,
    #[arg(long, value_enum, default_value = "none")]
    stabilize: Stabilize,
    /// Coordinates whose vibration to analyse (repeatable; default psi3, else the last one).
    #[arg(long = "vibration", value_name = "COORDINATE")]
    vibration: Vec<String>,
    /// Start of the vibration window in s (default: end of the drive ramps, else half the run).
    #[arg(long)]
    vibration_from: Option<f64>,
    /// Slower oscillations are the task's motion, not vibration (Hz).
    #[arg(long = "vibration-min-freq", default_value_t = 10.0)]
    vibration_min_frequency: f64,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a task-trajectory study: CSV per case, SVG figures, report.json and a summary table.
    Simulate {
        #[command(flatten)]
        study: StudyArgs,
        /// Per-joint and per-point limits to report against (TOML).
        #[arg(long)]
        limits: Option<String>,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: String,
    },
    /// Run a study and exit 1 when a limit is exceeded (which, by how much, first when).
    Check {
        #[command(flatten)]
        study: StudyArgs,
        #[arg(long)]
        limits: String,
    },
    /// Median ns per evaluation of the generated and numeric terms, and the time of a full run.
    Bench {
        model: String,
        /// Print {"generated_terms_ns", "numeric_terms_ns", "ratio", "full_run_ms"}.
        #[arg(long)]
        json: bool,
    },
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
    Fail(tool::unknown_model(name))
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

/// A model file is evaluated numerically: its "equations" are its D-H table and inertia, the
/// data the numeric path composes at run time.
fn describe_numeric(m: &NumericModel, latex: bool) -> String {
    let mut s = format!(
        "{}: evaluated on the numeric path (no generated equations; declare it with gpme_model! for those)\nconvention {:?}, gravity [{}, {}, {}]\n",
        m.name, m.chain.convention, m.chain.gravity.x, m.chain.gravity.y, m.chain.gravity.z
    );
    if latex {
        s += "\\begin{tabular}{lrrrrr}\njoint & $\\theta$ & $d$ & $a$ & $\\alpha$ & $m$ \\\\\n";
    }
    for (j, (c, l)) in m.coordinates.iter().zip(&m.chain.joints).enumerate() {
        let (theta, d) = match l.kind {
            gpme::runtime::JointKind::Revolute => (c.clone(), format!("{}", l.d)),
            gpme::runtime::JointKind::Prismatic => (format!("{}", l.theta), c.clone()),
        };
        if latex {
            s += &format!("{} & {theta} & {d} & {} & {:.6} & {} \\\\\n", j + 1, l.a, l.alpha, l.mass);
        } else {
            s += &format!(
                "joint {} {:?}: theta {theta}, d {d}, a {}, alpha {:.6} rad; mass {}, com [{}, {}, {}]\n",
                j + 1,
                l.kind,
                l.a,
                l.alpha,
                l.mass,
                l.com.x,
                l.com.y,
                l.com.z
            );
        }
    }
    if latex {
        s += "\\end{tabular}\n";
    }
    for c in &m.constraints {
        s += &format!("constraint {}\n", c.name);
    }
    s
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

fn options(a: StudyArgs, limits: Option<&str>) -> Result<Options, Fail> {
    let mut o = Options::new(&a.model);
    o.friction = a.friction.map(|f| match f {
        Friction::On => FrictionChoice::On,
        Friction::Off => FrictionChoice::Off,
        Friction::Both => FrictionChoice::Both,
    });
    (o.t_end, o.h, o.vibration, o.vibration_from) = (a.t_end, a.h, a.vibration, a.vibration_from);
    o.vibration_min_frequency = a.vibration_min_frequency;
    o.stabilization = match a.stabilize {
        Stabilize::None => Stabilization::None,
        Stabilize::Baumgarte => Stabilization::Baumgarte { alpha: 20.0, beta: 20.0 },
        Stabilize::Projection => Stabilization::Projection,
    };
    for p in &a.params {
        let Some((name, value)) = p.split_once('=') else {
            return Err(Fail(format!("--param `{p}`: write NAME=VALUE, e.g. --param b=0.25")));
        };
        let v: f64 = value.trim().parse().map_err(|_| Fail(format!("--param {name}: `{value}` is not a number")))?;
        o.params.push((name.trim().to_string(), v));
    }
    if let Some(path) = limits {
        let text = std::fs::read_to_string(path).map_err(|e| Fail(format!("cannot read limits file `{path}`: {e}")))?;
        let (coords, points) = model_names(&a.model)?;
        let l = Limits::parse(&text, &coords, &points)
            .map_err(|e| Fail(format!("limits file `{path}`: {}", e.trim().replace('\n', " "))))?;
        o.limits = Some(l);
    }
    o.progress = tool::stderr_is_terminal();
    Ok(o)
}

/// Coordinate and point names of a model, for checking a limits file before the run.
fn model_names(model: &str) -> Result<(Vec<String>, Vec<String>), Fail> {
    if model.ends_with(".json") {
        let text =
            std::fs::read_to_string(model).map_err(|e| Fail(format!("cannot read model file `{model}`: {e}")))?;
        let m = NumericModel::from_json_str(&text).map_err(|e| Fail(format!("model file `{model}`: {e}")))?;
        return Ok((m.coordinates.clone(), m.points.iter().map(|p| p.name.clone()).collect()));
    }
    let (_, info) = registry::by_name(model).ok_or_else(|| Fail(tool::unknown_model(model)))?;
    Ok((
        info.coordinates.iter().map(|c| c.to_string()).collect(),
        info.points.iter().map(|p| p.name.to_string()).collect(),
    ))
}

fn run(cli: Cli) -> Result<(), Fail> {
    match cli.command {
        Command::Simulate { study, limits, out } => {
            let opts = options(study, limits.as_deref())?;
            let start = std::time::Instant::now();
            let s = tool::simulate(&opts).map_err(|e| Fail(e.0))?;
            let files = s.write(std::path::Path::new(&out)).map_err(|e| Fail(e.0))?;
            let mut text = s.summary_table();
            text += &format!("\nwrote {} files to {} in {:.2} s\n", files.len(), out, start.elapsed().as_secs_f64());
            emit(&text)?;
        }
        Command::Check { study, limits } => {
            let opts = options(study, Some(&limits))?;
            let s = tool::simulate(&opts).map_err(|e| Fail(e.0))?;
            let mut text = String::new();
            let mut exceeded = false;
            for c in &s.cases {
                for v in &c.violations {
                    exceeded = true;
                    text += &format!(
                        "{}: {} exceeds {} by {:.6} (peak {:.6}), first at t = {:.4} s\n",
                        c.label, v.what, v.limit, v.excess, v.peak, v.first_at
                    );
                }
                if let Some(why) = &c.trajectory.stopped {
                    exceeded = true;
                    text += &format!("{}: the run stopped early: {why}\n", c.label);
                }
            }
            if !exceeded {
                text += &format!("{}: every limit holds ({} case(s))\n", s.model, s.cases.len());
            }
            emit(&text)?;
            if exceeded {
                return Err(Fail(String::new()));
            }
        }
        Command::Bench { model, json } => {
            let b = gpme_models::bench::run(&model).map_err(|e| Fail(e.0))?;
            let text = if json {
                serde_json::to_string(&serde_json::json!({
                    "generated_terms_ns": b.generated_terms_ns,
                    "numeric_terms_ns": b.numeric_terms_ns,
                    "ratio": b.ratio,
                    "full_run_ms": b.full_run_ms,
                }))? + "\n"
            } else {
                match (b.generated_terms_ns, b.ratio) {
                    (Some(g), Some(r)) => format!(
                        "{model}: M, h, g, A, b in {g:.1} ns generated, {:.1} ns numeric ({r:.1}x); full run {:.2} ms (medians)\n",
                        b.numeric_terms_ns, b.full_run_ms
                    ),
                    _ => format!(
                        "{model}: M, h, g, A, b in {:.1} ns on the numeric path (a model file has no generated code); full run {:.2} ms (medians)\n",
                        b.numeric_terms_ns, b.full_run_ms
                    ),
                }
            };
            emit(&text)?;
        }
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
        Command::Equations { model, latex } if model.ends_with(".json") => {
            let text =
                std::fs::read_to_string(&model).map_err(|e| Fail(format!("cannot read model file `{model}`: {e}")))?;
            let m = NumericModel::from_json_str(&text).map_err(|e| Fail(format!("model file `{model}`: {e}")))?;
            emit(&describe_numeric(&m, latex))?;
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
        // `check` found an exceeded limit: already said on stdout.
        Err(Fail(msg)) if msg.is_empty() => ExitCode::from(1),
        Err(Fail(msg)) => {
            eprintln!("gpme: {msg}");
            ExitCode::from(2)
        }
    }
}
