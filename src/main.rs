//! The `tracksim` command line. See `tracksim --help`.

fn main() -> std::process::ExitCode {
    tracksim::cli::main()
}
