//! Two f64 lanes for the MVC kernel: `core::arch::wasm32` simd128 when the wasm build enables it
//! (`-C target-feature=+simd128`), SSE2 on x86_64 (always present), plain arrays elsewhere.
//! Only the handful of operations the kernel needs.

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

/// atan2(y, x) for y ≥ 0 on two lanes (same Cephes evaluation as `mvc::atan2_pos`).
#[inline(always)]
pub fn atan2_pos(y: V, x: V) -> V {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    const MOREBITS: f64 = 6.123233995736765886130e-17;
    let ax = x.abs();
    let big = y.gt(ax);
    let num = V::select(big, ax, y);
    let den = V::select(big, y, ax);
    let mid = num.gt(den * V::splat(0.66));
    let m = V::select(mid, V::splat(1.0), V::splat(0.0));
    let z = (num - m * den) / (den + m * num);
    let zz = z * z;
    let p = (((V::splat(-8.750608600031904122785e-1) * zz + V::splat(-1.615753718733365076637e1)) * zz
        + V::splat(-7.500855792314704667340e1))
        * zz
        + V::splat(-1.228866684490136173410e2))
        * zz
        + V::splat(-6.485021904942025371773e1);
    let q = ((((zz + V::splat(2.485846490142306297962e1)) * zz + V::splat(1.650270098316988542046e2)) * zz
        + V::splat(4.328810604912902668951e2))
        * zz
        + V::splat(4.853903996359136964868e2))
        * zz
        + V::splat(1.945506571482613964425e2);
    let base = V::select(mid, V::splat(FRAC_PI_4 + 0.5 * MOREBITS), V::splat(0.0));
    let mut r = base + (z + z * zz * (p / q));
    r = V::select(big, (V::splat(FRAC_PI_2) - r) + V::splat(MOREBITS), r);
    V::select(x.lt(V::splat(0.0)), (V::splat(PI) - r) + V::splat(2.0 * MOREBITS), r)
}
