//! The cost table: per model and function, instructions per call (the
//! image's `K` lines), flash bytes (the ELF) and stack; the anchors' rows
//! ours against CasADi's float C; the instruction counter's calibration.

use std::collections::{BTreeMap, BTreeSet};

use crate::flash::Image;

/// Extra cycles of a `vdiv.f32` or `vsqrt.f32` on the Cortex-M4's FPU
/// (14 cycles) over the 1 most `f32` operations take.
const SLOW_EXTRA: u64 = 13;

/// One `K` line: `K MODEL FUNCTION SIDE ADDRESS INSTRUCTIONS STACK`.
struct Kernel {
    address: u64,
    instructions: u64,
    stack: u64,
}

/// `(model, function, side)` to its kernel.
type Kernels = BTreeMap<(String, String, String), Kernel>;

fn kernels(text: &str) -> Result<Kernels, String> {
    let mut out = BTreeMap::new();
    for line in text.lines().filter(|l| l.starts_with("K ")) {
        let words: Vec<&str> = line.split_whitespace().collect();
        let bad = || format!("not a K line: {line}");
        let [_, model, function, side, address, instructions, stack] = words[..] else {
            return Err(bad());
        };
        let number = |w: &str| w.parse::<u64>().map_err(|_| bad());
        let address =
            u64::from_str_radix(address.trim_start_matches("0x"), 16).map_err(|_| bad())?;
        let kernel = Kernel {
            address,
            instructions: number(instructions)?,
            stack: number(stack)?,
        };
        out.insert(
            (model.to_owned(), function.to_owned(), side.to_owned()),
            kernel,
        );
    }
    Ok(out)
}

/// The SysTick calibration (`N INSTRUCTIONS TICKS`): the instructions per
/// tick must be QEMU's 40 (1 ns per instruction under `-icount shift=0`,
/// SysTick at the board's 25 MHz).
fn calibration(text: &str) -> Result<(), String> {
    let line = text
        .lines()
        .find(|l| l.starts_with("N "))
        .ok_or("no calibration line (N)")?;
    let words: Vec<u64> = line
        .split_whitespace()
        .skip(1)
        .filter_map(|w| w.parse().ok())
        .collect();
    let [instructions, ticks] = words[..] else {
        return Err(format!("not a calibration line: {line}"));
    };
    #[allow(clippy::cast_precision_loss, reason = "counts far below 2^52")]
    let per_tick = instructions as f64 / ticks as f64;
    println!(
        "counter: a loop of {instructions} instructions took {ticks} SysTick ticks, {per_tick:.4} instructions per tick"
    );
    if (per_tick - 40.0).abs() > 0.01 {
        return Err(format!(
            "the counter is not 40 instructions per tick ({per_tick}): is QEMU run with -icount shift=0?"
        ));
    }
    Ok(())
}

