//! Shared builders for the physics tests.
#![allow(dead_code)]

use tissuegrowth::geometry::{PoreShape, Substrate, TrenchProfile};
use tissuegrowth::model::{Physics, SecretionLaw};
use tissuegrowth::numerics::Integrator;
use tissuegrowth::simulation::{Numerics, RunSpec, Scheme, TimeSpec};

pub const TAU: f64 = std::f64::consts::TAU;

pub fn physics(d: f64, a: f64) -> Physics {
    Physics {
        diffusivity: d,
        depletion_rate: a,
        ..Physics::default()
    }
}

pub fn spec(
    substrate: Substrate,
    physics: Physics,
    scheme: Scheme,
    cells: usize,
    end: f64,
    every: f64,
) -> RunSpec {
    RunSpec {
        substrate,
        physics,
        numerics: Numerics::new(scheme, cells),
        time: TimeSpec::every(end, every),
    }
}

pub fn with_integrator(mut s: RunSpec, integrator: Integrator) -> RunSpec {
    s.numerics.integrator = integrator;
    s
}

pub fn cosine() -> Substrate {
    Substrate::Trench(TrenchProfile::Cosine {
        mean: 2.0,
        amplitude: 0.5,
        wavenumber: 3,
        period: TAU,
    })
}

pub fn circle(r: f64) -> Substrate {
    Substrate::Pore(PoreShape::circle(r))
}

/// Regular n-gon of perimeter 9 mm (the paper's `figVariousShapes`).
pub fn polygon9(n: usize) -> Substrate {
    Substrate::Pore(PoreShape::regular_polygon(n, 9.0 / n as f64, 0.0))
}

/// The four bioscaffold pores with this project's documented default sizes.
pub fn bioscaffolds() -> Vec<(&'static str, Substrate)> {
    vec![
        ("circle", Substrate::Pore(PoreShape::circle(0.5))),
        ("semicircle", Substrate::Pore(PoreShape::semicircle(0.75))),
        (
            "square",
            Substrate::Pore(PoreShape::regular_polygon(4, 1.0, 0.0)),
        ),
        (
            "cross",
            Substrate::Pore(PoreShape::cross(0.75, 0.5).expect("a valid cross")),
        ),
    ]
}

pub fn concave_only(mut p: Physics) -> Physics {
    p.secretion_law = SecretionLaw::ConcaveOnly;
    p
}

/// A scratch directory for one test's files; `run` is `tissuegrowth run FILE` in it.
/// Removed when dropped.
pub struct Scratch(pub std::path::PathBuf);

impl Scratch {
    pub fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("tg-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch directory");
        Scratch(dir)
    }
    pub fn write(&self, name: &str, text: &str) -> std::path::PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, text).expect("a scratch file");
        path
    }
    pub fn run(&self, file: &std::path::Path) -> std::process::Output {
        std::process::Command::new(env!("CARGO_BIN_EXE_tissuegrowth"))
            .current_dir(&self.0)
            .arg("run")
            .arg(file)
            .output()
            .expect("the tissuegrowth binary runs")
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

/// Distance from `p` to the closed polygon through `(qx, qy)`.
pub fn distance_to_polygon(p: [f64; 2], qx: &[f64], qy: &[f64]) -> f64 {
    let n = qx.len();
    (0..n)
        .map(|i| {
            let j = (i + 1) % n;
            let (ax, ay) = (qx[i], qy[i]);
            let (ex, ey) = (qx[j] - ax, qy[j] - ay);
            let len2 = ex * ex + ey * ey;
            let t = if len2 > 0.0 {
                (((p[0] - ax) * ex + (p[1] - ay) * ey) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (ax + t * ex - p[0]).hypot(ay + t * ey - p[1])
        })
        .fold(f64::INFINITY, f64::min)
}

/// Mean and largest distance from the points `(px, py)` to the closed polygon through
/// `(qx, qy)`: how far one interface is from another when their points differ.
pub fn polygon_distances(px: &[f64], py: &[f64], qx: &[f64], qy: &[f64]) -> (f64, f64) {
    let d: Vec<f64> = px
        .iter()
        .zip(py)
        .map(|(&x, &y)| distance_to_polygon([x, y], qx, qy))
        .collect();
    (
        d.iter().sum::<f64>() / d.len() as f64,
        d.iter().copied().fold(0.0, f64::max),
    )
}

/// splitmix64 and Box–Muller: seeded standard normals, no dependency.
pub struct Normal(pub u64);

impl Normal {
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    pub fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Measured data as the fit reads them, made in a test (no files behind them).
pub fn measurements(
    areas: Vec<tissuegrowth::fit::data::AreaPoint>,
    traces: Vec<tissuegrowth::fit::data::Trace>,
) -> tissuegrowth::fit::data::Measurements {
    tissuegrowth::fit::data::Measurements {
        areas,
        traces,
        areas_file: "areas.csv".into(),
        areas_text: String::new(),
        interface_file: "interface.csv".into(),
        interface_text: String::new(),
    }
}

/// Whether a profile's 95 % interval holds `v` (an open end holds everything beyond it).
pub fn contains(p: &tissuegrowth::measured::Profile, v: f64) -> bool {
    use tissuegrowth::measured::IntervalEnd;
    let lo = match p.lower {
        IntervalEnd::At(x) => x,
        IntervalEnd::Open { .. } => f64::NEG_INFINITY,
    };
    let hi = match p.upper {
        IntervalEnd::At(x) => x,
        IntervalEnd::Open { .. } => f64::INFINITY,
    };
    lo <= v && v <= hi
}
