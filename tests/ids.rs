//! Run ids are part of the output files' contract: a refactor keeps every one. The
//! manifests of `tests/fixtures/ids/` cover every branch of the id (every shape, written
//! as integers and as floats, each scheme, integrator, limiter and front, forced steps,
//! time tolerances, the secretion laws, `auto`, ranges and the numbers at the edges of
//! exponent notation); `tests/fixtures/ids.txt` holds, for each of their runs, the id
//! and the parameters it was hashed from, as the tool computed them when the file was
//! written. `TISSUEGROWTH_BLESS=1 cargo test --test ids` rewrites it, for a change that
//! means to change ids (say so in the commit).
use std::fmt::Write;
use tissuegrowth::experiment::parse_manifest;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/ids");
const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/ids.txt");

/// The fixture manifests, `(file name, text)`, in the order of their names.
fn fixtures() -> Vec<(String, String)> {
    let mut files: Vec<_> = std::fs::read_dir(DIR)
        .expect("the fixture directory")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|path| {
            let name = path.file_name().and_then(|n| n.to_str()).expect("a name");
            let text = std::fs::read_to_string(path).expect("the fixture");
            (name.to_string(), text)
        })
        .collect()
}

fn listing() -> String {
    let mut out = String::new();
    for (name, text) in fixtures() {
        let m = parse_manifest(&text, &name).unwrap_or_else(|e| panic!("{e}"));
        for run in &m.runs {
            let params: Vec<String> = run.params.iter().map(|(k, v)| format!("{k}={v}")).collect();
            writeln!(out, "{name} {} {}", run.id, params.join(";")).expect("a string");
        }
    }
    out
}

#[test]
fn every_fixture_run_keeps_its_id_and_its_parameters() {
    let now = listing();
    if std::env::var_os("TISSUEGROWTH_BLESS").is_some() {
        std::fs::write(GOLDEN, &now).expect("writing the golden file");
        return;
    }
    let golden = std::fs::read_to_string(GOLDEN).expect("tests/fixtures/ids.txt");
    let (a, b): (Vec<&str>, Vec<&str>) = (golden.lines().collect(), now.lines().collect());
    let changed: Vec<String> = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| x != y)
        .take(5)
        .map(|(x, y)| format!("was {x}\nnow {y}"))
        .collect();
    assert!(
        changed.is_empty() && a.len() == b.len(),
        "{} runs in the golden file, {} now; first differences:\n{}",
        a.len(),
        b.len(),
        changed.join("\n")
    );
    // The golden file is a test only if it has runs of every kind in it.
    assert!(a.len() >= 250, "{} runs", a.len());
}

/// A sweep builds each run from the grid when it computes it (`Grid::planned`): the same
/// run, id, parameters and spec, as the expanded manifest's, for every fixture run; and a
/// shard's runs are the grid's runs it selects.
#[test]
fn the_grid_builds_every_run_as_the_manifest_expands_it() {
    use tissuegrowth::experiment::{parse_grid, Grid};
    let mut runs = 0;
    for (name, text) in fixtures() {
        let m = parse_manifest(&text, &name).unwrap_or_else(|e| panic!("{e}"));
        let g = parse_grid(&text, &name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.len(), m.runs.len(), "{name}");
        assert_eq!((&g.name, &g.axes), (&m.name, &m.axes), "{name}");
        for (i, want) in m.runs.iter().enumerate() {
            let got = g.planned(i);
            assert_eq!(g.id(i), want.id, "{name} run {i}");
            assert_eq!(Grid::key_of(&want.id), Some(g.key(i)), "{name} run {i}");
            assert_eq!(got.id, want.id, "{name} run {i}");
            assert_eq!(got.params, want.params, "{name} run {i}");
            assert_eq!(got.label, want.label, "{name} run {i}");
            assert_eq!(
                format!("{:?}", got.spec),
                format!("{:?}", want.spec),
                "{name} run {i}"
            );
        }
        runs += g.len();
        if g.len() >= 3 {
            let keep = [g.len() - 1, 0, 1];
            let shard = g.select(&keep);
            let ids: Vec<String> = (0..shard.len()).map(|i| shard.planned(i).id).collect();
            let want: Vec<String> = keep.iter().map(|&k| m.runs[k].id.clone()).collect();
            assert_eq!(ids, want, "{name}: a selection of its runs");
        }
    }
    assert!(runs >= 250, "{runs} runs");
    assert_eq!(Grid::key_of("r0123456789ab"), Some(0x0123_4567_89ab));
    for not_an_id in [
        "r0123456789aB",
        "r0123456789a",
        "x0123456789ab",
        "r0123456789abc",
        "",
    ] {
        assert_eq!(Grid::key_of(not_an_id), None, "{not_an_id}");
    }
}
