//! `posegrasp` command line: run a scene headless, estimate a pose on user data, benchmark, open
//! the workbench. Each command lives in its own file under `cli/`.

mod cli;

use anyhow::{bail, Context, Result};
use clap::Parser;

fn main() -> std::process::ExitCode {
    let run = || -> Result<()> {
        let cli = cli::Cli::parse();
        if let Some(n) = cli.threads {
            if n == 0 {
                bail!("--threads must be ≥ 1");
            }
            rayon::ThreadPoolBuilder::new().num_threads(n).build_global().context("setting up the thread pool")?;
        }
        cli.command.run()
    };
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", cli::chain(&e));
            std::process::ExitCode::from(1)
        }
    }
}