/// Prints the tables.
pub fn print(text: &str, image: &Image) -> Result<(), String> {
    calibration(text)?;
    let kernels = kernels(text)?;
    for kernel in kernels.values() {
        if !image.has(kernel.address) {
            return Err(format!("no function at {:#x} in the ELF", kernel.address));
        }
    }
    // Code reached from the calls of more than one model (the sine and
    // cosine, libm, newlib, memset, the RK4 composition of a size) is shared.
    let mut reached_by: BTreeMap<u64, BTreeSet<&str>> = BTreeMap::new();
    for ((model, _, _), kernel) in &kernels {
        for f in image.reachable(kernel.address) {
            reached_by.entry(f).or_default().insert(model);
        }
    }
    let shared: BTreeSet<u64> = reached_by
        .iter()
        .filter(|(_, models)| models.len() > 1)
        .map(|(f, _)| *f)
        .collect();
    let flash = |reach: &BTreeSet<u64>| {
        let own: BTreeSet<u64> = reach.difference(&shared).copied().collect();
        let common: BTreeSet<u64> = reach.intersection(&shared).copied().collect();
        format!("{} + {}", image.bytes(&own), image.bytes(&common))
    };
    let cost = |model: &str, function: &str, side: &str| {
        kernels
            .get(&(model.to_owned(), function.to_owned(), side.to_owned()))
            .map(|k| (k, image.reachable(k.address)))
    };

    println!();
    println!("Ours against CasADi's float C (arm-none-eabi-gcc -O2), on the emulated Cortex-M4F:");
    println!("instructions per call, and cycles estimated as instructions + 13 per vdiv/vsqrt;");
    println!(
        "flash: bytes of the code the call reaches, its own + what it shares with other models' calls."
    );
    println!();
    println!(
        "| model | call | ours: flash | CasADi: flash | ours: instructions | CasADi: instructions | ratio | ours: cycles (est.) | CasADi: cycles (est.) | ratio |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let anchors: BTreeSet<&str> = kernels
        .keys()
        .filter(|k| k.2 == "casadi")
        .map(|k| k.0.as_str())
        .collect();
    let rows = [
        ("f", "dynamics", "dynamics", 1),
        (
            "f, A, B",
            "dynamics_and_jacobians_into",
            "dynamics_and_jacobians",
            1,
        ),
        (
            "f, A, B (by value)",
            "dynamics_and_jacobians",
            "dynamics_and_jacobians",
            1,
        ),
        ("A, B", "jacobians_into", "jacobians", 1),
        (
            "RK4 step, F, G",
            "step_and_jacobians",
            "step_and_jacobians",
            4,
        ),
    ];
    for model in &anchors {
        for (label, ours, theirs, stages) in rows {
            let (Some((a, reach_a)), Some((c, mut reach_c))) =
                (cost(model, ours, "ours"), cost(model, theirs, "casadi"))
            else {
                return Err(format!("{model} {label}: a K line is missing"));
            };
            if stages > 1 {
                // CasADi's step calls the C through a pointer: add its code.
                let fused = cost(model, "dynamics_and_jacobians", "casadi");
                reach_c.extend(fused.into_iter().flat_map(|(_, r)| r));
            }
            // The step runs its f, A, B four times: the slow operations are
            // counted in that function, once per stage.
            let slow = |reach: &BTreeSet<u64>, side: &str, function: &str| {
                let per_stage = if stages == 1 {
                    image.slow_operations(reach)
                } else {
                    cost(model, function, side).map_or(0, |(_, r)| image.slow_operations(&r))
                };
                per_stage * stages
            };
            let cycles_a =
                a.instructions + SLOW_EXTRA * slow(&reach_a, "ours", "dynamics_and_jacobians");
            let cycles_c =
                c.instructions + SLOW_EXTRA * slow(&reach_c, "casadi", "dynamics_and_jacobians");
            #[allow(clippy::cast_precision_loss, reason = "counts far below 2^52")]
            let ratio = |x: u64, y: u64| x as f64 / y as f64;
            println!(
                "| {model} | {label} | {} | {} | {} | {} | {:.2} | {cycles_a} | {cycles_c} | {:.2} |",
                flash(&reach_a),
                flash(&reach_c),
                a.instructions,
                c.instructions,
                ratio(a.instructions, c.instructions),
                ratio(cycles_a, cycles_c),
            );
        }
    }

    println!();
    println!(
        "Every model (ours): instructions per call / flash bytes (own + shared) / stack bytes:"
    );
    println!();
    let functions = [
        "dynamics",
        "jacobians",
        "jacobians_into",
        "dynamics_and_jacobians",
        "dynamics_and_jacobians_into",
        "step_and_jacobians",
    ];
    println!("| model | {} |", functions.join(" | "));
    println!("|---|{}", "---:|".repeat(functions.len()));
    let models: BTreeSet<&str> = kernels.keys().map(|k| k.0.as_str()).collect();
    let mut all_ours = BTreeSet::new();
    let mut all_casadi = BTreeSet::new();
    let mut deepest: BTreeMap<&str, (u64, String)> = BTreeMap::new();
    for ((model, function, side), kernel) in &kernels {
        let reach = image.reachable(kernel.address);
        if side == "ours" {
            all_ours.extend(reach);
        } else if function != "step_and_jacobians" {
            all_casadi.extend(reach);
        }
        let side_deepest = deepest.entry(side).or_default();
        if kernel.stack > side_deepest.0 {
            *side_deepest = (kernel.stack, format!("{model} {function}"));
        }
    }
    for model in &models {
        let cells: Vec<String> = functions
            .iter()
            .map(|f| match cost(model, f, "ours") {
                Some((k, reach)) => format!("{} / {} / {}", k.instructions, flash(&reach), k.stack),
                None => "-".to_owned(),
            })
            .collect();
        println!("| {model} | {} |", cells.join(" | "));
    }
    println!();
    println!(
        "flash: the image's .text {} bytes; every model's functions above, shared code once, {} bytes; CasADi's C of {} models, with newlib's sinf/cosf/tanf, {} bytes",
        image.text,
        image.bytes(&all_ours),
        anchors.len(),
        image.bytes(&all_casadi)
    );
    for (side, (bytes, call)) in &deepest {
        println!("stack, {side}: the deepest call {bytes} bytes, {call}");
    }
    Ok(())
}
