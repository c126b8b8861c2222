//! Plot layout helpers without drawing: tick-label text, collision-free placement of line labels and
//! legends. Everything works in pixels (y grows downwards), so it can be tested without a backend.

/// An axis-aligned box in pixels, `x0 ≤ x1`, `y0 ≤ y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl Rect {
    /// A box from its top-left corner and its size.
    pub fn at(x: f64, y: f64, w: f64, h: f64) -> Self {
        Rect { x0: x, y0: y, x1: x + w, y1: y + h }
    }

    /// Width.
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }

    /// Height.
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }

    /// The box grown by `d` on every side.
    pub fn inflate(&self, d: f64) -> Self {
        Rect { x0: self.x0 - d, y0: self.y0 - d, x1: self.x1 + d, y1: self.y1 + d }
    }

    /// Whether the interiors of the two boxes intersect (touching edges do not count).
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether a point lies inside or on the box.
    pub fn contains(&self, p: (f64, f64)) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }

    /// Whether the segment a–b touches the box (Liang–Barsky clipping).
    pub fn hits_segment(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [(-dx, a.0 - self.x0), (dx, self.x1 - a.0), (-dy, a.1 - self.y0), (dy, self.y1 - a.1)] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// A line segment between two pixels.
pub type Segment = ((f64, f64), (f64, f64));

/// Number of decimals that show every multiple of `step` exactly (0 for 1, 5, 20; 1 for 0.5; 2 for 0.25).
pub fn tick_decimals(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    for d in 0..=9usize {
        let s = step * 10f64.powi(d as i32);
        if (s - s.round()).abs() <= 1e-6 * s.max(1.0) {
            return d;
        }
    }
    9
}

/// Tick-label text of `v` on a linear axis whose ticks are `step` apart: the same number of decimals for
/// every tick, zero always printed as "0" (never "-0" or "-0.0"), scientific notation for very large or very
/// small magnitudes.
pub fn format_tick(v: f64, step: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let step = if step.is_finite() && step > 0.0 { step } else { v.abs().max(1.0) };
    // a tick closer to zero than a millionth of the spacing is zero (plotters' ticks carry rounding noise)
    if v.abs() < 1e-6 * step {
        return "0".into();
    }
    let scale = v.abs().max(step);
    if !(1e-4..1e6).contains(&scale) {
        let exp = scale.log10().floor();
        let d = tick_decimals(step / 10f64.powf(exp)).min(4);
        return clean_zero(scientific(v, d));
    }
    clean_zero(format!("{:.*}", tick_decimals(step), v))
}

/// Tick-label text of `v` on a logarithmic axis: plain numbers from 0.001 to 99 999, otherwise scientific
/// ("2e-9"), at most three significant digits, never "-0".
pub fn format_log_tick(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        // three significant digits, trailing zeros dropped
        let d = (2 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.d$}");
        let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
        return clean_zero(s);
    }
    let s = scientific(v, 2);
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
    clean_zero(format!("{m}e{e}"))
}

fn scientific(v: f64, decimals: usize) -> String {
    format!("{v:.decimals$e}")
}

/// "-0", "-0.00", "-0e0" → the same without the sign.
fn clean_zero(s: String) -> String {
    let mantissa = s.split(['e', 'E']).next().unwrap_or("");
    if s.starts_with('-') && mantissa.chars().all(|c| matches!(c, '-' | '0' | '.')) {
        return "0".into();
    }
    s
}

