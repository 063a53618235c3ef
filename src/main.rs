//! The `sortie` command-line program. All logic lives in the library; see `cli`.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
