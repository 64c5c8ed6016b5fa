//! The `deconflict` command: glue between the command line and the libraries
//! (`deconflict`, `deconflict-sim`, `deconflict-plot`). See `deconflict --help`.
#![forbid(unsafe_code)]
// Doc comments here are clap help text, where `[...]` marks optional parts, not links.
#![allow(rustdoc::broken_intra_doc_links)]

mod bands;
mod bench;
mod cli;
mod compare;
mod encounters;
mod figures;
mod help;
#[cfg(feature = "mcap")]
mod mcap_export;
#[cfg(not(feature = "mcap"))]
#[path = "mcap_disabled.rs"]
mod mcap_export;
mod output;
mod progress;
mod replay;
mod reproduce;
mod run;
mod vehicle_select;

use std::io::ErrorKind;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Parser;

use crate::cli::{Cli, Command};

fn main() -> ExitCode {
    // A bug must still end in one line, not a backtrace.
    std::panic::set_hook(Box::new(|info| {
        let message = info.to_string().replace('\n', " ");
        eprintln!("error: internal error (please report): {message}");
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(), // --help, --version
        Err(e) => {
            eprintln!("{}", clap_one_line(&e.render().to_string()));
            return ExitCode::from(2);
        }
    };
    progress::set_quiet(cli.quiet);
    clean_up_on_signals();
    let result = match &cli.command {
        Command::Run(args) => run::run(args),
        Command::Bands(args) => bands::bands(args, &mut std::io::stdout().lock()),
        Command::Reproduce(args) => reproduce::reproduce(args),
        Command::Bench(args) => bench::bench(args),
        Command::Compare(args) => compare::compare(args),
        Command::Encounters(args) => encounters::encounters(args),
        Command::Help(args) => help::help(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}

/// On SIGINT, SIGTERM or SIGHUP: remove the temporary files of every unfinished output file
/// ([`deconflict_sim::remove_temp_files`]; finished files are whole, and a campaign resumes),
/// say so on stderr and exit with the conventional status 128 + signal (130, 143, 129).
/// Without a handler the signal would end the process with its temporary files in place.
fn clean_up_on_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return; // No handler: the default action, as before.
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            let removed = deconflict_sim::remove_temp_files();
            let name = match signal {
                SIGINT => "SIGINT",
                SIGTERM => "SIGTERM",
                _ => "SIGHUP",
            };
            eprintln!("\n{}", interrupted_message(name, removed.len()));
            std::process::exit(128 + signal);
        }
    });
}

/// The line printed when a signal ends the process.
fn interrupted_message(signal: &str, removed: usize) -> String {
    let files = match removed {
        0 => "no unfinished file to remove".to_string(),
        1 => "removed 1 unfinished temporary file".to_string(),
        n => format!("removed {n} unfinished temporary files"),
    };
    format!(
        "error: interrupted by {signal}: {files}; the files already written are whole \
         (`compare` resumes where it stopped when run again)"
    )
}

/// `deconflict bands ... | head` closing the pipe early is not an error.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == ErrorKind::BrokenPipe)
    })
}

pub(crate) use deconflict_sim::one_line;

/// A clap usage error on one line: its text without blank lines, tips, usage and the help
/// pointer, followed by where to find help.
fn clap_one_line(rendered: &str) -> String {
    let kept: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty()
                && !l.starts_with("For more information")
                && !l.starts_with("Usage:")
                && !l.starts_with("tip:")
        })
        .collect();
    format!("{} (see `deconflict --help`)", kept.join(" "))
}

/// Writes `text` to stdout; a reader that went away (`| head`) is not an error.
pub(crate) fn print_out(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}

/// A rayon pool of `threads` workers (default: all cores).
pub(crate) fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parser_reports_fold_into_one_line() {
        let toml = "TOML parse error at line 2, column 6\n  |\n2 | dt = nan\n  |      ^^^\nNaN must be a finite number > 0\n";
        assert_eq!(
            one_line(toml),
            "TOML parse error at line 2, column 6 (`dt = nan`): NaN must be a finite number > 0"
        );
        assert_eq!(one_line("plain message"), "plain message");
    }

    #[test]
    fn clap_errors_fold_into_one_line() {
        let e = "error: invalid value 'nan' for '--dt <SECONDS>': nan is not a finite number\n\nFor more information, try '--help'.\n";
        assert_eq!(
            clap_one_line(e),
            "error: invalid value 'nan' for '--dt <SECONDS>': nan is not a finite number (see `deconflict --help`)"
        );
    }
}
