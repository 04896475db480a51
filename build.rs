//! Link HDF5's high-level library (`H5DS`, dimension scales), which `hdf5-metno-sys`
//! does not bind: netCDF-4 readers (xarray with h5netcdf) need dimension scales to name
//! the dimensions of every variable. Its directory comes from pkg-config, as the main
//! library's does; Debian names it `hdf5_serial_hl` in the multiarch directory and
//! `hdf5_hl` in the `hdf5/serial` directory that pkg-config reports.

use std::path::Path;
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=.git/HEAD");
    println!("cargo:rerun-if-changed=.git/refs/heads");
    let commit = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=TISSUEGROWTH_GIT_COMMIT={commit}");
    println!("cargo:rerun-if-env-changed=HDF5_DIR");
    let mut dirs: Vec<String> = Vec::new();
    if let Ok(dir) = std::env::var("HDF5_DIR") {
        dirs.push(format!("{dir}/lib"));
    }
    for pkg in ["hdf5", "hdf5-serial"] {
        if let Ok(out) = Command::new("pkg-config")
            .args(["--variable=libdir", pkg])
            .output()
        {
            if out.status.success() {
                dirs.push(String::from_utf8_lossy(&out.stdout).trim().to_string());
            }
        }
        if let Ok(out) = Command::new("pkg-config")
            .args(["--libs-only-L", pkg])
            .output()
        {
            for flag in String::from_utf8_lossy(&out.stdout).split_whitespace() {
                if let Some(d) = flag.strip_prefix("-L") {
                    dirs.push(d.to_string());
                }
            }
        }
    }
    dirs.push("/usr/lib/x86_64-linux-gnu/hdf5/serial".into());
    dirs.push("/usr/lib/x86_64-linux-gnu".into());
    for dir in &dirs {
        for name in ["hdf5_hl", "hdf5_serial_hl"] {
            if Path::new(dir).join(format!("lib{name}.so")).exists() {
                println!("cargo:rustc-link-search=native={dir}");
                println!("cargo:rustc-link-lib=dylib={name}");
                return;
            }
        }
    }
    panic!("HDF5's high-level library (libhdf5_hl) was not found in {dirs:?}; install Debian's libhdf5-dev (make does it) or set HDF5_DIR");
}
