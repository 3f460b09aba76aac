//! Prints the last `cargo bench -p dronegen-bench` run as one Markdown table:
//! a row per function (`f`, `A_B`, `f_A_B`, the RK4 step with and without
//! its Jacobians), a column per implementation,
//! each cell the median time per call and its ratio to CasADi's C in the
//! same run; then the rows over a batch of states, `f` (`batch` group) and
//! the RK4 step (`step_batch`): the median time per state of the batch
//! call, of the per-call function and of CasADi's C once per state, and
//! the batch's throughput relative to CasADi's C; then the single-precision rows: `f` and `f_A_B` of
//! `drone_dynamics::f32` and of CasADi's C compiled with `float`, each
//! relative to the `f64` one of the same run, and the `f32` batch's
//! throughput relative to the `f64` batch's; then the `airframes` group:
//! `f` and `f_A_B` of every rotor table next to the quadrotor's. `make
//! bench` runs it after the benchmarks.
//!
//! Above the table, one line says where and when it was measured, so that
//! the output can be pasted into `docs/performance.md` as it is:
//!
//! ```text
//! machine: <CPU model> (<N> cores); commit: <short hash>; date: <YYYY-MM-DD> (UTC)
//! ```
//!
//! The CPU model is `/proc/cpuinfo`'s first `model name`, the cores its
//! distinct `physical id`/`core id` pairs (`<N> cores, <M> threads` when
//! there are more logical processors than cores), the commit
//! `git rev-parse --short HEAD` in the workspace; what cannot be read is
//! `unknown`.
//!
//! ```text
//! bench_table [CRITERION_DIR]
//! ```
//!
//! Reads criterion's `<CRITERION_DIR>/<group>/<bench>/new/estimates.json`.
//! `CRITERION_DIR` defaults to where criterion writes: `$CRITERION_HOME`,
//! else `$CARGO_TARGET_DIR/criterion`, else the workspace's `target/criterion`.
//! A benchmark without results prints `-`.

use std::env;
use std::fmt::Write as _;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::{SystemTime, UNIX_EPOCH};

use dronegen_bench::operating_point::BATCH_LEN;
use serde_json::Value;

/// Rows: criterion group, label.
const FUNCTIONS: [(&str, &str); 5] = [
    ("f", "`f`"),
    ("A_B", "`A_B`"),
    ("f_A_B", "`f_A_B`"),
    ("step", "RK4 `step` + `F`, `G`"),
    ("step_x", "RK4 `step`"),
];

/// Columns: benchmark name in `benches/anchors.rs`, label.
const IMPLEMENTATIONS: [(&str, &str); 9] = [
    ("rust_model", "ours (`Quadrotor`)"),
    ("rust_model_into", "ours, `_into`"),
    ("rust_dense", "ours, dense chain rule"),
    ("rust_any_model", "ours by name (`AnyModel`)"),
    ("c_api", "ours through C (`dronegen_quadrotor_*`)"),
    ("casadi_c", "CasADi C"),
    ("wrenfold", "wrenfold"),
    ("forward_ad", "forward AD"),
    ("finite_diff", "finite differences"),
];

/// The column every ratio divides by.
const BASELINE: &str = "casadi_c";

/// The batch rows (criterion group, label) and their columns (benchmark
/// name, label).
const BATCH_GROUP: &str = "batch";
const BATCH_ROWS: [(&str, &str); 2] = [
    (BATCH_GROUP, "`f` (`dynamics_batch`)"),
    ("step_batch", "RK4 `step`, `dt` = 0.01 s (`step_batch`)"),
];
const BATCH_IMPLEMENTATIONS: [(&str, &str); 3] = [
    ("rust_batch", "ours (batch)"),
    ("rust_model", "ours (once per state)"),
    ("casadi_c", "CasADi C (once per state)"),
];

