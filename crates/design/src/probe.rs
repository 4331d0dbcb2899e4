//! One band of a sweep re-analysed at changed parameters, over the whole
//! grid or over a window of it that follows the band.

use std::ops::Range;

use judder_det::{CharacteristicMatrix, Parameter, RootDerivatives, SpeedLine, level_speed_derivatives};
use judder_model::{Group, ParamKey, ThermalRates};
use judder_results::{Band, Peak};
use judder_sweep::bands::SeriesKind;
use judder_sweep::compute::{rates_at_speeds, solve_cell};
use judder_sweep::{RatesSpec, SweepDefinition};
use num_complex::Complex64;

use crate::DesignError;

/// One parameter set to a new value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// The parameter (mechanical, or a fixed rate).
    pub key: ParamKey,
    /// Its new value, SI.
    pub value: f64,
}

/// Half-width of the window that follows a band feature, Hz (at least
/// [`WINDOW_MIN_SPEEDS`] grid speeds).
pub const WINDOW_HALF_WIDTH_HZ: f64 = 2.0;
/// Fewest grid speeds on each side of a window's centre.
pub const WINDOW_MIN_SPEEDS: usize = 16;
/// Times a window is moved after the feature it follows sits at its edge.
const WINDOW_MOVES: usize = 6;

/// A band (hot-spot number × series) of a sweep.
#[derive(Debug, Clone)]
pub struct BandProbe<'a> {
    def: &'a SweepDefinition,
    hot_spots: u32,
    series: SeriesKind,
}

/// The value of `key` in a sweep (None for a rate in the thermal-rates mode
/// or a thermal-model parameter).
pub fn value_of(def: &SweepDefinition, key: ParamKey) -> Option<f64> {
    match (key.group(), def.rates()) {
        (Group::Mechanical, _) => key.of_mechanical(&def.params().mechanical),
        (Group::Rates, RatesSpec::Fixed { alpha, beta }) => key.of_rates(&ThermalRates { alpha, beta }),
        _ => None,
    }
}

/// The sweep with one parameter changed (validated).
pub fn changed(def: &SweepDefinition, change: Change) -> Result<SweepDefinition, DesignError> {
    let key = change.key;
    match (key.group(), def.rates()) {
        (Group::Mechanical, _) => {
            let mut params = *def.params();
            key.set_param(&mut params, change.value)?;
            Ok(def.with_params(params)?)
        }
        (Group::Rates, RatesSpec::Fixed { alpha, beta }) => {
            let mut rates = ThermalRates { alpha, beta };
            key.set_rate(&mut rates, change.value)?;
            Ok(def.with_fixed_rates(rates)?)
        }
        _ => Err(DesignError::Invalid(format!(
            "{} cannot be changed here: it does not enter A(s) directly, or the sweep takes α, β from \
             the thermal model",
            key.info().key
        ))),
    }
}

impl<'a> BandProbe<'a> {
    /// The band of hot-spot number `hot_spots` and series `series` (as in
    /// bands.json) of `def`.
    pub fn new(def: &'a SweepDefinition, hot_spots: u32, series: &str) -> Result<Self, DesignError> {
        if !def.hot_spots().contains(&hot_spots) {
            return Err(DesignError::Invalid(format!("the sweep has no hot-spot number {hot_spots}")));
        }
        let series = SeriesKind::from_name(series)
            .ok_or_else(|| DesignError::Invalid(format!("unknown series {series:?}")))?;
        Ok(Self { def, hot_spots, series })
    }

    /// The sweep.
    pub fn def(&self) -> &SweepDefinition {
        self.def
    }

    /// Hot-spot number of the band.
    pub fn hot_spots(&self) -> u32 {
        self.hot_spots
    }

    fn definition(&self, change: Option<Change>) -> Result<SweepDefinition, DesignError> {
        match change {
            Some(change) => changed(self.def, change),
            None => Ok(self.def.clone()),
        }
    }

    /// The band over grid speed indices `speeds` with `change` applied:
    /// what a sweep of the changed parameters gives there (to round-off).
    pub fn band(&self, change: Option<Change>, speeds: Range<usize>) -> Result<Band, DesignError> {
        let def = self.definition(change)?.restricted(&[self.hot_spots], speeds);
        let output = judder_sweep::analyse(&def)?;
        let name = self.series.name();
        Ok(output.bands.into_iter().find(|b| b.branch == name).expect("every series has a band"))
    }

    /// The band over the whole grid with `change` applied.
    pub fn full(&self, change: Option<Change>) -> Result<Band, DesignError> {
        self.band(change, 0..self.def.speeds().len())
    }

    /// Grid indices of a window around `speed_hz`.
    fn window(&self, speed_hz: f64) -> Range<usize> {
        let grid = self.def.speeds();
        let last = grid.len() - 1;
        let centre = grid.count_at_or_below(speed_hz).saturating_sub(1).min(last);
        let low = grid
            .count_at_or_below(speed_hz - WINDOW_HALF_WIDTH_HZ)
            .min(centre.saturating_sub(WINDOW_MIN_SPEEDS));
        let high = (grid.count_at_or_below(speed_hz + WINDOW_HALF_WIDTH_HZ))
            .max(centre + WINDOW_MIN_SPEEDS + 1)
            .min(grid.len());
        low..high.max(low + 1)
    }