/// Spread intervals along one axis so that none overlaps: interval `i` has its centre wanted at `want[i]`
/// and length `size[i]`; at least `gap` is kept between neighbours and all stay within `[lo, hi]` when they
/// fit. The order along the axis is kept, each displacement is as small as the clustering allows (a cluster
/// of touching intervals is centred on the mean of its wanted centres). Returns the centres.
pub fn spread(want: &[f64], size: &[f64], gap: f64, lo: f64, hi: f64) -> Vec<f64> {
    let n = want.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| want[a].total_cmp(&want[b]));
    // clusters of consecutive (sorted) intervals: (first index in `order`, count, start position)
    struct Cluster {
        first: usize,
        count: usize,
        start: f64,
    }
    let len = |c: &Cluster| -> f64 {
        (c.first..c.first + c.count).map(|k| size[order[k]]).sum::<f64>() + gap * (c.count.saturating_sub(1)) as f64
    };
    // start position that centres the cluster's intervals on their wanted centres in the mean
    let ideal = |c: &Cluster| -> f64 {
        let mut offset = 0.0;
        let mut sum = 0.0;
        for k in c.first..c.first + c.count {
            let s = size[order[k]];
            sum += want[order[k]] - (offset + 0.5 * s);
            offset += s + gap;
        }
        sum / c.count as f64
    };
    let clamp =
        |start: f64, l: f64| -> f64 { if l >= hi - lo { lo + 0.5 * (hi - lo - l) } else { start.clamp(lo, hi - l) } };
    let mut clusters: Vec<Cluster> = Vec::with_capacity(n);
    for k in 0..n {
        let mut c = Cluster { first: k, count: 1, start: 0.0 };
        c.start = clamp(ideal(&c), len(&c));
        clusters.push(c);
        // merge with the previous cluster while they overlap
        while clusters.len() > 1 {
            let last = &clusters[clusters.len() - 1];
            let prev = &clusters[clusters.len() - 2];
            if prev.start + len(prev) + gap <= last.start {
                break;
            }
            let last = clusters.pop().expect("two clusters");
            let prev = clusters.last_mut().expect("one cluster");
            prev.count += last.count;
            let start = ideal(prev);
            let l = len(prev);
            prev.start = clamp(start, l);
        }
    }
    let mut centre = vec![0.0; n];
    for c in &clusters {
        let mut pos = c.start;
        for k in c.first..c.first + c.count {
            let s = size[order[k]];
            centre[order[k]] = pos + 0.5 * s;
            pos += s + gap;
        }
    }
    centre
}

/// Boxes for labels at the ends of lines: label `i` of size `sizes[i]` (w, h) belongs to the line ending at
/// `ends[i]` (pixels) on the right edge `x` of the plot; the labels stand right of `x + pad`, vertically as
/// close to their line's end as possible, without overlapping each other (a gap of `gap`) and within
/// `[top, bottom]`.
pub fn place_end_labels(
    ends: &[(f64, f64)],
    sizes: &[(f64, f64)],
    x: f64,
    pad: f64,
    gap: f64,
    top: f64,
    bottom: f64,
) -> Vec<Rect> {
    let want: Vec<f64> = ends.iter().map(|e| e.1).collect();
    let hs: Vec<f64> = sizes.iter().map(|s| s.1).collect();
    let ys = spread(&want, &hs, gap, top, bottom);
    ys.iter().zip(sizes).map(|(&y, &(w, h))| Rect::at(x + pad, y - 0.5 * h, w, h)).collect()
}

/// Where a legend box of `size` (w, h) fits inside `plot` without touching any of the drawn `segments` or
/// `obstacles` (kept `clearance` away): the first free spot of a list of positions, corners first. `None`
/// when no spot is free.
pub fn legend_spot(
    plot: &Rect,
    size: (f64, f64),
    segments: &[Segment],
    obstacles: &[Rect],
    inset: f64,
    clearance: f64,
) -> Option<Rect> {
    let (w, h) = size;
    let free_w = plot.width() - w - 2.0 * inset;
    let free_h = plot.height() - h - 2.0 * inset;
    if free_w < 0.0 || free_h < 0.0 {
        return None;
    }
    // (fraction across, fraction down): corners, then edge middles, then the rest of a 5 × 5 grid
    let mut spots: Vec<(f64, f64)> =
        vec![(1.0, 0.0), (0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.0), (0.5, 1.0), (1.0, 0.5), (0.0, 0.5)];
    for fy in [0.0, 0.25, 0.5, 0.75, 1.0] {
        for fx in [1.0, 0.0, 0.75, 0.25, 0.5] {
            if !spots.contains(&(fx, fy)) {
                spots.push((fx, fy));
            }
        }
    }
    spots.into_iter().map(|(fx, fy)| Rect::at(plot.x0 + inset + fx * free_w, plot.y0 + inset + fy * free_h, w, h)).find(
        |r| {
            let grown = r.inflate(clearance);
            !obstacles.iter().any(|o| o.overlaps(&grown)) && !segments.iter().any(|&(a, b)| grown.hits_segment(a, b))
        },
    )
}

