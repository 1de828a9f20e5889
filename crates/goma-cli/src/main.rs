//! `goma`: batch experiments, reports and tools for the GOMA domains.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use goma_envs::domain::{self, BenchPlan, Domain, Planned, Scenarios};
use goma_envs::experiment::eval::{self, Batch, BatchError, Control, EpisodeRecord};
use goma_envs::experiment::grid::{Condition, GridPlan};
use goma_envs::experiment::results::{self, Mode, ResultsDir};
use goma_envs::experiment::settings::{self, Settings};
use goma_envs::experiment::table;
use goma_envs::household::load_episode;
use goma_envs::household::script::{load_script, run_script};

/// Print a line on stdout. A reader that closed it (`goma eval | head`) is no error: the run
/// goes on (its files are still written) and only the printing stops.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::print_line(format_args!($($arg)*))
    };
}

mod config;
mod stop;
mod study;
mod sweep;

use config::{count, default_help};
use indicatif::{ProgressBar, ProgressStyle};
use stop::{Interrupted, Signals};

#[derive(Parser)]
#[command(name = "goma", version, about = "Goal-Oriented Mental Alignment: experiments, benchmarks and tools")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run methods on scenarios and report success, steps, speedup, cost and utterances.
    Eval(EvalArgs),
    /// Run the same methods under several conditions (default: the paper-condition grid) and
    /// print, per condition, each method's cost, utterances, share of each reference's bound
    /// and its cost against no-comm.
    Grid(GridArgs),
    /// Benchmark GOMA decisions: household, one decision on fixed mid-episode states;
    /// overcooked, the simulated human's and GOMA's decision time per step of GOMA episodes.
    Bench(BenchArgs),
    /// Household tools: run VirtualHome scripts, export the built-in scenarios.
    Household {
        #[command(subcommand)]
        command: HouseholdCommand,
    },
    /// Overcooked tools: run one episode with its step log.
    Overcooked {
        #[command(subcommand)]
        command: OvercookedCommand,
    },
    /// Draw the paper's Fig. 3 (speedup, cost, coldness per method, goma's paired tests marked)
    /// from a `goma eval --out` folder, or one cost panel per condition from a `goma grid --out` one.
    Plot {
        /// The results folder (summary.json, or grid.json).
        dir: PathBuf,
        /// The picture, .svg or .png (default: DIR/fig3.svg; DIR/grid.svg for a grid).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Draw one episode, of one method or of several side by side: a household floor plan
    /// (--episode or --scenario; SVG or PNG: rooms, both agents' paths, the messages) or an
    /// Overcooked kitchen (--recipe or --level; an animated GIF of every step or a PNG of its end).
    Render(RenderArgs),
    /// The human study: serve the participants' and the researcher's pages (127.0.0.1 by
    /// default), keeping every step, message and rating in a SQLite file. See docs/study.md.
    Serve(study::ServeArgs),
    /// Run a grid of experiments (conditions x settings x seeds x scenario folders), resumably,
    /// on this machine or on Ray: the Python package's `goma.sweep` (`python -m goma sweep`).
    Sweep(sweep::SweepArgs),
    /// Human study tools: export a study's database in the formats of `goma eval`.
    Study {
        #[command(subcommand)]
        command: study::StudyCommand,
    },
}

/// Arguments of `goma render`.
#[derive(clap::Args)]
struct RenderArgs {
    /// Where to write: household FILE.svg or FILE.png; Overcooked FILE.gif (every step) or
    /// FILE.png (the last frame).
    #[arg(long)]
    out: PathBuf,
    /// Household: a WAH episode file.
    #[arg(long, conflicts_with_all = ["level", "recipe", "dawdle"])]
    episode: Option<PathBuf>,
    /// Household: the built-in scenario, by index (0-24) or name (as `goma.builtin_scenarios`
    /// lists them), when no --episode is given.
    #[arg(long, conflicts_with_all = ["episode", "level", "recipe", "dawdle"])]
    scenario: Option<String>,
    /// Comma-separated methods drawn side by side on the same scenario, run and seed (instead
    /// of --method), e.g. no-comm,goma.
    #[arg(long, value_delimiter = ',', conflicts_with = "method")]
    methods: Option<Vec<String>>,
    #[command(flatten)]
    kitchen: KitchenEpisodeArgs,
}

