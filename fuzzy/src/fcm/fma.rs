//! The sweep for m = 2 and a small, fixed number of clusters, written with AVX2/FMA
//! intrinsics.
//!
//! Compared with the portable kernel (compiled for AVX2) it loads each sample's features once
//! for all C centres, keeps the distances in registers, needs one division per sample
//! instead of C + 1, and keeps the centre sums as vectors over a whole segment.

use std::arch::x86_64::*;

use super::sweep::{Ctx, Part, BLOCK, MIN_D2, SEG};

/// Below 2^-960 (or on overflow) the product form of the memberships loses too much
/// precision; such samples (sitting on two centres at once, absurd data scales) use
/// reciprocals.
const MIN_PRODUCT_SUM: f64 = f64::from_bits((1023 - 960) << 52);

/// Features per pass of the centre accumulation: C x G vector sums plus C weights and one
/// data vector must fit the 16 registers.
const fn group(c: usize) -> usize {
    match c {
        0..=2 => 4,
        3 => 3,
        _ => 2,
    }
}

/// A segment's running vector sums (apart from the centre numerators, which live in
/// `Scratch::acc4` because C x d vectors do not fit the registers).
struct Acc<const C: usize> {
    den: [__m256d; C],
    j_old: __m256d,
    j_new: __m256d,
    delta2: __m256d,
}

/// # Safety
/// The CPU must have AVX2 and FMA, `ctx.c == C`.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn sweep<const C: usize>(
    ctx: &Ctx<'_>,
    v: &[f64],
    part: &mut Part<'_>,
    acc4: &mut [[f64; 4]],
) {
    let (n, d) = (ctx.n, ctx.d);
    let x = ctx.x;
    let len_part = part.k1 - part.k0;
    // Every pointer below stays inside these bounds.
    assert!(ctx.c == C && v.len() == C * d && x.len() == n * d && part.k1 <= n);
    assert!(part.u.len() == C && part.w.len() == C && acc4.len() == C * d);
    assert!(part.u.iter().chain(&part.w).all(|s| s.len() == len_part));
    let stride = C * d + C + 3;
    let mut up = [std::ptr::null_mut(); C];
    let mut wp = [std::ptr::null_mut(); C];
    for i in 0..C {
        up[i] = part.u[i].as_mut_ptr();
        wp[i] = part.w[i].as_mut_ptr();
    }
    let mut s0 = part.k0;
    for seg in part.out.chunks_exact_mut(stride) {
        let s1 = (s0 + SEG).min(part.k1);
        seg.fill(0.0);
        acc4.fill([0.0; 4]);
        let zero = _mm256_setzero_pd();
        let mut acc = Acc::<C> {
            den: [zero; C],
            j_old: zero,
            j_new: zero,
            delta2: zero,
        };
        let mut k0 = s0;
        while k0 < s1 {
            let len = (s1 - k0).min(BLOCK);
            let off = k0 - part.k0;
            let mut bu = up;
            let mut bw = wp;
            for i in 0..C {
                bu[i] = up[i].add(off);
                bw[i] = wp[i].add(off);
            }
            block::<C>(
                x.as_ptr().add(k0),
                n,
                d,
                v.as_ptr(),
                len,
                &bu,
                &bw,
                &mut acc,
                acc4,
                seg,
            );
            k0 += len;
        }
        for (s, a) in seg.iter_mut().zip(acc4.iter()) {
            *s += (a[0] + a[1]) + (a[2] + a[3]);
        }
        for i in 0..C {
            seg[C * d + i] += hsum(acc.den[i]);
        }
        seg[C * d + C] += hsum(acc.j_old);
        seg[C * d + C + 1] += hsum(acc.j_new);
        seg[C * d + C + 2] += hsum(acc.delta2);
        s0 = s1;
    }
}

