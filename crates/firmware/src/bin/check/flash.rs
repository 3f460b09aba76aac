//! Code size of a call in the image: the bytes of every function it can
//! reach, read from the ELF's symbols (`arm-none-eabi-nm -S`) and the
//! direct branches of its disassembly (`arm-none-eabi-objdump -d`).
//! A function's symbol size includes its literal pool; tables in
//! `.rodata` are not counted.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

/// The functions of an image and the calls between them.
pub struct Image {
    /// Start address to size, bytes.
    sizes: BTreeMap<u64, u64>,
    /// Start address to the start addresses it branches to.
    calls: BTreeMap<u64, BTreeSet<u64>>,
    /// Start address to its `vdiv.f32` and `vsqrt.f32` instructions.
    slow: BTreeMap<u64, u64>,
    /// The image's `.text` size, bytes.
    pub text: u64,
}

fn run(tool: &str, args: &[&str], elf: &Path) -> Result<String, String> {
    let output = Command::new(tool)
        .args(args)
        .arg(elf)
        .output()
        .map_err(|e| format!("{tool}: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "{tool} failed: {}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

impl Image {
    /// Reads `elf` with the binutils of `prefix` (`arm-none-eabi-`).
    pub fn read(elf: &Path, prefix: &str) -> Result<Self, String> {
        let mut sizes = BTreeMap::new();
        for line in run(&format!("{prefix}nm"), &["-S", "--defined-only"], elf)?.lines() {
            let words: Vec<&str> = line.split_whitespace().collect();
            if let [address, size, kind, _name] = words[..] {
                if kind.eq_ignore_ascii_case("t") {
                    let address = u64::from_str_radix(address, 16).map_err(|e| e.to_string())?;
                    let size = u64::from_str_radix(size, 16).map_err(|e| e.to_string())?;
                    // Thumb symbols may carry bit 0.
                    sizes.insert(address & !1, size);
                }
            }
        }
        let mut calls: BTreeMap<u64, BTreeSet<u64>> = BTreeMap::new();
        let mut slow: BTreeMap<u64, u64> = BTreeMap::new();
        let mut current = None;
        for line in run(
            &format!("{prefix}objdump"),
            &["-d", "--no-show-raw-insn"],
            elf,
        )?
        .lines()
        {
            if let Some(head) = line.strip_suffix(">:") {
                current = head
                    .split_whitespace()
                    .next()
                    .and_then(|a| u64::from_str_radix(a, 16).ok());
                continue;
            }
            let (Some(from), Some(rest)) = (current, line.split('\t').nth(1)) else {
                continue;
            };
            if rest.starts_with("vdiv.f32") || rest.starts_with("vsqrt.f32") {
                *slow.entry(from).or_default() += 1;
            }
            // `b<cond>[.w|.n]` and `bl`: a direct branch's target address.
            if !rest.starts_with('b') || rest.starts_with("bic") || rest.starts_with("bfi") {
                continue;
            }
            let target = line
                .split('\t')
                .nth(2)
                .and_then(|operands| operands.split_whitespace().next())
                .and_then(|t| u64::from_str_radix(t, 16).ok());
            if let Some(target) = target {
                if target != from && sizes.contains_key(&target) {
                    calls.entry(from).or_default().insert(target);
                }
            }
        }
        let mut text = 0;
        for line in run(&format!("{prefix}size"), &["-A"], elf)?.lines() {
            let words: Vec<&str> = line.split_whitespace().collect();
            if let [".text", size, _] = words[..] {
                text = size.parse().map_err(|_| format!("size: {line}"))?;
            }
        }
        Ok(Self {
            sizes,
            calls,
            slow,
            text,
        })
    }

    /// The functions reachable from `start`, itself included.
    pub fn reachable(&self, start: u64) -> BTreeSet<u64> {
        let mut seen = BTreeSet::new();
        let mut work = vec![start];
        while let Some(f) = work.pop() {
            if seen.insert(f) {
                work.extend(self.calls.get(&f).into_iter().flatten().copied());
            }
        }
        seen
    }

    /// Bytes of the functions `functions`.
    pub fn bytes(&self, functions: &BTreeSet<u64>) -> u64 {
        functions.iter().filter_map(|f| self.sizes.get(f)).sum()
    }

    /// The `vdiv.f32` and `vsqrt.f32` instructions in `functions` (the
    /// FPU's 14-cycle operations), each counted once.
    pub fn slow_operations(&self, functions: &BTreeSet<u64>) -> u64 {
        functions.iter().filter_map(|f| self.slow.get(f)).sum()
    }

    /// Whether `address` starts a function of the image.
    pub fn has(&self, address: u64) -> bool {
        self.sizes.contains_key(&address)
    }
}