/// Which episode `run` plays, and with what.
#[derive(clap::Args)]
struct EpisodeArgs {
    /// Method.
    #[arg(long, default_value = "no-comm")]
    method: String,
    /// Run index (0 to 99999).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = count("--run", settings::run_index))]
    run: u32,
    /// Base seed (0 to 2^64 - 1).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = count("--seed", settings::seed))]
    seed: u64,
    #[command(flatten)]
    goma: GomaArgs,
}

/// Print a step log, one JSON object a line, then the episode's record.
fn print_episode(log: &[String], record: &EpisodeRecord) -> Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for step in log {
        writeln!(out, "{step}")?;
    }
    writeln!(out, "{}", serde_json::to_string(record)?)?;
    Ok(())
}

#[derive(Subcommand)]
enum OvercookedCommand {
    /// Run one episode and print its step log (one JSON object a step) and its record.
    Run(KitchenEpisodeArgs),
}

/// Which Overcooked episode `goma overcooked run` and `goma render` play, and with what.
#[derive(clap::Args)]
struct KitchenEpisodeArgs {
    /// A level file (default: the built-in recipe given by --recipe).
    #[arg(long)]
    level: Option<PathBuf>,
    /// Built-in recipe when no --level is given (burger, pasta, ramen, steak_fries).
    #[arg(long, default_value = "burger")]
    recipe: String,
    #[arg(long, help = default_help("dawdle", "Probability per step that the simulated human dawdles"))]
    dawdle: Option<f64>,
    #[command(flatten)]
    play: EpisodeArgs,
}

#[derive(clap::Args)]
struct EvalArgs {
    /// Domain to evaluate: household or overcooked (every domain when omitted).
    domain: Option<String>,
    /// Comma-separated methods (household: single,no-comm,goal-agnostic,coela,goma; overcooked:
    /// single,no-comm,heur-comm,goma; both also take `goma-value` and the reference `oracle`,
    /// overcooked the references `stage-oracle`, `stage-teller` and `joint-optimal`; those are not
    /// run by default).
    #[arg(long, value_delimiter = ',')]
    methods: Option<Vec<String>>,
    #[command(flatten)]
    batch: BatchArgs,
    #[arg(long, help = default_help("dawdle", "Overcooked: probability per step that the simulated human dawdles"))]
    dawdle: Option<f64>,
    #[arg(long, help = default_help("ask_every", "Overcooked: heur-comm asks the human's progress every this many steps"))]
    ask_every: Option<u32>,
    /// Write episodes.jsonl (each episode as it finishes) and summary.json here (a folder that
    /// is missing or empty, unless --force or --resume).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write into --out even when it holds files (its run is started afresh).
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// Continue the stopped or killed run in --out: its finished episodes are kept, the rest
    /// run (the same flags as the run it holds).
    #[arg(long, requires = "out")]
    resume: bool,
    /// A TOML file of flags by name (`runs = 3`, `methods = ["no-comm", "goma"]`); flags given on
    /// the command line override it.
    #[arg(long)]
    config: Option<PathBuf>,
    #[command(flatten)]
    goma: GomaArgs,
}

/// GOMA's settings (the defaults shown are the library's, read from it).
#[derive(clap::Args, Clone)]
struct GomaArgs {
    #[arg(long, allow_negative_numbers = true, value_parser = count("--particles", settings::particles),
          help = default_help("particles", "Particles L of the human's belief (1 to 10000)"))]
    particles: Option<usize>,
    #[arg(long, help = default_help("beta", "Boltzmann rationality β of policies (per step of cost)"))]
    beta: Option<f64>,
    #[arg(long, help = default_help("epsilon", "ε smoothing of policies before KL"))]
    epsilon: Option<f64>,
    #[arg(long, help = default_help("h_max", "Entropy threshold H_max of knowledge (nats)"))]
    h_max: Option<f64>,
    #[arg(long, help = default_help("comm_cost", "Communication cost C subtracted from utterance rewards"))]
    comm_cost: Option<f64>,
    #[arg(long, help = default_help("human_knows", "Household: probability the human knows an object's location at the start"))]
    human_knows: Option<f64>,
    #[arg(long, help = default_help("assistant_knows", "Household: probability the assistant knows an object's location at the start"))]
    assistant_knows: Option<f64>,
    #[arg(long, help = default_help("known_goal", "Household: tell the assistant the human's whole goal (the paper's condition 1) instead of inferring it"))]
    known_goal: bool,
    #[arg(long, help = default_help("knowledge", "Household: who knows which objects' locations at the start: random (each object independently, the authors' code) or complementary (each agent knows the other's part of the goal, the paper's Fig. 5)"))]
    knowledge: Option<goma_envs::household::agents::Knowledge>,
    #[arg(long, help = default_help("planner", "Overcooked: how agents time hot items: eager (against the other room's stages they know; the paper's) or prior (against a prior model of the other room)"))]
    planner: Option<goma_envs::overcooked::agents::Planner>,
    #[arg(long, help = default_help("playouts", "goma-value: play-outs per candidate in each of its two sets (selection, estimation)"))]
    playouts: Option<usize>,
    #[arg(long, help = default_help("horizon", "goma-value: most steps a play-out runs"))]
    horizon: Option<u32>,
    #[arg(long, help = default_help("candidates", "goma-value: most candidate utterances played out per decision"))]
    candidates: Option<usize>,
    #[arg(long, help = default_help("confidence", "goma-value: one-sided confidence of the lower bound a saving must clear to be said"))]
    confidence: Option<f64>,
}