/// The single-precision table's rows (criterion group, label) and columns:
/// the `f32` benchmark, its `f64` twin in the same group, label.
const F32_FUNCTIONS: [(&str, &str); 2] = [("f", "`f`"), ("f_A_B", "`f_A_B`")];
const F32_IMPLEMENTATIONS: [(&str, &str, &str); 4] = [
    ("rust_model_f32", "rust_model", "ours (`f32::Quadrotor`)"),
    ("rust_model_into_f32", "rust_model_into", "ours, `_into`"),
    ("c_api_f32", "c_api", "ours through C (`_f32`)"),
    ("casadi_c_f32", "casadi_c", "CasADi C (`float`)"),
];
/// The column the single-precision cells' ratios divide by.
const F32_BASELINE: &str = "casadi_c_f32";
/// The `f32` batches and the `f64` batches they are compared with, in
/// [`BATCH_GROUP`], with the layout's label: arrays of states, and
/// entry-major chunks.
const F32_BATCHES: [(&str, &str, &str); 2] = [
    (
        "rust_batch_f32",
        "rust_batch",
        "array of states (`dynamics_batch`)",
    ),
    (
        "rust_columns_f32",
        "rust_columns",
        "entry-major chunks (`dynamics_batch_columns`)",
    ),
];

/// The group of the airframes' table: benchmarks `MODEL_f`, `MODEL_f_A_B`.
const AIRFRAME_GROUP: &str = "airframes";

/// The workspace root (`crates/bench` -> `.`).
fn workspace_root() -> &'static Path {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.ancestors().nth(2).unwrap_or(manifest)
}

/// Where criterion writes, in its own order of preference.
fn default_criterion_dir() -> PathBuf {
    if let Some(home) = env::var_os("CRITERION_HOME") {
        return PathBuf::from(home);
    }
    if let Some(target) = env::var_os("CARGO_TARGET_DIR") {
        return PathBuf::from(target).join("criterion");
    }
    workspace_root().join("target/criterion")
}

/// The machine as `/proc/cpuinfo` describes it: `Intel(R) Xeon(R) Processor
/// (2 cores)`, `... (4 cores, 8 threads)`; `None` without a `model name`.
fn machine(cpuinfo: &str) -> Option<String> {
    let field = |line: &str, key: &str| -> Option<String> {
        let (name, value) = line.split_once(':')?;
        (name.trim() == key).then(|| value.trim().to_owned())
    };
    let model = cpuinfo
        .lines()
        .find_map(|line| field(line, "model name"))
        .filter(|model| !model.is_empty())?;
    // One block per logical processor, separated by blank lines.
    let mut threads = 0;
    let mut cores = Vec::new();
    for block in cpuinfo.split("\n\n") {
        if !block.lines().any(|line| field(line, "processor").is_some()) {
            continue;
        }
        threads += 1;
        let physical = block.lines().find_map(|line| field(line, "physical id"));
        let core = block.lines().find_map(|line| field(line, "core id"));
        if let (Some(physical), Some(core)) = (physical, core) {
            if !cores.contains(&(physical.clone(), core.clone())) {
                cores.push((physical, core));
            }
        }
    }
    // Without core ids (some virtual machines), every processor is a core.
    let cores = if cores.is_empty() {
        threads
    } else {
        cores.len()
    };
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    Some(if threads > cores {
        format!("{model} ({cores} core{}, {threads} threads)", plural(cores))
    } else {
        format!("{model} ({cores} core{})", plural(cores))
    })
}

/// `git rev-parse --short HEAD` in the workspace, `None` without git or a repository.
fn commit() -> Option<String> {
    let output = Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(workspace_root())
        .output()
        .ok()?;
    let hash = String::from_utf8(output.stdout).ok()?.trim().to_owned();
    (output.status.success() && !hash.is_empty()).then_some(hash)
}

/// The proleptic Gregorian `(year, month, day)` of a count of days since
/// 1970-01-01 (Howard Hinnant's `civil_from_days`).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097);
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let shifted_month = (5 * day_of_year + 2) / 153; // March = 0
    let day = day_of_year - (153 * shifted_month + 2) / 5 + 1;
    let month = if shifted_month < 10 {
        shifted_month + 3
    } else {
        shifted_month - 9
    };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "month in 1..=12, day in 1..=31"
    )]
    (year, month as u32, day as u32)
}

