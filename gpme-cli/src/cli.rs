//! The command line: clap's description of every command, and the one place that turns a
//! failure into one line on stderr and exit code 2.

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use gpme::runtime::Stabilization;

use crate::commands::{bench, equations, eval, fastest, list, patterns, simulate, sweep, track};
use crate::limits::Limits;
use crate::model_file::{FrictionChoice, BAUMGARTE};
use crate::select;
use crate::ToolError;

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
    /// Which cases to run (default: the data file's `integration.cases`, else both when the
    /// model has friction data).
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
    /// The time law of a timed model's patterns (`gpme patterns` lists the kinds); keeps the
    /// law's duration, which `--param T=S` sets.
    #[arg(long, value_name = "KIND")]
    time_law: Option<String>,
    /// Default: the data file's `integration.stabilisation`, else none.
    #[arg(long, value_enum)]
    stabilize: Option<Stabilize>,
    /// Coordinates whose vibration to analyse (repeatable; default psi3, else the last one).
    #[arg(long = "vibration", value_name = "COORDINATE")]
    vibration: Vec<String>,
    /// Start of the vibration window in s (default: end of the drive ramps, else half the run).
    #[arg(long)]
    vibration_from: Option<f64>,
    /// Slower oscillations are the task's motion, not vibration (Hz).
    #[arg(long = "vibration-min-freq", default_value_t = 10.0)]
    vibration_min_frequency: f64,
    /// LuGre's mu_s and mu_k as the data file prints them, or swapped. Table 1 of the paper
    /// prints mu_s = 0.1 < mu_k = 0.2 (an inverted Stribeck curve); `swapped` runs the usual one.
    #[arg(long, value_enum, default_value = "printed")]
    lugre_mu: LugreMu,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum LugreMu {
    Printed,
    Swapped,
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
    /// The shortest duration T of a timed model's law at which every limit holds: a scan, then
    /// bisection, then one verifying run; exit 1 when no T in the range is feasible.
    Fastest {
        #[command(flatten)]
        study: StudyArgs,
        #[arg(long)]
        limits: String,
        /// LO,HI in s (default: the model's T, or --param T, / 8 to 4x it).
        #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
        range: Option<String>,
        /// Bisection tolerance in s.
        #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
        tolerance: f64,
    },
    /// Run every case of a sweep spec (a grid of run-time parameters) in parallel: results.csv,
    /// summary.json and figures; `gpme sweep merge` joins the outputs of shards.
    #[command(args_conflicts_with_subcommands = true)]
    Sweep {
        #[command(subcommand)]
        merge: Option<SweepCommand>,
        /// The spec (TOML; docs/sweeps.md).
        spec: Option<String>,
        /// Output folder.
        #[arg(long, default_value = "sweep")]
        out: String,
        /// Threads (default: every core).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only the cases with id mod N = K (a job array's task K of N).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Keep each case's CSV in OUT/runs/.
        #[arg(long)]
        save_runs: bool,
    },
    /// Track the model's reference run with a controller on the nominal model, against a plant
    /// that differs from it: CSV, a figure of the tip's path and error, a report.
    Track {
        /// A compiled model's name, or a model file.
        model: String,
        /// open_loop, ff_pd, computed_torque or slotine_li.
        #[arg(long)]
        controller: String,
        /// How the plant differs: payload=KG, mass_scale=F, friction=1, flexible_drive=1 (repeatable).
        #[arg(long = "plant-param", value_name = "NAME=VALUE")]
        plant: Vec<String>,
        /// Controller rate (Hz), sample and hold; 0: evaluated at every stage of the plant's
        /// integration (continuous).
        #[arg(long, default_value_t = 1000.0, allow_hyphen_values = true)]
        rate: f64,
        /// Standard deviation of the noise on measured q (rad or m); on qd, 100 times it per s.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        noise: f64,
        /// Closed-loop natural frequency of every joint (Hz).
        #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
        hz: f64,
        /// Closed-loop damping ratio of every joint.
        #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
        zeta: f64,
        /// Torque limits to report saturation against (a limits file).
        #[arg(long)]
        limits: Option<String>,
        #[arg(long, default_value = "track")]
        out: String,
    },
    /// Median ns per evaluation of the generated and numeric terms, and the time of a full run.
    Bench {
        model: String,
        /// Print {"generated_terms_ns", "numeric_terms_ns", "ratio", "full_run_ms", "sweep_cases_per_s", ...}.
        #[arg(long)]
        json: bool,
        /// Cases of the sweep whose throughput is measured (0: none).
        #[arg(long, default_value_t = 200)]
        sweep_cases: usize,
    },
    /// Name the compiled models, with their task patterns and time laws.
    List,
    /// The task patterns, their fields and modes, the orientation constraint and the time laws.
    Patterns,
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

#[derive(Subcommand, Debug)]
enum SweepCommand {
    /// Join the outputs of a spec's shards into one result, as the unsharded run writes it.
    Merge {
        /// The shards' output folders.
        #[arg(required = true)]
        dirs: Vec<String>,
        #[arg(long)]
        out: String,
    },
}

/// A failure to report as one line with exit code 2, or (empty) an exceeded limit: exit 1.
struct Fail(String);

impl From<ToolError> for Fail {
    fn from(e: ToolError) -> Fail {
        Fail(e.0)
    }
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

fn options(a: StudyArgs, limits: Option<&str>) -> Result<simulate::Options, Fail> {
    let mut o = simulate::Options::new(&a.model);
    o.friction = a.friction.map(|f| match f {
        Friction::On => FrictionChoice::On,
        Friction::Off => FrictionChoice::Off,
        Friction::Both => FrictionChoice::Both,
    });
    (o.t_end, o.h, o.vibration, o.vibration_from) = (a.t_end, a.h, a.vibration, a.vibration_from);
    o.vibration_min_frequency = a.vibration_min_frequency;
    o.time_law = a.time_law;
    o.stabilization = a.stabilize.map(|s| match s {
        Stabilize::None => Stabilization::None,
        Stabilize::Baumgarte => BAUMGARTE,
        Stabilize::Projection => Stabilization::Projection,
    });
    for p in &a.params {
        let Some((name, value)) = p.split_once('=') else {
            return Err(Fail(format!("--param `{p}`: write NAME=VALUE, e.g. --param b=0.25")));
        };
        let v: f64 = value.trim().parse().map_err(|_| Fail(format!("--param {name}: `{value}` is not a number")))?;
        o.params.push((name.trim().to_string(), v));
    }
    if let Some(path) = limits {
        let text = std::fs::read_to_string(path).map_err(|e| Fail(format!("cannot read limits file `{path}`: {e}")))?;
        let (coords, points) = select::names(&a.model)?;
        let l = Limits::parse(&text, &coords, &points)
            .map_err(|e| Fail(format!("limits file `{path}`: {}", e.trim().replace('\n', " "))))?;
        o.limits = Some(l);
    }
    o.swap_mu = matches!(a.lugre_mu, LugreMu::Swapped);
    o.progress = simulate::stderr_is_terminal();
    Ok(o)
}

fn run(cli: Cli) -> Result<(), Fail> {
    match cli.command {
        Command::Simulate { study, limits, out } => {
            let opts = options(study, limits.as_deref())?;
            let start = std::time::Instant::now();
            let s = simulate::simulate(&opts)?;
            let files = s.write(std::path::Path::new(&out))?;
            let mut text = s.summary_table();
            text += &format!("\nwrote {} files to {} in {:.2} s\n", files.len(), out, start.elapsed().as_secs_f64());
            emit(&text)?;
        }
        Command::Check { study, limits } => {
            let opts = options(study, Some(&limits))?;
            let s = simulate::simulate(&opts)?;
            let (text, exceeded) = simulate::check_report(&s);
            emit(&text)?;
            if exceeded {
                return Err(Fail(String::new()));
            }
        }
        Command::Fastest { study, limits, range, tolerance } => {
            let opts = options(study, Some(&limits))?;
            let range = range.as_deref().map(fastest::parse_range).transpose()?;
            let a = fastest::fastest(&opts, &fastest::Search { range, tolerance })?;
            let (text, found) = fastest::report(&a);
            emit(&text)?;
            if !found {
                return Err(Fail(String::new()));
            }
        }
        Command::Sweep { merge: Some(SweepCommand::Merge { dirs, out }), .. } => {
            let (r, files) = sweep::merge_dirs(&dirs, &out)?;
            emit(&sweep::report(&r, &out, files.len()))?;
        }
        Command::Sweep { merge: None, spec, out, jobs, shard, save_runs } => {
            let Some(spec) = spec else {
                return Err(Fail(
                    "sweep: name a spec, e.g. gpme sweep examples/sweeps/paper_4link_ellipse.toml".into(),
                ));
            };
            let shard = shard.as_deref().map(crate::sweep::spec::parse_shard).transpose()?;
            let args = sweep::SweepArgs { spec, out: out.clone(), jobs, shard, save_runs, progress: true };
            let (r, files) = sweep::sweep(&args)?;
            emit(&sweep::report(&r, &out, files.len()))?;
        }
        Command::Track { model, controller, plant, rate, noise, hz, zeta, limits, out } => {
            let mut o = track::TrackOptions::new(&model, &controller);
            (o.rate, o.noise, o.hz, o.zeta) = (rate, noise, hz, zeta);
            for p in &plant {
                let Some((name, value)) = p.split_once('=') else {
                    return Err(Fail(format!("--plant-param `{p}`: write NAME=VALUE, e.g. --plant-param payload=2")));
                };
                let v: f64 = value
                    .trim()
                    .parse()
                    .map_err(|_| Fail(format!("--plant-param {name}: `{value}` is not a number")))?;
                o.plant.push((name.trim().to_string(), v));
            }
            if let Some(path) = &limits {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| Fail(format!("cannot read limits file `{path}`: {e}")))?;
                let (coords, points) = select::names(&model)?;
                o.limits = Some(
                    Limits::parse(&text, &coords, &points)
                        .map_err(|e| Fail(format!("limits file `{path}`: {}", e.trim().replace('\n', " "))))?,
                );
            }
            let start = std::time::Instant::now();
            let t = track::track(&o)?;
            let files = t.write(std::path::Path::new(&out))?;
            let mut text = t.summary();
            text += &format!("\nwrote {} files to {} in {:.2} s\n", files.len(), out, start.elapsed().as_secs_f64());
            emit(&text)?;
        }
        Command::Bench { model, json, sweep_cases } => {
            let b = bench::run(&model, sweep_cases)?;
            emit(&bench::text(&model, &b, json))?;
        }
        Command::List => emit(&list::text())?,
        Command::Patterns => emit(&patterns::text())?,
        Command::Eval { model, states, numeric } => emit(&eval::run(&model, &states, numeric)?)?,
        Command::Equations { model, latex } => emit(&equations::text(&model, latex)?)?,
    }
    Ok(())
}

/// The whole tool: parse the arguments, run the command, map the outcome to an exit code.
pub fn main() -> ExitCode {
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