impl GomaArgs {
    /// The flags as library settings (`dawdle` and `ask_every` come from the command).
    fn settings(&self, dawdle: Option<f64>, ask_every: Option<u32>) -> Settings {
        Settings {
            particles: self.particles,
            beta: self.beta,
            epsilon: self.epsilon,
            h_max: self.h_max,
            comm_cost: self.comm_cost,
            human_knows: self.human_knows,
            assistant_knows: self.assistant_knows,
            known_goal: self.known_goal,
            knowledge: self.knowledge,
            planner: self.planner,
            dawdle,
            ask_every,
            playouts: self.playouts,
            horizon: self.horizon,
            candidates: self.candidates,
            confidence: self.confidence,
        }
    }
}

/// What every batch of episodes takes: runs, scenario files, seed, threads.
#[derive(clap::Args)]
struct BatchArgs {
    /// Runs per scenario, 1 to 100000 (household 3, overcooked 10 seeds).
    #[arg(long, allow_negative_numbers = true, value_parser = count("--runs", settings::runs))]
    runs: Option<u32>,
    /// The same as --runs (Overcooked's seeds).
    #[arg(long, conflicts_with = "runs", allow_negative_numbers = true, value_parser = count("--seeds", settings::runs))]
    seeds: Option<u32>,
    /// Household: a WAH episode file or a folder of them (default: the 25 built-in scenarios).
    #[arg(long)]
    episodes: Option<PathBuf>,
    /// Overcooked: a level file or a folder of them (default: the 4 built-in recipes).
    #[arg(long)]
    levels: Option<PathBuf>,
    /// Base seed (0 to 2^64 - 1).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = count("--seed", settings::seed))]
    seed: u64,
    /// Worker threads, 1 to 4 per core (default: all cores).
    #[arg(long, allow_negative_numbers = true, value_parser = count("--jobs", settings::jobs))]
    jobs: Option<usize>,
}

impl BatchArgs {
    /// The scenario file or folder given for domain `d` (by the flag it names), if any.
    fn source(&self, domain: &str) -> Option<&Path> {
        let flag = domain::find(domain).ok()?.about().scenario_flag;
        match flag {
            "episodes" => self.episodes.as_deref(),
            "levels" => self.levels.as_deref(),
            _ => None,
        }
    }

    /// A worker pool of `--jobs` threads (all cores without it).
    fn pool(&self) -> Result<rayon::ThreadPool> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(self.jobs.unwrap_or(0))
            .build()
            .context("cannot start worker threads")
    }
}

#[derive(clap::Args)]
struct GridArgs {
    /// A condition, `DOMAIN[:NAME=VALUE,...]` with setting names as in Python (e.g.
    /// `household:human_knows=0.5,assistant_knows=1`, `overcooked:planner=prior`); repeat the flag
    /// for more. Default: household random at human_knows 0, 0.15, 0.5 x assistant_knows 0.5,
    /// 0.85, 1; household complementary; overcooked eager and prior.
    #[arg(long = "condition")]
    conditions: Vec<String>,
    /// Comma-separated methods for every condition (default: no-comm, goma, goma-value and the
    /// domain's references).
    #[arg(long, value_delimiter = ',')]
    methods: Option<Vec<String>>,
    #[command(flatten)]
    batch: BatchArgs,
    /// Print the table as Markdown.
    #[arg(long)]
    markdown: bool,
    /// Write `grid.json` and each condition's `episodes.jsonl` and `summary.json` under this
    /// folder (one that is missing or empty, unless --force).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write into --out even when it holds files (those of the same names are overwritten).
    #[arg(long)]
    force: bool,
    /// A TOML file of flags by name (`runs = 3`, `condition = ["overcooked:planner=prior"]`);
    /// flags given on the command line override it.
    #[arg(long)]
    config: Option<PathBuf>,
}

