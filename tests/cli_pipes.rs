//! The command line into a closed pipe: `tissuegrowth plan big.yaml | head` reads a few
//! lines and closes its end; the tool must stop quietly, not panic (the plan of a large
//! manifest is far larger than a pipe's buffer).
mod common;
use common::Scratch;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

#[test]
fn plan_into_a_closed_pipe_stops_quietly() {
    let dir = Scratch::new("pipes");
    // 10 000 runs: about 1 MB of plan, sixteen times a Linux pipe's buffer.
    let path = dir.write(
        "big.yaml",
        "name: big\n\
         geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}\n\
         physics:\n  diffusivity: {start: 1e-4, stop: 1e-2, count: 100, spacing: log}\n  \
         depletion_rate: {start: 0, stop: 0.2, count: 100}\n\
         numerics: {scheme: kt, integrator: ssp-rk3, cells: 16}\n\
         time: {end: 1, output_interval: 0.5}\n",
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_tissuegrowth"))
        .current_dir(&dir.0)
        .arg("plan")
        .arg(&path)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the tissuegrowth binary runs");
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    // The reader goes away (dropped above), as `head -1` would.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(first.starts_with("big: 10000 runs"), "{first}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(out.status.success(), "{:?}: {stderr}", out.status);
}
