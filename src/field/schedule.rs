//! A field that changes in time: piecewise-constant in time over a list of fields.

use super::Field;
use std::sync::Arc;

/// `periods[k] = (start_min, field)`, sorted by start; before the first start the first field holds.
#[derive(Debug, Clone)]
pub struct Schedule {
    pub periods: Vec<(f64, Arc<dyn Field>)>,
}

impl Field for Schedule {
    fn value(&self, x: f64, y: f64, t: f64) -> f64 {
        let k = self.periods.partition_point(|(s, _)| *s <= t).saturating_sub(1);
        self.periods[k].1.value(x, y, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Uniform;

    #[test]
    fn picks_the_current_period() {
        let s = Schedule { periods: vec![(0.0, Arc::new(Uniform(1.0))), (30.0, Arc::new(Uniform(2.0)))] };
        assert_eq!(s.value(0.0, 0.0, -1.0), 1.0);
        assert_eq!(s.value(0.0, 0.0, 29.9), 1.0);
        assert_eq!(s.value(0.0, 0.0, 30.0), 2.0);
    }
}
