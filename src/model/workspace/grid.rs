//! The grid of a sweep: a plane of the mode's inputs with one input fixed
//! and two swept over evenly spaced values.

use crate::model::error::Error;

/// A swept axis: `count` values from `min` to `max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values, ≥ 2.
    pub count: usize,
}

impl Axis {
    /// The k-th value.
    pub fn value(&self, k: usize) -> f64 {
        self.min + (self.max - self.min) * k as f64 / (self.count - 1) as f64
    }

    /// The distance between neighbouring values (0 for a single value).
    pub fn step(&self) -> f64 {
        if self.count < 2 {
            0.0
        } else {
            (self.max - self.min).abs() / (self.count - 1) as f64
        }
    }
}

/// A plane of the mode's inputs: input `fixed` held at `value`, the other
/// two (lower index first) swept over `u` and `v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Index of the fixed input.
    pub fixed: usize,
    /// Its value.
    pub value: f64,
    /// First swept input.
    pub u: Axis,
    /// Second swept input.
    pub v: Axis,
}

impl Plane {
    /// Indices of the swept inputs (u, v).
    pub fn swept(&self) -> [usize; 2] {
        match self.fixed {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }

    /// Mode inputs at (u, v).
    pub fn inputs(&self, u: f64, v: f64) -> [f64; 3] {
        let mut x = [0.0; 3];
        let [iu, iv] = self.swept();
        x[self.fixed] = self.value;
        x[iu] = u;
        x[iv] = v;
        x
    }
}

/// Largest number of cells a sweep may have.
pub const MAX_CELLS: usize = 1_000_000;

impl Plane {
    /// Checks the grid: at least 2 values per axis, at most [`MAX_CELLS`]
    /// cells.
    ///
    /// # Errors
    /// [`Error::InvalidGrid`] naming the axis at fault.
    pub fn check(&self) -> Result<(), Error> {
        for (axis, a) in [("u", self.u), ("v", self.v)] {
            if a.count < 2 {
                return Err(Error::InvalidGrid {
                    axis,
                    reason: format!("need at least 2 grid values, got {}", a.count),
                });
            }
        }
        let (nu, nv) = (self.u.count, self.v.count);
        if nu.saturating_mul(nv) > MAX_CELLS {
            return Err(Error::InvalidGrid {
                axis: if nu >= nv { "u" } else { "v" },
                reason: format!("{nu} × {nv} cells exceed the limit of {MAX_CELLS}"),
            });
        }
        Ok(())
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.u.count * self.v.count
    }
}
