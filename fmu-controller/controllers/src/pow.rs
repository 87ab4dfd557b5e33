//! Two powers of one base with the bits of `libm::pow`, the base's logarithm computed once.
//!
//! `libm::pow` (libm 0.2, FreeBSD's `e_pow.c`) computes `log2(x)` as two pieces `t1 + t2`
//! that depend on `x` only, then `2^(y log2 x)` from them and `y`. The surfaces take
//! `|e|^D` and `|e|^I` of the same `|e|`; [`pow_pair`] runs the same operations in the same
//! order as two `libm::pow` calls, the `x`-only part once, so it returns the same bits (tests:
//! `pow_pair_equals_libm_pow`). Bases and exponents off the common path (x <= 0, 1, not
//! finite; y = 0, +-1, 2, 0.5, not finite, |y| > 2^31) go to `libm::pow` itself.

// The constants as e_pow.c (and libm) print them.
#![allow(clippy::excessive_precision, clippy::approx_constant)]

const BP: [f64; 2] = [1.0, 1.5];
const DP_H: [f64; 2] = [0.0, 5.84962487220764160156e-01]; /* 0x3fe2b803_40000000 */
const DP_L: [f64; 2] = [0.0, 1.35003920212974897128e-08]; /* 0x3E4CFDEB, 0x43CFD006 */
const TWO53: f64 = 9007199254740992.0; /* 0x43400000_00000000 */
const HUGE: f64 = 1.0e300;
const TINY: f64 = 1.0e-300;
const L1: f64 = 5.99999999999994648725e-01; /* 0x3fe33333_33333303 */
const L2: f64 = 4.28571428578550184252e-01; /* 0x3fdb6db6_db6fabff */
const L3: f64 = 3.33333329818377432918e-01; /* 0x3fd55555_518f264d */
const L4: f64 = 2.72728123808534006489e-01; /* 0x3fd17460_a91d4101 */
const L5: f64 = 2.30660745775561754067e-01; /* 0x3fcd864a_93c9db65 */
const L6: f64 = 2.06975017800338417784e-01; /* 0x3fca7e28_4a454eef */
const P1: f64 = 1.66666666666666019037e-01; /* 0x3fc55555_5555553e */
const P2: f64 = -2.77777777770155933842e-03; /* 0xbf66c16c_16bebd93 */
const P3: f64 = 6.61375632143793436117e-05; /* 0x3f11566a_af25de2c */
const P4: f64 = -1.65339022054652515390e-06; /* 0xbebbbd41_c5d26bf1 */
const P5: f64 = 4.13813679705723846039e-08; /* 0x3e663769_72bea4d0 */
const LG2: f64 = 6.93147180559945286227e-01; /* 0x3fe62e42_fefa39ef */
const LG2_H: f64 = 6.93147182464599609375e-01; /* 0x3fe62e43_00000000 */
const LG2_L: f64 = -1.90465429995776804525e-09; /* 0xbe205c61_0ca86c39 */
const OVT: f64 = 8.0085662595372944372e-017; /* -(1024-log2(ovfl+.5ulp)) */
const CP: f64 = 9.61796693925975554329e-01; /* 0x3feec709_dc3a03fd =2/(3ln2) */
const CP_H: f64 = 9.61796700954437255859e-01; /* 0x3feec709_e0000000 =(float)cp */
const CP_L: f64 = -7.02846165095275826516e-09; /* 0xbe3e2fe0_145b01f5 =tail of cp_h*/

#[inline(always)]
fn high_word(x: f64) -> u32 {
    (x.to_bits() >> 32) as u32
}

#[inline(always)]
fn with_high_word(f: f64, hi: u32) -> f64 {
    f64::from_bits((f.to_bits() & 0x00000000_ffffffff) | ((hi as u64) << 32))
}

#[inline(always)]
fn with_low_word(f: f64, lo: u32) -> f64 {
    f64::from_bits((f.to_bits() & 0xffffffff_00000000) | lo as u64)
}

