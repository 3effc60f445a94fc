//! The `kbreg` command: a thin adapter over the core library (`kbreg-core`) and the network
//! adapters (`kbreg-server`).

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