/// One block of `len` <= BLOCK samples. `xp` points at the block's first sample of feature 0
/// (feature j is `j * n` further on), `up`/`wp` at its memberships and weights.
#[target_feature(enable = "avx2,fma")]
#[inline]
#[allow(clippy::too_many_arguments)]
unsafe fn block<const C: usize>(
    xp: *const f64,
    n: usize,
    d: usize,
    vp: *const f64,
    len: usize,
    up: &[*mut f64; C],
    wp: &[*mut f64; C],
    acc: &mut Acc<C>,
    acc4: &mut [[f64; 4]],
    seg: &mut [f64],
) {
    let len8 = len & !7;
    let mut k = 0;
    // Eight samples at a time: each feature vector is loaded once for all C centres and each
    // broadcast centre coordinate serves two vectors.
    while k < len8 {
        let mut da = [_mm256_setzero_pd(); C];
        let mut db = [_mm256_setzero_pd(); C];
        for j in 0..d {
            let p = xp.add(j * n + k);
            let xa = _mm256_loadu_pd(p);
            let xb = _mm256_loadu_pd(p.add(4));
            for i in 0..C {
                let vv = _mm256_broadcast_sd(&*vp.add(i * d + j));
                let ta = _mm256_sub_pd(xa, vv);
                da[i] = _mm256_fmadd_pd(ta, ta, da[i]);
                let tb = _mm256_sub_pd(xb, vv);
                db[i] = _mm256_fmadd_pd(tb, tb, db[i]);
            }
        }
        update4::<C>(da, up, wp, k, acc);
        update4::<C>(db, up, wp, k + 4, acc);
        k += 8;
    }
    while k < len {
        update1::<C>(xp, n, d, vp, k, up, wp, seg);
        k += 1;
    }

    let len4 = len & !3;
    let g = group(C);
    let mut j0 = 0;
    while j0 < d {
        let gl = (d - j0).min(g);
        match gl {
            4 => centres::<C, 4>(xp, n, d, j0, len4, wp, acc4),
            3 => centres::<C, 3>(xp, n, d, j0, len4, wp, acc4),
            2 => centres::<C, 2>(xp, n, d, j0, len4, wp, acc4),
            _ => centres::<C, 1>(xp, n, d, j0, len4, wp, acc4),
        }
        j0 += gl;
    }
    for k in len4..len {
        for i in 0..C {
            let wv = *wp[i].add(k);
            for j in 0..d {
                seg[i * d + j] += wv * *xp.add(j * n + k);
            }
        }
    }
}

/// New memberships of four samples from their squared distances, and their contributions
/// to the segment's sums.
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn update4<const C: usize>(
    dist: [__m256d; C],
    up: &[*mut f64; C],
    wp: &[*mut f64; C],
    k: usize,
    acc: &mut Acc<C>,
) {
    let one = _mm256_set1_pd(1.0);
    let floor = _mm256_set1_pd(MIN_D2);
    let mut dd = dist;
    for di in dd.iter_mut() {
        *di = _mm256_max_pd(*di, floor);
    }
    // u_i = (1/d_i) / sum_j (1/d_j) = q_i / sum_j q_j with q_i = prod_{j != i} d_j, built from
    // prefix and suffix products: one division per sample instead of C + 1 (the divisions
    // would otherwise bound the sweep).
    let mut q = [one; C];
    let mut run = one;
    for i in 0..C {
        q[i] = run;
        run = _mm256_mul_pd(run, dd[i]);
    }
    run = one;
    for i in (0..C).rev() {
        q[i] = _mm256_mul_pd(q[i], run);
        run = _mm256_mul_pd(run, dd[i]);
    }
    let mut s = q[0];
    for qi in &q[1..] {
        s = _mm256_add_pd(s, *qi);
    }
    let ok = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_GE_OQ>(s, _mm256_set1_pd(MIN_PRODUCT_SUM)),
        _mm256_cmp_pd::<_CMP_LE_OQ>(s, _mm256_set1_pd(f64::MAX)),
    );
    let mut un = [_mm256_setzero_pd(); C];
    if _mm256_movemask_pd(ok) == 0xF {
        let inv = _mm256_div_pd(one, s);
        for i in 0..C {
            un[i] = _mm256_mul_pd(q[i], inv);
        }
    } else {
        reciprocal_memberships::<C>(&dd, &mut un);
    }
    for i in 0..C {
        let pu = up[i].add(k);
        let du = _mm256_sub_pd(un[i], _mm256_loadu_pd(pu));
        acc.delta2 = _mm256_fmadd_pd(du, du, acc.delta2);
        _mm256_storeu_pd(pu, un[i]);
        let pw = wp[i].add(k);
        acc.j_old = _mm256_fmadd_pd(_mm256_loadu_pd(pw), dd[i], acc.j_old);
        let wn = _mm256_mul_pd(un[i], un[i]);
        acc.j_new = _mm256_fmadd_pd(wn, dd[i], acc.j_new);
        acc.den[i] = _mm256_add_pd(acc.den[i], wn);
        _mm256_storeu_pd(pw, wn);
    }
}