/// Today's date in UTC, `YYYY-MM-DD`; `None` when the clock is before 1970.
fn today_utc() -> Option<String> {
    let seconds = SystemTime::now().duration_since(UNIX_EPOCH).ok()?.as_secs();
    let days = i64::try_from(seconds / 86_400).ok()?;
    let (year, month, day) = civil_from_days(days);
    Some(format!("{year:04}-{month:02}-{day:02}"))
}

/// The line above the table: the machine, the commit and the date (UTC).
fn provenance(machine: Option<String>, commit: Option<String>, date: Option<String>) -> String {
    let or_unknown = |value: Option<String>| value.unwrap_or_else(|| "unknown".to_owned());
    format!(
        "machine: {}; commit: {}; date: {} (UTC)",
        or_unknown(machine),
        or_unknown(commit),
        or_unknown(date)
    )
}

/// The median in ns of one benchmark; `Ok(None)` when it has no results.
fn median_ns(criterion: &Path, group: &str, bench: &str) -> Result<Option<f64>, String> {
    let path = criterion
        .join(group)
        .join(bench)
        .join("new")
        .join("estimates.json");
    let text = match fs::read_to_string(&path) {
        Ok(text) => text,
        Err(error) if error.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(error) => return Err(format!("{}: {error}", path.display())),
    };
    let estimates: Value =
        serde_json::from_str(&text).map_err(|error| format!("{}: {error}", path.display()))?;
    estimates["median"]["point_estimate"]
        .as_f64()
        .filter(|ns| ns.is_finite() && *ns > 0.0)
        .map(Some)
        .ok_or_else(|| format!("{}: no positive median.point_estimate (ns)", path.display()))
}

/// `12.3 ns` below 100 ns, `1234 ns` above.
fn format_ns(ns: f64) -> String {
    if ns < 100.0 {
        format!("{ns:.1} ns")
    } else {
        format!("{ns:.0} ns")
    }
}

fn cell(ns: Option<f64>, baseline: Option<f64>) -> String {
    match (ns, baseline) {
        (None, _) => "-".to_owned(),
        (Some(ns), None) => format_ns(ns),
        (Some(ns), Some(base)) => format!("{} ({:.2}x)", format_ns(ns), ns / base),
    }
}

/// The table, or an error naming the unreadable file; `Ok(None)` when no benchmark has results.
fn table(criterion: &Path) -> Result<Option<String>, String> {
    let mut out = String::new();
    let mut found = false;
    let header: Vec<&str> = IMPLEMENTATIONS.iter().map(|&(_, label)| label).collect();
    let _ = writeln!(out, "| function | {} |", header.join(" | "));
    let _ = writeln!(out, "|---|{}", "---:|".repeat(IMPLEMENTATIONS.len()));
    for (group, label) in FUNCTIONS {
        let baseline = median_ns(criterion, group, BASELINE)?;
        let mut cells = Vec::with_capacity(IMPLEMENTATIONS.len());
        for (bench, _) in IMPLEMENTATIONS {
            let ns = median_ns(criterion, group, bench)?;
            found |= ns.is_some();
            cells.push(cell(ns, baseline));
        }
        let _ = writeln!(out, "| {label} | {} |", cells.join(" | "));
    }
    let _ = writeln!(
        out,
        "\nmedian time per call (states cycling through a 64-point ring); \
         in parentheses, the ratio to CasADi's C of the same run"
    );
    found |= batch_table(criterion, &mut out)?;
    found |= f32_table(criterion, &mut out)?;
    found |= airframe_table(criterion, &mut out)?;
    Ok(found.then_some(out))
}

