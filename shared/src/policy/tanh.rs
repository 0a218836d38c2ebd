//! The policy net's tanh, without libm's general-purpose path.
//!
//! libm's `tanh` (glibc `__tanh` → `__expm1_fma`) was 19 % of the cycles
//! of the single-thread loop (issue 9): it is accurate to < 1 ulp, with
//! branches for every range and a careful expm1. The net needs neither.
//!
//! **Provenance.** A transcription of SLEEF's `Sleef_tanhd1_u35`
//! (SIMD Library for Evaluating Elementary Functions, Naoki Shibata, Boost
//! Software License 1.0) as ported to Rust by the `sleef` crate 0.3.3
//! (`src/f64/u35.rs`: `tanh` and `expm1k`, MIT OR Apache-2.0; that crate
//! needs nightly `portable_simd`, so it cannot be a dependency here):
//! tanh |x| = d / (d + 2) with d = expm1(2|x|), expm1 by a Cody–Waite
//! reduction s = 2|x| − q·ln 2 (ln 2 split in two parts) and SLEEF's
//! degree-12 minimax polynomial, then 2^q by building the exponent bits.
//! Kept as SLEEF wrote it except: plain `a * b + c` where SLEEF uses
//! `mul_add` when FMA is enabled (so the result does not depend on the
//! target's features), and `copysign` for `mulsign` (equal: y ≥ 0).
//!
//! **Error.** SLEEF states 3.5 ulp against the exact value. Measured here
//! against libm's `f64::tanh` (itself within 1 ulp): at most
//! [`MAX_ULP_ERROR`] = 4 ulp, a relative error below 9e-16, on a sweep of
//! 4·10⁷ points over [−20, 20] (the tests run 2·10⁶ of them, plus proptest
//! over every f64 bit pattern, over [−20, 20] and near 0). ±0, ±∞, NaN,
//! subnormals and |x| > 18.72 (±1) are exact.

// The constants are SLEEF's digits verbatim, so they can be checked against
// the source; f64 keeps the nearest value.
#![allow(clippy::excessive_precision)]

/// Largest error measured against `f64::tanh`, in units in the last place
/// (the tests check it).
pub const MAX_ULP_ERROR: u64 = 4;

/// 1 / ln 2 (SLEEF's `R_LN2`).
const R_LN2: f64 = std::f64::consts::LOG2_E;
/// ln 2, upper part (SLEEF's `L2U`): few enough bits that q·L2_U is exact.
const L2_U: f64 = 0.693_147_180_559_662_956_511_601_805_686_950_683_593_75;
/// ln 2 − L2_U (SLEEF's `L2L`).
const L2_L: f64 = 0.282_352_905_630_315_771_225_884_481_750_134_360_255_254_120_68e-12;
/// Above this |x|, tanh x rounds to ±1.
const SATURATION: f64 = 18.714_973_875;

/// tanh x, within [`MAX_ULP_ERROR`] ulp of `f64::tanh`.
///
/// ```
/// use swarm_ppl_shared::policy::tanh::tanh;
/// assert_eq!(tanh(0.0), 0.0);
/// assert_eq!(tanh(40.0), 1.0);
/// assert!((tanh(0.5) - 0.5f64.tanh()).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    let d = expm1k(2.0 * a);
    let mut y = d / (d + 2.0);
    y = if a > SATURATION || y.is_nan() { 1.0 } else { y };
    y = y.copysign(x);
    if x.is_nan() {
        f64::NAN
    } else {
        y
    }
}

/// e^d − 1 for 0 ≤ d ≤ 2·[`SATURATION`] (larger d is masked by the caller).
#[inline(always)]
fn expm1k(d: f64) -> f64 {
    let q = rintk(d * R_LN2);
    let s = q * -L2_U + d;
    let s = q * -L2_L + s;
    let s2 = s * s;
    let s4 = s2 * s2;
    let s8 = s4 * s4;
    let u = poly10(
        s,
        s2,
        s4,
        s8,
        [
            2.088_606_211_072_836_875_363_41e-9,
            2.511_129_308_928_765_186_106_61e-8,
            2.755_739_112_349_004_718_933_38e-7,
            2.755_723_629_119_288_276_294_23e-6,
            2.480_158_715_923_547_299_879_1e-5,
            0.000_198_412_698_960_509_205_564_975,
            0.001_388_888_888_897_744_922_079_62,
            0.008_333_333_333_316_527_216_649_84,
            0.041_666_666_666_666_504_759_142_2,
            0.166_666_666_666_666_851_703_837,
        ],
    );
    let u = s2 * 0.5 + s2 * s * u + s;
    let q = q as i32;
    if q != 0 {
        ldexp2k(u + 1.0, q) - 1.0
    } else {
        u
    }
}

