//! The values and flag groups of the command line, declared once and used
//! by every subcommand that takes them: the transport and agent flags of
//! `run` and `sweep`, the RankSVM's C convention of `rank fit` and
//! `run riverswim2d`, α's rule, and the algorithm names. A module of its
//! own, below the command line, the commands and `teach`, so none of them
//! imports another back. (`LogFormat` is the one in
//! `swarm_ppl_shared::log_format`, which the agents parse too.)

use crate::transport::{TransportChoice, TransportKind};
use swarm_ppl_shared::ppl::{Algorithm, AlphaRule, CConvention};

/// Expert calls of a robot run when `--queries` is not given (`run`,
/// `sweep`, `teach`).
pub const DEFAULT_ROBOT_QUERIES: usize = 40;

/// The agent flags `run` and `sweep` share.
#[derive(Debug, Clone, clap::Args)]
pub struct AgentFlags {
    /// Run the agents in this process (one thread per agent) instead of
    /// one robot-agent process per robot.
    #[arg(long)]
    pub in_process: bool,
    /// The transport explicitly (overrides --in-process). `run`'s default
    /// is processes; `sweep`'s is auto: processes when the machine has a
    /// core for each of jobs × (robots + 1) processes, otherwise local.
    #[arg(long, value_enum)]
    pub transport: Option<TransportChoice>,
    /// Robots (swarm scenarios).
    #[arg(long)]
    pub robots: Option<usize>,
}

impl AgentFlags {
    /// The flags given on the command line (for refusing them where they
    /// do not apply).
    pub fn given(&self) -> Vec<&'static str> {
        let mut given = Vec::new();
        if self.in_process {
            given.push("--in-process");
        }
        if self.transport.is_some() {
            given.push("--transport");
        }
        if self.robots.is_some() {
            given.push("--robots");
        }
        given
    }

    /// What `--transport` and `--in-process` ask for together: an explicit
    /// transport wins; `--in-process` means agent threads; otherwise the
    /// command's `default` (`run`: processes, `sweep`: auto).
    pub fn transport_choice(&self, default: TransportChoice) -> TransportChoice {
        match (self.transport, self.in_process) {
            (Some(t), _) => t,
            (None, true) => TransportChoice::Threads,
            (None, false) => default,
        }
    }

    /// The transport of one run of `robots` robots (`run`, `teach`):
    /// processes unless asked otherwise; `auto` as for a one-job sweep.
    pub fn transport_for_one_run(&self, robots: usize) -> TransportKind {
        self.transport_choice(TransportChoice::Processes).resolve(
            1,
            robots,
            crate::transport::process::online_cores(),
        )
    }
}

/// The flag groups every robot run takes, `run` and `sweep` alike: where
/// the agents run, live telemetry, scenario overrides.
#[derive(Debug, Clone, clap::Args)]
pub struct RobotRunFlags {
    /// Where the agents run, and how many robots.
    #[command(flatten)]
    pub agents: AgentFlags,
    /// Live telemetry.
    #[command(flatten)]
    pub telemetry: crate::telemetry::TelemetryFlags,
    /// Scenario overrides (recorded in each run.json).
    #[command(flatten)]
    pub sets: SetFlags,
}

/// What a reader of results (`plot`, `export`, `render --run`) does with
/// unfinished or damaged runs (`results/select.rs`).
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct ReadFlags {
    /// Leave out runs that are unfinished (`run-XXX.partial/`, or no
    /// `summary.json`) or damaged (files, seed or index unlike their
    /// sweep's), naming each on stderr, instead of refusing them: e.g. to
    /// plot a sweep while it runs.
    #[arg(long)]
    pub skip_unfinished: bool,
}

/// `--set KEY=VALUE`, repeatable: scenario overrides (`run`, `sweep`,
/// `scenario check`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SetFlags {
    /// Override a scenario field, validated like the file and recorded in
    /// run.json, e.g. `--set learning.epsilon=0.3` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<crate::runner::Override>,
}

/// How C of problem (P) is scaled, as the command line spells it (DESIGN §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CConventionArg {
    /// SVM^rank's `-c`: C divided by the number of rankings (qids).
    Svmrank,
    /// C exactly as written in (P).
    Sum,
    /// dlib's svm_rank_trainer: C divided by the number of pairs.
    Dlib,
}

swarm_ppl_shared::named_enum! { CConventionArg: Svmrank = "svmrank", Sum = "sum", Dlib = "dlib" }

impl From<CConventionArg> for CConvention {
    fn from(arg: CConventionArg) -> Self {
        match arg {
            CConventionArg::Svmrank => CConvention::Svmrank,
            CConventionArg::Sum => CConvention::Sum,
            CConventionArg::Dlib => CConvention::Dlib,
        }
    }
}

