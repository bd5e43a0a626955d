//! Instruction count (gungraun, callgrind) of the whole `tracksim transmission --json` process:
//! the command line's startup cost (argument parsing, the embedded vehicle file, the
//! transmission's self-checks, JSON output). Target: at most 10 M instructions.
//!
//! Run with `scripts/bench-instructions.sh`, which installs the matching `gungraun-runner`
//! first; a plain `cargo bench --bench startup_instructions` needs that runner on the PATH.

use gungraun::{binary_benchmark, binary_benchmark_group, main};

#[binary_benchmark]
#[bench::transmission_json()]
fn startup() -> gungraun::Command {
    gungraun::Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args(["transmission", "--json"])
        .build()
}

binary_benchmark_group!(
    name = command_line;
    benchmarks = startup
);

main!(binary_benchmark_groups = command_line);