    /// The growth maximum of the band near `speed_hz` with `change`
    /// applied: the largest growth over a window that is moved until the
    /// maximum is inside it (or at the grid's edge). None when the series
    /// has no root there.
    pub fn local_peak(&self, change: Option<Change>, speed_hz: f64) -> Result<Option<Peak>, DesignError> {
        let grid = self.def.speeds();
        let mut centre = speed_hz;
        for _ in 0..WINDOW_MOVES {
            let window = self.window(centre);
            let (first, last) = (grid.at(window.start), grid.at(window.end - 1));
            let band = self.band(change, window.clone())?;
            let Some(peak) = band.peak else { return Ok(None) };
            let at_window_edge = (peak.speed_hz == first && window.start > 0)
                || (peak.speed_hz == last && window.end < grid.len());
            if !at_window_edge {
                return Ok(Some(peak));
            }
            centre = peak.speed_hz;
        }
        Ok(None)
    }

    /// The lower edge (σ = 0, rising with speed) of the band nearest
    /// `speed_hz` with `change` applied, followed by moving the window: down
    /// while the window is all unstable, up while it is all stable. None
    /// when it cannot be found (the band vanished or starts below the grid).
    pub fn local_onset(&self, change: Option<Change>, speed_hz: f64) -> Result<Option<f64>, DesignError> {
        let grid = self.def.speeds();
        let mut centre = speed_hz;
        for _ in 0..WINDOW_MOVES {
            let window = self.window(centre);
            let (first, last) = (grid.at(window.start), grid.at(window.end - 1));
            let band = self.band(change, window.clone())?;
            let onsets: Vec<f64> = band.unstable.iter().filter_map(|i| i.from_hz).collect();
            if let Some(&nearest) =
                onsets.iter().min_by(|a, b| (*a - speed_hz).abs().total_cmp(&(*b - speed_hz).abs()))
            {
                return Ok(Some(nearest));
            }
            let all_unstable = band.unstable.iter().any(|i| i.from_hz.is_none() && i.to_hz.is_none());
            if all_unstable {
                if window.start == 0 {
                    return Ok(None);
                }
                centre = first;
            } else {
                if window.end == grid.len() {
                    return Ok(None);
                }
                centre = last;
            }
        }
        Ok(None)
    }

    /// α, β at `speed_hz`, and their slope along the speed (thermal-rates
    /// mode: the thermal model at the neighbouring grid speeds, as the band
    /// refinement interpolates them).
    fn line(&self, change: Option<Change>, speed_hz: f64) -> Result<SpeedLine, DesignError> {
        let def = self.definition(change)?;
        let grid = def.speeds();
        let k = grid.count_at_or_below(speed_hz).clamp(1, grid.len().max(2) - 1);
        let (fa, fb) = (grid.at(k - 1), grid.at(k.min(grid.len() - 1)));
        let rates = rates_at_speeds(&def, &[fa, fb])?;
        let width = fb - fa;
        let slope = |a: f64, b: f64| if width > 0.0 { (b - a) / width } else { 0.0 };
        let t = if width > 0.0 { ((speed_hz - fa) / width).clamp(0.0, 1.0) } else { 0.0 };
        Ok(SpeedLine {
            params: def.params().mechanical,
            speed_hz,
            rates: ThermalRates {
                alpha: rates[0].alpha + t * (rates[1].alpha - rates[0].alpha),
                beta: rates[0].beta + t * (rates[1].beta - rates[0].beta),
            },
            rates_per_hz: [slope(rates[0].alpha, rates[1].alpha), slope(rates[0].beta, rates[1].beta)],
        })
    }

    /// The series' root at `speed_hz` (a certified strip solve, as the band
    /// analysis does) and the matrix there; None when the strip is not
    /// certified or has no such root.
    fn root_at(
        &self,
        speed_hz: f64,
    ) -> Result<Option<(CharacteristicMatrix, Complex64, SpeedLine)>, DesignError> {
        let line = self.line(None, speed_hz)?;
        let strip = solve_cell(self.def, speed_hz, line.rates, self.hot_spots, &[]);
        if !strip.certified() {
            return Ok(None);
        }
        let Some(s) = self.series.pick_solution(&strip) else { return Ok(None) };
        Ok(Some((line.matrix(speed_hz)?, s, line)))
    }

    /// d(growth)/dθ at fixed speed of the series' root at `speed_hz`, 1/s
    /// per unit of each parameter; None when the root is not found or
    /// nearly double.
    pub fn growth_derivatives(
        &self,
        speed_hz: f64,
        keys: &[ParamKey],
    ) -> Result<Option<Vec<f64>>, DesignError> {
        let Some((matrix, s, _)) = self.root_at(speed_hz)? else { return Ok(None) };
        let derivatives = RootDerivatives::at(&matrix, s);
        if derivatives.ill_conditioned() {
            return Ok(None);
        }
        Ok(Some(keys.iter().map(|&k| derivatives.growth_and_frequency(Parameter::Key(k)).0).collect()))
    }

    /// d(critical speed)/dθ of the series' σ = 0 crossing at `speed_hz`, Hz
    /// per unit of each parameter; None when not differentiable there.
    pub fn onset_derivatives(
        &self,
        speed_hz: f64,
        keys: &[ParamKey],
    ) -> Result<Option<Vec<f64>>, DesignError> {
        let Some((_, s, line)) = self.root_at(speed_hz)? else { return Ok(None) };
        let parameters: Vec<Parameter> = keys.iter().map(|&k| Parameter::Key(k)).collect();
        Ok(level_speed_derivatives(&line, s, &parameters).ok().map(|d| d.d_speed_hz))
    }
}
