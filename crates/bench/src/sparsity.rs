//! Compressed-column sparsity patterns, as CasADi's C code describes its
//! inputs and outputs, and where their non-zeros go in dense column-major
//! arrays (the layout of the generated Rust and nalgebra).

use std::fmt;

/// A compressed-column pattern: the non-zeros of column `c` are
/// `colind[c]..colind[c + 1]`, in rows `row[k]`, rows increasing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sparsity {
    rows: usize,
    cols: usize,
    colind: Vec<usize>,
    row: Vec<usize>,
}

/// Why an integer array is not a CasADi sparsity pattern.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SparsityError(String);

impl fmt::Display for SparsityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SparsityError {}

fn to_usize(value: i64, what: &str) -> Result<usize, SparsityError> {
    usize::try_from(value).map_err(|_| SparsityError(format!("{what} is negative: {value}")))
}

impl Sparsity {
    /// A dense `rows x cols` pattern.
    #[must_use]
    pub fn dense(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            colind: (0..=cols).map(|c| c * rows).collect(),
            row: (0..cols).flat_map(|_| 0..rows).collect(),
        }
    }

    /// Parses CasADi's compact form: `[rows, cols, 1]` for a dense matrix,
    /// else `[rows, cols, colind[0..=cols], row[0..nnz]]`.
    ///
    /// `data` may be longer than the pattern; the rest is ignored.
    ///
    /// # Errors
    /// When `data` is too short, or the pattern is not a valid compressed column.
    pub fn from_casadi(data: &[i64]) -> Result<Self, SparsityError> {
        let [rows, cols, first, ..] = *data else {
            return Err(SparsityError(format!(
                "{} integers, need at least 3",
                data.len()
            )));
        };
        let rows = to_usize(rows, "row count")?;
        let cols = to_usize(cols, "column count")?;
        if first == 1 && cols > 0 {
            return Ok(Self::dense(rows, cols));
        }
        let header = 2 + cols + 1;
        let colind = data
            .get(2..header)
            .ok_or_else(|| {
                SparsityError(format!("{} integers, need {header} for colind", data.len()))
            })?
            .iter()
            .map(|&c| to_usize(c, "colind"))
            .collect::<Result<Vec<_>, _>>()?;
        let nnz = colind[cols];
        let row = data
            .get(header..header + nnz)
            .ok_or_else(|| {
                SparsityError(format!(
                    "{} integers, need {} for {nnz} rows",
                    data.len(),
                    header + nnz
                ))
            })?
            .iter()
            .map(|&r| to_usize(r, "row"))
            .collect::<Result<Vec<_>, _>>()?;
        let pattern = Self {
            rows,
            cols,
            colind,
            row,
        };
        pattern.validate()?;
        Ok(pattern)
    }

    fn validate(&self) -> Result<(), SparsityError> {
        if self.colind[0] != 0 || self.colind.windows(2).any(|w| w[0] > w[1]) {
            return Err(SparsityError(format!(
                "colind {:?} is not non-decreasing from 0",
                self.colind
            )));
        }
        for col in 0..self.cols {
            let rows = &self.row[self.colind[col]..self.colind[col + 1]];
            if rows.windows(2).any(|w| w[0] >= w[1]) || rows.iter().any(|&r| r >= self.rows) {
                return Err(SparsityError(format!(
                    "column {col}: rows {rows:?} not increasing below {}",
                    self.rows
                )));
            }
        }
        Ok(())
    }

    /// Number of rows.
    #[must_use]
    pub const fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    #[must_use]
    pub const fn cols(&self) -> usize {
        self.cols
    }

    /// Number of structural non-zeros.
    #[must_use]
    pub fn nnz(&self) -> usize {
        self.row.len()
    }

    /// Whether every entry is structural.
    #[must_use]
    pub fn is_dense(&self) -> bool {
        self.nnz() == self.rows * self.cols
    }

    /// `(row, col)` of each non-zero, in storage (column-major) order.
    pub fn positions(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.cols).flat_map(move |col| {
            self.row[self.colind[col]..self.colind[col + 1]]
                .iter()
                .map(move |&row| (row, col))
        })
    }

    /// Index of each non-zero in a dense column-major array
    /// (`row + rows * col`), in storage order: scattering non-zeros is then
    /// one store each.
    #[must_use]
    pub fn dense_indices(&self) -> Vec<usize> {
        self.positions()
            .map(|(row, col)| row + self.rows * col)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_dense_and_sparse_forms() {
        let dense = Sparsity::from_casadi(&[3, 1, 1]).unwrap();
        assert_eq!(dense, Sparsity::dense(3, 1));
        assert!(dense.is_dense());
        // [[a, 0], [0, b], [c, 0]]: column 0 rows 0 and 2, column 1 row 1.
        let sparse = Sparsity::from_casadi(&[3, 2, 0, 2, 3, 0, 2, 1]).unwrap();
        assert_eq!(sparse.nnz(), 3);
        assert_eq!(
            sparse.positions().collect::<Vec<_>>(),
            [(0, 0), (2, 0), (1, 1)]
        );
        assert_eq!(sparse.dense_indices(), [0, 2, 4]);
    }

    #[test]
    fn rejects_malformed_patterns() {
        assert!(Sparsity::from_casadi(&[3, 1]).is_err());
        assert!(Sparsity::from_casadi(&[3, 2, 0, 2]).is_err()); // colind cut short
        assert!(Sparsity::from_casadi(&[3, 1, 0, 2, 1, 0]).is_err()); // rows not increasing
        assert!(Sparsity::from_casadi(&[3, 1, 0, 1, 3]).is_err()); // row out of range
        assert!(Sparsity::from_casadi(&[-1, 1, 1]).is_err());
    }
}
