//! `phugoid completions SHELL`: shell completion scripts generated from the CLI definition.

use clap::{Args, CommandFactory};
use clap_complete::Shell;

use super::{Cli, Failure};

#[derive(Args)]
pub struct CompletionsArgs {
    /// Shell to generate the completion script for.
    #[arg(value_enum, ignore_case = true)]
    pub shell: Shell,
}

pub fn run(args: &CompletionsArgs) -> Result<String, Failure> {
    let mut cmd = Cli::command();
    let mut buf: Vec<u8> = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "phugoid", &mut buf);
    String::from_utf8(buf).map_err(Failure::analysis)
}