#[derive(clap::Args)]
struct BenchArgs {
    /// Domain to benchmark: household or overcooked.
    domain: String,
    /// Comma-separated particle counts (each 1 to 10000).
    #[arg(long, value_delimiter = ',', default_value = "10,50,200", value_parser = count("--particles", settings::particles))]
    particles: Vec<usize>,
    /// Comma-separated thread counts (each 1 to 4 per core).
    #[arg(long, value_delimiter = ',', default_value = "1,2", value_parser = count("--threads", settings::jobs))]
    threads: Vec<usize>,
    /// Repetitions of each decision.
    #[arg(long, default_value_t = 5)]
    reps: usize,
    /// Whose decisions: goma (KL-scored) or goma-value (its play-outs).
    #[arg(long, default_value = "goma", value_parser = ["goma", "goma-value"])]
    method: String,
    /// Overcooked: the levels of this file or folder (gym-cooking's format) instead of the
    /// built-in recipes.
    #[arg(long, value_name = "FILE_OR_DIR")]
    levels: Option<std::path::PathBuf>,
    /// Print JSON records instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum HouseholdCommand {
    /// Run a VirtualHome script (one `[verb] <class> (id)` a line) as character 1 and print one
    /// JSON record per line: action, success, error, char1_out_edges, obj_out_edges, states.
    Script {
        /// The WAH episode whose initial graph to use.
        #[arg(long)]
        episode: PathBuf,
        /// The script file.
        #[arg(long)]
        script: PathBuf,
    },
    /// Run one episode and print its step log (one JSON object a step) and its record.
    Run {
        /// A WAH episode file (default: the built-in scenario given by --scenario).
        #[arg(long)]
        episode: Option<PathBuf>,
        /// The built-in scenario, by index (0-24) or name (as `goma.builtin_scenarios` lists
        /// them), when no --episode is given.
        #[arg(long, default_value = "0")]
        scenario: String,
        #[command(flatten)]
        play: Box<EpisodeArgs>,
    },
    /// Write the built-in scenarios as WAH episode files into a folder.
    Export {
        /// Destination folder.
        #[arg(long)]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    let matches = Cli::command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    let sub = |name: &str| matches.subcommand_matches(name).cloned().unwrap_or_default();
    let result = match cli.command {
        Command::Eval(mut args) => config::apply_eval(&sub("eval"), &mut args).and_then(|()| eval(&args)),
        Command::Household { command } => household(command),
        Command::Overcooked { command } => overcooked(command),
        Command::Grid(mut args) => config::apply_grid(&sub("grid"), &mut args).and_then(|()| grid(&args)),
        Command::Bench(args) => bench(&args),
        Command::Plot { dir, out } => goma_envs::picture::fig3::plot_dir(&dir, out.as_deref())
            .map(|p| out!("{}", p.display()))
            .map_err(Into::into),
        Command::Render(args) => render(&args),
        Command::Serve(args) => study::serve(&args),
        Command::Study { command } => study::export(&command).map(|dir| out!("{}", dir.display())),
        Command::Sweep(args) => sweep::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if closed_stdout(&e) => ExitCode::SUCCESS,
        Err(e) if e.downcast_ref::<sweep::Exited>().is_some() => {
            ExitCode::from(e.downcast_ref::<sweep::Exited>().map_or(1, |x| x.0))
        }
        Err(e) => match e.downcast_ref::<Interrupted>() {
            Some(stopped) => {
                eprintln!("{stopped}");
                ExitCode::from(stopped.code)
            }
            None => {
                eprintln!("error: {e:#}");
                ExitCode::from(2)
            }
        },
    }
}

/// The body of `out!`.
fn print_line(line: std::fmt::Arguments<'_>) {
    if let Err(e) = writeln!(std::io::stdout(), "{line}") {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("warning: cannot print: {e}");
        }
    }
}

/// Whether `e` is stdout closed by its reader (`goma ... | head`): not an error of ours.
fn closed_stdout(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe))
}

