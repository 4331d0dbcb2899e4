//! Rectangles of the s-plane.

use num_complex::Complex64;

use crate::DetError;

/// A closed rectangle σ_min ≤ Re s ≤ σ_max, im_min ≤ Im s ≤ im_max of the
/// dimensionless s-plane (s = σ + iN, time scaled so one revolution is 2π).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// Smallest real part σ.
    pub sigma_min: f64,
    /// Largest real part σ.
    pub sigma_max: f64,
    /// Smallest imaginary part.
    pub im_min: f64,
    /// Largest imaginary part.
    pub im_max: f64,
}

/// One of the four edges of a [`Region`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Edge {
    /// Im s = im_min.
    Bottom,
    /// Re s = σ_max.
    Right,
    /// Im s = im_max.
    Top,
    /// Re s = σ_min.
    Left,
}

impl Edge {
    /// All edges in counter-clockwise order, starting at the bottom.
    pub const ALL: [Edge; 4] = [Edge::Bottom, Edge::Right, Edge::Top, Edge::Left];

    /// The edge in words: `bottom (Im s = im_min)`.
    pub fn name(self) -> &'static str {
        match self {
            Edge::Bottom => "bottom (Im s = im_min)",
            Edge::Right => "right (σ = σ_max)",
            Edge::Top => "top (Im s = im_max)",
            Edge::Left => "left (σ = σ_min)",
        }
    }
}

impl Region {
    /// A rectangle; every bound finite and each range non-empty.
    pub fn new(sigma_min: f64, sigma_max: f64, im_min: f64, im_max: f64) -> Result<Self, DetError> {
        for (what, lo, hi) in [("sigma", sigma_min, sigma_max), ("imaginary part", im_min, im_max)] {
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(DetError::Region {
                    what,
                    detail: format!("bounds must be finite, got [{lo}, {hi}]"),
                });
            }
            if lo >= hi {
                return Err(DetError::Region {
                    what,
                    detail: format!("minimum {lo} must be below maximum {hi}"),
                });
            }
        }
        Ok(Self { sigma_min, sigma_max, im_min, im_max })
    }

    /// The strip of hot-spot number `hot_spots`: N − ½ ≤ Im s ≤ N + ½ and
    /// σ in [`sigma_min`, `sigma_max`] (docs/model.md §5).
    pub fn strip(hot_spots: u32, sigma_min: f64, sigma_max: f64) -> Result<Self, DetError> {
        if hot_spots == 0 {
            return Err(DetError::HotSpots(0));
        }
        if i64::from(hot_spots) > crate::MAX_HOT_SPOTS {
            return Err(DetError::HotSpotsTooLarge(hot_spots.into()));
        }
        let n = f64::from(hot_spots);
        Self::new(sigma_min, sigma_max, n - 0.5, n + 0.5)
    }

    /// Width in σ.
    pub fn width(&self) -> f64 {
        self.sigma_max - self.sigma_min
    }

    /// Height in Im s.
    pub fn height(&self) -> f64 {
        self.im_max - self.im_min
    }

    /// Centre point.
    pub fn center(&self) -> Complex64 {
        Complex64::new(0.5 * (self.sigma_min + self.sigma_max), 0.5 * (self.im_min + self.im_max))
    }

    /// Whether `s` lies in the closed rectangle.
    pub fn contains(&self, s: Complex64) -> bool {
        (self.sigma_min..=self.sigma_max).contains(&s.re) && (self.im_min..=self.im_max).contains(&s.im)
    }

    /// Whether `s` belongs to the region when regions stacked in Im s are to
    /// partition the plane: closed in σ, half-open [im_min, im_max) in Im s.
    pub fn owns(&self, s: Complex64) -> bool {
        (self.sigma_min..=self.sigma_max).contains(&s.re) && (self.im_min..self.im_max).contains(&s.im)
    }

    /// The rectangle grown by `margin` on every side.
    pub fn grown(&self, margin: f64) -> Self {
        Self {
            sigma_min: self.sigma_min - margin,
            sigma_max: self.sigma_max + margin,
            im_min: self.im_min - margin,
            im_max: self.im_max + margin,
        }
    }

    /// The rectangle with one edge moved outwards by `distance` (inwards
    /// when negative).
    pub fn with_edge_moved(&self, edge: Edge, distance: f64) -> Self {
        let mut r = *self;
        match edge {
            Edge::Bottom => r.im_min -= distance,
            Edge::Right => r.sigma_max += distance,
            Edge::Top => r.im_max += distance,
            Edge::Left => r.sigma_min -= distance,
        }
        r
    }

    /// Corners in counter-clockwise order starting at (σ_min, im_min); edge
    /// k runs from corner k to corner k + 1 (mod 4), as in [`Edge::ALL`].
    pub fn corners(&self) -> [Complex64; 4] {
        [
            Complex64::new(self.sigma_min, self.im_min),
            Complex64::new(self.sigma_max, self.im_min),
            Complex64::new(self.sigma_max, self.im_max),
            Complex64::new(self.sigma_min, self.im_max),
        ]
    }

    /// Splits along the longer side at `fraction` (0..1) of its length.
    pub fn split(&self, fraction: f64) -> (Self, Self) {
        let (mut a, mut b) = (*self, *self);
        if self.width() >= self.height() {
            let cut = self.sigma_min + fraction * self.width();
            a.sigma_max = cut;
            b.sigma_min = cut;
        } else {
            let cut = self.im_min + fraction * self.height();
            a.im_max = cut;
            b.im_min = cut;
        }
        (a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_empty_reversed_and_non_finite() {
        assert!(Region::new(0.5, -0.5, 0.0, 1.0).is_err());
        assert!(Region::new(0.0, 0.0, 0.0, 1.0).is_err());
        assert!(Region::new(f64::NAN, 1.0, 0.0, 1.0).is_err());
        assert!(Region::new(0.0, 1.0, 0.0, f64::INFINITY).is_err());
        assert!(Region::strip(0, -0.5, 0.5).is_err());
    }

    #[test]
    fn strips_partition_the_imaginary_axis() {
        let a = Region::strip(3, -0.5, 0.5).unwrap();
        let b = Region::strip(4, -0.5, 0.5).unwrap();
        let edge = Complex64::new(0.0, 3.5);
        assert!(a.owns(edge) != b.owns(edge));
        assert!(a.contains(edge) && b.contains(edge));
    }

    #[test]
    fn split_cuts_the_longer_side() {
        let r = Region::new(0.0, 4.0, 0.0, 1.0).unwrap();
        let (a, b) = r.split(0.25);
        assert_eq!(a.sigma_max, 1.0);
        assert_eq!(b.sigma_min, 1.0);
        assert_eq!(a.im_max, 1.0);
    }
}
