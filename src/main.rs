//! The `brakevib` binary: the command-line tool natively, the web page under wasm32
//! (trunk builds this target; it only mounts the app).

#[cfg(not(target_arch = "wasm32"))]
mod cli;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    std::process::exit(cli::main(std::env::args().skip(1).collect()));
}

#[cfg(target_arch = "wasm32")]
fn main() {
    brakevib::web::mount();
}
