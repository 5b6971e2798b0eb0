//! The `bcbench` command: a thin shell around the library's [`bcbench::execute`].

use std::process::ExitCode;

use clap::Parser as _;

/// mimalloc instead of the system allocator: the case pipeline builds many small vectors
/// (stencil rows, neighbour lists), and glibc's arena growth and page faults were a sixth of a
/// case's CPU time at n = 161. Allocation addresses never reach a result.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn run(cli: &bcbench::Cli) -> anyhow::Result<()> {
    bcbench::execute(cli, &mut std::io::stdout().lock())?;
    Ok(())
}

fn main() -> ExitCode {
    let cli = bcbench::Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // The library's errors already carry their causes in their messages.
            eprintln!("error: {e}");
            let code = e
                .downcast_ref::<bcbench_harness::Error>()
                .map_or(1, bcbench_harness::Error::exit_code);
            ExitCode::from(code)
        }
    }
}