/// The batch rows, appended to `out`; whether they had any result.
fn batch_table(criterion: &Path, out: &mut String) -> Result<bool, String> {
    #[allow(
        clippy::cast_precision_loss,
        reason = "BATCH_LEN is a small integer, exact in an f64"
    )]
    let states = BATCH_LEN as f64;
    let mut rows = String::new();
    let mut found = false;
    for (group, label) in BATCH_ROWS {
        let per_state = |bench: &str| -> Result<Option<f64>, String> {
            Ok(median_ns(criterion, group, bench)?.map(|ns| ns / states))
        };
        let baseline = per_state(BASELINE)?;
        let mut cells = Vec::with_capacity(BATCH_IMPLEMENTATIONS.len());
        for (bench, _) in BATCH_IMPLEMENTATIONS {
            let ns = per_state(bench)?;
            found |= ns.is_some();
            cells.push(cell(ns, baseline));
        }
        let speedup = match (per_state(BATCH_IMPLEMENTATIONS[0].0)?, baseline) {
            (Some(ns), Some(base)) => format!("{:.2}x", base / ns),
            _ => "-".to_owned(),
        };
        let _ = writeln!(rows, "| {label} | {} | {speedup} |", cells.join(" | "));
    }
    if !found {
        return Ok(false);
    }
    let header: Vec<&str> = BATCH_IMPLEMENTATIONS
        .iter()
        .map(|&(_, label)| label)
        .collect();
    let _ = writeln!(
        out,
        "\n| over {BATCH_LEN} states, per state | {} | batch throughput / CasADi C |",
        header.join(" | ")
    );
    let _ = writeln!(
        out,
        "|---|{}---:|",
        "---:|".repeat(BATCH_IMPLEMENTATIONS.len())
    );
    out.push_str(&rows);
    let _ = writeln!(
        out,
        "\nmedian time per state over one batch of {BATCH_LEN} varied states; \
         in parentheses, the ratio to CasADi's C of the same run"
    );
    Ok(true)
}

/// `a / b` as `0.52x`, `-` without either.
fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) => format!("{:.2}x", a / b),
        _ => "-".to_owned(),
    }
}

/// The single-precision tables, appended to `out`: a row per function
/// (`f`, `f_A_B`), each cell the median per call of the `f32` form and its
/// ratio to CasADi's C in `float`, then the ratio of each `f32` form to its
/// `f64` twin of the same run; and the batch's time per state in `f32` and
/// `f64` with the throughput ratio. Whether it had any result.
fn f32_table(criterion: &Path, out: &mut String) -> Result<bool, String> {
    let mut rows = String::new();
    let mut found = false;
    for (group, label) in F32_FUNCTIONS {
        let baseline = median_ns(criterion, group, F32_BASELINE)?;
        let mut cells = Vec::with_capacity(2 * F32_IMPLEMENTATIONS.len());
        let mut ratios = Vec::with_capacity(F32_IMPLEMENTATIONS.len());
        for (bench, twin, _) in F32_IMPLEMENTATIONS {
            let ns = median_ns(criterion, group, bench)?;
            found |= ns.is_some();
            cells.push(cell(ns, baseline));
            ratios.push(ratio(ns, median_ns(criterion, group, twin)?));
        }
        cells.extend(ratios);
        let _ = writeln!(rows, "| {label} | {} |", cells.join(" | "));
    }
    if found {
        let header: Vec<String> = F32_IMPLEMENTATIONS
            .iter()
            .map(|&(_, _, label)| label.to_owned())
            .chain(
                F32_IMPLEMENTATIONS
                    .iter()
                    .map(|&(_, _, label)| format!("{label}, `f32` / `f64`")),
            )
            .collect();
        let _ = writeln!(out, "\n| `f32` | {} |", header.join(" | "));
        let _ = writeln!(out, "|---|{}", "---:|".repeat(header.len()));
        out.push_str(&rows);
        let _ = writeln!(
            out,
            "\nmedian time per call in single precision (the ring rounded to `f32`); \
             in parentheses, the ratio to CasADi's C compiled with `float` of the same run; \
             `f32` / `f64`: the ratio to the same implementation in `f64` of the same run"
        );
    }
    #[allow(
        clippy::cast_precision_loss,
        reason = "BATCH_LEN is a small integer, exact in an f64"
    )]
    let states = BATCH_LEN as f64;
    let per_state = |bench: &str| -> Result<Option<f64>, String> {
        Ok(median_ns(criterion, BATCH_GROUP, bench)?.map(|ns| ns / states))
    };
    let mut batch_rows = String::new();
    for (bench32, bench64, layout) in F32_BATCHES {
        let (batch32, batch64) = (per_state(bench32)?, per_state(bench64)?);
        if batch32.is_some() {
            let _ = writeln!(
                batch_rows,
                "| {layout} | {} | {} | {} |",
                cell(batch32, None),
                cell(batch64, None),
                ratio(batch64, batch32)
            );
        }
    }
    if batch_rows.is_empty() {
        return Ok(found);
    }
    let _ = writeln!(
        out,
        "\n| `f` over {BATCH_LEN} states, per state | ours `f32` | ours `f64` | \
         `f32` batch throughput / `f64` batch |"
    );
    let _ = writeln!(out, "|---|---:|---:|---:|");
    out.push_str(&batch_rows);
    let _ = writeln!(
        out,
        "\nmedian time per state over one batch of {BATCH_LEN} varied states \
         (`f32`: the same states rounded), `f32::BATCH_LANES` and `BATCH_LANES` at a time"
    );
    Ok(true)
}