/// SLEEF's `rintk`: round half away from zero.
#[inline(always)]
fn rintk(x: f64) -> f64 {
    (if x < 0.0 { x - 0.5 } else { x + 0.5 }) as i64 as f64
}

/// 2^q for −1022 ≤ q ≤ 1023, from its exponent bits.
#[inline(always)]
fn pow2i(q: i32) -> f64 {
    f64::from_bits(((q + 0x3ff) as u64) << 52)
}

/// d · 2^e, in two halves so that e may reach twice pow2i's range.
#[inline(always)]
fn ldexp2k(d: f64, e: i32) -> f64 {
    d * pow2i(e >> 1) * pow2i(e - (e >> 1))
}

/// SLEEF's `poly10` (Estrin's scheme), c[0] the highest degree.
#[inline(always)]
fn poly10(x: f64, x2: f64, x4: f64, x8: f64, c: [f64; 10]) -> f64 {
    let p2 = |c1: f64, c0: f64| x * c1 + c0;
    let p4 = |c3, c2, c1, c0| x2 * p2(c3, c2) + p2(c1, c0);
    let p8 = x4 * p4(c[2], c[3], c[4], c[5]) + p4(c[6], c[7], c[8], c[9]);
    x8 * p2(c[0], c[1]) + p8
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Distance in ulps between two finite f64 of the same sign (or zeros).
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 {
                i64::MIN - bits
            } else {
                bits
            }
        };
        key(a).abs_diff(key(b))
    }

    fn check(x: f64) -> Result<(), TestCaseError> {
        let (got, want) = (tanh(x), x.tanh());
        prop_assert!(
            ulps(got, want) <= MAX_ULP_ERROR,
            "tanh({x:e}) = {got:e}, libm {want:e}: {} ulp",
            ulps(got, want)
        );
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        #[test]
        fn within_the_stated_ulps_over_every_f64(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            prop_assume!(!x.is_nan());
            check(x)?;
        }

        #[test]
        fn within_the_stated_ulps_where_the_net_lives(x in -20.0f64..20.0) {
            check(x)?;
        }

        #[test]
        fn within_the_stated_ulps_near_zero(x in -1e-3f64..1e-3) {
            check(x)?;
        }
    }

    #[test]
    fn a_dense_sweep_stays_within_the_bound() {
        let mut worst = 0;
        let n = 2_000_000;
        for i in 0..=n {
            let x = -20.0 + 40.0 * i as f64 / n as f64;
            worst = worst.max(ulps(tanh(x), x.tanh()));
        }
        eprintln!("tanh: worst {worst} ulp against f64::tanh on [-20, 20]");
        assert!(worst <= MAX_ULP_ERROR, "worst {worst} ulp");
    }

    #[test]
    fn edge_cases_are_exact() {
        assert_eq!(tanh(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(tanh(f64::INFINITY), 1.0);
        assert_eq!(tanh(f64::NEG_INFINITY), -1.0);
        assert!(tanh(f64::NAN).is_nan());
        for x in [18.72, 19.0, 50.0, 710.0, 1e300, f64::MAX] {
            assert_eq!(tanh(x), 1.0, "tanh({x})");
            assert_eq!(tanh(-x), -1.0, "tanh(-{x})");
        }
        for x in [f64::MIN_POSITIVE, 5e-324, 1e-300, 1e-17] {
            assert_eq!(tanh(x), x, "tanh({x:e})");
            assert_eq!(tanh(-x), -x);
        }
        // Around the reduction's switch points (q = 0 → 1) and saturation.
        for x in [
            0.17328679513998632,
            0.1732867951399863,
            0.5,
            0.54930614433405489,
            18.7149,
        ] {
            check(x).unwrap();
        }
    }
}
