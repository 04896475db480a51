//! Slicing a manifest's runs into shards for a cluster job array.

/// Which runs (indices into the manifest's runs) shard `i` of `n` (1-based) holds.
///
/// Balanced by cost, not count: runs are taken longest first and each goes to the shard
/// with the least cost so far (ties to the lowest shard), the greedy schedule whose
/// largest shard is within one run of the average. Deterministic for given costs, so
/// every task of an array computes the same slicing; the slices of 1/n … n/n cover every
/// run exactly once. Within a shard, runs keep manifest order.
pub fn shard_indices(costs: &[f64], i: usize, n: usize) -> Vec<usize> {
    assert!(n >= 1 && (1..=n).contains(&i), "shard {i}/{n}");
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut load = vec![0.0f64; n];
    let mut owner = vec![0usize; costs.len()];
    for run in order {
        let (k, _) = load
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |best, (k, &l)| if l < best.1 { (k, l) } else { best },
            );
        load[k] += costs[run].max(0.0);
        owner[run] = k;
    }
    (0..costs.len()).filter(|&r| owner[r] == i - 1).collect()
}

/// Parse `I/N` (1 ≤ I ≤ N).
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard takes I/N with 1 ≤ I ≤ N, got `{text}`");
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_run_once_and_balance_cost() {
        let costs: Vec<f64> = (0..37)
            .map(|k| ((k * 7919) % 101) as f64 + if k % 9 == 0 { 500.0 } else { 0.0 })
            .collect();
        for n in 1..=12 {
            let mut seen = vec![0; costs.len()];
            let mut loads = Vec::new();
            for i in 1..=n {
                let s = shard_indices(&costs, i, n);
                assert!(
                    s.windows(2).all(|w| w[0] < w[1]),
                    "manifest order within a shard"
                );
                for &r in &s {
                    seen[r] += 1;
                }
                loads.push(s.iter().map(|&r| costs[r]).sum::<f64>());
            }
            assert!(seen.iter().all(|&c| c == 1), "n = {n}: {seen:?}");
            let avg = costs.iter().sum::<f64>() / n as f64;
            let biggest = costs.iter().copied().fold(0.0, f64::max);
            assert!(
                loads.iter().all(|&l| l <= avg + biggest),
                "n = {n}: {loads:?}"
            );
        }
        // More shards than runs: the extra shards are empty, none is lost.
        assert_eq!(
            (1..=5)
                .map(|i| shard_indices(&[1.0, 2.0], i, 5).len())
                .sum::<usize>(),
            2
        );
    }

    #[test]
    fn shard_syntax() {
        assert_eq!(parse_shard("3/7"), Ok((3, 7)));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