/// The `airframes` group's table, appended to `out`: a row per function
/// (`f`, `f_A_B`), a column per Euler-angle rotor-speed model the generated
/// crate registers, each cell the median per call and its ratio to the
/// seed's quadrotor; whether it had any result.
fn airframe_table(criterion: &Path, out: &mut String) -> Result<bool, String> {
    let models: Vec<&str> = drone_dynamics::MODELS
        .into_iter()
        .filter(|name| {
            drone_dynamics::AnyModel::new(name, &[]).is_ok_and(|m| {
                let info = m.info();
                info.model_type == drone_dynamics::ModelType::Multirotor
                    && info.attitude == drone_dynamics::Attitude::Euler
            })
        })
        .collect();
    let mut rows = String::new();
    let mut found = false;
    for (function, label) in [("f", "`f`"), ("f_A_B", "`f_A_B`")] {
        let baseline = median_ns(criterion, AIRFRAME_GROUP, &format!("quadrotor_{function}"))?;
        let mut cells = Vec::with_capacity(models.len());
        for model in &models {
            let ns = median_ns(criterion, AIRFRAME_GROUP, &format!("{model}_{function}"))?;
            found |= ns.is_some();
            cells.push(cell(ns, baseline));
        }
        let _ = writeln!(rows, "| {label} | {} |", cells.join(" | "));
    }
    if !found {
        return Ok(false);
    }
    let header: Vec<String> = models.iter().map(|m| format!("`{m}`")).collect();
    let _ = writeln!(out, "\n| airframe | {} |", header.join(" | "));
    let _ = writeln!(out, "|---|{}", "---:|".repeat(models.len()));
    out.push_str(&rows);
    let _ = writeln!(
        out,
        "\nmedian time per call through `Multirotor`, each model at its default \
         parameters (states of the ring, rotor speeds around its hover); in \
         parentheses, the ratio to `quadrotor` of the same run"
    );
    Ok(true)
}

