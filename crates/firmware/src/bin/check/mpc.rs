//! The TinyMPC solves on the core (`P` lines) against the same replay on
//! the host (iterations, convergence and the first input, bit for bit),
//! and their cost: instructions per solve, and the time at 168 MHz.

use std::collections::BTreeMap;

use crate::flash::Image;

/// An STM32F4's clock, Hz.
const CLOCK: f64 = 168e6;

/// `(run, index)` to `(iterations, converged, du bits)`, and the
/// instructions of each solve.
type Solves = BTreeMap<(String, usize), ((usize, bool, Vec<u32>), u64)>;

fn parse(text: &str) -> Result<Solves, String> {
    let mut out = BTreeMap::new();
    for line in text.lines().filter(|l| l.starts_with("P ")) {
        let bad = || format!("not a P line: {line}");
        let words: Vec<&str> = line.split_whitespace().collect();
        let [_, run, index, iterations, converged, instructions, du @ ..] = &words[..] else {
            return Err(bad());
        };
        let du = du
            .iter()
            .map(|w| u32::from_str_radix(w, 16).map_err(|_| bad()))
            .collect::<Result<Vec<_>, _>>()?;
        let solve = (
            iterations.parse().map_err(|_| bad())?,
            converged.parse().map_err(|_| bad())?,
            du,
        );
        let instructions = instructions.parse().map_err(|_| bad())?;
        out.insert(
            ((*run).to_owned(), index.parse().map_err(|_| bad())?),
            (solve, instructions),
        );
    }
    Ok(out)
}

/// Checks the core's solves against the host's and prints their cost.
pub fn check(text: &str, image: &Image) -> Result<(), String> {
    let mut host = String::new();
    dronegen_firmware::mpc::replay(&mut host, |solve| {
        solve();
        0
    })
    .map_err(|e| format!("the MPC on the host: {e}"))?;
    let host = parse(&host)?;
    let target = parse(text)?;
    if host.len() != target.len() {
        return Err(format!(
            "MPC: {} solves on the core, {} on the host",
            target.len(),
            host.len()
        ));
    }
    for (key, (solve, _)) in &host {
        match target.get(key) {
            Some((theirs, _)) if theirs == solve => {}
            other => {
                return Err(format!(
                    "MPC {} solve {}: the host's (iterations, converged, du bits) {solve:?}, the core's {:?}",
                    key.0,
                    key.1,
                    other.map(|o| &o.0)
                ));
            }
        }
    }
    println!(
        "MPC: {} TinyMPC solves on the core, each the host's replay bit for bit (iterations, convergence, du)",
        target.len()
    );
    let solve = text
        .lines()
        .find_map(|l| l.strip_prefix("M "))
        .and_then(|a| u64::from_str_radix(a.trim_start_matches("0x"), 16).ok())
        .ok_or("no M line (the solve's address)")?;
    let reach = image.reachable(solve);
    println!(
        "the solve's code: {} bytes, {} vdiv/vsqrt instructions in it",
        image.bytes(&reach),
        image.slow_operations(&reach)
    );
    println!();
    println!(
        "| run | solves | ADMM iterations: mean / max | instructions per solve: mean / max | per iteration | at 168 MHz: mean / max |"
    );
    println!("|---|---:|---:|---:|---:|---:|");
    let mut runs: Vec<&str> = Vec::new();
    for (run, _) in target.keys() {
        if !runs.contains(&run.as_str()) {
            runs.push(run);
        }
    }
    for run in runs {
        let solves: Vec<_> = target
            .iter()
            .filter(|(k, _)| k.0 == run)
            .map(|(_, v)| v)
            .collect();
        let iterations: usize = solves.iter().map(|s| s.0.0).sum();
        let max_iterations = solves.iter().map(|s| s.0.0).max().unwrap_or(0);
        let instructions: u64 = solves.iter().map(|s| s.1).sum();
        let max_instructions = solves.iter().map(|s| s.1).max().unwrap_or(0);
        #[allow(clippy::cast_precision_loss, reason = "counts far below 2^52")]
        let (n, iterations_f, instructions_f) =
            (solves.len() as f64, iterations as f64, instructions as f64);
        #[allow(clippy::cast_precision_loss, reason = "counts far below 2^52")]
        let max_us = max_instructions as f64 / CLOCK * 1e6;
        println!(
            "| {run} | {} | {:.1} / {max_iterations} | {:.0} / {max_instructions} | {:.0} | {:.0} us / {max_us:.0} us |",
            solves.len(),
            iterations_f / n,
            instructions_f / n,
            instructions_f / iterations_f.max(1.0),
            instructions_f / n / CLOCK * 1e6,
        );
    }
    Ok(())
}
