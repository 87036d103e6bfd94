//! `ttas`: the applications of the `ttas` library as subcommands of one binary (the code is
//! the `ttas_cli` library target; see its crate documentation and `ttas --help`).

fn main() -> std::process::ExitCode {
    ttas_cli::main()
}
