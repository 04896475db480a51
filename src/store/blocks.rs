//! Reading layout 4: each run a member of a block of runs on one grid (`blocks/<k>`),
//! its attributes columns over `run` at the root. Attribute columns are read a batch of
//! runs at a time and a block's small datasets once, so that reading every run in order
//! costs a few reads per run.

use super::layout::*;
use super::record::{Attr, StoredFront, StoredRun};
use crate::numerics::{FrontEvent, FrontEventKind};
use hdf5::types::{TypeDescriptor, VarLenUnicode};
use hdf5::{Dataset, File, Group, Result};
use ndarray::s;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

/// Runs whose attributes are read at once.
const BATCH: usize = 4096;

/// A column's values, of its type.
enum Values {
    F64(Vec<f64>),
    I64(Vec<i64>),
    Text(Vec<String>),
}

impl Values {
    fn read(ds: &Dataset, a: usize, b: usize) -> Result<Values> {
        Ok(match ds.dtype()?.to_descriptor()? {
            TypeDescriptor::Float(_) => Values::F64(ds.read_slice_1d::<f64, _>(s![a..b])?.to_vec()),
            TypeDescriptor::Integer(_) | TypeDescriptor::Unsigned(_) => {
                Values::I64(ds.read_slice_1d::<i64, _>(s![a..b])?.to_vec())
            }
            _ => Values::Text(
                ds.read_slice_1d::<VarLenUnicode, _>(s![a..b])?
                    .iter()
                    .map(|t| t.as_str().to_string())
                    .collect(),
            ),
        })
    }

    fn number(&self, i: usize) -> Option<f64> {
        match self {
            Values::F64(v) => Some(v[i]),
            Values::I64(v) => Some(v[i] as f64),
            Values::Text(_) => None,
        }
    }

    fn integer(&self, i: usize) -> Option<i64> {
        match self {
            Values::F64(v) => Some(v[i] as i64),
            Values::I64(v) => Some(v[i]),
            Values::Text(_) => None,
        }
    }

    fn text(&self, i: usize) -> Option<&str> {
        match self {
            Values::Text(v) => Some(&v[i]),
            _ => None,
        }
    }
}

/// One attribute's columns: its own, and that of values of another kind (if any).
struct Source {
    name: String,
    own: Dataset,
    other: Option<Dataset>,
}

/// The attribute columns of a batch of runs.
#[derive(Default)]
struct Batch {
    first: usize,
    len: usize,
    own: Vec<Values>,
    other: Vec<Option<Values>>,
    kinds: Vec<i8>,
}

/// What a block holds besides its members' big arrays, read once.
struct Block {
    s: Vec<f64>,
    outputs: Vec<i64>,
    time: ndarray::Array2<f64>,
    fields: Vec<Dataset>,
    series: Vec<Dataset>,
    component: Option<Dataset>,
    /// Each member's events, for a block of tracked fronts.
    events: Option<Vec<Vec<FrontEvent>>>,
}

/// A layout-4 file's runs.
pub struct BlockReader {
    ids: Vec<String>,
    index: HashMap<String, usize>,
    place: Vec<(usize, usize)>,
    sources: Vec<Source>,
    kind: Option<Dataset>,
    batch: RefCell<Batch>,
    groups: Group,
    blocks: RefCell<HashMap<usize, Rc<Block>>>,
}

impl BlockReader {
    pub fn open(file: &File) -> Result<BlockReader> {
        let ids: Vec<String> = file
            .dataset(ID)?
            .read_raw::<VarLenUnicode>()?
            .iter()
            .map(|s| s.as_str().to_string())
            .collect();
        let block = file.dataset(BLOCK)?.read_raw::<i64>()?;
        let member = file.dataset(MEMBER)?.read_raw::<i64>()?;
        if block.len() != ids.len() || member.len() != ids.len() {
            return Err(hdf5::Error::from(format!(
                "/{BLOCK} and /{MEMBER} are not over the runs of /{ID}"
            )));
        }
        let names = file.dataset(ATTRIBUTE_NAME)?.read_raw::<VarLenUnicode>()?;
        let mut sources = Vec::with_capacity(names.len());
        for name in names.iter().map(|n| n.as_str().to_string()) {
            let own = file.dataset(&name)?;
            let other = [TEXT_SUFFIX, NUMBER_SUFFIX]
                .iter()
                .find_map(|x| file.dataset(&format!("{name}{x}")).ok());
            sources.push(Source { name, own, other });
        }
        let index = ids
            .iter()
            .enumerate()
            .map(|(i, id)| (id.clone(), i))
            .collect();
        Ok(BlockReader {
            index,
            place: block
                .iter()
                .zip(&member)
                .map(|(&b, &m)| (b as usize, m as usize))
                .collect(),
            ids,
            kind: (!sources.is_empty())
                .then(|| file.dataset(ATTRIBUTE_KIND))
                .transpose()?,
            sources,
            batch: RefCell::new(Batch::default()),
            groups: file.group(BLOCKS)?,
            blocks: RefCell::new(HashMap::new()),
        })
    }

