//! A verification check: a measured value against a reference with a stated tolerance.
//! Physics crates return these from their verification scenarios; the test suite asserts them
//! and `wetpack validate` prints them.

/// How the error of a check is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measure {
    /// |value - reference| / |reference|.
    Relative,
    /// |value - reference| / scale (for values that cross zero).
    Scaled(f64),
    /// The reference is an upper limit: error = max(0, value / reference - 1).
    AtMost,
    /// The reference is a lower limit: error = max(0, 1 - value / reference).
    AtLeast,
}

/// One verified quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Verification case.
    pub case: String,
    /// Quantity measured.
    pub quantity: String,
    /// Measured value.
    pub value: f64,
    /// Reference value (or limit).
    pub reference: f64,
    /// Allowed error as measured by `measure`.
    pub tolerance: f64,
    /// How the error is measured.
    pub measure: Measure,
}

impl Check {
    /// Relative error against `reference` within `tolerance`.
    pub fn new(case: &str, quantity: &str, value: f64, reference: f64, tolerance: f64) -> Self {
        Check { case: case.into(), quantity: quantity.into(), value, reference, tolerance, measure: Measure::Relative }
    }

    /// Error relative to `scale` (e.g. a lid speed) within `tolerance`.
    pub fn scaled(case: &str, quantity: &str, value: f64, reference: f64, scale: f64, tolerance: f64) -> Self {
        Check {
            case: case.into(),
            quantity: quantity.into(),
            value,
            reference,
            tolerance,
            measure: Measure::Scaled(scale),
        }
    }

    /// `value` must not exceed `limit`.
    pub fn at_most(case: &str, quantity: &str, value: f64, limit: f64) -> Self {
        Check {
            case: case.into(),
            quantity: quantity.into(),
            value,
            reference: limit,
            tolerance: 0.0,
            measure: Measure::AtMost,
        }
    }

    /// `value` must reach at least `limit`.
    pub fn at_least(case: &str, quantity: &str, value: f64, limit: f64) -> Self {
        Check {
            case: case.into(),
            quantity: quantity.into(),
            value,
            reference: limit,
            tolerance: 0.0,
            measure: Measure::AtLeast,
        }
    }

    /// The error as `measure` defines it (infinite for a non-finite value).
    pub fn rel_error(&self) -> f64 {
        if !self.value.is_finite() {
            return f64::INFINITY;
        }
        match self.measure {
            Measure::Relative => (self.value - self.reference).abs() / self.reference.abs(),
            Measure::Scaled(s) => (self.value - self.reference).abs() / s,
            Measure::AtMost => (self.value / self.reference - 1.0).max(0.0),
            Measure::AtLeast => (1.0 - self.value / self.reference).max(0.0),
        }
    }

    /// True when within tolerance (NaN fails).
    pub fn passed(&self) -> bool {
        self.rel_error() <= self.tolerance
    }

    /// Short name of the comparison for tables: "=" within tolerance, "<=" or ">=" a limit.
    pub fn relation(&self) -> &'static str {
        match self.measure {
            Measure::Relative | Measure::Scaled(_) => "=",
            Measure::AtMost => "<=",
            Measure::AtLeast => ">=",
        }
    }
}

/// One table row: case, quantity, value, relation and reference, error, tolerance, verdict.
pub fn row(c: &Check) -> String {
    format!(
        "{:22} | {:58} | {:13.6e} | {:>2} {:11.4e} | {:9.2e} | {:9.1e} | {}",
        c.case,
        c.quantity,
        c.value,
        c.relation(),
        c.reference,
        c.rel_error(),
        c.tolerance,
        if c.passed() { "PASS" } else { "FAIL" }
    )
}

/// The table header matching [`row`].
pub fn header() -> String {
    format!(
        "{:22} | {:58} | {:>13} | {:>2} {:>11} | {:>9} | {:>9} | result",
        "name", "quantity", "value", "", "reference", "rel_error", "tolerance"
    )
}

/// "case quantity" of every check that failed.
pub fn failures(checks: &[Check]) -> Vec<String> {
    checks.iter().filter(|c| !c.passed()).map(|c| format!("{} {}", c.case, c.quantity)).collect()
}

/// Print every check as a table row and panic naming the failed ones (for test suites).
pub fn assert_all(checks: &[Check]) {
    for c in checks {
        println!("{}", row(c));
    }
    let failed = failures(checks);
    assert!(failed.is_empty(), "failed: {failed:?}");
}

/// The `x` in `[lo, hi]` where an increasing `f` reaches `target`, by `iterations` halvings of
/// the bracket (its midpoint at the end).
pub fn bisect_increasing(f: impl Fn(f64) -> f64, target: f64, lo: f64, hi: f64, iterations: usize) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if f(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Run `f` on a worker thread of rayon's global pool and return what it gives. The parallel
/// loops inside then run on the pool directly; called from a thread outside it (the main
/// thread of `wetpack run`, a test's own thread), every loop would wake a worker and sleep
/// until the loop is done: a wake-up per loop, thousands per step, a quarter of a one-thread
/// run of the reference cell.
pub fn on_pool<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    // A scope's body runs on a worker thread of the pool.
    rayon::scope(|_| f())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_and_limits() {
        assert!(Check::new("c", "q", 1.005, 1.0, 0.01).passed());
        assert!(!Check::new("c", "q", 1.02, 1.0, 0.01).passed());
        assert!(!Check::new("c", "q", f64::NAN, 1.0, 0.01).passed());
        assert!(Check::scaled("c", "q", 0.01, 0.0, 1.0, 0.02).passed());
        assert!(Check::at_most("c", "q", 0.5, 1.0).passed());
        assert!((bisect_increasing(|x| x * x, 2.0, 0.0, 2.0, 60) - 2f64.sqrt()).abs() < 1e-15);
        assert!(!Check::at_most("c", "q", 1.5, 1.0).passed());
        assert!(!Check::at_most("c", "q", f64::NAN, 1.0).passed());
        assert!(Check::at_least("c", "q", 2.5, 1.8).passed());
        assert!(!Check::at_least("c", "q", 1.5, 1.8).passed());
    }
}
