//! Rotation speeds in the units engineers use: Hz (revolutions per second,
//! the unit of every file), rpm, or the road speed in km/h of a vehicle
//! with a given rolling radius.

use judder_model::Vehicle;

/// A unit for showing rotation speeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpeedUnit {
    /// Revolutions per second (the unit of every file).
    #[default]
    Hz,
    /// Revolutions per minute.
    Rpm,
    /// Road speed of the vehicle, km/h (needs its rolling radius).
    Kmh,
}

/// A rotation speed unit with what it needs to convert.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedScale {
    unit: SpeedUnit,
    vehicle: Option<Vehicle>,
}

impl SpeedScale {
    /// Hz, as in the files.
    pub const HZ: SpeedScale = SpeedScale { unit: SpeedUnit::Hz, vehicle: None };

    /// The scale of `unit`; km/h needs `vehicle`.
    pub fn new(unit: SpeedUnit, vehicle: Option<Vehicle>) -> Result<Self, String> {
        if unit == SpeedUnit::Kmh && vehicle.is_none() {
            return Err("road speeds (km/h) need the tyre's rolling radius: give \"vehicle\": \
                        {\"rolling_radius_m\": 0.31} in the sweep or parameter file"
                .to_owned());
        }
        Ok(Self { unit, vehicle })
    }

    /// The unit.
    pub fn unit(&self) -> SpeedUnit {
        self.unit
    }

    /// A speed in Hz shown in this unit.
    pub fn of_hz(&self, hz: f64) -> f64 {
        match (self.unit, self.vehicle) {
            (SpeedUnit::Hz, _) => hz,
            (SpeedUnit::Rpm, _) => hz * 60.0,
            (SpeedUnit::Kmh, Some(v)) => v.kmh(hz),
            (SpeedUnit::Kmh, None) => unreachable!("a km/h scale has a vehicle"),
        }
    }

    /// The unit's symbol: `Hz`, `rpm`, `km/h`.
    pub fn symbol(&self) -> &'static str {
        match self.unit {
            SpeedUnit::Hz => "Hz",
            SpeedUnit::Rpm => "rpm",
            SpeedUnit::Kmh => "km/h",
        }
    }

    /// The axis or column name: `rotation speed f (Hz)`, `rotation speed
    /// (rpm)`, `road speed (km/h)`.
    pub fn axis_name(&self) -> &'static str {
        match self.unit {
            SpeedUnit::Hz => "rotation speed f (Hz)",
            SpeedUnit::Rpm => "rotation speed (rpm)",
            SpeedUnit::Kmh => "road speed (km/h)",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions() {
        let v = Vehicle { rolling_radius_m: 0.31 };
        assert_eq!(SpeedScale::HZ.of_hz(41.39), 41.39);
        assert_eq!(SpeedScale::new(SpeedUnit::Rpm, None).unwrap().of_hz(41.39), 41.39 * 60.0);
        let kmh = SpeedScale::new(SpeedUnit::Kmh, Some(v)).unwrap();
        assert!((kmh.of_hz(41.39) - 290.2).abs() < 0.1);
        assert!(SpeedScale::new(SpeedUnit::Kmh, None).unwrap_err().contains("rolling_radius_m"));
    }
}
