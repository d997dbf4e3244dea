//! Where a figure's curves come from: the rows of a run held in memory, or curves thinned
//! while a table streams past ([`Thinned`]). Thinning keeps, per bucket of consecutive
//! rows, the first point and the points of smallest and largest value of each curve drawn
//! ([`Envelope`]), so a curve that oscillates faster than a bucket keeps its peaks, and
//! memory is O(buckets × curves drawn), whatever the number of rows or coordinates.

use crate::engine::Row;

/// Buckets of rows a thinned curve keeps ([`Envelope`]): each keeps its first point and
/// those of smallest and largest value, so a curve has at most 3 × 2000 + 1 points.
pub const PLOT_BUCKETS: u64 = 2000;

/// A quantity drawn from each row of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// α, deg.
    Alpha,
    /// q_k (0-based index into the coordinates).
    Q(usize),
    /// ω_i (0-based b-component).
    Omega(usize),
    /// |(|H| / |H(0)| − 1)|.
    HDrift,
    /// |ε1² + ε2² + ε3² + ε4² − 1|.
    EpsDrift,
}

impl Quantity {
    /// Its value in `row`; `h0` is |H| of the first row.
    pub fn of(self, row: &Row, h0: f64) -> f64 {
        match self {
            Quantity::Alpha => row.alpha_deg,
            Quantity::Q(k) => row.q.get(k).copied().unwrap_or(f64::NAN),
            Quantity::Omega(i) => row.omega[i],
            Quantity::HDrift => (row.h_mag / h0 - 1.0).abs(),
            Quantity::EpsDrift => (row.eps_sq() - 1.0).abs(),
        }
    }

    /// The quantities of a run's figure that draws the coordinates `shown`: α, those q_k,
    /// ω and the two drifts.
    pub fn of_figure(shown: &[usize]) -> Vec<Quantity> {
        let mut q = vec![Quantity::Alpha];
        q.extend(shown.iter().map(|&k| Quantity::Q(k)));
        q.extend((0..3).map(Quantity::Omega));
        q.extend([Quantity::HDrift, Quantity::EpsDrift]);
        q
    }
}

/// The curves of one run (or table) that a figure draws.
pub trait Curves {
    /// The (t, value) points of `quantity` (empty if it was not kept).
    fn points(&self, quantity: Quantity) -> Vec<(f64, f64)>;
    /// Largest |q_k| over the run (0 for no such coordinate): the figure draws the
    /// coordinates of largest peaks ([`drawn_coordinates`]).
    fn peak(&self, k: usize) -> f64;
}

impl Curves for &[Row] {
    fn points(&self, quantity: Quantity) -> Vec<(f64, f64)> {
        let h0 = self.first().map_or(1.0, |r| r.h_mag);
        self.iter().map(|r| (r.t_s, quantity.of(r, h0))).collect()
    }

    fn peak(&self, k: usize) -> f64 {
        self.iter()
            .filter_map(|r| r.q.get(k))
            .map(|q| q.abs())
            .fold(0.0, f64::max)
    }
}

/// The coordinates a q_r panel draws out of `n`: the [`super::MAX_COORDINATES_DRAWN`] of
/// largest `peak`, in index order.
pub fn drawn_coordinates(n: usize, peak: impl Fn(usize) -> f64) -> Vec<usize> {
    let mut shown: Vec<usize> = (0..n).collect();
    shown.sort_by(|&a, &b| peak(b).total_cmp(&peak(a)));
    shown.truncate(super::MAX_COORDINATES_DRAWN);
    shown.sort_unstable();
    shown
}

/// One curve thinned as its points stream past: all points of a run of at most
/// [`PLOT_BUCKETS`] rows; else, per bucket of consecutive points, its first and those of
/// smallest and largest value (in time order, each once), and the last point.
#[derive(Debug, Clone)]
pub struct Envelope {
    stride: u64,
    n: u64,
    /// The current bucket's first, smallest and largest: (index, t, value).
    bucket: [Option<(u64, f64, f64)>; 3],
    points: Vec<(f64, f64)>,
    last_kept: Option<u64>,
    last: Option<(u64, f64, f64)>,
}

