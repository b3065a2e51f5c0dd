//! Min-max mTSP on a TSPLIB file: `cargo run --release -p datamule-aco-cluster --example mtsp --
//! FILE.tsp --salesmen M [--seed S] [--time-limit SECONDS] [--preset paper|improved]`.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut stdout = std::io::stdout();
    if let Err(error) = datamule_aco_cluster::mtsp::run_cli(&args, &mut stdout) {
        eprintln!("error: {error}");
        let mut source = std::error::Error::source(&error);
        while let Some(cause) = source {
            eprintln!("  caused by: {cause}");
            source = cause.source();
        }
        std::process::exit(1);
    }
}