#[allow(clippy::single_match_else)]
fn household(cmd: HouseholdCommand) -> Result<()> {
    match cmd {
        HouseholdCommand::Script { episode, script } => {
            let ep = load_episode(&episode)?;
            let lines = load_script(&script)?;
            let mut graph = ep.graph.clone();
            let stdout = std::io::stdout();
            let mut out = stdout.lock();
            for rec in run_script(&mut graph, &lines) {
                writeln!(out, "{}", serde_json::to_string(&rec)?)?;
            }
            Ok(())
        }
        HouseholdCommand::Run { episode, scenario, play } => {
            only_for("household", &play.goma.settings(None, None))?;
            let (scenarios, index) = household_scenario(episode.as_deref(), &scenario)?;
            play_episode(scenarios.as_ref(), index, &play, None)
        }
        HouseholdCommand::Export { out } => {
            fs::create_dir_all(&out).with_context(|| format!("{}: cannot create", out.display()))?;
            for (name, value) in goma_envs::household::builtin::builtin_episode_json()? {
                let path = out.join(format!("{name}.json"));
                fs::write(&path, serde_json::to_string(&value)?)
                    .with_context(|| format!("{}: cannot write", path.display()))?;
            }
            Ok(())
        }
    }
}

fn overcooked(cmd: OvercookedCommand) -> Result<()> {
    let OvercookedCommand::Run(args) = cmd;
    only_for("overcooked", &args.play.goma.settings(args.dawdle, None))?;
    play_episode(args.scenarios()?.as_ref(), 0, &args.play, args.dawdle)
}

impl KitchenEpisodeArgs {
    /// The level `--level` or `--recipe` names, as the one scenario of the Overcooked domain.
    fn scenarios(&self) -> Result<Box<dyn Scenarios>> {
        let d = domain::find("overcooked")?;
        Ok(match &self.level {
            Some(p) => d.scenarios(Some(p), None)?,
            None => d.scenarios(None, Some(&self.recipe)).context("--recipe")?,
        })
    }
}

/// `goma render`: play the episode `goma household run` or `goma overcooked run` plays, with
/// each method asked for, and draw it into `--out`.
fn render(args: &RenderArgs) -> Result<()> {
    let play = &args.kitchen.play;
    let methods = args.methods.clone().unwrap_or_else(|| vec![play.method.clone()]);
    let settings = play.goma.settings(args.kitchen.dawdle, None);
    let household = args.episode.is_some() || args.scenario.is_some();
    only_for(if household { "household" } else { "overcooked" }, &settings)?;
    let (scenarios, index) = if household {
        household_scenario(args.episode.as_deref(), args.scenario.as_deref().unwrap_or("0"))?
    } else {
        (args.kitchen.scenarios()?, 0)
    };
    let drawn = scenarios.render_episode(index, &methods, play.run, play.seed, &settings, &args.out)?;
    let steps: Vec<String> =
        drawn.records.iter().map(|r| format!("{} {} steps, {} utterances", r.method, r.steps, r.utterances)).collect();
    eprintln!("{}: {} frame(s); {}", drawn.path.display(), drawn.frames, steps.join("; "));
    Ok(())
}

/// The household scenarios of `--episode` (its first) or the built-in `--scenario` (an index or
/// a name), and its index.
fn household_scenario(episode: Option<&Path>, scenario: &str) -> Result<(Box<dyn Scenarios>, usize)> {
    let scenarios = domain::find("household")?.scenarios(episode, None)?;
    if episode.is_some() {
        return Ok((scenarios, 0));
    }
    let names = scenarios.names();
    let index = match scenario.parse::<usize>() {
        Ok(i) if i < names.len() => i,
        Ok(i) => bail!("--scenario: {i} is out of range (0-{})", names.len() - 1),
        Err(_) => names.iter().position(|n| n == scenario).with_context(|| {
            format!(
                "--scenario: no built-in scenario `{scenario}` (give 0-{} or a name, e.g. {})",
                names.len() - 1,
                names[0]
            )
        })?,
    };
    Ok((scenarios, index))
}

/// Play episode `index` of `scenarios` as `play` says and print its step log and record.
fn play_episode(scenarios: &dyn Scenarios, index: usize, play: &EpisodeArgs, dawdle: Option<f64>) -> Result<()> {
    let settings = play.goma.settings(dawdle, None);
    let out = scenarios.run_episode(index, &play.method, play.run, play.seed, &settings)?;
    print_episode(&out.log, &out.record)
}

/// Refuse settings that `domain` does not take (a household flag for Overcooked, say): run
/// alone, it would ignore them silently.
fn only_for(domain: &str, settings: &Settings) -> Result<()> {
    if let Some(name) = settings.foreign(domain).first() {
        let owner = goma_envs::experiment::settings::domain_of(name).unwrap_or("other domain");
        bail!("--{} applies to the {owner} domain only, not to {domain}", name.replace('_', "-"));
    }
    Ok(())
}

