//! The HDF5 files: one per manifest, readable with h5py and with xarray (h5netcdf) as
//! netCDF-4, with named dimensions. This room owns every name of the layout (`layout`),
//! writes runs and files (`write`), reads them back for resume, assembly and checks
//! (`read`: a group per run up to layout 3, `blocks` for layout 4's blocks and attribute
//! columns), and attaches netCDF dimension scales (`dimscale`).
//!
//! Crash safety: a finished run is appended to the sweep's journal (`journal`), and the
//! main file is only ever replaced whole, by renaming a complete new file over it,
//! streamed from the journal run by run. Killed at any moment, the main file is the
//! previous good one and every finished run survives in the journal, which a rerun
//! reuses (and so it does the `OUT.h5.parts/` files of earlier versions).

mod blocks;
pub mod check;
mod dimscale;
mod fit;
pub mod journal;
pub mod layout;
mod read;
mod record;
mod write;

pub use fit::write_fit;
pub use read::{read_file, read_run_ids, Reader, StoreError};
pub use record::{Attr, Field, Results, Series, StoredFront, StoredRun};
pub use write::{
    now_utc, remove_stale_temporaries, write_file, write_part, write_runs, FileInfo, Pass,
    StaleTemporary, Visit,
};

/// Bytes of metadata HDF5 may cache for a file being read. The cache counts an object
/// header by its size on disk but holds it decoded, which for the many small datasets of
/// layouts 1 to 3 (a group per run) is tens of times more: with the library's default
/// (up to 32 MB) reading a 5000-run file run by run grew to 540 MB; one run's headers fit
/// in far less. (Files
/// being written keep the default: bounded like this, writing the groups of 20 000 runs
/// took five times as long and used no less memory.)
const METADATA_CACHE_BYTES: usize = 2 << 20;

/// How files are opened for reading: with that bounded cache.
fn bounded_cache() -> hdf5::FileBuilder {
    let cache = hdf5::plist::file_access::MetadataCacheConfig {
        set_initial_size: true,
        initial_size: METADATA_CACHE_BYTES,
        min_size: METADATA_CACHE_BYTES / 2,
        max_size: METADATA_CACHE_BYTES,
        ..Default::default()
    };
    let mut b = hdf5::File::with_options();
    b.with_fapl(|p| p.mdc_config(&cache));
    b
}
