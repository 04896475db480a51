//! The journal of an unfinished sweep: every finished run appended, as one checksummed
//! record, to one file beside the output (`OUT.h5.journal`), so that a killed sweep keeps
//! what it finished without a file or an fsync per run. The result file is later
//! streamed from it, run by run, and it is removed once that file is in place.
//!
//! The format (every number little-endian; docs/hdf5-layout.md, "The journal"):
//!
//! ```text
//! file    MAGIC (16 bytes) · FORMAT_VERSION (u32) · 0 (u32)          = FILE_HEADER_LEN
//! record  RECORD_MAGIC (u32) · payload length (u64) · CRC-32 of the payload (u32) ·
//!         CRC-32 of the 16 bytes before (u32)                        = RECORD_HEADER_LEN
//!         payload: one run (`encode`)
//! ```
//!
//! A record whose header does not check out ends the journal there (a torn tail: a kill
//! or a full disk in the middle of a write); a record whose header checks out but whose
//! payload does not is skipped, with a message, and the next record read. Either way its
//! run is computed again. The last record of an id wins.

use super::record::{Attr, StoredFront, StoredRun};
use crate::numerics::{FrontEvent, FrontEventKind};
use std::fs::File;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The first bytes of a journal.
pub const MAGIC: &[u8; 16] = b"tissuegrowth-jnl";
/// The version of the record format below; a journal of another version is not read.
pub const FORMAT_VERSION: u32 = 1;
/// Magic, version and a reserved zero.
pub const FILE_HEADER_LEN: u64 = 24;
/// The first four bytes of every record: `TGRN`.
pub const RECORD_MAGIC: u32 = u32::from_le_bytes(*b"TGRN");
/// Magic, payload length, payload checksum, header checksum.
pub const RECORD_HEADER_LEN: usize = 20;
/// Group commit: a record is flushed to disk (fdatasync) at most this long after it was
/// written…
pub const SYNC_INTERVAL: Duration = Duration::from_secs(1);
/// …or as soon as this many bytes wait for a flush.
pub const SYNC_BYTES: u64 = 64 << 20;

/// Where the finished runs of an unfinished sweep into `out` are kept.
pub fn journal_path(out: &Path) -> PathBuf {
    let mut name = out
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".journal");
    out.with_file_name(name)
}

/// One run's record in a journal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    pub id: String,
    /// Byte offset of the payload.
    pub offset: u64,
    pub len: u64,
}

/// What a journal holds: its good records in the order written, where the good part ends,
/// and what was wrong with the rest, in words naming the file.
#[derive(Debug, Default)]
pub struct Scan {
    pub entries: Vec<Entry>,
    /// Bytes from the start that are whole records (a writer appends from here).
    pub good_len: u64,
    pub problems: Vec<String>,
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> String {
    format!("{}: {e}", path.display())
}

/// Read the journal at `path` (absent: empty). An unreadable file or one of another
/// format is an error; damage inside it is in [`Scan::problems`].
pub fn scan(path: &Path) -> Result<Scan, String> {
    let mut f = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Scan::default()),
        Err(e) => return Err(io_err(path, e)),
    };
    let size = f.metadata().map_err(|e| io_err(path, e))?.len();
    let mut scan = Scan::default();
    if size < FILE_HEADER_LEN {
        // Killed before its header was written: nothing in it.
        if size > 0 {
            scan.problems.push(format!(
                "{}: {size} bytes, shorter than a journal's header: no runs in it",
                path.display()
            ));
        }
        return Ok(scan);
    }
    let mut header = [0u8; FILE_HEADER_LEN as usize];
    f.read_exact(&mut header).map_err(|e| io_err(path, e))?;
    check_file_header(&header).map_err(|e| io_err(path, e))?;
    let mut pos = FILE_HEADER_LEN;
    let mut reader = std::io::BufReader::with_capacity(1 << 20, f);
    let mut payload = Vec::new();
    loop {
        scan.good_len = pos;
        if pos == size {
            break;
        }
        let mut h = [0u8; RECORD_HEADER_LEN];
        let torn = |what: &str| {
            format!(
                "{}: the record at byte {pos} is cut off ({what}): the journal is read up to there and that run computed again",
                path.display()
            )
        };
        if size - pos < RECORD_HEADER_LEN as u64 {
            scan.problems.push(torn("a partial record header"));
            break;
        }
        reader.read_exact(&mut h).map_err(|e| io_err(path, e))?;
        let Some((len, crc)) = parse_record_header(&h) else {
            scan.problems.push(torn("its header fails its checksum"));
            break;
        };
        let start = pos + RECORD_HEADER_LEN as u64;
        if size - start < len {
            scan.problems
                .push(torn("its payload is shorter than its header says"));
            break;
        }
        payload.resize(len as usize, 0);
        reader
            .read_exact(&mut payload)
            .map_err(|e| io_err(path, e))?;
        pos = start + len;
        if crc32(&payload) != crc {
            scan.problems.push(format!(
                "{}: the record at byte {} fails its checksum (damaged on disk?): ignored, its run is computed again",
                path.display(),
                start - RECORD_HEADER_LEN as u64
            ));
            continue;
        }
        match Decoder::new(&payload).string() {
            Ok(id) => scan.entries.push(Entry {
                id,
                offset: start,
                len,
            }),
            Err(e) => scan.problems.push(format!(
                "{}: the record at byte {}: {e}: ignored, its run is computed again",
                path.display(),
                start - RECORD_HEADER_LEN as u64
            )),
        }
    }
    Ok(scan)
}