/// A warning on stderr when `single` failed every run of some scenarios: their speedups mean
/// nothing and are left out (`null`, `-` when none is left).
fn warn_single_failed(batch: &Batch) {
    if !batch.single_failed.is_empty() {
        eprintln!(
            "warning: {}: single failed every run of {}; their speedups are left out (null when none is left)",
            batch.domain,
            batch.single_failed.join(", ")
        );
    }
}

fn eval(args: &EvalArgs) -> Result<()> {
    let domains: Vec<&dyn Domain> = match &args.domain {
        Some(name) => vec![domain::find(name)?],
        None => domain::registry().to_vec(),
    };
    let settings = args.goma.settings(args.dawdle, args.ask_every);
    if let Some(name) = &args.domain {
        only_for(name, &settings)?;
    }
    let mode = match (args.force, args.resume) {
        (_, true) => Mode::Resume,
        (true, _) => Mode::Force,
        _ => Mode::New,
    };
    let results = args.out.as_deref().map(|d| ResultsDir::open(d, mode).context("--out")).transpose()?;
    let pool = args.batch.pool()?;
    let plans = domains.iter().map(|&d| planned(d, args)).collect::<Result<Vec<_>>>()?;
    if let Some(r) = &results {
        r.begin(&domain::manifest(&plans, args.batch.seed, &settings)?)?;
        if r.resumed() > 0 {
            eprintln!("{}: resuming, {} episode(s) already done", r.dir().display(), r.resumed());
        }
    }
    let signals = Signals::install()?;
    let mut batches = Vec::new();
    for p in &plans {
        let batch = run_planned(p, args.batch.seed, &settings, &pool, results.as_ref(), &signals)?;
        warn_single_failed(&batch);
        print_table(&batch, &eval::with_silent(&p.methods));
        print_bounds(&batch.bounds);
        print_tests(&batch.tests);
        batches.push(batch);
    }
    if let Some(r) = &results {
        let records: Vec<EpisodeRecord> = batches.iter().flat_map(|b| b.records.iter().cloned()).collect();
        r.finish(&records, &eval::summary_json(&batches))?;
    }
    Ok(())
}

/// One domain of `goma eval` as `args` ask for it, loaded before any episode runs.
fn planned(domain: &'static dyn Domain, args: &EvalArgs) -> Result<Planned> {
    let methods = args.methods.clone().unwrap_or_else(|| domain.default_methods());
    let scenarios = domain.scenarios(args.batch.source(domain.name()), None)?;
    for w in scenarios.warnings(&methods) {
        eprintln!("warning: {w}");
    }
    let runs = args.batch.runs.unwrap_or_else(|| domain.default_runs());
    Ok(Planned { domain, methods, scenarios: scenarios.into(), runs })
}

/// Run one planned domain with a progress bar: each finished episode goes to the results
/// folder's journal, its finished episodes are taken from it, and a signal stops the batch.
fn run_planned(
    p: &Planned,
    seed: u64,
    settings: &Settings,
    pool: &rayon::ThreadPool,
    results: Option<&ResultsDir>,
    signals: &Signals,
) -> Result<Batch> {
    let name = p.domain.name();
    let total = batch_size(p.scenarios.names().len(), &p.methods, p.runs);
    let done = results.and_then(|r| r.done(name));
    let outcome = with_progress(name, total, done.map_or(0, std::collections::HashMap::len), |tick| {
        let finished = |r: &EpisodeRecord| {
            if results.is_some_and(|res| !res.append(r)) {
                signals.raise();
            }
            tick();
        };
        let control = Control { finished: &finished, done, stop: Some(signals.flag()) };
        pool.install(|| p.scenarios.evaluate(&p.methods, p.runs, seed, settings, &control))
    });
    match outcome {
        Err(e) if e.downcast_ref::<Interrupted>().is_some() => {
            if let Some(r) = results {
                r.check()?;
            }
            Err(Interrupted { code: signals.exit_code(), kept: results.map(|r| r.dir().display().to_string()) }.into())
        }
        other => other,
    }
}

/// A progress bar on stderr for `total` episodes of `domain` (silent without a terminal).
fn episode_bar(domain: &str, total: usize) -> ProgressBar {
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} episodes, {elapsed}").expect("valid template"),
    );
    bar.set_prefix(domain.to_string());
    bar
}

