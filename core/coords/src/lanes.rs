//! Two f64 lanes for the MVC kernel: `core::arch::wasm32` simd128 when the wasm build enables it
//! (`-C target-feature=+simd128`), SSE2 on x86_64 (always present), plain arrays elsewhere.
//! Only the handful of operations the MVC and Green kernels need.

#![allow(clippy::excessive_precision)]

use std::ops::{Add, Div, Mul, Sub};

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod imp {
    use core::arch::wasm32::*;
    #[derive(Clone, Copy)]
    pub struct V(pub v128);
    pub type M = v128;
    impl V {
        #[inline(always)]
        pub fn splat(x: f64) -> V {
            V(f64x2_splat(x))
        }
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> V {
            V(f64x2(a, b))
        }
        #[inline(always)]
        pub fn to_array(self) -> [f64; 2] {
            [f64x2_extract_lane::<0>(self.0), f64x2_extract_lane::<1>(self.0)]
        }
        #[inline(always)]
        pub fn add(self, o: V) -> V {
            V(f64x2_add(self.0, o.0))
        }
        #[inline(always)]
        pub fn sub(self, o: V) -> V {
            V(f64x2_sub(self.0, o.0))
        }
        #[inline(always)]
        pub fn mul(self, o: V) -> V {
            V(f64x2_mul(self.0, o.0))
        }
        #[inline(always)]
        pub fn div(self, o: V) -> V {
            V(f64x2_div(self.0, o.0))
        }
        #[inline(always)]
        pub fn sqrt(self) -> V {
            V(f64x2_sqrt(self.0))
        }
        #[inline(always)]
        pub fn abs(self) -> V {
            V(f64x2_abs(self.0))
        }
        #[inline(always)]
        pub fn gt(self, o: V) -> M {
            f64x2_gt(self.0, o.0)
        }
        #[inline(always)]
        pub fn ge(self, o: V) -> M {
            f64x2_ge(self.0, o.0)
        }
        #[inline(always)]
        pub fn lt(self, o: V) -> M {
            f64x2_lt(self.0, o.0)
        }
        /// (m, e) with self = m·2^e, m ∈ [0.5, 1), for positive normal finite lanes (frexp).
        #[inline(always)]
        pub fn frexp(self) -> (V, V) {
            let bits = self.0;
            let mant = v128_or(v128_and(bits, i64x2_splat(0x000F_FFFF_FFFF_FFFF)), i64x2_splat(0x3FE0_0000_0000_0000));
            let ex = v128_or(u64x2_shr(bits, 52), i64x2_splat(0x4330_0000_0000_0000));
            (V(mant), V(f64x2_sub(ex, f64x2_splat(4503599627370496.0 + 1022.0))))
        }
        /// Lane-wise min / max for non-NaN lanes (pmin / pmax: one instruction).
        #[inline(always)]
        pub fn min(self, o: V) -> V {
            V(f64x2_pmin(self.0, o.0))
        }
        #[inline(always)]
        pub fn max(self, o: V) -> V {
            V(f64x2_pmax(self.0, o.0))
        }
        /// self where m, else 0.
        #[inline(always)]
        pub fn and_mask(self, m: M) -> V {
            V(v128_and(self.0, m))
        }
        /// m ? a : b per lane.
        #[inline(always)]
        pub fn select(m: M, a: V, b: V) -> V {
            V(v128_bitselect(a.0, b.0, m))
        }
    }
}

