//! `judder completions SHELL`: a shell completion script on stdout.

use clap::CommandFactory as _;
use clap_complete::Shell;

use crate::failure::Failure;

/// Print a completion script for SHELL on stdout.
///
/// Install it where the shell looks for completions, e.g.
///   bash        judder completions bash > ~/.local/share/bash-completion/completions/judder
///   zsh         judder completions zsh > ~/.zfunc/_judder   (with fpath+=~/.zfunc)
///   fish        judder completions fish > ~/.config/fish/completions/judder.fish
///   elvish      judder completions elvish >> ~/.config/elvish/rc.elv
///   powershell  judder completions powershell >> $PROFILE
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// The shell.
    #[arg(value_name = "SHELL", value_enum)]
    shell: Shell,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let mut command = crate::Cli::command();
    // Into memory first: clap_complete panics on a write error, and a
    // closed pipe must end quietly.
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut command, "judder", &mut script);
    crate::output::write_bytes(&script)
}