/// The pieces of the polyline `pts` that lie at or below `ymax` (data coordinates), cut where it crosses
/// `ymax`: a line that leaves the plot through its top edge is drawn up to the edge, not beyond it.
pub fn clip_above(pts: &[(f64, f64)], ymax: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let cut = |a: (f64, f64), b: (f64, f64)| -> (f64, f64) {
        let t = (ymax - a.1) / (b.1 - a.1);
        (a.0 + t * (b.0 - a.0), ymax)
    };
    for (k, &p) in pts.iter().enumerate() {
        let prev = if k > 0 { Some(pts[k - 1]) } else { None };
        if p.1 <= ymax {
            if let Some(q) = prev.filter(|q| q.1 > ymax) {
                cur.push(cut(q, p));
            }
            cur.push(p);
        } else if let Some(q) = prev.filter(|q| q.1 <= ymax) {
            cur.push(cut(q, p));
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Whether two polylines nearly coincide where they overlap: both must run with x non-decreasing and share
/// at least half of their joint x range; at `samples` evenly spaced x in the shared range their linearly
/// interpolated y must differ by at most `tol` at a `fraction` of the samples or more.
pub fn coincide(a: &[(f64, f64)], b: &[(f64, f64)], tol: f64, fraction: f64, samples: usize) -> bool {
    let sorted = |p: &[(f64, f64)]| p.len() >= 2 && p.windows(2).all(|w| w[1].0 >= w[0].0);
    if !sorted(a) || !sorted(b) || samples == 0 {
        return false;
    }
    let (lo, hi) = (a[0].0.max(b[0].0), a[a.len() - 1].0.min(b[b.len() - 1].0));
    let (ulo, uhi) = (a[0].0.min(b[0].0), a[a.len() - 1].0.max(b[b.len() - 1].0));
    if hi <= lo || hi - lo < 0.5 * (uhi - ulo) {
        return false;
    }
    let at = |p: &[(f64, f64)], x: f64| -> f64 {
        let k = p.partition_point(|q| q.0 < x).clamp(1, p.len() - 1);
        let (q0, q1) = (p[k - 1], p[k]);
        if q1.0 > q0.0 { q0.1 + (x - q0.0) / (q1.0 - q0.0) * (q1.1 - q0.1) } else { q1.1 }
    };
    let close = (0..samples)
        .filter(|&k| {
            let x = lo + (hi - lo) * (k as f64 + 0.5) / samples as f64;
            (at(a, x) - at(b, x)).abs() <= tol
        })
        .count();
    close as f64 >= fraction * samples as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_negative_zero(s: &str) {
        let mantissa = s.split('e').next().unwrap();
        assert!(
            !(mantissa.starts_with('-') && mantissa.chars().all(|c| matches!(c, '-' | '0' | '.'))),
            "negative zero: {s}"
        );
    }

    #[test]
    fn report_tick_formatter_prints_zero_as_0() {
        for step in [1e-9, 1e-5, 0.001, 0.02, 0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0, 20.0, 100.0, 2e5, 1e7] {
            for v in [0.0, -0.0, -1e-17, 1e-17, -1e-12 * step, 1e-9 * step, -0.4 * step * 1e-6] {
                let s = format_tick(v, step);
                assert_eq!(s, "0", "v = {v:e}, step = {step:e}");
            }
            // a whole row of ticks across zero, as plotters computes them (with rounding noise)
            for k in -5..=5 {
                let v = k as f64 * step + if k == 0 { -step * 1e-13 } else { 0.0 };
                let s = format_tick(v, step);
                no_negative_zero(&s);
                if k == 0 {
                    assert_eq!(s, "0");
                }
            }
        }
        assert_eq!(format_log_tick(-0.0), "0");
        no_negative_zero(&format_log_tick(-1e-30));
        no_negative_zero(&clean_zero("-0.0".into()));
        no_negative_zero(&clean_zero("-0e0".into()));
    }

    #[test]
    fn report_tick_formatter_uses_the_decimals_of_the_step() {
        assert_eq!(format_tick(20.0, 20.0), "20");
        assert_eq!(format_tick(180.0, 20.0), "180");
        assert_eq!(format_tick(-0.6, 0.2), "-0.6");
        assert_eq!(format_tick(1.0, 0.2), "1.0");
        assert_eq!(format_tick(0.75, 0.25), "0.75");
        assert_eq!(format_tick(1.5, 0.25), "1.50");
        assert_eq!(format_tick(2.5e-5, 5e-6), "2.5e-5");
        assert_eq!(format_tick(3e6, 1e6), "3e6");
        assert_eq!(format_tick(0.30000000000000004, 0.1), "0.3");
        assert_eq!(format_log_tick(2e-9), "2e-9");
        assert_eq!(format_log_tick(1.0), "1");
        assert_eq!(format_log_tick(0.05), "0.05");
        assert_eq!(format_log_tick(300.0), "300");
        assert_eq!(format_log_tick(1e6), "1e6");
    }

    #[test]
    fn report_spread_keeps_order_and_separates() {
        let want = [100.0, 101.0, 101.0, 102.0, 300.0];
        let size = [14.0; 5];
        let c = spread(&want, &size, 2.0, 0.0, 500.0);
        for i in 0..3 {
            assert!(c[i + 1] - c[i] >= 16.0 - 1e-9, "{c:?}");
        }
        assert!((c[4] - 300.0).abs() < 1e-9, "a lone label stays where it is: {c:?}");
        // the cluster is centred on its wanted centres
        let mean: f64 = c[..4].iter().sum::<f64>() / 4.0;
        assert!((mean - 101.0).abs() < 1e-9, "{c:?}");
        // bounds
        let c = spread(&[1.0, 2.0, 3.0], &[10.0; 3], 2.0, 0.0, 100.0);
        assert!(c[0] - 5.0 >= -1e-9 && c[2] - c[1] >= 12.0 - 1e-9, "{c:?}");
        let c = spread(&[99.0, 99.5], &[10.0; 2], 2.0, 0.0, 100.0);
        assert!(c[1] + 5.0 <= 100.0 + 1e-9 && c[1] - c[0] >= 12.0 - 1e-9, "{c:?}");
    }

    /// Order lines through the origin converge at low speed and can end at the same frequency (an engine order
    /// equal to a blade order): their end labels must still not overlap.
    #[test]
    fn report_end_labels_of_converging_lines_do_not_overlap() {
        // lines f = order·n in pixels: right edge at x = 800, y = 550 − order·k
        let orders = [1.0, 2.0, 3.0, 4.0, 4.0, 5.0, 5.5, 6.0, 6.5, 7.0, 8.0, 8.0, 14.0, 0.5, 1.5];
        let ends: Vec<(f64, f64)> = orders.iter().map(|o| (800.0, 550.0 - o * 12.0)).collect();
        let sizes: Vec<(f64, f64)> = orders.iter().map(|o| (40.0 + 4.0 * o, 14.0)).collect();
        let boxes = place_end_labels(&ends, &sizes, 800.0, 4.0, 1.0, 40.0, 560.0);
        for i in 0..boxes.len() {
            assert!(boxes[i].y0 >= 40.0 - 1e-9 && boxes[i].y1 <= 560.0 + 1e-9, "{:?}", boxes[i]);
            assert!(boxes[i].x0 >= 800.0, "labels stand right of the plot: {:?}", boxes[i]);
            for j in 0..i {
                assert!(!boxes[i].overlaps(&boxes[j]), "labels {i} and {j} overlap: {:?} {:?}", boxes[i], boxes[j]);
            }
        }
        // each label stays next to its line: order along the edge is kept
        for i in 0..orders.len() {
            for j in 0..orders.len() {
                if orders[i] > orders[j] {
                    assert!(boxes[i].y0 < boxes[j].y0, "label order kept for {} and {}", orders[i], orders[j]);
                }
            }
        }
        // far-apart labels are not moved
        let lone = place_end_labels(&[(800.0, 100.0), (800.0, 300.0)], &[(40.0, 14.0); 2], 800.0, 4.0, 1.0, 0.0, 600.0);
        assert_eq!(lone[0].y0, 93.0);
        assert_eq!(lone[1].y0, 293.0);
    }

    #[test]
    fn report_legend_avoids_drawn_lines() {
        let plot = Rect { x0: 0.0, y0: 0.0, x1: 800.0, y1: 500.0 };
        // a diagonal from the lower left to the upper right: the upper-right corner is taken
        let diag = [((0.0, 500.0), (800.0, 0.0))];
        let r = legend_spot(&plot, (150.0, 80.0), &diag, &[], 8.0, 3.0).expect("a free corner");
        assert!(!r.inflate(3.0).hits_segment(diag[0].0, diag[0].1));
        assert!(r.x0 < 400.0 && r.y0 < 250.0, "upper left: {r:?}");
        // lines everywhere: no spot
        let grid: Vec<_> = (0..=40).map(|k| ((0.0, k as f64 * 12.5), (800.0, k as f64 * 12.5))).collect();
        assert!(legend_spot(&plot, (150.0, 80.0), &grid, &[], 8.0, 3.0).is_none());
        // an obstacle in the upper right pushes it elsewhere
        let ob = [Rect::at(600.0, 0.0, 200.0, 200.0)];
        let r = legend_spot(&plot, (150.0, 80.0), &[], &ob, 8.0, 3.0).unwrap();
        assert!(!r.overlaps(&ob[0]));
    }

    #[test]
    fn report_clip_above_cuts_at_the_top() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (2.0, 4.0), (3.0, 2.0), (4.0, 0.0)];
        let pieces = clip_above(&pts, 3.0);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0], vec![(0.0, 0.0), (1.0, 2.0), (1.5, 3.0)]);
        assert_eq!(pieces[1], vec![(2.5, 3.0), (3.0, 2.0), (4.0, 0.0)]);
        assert!(clip_above(&[(0.0, 5.0), (1.0, 6.0)], 3.0).is_empty());
        assert_eq!(clip_above(&pts, 10.0), vec![pts.to_vec()]);
    }

    #[test]
    fn report_coincide_detects_hidden_lines() {
        let t: Vec<f64> = (0..500).map(|k| k as f64 * 0.01).collect();
        let a: Vec<(f64, f64)> = t.iter().map(|&x| (x, (7.0 * x).sin())).collect();
        let b: Vec<(f64, f64)> = t.iter().map(|&x| (x, (7.0 * x).sin() + 1e-3)).collect();
        let c: Vec<(f64, f64)> = t.iter().map(|&x| (x, (7.0 * x).cos())).collect();
        assert!(coincide(&a, &b, 0.01, 0.8, 200));
        assert!(!coincide(&a, &c, 0.01, 0.8, 200));
        // a closed loop (x not monotonic) is never called coincident
        let lp: Vec<(f64, f64)> = t.iter().map(|&x| (x.cos(), x.sin())).collect();
        assert!(!coincide(&lp, &lp, 0.01, 0.8, 200));
        // a short piece of the same curve does not count
        assert!(!coincide(&a, &a[..100], 0.01, 0.8, 200));
    }

    #[test]
    fn report_segment_box_intersection() {
        let r = Rect { x0: 10.0, y0: 10.0, x1: 20.0, y1: 20.0 };
        assert!(r.hits_segment((0.0, 15.0), (30.0, 15.0)));
        assert!(r.hits_segment((12.0, 12.0), (13.0, 13.0)));
        assert!(!r.hits_segment((0.0, 0.0), (30.0, 5.0)));
        assert!(!r.hits_segment((0.0, 25.0), (25.0, 40.0)));
        assert!(r.hits_segment((0.0, 30.0), (30.0, 0.0)));
    }
}
