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

/// A weather stream's wind as fields, uniform in space: `periods[k] = (start, min; speed, m/s;
/// where it blows FROM, degrees clockwise from north)`, sorted by start; R is `reach_m_per_min`
/// everywhere (on a landscape only the kernel grid's reach: Rothermel gives the rate).
pub fn wind_stream_inputs(reach_m_per_min: f64, periods: &[(f64, f64, f64)]) -> super::FireInputs {
    use super::Uniform;
    let schedule = |value: &dyn Fn(f64, f64) -> f64| -> Arc<dyn Field> {
        Arc::new(Schedule {
            periods: periods
                .iter()
                .map(|&(t, speed, from)| (t, Arc::new(Uniform(value(speed, from))) as Arc<dyn Field>))
                .collect(),
        })
    };
    super::FireInputs {
        ros_m_per_min: Arc::new(Uniform(reach_m_per_min)),
        wind_speed_m_per_s: schedule(&|speed, _| speed),
        wind_toward_rad: schedule(&|_, from| (from + 180.0).to_radians()),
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
