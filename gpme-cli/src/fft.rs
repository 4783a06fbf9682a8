//! The radix-2 FFT behind the spectra of the vibration analysis.

/// A radix-2 FFT of one power-of-two size, with its twiddle factors `e^(-2 pi i k / n)`
/// computed once: a short-time spectrum runs hundreds of transforms of one size, and calling
/// `sin_cos` inside the butterflies was a third of a whole study's instructions.
#[derive(Debug)]
pub struct Fft {
    n: usize,
    /// The twiddles of each stage in the order its butterflies read them, the stage of
    /// butterflies `2 h` wide at `h - 1..2 h - 1`: the inner loop reads them in sequence, as it
    /// reads the data (strided reads kept it from being unrolled; 2.5x the instructions).
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl Fft {
    /// The plan for transforms of `n` points (`n` a power of two).
    pub fn new(n: usize) -> Fft {
        let ang = -2.0 * std::f64::consts::PI / n as f64;
        let whole: Vec<(f64, f64)> = (0..n / 2).map(|k| (ang * k as f64).sin_cos()).collect();
        let (mut cos, mut sin) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let mut half = 1;
        while half < n {
            for k in 0..half {
                let (s, c) = whole[k * (n / (2 * half))];
                cos.push(c);
                sin.push(s);
            }
            half *= 2;
        }
        Fft { n, cos, sin }
    }

    /// The number of points.
    pub fn size(&self) -> usize {
        self.n
    }

    /// The transform of the real `x` zero-padded to [`Fft::size`], into `(re, im)`. When `x`
    /// fills at most `1 / 2^k` of the transform (the short-time spectrum pads its windows
    /// 8-fold), every block
    /// of `2^k` after the bit reversal holds one sample and zeros, and the first `k` stages
    /// would only copy it across the block: they are not run (the result is the same, up to the
    /// sign of zeros).
    pub(crate) fn run_padded(&self, x: &[f64], re: &mut [f64], im: &mut [f64]) {
        let n = self.size();
        assert!(re.len() == n && im.len() == n && x.len() <= n, "{} samples into a transform of {n}", x.len());
        let used = x.len().next_power_of_two();
        let (block, bits) = (n / used, used.trailing_zeros());
        for (i, (re, im)) in re.chunks_exact_mut(block).zip(im.chunks_exact_mut(block)).enumerate() {
            let from = if bits == 0 { 0 } else { i.reverse_bits() >> (usize::BITS - bits) };
            re.fill(x.get(from).copied().unwrap_or(0.0));
            im.fill(0.0);
        }
        self.butterflies(re, im, 2 * block);
    }

    /// The radix-2 stages from butterflies `first` wide (on bit-reversed input).
    fn butterflies(&self, re: &mut [f64], im: &mut [f64], first: usize) {
        let mut len = first;
        while len <= self.n {
            let half = len / 2;
            let (wr, wi) = (&self.cos[half - 1..len - 1], &self.sin[half - 1..len - 1]);
            for (re, im) in re.chunks_exact_mut(len).zip(im.chunks_exact_mut(len)) {
                let (ar, br) = re.split_at_mut(half);
                let (ai, bi) = im.split_at_mut(half);
                butterfly_block([ar, ai, br, bi], [wr, wi]);
            }
            len <<= 1;
        }
    }
}

/// One block of butterflies: `(a, b) <- (a + w b, a - w b)`. A function of its own so that the
/// four halves are distinct arguments: the compiler then knows they do not overlap and runs
/// the loop two butterflies at a time without checking at run time.
#[inline(never)]
fn butterfly_block([ar, ai, br, bi]: [&mut [f64]; 4], [wr, wi]: [&[f64]; 2]) {
    let pairs = ar.iter_mut().zip(ai.iter_mut()).zip(br.iter_mut()).zip(bi.iter_mut());
    for ((((ar, ai), br), bi), (&c, &s)) in pairs.zip(wr.iter().zip(wi)) {
        let (xr, xi) = (*br * c - *bi * s, *br * s + *bi * c);
        *br = *ar - xr;
        *bi = *ai - xi;
        *ar += xr;
        *ai += xi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skipping_the_copying_stages_changes_nothing() {
        for (len, n) in [(1000, 8192), (5, 64), (33, 64), (1, 8), (0, 4), (1, 1), (2, 2), (1, 2)] {
            let x: Vec<f64> = (0..len).map(|i| 1.0 + (0.37 * i as f64).sin() + 0.1 * (i % 7) as f64).collect();
            let mut padded = x.clone();
            padded.resize(n, 0.0);
            let fft = Fft::new(n);
            let (mut re, mut im) = (vec![f64::NAN; n], vec![f64::NAN; n]);
            fft.run_padded(&padded, &mut re, &mut im);
            let (mut pr, mut pi) = (vec![f64::NAN; n], vec![f64::NAN; n]);
            fft.run_padded(&x, &mut pr, &mut pi);
            for k in 0..n {
                assert!(
                    re[k] == pr[k] && im[k] == pi[k],
                    "{len} in {n}, bin {k}: {} {} vs {} {}",
                    re[k],
                    im[k],
                    pr[k],
                    pi[k]
                );
            }
        }
    }

    #[test]
    fn the_fft_is_the_discrete_fourier_transform() {
        for (len, n) in [(64, 64), (20, 64), (3, 32), (1, 8), (1, 1), (2, 2)] {
            let x: Vec<f64> = (0..len).map(|i| 1.0 + (0.37 * i as f64).sin() + 0.1 * (i % 7) as f64).collect();
            let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
            Fft::new(n).run_padded(&x, &mut re, &mut im);
            for k in 0..n {
                let (mut dr, mut di) = (0.0, 0.0);
                for (i, v) in x.iter().enumerate() {
                    let a = -2.0 * std::f64::consts::PI * (k * i) as f64 / n as f64;
                    dr += v * a.cos();
                    di += v * a.sin();
                }
                assert!(
                    (re[k] - dr).abs() < 1e-12 && (im[k] - di).abs() < 1e-12,
                    "{len} in {n}, bin {k}: {} {} vs {dr} {di}",
                    re[k],
                    im[k]
                );
            }
        }
    }
}
