//! Prints every message of an MCAP log as one line: `topic<TAB>log_time<TAB>json`, read with
//! the Rust `mcap` crate. The Python suite compares this with Python's `mcap` reader.
//!
//! Run: `cargo run --example mcap_dump -- run.mcap`

use std::process::ExitCode;

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: mcap_dump FILE.mcap");
        return ExitCode::from(2);
    };
    match switchblade::sim::log::read_messages(std::path::Path::new(&path)) {
        Ok(msgs) => {
            for m in msgs {
                println!("{}\t{}\t{}", m.topic, m.log_time, m.data);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("mcap_dump: {e}");
            ExitCode::from(1)
        }
    }
}