fn main() -> ExitCode {
    let criterion = env::args_os()
        .nth(1)
        .map_or_else(default_criterion_dir, PathBuf::from);
    match table(&criterion) {
        Ok(Some(table)) => {
            let cpuinfo = fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
            println!("{}\n", provenance(machine(&cpuinfo), commit(), today_utc()));
            print!("{table}");
            ExitCode::SUCCESS
        }
        Ok(None) => {
            eprintln!(
                "bench_table: no benchmark results under {}: run `make bench` (or `cargo bench -p dronegen-bench`) first",
                criterion.display()
            );
            ExitCode::FAILURE
        }
        Err(error) => {
            eprintln!("bench_table: {error}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A criterion folder with `f/casadi_c` at 200 ns, `f/wrenfold` at 150 ns,
    /// `f/c_api` at 230 ns and `A_B/rust_model` at 1234.4 ns (no baseline in that row); one per
    /// test (`name`), as tests run in parallel.
    fn fake_criterion_dir(name: &str) -> PathBuf {
        let dir = env::temp_dir().join(format!("bench_table_{name}_{}", std::process::id()));
        for (group, bench, ns) in [
            ("f", "casadi_c", 200.0),
            ("f", "wrenfold", 150.0),
            ("f", "c_api", 230.0),
            ("A_B", "rust_model", 1234.4),
        ] {
            let new = dir.join(group).join(bench).join("new");
            fs::create_dir_all(&new).unwrap();
            let json = format!(
                r#"{{"mean":{{"point_estimate":1.0}},"median":{{"point_estimate":{ns},"standard_error":0.1}}}}"#
            );
            fs::write(new.join("estimates.json"), json).unwrap();
        }
        dir
    }

    #[test]
    fn cells_give_the_median_and_the_ratio_to_casadi() {
        let dir = fake_criterion_dir("cells");
        let table = table(&dir).unwrap().unwrap();
        fs::remove_dir_all(&dir).unwrap();
        let rows: Vec<&str> = table.lines().collect();
        assert_eq!(
            rows[2],
            "| `f` | - | - | - | - | 230 ns (1.15x) | 200 ns (1.00x) | 150 ns (0.75x) | - | - |"
        );
        assert_eq!(
            rows[3],
            "| `A_B` | 1234 ns | - | - | - | - | - | - | - | - |"
        );
        assert_eq!(rows[4], "| `f_A_B` | - | - | - | - | - | - | - | - | - |");
    }

    #[test]
    fn the_batch_rows_are_per_state_with_the_throughput_ratio() {
        let dir = fake_criterion_dir("batch");
        #[allow(clippy::cast_precision_loss, reason = "a small integer")]
        let states = BATCH_LEN as f64;
        for (group, bench, per_state) in [
            ("batch", "rust_batch", 20.0),
            ("batch", "casadi_c", 60.0),
            ("step_batch", "rust_batch", 90.0),
            ("step_batch", "rust_model", 180.0),
            ("step_batch", "casadi_c", 360.0),
        ] {
            write_median(&dir, group, bench, per_state * states);
        }
        let table = table(&dir).unwrap().unwrap();
        fs::remove_dir_all(&dir).unwrap();
        let row = |start: &str| {
            table
                .lines()
                .find(|line| line.starts_with(start))
                .unwrap_or_else(|| panic!("no line {start:?} in\n{table}"))
        };
        assert_eq!(
            row("| `f` (`dynamics_batch`) |"),
            "| `f` (`dynamics_batch`) | 20.0 ns (0.33x) | - | 60.0 ns (1.00x) | 3.00x |"
        );
        assert_eq!(
            row("| RK4 `step`, `dt`"),
            "| RK4 `step`, `dt` = 0.01 s (`step_batch`) | 90.0 ns (0.25x) | 180 ns (0.50x) | 360 ns (1.00x) | 4.00x |"
        );
    }

    /// Writes `ns` as the median of `group/bench` under `dir`.
    fn write_median(dir: &Path, group: &str, bench: &str, ns: f64) {
        let new = dir.join(group).join(bench).join("new");
        fs::create_dir_all(&new).unwrap();
        fs::write(
            new.join("estimates.json"),
            format!(r#"{{"median":{{"point_estimate":{ns}}}}}"#),
        )
        .unwrap();
    }

    #[test]
    fn the_f32_rows_give_the_ratios_to_casadi_float_and_to_f64() {
        let dir = fake_criterion_dir("f32");
        #[allow(clippy::cast_precision_loss, reason = "a small integer")]
        let states = BATCH_LEN as f64;
        for (group, bench, ns) in [
            ("f", "rust_model", 40.0),
            ("f", "rust_model_f32", 30.0),
            ("f", "c_api_f32", 46.0),
            ("f", "casadi_c_f32", 120.0),
            ("f_A_B", "rust_model_into", 100.0),
            ("f_A_B", "rust_model_into_f32", 90.0),
            ("batch", "rust_batch", 20.0 * states),
            ("batch", "rust_batch_f32", 8.0 * states),
            ("batch", "rust_columns", 16.0 * states),
            ("batch", "rust_columns_f32", 7.0 * states),
        ] {
            write_median(&dir, group, bench, ns);
        }
        let table = table(&dir).unwrap().unwrap();
        fs::remove_dir_all(&dir).unwrap();
        let lines: Vec<&str> = table.lines().collect();
        let at = |start: &str| {
            lines
                .iter()
                .position(|line| line.starts_with(start))
                .unwrap_or_else(|| panic!("no line {start:?} in\n{table}"))
        };
        let header = at("| `f32` |");
        assert_eq!(
            lines[header],
            "| `f32` | ours (`f32::Quadrotor`) | ours, `_into` | ours through C (`_f32`) | \
             CasADi C (`float`) | ours (`f32::Quadrotor`), `f32` / `f64` | \
             ours, `_into`, `f32` / `f64` | ours through C (`_f32`), `f32` / `f64` | \
             CasADi C (`float`), `f32` / `f64` |"
        );
        assert_eq!(
            lines[header + 2],
            "| `f` | 30.0 ns (0.25x) | - | 46.0 ns (0.38x) | 120 ns (1.00x) | 0.75x | - | 0.20x | 0.60x |"
        );
        assert_eq!(
            lines[header + 3],
            "| `f_A_B` | - | 90.0 ns | - | - | - | 0.90x | - | - |"
        );
        let batch = at(&format!(
            "| `f` over {BATCH_LEN} states, per state | ours `f32`"
        ));
        assert_eq!(
            lines[batch + 2],
            "| array of states (`dynamics_batch`) | 8.0 ns | 20.0 ns | 2.50x |"
        );
        assert_eq!(
            lines[batch + 3],
            "| entry-major chunks (`dynamics_batch_columns`) | 7.0 ns | 16.0 ns | 2.29x |"
        );
    }

    #[test]
    fn no_results_and_malformed_files_are_reported() {
        let empty = env::temp_dir().join("bench_table_test_does_not_exist");
        assert_eq!(table(&empty), Ok(None));
        let dir = fake_criterion_dir("malformed");
        let path = dir.join("f/wrenfold/new/estimates.json");
        fs::write(&path, r#"{"median": {}}"#).unwrap();
        let error = table(&dir).unwrap_err();
        fs::remove_dir_all(&dir).unwrap();
        assert!(error.contains("f/wrenfold/new/estimates.json"), "{error}");
    }

    #[test]
    fn the_machine_is_the_cpu_model_and_its_cores() {
        let block = |processor: u32, core: u32| {
            format!(
                "processor\t: {processor}\nmodel name\t: Intel(R) Xeon(R) Processor\n\
                 physical id\t: 0\ncore id\t\t: {core}\nflags\t\t: fpu sse2\n"
            )
        };
        let two_cores = [block(0, 0), block(1, 1)].join("\n");
        assert_eq!(
            machine(&two_cores).as_deref(),
            Some("Intel(R) Xeon(R) Processor (2 cores)")
        );
        let hyperthreaded = [block(0, 0), block(1, 1), block(2, 0), block(3, 1)].join("\n");
        assert_eq!(
            machine(&hyperthreaded).as_deref(),
            Some("Intel(R) Xeon(R) Processor (2 cores, 4 threads)")
        );
        let no_core_ids = "processor\t: 0\nmodel name\t: AMD EPYC\n";
        assert_eq!(machine(no_core_ids).as_deref(), Some("AMD EPYC (1 core)"));
        assert_eq!(machine("processor\t: 0\nBogoMIPS\t: 50.00\n"), None);
        assert_eq!(machine(""), None);
    }

    #[test]
    fn dates_are_proleptic_gregorian() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
        assert_eq!(civil_from_days(10_956), (1999, 12, 31));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
        assert_eq!(civil_from_days(11_017), (2000, 3, 1));
        assert_eq!(civil_from_days(47_540), (2100, 2, 28));
        assert_eq!(civil_from_days(47_541), (2100, 3, 1));
        let today = today_utc().unwrap();
        let digits: Vec<bool> = today.chars().map(|c| c.is_ascii_digit()).collect();
        assert_eq!(today.len(), 10, "{today}");
        assert!(
            digits
                .iter()
                .enumerate()
                .all(|(i, &d)| d == (i != 4 && i != 7)),
            "{today}"
        );
    }

    #[test]
    fn the_provenance_line_says_unknown_for_what_it_cannot_read() {
        assert_eq!(
            provenance(Some("AMD EPYC (2 cores)".to_owned()), None, None),
            "machine: AMD EPYC (2 cores); commit: unknown; date: unknown (UTC)"
        );
    }

    #[test]
    fn small_times_keep_a_decimal() {
        assert_eq!(format_ns(47.94), "47.9 ns");
        assert_eq!(format_ns(103.4), "103 ns");
    }
}
