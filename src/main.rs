//! The `tracksim` command line. See `tracksim --help`.

fn main() -> std::process::ExitCode {
    restore_default_sigpipe();
    tracksim::cli::main()
}

/// Rust starts with SIGPIPE ignored, so printing into a closed pipe (`tracksim quasi | head -1`)
/// makes `println!` panic. The default action ends the process quietly, as any Unix filter does.
#[cfg(unix)]
fn restore_default_sigpipe() {
    // SAFETY: called first thing in `main`, before any thread exists; it only sets the
    // disposition of one signal to the system default.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Nothing to do where there is no SIGPIPE.
#[cfg(not(unix))]
fn restore_default_sigpipe() {}
