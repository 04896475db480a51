//! netCDF-4 dimension scales through HDF5's high-level `H5DS` API, which
//! `hdf5-metno-sys` does not bind (linked by `build.rs`).

use hdf5::{Dataset, Result};
use std::ffi::CString;
use std::os::raw::{c_char, c_int, c_uint};

type Hid = i64;

extern "C" {
    fn H5DSset_scale(dsid: Hid, dimname: *const c_char) -> c_int;
    fn H5DSattach_scale(did: Hid, dsid: Hid, idx: c_uint) -> c_int;
}

fn check(code: c_int, what: &str) -> Result<()> {
    if code < 0 {
        Err(hdf5::Error::from(format!("H5DS: {what} failed")))
    } else {
        Ok(())
    }
}

/// Make `ds` the dimension scale named `name` (a netCDF dimension and its coordinate).
pub fn set_scale(ds: &Dataset, name: &str) -> Result<()> {
    let c = CString::new(name).map_err(|e| hdf5::Error::from(e.to_string()))?;
    let id: Hid = ds.id();
    check(
        hdf5::sync::sync(|| unsafe { H5DSset_scale(id, c.as_ptr()) }),
        "set_scale",
    )
}

/// Attach `scale` to dimension `dim` of `ds`.
pub fn attach(ds: &Dataset, scale: &Dataset, dim: u32) -> Result<()> {
    let (d, s): (Hid, Hid) = (ds.id(), scale.id());
    check(
        hdf5::sync::sync(|| unsafe { H5DSattach_scale(d, s, dim) }),
        "attach_scale",
    )
}