#[cfg(all(target_arch = "x86_64", not(all(target_arch = "wasm32", target_feature = "simd128"))))]
mod imp {
    use core::arch::x86_64::*;
    #[derive(Clone, Copy)]
    pub struct V(pub __m128d);
    pub type M = __m128d;
    // SAFETY (all functions): SSE2 is part of the x86_64 baseline, so these intrinsics are always available.
    impl V {
        #[inline(always)]
        pub fn splat(x: f64) -> V {
            unsafe { V(_mm_set1_pd(x)) }
        }
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> V {
            unsafe { V(_mm_set_pd(b, a)) }
        }
        #[inline(always)]
        pub fn to_array(self) -> [f64; 2] {
            let mut o = [0.0; 2];
            unsafe { _mm_storeu_pd(o.as_mut_ptr(), self.0) };
            o
        }
        #[inline(always)]
        pub fn add(self, o: V) -> V {
            unsafe { V(_mm_add_pd(self.0, o.0)) }
        }
        #[inline(always)]
        pub fn sub(self, o: V) -> V {
            unsafe { V(_mm_sub_pd(self.0, o.0)) }
        }
        #[inline(always)]
        pub fn mul(self, o: V) -> V {
            unsafe { V(_mm_mul_pd(self.0, o.0)) }
        }
        #[inline(always)]
        pub fn div(self, o: V) -> V {
            unsafe { V(_mm_div_pd(self.0, o.0)) }
        }
        #[inline(always)]
        pub fn sqrt(self) -> V {
            unsafe { V(_mm_sqrt_pd(self.0)) }
        }
        #[inline(always)]
        pub fn abs(self) -> V {
            unsafe { V(_mm_andnot_pd(_mm_set1_pd(-0.0), self.0)) }
        }
        #[inline(always)]
        pub fn gt(self, o: V) -> M {
            unsafe { _mm_cmpgt_pd(self.0, o.0) }
        }
        #[inline(always)]
        pub fn ge(self, o: V) -> M {
            unsafe { _mm_cmpge_pd(self.0, o.0) }
        }
        #[inline(always)]
        pub fn lt(self, o: V) -> M {
            unsafe { _mm_cmplt_pd(self.0, o.0) }
        }
        /// (m, e) with self = m·2^e, m ∈ [0.5, 1), for positive normal finite lanes (frexp).
        #[inline(always)]
        pub fn frexp(self) -> (V, V) {
            unsafe {
                let bits = _mm_castpd_si128(self.0);
                let mant = _mm_or_si128(
                    _mm_and_si128(bits, _mm_set1_epi64x(0x000F_FFFF_FFFF_FFFF)),
                    _mm_set1_epi64x(0x3FE0_0000_0000_0000),
                );
                // The biased exponent (< 2^11) in the low mantissa bits of 2^52, minus 2^52 + 1022.
                let ex = _mm_or_si128(_mm_srli_epi64(bits, 52), _mm_set1_epi64x(0x4330_0000_0000_0000));
                (V(_mm_castsi128_pd(mant)), V(_mm_sub_pd(_mm_castsi128_pd(ex), _mm_set1_pd(4503599627370496.0 + 1022.0))))
            }
        }
        /// Lane-wise min / max for non-NaN lanes.
        #[inline(always)]
        pub fn min(self, o: V) -> V {
            unsafe { V(_mm_min_pd(self.0, o.0)) }
        }
        #[inline(always)]
        pub fn max(self, o: V) -> V {
            unsafe { V(_mm_max_pd(self.0, o.0)) }
        }
        /// self where m, else 0.
        #[inline(always)]
        pub fn and_mask(self, m: M) -> V {
            unsafe { V(_mm_and_pd(self.0, m)) }
        }
        #[inline(always)]
        pub fn select(m: M, a: V, b: V) -> V {
            unsafe { V(_mm_or_pd(_mm_and_pd(m, a.0), _mm_andnot_pd(m, b.0))) }
        }
    }
}