/// Whether `libm::pow(x, y)` takes the common path for this `x`: finite, > 0, not 1.
#[inline(always)]
fn common_base(x: f64) -> bool {
    x > 0.0 && x < f64::INFINITY && x != 1.0
}

/// Whether `libm::pow(x, y)` takes the common path for this `y` (given a common base): not
/// 0, +-1, 2 or 0.5 (their shortcuts), finite, `|y| <= 2^31` (no huge-exponent branch).
#[inline(always)]
fn common_exponent(y: f64) -> bool {
    let iy = high_word(y) & 0x7fffffff;
    y != 0.0 && y.abs() != 1.0 && y != 2.0 && y != 0.5 && iy <= 0x41e00000
}

/// `log2(x) = t1 + t2` as `libm::pow` computes it for a common base (its "else" branch).
#[inline(always)]
fn log2_pieces(x: f64) -> (f64, f64) {
    let mut ax = x;
    let mut ix = high_word(x) as i32;
    let mut n: i32 = 0;
    if ix < 0x00100000 {
        // subnormal
        ax *= TWO53;
        n -= 53;
        ix = high_word(ax) as i32;
    }
    n += (ix >> 20) - 0x3ff;
    let j = ix & 0x000fffff;
    let k: usize;
    ix = j | 0x3ff00000;
    if j <= 0x3988E {
        k = 0;
    } else if j < 0xBB67A {
        k = 1;
    } else {
        k = 0;
        n += 1;
        ix -= 0x00100000;
    }
    ax = with_high_word(ax, ix as u32);
    let u = ax - BP[k];
    let v = 1.0 / (ax + BP[k]);
    let ss = u * v;
    let s_h = with_low_word(ss, 0);
    let t_h = with_high_word(0.0, ((ix as u32 >> 1) | 0x20000000) + 0x00080000 + ((k as u32) << 18));
    let t_l = ax - (t_h - BP[k]);
    let s_l = v * ((u - s_h * t_h) - s_h * t_l);
    let s2 = ss * ss;
    let mut r = s2 * s2 * (L1 + s2 * (L2 + s2 * (L3 + s2 * (L4 + s2 * (L5 + s2 * L6)))));
    r += s_l * (s_h + ss);
    let s2 = s_h * s_h;
    let t_h = with_low_word(3.0 + s2 + r, 0);
    let t_l = r - ((t_h - 3.0) - s2);
    let u = s_h * t_h;
    let v = s_l * t_h + t_l * ss;
    let p_h = with_low_word(u + v, 0);
    let p_l = v - (p_h - u);
    let z_h = CP_H * p_h;
    let z_l = CP_L * p_h + p_l * CP + DP_L[k];
    let t = n as f64;
    let t1 = with_low_word(((z_h + z_l) + DP_H[k]) + t, 0);
    let t2 = z_l - (((t1 - t) - DP_H[k]) - z_h);
    (t1, t2)
}

