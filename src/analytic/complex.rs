//! Minimal complex arithmetic on the crate's float type, for the analytic closed forms
//! (`scheme`, `joint`).

use crate::real::Real;

/// A complex number `(re, im)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cx<T> {
    pub re: T,
    pub im: T,
}

impl<T: Real> Cx<T> {
    pub(crate) fn new(re: T, im: T) -> Self {
        Self { re, im }
    }
    pub(crate) fn zero() -> Self {
        Self::new(T::zero(), T::zero())
    }
    pub(crate) fn real(re: T) -> Self {
        Self::new(re, T::zero())
    }
    /// `e^{iθ}`.
    pub(crate) fn cis(theta: T) -> Self {
        let (s, c) = theta.sin_cos();
        Self::new(c, s)
    }
    /// `e^{2πi·x}` with `x` reduced to `[−½, ½]` first.
    pub(crate) fn turn(x: T) -> Self {
        Self::cis((x - x.round()) * T::two_pi())
    }
    pub(crate) fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
    pub(crate) fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
    pub(crate) fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
    pub(crate) fn scale(self, k: T) -> Self {
        Self::new(self.re * k, self.im * k)
    }
    pub(crate) fn conj(self) -> Self {
        Self::new(self.re, -self.im)
    }
    pub(crate) fn norm2(self) -> T {
        self.re * self.re + self.im * self.im
    }
    pub(crate) fn abs(self) -> T {
        self.re.hypot(self.im)
    }
    /// `self / (iλ)`.
    pub(crate) fn div_i(self, lambda: T) -> Self {
        Self::new(self.im / lambda, -self.re / lambda)
    }
}