/// Run one domain's batch with a progress bar (starting at the `done` episodes a resumed run
/// takes over) and a closing timing line on stderr. A stopped batch is an [`Interrupted`].
fn with_progress(
    domain: &str,
    total: usize,
    done: usize,
    run: impl FnOnce(&(dyn Fn() + Sync)) -> Result<Batch, goma_envs::Error>,
) -> Result<Batch> {
    let bar = episode_bar(domain, total);
    bar.set_position(done as u64);
    let start = Instant::now();
    let batch = run(&|| bar.inc(1)).map_err(|e| match e {
        goma_envs::Error::Batch(BatchError::NoMethods) => anyhow::anyhow!("--methods: give at least one method"),
        goma_envs::Error::Batch(BatchError::Interrupted) => Interrupted { code: 130, kept: None }.into(),
        other => anyhow::anyhow!("{other}"),
    });
    let finished = bar.position();
    bar.finish_and_clear();
    let resumed = if done > 0 { format!(" ({done} resumed)") } else { String::new() };
    let secs = start.elapsed().as_secs_f64();
    match &batch {
        Ok(_) => eprintln!("{domain}: {finished} episodes{resumed} in {secs:.2} s"),
        Err(_) => eprintln!("{domain}: stopped after {finished} of {total} episodes{resumed}, {secs:.2} s"),
    }
    batch
}

/// Episodes one batch runs: `single` is added when missing, and `no-comm` when a reference
/// method runs without it.
fn batch_size(scenarios: usize, names: &[String], runs: u32) -> usize {
    let names = eval::with_silent(names);
    let methods = names.len() + usize::from(!names.iter().any(|m| m == "single"));
    scenarios * methods * runs as usize
}

/// The per-method table, with one "captured" column per reference that ran, and each method's
/// `optimal_ratio` when `joint-optimal` ran.
fn print_table(batch: &Batch, order: &[String]) {
    out!("{}", batch.domain);
    let refs: Vec<&String> = batch.bounds.keys().collect();
    let mut head = refs.iter().map(|r| format!(" {:>14}", format!("of {r}"))).collect::<Vec<_>>().concat();
    let ratio = batch.table.values().any(|s| s.optimal_ratio.is_some());
    if ratio {
        head.push_str("  ÷optimal");
    }
    out!(
        "{:<14} {:>8} {:>8} {:>7} {:>22} {:>7} {:>7} {:>8}{head}",
        "method",
        "episodes",
        "success",
        "steps",
        "speedup [95% CI]",
        "cost",
        "utter.",
        "cold"
    );
    for m in order {
        if let Some(s) = batch.table.get(m) {
            let captured = refs
                .iter()
                .map(|r| {
                    format!(
                        " {:>14}",
                        if *r == m { "bound".to_string() } else { table::captured(&batch.bounds[*r], m) }
                    )
                })
                .collect::<Vec<_>>()
                .concat();
            let captured = if ratio {
                let r = s.optimal_ratio.map_or_else(|| "-".to_string(), |r| format!("{r:.3}"));
                format!("{captured} {r:>9}")
            } else {
                captured
            };
            let speedup = match (s.speedup_mean, s.speedup_ci95) {
                (Some(v), Some([lo, hi])) => format!("{v:>7.3} [{lo:>6.3}, {hi:>6.3}]"),
                _ => format!("{:>22}", "-"),
            };
            out!(
                "{:<14} {:>8} {:>7.1}% {:>7.2} {speedup} {:>7.2} {:>7.2} {:>8}{captured}",
                m,
                s.episodes,
                100.0 * s.success_rate,
                s.steps_mean,
                s.cost_mean,
                s.utterances_mean,
                s.coldness_mean.map_or_else(|| "-".to_string(), |c| format!("{c:.2}"))
            );
        }
    }
}

/// One line per reference: its gain over no-comm (the bound) and that gain's p-value.
fn print_bounds(bounds: &std::collections::BTreeMap<String, goma_envs::experiment::eval::Bound>) {
    for (reference, b) in bounds {
        out!(
            "bound: {reference} gains {:.2} cost over {} (p = {}); \"of {reference}\" is the share of it each method gets",
            b.gain,
            eval::SILENT,
            table::p_value(b.gain_p)
        );
    }
}

fn print_tests(tests: &std::collections::BTreeMap<String, goma_envs::experiment::eval::PairedTest>) {
    if tests.is_empty() {
        return;
    }
    out!("paired Wilcoxon signed-rank tests (two-sided, matched scenario and run):");
    for (name, t) in tests {
        let fmt = table::p_value;
        let cold = t.coldness_p.map(|p| format!(" coldness p = {:<10}", fmt(p))).unwrap_or_default();
        out!("  {name:<24} steps p = {:<10} cost p = {:<10}{cold} ({} pairs)", fmt(t.steps_p), fmt(t.cost_p), t.pairs);
    }
}

