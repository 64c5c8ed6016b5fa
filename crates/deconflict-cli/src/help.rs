//! `deconflict help [TOPIC]`: a command's help, or a file format. The formats are the files
//! in `docs/formats/`, embedded in the binary, so the docs and the help cannot disagree and
//! an installed binary needs no checkout.

use anyhow::Result;
use clap::CommandFactory;

use crate::cli::{Cli, HelpArgs};
use crate::print_out;

/// The file formats, by topic name.
pub const FORMATS: [(&str, &str); 3] = [
    (
        "scenario",
        include_str!("../../../docs/formats/scenario.md"),
    ),
    (
        "campaign",
        include_str!("../../../docs/formats/campaign.md"),
    ),
    (
        "snapshot",
        include_str!("../../../docs/formats/snapshot.md"),
    ),
];

/// Runs `deconflict help`.
pub fn help(args: &HelpArgs) -> Result<()> {
    let mut cli = Cli::command();
    let Some(topic) = args.topic.as_deref() else {
        print_out(&cli.render_long_help().to_string());
        return Ok(());
    };
    if let Some((_, text)) = FORMATS.iter().find(|(name, _)| *name == topic) {
        print_out(text);
        return Ok(());
    }
    let commands: Vec<String> = cli
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    match cli.find_subcommand_mut(topic) {
        Some(command) => {
            let command = command.clone().bin_name(format!("deconflict {topic}"));
            print_out(&command.clone().render_long_help().to_string());
            Ok(())
        }
        None => {
            let formats: Vec<&str> = FORMATS.iter().map(|(name, _)| *name).collect();
            anyhow::bail!(
                "help: unknown topic {topic:?} (commands: {}; file formats: {})",
                commands.join(", "),
                formats.join(", ")
            )
        }
    }
}
