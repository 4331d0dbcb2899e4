//! `judder man`: the manual page, generated from the same definitions as
//! `--help`.

use std::path::PathBuf;

use clap::CommandFactory as _;
use clap_mangen::Man;

use crate::failure::Failure;

/// Print the manual page of judder (roff, section 1) on stdout, or write
/// one page per subcommand into a directory.
///
/// `judder man | man -l -` reads it now; `judder man --out DIR` writes
/// DIR/judder.1 and DIR/judder-SUBCOMMAND.1 (each file atomically), e.g.
/// for ~/.local/share/man/man1.
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Write judder.1 and judder-SUBCOMMAND.1 into DIR instead of printing
    /// judder.1.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// Every page: (file name, roff text), the top-level page first.
fn pages() -> Result<Vec<(String, Vec<u8>)>, Failure> {
    let mut command = crate::Cli::command().disable_help_subcommand(true);
    command.build();
    let render = |command: clap::Command| -> Result<(String, Vec<u8>), Failure> {
        let man = Man::new(command);
        let mut text = Vec::new();
        man.render(&mut text)
            .map_err(|e| Failure::Runtime(anyhow::anyhow!("cannot render the manual: {e}")))?;
        Ok((man.get_filename(), text))
    };
    let mut pages = vec![render(command.clone())?];
    for sub in command.get_subcommands().filter(|s| !s.is_hide_set()) {
        pages.push(render(sub.clone())?);
    }
    Ok(pages)
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let pages = pages()?;
    let Some(dir) = &args.out else {
        return crate::output::write_bytes(&pages[0].1);
    };
    super::create_output_dir(dir)?;
    for (name, text) in &pages {
        judder_io::atomic_write(&dir.join(name), text).map_err(|e| Failure::Runtime(e.into()))?;
    }
    crate::output::outln!("wrote {} manual pages into {}", pages.len(), dir.display())
}