#[cfg(not(any(target_arch = "x86_64", all(target_arch = "wasm32", target_feature = "simd128"))))]
mod imp {
    #[derive(Clone, Copy)]
    pub struct V(pub [f64; 2]);
    pub type M = [bool; 2];
    impl V {
        #[inline(always)]
        pub fn splat(x: f64) -> V {
            V([x, x])
        }
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> V {
            V([a, b])
        }
        #[inline(always)]
        pub fn to_array(self) -> [f64; 2] {
            self.0
        }
        #[inline(always)]
        pub fn add(self, o: V) -> V {
            V([self.0[0] + o.0[0], self.0[1] + o.0[1]])
        }
        #[inline(always)]
        pub fn sub(self, o: V) -> V {
            V([self.0[0] - o.0[0], self.0[1] - o.0[1]])
        }
        #[inline(always)]
        pub fn mul(self, o: V) -> V {
            V([self.0[0] * o.0[0], self.0[1] * o.0[1]])
        }
        #[inline(always)]
        pub fn div(self, o: V) -> V {
            V([self.0[0] / o.0[0], self.0[1] / o.0[1]])
        }
        #[inline(always)]
        pub fn sqrt(self) -> V {
            V([self.0[0].sqrt(), self.0[1].sqrt()])
        }
        #[inline(always)]
        pub fn abs(self) -> V {
            V([self.0[0].abs(), self.0[1].abs()])
        }
        #[inline(always)]
        pub fn gt(self, o: V) -> M {
            [self.0[0] > o.0[0], self.0[1] > o.0[1]]
        }
        #[inline(always)]
        pub fn ge(self, o: V) -> M {
            [self.0[0] >= o.0[0], self.0[1] >= o.0[1]]
        }
        #[inline(always)]
        pub fn lt(self, o: V) -> M {
            [self.0[0] < o.0[0], self.0[1] < o.0[1]]
        }
        /// (m, e) with self = m·2^e, m ∈ [0.5, 1), for positive normal finite lanes (frexp).
        #[inline(always)]
        pub fn frexp(self) -> (V, V) {
            let f = |x: f64| {
                let b = x.to_bits();
                (f64::from_bits((b & 0x000F_FFFF_FFFF_FFFF) | 0x3FE0_0000_0000_0000), ((b >> 52) as f64) - 1022.0)
            };
            let (a, b) = (f(self.0[0]), f(self.0[1]));
            (V([a.0, b.0]), V([a.1, b.1]))
        }
        /// Lane-wise min / max for non-NaN lanes.
        #[inline(always)]
        pub fn min(self, o: V) -> V {
            V([self.0[0].min(o.0[0]), self.0[1].min(o.0[1])])
        }
        #[inline(always)]
        pub fn max(self, o: V) -> V {
            V([self.0[0].max(o.0[0]), self.0[1].max(o.0[1])])
        }
        /// self where m, else 0.
        #[inline(always)]
        pub fn and_mask(self, m: M) -> V {
            V([if m[0] { self.0[0] } else { 0.0 }, if m[1] { self.0[1] } else { 0.0 }])
        }
        #[inline(always)]
        pub fn select(m: M, a: V, b: V) -> V {
            V([if m[0] { a.0[0] } else { b.0[0] }, if m[1] { a.0[1] } else { b.0[1] }])
        }
    }
}

pub use imp::V;

impl Add for V {
    type Output = V;
    #[inline(always)]
    fn add(self, o: V) -> V {
        V::add(self, o)
    }
}
impl Sub for V {
    type Output = V;
    #[inline(always)]
    fn sub(self, o: V) -> V {
        V::sub(self, o)
    }
}
impl Mul for V {
    type Output = V;
    #[inline(always)]
    fn mul(self, o: V) -> V {
        V::mul(self, o)
    }
}
impl Div for V {
    type Output = V;
    #[inline(always)]
    fn div(self, o: V) -> V {
        V::div(self, o)
    }
}

/// atan2(y, x) for y ≥ 0 on two lanes (Cephes atan after reducing to |z| ≤ 0.66). In a hot loop
/// use [`atan2_pos_k`] with constants built once by [`AtanK::new`].
#[inline(always)]
pub fn atan2_pos(y: V, x: V) -> V {
    atan2_pos_k(y, x, &AtanK::consts())
}

/// Natural logarithm of positive, finite, normal lanes (Cephes `log`: x = m·2^e, m ∈ [√½, √2),
/// log(1+z) = z − z²/2 + z³ P(z)/Q(z)), ≤ ~1 ulp. Other inputs give unspecified finite values.
#[inline(always)]
pub fn ln(x: V) -> V {
    const SQRTH: f64 = std::f64::consts::FRAC_1_SQRT_2;
    let (m, e) = x.frexp();
    let small = m.lt(V::splat(SQRTH));
    let one = V::splat(1.0);
    let z = V::select(small, (m + m) - one, m - one);
    let e = V::select(small, e - one, e);
    let zz = z * z;
    let p = ((((V::splat(1.01875663804580931796e-4) * z + V::splat(4.97494994976747001425e-1)) * z
        + V::splat(4.70579119878881725854e0))
        * z
        + V::splat(1.44989225341610930846e1))
        * z
        + V::splat(1.79368678507819816313e1))
        * z
        + V::splat(7.70838733755885391666e0);
    let q = ((((z + V::splat(1.12873587189167450590e1)) * z + V::splat(4.52279145837532221105e1)) * z
        + V::splat(8.29875266912776603211e1))
        * z
        + V::splat(7.11544750618563894466e1))
        * z
        + V::splat(2.31251620126765340583e1);
    let mut y = z * (zz * p / q);
    y = y - e * V::splat(2.121944400546905827679e-4);
    y = y - V::splat(0.5) * zz;
    (z + y) + e * V::splat(0.693359375)
}

/// −x per lane.
#[inline(always)]
pub fn neg(x: V) -> V {
    V::splat(0.0) - x
}