    pub fn ids(&self) -> &[String] {
        &self.ids
    }

    /// The attributes of run `i`, in the order of their names.
    fn attrs(&self, i: usize) -> Result<Vec<(String, Attr)>> {
        let mut b = self.batch.borrow_mut();
        if !(b.first..b.first + b.len).contains(&i) {
            let first = i / BATCH * BATCH;
            let end = (first + BATCH).min(self.ids.len());
            let mut own = Vec::with_capacity(self.sources.len());
            let mut other = Vec::with_capacity(self.sources.len());
            for c in &self.sources {
                own.push(Values::read(&c.own, first, end)?);
                other.push(
                    c.other
                        .as_ref()
                        .map(|d| Values::read(d, first, end))
                        .transpose()?,
                );
            }
            let kinds = match &self.kind {
                Some(k) => k
                    .read_slice_2d::<i8, _>(s![first..end, ..])?
                    .iter()
                    .copied()
                    .collect(),
                None => Vec::new(),
            };
            *b = Batch {
                first,
                len: end - first,
                own,
                other,
                kinds,
            };
        }
        let row = i - b.first;
        let n = self.sources.len();
        let mut attrs = Vec::new();
        for (k, c) in self.sources.iter().enumerate() {
            let (own, other) = (&b.own[k], b.other[k].as_ref());
            let missing = || {
                hdf5::Error::from(format!(
                    "run {}: attribute {} is not in its columns",
                    self.ids[i], c.name
                ))
            };
            let value = match b.kinds[row * n + k] {
                KIND_ABSENT => continue,
                KIND_NUMBER => Attr::Num(
                    match own {
                        Values::F64(v) => Some(v[row]),
                        _ => other.and_then(|o| o.number(row)),
                    }
                    .ok_or_else(missing)?,
                ),
                KIND_INTEGER => Attr::Int(
                    own.integer(row)
                        .or_else(|| other.and_then(|o| o.integer(row)))
                        .ok_or_else(missing)?,
                ),
                _ => Attr::Text(
                    own.text(row)
                        .or_else(|| other.and_then(|o| o.text(row)))
                        .ok_or_else(missing)?
                        .to_string(),
                ),
            };
            attrs.push((c.name.clone(), value));
        }
        Ok(attrs)
    }

    fn block(&self, k: usize) -> Result<Rc<Block>> {
        if let Some(b) = self.blocks.borrow().get(&k) {
            return Ok(b.clone());
        }
        let g = self.groups.group(&k.to_string())?;
        let events = if g.link_exists(COMPONENT.0) {
            let members = g.dataset(MEMBER)?.size();
            let mut per: Vec<Vec<FrontEvent>> = vec![Vec::new(); members];
            let em = g.dataset(EVENT_MEMBER)?.read_raw::<i64>()?;
            let numbers: Vec<Vec<f64>> = EVENT_NUMBERS
                .iter()
                .map(|(n, _, _)| g.dataset(n)?.read_raw::<f64>())
                .collect::<Result<_>>()?;
            let kinds = g.dataset(EVENT_KIND.0)?.read_raw::<VarLenUnicode>()?;
            for (e, (&m, k)) in em.iter().zip(&kinds).enumerate() {
                let kind = k
                    .as_str()
                    .parse::<FrontEventKind>()
                    .map_err(|_| hdf5::Error::from(format!("event {e}: unknown kind `{k}`")))?;
                let at = |c: usize| numbers[c].get(e).copied().unwrap_or(f64::NAN);
                per.get_mut(m as usize)
                    .ok_or_else(|| hdf5::Error::from(format!("event {e}: no member {m}")))?
                    .push(FrontEvent::from_numbers(kind, std::array::from_fn(at)));
            }
            Some(per)
        } else {
            None
        };
        let b = Rc::new(Block {
            s: g.dataset(S)?.read_raw::<f64>()?,
            outputs: g.dataset(OUTPUTS)?.read_raw::<i64>()?,
            time: g.dataset(OUTPUT_TIME)?.read_2d::<f64>()?,
            fields: FIELDS
                .iter()
                .map(|(n, _, _)| g.dataset(n))
                .collect::<Result<_>>()?,
            series: SERIES
                .iter()
                .map(|(n, _, _)| g.dataset(n))
                .collect::<Result<_>>()?,
            component: g.dataset(COMPONENT.0).ok(),
            events,
        });
        self.blocks.borrow_mut().insert(k, b.clone());
        Ok(b)
    }