/// One condition's folder of a grid: `episodes.jsonl` and `summary.json`, each written whole.
fn write_outputs(dir: &Path, batches: &[Batch]) -> Result<()> {
    fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let records: Vec<EpisodeRecord> = batches.iter().flat_map(|b| b.records.iter().cloned()).collect();
    results::write_atomic(&dir.join(results::EPISODES), eval::episodes_jsonl(&records).as_bytes())?;
    let mut doc = eval::summary_json(batches);
    doc["complete"] = serde_json::Value::Bool(true);
    results::write_json(&dir.join(results::SUMMARY), &doc)?;
    Ok(())
}

fn grid(args: &GridArgs) -> Result<()> {
    let conditions = if args.conditions.is_empty() {
        goma_envs::experiment::grid::paper_grid()
    } else {
        args.conditions.iter().map(|c| Condition::parse(c).context("--condition")).collect::<Result<_>>()?
    };
    let sources =
        domain::registry().iter().filter_map(|d| args.batch.source(d.name()).map(|p| (d.name(), p))).collect();
    let mode = if args.force { Mode::Force } else { Mode::New };
    let _claimed = args.out.as_deref().map(|d| results::claim(d, mode).context("--out")).transpose()?;
    let b = &args.batch;
    let plan = GridPlan { methods: args.methods.clone(), runs: b.runs, seed: b.seed, sources };
    let pool = b.pool()?;
    let bar = ProgressBar::new(conditions.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("grid [{bar:30}] {pos}/{len} conditions, {elapsed} {msg}")
            .expect("valid template"),
    );
    let start = Instant::now();
    let mut done = Vec::new();
    let result = pool.install(|| {
        goma_envs::experiment::grid::run_grid(&conditions, &plan, &mut |c, b| {
            bar.inc(1);
            bar.set_message(c.to_string());
            bar.suspend(|| warn_single_failed(b));
            done.push((c.clone(), b.clone()));
        })
    });
    bar.finish_and_clear();
    eprintln!("grid: {} conditions in {:.2} s", done.len(), start.elapsed().as_secs_f64());
    print_grid(&done, args.markdown);
    if let Some(dir) = &args.out {
        write_grid(dir, &done)?;
    }
    result.map(|_| ()).map_err(|e| anyhow::anyhow!("{e}"))
}

/// The grid table (`goma_envs::experiment::table::grid_rows`), aligned or as Markdown.
fn print_grid(done: &[(Condition, Batch)], markdown: bool) {
    let labels: Vec<(String, Vec<String>, table::DomainSummary)> =
        done.iter().map(|(c, b)| (c.to_string(), table::order_of(b), table::DomainSummary::of(b))).collect();
    let entries: Vec<table::GridEntry<'_>> =
        labels.iter().map(|(label, order, summary)| table::GridEntry { label, order, summary }).collect();
    out!("{}", table::render_rows(&table::grid_rows(&entries), markdown).trim_end());
}

fn write_grid(dir: &Path, done: &[(Condition, Batch)]) -> Result<()> {
    for (c, b) in done {
        write_outputs(&dir.join(c.slug()), std::slice::from_ref(b))?;
    }
    let docs: Vec<(String, serde_json::Value)> =
        done.iter().map(|(c, b)| (c.to_string(), eval::summary_json(std::slice::from_ref(b)))).collect();
    let conditions: Vec<(&str, &serde_json::Value)> = docs.iter().map(|(c, d)| (c.as_str(), d)).collect();
    results::write_json(&dir.join("grid.json"), &table::grid_json(&conditions))?;
    Ok(())
}

fn bench(args: &BenchArgs) -> Result<()> {
    let plan = BenchPlan {
        particles: args.particles.clone(),
        threads: args.threads.clone(),
        reps: args.reps,
        value: args.method == "goma-value",
        levels: args.levels.clone(),
    };
    let rows = domain::find(&args.domain)?.bench(&plan, &|line| eprintln!("{line}"))?;
    if args.json {
        let records: Vec<&serde_json::Value> = rows.iter().map(|r| &r.record).collect();
        out!("{}", serde_json::to_string_pretty(&records)?);
    } else {
        for row in &rows {
            out!("{}", row.line);
        }
    }
    Ok(())
}
