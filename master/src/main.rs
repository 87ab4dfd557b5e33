fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    std::process::exit(fmu_master::cli::main(&args));
}