/// When α grows (DESIGN §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AlphaRuleArg {
    /// The new policy beats every archived one (paper's text).
    BeatsAll,
    /// The new policy beats the previous one (paper's formula).
    BeatsPrevious,
}

impl From<AlphaRuleArg> for AlphaRule {
    fn from(arg: AlphaRuleArg) -> Self {
        match arg {
            AlphaRuleArg::BeatsAll => AlphaRule::BeatsAll,
            AlphaRuleArg::BeatsPrevious => AlphaRule::BeatsPrevious,
        }
    }
}

/// A clap value parser for one of `all` (the variants of a
/// `named_enum!`, spelled by their names), whose error lists the accepted
/// names: `unknown WHAT "x"; accepted: a, b, c`.
pub fn one_of<T>(
    what: &'static str,
    all: &'static [T],
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static
where
    T: Copy + std::fmt::Display + Send + Sync + 'static,
{
    move |s: &str| {
        all.iter()
            .copied()
            .find(|v| v.to_string() == s)
            .ok_or_else(|| {
                let names: Vec<String> = all.iter().map(ToString::to_string).collect();
                format!("unknown {what} {s:?}; accepted: {}", names.join(", "))
            })
    }
}

/// Parse an algorithm name (a clap value parser), with the accepted names
/// in the error.
pub fn parse_algorithm(s: &str) -> Result<Algorithm, String> {
    one_of("algorithm", &Algorithm::ALL)(s)
}

/// A clap value parser for a count of `what` (at least 1) that says what is
/// accepted, whatever was given: `-3`, `0`, `ten`. The flags that take one
/// also take negative numbers as values (`allow_negative_numbers`), so
/// `--queries -3` gets this answer instead of clap's advice to write `-- -3`,
/// which would fail again.
pub fn count_of(what: &'static str) -> impl Fn(&str) -> Result<usize, String> + Clone {
    move |s: &str| match s.trim().parse::<i128>() {
        Ok(n) if n >= 1 => usize::try_from(n).map_err(|_| format!("{s} is too many {what}")),
        _ => Err(format!(
            "{s} is not a count of {what}: accepted a whole number, 1 or more"
        )),
    }
}

/// The count parser of `--queries`.
pub fn expert_calls(s: &str) -> Result<usize, String> {
    count_of("expert calls")(s)
}

/// The count parser of `--runs`.
pub fn runs(s: &str) -> Result<usize, String> {
    count_of("runs")(s)
}

/// The count parser of `--jobs`.
pub fn jobs(s: &str) -> Result<usize, String> {
    count_of("runs at once")(s)
}

#[cfg(test)]
mod tests {
    use super::CConventionArg;
    use crate::transport::{TransportChoice, TransportKind};
    use clap::ValueEnum;
    use swarm_ppl_shared::log_format::LogFormat;

    /// clap spells a `ValueEnum`'s variants from their identifiers: they
    /// must be the names `named_enum!` gives them.
    fn clap_names<T: ValueEnum>() -> Vec<String> {
        T::value_variants()
            .iter()
            .map(|v| v.to_possible_value().unwrap().get_name().to_string())
            .collect()
    }

    #[test]
    fn a_name_says_what_it_accepts() {
        assert_eq!(
            super::parse_algorithm("novelty"),
            Ok(super::Algorithm::Novelty)
        );
        let e = super::parse_algorithm("ppl").unwrap_err();
        assert!(
            e.starts_with("unknown algorithm \"ppl\"; accepted: ppl-bvr, ppl-param,"),
            "{e}"
        );
    }

    #[test]
    fn a_count_says_what_it_accepts() {
        assert_eq!(super::expert_calls("40"), Ok(40));
        for bad in ["-3", "0", "ten", "2.5"] {
            let e = super::expert_calls(bad).unwrap_err();
            assert_eq!(
                e,
                format!("{bad} is not a count of expert calls: accepted a whole number, 1 or more")
            );
        }
    }

    #[test]
    fn the_command_line_spells_each_value_by_its_name() {
        let names = |all: &[&str]| all.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            clap_names::<CConventionArg>(),
            names(&CConventionArg::ALL.map(CConventionArg::name))
        );
        assert_eq!(
            clap_names::<TransportKind>(),
            names(&TransportKind::ALL.map(TransportKind::name))
        );
        assert_eq!(
            clap_names::<TransportChoice>(),
            names(&TransportChoice::ALL.map(TransportChoice::name))
        );
        assert_eq!(
            clap_names::<LogFormat>(),
            names(&LogFormat::ALL.map(LogFormat::name))
        );
    }
}