/// The reciprocal form of the memberships, lane by lane, for when the products are out of range.
#[cold]
#[target_feature(enable = "avx2,fma")]
unsafe fn reciprocal_memberships<const C: usize>(dd: &[__m256d; C], un: &mut [__m256d; C]) {
    let mut dl = [[0.0; 4]; C];
    for i in 0..C {
        _mm256_storeu_pd(dl[i].as_mut_ptr(), dd[i]);
    }
    let mut ul = [[0.0; 4]; C];
    for l in 0..4 {
        let mut t = 0.0;
        for i in 0..C {
            ul[i][l] = 1.0 / dl[i][l];
            t += ul[i][l];
        }
        let s = 1.0 / t;
        for u in ul.iter_mut() {
            u[l] *= s;
        }
    }
    for i in 0..C {
        un[i] = _mm256_loadu_pd(ul[i].as_ptr());
    }
}

/// One sample the vectors of eight do not cover; its sums go straight into the segment's.
#[target_feature(enable = "avx2,fma")]
#[inline]
#[allow(clippy::too_many_arguments)]
unsafe fn update1<const C: usize>(
    xp: *const f64,
    n: usize,
    d: usize,
    vp: *const f64,
    k: usize,
    up: &[*mut f64; C],
    wp: &[*mut f64; C],
    seg: &mut [f64],
) {
    let mut dd = [0.0; C];
    for (i, di) in dd.iter_mut().enumerate() {
        let mut s = 0.0;
        for j in 0..d {
            let t = *xp.add(j * n + k) - *vp.add(i * d + j);
            s = t.mul_add(t, s);
        }
        *di = s.max(MIN_D2);
    }
    let mut r = [0.0; C];
    let mut t = 0.0;
    for i in 0..C {
        r[i] = 1.0 / dd[i];
        t += r[i];
    }
    let s = 1.0 / t;
    let base = C * d;
    for i in 0..C {
        let un = r[i] * s;
        let pu = up[i].add(k);
        let du = un - *pu;
        seg[base + C + 2] += du * du;
        *pu = un;
        let pw = wp[i].add(k);
        seg[base + C] += *pw * dd[i];
        let wn = un * un;
        seg[base + C + 1] += wn * dd[i];
        seg[base + i] += wn;
        *pw = wn;
    }
}

/// Adds w_i * x_j over the block's first `len4` samples to the running sums of features
/// j0..j0+G, kept in registers for the block.
#[target_feature(enable = "avx2,fma")]
#[inline]
// The register tile a[i][g] reads plainest with both indices spelled out.
#[allow(clippy::needless_range_loop)]
unsafe fn centres<const C: usize, const G: usize>(
    xp: *const f64,
    n: usize,
    d: usize,
    j0: usize,
    len4: usize,
    wp: &[*mut f64; C],
    acc4: &mut [[f64; 4]],
) {
    let mut a = [[_mm256_setzero_pd(); G]; C];
    for i in 0..C {
        for g in 0..G {
            a[i][g] = _mm256_loadu_pd(acc4[i * d + j0 + g].as_ptr());
        }
    }
    let mut k = 0;
    while k < len4 {
        let mut wv = [_mm256_setzero_pd(); C];
        for i in 0..C {
            wv[i] = _mm256_loadu_pd(wp[i].add(k));
        }
        for g in 0..G {
            let xv = _mm256_loadu_pd(xp.add((j0 + g) * n + k));
            for i in 0..C {
                a[i][g] = _mm256_fmadd_pd(wv[i], xv, a[i][g]);
            }
        }
        k += 4;
    }
    for (i, ai) in a.iter().enumerate() {
        for (g, ag) in ai.iter().enumerate() {
            _mm256_storeu_pd(acc4[i * d + j0 + g].as_mut_ptr(), *ag);
        }
    }
}

#[target_feature(enable = "avx2,fma")]
#[inline]
fn hsum(v: __m256d) -> f64 {
    let mut a = [0.0; 4];
    // SAFETY: `a` has room for four doubles.
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
    (a[0] + a[1]) + (a[2] + a[3])
}
