//! Weather and fuel moisture on a landscape: a constant wind, or a stream of periods (CSV,
//! FARSITE `.wtr`/`.wnd`, `.wxs`), optional gridded winds per period, and fuel moistures for
//! all fuel models or per model (`.fms`).
//!
//! Conventions: wind speed at 20 ft (6.1 m) above the vegetation, m/s; wind direction where
//! the wind comes FROM, degrees clockwise from north; times in minutes since the start of the
//! simulation. Dead-fuel moisture conditioning from temperature and humidity is out of scope:
//! moistures are inputs.

use crate::behave::surface::FuelMoisture;
use std::collections::BTreeMap;

/// One period of weather, in force from `start_min` until the next period starts.
#[derive(Debug, Clone, PartialEq)]
pub struct WeatherPeriod {
    pub start_min: f64,
    pub wind_20ft_m_per_s: f64,
    pub wind_from_deg: f64,
    /// Moistures for this period (all fuel models), when the stream gives them.
    pub moisture: Option<FuelMoisture>,
}

/// Weather over the simulation: periods in increasing `start_min`, the first at or before 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Weather {
    pub periods: Vec<WeatherPeriod>,
    /// The clock time at t = 0 (ISO 8601), when the stream or `--start` gives one.
    pub clock_start: Option<String>,
}

impl Weather {
    /// The same wind for the whole run.
    pub fn constant(wind_20ft_m_per_s: f64, wind_from_deg: f64) -> Self {
        Self {
            periods: vec![WeatherPeriod { start_min: 0.0, wind_20ft_m_per_s, wind_from_deg, moisture: None }],
            clock_start: None,
        }
    }

    /// Index of the period in force at `t_min` (the last one that has started; the first before
    /// any has).
    pub fn period_index(&self, t_min: f64) -> usize {
        self.periods.partition_point(|p| p.start_min <= t_min).saturating_sub(1)
    }

    /// Start of the period after the one in force at `t_min`, if any.
    pub fn next_change_min(&self, t_min: f64) -> Option<f64> {
        self.periods.get(self.period_index(t_min) + 1).map(|p| p.start_min)
    }
}

/// Fuel moistures: one set for all fuel models, optionally overridden per model number.
#[derive(Debug, Clone, PartialEq)]
pub struct MoistureTable {
    pub default: FuelMoisture,
    pub by_model: BTreeMap<u16, FuelMoisture>,
}

impl MoistureTable {
    /// One set for every model.
    pub fn uniform(m: FuelMoisture) -> Self {
        Self { default: m, by_model: BTreeMap::new() }
    }

    /// The moistures of fuel model `number`.
    pub fn for_model(&self, number: u16) -> FuelMoisture {
        self.by_model.get(&number).copied().unwrap_or(self.default)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_lookup() {
        let mut w = Weather::constant(5.0, 180.0);
        w.periods.push(WeatherPeriod { start_min: 60.0, wind_20ft_m_per_s: 8.0, wind_from_deg: 270.0, moisture: None });
        assert_eq!(w.period_index(-1.0), 0);
        assert_eq!(w.period_index(0.0), 0);
        assert_eq!(w.period_index(59.9), 0);
        assert_eq!(w.period_index(60.0), 1);
        assert_eq!(w.next_change_min(10.0), Some(60.0));
        assert_eq!(w.next_change_min(61.0), None);
    }
}
