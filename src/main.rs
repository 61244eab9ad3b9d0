//! The `phugoid` command-line tool; see `phugoid --help`.

mod cli;

fn main() {
    std::process::exit(cli::run());
}
