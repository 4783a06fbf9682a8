//! The radix-2 FFT behind the spectra of the vibration analysis.

/// A radix-2 FFT of one power-of-two size, with its twiddle factors `e^(-2 pi i k / n)`
/// computed once: a short-time spectrum runs hundreds of transforms of one size, and calling
/// `sin_cos` inside the butterflies was a third of a whole study's instructions.
#[derive(Debug)]
pub struct Fft {
    twiddles: Vec<(f64, f64)>,
}

impl Fft {
    /// The plan for transforms of `n` points (`n` a power of two).
    pub fn new(n: usize) -> Fft {
        let ang = -2.0 * std::f64::consts::PI / n as f64;
        Fft { twiddles: (0..n / 2).map(|k| (ang * k as f64).sin_cos()).collect() }
    }

    /// The number of points.
    pub fn size(&self) -> usize {
        2 * self.twiddles.len()
    }

    /// In place on `(re, im)`, each [`Fft::size`] long.
    pub(crate) fn run(&self, re: &mut [f64], im: &mut [f64]) {
        let n = self.size();
        debug_assert!(re.len() == n && im.len() == n);
        let mut j = 0;
        for i in 1..n {
            let mut bit = n >> 1;
            while j & bit != 0 {
                j ^= bit;
                bit >>= 1;
            }
            j |= bit;
            if i < j {
                re.swap(i, j);
                im.swap(i, j);
            }
        }
        let mut len = 2;
        while len <= n {
            let stride = n / len;
            for start in (0..n).step_by(len) {
                for k in 0..len / 2 {
                    let (s, c) = self.twiddles[k * stride];
                    let (a, b) = (start + k, start + k + len / 2);
                    let (xr, xi) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                    re[b] = re[a] - xr;
                    im[b] = im[a] - xi;
                    re[a] += xr;
                    im[a] += xi;
                }
            }
            len <<= 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fft_is_the_discrete_fourier_transform() {
        let n = 64;
        let x: Vec<f64> = (0..n).map(|i| (0.37 * i as f64).sin() + 0.1 * (i % 7) as f64).collect();
        let (mut re, mut im) = (x.clone(), vec![0.0; n]);
        Fft::new(n).run(&mut re, &mut im);
        for k in 0..n {
            let (mut dr, mut di) = (0.0, 0.0);
            for (i, v) in x.iter().enumerate() {
                let a = -2.0 * std::f64::consts::PI * (k * i) as f64 / n as f64;
                dr += v * a.cos();
                di += v * a.sin();
            }
            assert!(
                (re[k] - dr).abs() < 1e-12 && (im[k] - di).abs() < 1e-12,
                "bin {k}: {} {} vs {dr} {di}",
                re[k],
                im[k]
            );
        }
    }
}
