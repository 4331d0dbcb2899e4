//! Pixel-space helpers: thinning dense series without changing how they
//! look, and placing labels without overlaps.

/// Thins a series sorted by x for drawing: of the points that fall into one
/// pixel column (`column(x)`), keeps the first, the lowest, the highest and
/// the last, in their order (the "M4" reduction). The drawn polyline covers
/// exactly the same pixels; a 9001-point curve on a 800 px axis keeps at
/// most 3200 points and usually far fewer.
pub(crate) fn thin(points: &[(f64, f64)], column: impl Fn(f64) -> i32) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(points.len().min(4096));
    let mut k = 0;
    while k < points.len() {
        let c = column(points[k].0);
        let mut end = k + 1;
        while end < points.len() && column(points[end].0) == c {
            end += 1;
        }
        let group = &points[k..end];
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in group.iter().enumerate() {
            if p.1 < group[lo].1 {
                lo = i;
            }
            if p.1 > group[hi].1 {
                hi = i;
            }
        }
        let mut keep = [0, lo.min(hi), lo.max(hi), group.len() - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for i in keep {
            if i != last {
                out.push(group[i]);
                last = i;
            }
        }
        k = end;
    }
    out
}

/// A rectangle in pixels: left, top, width, height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Rect {
    pub x: i32,
    pub y: i32,
    pub w: i32,
    pub h: i32,
}

impl Rect {
    fn overlaps(&self, other: &Rect) -> bool {
        self.x < other.x + other.w
            && other.x < self.x + self.w
            && self.y < other.y + other.h
            && other.y < self.y + self.h
    }

    fn inside(&self, bounds: &Rect) -> bool {
        self.x >= bounds.x
            && self.y >= bounds.y
            && self.x + self.w <= bounds.x + bounds.w
            && self.y + self.h <= bounds.y + bounds.h
    }
}

/// Places labels one at a time, each at the first candidate position that
/// stays inside the bounds and clear of every earlier label and obstacle.
pub(crate) struct Placer {
    bounds: Rect,
    taken: Vec<Rect>,
}

impl Placer {
    /// A placer for labels inside `bounds`.
    pub fn new(bounds: Rect) -> Self {
        Self { bounds, taken: Vec::new() }
    }

    /// Marks an area that labels must keep clear of (a marker, a legend).
    pub fn block(&mut self, rect: Rect) {
        self.taken.push(rect);
    }

    /// The first candidate that fits, now taken; None if none does.
    pub fn place(&mut self, candidates: impl IntoIterator<Item = Rect>) -> Option<Rect> {
        self.place_if(candidates, |_| true)
    }

    /// The first candidate that fits and that `accept` accepts, now taken.
    pub fn place_if(
        &mut self,
        candidates: impl IntoIterator<Item = Rect>,
        accept: impl Fn(&Rect) -> bool,
    ) -> Option<Rect> {
        let found = candidates
            .into_iter()
            .find(|c| c.inside(&self.bounds) && !self.taken.iter().any(|t| t.overlaps(c)) && accept(c))?;
        self.taken.push(found);
        Some(found)
    }
}

impl Rect {
    /// Squared distance from the rectangle to the point (x, y), px² (0
    /// inside).
    pub fn distance2(&self, (x, y): (i32, i32)) -> i64 {
        let dx = i64::from((self.x - x).max(x - (self.x + self.w)).max(0));
        let dy = i64::from((self.y - y).max(y - (self.y + self.h)).max(0));
        dx * dx + dy * dy
    }

    /// The point of the rectangle's edge nearest to (x, y), px.
    pub fn nearest(&self, (x, y): (i32, i32)) -> (i32, i32) {
        (x.clamp(self.x, self.x + self.w), y.clamp(self.y, self.y + self.h))
    }
}

/// Candidate boxes of size `w` × `h` for a label of the point (x, y) at
/// growing distances (`gap` and further), so that a label finds a place
/// near its own point before a far one.
pub(crate) fn rings(x: i32, y: i32, w: i32, h: i32, gap: i32) -> Vec<Rect> {
    [1, 2, 4, 7].into_iter().flat_map(|k| around(x, y, w, h, gap * k)).collect()
}

/// Candidate boxes of size `w` × `h` for a label of the point (x, y), `gap`
/// pixels away: above, above right, above left, right, left, below.
pub(crate) fn around(x: i32, y: i32, w: i32, h: i32, gap: i32) -> [Rect; 6] {
    [
        Rect { x: x - w / 2, y: y - gap - h, w, h },
        Rect { x: x + gap, y: y - gap - h, w, h },
        Rect { x: x - gap - w, y: y - gap - h, w, h },
        Rect { x: x + gap + 2, y: y - h / 2, w, h },
        Rect { x: x - gap - 2 - w, y: y - h / 2, w, h },
        Rect { x: x - w / 2, y: y + gap, w, h },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_the_extremes_of_each_column() {
        let points: Vec<(f64, f64)> = (0..1000).map(|k| (k as f64, ((k * 37) % 101) as f64)).collect();
        let thinned = thin(&points, |x| (x / 100.0) as i32);
        assert!(thinned.len() <= 40);
        for c in 0..10 {
            let group: Vec<f64> = points[c * 100..(c + 1) * 100].iter().map(|p| p.1).collect();
            let kept: Vec<f64> =
                thinned.iter().filter(|p| (p.0 / 100.0) as usize == c).map(|p| p.1).collect();
            let max = group.iter().copied().fold(f64::MIN, f64::max);
            let min = group.iter().copied().fold(f64::MAX, f64::min);
            assert!(kept.contains(&max) && kept.contains(&min));
            assert_eq!(kept.first(), group.first());
            assert_eq!(kept.last(), group.last());
        }
        assert!(thinned.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn thinning_a_sparse_series_keeps_every_point() {
        let points = [(0.0, 1.0), (1.0, 2.0), (2.0, 0.5)];
        assert_eq!(thin(&points, |x| (10.0 * x) as i32), points);
    }

    #[test]
    fn distances_to_rectangles() {
        let r = Rect { x: 10, y: 10, w: 20, h: 10 };
        assert_eq!(r.distance2((15, 15)), 0);
        assert_eq!(r.distance2((0, 15)), 100);
        assert_eq!(r.distance2((33, 24)), 9 + 16);
        assert_eq!(r.nearest((0, 0)), (10, 10));
    }

    #[test]
    fn placer_refuses_overlaps_and_the_outside() {
        let mut placer = Placer::new(Rect { x: 0, y: 0, w: 100, h: 100 });
        let a = Rect { x: 10, y: 10, w: 30, h: 10 };
        assert_eq!(placer.place([a]), Some(a));
        assert_eq!(placer.place([Rect { x: 20, y: 15, w: 30, h: 10 }]), None);
        assert_eq!(placer.place([Rect { x: 90, y: 50, w: 30, h: 10 }]), None);
        let b = Rect { x: 40, y: 10, w: 30, h: 10 };
        assert_eq!(placer.place([Rect { x: 20, y: 15, w: 30, h: 10 }, b]), Some(b));
    }
}