impl Envelope {
    /// The envelope of a curve of `rows` points.
    pub fn new(rows: u64) -> Envelope {
        let stride = rows.div_ceil(PLOT_BUCKETS).max(1);
        Envelope {
            stride,
            n: 0,
            bucket: [None; 3],
            points: Vec::with_capacity(rows.min(3 * PLOT_BUCKETS + 1) as usize),
            last_kept: None,
            last: None,
        }
    }

    /// Takes the next point.
    pub fn push(&mut self, t: f64, v: f64) {
        let k = self.n;
        self.n += 1;
        if self.stride == 1 {
            self.points.push((t, v));
            return;
        }
        let [first, low, high] = &mut self.bucket;
        if first.is_none() {
            *first = Some((k, t, v));
        }
        if low.is_none_or(|(_, _, old)| v < old) {
            *low = Some((k, t, v));
        }
        if high.is_none_or(|(_, _, old)| v > old) {
            *high = Some((k, t, v));
        }
        self.last = Some((k, t, v));
        if self.n.is_multiple_of(self.stride) {
            self.close_bucket();
        }
    }

    fn close_bucket(&mut self) {
        let mut kept: Vec<(u64, f64, f64)> =
            self.bucket.iter_mut().filter_map(Option::take).collect();
        kept.sort_by_key(|p| p.0);
        kept.dedup_by_key(|p| p.0);
        if let Some(p) = kept.last() {
            self.last_kept = Some(p.0);
        }
        self.points.extend(kept.into_iter().map(|(_, t, v)| (t, v)));
    }

    /// The points kept, in time order.
    pub fn finish(mut self) -> Vec<(f64, f64)> {
        if self.stride > 1 {
            let last = self.last.take();
            self.close_bucket();
            if let Some((k, t, v)) = last {
                if self.last_kept.is_none_or(|j| j < k) {
                    self.points.push((t, v));
                }
            }
        }
        self.points
    }
}

/// The curves of one table kept while it streamed past: the envelopes of the quantities
/// drawn and the peak |q_k| of every coordinate.
#[derive(Debug, Clone, Default)]
pub struct Thinned {
    /// Largest |q_k| per coordinate.
    pub peaks: Vec<f64>,
    /// Each quantity kept and its thinned points.
    pub curves: Vec<(Quantity, Vec<(f64, f64)>)>,
}

impl Curves for Thinned {
    fn points(&self, quantity: Quantity) -> Vec<(f64, f64)> {
        self.curves
            .iter()
            .find(|(q, _)| *q == quantity)
            .map_or_else(Vec::new, |(_, p)| p.clone())
    }

    fn peak(&self, k: usize) -> f64 {
        self.peaks.get(k).copied().unwrap_or(0.0)
    }
}

/// Thins rows as they stream past into the [`Envelope`]s of `quantities`.
#[derive(Debug, Clone)]
pub struct Thinner {
    h0: Option<f64>,
    envelopes: Vec<(Quantity, Envelope)>,
}

impl Thinner {
    /// A thinner of a run of `rows` rows keeping `quantities`.
    pub fn new(rows: u64, quantities: &[Quantity]) -> Thinner {
        Thinner {
            h0: None,
            envelopes: quantities
                .iter()
                .map(|&q| (q, Envelope::new(rows)))
                .collect(),
        }
    }

    /// Takes the next row.
    pub fn push(&mut self, row: &Row) {
        let h0 = *self.h0.get_or_insert(row.h_mag);
        for (q, e) in &mut self.envelopes {
            e.push(row.t_s, q.of(row, h0));
        }
    }