fn file_header() -> [u8; FILE_HEADER_LEN as usize] {
    let mut h = [0u8; FILE_HEADER_LEN as usize];
    h[..16].copy_from_slice(MAGIC);
    h[16..20].copy_from_slice(&FORMAT_VERSION.to_le_bytes());
    h
}

fn check_file_header(h: &[u8]) -> Result<(), String> {
    if &h[..16] != MAGIC {
        return Err("not a tissuegrowth journal (its first bytes differ)".into());
    }
    let version = u32::from_le_bytes([h[16], h[17], h[18], h[19]]);
    if version != FORMAT_VERSION {
        return Err(format!(
            "a journal of format {version}, this tool reads {FORMAT_VERSION}: finish that sweep with the tool that began it, or remove the journal"
        ));
    }
    Ok(())
}

fn record_header(payload: &[u8]) -> [u8; RECORD_HEADER_LEN] {
    let mut h = [0u8; RECORD_HEADER_LEN];
    h[0..4].copy_from_slice(&RECORD_MAGIC.to_le_bytes());
    h[4..12].copy_from_slice(&(payload.len() as u64).to_le_bytes());
    h[12..16].copy_from_slice(&crc32(payload).to_le_bytes());
    let own = crc32(&h[..16]);
    h[16..20].copy_from_slice(&own.to_le_bytes());
    h
}

/// The payload's length and checksum, if the header is whole and checks out.
fn parse_record_header(h: &[u8; RECORD_HEADER_LEN]) -> Option<(u64, u32)> {
    let word = |i: usize| u32::from_le_bytes([h[i], h[i + 1], h[i + 2], h[i + 3]]);
    if word(0) != RECORD_MAGIC || word(16) != crc32(&h[..16]) {
        return None;
    }
    let len = u64::from_le_bytes(h[4..12].try_into().ok()?);
    Some((len, word(12)))
}

/// A journal open for appending finished runs, with group commit.
pub struct Writer {
    path: PathBuf,
    file: File,
    len: u64,
    unsynced: u64,
    /// When the oldest record not yet flushed was written.
    oldest_unsynced: Option<Instant>,
    buf: Vec<u8>,
}

