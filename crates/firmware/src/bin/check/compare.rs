//! The image's results against the host's: the generated models' (`R`
//! lines) bit for bit, CasADi's float C (`C` lines) within [`C_BOUND`].

use std::collections::BTreeMap;
use std::fmt::Write as _;

/// A result line's key: model, function, point, output.
pub type Key = (String, String, usize, String);

/// CasADi's float C against the generated `f32` code, per entry, relative
/// to the largest entry of the same output: `|c - ours| <= C_BOUND *
/// max |ours|`. Both are `f32` evaluations of the same expressions in
/// other orders (CasADi's divisions by parameters against our hoisted
/// reciprocals, its `sinf`/`cosf`/`tanf` from newlib against our sine and
/// cosine pair), each within a few `u = 2^-24` of its terms of the exact
/// value (docs/f32.md "How accurate"); the step's `F`, `G` compose four
/// evaluations. 2^-16 (256 u) is about 12 times the largest difference
/// measured, 1.2e-6 (21 u; the check prints it per model).
pub const C_BOUND: f64 = 1.0 / 65536.0;

/// The results of one side: key to the entries' bits.
pub fn parse(text: &str, tag: &str) -> Result<BTreeMap<Key, Vec<u32>>, String> {
    let mut out = BTreeMap::new();
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some(tag) {
            continue;
        }
        let bad = || format!("line {}: not a result line: {line}", number + 1);
        let model = words.next().ok_or_else(bad)?.to_owned();
        let function = words.next().ok_or_else(bad)?.to_owned();
        let point = words.next().and_then(|w| w.parse().ok()).ok_or_else(bad)?;
        let output = words.next().ok_or_else(bad)?.to_owned();
        let bits = words
            .map(|w| u32::from_str_radix(w, 16).map_err(|_| bad()))
            .collect::<Result<Vec<_>, _>>()?;
        if out.insert((model, function, point, output), bits).is_some() {
            return Err(format!(
                "line {}: a second result of the same key: {line}",
                number + 1
            ));
        }
    }
    Ok(out)
}

/// Every host result must be the image's, bit for bit. Returns the number
/// of entries compared, or the disagreements.
pub fn bit_for_bit(
    host: &BTreeMap<Key, Vec<u32>>,
    target: &BTreeMap<Key, Vec<u32>>,
) -> Result<usize, String> {
    let mut errors = String::new();
    let mut entries = 0;
    for (key, bits) in host {
        let (model, function, point, output) = key;
        let Some(theirs) = target.get(key) else {
            let _ = writeln!(
                errors,
                "{model} {function} point {point} {output}: missing from the image's output"
            );
            continue;
        };
        if theirs.len() != bits.len() {
            let _ = writeln!(
                errors,
                "{model} {function} point {point} {output}: {} entries on the core, {} on the host",
                theirs.len(),
                bits.len()
            );
            continue;
        }
        for (i, (a, b)) in bits.iter().zip(theirs).enumerate() {
            entries += 1;
            if a != b {
                let _ = writeln!(
                    errors,
                    "{model} {function} point {point} {output}[{i}]: host {:e} ({a:08x}), Cortex-M4 {:e} ({b:08x})",
                    f32::from_bits(*a),
                    f32::from_bits(*b)
                );
            }
        }
    }
    for key in target.keys().filter(|key| !host.contains_key(*key)) {
        let _ = writeln!(
            errors,
            "{} {} point {} {}: on the core only",
            key.0, key.1, key.2, key.3
        );
    }
    if errors.is_empty() {
        Ok(entries)
    } else {
        Err(errors)
    }
}

/// CasADi's results against ours within [`C_BOUND`]. Returns the largest
/// `|c - ours| / max |ours|` per model, or the disagreements.
pub fn within_bound(
    ours: &BTreeMap<Key, Vec<u32>>,
    casadi: &BTreeMap<Key, Vec<u32>>,
) -> Result<BTreeMap<String, (f64, String)>, String> {
    let mut errors = String::new();
    let mut largest: BTreeMap<String, (f64, String)> = BTreeMap::new();
    for (key, bits) in casadi {
        let (model, function, point, output) = key;
        let Some(reference) = ours.get(key) else {
            let _ = writeln!(
                errors,
                "CasADi {model} {function} point {point} {output}: no result of ours"
            );
            continue;
        };
        let value = |b: &u32| f64::from(f32::from_bits(*b));
        let scale = reference.iter().map(|b| value(b).abs()).fold(0.0, f64::max);
        for (i, (c, r)) in bits.iter().zip(reference).enumerate() {
            let difference = (value(c) - value(r)).abs();
            let relative = if scale > 0.0 {
                difference / scale
            } else {
                difference
            };
            let worst = largest.entry(model.clone()).or_insert((0.0, String::new()));
            if relative > worst.0 || relative.is_nan() {
                *worst = (relative, format!("{function} point {point} {output}[{i}]"));
            }
            if relative.is_nan() || relative > C_BOUND {
                let _ = writeln!(
                    errors,
                    "CasADi {model} {function} point {point} {output}[{i}]: {:e} against ours {:e}, {relative:.2e} of the output's largest entry (bound {C_BOUND:.2e})",
                    value(c),
                    value(r)
                );
            }
        }
    }
    if errors.is_empty() {
        Ok(largest)
    } else {
        Err(errors)
    }
}