    /// The curves kept, with the coordinates' `peaks`.
    pub fn finish(self, peaks: Vec<f64>) -> Thinned {
        Thinned {
            peaks,
            curves: self
                .envelopes
                .into_iter()
                .map(|(q, e)| (q, e.finish()))
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A known signal: a carrier of period 7 points (far faster than a bucket of 500)
    /// whose amplitude rises linearly, with one lone spike.
    fn signal(k: u64) -> f64 {
        let spike = if k == 123_457 { 5.0 } else { 0.0 };
        (k as f64 * 2.0 * std::f64::consts::PI / 7.0).sin() * (1.0 + k as f64 * 1e-6) + spike
    }

    #[test]
    fn val_envelope_keeps_every_buckets_extremes_of_a_known_signal() {
        let rows = 1_000_000_u64;
        let mut e = Envelope::new(rows);
        for k in 0..rows {
            e.push(k as f64, signal(k));
        }
        let points = e.finish();
        assert!(
            points.len() <= 3 * PLOT_BUCKETS as usize + 1,
            "{}",
            points.len()
        );
        assert!(points.windows(2).all(|w| w[0].0 < w[1].0), "time order");
        assert_eq!(points.first(), Some(&(0.0, signal(0))));
        let last = (rows - 1) as f64;
        assert_eq!(points.last(), Some(&(last, signal(rows - 1))));
        // Each bucket of 500 points: its true largest and smallest are among the kept.
        let stride = rows / PLOT_BUCKETS;
        for b in 0..PLOT_BUCKETS {
            let ks = b * stride..(b + 1) * stride;
            let (lo, hi) = ks
                .clone()
                .map(signal)
                .fold((f64::MAX, f64::MIN), |(a, c), v| (a.min(v), c.max(v)));
            let kept: Vec<f64> = points
                .iter()
                .filter(|p| ks.contains(&(p.0 as u64)))
                .map(|p| p.1)
                .collect();
            assert!(kept.contains(&lo) && kept.contains(&hi), "bucket {b}");
        }
        // The lone spike and the growth of the amplitude survive thinning.
        assert!(points.contains(&(123_457.0, signal(123_457))));
        let top = points[points.len() - 600..]
            .iter()
            .map(|p| p.1)
            .fold(0.0, f64::max);
        let truth = (rows - 100_000..rows).map(signal).fold(0.0, f64::max);
        assert_eq!(top, truth, "amplitude at the end");
        assert!(top > 1.9, "{top}");
    }

    #[test]
    fn val_envelope_of_a_short_run_keeps_every_point() {
        let mut e = Envelope::new(PLOT_BUCKETS);
        for k in 0..PLOT_BUCKETS {
            e.push(k as f64, signal(k));
        }
        let points = e.finish();
        assert_eq!(points.len(), PLOT_BUCKETS as usize);
        assert!(points.iter().all(|&(t, v)| v == signal(t as u64)));
    }

    #[test]
    fn regress_thinner_memory_is_buckets_times_curves_drawn_not_coordinates() {
        // 500 coordinates, 20000 rows: only the curves asked for are kept (α, 4 q_k, ω,
        // the drifts), each at most 3 points a bucket, whatever n.
        let n = 500;
        let rows = 20_000_u64;
        let shown = drawn_coordinates(n, |k| k as f64);
        assert_eq!(shown, [496, 497, 498, 499]);
        let quantities = Quantity::of_figure(&shown);
        assert_eq!(quantities.len(), 1 + 4 + 3 + 2);
        let mut thinner = Thinner::new(rows, &quantities);
        let mut row = Row {
            t_s: 0.0,
            alpha_deg: 0.0,
            h_mag: 1.0,
            h_n: crate::jet::Vec3::zeros(),
            omega: crate::jet::Vec3::zeros(),
            eps: [1.0, 0.0, 0.0, 0.0],
            q: vec![0.0; n],
            q_dot: vec![0.0; n],
            energy_balance_j: None,
            energy_j: None,
        };
        for k in 0..rows {
            row.t_s = k as f64;
            row.alpha_deg = signal(k);
            row.q[499] = 3.0 * signal(k);
            thinner.push(&row);
        }
        let thinned = thinner.finish(vec![0.0; n]);
        assert_eq!(thinned.curves.len(), quantities.len());
        let kept: usize = thinned.curves.iter().map(|(_, p)| p.len()).sum();
        assert!(
            kept <= quantities.len() * (3 * PLOT_BUCKETS as usize + 1),
            "{kept}"
        );
        let q = thinned.points(Quantity::Q(499));
        let peak = (0..rows).map(|k| 3.0 * signal(k)).fold(f64::MIN, f64::max);
        assert!(q.iter().any(|p| p.1 == peak), "the peak of q499 is kept");
        assert!(thinned.points(Quantity::Q(0)).is_empty(), "q0 is not drawn");
    }
}
