//! The answer first: the most dangerous bands of a sweep, ranked.

use crate::{Band, BandsFile, Interval, Peak, RIGHTMOST};

/// One line of a headline: a band, its peak and critical speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadlineRow {
    /// Hot-spot number.
    pub hot_spots: u32,
    /// Series: anti-phase, in-phase, or rightmost (when the strip's
    /// rightmost root is neither labelled series' root there).
    pub branch: String,
    /// The band's largest growth over the grid.
    pub peak: Peak,
    /// Whether that peak sits at the first or last grid speed (the growth
    /// may rise further outside the grid).
    pub peak_at_grid_edge: bool,
    /// Unstable intervals (σ > 0), Hz.
    pub unstable: Vec<Interval>,
    /// Intervals where σω exceeds the threshold, Hz, when bands.json was
    /// analysed with the same threshold (None otherwise).
    pub above_threshold: Option<Vec<Interval>>,
    /// Whether the peak growth exceeds the threshold.
    pub dangerous: bool,
}

/// Every band with a peak, most dangerous first (largest peak growth; of
/// equal peaks, lower hot-spot number first). A strip's `rightmost` band
/// is listed only where it is not the same root as one of its labelled
/// bands (a mechanical or unlabelled root, strong coupling). `grid` is the
/// first and last grid speed (Hz); `threshold` the growth above which a
/// band is dangerous (1/s).
pub fn headline(bands: &BandsFile, grid: [f64; 2], threshold: f64) -> Vec<HeadlineRow> {
    let same_peak = |a: &Peak, b: &Peak| {
        (a.growth_per_s - b.growth_per_s).abs() <= 1e-12 * a.growth_per_s.abs().max(1e-300)
            && (a.speed_hz - b.speed_hz).abs() <= 1e-9 * a.speed_hz.abs()
    };
    let exact = bands.threshold_growth_per_s == threshold;
    let mut rows: Vec<HeadlineRow> = bands
        .bands
        .iter()
        .filter_map(|band| {
            let peak = band.peak?;
            if band.branch == RIGHTMOST {
                let repeated = bands.bands.iter().any(|b: &Band| {
                    b.hot_spots == band.hot_spots
                        && b.branch != RIGHTMOST
                        && b.peak.is_some_and(|p| same_peak(&p, &peak))
                });
                if repeated {
                    return None;
                }
            }
            Some(HeadlineRow {
                hot_spots: band.hot_spots,
                branch: band.branch.clone(),
                peak,
                peak_at_grid_edge: peak.speed_hz == grid[0] || peak.speed_hz == grid[1],
                unstable: band.unstable.clone(),
                above_threshold: exact.then(|| band.above_threshold.clone()),
                dangerous: peak.growth_per_s > threshold,
            })
        })
        .collect();
    rows.sort_by(|a, b| {
        b.peak.growth_per_s.total_cmp(&a.peak.growth_per_s).then(a.hot_spots.cmp(&b.hot_spots))
    });
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    fn band(n: u32, branch: &str, growth: f64, speed: f64) -> Band {
        Band {
            hot_spots: n,
            branch: branch.into(),
            unstable: vec![Interval { from_hz: Some(speed - 1.0), to_hz: None }],
            above_threshold: vec![],
            peak: Some(Peak { speed_hz: speed, growth_per_s: growth, frequency_hz: 414.0 }),
            peaks: vec![],
            unstable_fraction: 0.5,
        }
    }

    #[test]
    fn ranked_without_repeating_the_verdict() {
        let bands = BandsFile::new(
            vec![
                band(5, "anti-phase", 3.3, 82.8),
                band(5, "in-phase", 0.5, 100.0),
                band(5, RIGHTMOST, 3.3, 82.8),
                band(10, "anti-phase", 1.7, 41.4),
                band(10, "in-phase", 0.2, 10.0),
                band(10, RIGHTMOST, 4.0, 20.0),
            ],
            0.7,
        );
        let rows = headline(&bands, [10.0, 100.0], 0.7);
        let order: Vec<(u32, &str)> = rows.iter().map(|r| (r.hot_spots, r.branch.as_str())).collect();
        assert_eq!(
            order,
            [(10, RIGHTMOST), (5, "anti-phase"), (10, "anti-phase"), (5, "in-phase"), (10, "in-phase")]
        );
        assert!(rows[3].peak_at_grid_edge && rows[4].peak_at_grid_edge && !rows[1].peak_at_grid_edge);
        assert!(rows[1].dangerous && !rows[3].dangerous);
        assert!(rows[0].above_threshold.is_some());
        assert!(headline(&bands, [10.0, 100.0], 0.0)[0].above_threshold.is_none());
    }
}