/// The lane operations the kernels use, for [`V`] (2 lanes) and [`V4`] (4 lanes as two `V`: more
/// independent work per loop iteration).
pub trait Lanes: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> {
    /// Lane count.
    const N: usize;
    type Mask: Copy;
    fn splat(x: f64) -> Self;
    /// Every pair of lanes set to `v`.
    fn from_v(v: V) -> Self;
    /// Lanes from `x[..N]`.
    fn load(x: &[f64]) -> Self;
    fn lane(self, i: usize) -> f64;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    fn gt(self, o: Self) -> Self::Mask;
    fn lt(self, o: Self) -> Self::Mask;
    fn and_mask(self, m: Self::Mask) -> Self;
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

impl Lanes for V {
    const N: usize = 2;
    type Mask = imp::M;
    #[inline(always)]
    fn splat(x: f64) -> V {
        V::splat(x)
    }
    #[inline(always)]
    fn from_v(v: V) -> V {
        v
    }
    #[inline(always)]
    fn load(x: &[f64]) -> V {
        V::new(x[0], x[1])
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.to_array()[i]
    }
    #[inline(always)]
    fn sqrt(self) -> V {
        V::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> V {
        V::abs(self)
    }
    #[inline(always)]
    fn min(self, o: V) -> V {
        V::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: V) -> V {
        V::max(self, o)
    }
    #[inline(always)]
    fn gt(self, o: V) -> imp::M {
        V::gt(self, o)
    }
    #[inline(always)]
    fn lt(self, o: V) -> imp::M {
        V::lt(self, o)
    }
    #[inline(always)]
    fn and_mask(self, m: imp::M) -> V {
        V::and_mask(self, m)
    }
    #[inline(always)]
    fn select(m: imp::M, a: V, b: V) -> V {
        V::select(m, a, b)
    }
}

/// Twice the lanes of `A` (`Pair<V>`: four f64 lanes as two [`V`]).
#[derive(Clone, Copy)]
pub struct Pair<A>(pub A, pub A);
/// Four f64 lanes.
pub type V4 = Pair<V>;

macro_rules! pair_binop {
    ($tr:ident, $f:ident) => {
        impl<A: Lanes> $tr for Pair<A> {
            type Output = Pair<A>;
            #[inline(always)]
            fn $f(self, o: Pair<A>) -> Pair<A> {
                Pair(self.0.$f(o.0), self.1.$f(o.1))
            }
        }
    };
}
pair_binop!(Add, add);
pair_binop!(Sub, sub);
pair_binop!(Mul, mul);
pair_binop!(Div, div);

impl<A: Lanes> Lanes for Pair<A> {
    const N: usize = 2 * A::N;
    type Mask = (A::Mask, A::Mask);
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Pair(A::splat(x), A::splat(x))
    }
    #[inline(always)]
    fn from_v(v: V) -> Self {
        Pair(A::from_v(v), A::from_v(v))
    }
    #[inline(always)]
    fn load(x: &[f64]) -> Self {
        Pair(A::load(&x[..A::N]), A::load(&x[A::N..]))
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        if i < A::N { self.0.lane(i) } else { self.1.lane(i - A::N) }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Pair(self.0.sqrt(), self.1.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Pair(self.0.abs(), self.1.abs())
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Pair(self.0.min(o.0), self.1.min(o.1))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Pair(self.0.max(o.0), self.1.max(o.1))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        (self.0.gt(o.0), self.1.gt(o.1))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self::Mask {
        (self.0.lt(o.0), self.1.lt(o.1))
    }
    #[inline(always)]
    fn and_mask(self, m: Self::Mask) -> Self {
        Pair(self.0.and_mask(m.0), self.1.and_mask(m.1))
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Pair(A::select(m.0, a.0, b.0), A::select(m.1, a.1, b.1))
    }
}

/// The constants of [`atan2_pos_k`].
#[derive(Clone, Copy)]
pub struct AtanK {
    k: [V; 15],
}

impl AtanK {
    /// The constants, opaque to the optimiser: a loop that takes them by reference keeps them in
    /// registers instead of rebuilding each v128 constant per iteration, which costs wasm engines
    /// several instructions (beast MVC bind, one thread, Chromium 156: 268 → 222–236 ms).
    #[inline(always)]
    pub fn new() -> AtanK {
        std::hint::black_box(AtanK::consts())
    }

    /// The constants, foldable by the optimiser (for one-off calls).
    #[inline(always)]
    pub fn consts() -> AtanK {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        const MOREBITS: f64 = 6.123233995736765886130e-17;
        let c = [
            0.66,
            1.0,
            -8.750608600031904122785e-1,
            -1.615753718733365076637e1,
            -7.500855792314704667340e1,
            -1.228866684490136173410e2,
            -6.485021904942025371773e1,
            2.485846490142306297962e1,
            1.650270098316988542046e2,
            4.328810604912902668951e2,
            4.853903996359136964868e2,
            1.945506571482613964425e2,
            FRAC_PI_4 + 0.5 * MOREBITS,
            FRAC_PI_2 + MOREBITS,
            PI + 2.0 * MOREBITS,
        ];
        AtanK { k: c.map(V::splat) }
    }
}

/// atan2(y, x) for y ≥ 0 per lane with the constants `k`: (num, den) = (min, max) of (y, |x|),
/// z = num / den ∈ [0, 1], reduced to (z − 1) / (z + 1) above 0.66, Cephes' rational atan, then
/// back to the quadrant.
#[inline(always)]
pub fn atan2_pos_k<L: Lanes>(y: L, x: L, k: &AtanK) -> L {
    let c = |i: usize| L::from_v(k.k[i]);
    let ax = x.abs();
    let big = y.gt(ax);
    let num = y.min(ax);
    let den = y.max(ax);
    let mid = num.gt(den * c(0));
    let m = c(1).and_mask(mid);
    let z = (num - m * den) / (den + m * num);
    let zz = z * z;
    let p = (((c(2) * zz + c(3)) * zz + c(4)) * zz + c(5)) * zz + c(6);
    let q = ((((zz + c(7)) * zz + c(8)) * zz + c(9)) * zz + c(10)) * zz + c(11);
    let base = c(12).and_mask(mid);
    let mut r = base + (z + z * zz * (p / q));
    r = L::select(big, c(13) - r, r);
    L::select(x.lt(L::splat(0.0)), c(14) - r, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_matches_std_to_an_ulp() {
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        let mut worst: f64 = 0.0;
        for k in 0..200_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            // Magnitudes from 1e-300 to 1e300, and many near 1 where cancellation would show.
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            let x = if k % 2 == 0 { 10f64.powf(600.0 * u - 300.0) } else { 1.0 + (u - 0.5) * 1e-3 };
            let [a, b] = ln(V::new(x, 1.0 / x)).to_array();
            for (got, want) in [(a, x.ln()), (b, (1.0 / x).ln())] {
                let err = (got - want).abs() / want.abs().max(f64::MIN_POSITIVE);
                worst = worst.max(if want == 0.0 { got.abs() } else { err });
            }
        }
        assert!(worst < 4e-16, "worst relative error {worst:e}");
    }

    #[test]
    fn frexp_splits_mantissa_and_exponent() {
        for x in [1.0, 0.5, 0.75, 3.0, 1e-300, 1e300, 123.456] {
            let (m, e) = V::splat(x).frexp();
            let (m, e) = (m.to_array()[0], e.to_array()[0]);
            assert!((0.5..1.0).contains(&m), "{x}: mantissa {m}");
            assert_eq!(m * 2f64.powi(e as i32), x);
        }
    }

    #[test]
    fn atan2_pos_matches_std_in_every_lane() {
        // Angles over [0, π], with (y, x) on circles of several radii, the same values lane by lane
        // in V (2 lanes) and Pair<V4> (8 lanes, the pair plumbing): within 2 ulp of π of std's atan2.
        let k = AtanK::new();
        let mut worst: f64 = 0.0;
        for i in 0..=20_000 {
            let t = std::f64::consts::PI * i as f64 / 20_000.0;
            let ys: [f64; 8] = std::array::from_fn(|j| (t + j as f64 * 1e-3).min(std::f64::consts::PI).sin().max(0.0) * 10f64.powi(j as i32 - 4));
            let xs: [f64; 8] = std::array::from_fn(|j| (t + j as f64 * 1e-3).min(std::f64::consts::PI).cos() * 10f64.powi(j as i32 - 4));
            let wide = atan2_pos_k(Pair::<V4>::load(&ys), Pair::<V4>::load(&xs), &k);
            for j in 0..8 {
                let want = ys[j].atan2(xs[j]);
                let two = atan2_pos(V::splat(ys[j]), V::splat(xs[j])).to_array()[0];
                assert_eq!(wide.lane(j), two, "lane {j} of 8 differs from V at ({}, {})", ys[j], xs[j]);
                worst = worst.max((two - want).abs());
            }
        }
        assert!(worst <= 2.0 * f64::EPSILON * std::f64::consts::PI, "worst |atan2_pos - atan2| = {worst:e}");
    }
}
