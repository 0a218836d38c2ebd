//! What a mistyped command meant. clap suggests by Jaro similarity, which
//! takes `rnu` for `rank`; the optimal-string-alignment distance counts a
//! swap of two letters as one edit, so `rnu` is one edit from `run`.

use clap::error::{ContextKind, ContextValue, ErrorKind};

/// For an unknown subcommand, the error `main` prints instead of clap's:
/// the nearest command names (at most two edits away) and where the list is.
pub fn unknown_command(e: &clap::Error, command: &clap::Command) -> Option<String> {
    if e.kind() != ErrorKind::InvalidSubcommand {
        return None;
    }
    let Some(ContextValue::String(given)) = e.get(ContextKind::InvalidSubcommand) else {
        return None;
    };
    let names: Vec<&str> = command.get_subcommands().map(|c| c.get_name()).collect();
    let near = nearest(given, &names);
    let hint = match near.as_slice() {
        [] => String::new(),
        [one] => format!("; did you mean `{one}`?"),
        many => format!("; did you mean one of {}?", many.join(", ")),
    };
    Some(format!(
        "error: `{given}` is not a command{hint}\n\ncommands: {}; with no command, swarm-ppl \
         runs the default experiment (`swarm-ppl --help` says more)",
        names.join(", ")
    ))
}

/// The names at the smallest distance from `given`, if it is at most 2.
fn nearest<'a>(given: &str, names: &[&'a str]) -> Vec<&'a str> {
    let distance = |n: &str| strsim::osa_distance(given, n);
    let Some(best) = names.iter().map(|n| distance(n)).min().filter(|&d| d <= 2) else {
        return Vec::new();
    };
    names
        .iter()
        .copied()
        .filter(|n| distance(n) == best)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::{CommandFactory, Parser};

    fn error_for(argv: &[&str]) -> Option<String> {
        let e = crate::cli::Cli::try_parse_from(argv).unwrap_err();
        unknown_command(&e, &crate::cli::Cli::command())
    }

    #[test]
    fn a_swap_of_two_letters_is_the_nearest_command() {
        let e = error_for(&["swarm-ppl", "rnu"]).unwrap();
        assert!(e.contains("did you mean `run`?"), "{e}");
        let e = error_for(&["swarm-ppl", "swep"]).unwrap();
        assert!(e.contains("did you mean `sweep`?"), "{e}");
        let e = error_for(&["swarm-ppl", "zzzzzzzz"]).unwrap();
        assert!(!e.contains("did you mean"), "{e}");
        assert!(e.contains("run, rank"), "{e}");
    }
}
