//! Where the stored runs of a sweep are kept while its result file is written: in
//! earlier result files, in the journal, or in the part files of earlier versions. Each
//! run is read back when the file being written asks for it, one at a time.

use crate::store::journal::{self, Entry};
use crate::store::{Pass, Reader, StoredRun};
use std::path::PathBuf;

/// Where one stored run is.
#[derive(Clone, Debug)]
pub enum Kept {
    /// In the result file `Shelf::files[i]`.
    File(usize),
    /// In the journal: its record's payload, `len` bytes from byte `offset` (a
    /// [`journal::Entry`] but for the id, which the sweep knows).
    Journal { offset: u64, len: u64 },
    /// In a part file of an earlier version (`OUT.h5.parts/<id>.h5`).
    Part(PathBuf),
}

/// The files stored runs are read from, open.
#[derive(Default)]
pub struct Shelf {
    pub files: Vec<Reader>,
    pub journal: Option<journal::Reader>,
    buf: Vec<u8>,
}

impl Shelf {
    /// The file a run kept as `kept` is in, for messages.
    pub fn file_of(&self, kept: &Kept) -> String {
        match kept {
            Kept::File(i) => self.files[*i].path().display().to_string(),
            Kept::Part(path) => path.display().to_string(),
            Kept::Journal { .. } => self
                .journal
                .as_ref()
                .map(|j| j.path().display().to_string())
                .unwrap_or_default(),
        }
    }

    /// Call `f` with run `id`, read from where `kept` says, as much of it as `pass`
    /// needs (a result file's bulk data only for [`Pass::Whole`]; a journal's record is
    /// read whole, its checksum being over all of it); an error names the file.
    pub fn visit(
        &mut self,
        id: &str,
        kept: &Kept,
        pass: Pass,
        f: &mut dyn FnMut(&StoredRun) -> hdf5::Result<()>,
    ) -> hdf5::Result<()> {
        let read = |r: &Reader| match pass {
            Pass::Summary => r.run_summary(id),
            Pass::Whole => r.run(id),
        };
        let run = match kept {
            Kept::File(i) => read(&self.files[*i]).map_err(|e| e.to_string()),
            Kept::Part(path) => Reader::open(path)
                .and_then(|r| read(&r))
                .map_err(|e| e.to_string()),
            Kept::Journal { offset, len } => match &self.journal {
                Some(j) => {
                    let entry = Entry {
                        id: id.to_string(),
                        offset: *offset,
                        len: *len,
                    };
                    j.read(&entry, &mut self.buf)
                }
                None => Err(format!("run {id}: the journal is not open")),
            },
        }
        .map_err(hdf5::Error::from)?;
        f(&run)
    }
}
