//! The progress bar of `gpme simulate`'s cases, and the recorder that moves it.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use gpme::runtime::{Model, Recorder, Sample};

/// The progress of a study's cases, which run at the same time: one bar for all of them, at
/// the time the slowest has reached, drawn by whichever case records when a redraw is due.
pub(super) struct Bar {
    /// Each case's time reached, as `f64` bits.
    reached: Vec<AtomicU64>,
    t_end: f64,
    start: Instant,
    enabled: bool,
    /// Whether the bar is on screen, and when it was last drawn (s since `start`).
    drawn: Mutex<(bool, f64)>,
}

impl Bar {
    pub(super) fn new(cases: usize, t_end: f64, enabled: bool) -> Bar {
        let reached = (0..cases).map(|_| AtomicU64::new(0f64.to_bits())).collect();
        Bar { reached, t_end, start: Instant::now(), enabled, drawn: Mutex::new((false, 0.0)) }
    }

    pub(super) fn reach(&self, case: usize, t: f64) {
        if !self.enabled {
            return;
        }
        self.reached[case].store(t.to_bits(), Ordering::Relaxed);
        let Ok(mut drawn) = self.drawn.try_lock() else { return };
        let el = self.start.elapsed().as_secs_f64();
        let t = self.reached.iter().map(|r| f64::from_bits(r.load(Ordering::Relaxed))).fold(f64::INFINITY, f64::min);
        // Only once the study has taken 0.25 s and is expected to take over a second in all.
        let expected = if t > 0.0 { el * self.t_end / t } else { 0.0 };
        if el > 0.25 && expected > 1.0 && el - drawn.1 > 0.1 {
            let frac = (t / self.t_end).clamp(0.0, 1.0);
            let filled = (frac * 30.0) as usize;
            eprint!("\r  [{}{}] {:5.1}%  t = {:.3} s", "#".repeat(filled), " ".repeat(30 - filled), frac * 100.0, t);
            *drawn = (true, el);
        }
    }

    /// A case that stopped early no longer holds the bar back.
    pub(super) fn finish(&self, case: usize) {
        self.reached[case].store(self.t_end.to_bits(), Ordering::Relaxed);
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        if self.drawn.get_mut().is_ok_and(|d| d.0) {
            eprint!("\r{}\r", " ".repeat(60));
        }
    }
}

/// Passes every sample on, and tells the bar how far case `case` has come.
pub(super) struct Progress<'a, R: ?Sized> {
    pub inner: &'a mut R,
    pub bar: &'a Bar,
    pub case: usize,
}

impl<const N: usize, const M: usize, R: Recorder<N, M> + ?Sized> Recorder<N, M> for Progress<'_, R> {
    fn record(&mut self, model: &dyn Model<N, M>, s: &Sample<N, M>) {
        self.inner.record(model, s);
        self.bar.reach(self.case, s.t);
    }

    fn reserve(&mut self, model: &dyn Model<N, M>, samples: usize) {
        self.inner.reserve(model, samples);
    }

    fn wants_samples(&self) -> bool {
        self.inner.wants_samples()
    }
}

#[cfg(test)]
mod tests {
    use super::{Bar, Progress};
    use gpme::runtime::{Model, Recorder, Sample};

    /// What the inner recorder was told (its reservations), and whether it wants samples.
    struct Told(Vec<usize>, bool);

    impl Recorder<4, 2> for Told {
        fn record(&mut self, _: &dyn Model<4, 2>, _: &Sample<4, 2>) {}
        fn reserve(&mut self, _: &dyn Model<4, 2>, samples: usize) {
            self.0.push(samples);
        }
        fn wants_samples(&self) -> bool {
            self.1
        }
    }

    /// What the run asks of the recorder reaches the one inside: the reservation, exactly (a
    /// wrapper that kept the default would leave the samples to grow by doubling), and whether it
    /// reads samples.
    #[test]
    fn progress_passes_the_reservation_and_the_wish_for_samples_on() {
        let model = gpme_models::paper_4link::Model::default();
        let bar = Bar::new(1, 1.0, false);
        for wants in [true, false] {
            let mut told = Told(Vec::new(), wants);
            let mut progress = Progress { inner: &mut told, bar: &bar, case: 0 };
            assert_eq!(progress.wants_samples(), wants);
            progress.reserve(&model, 1001);
            assert_eq!(told.0, vec![1001]);
        }
    }
}
