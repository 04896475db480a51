//! Slurm job arrays for sharded sweeps: one array task per shard, then a merge job that
//! starts only when every task succeeded (`afterok`). Slurm does the scheduling; this
//! only writes the scripts.

use std::path::{Path, PathBuf};

/// What the scripts run.
#[derive(Clone, Debug)]
pub struct Job {
    pub manifest: PathBuf,
    pub name: String,
    pub shards: usize,
    pub time: String,
    pub mem: String,
    pub partition: Option<String>,
    pub cpus: usize,
    /// Where scripts, shard files and logs go.
    pub dir: PathBuf,
    pub binary: PathBuf,
}

fn absolute(p: &Path) -> std::io::Result<PathBuf> {
    if p.is_absolute() {
        Ok(p.to_path_buf())
    } else {
        Ok(std::env::current_dir()?.join(p))
    }
}

/// Single-quote for the shell.
fn quote(p: &Path) -> String {
    format!("'{}'", p.display().to_string().replace('\'', r"'\''"))
}

/// The job's paths as the scripts name them: absolute, so that the jobs run from any
/// directory Slurm starts them in.
struct Paths {
    dir: PathBuf,
    manifest: PathBuf,
    bin: PathBuf,
    merged: PathBuf,
    /// The `#SBATCH --partition` line, or nothing.
    partition: String,
}

/// Write `array.sbatch` and `merge.sbatch` into `job.dir`; return the submit command.
pub fn write_scripts(job: &Job) -> Result<String, Box<dyn std::error::Error>> {
    check(job)?;
    std::fs::create_dir_all(&job.dir)?;
    let dir = absolute(&job.dir)?.canonicalize()?;
    let p = Paths {
        manifest: absolute(&job.manifest)?.canonicalize()?,
        bin: absolute(&job.binary)?,
        merged: dir.join(format!("{}.h5", job.name)),
        partition: job
            .partition
            .as_ref()
            .map(|p| format!("#SBATCH --partition={p}\n"))
            .unwrap_or_default(),
        dir,
    };
    let array = array_script(job, &p);
    let merge = merge_script(job, &p);
    for (file, text) in [("array.sbatch", &array), ("merge.sbatch", &merge)] {
        std::fs::write(p.dir.join(file), text)?;
    }
    let n = job.shards;
    Ok(format!(
        "wrote {d}/array.sbatch ({n} tasks) and {d}/merge.sbatch; submit with:\n  \
         jid=$(sbatch --parsable {a}) && sbatch --dependency=afterok:${{jid%%;*}} {m}\n\
         merged result: {out}",
        d = p.dir.display(),
        a = quote(&p.dir.join("array.sbatch")),
        m = quote(&p.dir.join("merge.sbatch")),
        out = p.merged.display(),
    ))
}

/// Refused before anything is written: each would make a script that sbatch rejects or
/// misreads (`--time` and `--mem` are words of an `#SBATCH` line).
fn check(job: &Job) -> Result<(), Box<dyn std::error::Error>> {
    if job.shards == 0 {
        return Err("--shards must be at least 1".into());
    }
    if job.cpus == 0 {
        return Err("--cpus must be at least 1".into());
    }
    for (what, v) in [("--time", &job.time), ("--mem", &job.mem)] {
        if v.is_empty() || v.contains(char::is_whitespace) {
            return Err(format!("{what} must be one word, got `{v}`").into());
        }
    }
    Ok(())
}

/// The job array: task I runs shard I of N.
fn array_script(job: &Job, p: &Paths) -> String {
    let n = job.shards;
    format!(
        "#!/bin/bash\n\
         # Shards of {manifest}: task I runs shard I of {n}. Resubmit failed shards alone with\n\
         #   sbatch --array=I[,J…] {script}\n\
         # (a rerun resumes within the shard from its .journal).\n\
         #SBATCH --job-name=tg-{name}\n\
         #SBATCH --array=1-{n}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --time={time}\n\
         #SBATCH --mem={mem}\n\
         {partition}\
         #SBATCH --output={logs}/shard-%a.log\n\
         set -euo pipefail\n\
         cd {dirq}\n\
         exec {bin} run {manq} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" -o \"shard-${{SLURM_ARRAY_TASK_ID}}-of-{n}.h5\" -j \"${{SLURM_CPUS_PER_TASK:-1}}\" --quiet\n",
        manifest = p.manifest.display(),
        script = p.dir.join("array.sbatch").display(),
        name = job.name,
        cpus = job.cpus,
        time = job.time,
        mem = job.mem,
        partition = p.partition,
        logs = p.dir.display(),
        dirq = quote(&p.dir),
        bin = quote(&p.bin),
        manq = quote(&p.manifest),
    )
}

/// The merge job, which the submit command starts only once every array task succeeded.
fn merge_script(job: &Job, p: &Paths) -> String {
    let n = job.shards;
    let shard_files: Vec<String> = (1..=n).map(|i| format!("shard-{i}-of-{n}.h5")).collect();
    format!(
        "#!/bin/bash\n\
         # Merge the {n} shards of {manifest} once every array task has succeeded.\n\
         #SBATCH --job-name=tg-{name}-merge\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --time={time}\n\
         #SBATCH --mem={mem}\n\
         {partition}\
         #SBATCH --output={logs}/merge.log\n\
         set -euo pipefail\n\
         cd {dirq}\n\
         {bin} merge {files} -o {out}\n\
         {bin} check {out} --max-cell-error 1\n",
        manifest = p.manifest.display(),
        name = job.name,
        time = job.time,
        mem = job.mem,
        partition = p.partition,
        logs = p.dir.display(),
        dirq = quote(&p.dir),
        bin = quote(&p.bin),
        files = shard_files.join(" "),
        out = quote(&p.merged),
    )
}
