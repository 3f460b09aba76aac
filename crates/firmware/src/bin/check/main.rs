//! The host side of `make embedded`: reads the image's semihosting output
//! and its ELF, checks the results against the host's own `f32` results
//! (the same library, `dronegen_firmware::results`, built for the host),
//! and prints the cost table.
//!
//! ```text
//! check OUTPUT ELF
//! ```
//!
//! Fails (exit 1) when a generated model's result differs from the host's
//! in any bit, when CasADi's float C is off ours by more than its bound
//! ([`compare::C_BOUND`]), or when the output is incomplete.

mod compare;
mod flash;
mod mpc;
mod report;

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let [_, output, elf] = &args[..] else {
        eprintln!("usage: check OUTPUT ELF (the image's semihosting output and its ELF)");
        return ExitCode::from(2);
    };
    match run(Path::new(output), Path::new(elf)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}

fn run(output: &Path, elf: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(output).map_err(|e| format!("{}: {e}", output.display()))?;
    if !text.lines().any(|line| line == "E") {
        return Err(format!(
            "{}: the image did not finish (no `E` line); its output ends with:\n{}",
            output.display(),
            tail(&text)
        ));
    }
    let mut host = String::new();
    dronegen_firmware::results(&mut host).map_err(|e| format!("host results: {e}"))?;
    let host = compare::parse(&host, "R")?;
    let target = compare::parse(&text, "R")?;
    let entries = compare::bit_for_bit(&host, &target)
        .map_err(|e| format!("the Cortex-M4's f32 results differ from the host's:\n{e}"))?;
    println!(
        "results: {} outputs, {entries} f32 entries, of {} models at {} points: bit for bit the host's",
        host.len(),
        drone_dynamics::f32::MODELS.len(),
        dronegen_firmware::POINTS
    );
    let casadi = compare::parse(&text, "C")?;
    let largest = compare::within_bound(&host, &casadi)
        .map_err(|e| format!("CasADi's float C disagrees with ours beyond the bound:\n{e}"))?;
    for (model, (relative, place)) in &largest {
        println!(
            "CasADi's float C, {model}: {} outputs within {:.1e} of ours (largest {relative:.2e} of the output's largest entry, {place})",
            casadi.keys().filter(|k| &k.0 == model).count(),
            compare::C_BOUND
        );
    }
    let image = flash::Image::read(elf, "arm-none-eabi-")?;
    report::print(&text, &image)?;
    println!();
    mpc::check(&text, &image)
}

/// The last lines of `text`.
fn tail(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(5)..].join("\n")
}
