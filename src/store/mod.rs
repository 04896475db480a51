//! The HDF5 files: one per manifest, readable with h5py and with xarray (h5netcdf) as
//! netCDF-4, with named dimensions. This room owns every name of the layout (`layout`),
//! writes runs and files (`write`), reads them back for resume, assembly and checks
//! (`read`), and attaches netCDF dimension scales (`dimscale`).
//!
//! Crash safety: a finished run is appended to the sweep's journal (`journal`), and the
//! main file is only ever replaced whole, by renaming a complete new file over it,
//! streamed from the journal run by run. Killed at any moment, the main file is the
//! previous good one and every finished run survives in the journal, which a rerun
//! reuses (and so it does the `OUT.h5.parts/` files of earlier versions).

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
pub use write::{now_utc, write_file, write_part, write_runs, FileInfo, Visit};