/// `2^(y (t1 + t2))` as `libm::pow` computes it (positive base: sign factor 1).
#[inline(always)]
fn exp2_of_product(y: f64, t1: f64, t2: f64) -> f64 {
    let y1 = with_low_word(y, 0);
    let p_l = (y - y1) * t1 + y * t2;
    let mut p_h = y1 * t1;
    let z = p_l + p_h;
    let mut j = (z.to_bits() >> 32) as i32;
    let i = z.to_bits() as i32;
    if j >= 0x40900000 {
        if (j - 0x40900000) | i != 0 || p_l + OVT > z - p_h {
            return HUGE * HUGE;
        }
    } else if (j & 0x7fffffff) >= 0x4090cc00
        && ((((j as u32).wrapping_sub(0xc090cc00)) | (i as u32)) != 0 || p_l <= z - p_h)
    {
        return TINY * TINY;
    }
    let i = j & 0x7fffffff;
    let mut k = (i >> 20) - 0x3ff;
    let mut n: i32 = 0;
    if i > 0x3fe00000 {
        n = j + (0x00100000 >> (k + 1));
        k = ((n & 0x7fffffff) >> 20) - 0x3ff;
        let t = with_high_word(0.0, (n & !(0x000fffff >> k)) as u32);
        n = ((n & 0x000fffff) | 0x00100000) >> (20 - k);
        if j < 0 {
            n = -n;
        }
        p_h -= t;
    }
    let t = with_low_word(p_l + p_h, 0);
    let u = t * LG2_H;
    let v = (p_l - (t - p_h)) * LG2 + t * LG2_L;
    let mut z = u + v;
    let w = v - (z - u);
    let t = z * z;
    let t1 = z - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
    let r = (z * t1) / (t1 - 2.0) - (w + z * w);
    z = 1.0 - (r - z);
    j = high_word(z) as i32;
    j += n << 20;
    if (j >> 20) <= 0 { libm::scalbn(z, n) } else { with_high_word(z, j as u32) }
}

/// `(libm::pow(x, a), libm::pow(x, b))`, bit for bit, with one logarithm of `x`.
#[inline]
pub fn pow_pair(x: f64, a: f64, b: f64) -> (f64, f64) {
    if common_base(x) && common_exponent(a) && common_exponent(b) {
        let (t1, t2) = log2_pieces(x);
        (exp2_of_product(a, t1, t2), exp2_of_product(b, t1, t2))
    } else {
        (libm::pow(x, a), libm::pow(x, b))
    }
}

#[cfg(test)]
mod tests {
    use super::pow_pair;

    /// xorshift64*: a fixed, dependency-free sequence.
    fn next(state: &mut u64) -> u64 {
        *state ^= *state >> 12;
        *state ^= *state << 25;
        *state ^= *state >> 27;
        state.wrapping_mul(0x2545F4914F6CDD1D)
    }

    fn check(x: f64, a: f64, b: f64) {
        let (pa, pb) = pow_pair(x, a, b);
        let (ea, eb) = (libm::pow(x, a), libm::pow(x, b));
        assert!(
            pa.to_bits() == ea.to_bits() && pb.to_bits() == eb.to_bits(),
            "pow_pair({x:e}, {a}, {b}) = ({pa:e}, {pb:e}), libm::pow gives ({ea:e}, {eb:e})"
        );
    }

    /// Bit for bit equal to two `libm::pow` calls: the surfaces' exponents and random ones,
    /// over random bit patterns of x (every exponent range, subnormals, specials) and over
    /// log-uniform x in the errors' range.
    #[test]
    fn pow_pair_equals_libm_pow() {
        let mut state = 0x9E3779B97F4A7C15u64;
        let exponents = [1.5, 0.7, -0.3, 0.5, 1.0, 2.0, 0.0, -1.0, 3.0, 1e10, 3e9, f64::INFINITY, f64::NAN];
        let specials = [0.0, -0.0, 1.0, -1.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, f64::MIN_POSITIVE, 5e-324];
        for x in specials {
            for a in exponents {
                for b in exponents {
                    check(x, a, b);
                }
            }
        }
        for _ in 0..300_000 {
            let x = f64::from_bits(next(&mut state));
            let y = f64::from_bits(next(&mut state));
            check(x, 1.5, 0.7);
            check(x, y, 0.7);
            check(x.abs(), 1.5, y);
            let log_uniform = libm::exp2(-40.0 + 44.0 * (next(&mut state) >> 11) as f64 / (1u64 << 53) as f64);
            let y = -4.0 + 8.0 * (next(&mut state) >> 11) as f64 / (1u64 << 53) as f64;
            check(log_uniform, 1.5, 0.7);
            check(log_uniform, y, 1.5);
            check(log_uniform, 1.5 + 1000.0 * y, -1.5 * y);
        }
    }
}
