//! Aligned, labelled matrix tables for people.

/// A number in at most about 11 characters: `0`, up to 6 significant digits
/// without trailing zeros, or scientific notation outside `[1e-3, 1e6)`.
pub fn format_number(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let magnitude = v.abs();
    if !(1e-3..1e6).contains(&magnitude) {
        return format!("{v:.4e}");
    }
    // digits after the point for 6 significant digits; the magnitude range
    // keeps the exponent within -3..=5
    let exponent = magnitude.log10().floor() as i32;
    let decimals = (5 - exponent).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A table of `values[row][col]` with column labels on top and row labels left.
pub fn matrix_table(row_labels: &[String], col_labels: &[&str], values: &[Vec<f64>]) -> String {
    let cells: Vec<Vec<String>> = values
        .iter()
        .map(|row| row.iter().map(|v| format_number(*v)).collect())
        .collect();
    let label_width = row_labels.iter().map(|l| l.len()).max().unwrap_or(0);
    let width = cells
        .iter()
        .flatten()
        .map(String::len)
        .chain(col_labels.iter().map(|l| l.len()))
        .max()
        .unwrap_or(1);
    let mut out = format!("{:label_width$}", "");
    for label in col_labels {
        out.push_str(&format!("  {label:>width$}"));
    }
    out.push('\n');
    for (label, row) in row_labels.iter().zip(&cells) {
        out.push_str(&format!("{label:<label_width$}"));
        for cell in row {
            out.push_str(&format!("  {cell:>width$}"));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_compact() {
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(-9.81), "-9.81");
        assert_eq!(format_number(1.0), "1");
        assert_eq!(format_number(-0.0677083), "-0.0677083");
        assert_eq!(format_number(123456.0), "123456");
        assert_eq!(format_number(2.5e-7), "2.5000e-7");
        assert_eq!(format_number(0.0012345678), "0.00123457");
    }

    #[test]
    fn tables_align() {
        let t = matrix_table(
            &["a_dot".to_string(), "b_dot".to_string()],
            &["a", "b"],
            &[vec![1.0, -22.5], vec![0.0, 3.0]],
        );
        assert_eq!(
            t,
            "           a      b\na_dot      1  -22.5\nb_dot      0      3\n"
        );
    }
}
