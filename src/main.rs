fn main() -> std::process::ExitCode {
    rotorfault::cli::main()
}
