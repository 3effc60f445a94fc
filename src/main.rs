//! The `kbreg` command: a thin adapter over the library.

mod cli;
mod http;
mod service;

fn main() -> std::process::ExitCode {
    cli::main()
}