impl Writer {
    /// Open (or create) the journal at `path` for appending after its good records,
    /// cutting off a torn tail so that new records follow whole ones.
    pub fn open(path: &Path, good_len: u64) -> Result<Writer, String> {
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| io_err(path, e))?;
        let mut len = good_len;
        let size = file.metadata().map_err(|e| io_err(path, e))?.len();
        // Shorter than scanned: removed or replaced since; begin a new journal.
        if len < FILE_HEADER_LEN || size < len {
            file.set_len(0).map_err(|e| io_err(path, e))?;
            file.write_all(&file_header())
                .map_err(|e| io_err(path, e))?;
            len = FILE_HEADER_LEN;
        } else {
            file.set_len(len).map_err(|e| io_err(path, e))?;
        }
        file.seek(SeekFrom::Start(len))
            .map_err(|e| io_err(path, e))?;
        Ok(Writer {
            path: path.to_path_buf(),
            file,
            len,
            unsynced: 0,
            oldest_unsynced: None,
            buf: Vec::new(),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Append one run in one write, so that once this returns a killed process keeps it
    /// (the kernel has the bytes); on disk it is once [`Writer::sync`] has run. A failed
    /// write (a full disk) is cut off again, leaving the journal whole.
    pub fn append(&mut self, run: &StoredRun) -> Result<Entry, String> {
        let mut payload = std::mem::take(&mut self.buf);
        payload.clear();
        payload.resize(RECORD_HEADER_LEN, 0);
        encode(run, &mut payload);
        let header = record_header(&payload[RECORD_HEADER_LEN..]);
        payload[..RECORD_HEADER_LEN].copy_from_slice(&header);
        let written = self.file.write_all(&payload);
        self.buf = payload;
        if let Err(e) = written {
            let _ = self.file.set_len(self.len);
            let _ = self.file.seek(SeekFrom::Start(self.len));
            return Err(io_err(&self.path, e));
        }
        let n = self.buf.len() as u64;
        let entry = Entry {
            id: run.id.clone(),
            offset: self.len + RECORD_HEADER_LEN as u64,
            len: n - RECORD_HEADER_LEN as u64,
        };
        self.len += n;
        self.unsynced += n;
        self.oldest_unsynced.get_or_insert_with(Instant::now);
        Ok(entry)
    }

    /// When the records written so far must be flushed by (`None`: nothing waits).
    pub fn sync_due(&self) -> Option<Instant> {
        let oldest = self.oldest_unsynced?;
        if self.unsynced >= SYNC_BYTES {
            return Some(oldest);
        }
        Some(oldest + SYNC_INTERVAL)
    }

    /// Flush every record written to disk.
    pub fn sync(&mut self) -> Result<(), String> {
        if self.oldest_unsynced.is_none() {
            return Ok(());
        }
        self.file.sync_data().map_err(|e| io_err(&self.path, e))?;
        self.unsynced = 0;
        self.oldest_unsynced = None;
        Ok(())
    }
}

/// Reads runs back from a journal by their entries.
pub struct Reader {
    path: PathBuf,
    file: File,
}

impl Reader {
    pub fn open(path: &Path) -> Result<Reader, String> {
        Ok(Reader {
            path: path.to_path_buf(),
            file: File::open(path).map_err(|e| io_err(path, e))?,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The run of `entry` (checked again: the file may have changed since the scan).
    pub fn read(&self, entry: &Entry, buf: &mut Vec<u8>) -> Result<StoredRun, String> {
        use std::os::unix::fs::FileExt;
        let header_at = entry.offset - RECORD_HEADER_LEN as u64;
        buf.resize(RECORD_HEADER_LEN + entry.len as usize, 0);
        self.file
            .read_exact_at(buf, header_at)
            .map_err(|e| io_err(&self.path, e))?;
        let h: &[u8; RECORD_HEADER_LEN] = buf[..RECORD_HEADER_LEN]
            .try_into()
            .map_err(|_| io_err(&self.path, "short record"))?;
        let payload = &buf[RECORD_HEADER_LEN..];
        match parse_record_header(h) {
            Some((len, crc)) if len == entry.len && crc32(payload) == crc => {}
            _ => {
                return Err(format!(
                    "{}: the record of run {} at byte {header_at} changed since it was read",
                    self.path.display(),
                    entry.id
                ))
            }
        }
        decode(payload).map_err(|e| {
            format!(
                "{}: the record at byte {header_at}: {e}",
                self.path.display()
            )
        })
    }
}

// The payload: the id first (the scan reads only it), then the rest of the run.
const TAG_NUM: u8 = 0;
const TAG_INT: u8 = 1;
const TAG_TEXT: u8 = 2;

/// Append `run`'s payload to `out`; floats by their bits, so that the file written from
/// the journal holds the numbers computed, bit for bit.
pub fn encode(run: &StoredRun, out: &mut Vec<u8>) {
    let string = |out: &mut Vec<u8>, s: &str| {
        out.extend_from_slice(&(s.len() as u64).to_le_bytes());
        out.extend_from_slice(s.as_bytes());
    };
    let floats = |out: &mut Vec<u8>, v: &[f64]| {
        out.extend_from_slice(&(v.len() as u64).to_le_bytes());
        out.reserve(8 * v.len());
        for x in v {
            out.extend_from_slice(&x.to_le_bytes());
        }
    };
    string(out, &run.id);
    out.extend_from_slice(&(run.attrs.len() as u64).to_le_bytes());
    for (k, v) in &run.attrs {
        string(out, k);
        match v {
            Attr::Num(x) => {
                out.push(TAG_NUM);
                out.extend_from_slice(&x.to_le_bytes());
            }
            Attr::Int(i) => {
                out.push(TAG_INT);
                out.extend_from_slice(&i.to_le_bytes());
            }
            Attr::Text(s) => {
                out.push(TAG_TEXT);
                string(out, s);
            }
        }
    }
    floats(out, &run.time);
    floats(out, &run.s);
    for group in [&run.fields, &run.series] {
        out.extend_from_slice(&(group.len() as u64).to_le_bytes());
        for v in group {
            floats(out, v);
        }
    }
    match &run.front {
        None => out.push(0),
        Some(front) => {
            out.push(1);
            out.extend_from_slice(&(front.component.len() as u64).to_le_bytes());
            for c in &front.component {
                out.extend_from_slice(&c.to_le_bytes());
            }
            out.extend_from_slice(&(front.events.len() as u64).to_le_bytes());
            for e in &front.events {
                string(out, e.kind.name());
                for x in [e.time, e.x, e.y, e.cells, e.area] {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
    }
}

struct Decoder<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Decoder<'a> {
    fn new(data: &'a [u8]) -> Self {
        Decoder { data, pos: 0 }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.data.len())
            .ok_or_else(|| format!("payload ends early (byte {} of it)", self.pos))?;
        let s = &self.data[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }

    fn bytes8(&mut self) -> Result<[u8; 8], String> {
        let mut b = [0u8; 8];
        b.copy_from_slice(self.take(8)?);
        Ok(b)
    }

    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.bytes8()?))
    }

    fn i64(&mut self) -> Result<i64, String> {
        Ok(i64::from_le_bytes(self.bytes8()?))
    }

    /// A count of items of `size` bytes each, refused if the payload cannot hold them.
    fn count(&mut self, size: usize) -> Result<usize, String> {
        let n = u64::from_le_bytes(self.bytes8()?);
        let left = (self.data.len() - self.pos) as u64;
        if n.saturating_mul(size.max(1) as u64) > left {
            return Err(format!(
                "a count of {n} at byte {} overruns the payload",
                self.pos
            ));
        }
        Ok(n as usize)
    }

    fn string(&mut self) -> Result<String, String> {
        let n = self.count(1)?;
        let at = self.pos;
        String::from_utf8(self.take(n)?.to_vec())
            .map_err(|_| format!("text at byte {at} is not UTF-8"))
    }

    fn floats(&mut self) -> Result<Vec<f64>, String> {
        let n = self.count(8)?;
        let raw = self.take(8 * n)?;
        Ok(raw
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect())
    }

    fn float_groups(&mut self) -> Result<Vec<Vec<f64>>, String> {
        let n = self.count(8)?;
        (0..n).map(|_| self.floats()).collect()
    }
}

/// The run of a payload written by [`encode`].
pub fn decode(payload: &[u8]) -> Result<StoredRun, String> {
    let mut d = Decoder::new(payload);
    let id = d.string()?;
    let n = d.count(9)?;
    let mut attrs = Vec::with_capacity(n);
    for _ in 0..n {
        let k = d.string()?;
        let v = match d.u8()? {
            TAG_NUM => Attr::Num(d.f64()?),
            TAG_INT => Attr::Int(d.i64()?),
            TAG_TEXT => Attr::Text(d.string()?),
            t => return Err(format!("attribute {k}: unknown tag {t}")),
        };
        attrs.push((k, v));
    }
    let time = d.floats()?;
    let s = d.floats()?;
    let fields = d.float_groups()?;
    let series = d.float_groups()?;
    let front = match d.u8()? {
        0 => None,
        1 => {
            let n = d.count(4)?;
            let raw = d.take(4 * n)?;
            let component = raw
                .chunks_exact(4)
                .map(|c| i32::from_le_bytes(c.try_into().unwrap_or([0; 4])))
                .collect();
            let n = d.count(48)?;
            let mut events = Vec::with_capacity(n);
            for _ in 0..n {
                let name = d.string()?;
                let kind = name
                    .parse::<FrontEventKind>()
                    .map_err(|_| format!("unknown event kind `{name}`"))?;
                events.push(FrontEvent {
                    kind,
                    time: d.f64()?,
                    x: d.f64()?,
                    y: d.f64()?,
                    cells: d.f64()?,
                    area: d.f64()?,
                });
            }
            Some(StoredFront { component, events })
        }
        t => return Err(format!("unknown front tag {t}")),
    };
    if d.pos != payload.len() {
        return Err(format!(
            "{} bytes left over after the run",
            payload.len() - d.pos
        ));
    }
    Ok(StoredRun {
        id,
        attrs,
        time,
        s,
        fields,
        series,
        front,
    })
}

/// CRC-32 (IEEE 802.3, the one of zlib and Python's `zlib.crc32`), eight bytes a step.
pub fn crc32(data: &[u8]) -> u32 {
    let t = &CRC_TABLES;
    let mut crc = !0u32;
    let mut chunks = data.chunks_exact(8);
    for c in &mut chunks {
        let lo = crc ^ u32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        let hi = u32::from_le_bytes([c[4], c[5], c[6], c[7]]);
        crc = t[7][(lo & 0xff) as usize]
            ^ t[6][((lo >> 8) & 0xff) as usize]
            ^ t[5][((lo >> 16) & 0xff) as usize]
            ^ t[4][(lo >> 24) as usize]
            ^ t[3][(hi & 0xff) as usize]
            ^ t[2][((hi >> 8) & 0xff) as usize]
            ^ t[1][((hi >> 16) & 0xff) as usize]
            ^ t[0][(hi >> 24) as usize];
    }
    for &b in chunks.remainder() {
        crc = t[0][((crc ^ u32::from(b)) & 0xff) as usize] ^ (crc >> 8);
    }
    !crc
}

const CRC_TABLES: [[u32; 256]; 8] = crc_tables();

const fn crc_tables() -> [[u32; 256]; 8] {
    let mut t = [[0u32; 256]; 8];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
            k += 1;
        }
        t[0][i] = c;
        i += 1;
    }
    let mut i = 0;
    while i < 256 {
        let mut k = 1;
        while k < 8 {
            let prev = t[k - 1][i];
            t[k][i] = (prev >> 8) ^ t[0][(prev & 0xff) as usize];
            k += 1;
        }
        i += 1;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(id: &str, k: usize) -> StoredRun {
        StoredRun {
            id: id.into(),
            attrs: vec![
                ("diffusivity".into(), Attr::Num(1e-3 * k as f64)),
                ("steps".into(), Attr::Int(k as i64 - 3)),
                ("outcome".into(), Attr::Text("completed ü".into())),
                (
                    "nan".into(),
                    Attr::Num(f64::from_bits(0x7ff8_0000_dead_beef)),
                ),
            ],
            time: vec![0.0, 0.5, -0.0],
            s: (0..k).map(|i| i as f64 / 3.0).collect(),
            fields: vec![vec![f64::NAN, 1.0, 2.5]; 6],
            series: vec![vec![3.0, f64::INFINITY]; 4],
            front: (k % 2 == 0).then(|| StoredFront {
                component: vec![0, -1, 2],
                events: vec![FrontEvent {
                    time: 1.5,
                    kind: FrontEventKind::Pinch,
                    x: 0.1,
                    y: -0.2,
                    cells: 3e-3,
                    area: 4e-4,
                }],
            }),
        }
    }

    fn bits(r: &StoredRun) -> Vec<u8> {
        let mut v = Vec::new();
        encode(r, &mut v);
        v
    }

    #[test]
    fn crc32_is_zlibs() {
        assert_eq!(crc32(b""), 0);
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        let long: Vec<u8> = (0..1000u32).map(|i| (i * 7 % 251) as u8).collect();
        let bytewise = long.iter().fold(!0u32, |c, &b| {
            CRC_TABLES[0][((c ^ u32::from(b)) & 0xff) as usize] ^ (c >> 8)
        });
        assert_eq!(crc32(&long), !bytewise);
    }

    #[test]
    fn a_run_comes_back_bit_for_bit() {
        for k in [3, 4] {
            let r = run("r1", k);
            let back = decode(&bits(&r)).expect("decodes");
            assert_eq!(bits(&back), bits(&r));
            assert_eq!(back.id, r.id);
            assert_eq!(back.front, r.front);
        }
    }

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("tg-journal-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("temp dir");
        d
    }

    fn written(path: &Path, n: usize) -> Vec<u64> {
        let mut w = Writer::open(path, 0).expect("opens");
        let mut ends = Vec::new();
        for k in 0..n {
            w.append(&run(&format!("r{k}"), 3 + k)).expect("appends");
            ends.push(w.len);
        }
        w.sync().expect("syncs");
        ends
    }

    #[test]
    fn a_torn_tail_is_ignored_and_cut_off_before_appending() {
        let d = dir("torn");
        let path = d.join("out.h5.journal");
        let ends = written(&path, 3);
        let full = std::fs::read(&path).expect("read");
        // Cut anywhere inside the last record: the first two stay, with a message.
        for cut in ends[1] + 1..ends[2] {
            std::fs::write(&path, &full[..cut as usize]).expect("write");
            let s = scan(&path).expect("scans");
            let ids: Vec<&str> = s.entries.iter().map(|e| e.id.as_str()).collect();
            assert_eq!(ids, ["r0", "r1"], "cut at {cut}");
            assert_eq!(s.good_len, ends[1]);
            assert!(s.problems[0].contains("cut off"), "{:?}", s.problems);
        }
        // A writer continues after the good records.
        let mut w = Writer::open(&path, ends[1]).expect("opens");
        w.append(&run("r9", 5)).expect("appends");
        let s = scan(&path).expect("scans");
        let ids: Vec<&str> = s.entries.iter().map(|e| e.id.as_str()).collect();
        assert_eq!(ids, ["r0", "r1", "r9"]);
        assert!(s.problems.is_empty());
        let r = Reader::open(&path).expect("opens");
        let mut buf = Vec::new();
        let back = r.read(&s.entries[2], &mut buf).expect("reads");
        assert_eq!(bits(&back), bits(&run("r9", 5)));
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_damaged_payload_is_skipped_with_a_message() {
        let d = dir("crc");
        let path = d.join("out.h5.journal");
        let ends = written(&path, 3);
        let mut bytes = std::fs::read(&path).expect("read");
        let inside = (ends[0] + RECORD_HEADER_LEN as u64 + 40) as usize;
        bytes[inside] ^= 0x10;
        std::fs::write(&path, &bytes).expect("write");
        let s = scan(&path).expect("scans");
        let ids: Vec<&str> = s.entries.iter().map(|e| e.id.as_str()).collect();
        assert_eq!(ids, ["r0", "r2"]);
        assert_eq!(s.good_len, ends[2]);
        assert!(
            s.problems[0].contains("out.h5.journal") && s.problems[0].contains("checksum"),
            "{:?}",
            s.problems
        );
        // A damaged record header ends the journal there.
        bytes[inside] ^= 0x10;
        bytes[ends[0] as usize + 5] ^= 1;
        std::fs::write(&path, &bytes).expect("write");
        let s = scan(&path).expect("scans");
        assert_eq!(s.entries.len(), 1);
        assert_eq!(s.good_len, ends[0]);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn another_file_is_refused_naming_it() {
        let d = dir("foreign");
        let path = d.join("x.journal");
        std::fs::write(&path, vec![b'x'; 100]).expect("write");
        let e = scan(&path).expect_err("refused");
        assert!(
            e.contains("x.journal") && e.contains("not a tissuegrowth journal"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}
