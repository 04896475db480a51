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
                    .push(FrontEvent {
                        time: at(0),
                        kind,
                        x: at(1),
                        y: at(2),
                        cells: at(3),
                        area: at(4),
                    });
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

    pub fn run(&self, id: &str) -> Result<StoredRun> {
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
            if nt * ns == 0 {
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
                component: if nt * ns == 0 {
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
