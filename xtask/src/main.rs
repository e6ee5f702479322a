//! `cargo xtask`: a thin shell over the library crates.
use clap::Parser;

/// Reactive footstep planning for a planar spring-mass hopper.
#[derive(Debug, Parser)]
#[command(name = "cargo xtask", version)]
enum Cmd {}

fn main() -> anyhow::Result<()> {
    let _cmd = Cmd::parse();
    Ok(())
}