    /// Run `id`; without its `fields` (and a tracked front's `component`), which are
    /// then left empty and not read, unless `whole`.
    pub fn run(&self, id: &str, whole: bool) -> Result<StoredRun> {
        let &i = self
            .index
            .get(id)
            .ok_or_else(|| hdf5::Error::from(format!("no run {id} in /{ID}")))?;
        let (k, m) = self.place[i];
        let b = self.block(k)?;
        let nt = usize::try_from(b.outputs[m]).unwrap_or(0);
        let ns = b.s.len();
        let time = b.time.row(m).iter().take(nt).copied().collect();
        let slab = |ds: &Dataset| -> Result<Vec<f64>> {
            if nt * ns == 0 || !whole {
                return Ok(Vec::new());
            }
            Ok(ds
                .read_slice_2d::<f64, _>(s![m, ..nt, ..])?
                .iter()
                .copied()
                .collect())
        };
        let row = |ds: &Dataset| -> Result<Vec<f64>> {
            if nt == 0 {
                return Ok(Vec::new());
            }
            Ok(ds.read_slice_1d::<f64, _>(s![m, ..nt])?.to_vec())
        };
        let front = match (&b.component, &b.events) {
            (Some(c), Some(events)) => Some(StoredFront {
                component: if nt * ns == 0 || !whole {
                    Vec::new()
                } else {
                    c.read_slice_2d::<i32, _>(s![m, ..nt, ..])?
                        .iter()
                        .copied()
                        .collect()
                },
                events: events[m].clone(),
            }),
            _ => None,
        };
        Ok(StoredRun {
            id: id.to_string(),
            attrs: self.attrs(i)?,
            time,
            s: b.s.clone(),
            fields: b.fields.iter().map(slab).collect::<Result<_>>()?,
            series: b.series.iter().map(row).collect::<Result<_>>()?,
            front,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::numerics::{FrontEvent, FrontEventKind};
    use crate::store::{read_file, write_file, Attr, FileInfo, StoredFront, StoredRun};

    fn run(id: &str, attrs: Vec<(&str, Attr)>, nt: usize, s: &[f64], front: bool) -> StoredRun {
        let ns = s.len();
        let value = |k: usize, i: usize| (id.len() * 1000 + k * 100 + i) as f64 * 0.125 - 3.0;
        StoredRun {
            id: id.into(),
            attrs: attrs.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            time: (0..nt).map(|i| i as f64 * 0.5).collect(),
            s: s.to_vec(),
            fields: (0..6)
                .map(|k| (0..nt * ns).map(|i| value(k, i)).collect())
                .collect(),
            series: (0..4)
                .map(|k| (0..nt).map(|i| value(k + 6, i)).collect())
                .collect(),
            front: front.then(|| StoredFront {
                component: (0..nt * ns).map(|i| (i % 3) as i32 - 1).collect(),
                events: vec![
                    FrontEvent {
                        time: 0.25,
                        kind: FrontEventKind::Pinch,
                        x: 1.0,
                        y: -0.0,
                        cells: 1e-3,
                        area: 2e-3,
                    },
                    FrontEvent {
                        time: 0.75,
                        kind: FrontEventKind::Closed,
                        x: f64::NAN,
                        y: 2.0,
                        cells: 0.0,
                        area: 5e-4,
                    },
                ],
            }),
        }
    }

    /// Bits of every number, so that NaN payloads and −0 count.
    fn bits(r: &StoredRun) -> String {
        let b = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let attrs: Vec<String> = r
            .attrs
            .iter()
            .map(|(k, a)| match a {
                Attr::Num(v) => format!("{k}=num:{:x}", v.to_bits()),
                Attr::Int(v) => format!("{k}=int:{v}"),
                Attr::Text(t) => format!("{k}=text:{t}"),
            })
            .collect();
        let front = r.front.as_ref().map(|f| {
            let ev: Vec<_> = f
                .events
                .iter()
                .map(|e| (e.kind, b(&[e.time, e.x, e.y, e.cells, e.area])))
                .collect();
            format!("{:?} {ev:?}", f.component)
        });
        format!(
            "{} {attrs:?} {:?} {:?} {:?} {:?} {front:?}",
            r.id,
            b(&r.time),
            b(&r.s),
            r.fields.iter().map(|f| b(f)).collect::<Vec<_>>(),
            r.series.iter().map(|f| b(f)).collect::<Vec<_>>()
        )
    }

    /// Layout 4 keeps every run as it was given, bit for bit, with the same attributes:
    /// absent ones absent, each of its kind, where an attribute takes several kinds over
    /// the runs (a summary column of numbers with a text, one of names with a number),
    /// NaN payloads and −0 kept; runs of one grid with fewer outputs, of another grid,
    /// and tracked fronts with their events, in blocks of their own.
    #[test]
    fn every_run_reads_back_bit_for_bit_whatever_its_attributes() {
        let payload = f64::from_bits(0x7ff8_0000_0000_1234);
        let grid = [0.0, 0.5, 1.0];
        let runs = vec![
            run(
                "ra",
                vec![
                    ("cells", Attr::Int(3)),
                    ("id", Attr::Text("ra".into())),
                    ("label", Attr::Num(1.0)),
                    ("radius", Attr::Num(-0.0)),
                    ("shape", Attr::Text("circle".into())),
                    ("steps", Attr::Int(1 << 40)),
                    ("forced_dt", Attr::Num(payload)),
                    ("only_here", Attr::Int(-7)),
                ],
                5,
                &grid,
                false,
            ),
            run(
                "rbb",
                vec![
                    ("cells", Attr::Int(3)),
                    ("label", Attr::Text("a".into())),
                    ("radius", Attr::Text("big".into())),
                    ("shape", Attr::Num(2.0)),
                    ("steps", Attr::Int(0)),
                    ("forced_dt", Attr::Num(f64::NAN)),
                ],
                2,
                &grid,
                false,
            ),
            run(
                "rccc",
                vec![
                    ("cells", Attr::Int(2)),
                    ("outline_text", Attr::Text("0 0\n1 0\n".into())),
                ],
                4,
                &[0.0, 3.0],
                false,
            ),
            run("rdddd", vec![("cells", Attr::Int(3))], 3, &grid, true),
            run("reeeee", vec![], 0, &grid, true),
        ];
        let dir = std::env::temp_dir().join(format!("tg-blocks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        let path = dir.join("kinds.h5");
        let info = FileInfo {
            name: "kinds".into(),
            manifest: "name: kinds\n".into(),
            manifest_file: "kinds.yaml".into(),
            axes: vec![],
            created: String::new(),
            shard: None,
            tool_version: String::new(),
        };
        write_file(&path, &info, &runs).expect("writing");
        let (_, back) = read_file(&path).expect("reading");
        assert_eq!(back.len(), runs.len());
        for (want, got) in runs.iter().zip(&back) {
            let mut want = want.clone();
            want.attrs.sort_by(|a, b| a.0.cmp(&b.0));
            assert_eq!(bits(&want), bits(got));
        }
        // The summary's read is the run without its bulk data, which it does not read.
        let reader = crate::store::Reader::open(&path).expect("opens");
        for got in &back {
            let mut want = got.clone();
            want.fields.iter_mut().for_each(Vec::clear);
            if let Some(front) = &mut want.front {
                front.component.clear();
            }
            let summary = reader.run_summary(&got.id).expect("the summary's read");
            assert_eq!(bits(&want), bits(&summary));
            // (NaN in an event: compared as printed.)
            assert_eq!(format!("{:?}", want.front), format!("{:?}", summary.front));
        }
        let f = hdf5::File::open(&path).expect("opens");
        // Three blocks: the first grid, the second, the first with tracked fronts.
        assert_eq!(f.group("blocks").unwrap().member_names().unwrap().len(), 3);
        // A column of the other kind for each attribute that takes two.
        for name in ["label", "radius", "shape"] {
            let other = [super::TEXT_SUFFIX, super::NUMBER_SUFFIX]
                .iter()
                .filter(|x| f.link_exists(&format!("{name}{x}")))
                .count();
            assert_eq!(other, 1, "{name}");
        }
        assert!(f.link_exists("only_here") && !f.link_exists("only_here_text"));
        write_file(&path, &info, &[]).expect("writing no runs");
        assert!(read_file(&path).expect("reading no runs").1.is_empty());
        std::fs::remove_dir_all(&dir).ok();
    }
}
