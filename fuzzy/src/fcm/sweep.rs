//! The per-iteration sweep: distances to the centres, new memberships, the objective terms
//! and the centres of the new memberships, all in one pass over the data.
//!
//! The samples are cut into segments of SEG samples. Every segment's sums are kept apart and
//! the segments are added in order afterwards, so the result is the same bit for bit however
//! many threads share the segments, and however the threads are scheduled.

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, RwLock};

/// Squared distances are floored here so a sample sitting on a centre gets u = 1 (to rounding) for that
/// centre (1 / 1e-300 swamps every other term; equal shares if it sits on several) instead
/// of 0/0.
pub(super) const MIN_D2: f64 = 1e-300;

/// Samples per block: the block's distances and memberships stay in L1 while its columns of
/// the data are read once for distances and once for the next centres.
pub(super) const BLOCK: usize = 128;

/// Samples per register-blocked distance chunk of the portable kernel (BLOCK is a multiple of it).
const DCH: usize = 16;

/// Samples per segment, the unit of the fixed-order reduction and of the split between
/// threads. Small enough to balance two threads on a few thousand samples, large enough
/// that reducing the segments costs next to nothing.
pub(super) const SEG: usize = 4 * BLOCK;

/// Below this much work (samples x clusters x (features + 2)) per thread an extra thread
/// costs more in start-up and hand-over than it saves.
const MIN_WORK_PER_THREAD: usize = 1 << 16;

/// Environment variable capping the automatic thread count (FWMAV_FCM_THREADS=1 forces the
/// single-threaded sweep, e.g. for benchmarks against single-threaded code).
pub(super) const THREADS_ENV: &str = "FWMAV_FCM_THREADS";

/// The two exponent-dependent pieces of an iteration, monomorphised so m = 2 needs no `powf`.
pub(super) trait Fuzzifier: Sync {
    /// m = 2, for which the vector kernel exists.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // read by the x86-64 kernels only
    const SQUARE: bool;
    /// u^m
    fn weight(&self, u: f64) -> f64;
    /// Memberships of `len` samples from their squared distances (both cluster-major with
    /// stride BLOCK); `s` is per-sample scratch.
    fn memberships(&self, d2: &[f64], u: &mut [f64], c: usize, len: usize, s: &mut [f64]);
}

pub(super) struct SquareFuzzifier;

impl Fuzzifier for SquareFuzzifier {
    const SQUARE: bool = true;

    #[inline(always)]
    fn weight(&self, u: f64) -> f64 {
        u * u
    }

    #[inline(always)]
    fn memberships(&self, d2: &[f64], u: &mut [f64], c: usize, len: usize, s: &mut [f64]) {
        let tot = &mut s[..len];
        tot.fill(0.0);
        for i in 0..c {
            let di = &d2[i * BLOCK..i * BLOCK + len];
            let ui = &mut u[i * BLOCK..i * BLOCK + len];
            for ((tv, uv), &dv) in tot.iter_mut().zip(ui.iter_mut()).zip(di) {
                let inv = 1.0 / dv;
                *uv = inv;
                *tv += inv;
            }
        }
        scale_by_inverse(u, c, len, tot);
    }
}

pub(super) struct PowFuzzifier {
    m: f64,
    /// -1/(m-1): exponent applied to squared distances.
    q: f64,
}

impl PowFuzzifier {
    pub(super) fn new(m: f64) -> Self {
        Self {
            m,
            q: -1.0 / (m - 1.0),
        }
    }
}

impl Fuzzifier for PowFuzzifier {
    const SQUARE: bool = false;

    #[inline(always)]
    fn weight(&self, u: f64) -> f64 {
        u.powf(self.m)
    }

    #[inline(always)]
    fn memberships(&self, d2: &[f64], u: &mut [f64], c: usize, len: usize, s: &mut [f64]) {
        // Scaling by the nearest distance keeps every ratio >= 1, so ratio^q lies in (0, 1]
        // and cannot overflow for m close to 1.
        let s = &mut s[..len];
        s.copy_from_slice(&d2[..len]);
        for i in 1..c {
            for (sv, &dv) in s.iter_mut().zip(&d2[i * BLOCK..i * BLOCK + len]) {
                *sv = sv.min(dv);
            }
        }
        for i in 0..c {
            let di = &d2[i * BLOCK..i * BLOCK + len];
            let ui = &mut u[i * BLOCK..i * BLOCK + len];
            for ((uv, &dv), &mn) in ui.iter_mut().zip(di).zip(s.iter()) {
                *uv = (dv / mn).powf(self.q);
            }
        }
        s.fill(0.0);
        for i in 0..c {
            for (sv, &t) in s.iter_mut().zip(&u[i * BLOCK..i * BLOCK + len]) {
                *sv += t;
            }
        }
        scale_by_inverse(u, c, len, s);
    }
}

#[inline(always)]
fn scale_by_inverse(u: &mut [f64], c: usize, len: usize, s: &mut [f64]) {
    for sv in s.iter_mut() {
        *sv = 1.0 / *sv;
    }
    for i in 0..c {
        let ui = &mut u[i * BLOCK..i * BLOCK + len];
        for (uv, &sv) in ui.iter_mut().zip(s.iter()) {
            *uv *= sv;
        }
    }
}

/// Which compiled form of the sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kernel {
    /// Plain Rust for the baseline target (SSE2 on x86-64); always available.
    Portable,
    /// The portable code compiled for AVX2 (any m, any c).
    #[cfg(target_arch = "x86_64")]
    PortableAvx2,
    /// Hand-written AVX2/FMA for m = 2 and 2 <= c <= 4.
    #[cfg(target_arch = "x86_64")]
    SquareFma,
}

/// Vector kernels the CPU can run, probed once per workspace.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // false there, read by x86-64 code
pub(super) struct Cpu {
    pub(super) avx2: bool,
    pub(super) fma: bool,
}

impl Cpu {
    pub(super) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            Self {
                avx2: std::arch::is_x86_feature_detected!("avx2"),
                fma: std::arch::is_x86_feature_detected!("fma"),
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Self {
                avx2: false,
                fma: false,
            }
        }
    }

    /// Only the portable kernel (tests compare the vector kernels with it).
    #[cfg(test)]
    pub(super) fn portable() -> Self {
        Self {
            avx2: false,
            fma: false,
        }
    }

    fn kernel<F: Fuzzifier>(&self, c: usize) -> Kernel {
        #[cfg(target_arch = "x86_64")]
        {
            if F::SQUARE && self.avx2 && self.fma && (2..=4).contains(&c) {
                return Kernel::SquareFma;
            }
            if self.avx2 {
                return Kernel::PortableAvx2;
            }
        }
        let _ = c;
        Kernel::Portable
    }
}

/// Threads for a problem: `requested` > 0 is taken as given; 0 means automatic, at most
/// FWMAV_FCM_THREADS (if set) or the available parallelism, and only as many as the work
/// pays for. Never more than there are segments.
pub(super) fn thread_count(requested: usize, n: usize, d: usize, c: usize) -> usize {
    let segs = n.div_ceil(SEG).max(1);
    let t = if requested > 0 {
        requested
    } else {
        let cap = std::env::var(THREADS_ENV)
            .ok()
            .and_then(|s| s.trim().parse::<usize>().ok())
            .filter(|&t| t > 0)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()));
        let work = n.saturating_mul(c).saturating_mul(d + 2);
        cap.min(work / MIN_WORK_PER_THREAD)
    };
    t.clamp(1, segs)
}

/// Buffers for one clustering problem, reused across restarts so the iterations never
/// allocate (each run allocates only its threads' small scratch).
/// Everything is feature- or cluster-major (nalgebra's column-major N x d / N x c), so the
/// inner loops run over contiguous samples.
pub(super) struct Workspace<'a> {
    pub(super) x: &'a [f64],
    pub(super) n: usize,
    pub(super) d: usize,
    pub(super) c: usize,
    pub(super) u: Vec<f64>,
    pub(super) w: Vec<f64>,
    pub(super) v: Vec<f64>,
    pub(super) v_next: Vec<f64>,
    /// Per-segment sums of the last sweep, `seg_stride(c, d)` values per segment.
    partials: Vec<f64>,
    den: Vec<f64>,
    cpu: Cpu,
    threads: usize,
}

pub(super) struct PassStats {
    pub(super) j_old: f64,
    pub(super) j_new: f64,
    pub(super) delta2: f64,
}

/// Layout of a segment's sums: c x d centre numerators, c denominators, J(U_old), J(U_new), |dU|^2.
fn seg_stride(c: usize, d: usize) -> usize {
    c * d + c + 3
}

impl<'a> Workspace<'a> {
    pub(super) fn new(
        x: &'a [f64],
        n: usize,
        d: usize,
        c: usize,
        threads: usize,
        cpu: Cpu,
    ) -> Self {
        let nseg = n.div_ceil(SEG);
        Self {
            x,
            n,
            d,
            c,
            u: vec![0.0; c * n],
            w: vec![0.0; c * n],
            v: vec![0.0; c * d],
            v_next: vec![0.0; c * d],
            partials: vec![0.0; nseg * seg_stride(c, d)],
            den: vec![0.0; c],
            cpu,
            threads: threads.clamp(1, nseg.max(1)),
        }
    }

    /// w = u^m and the centres of the current U into `v`.
    pub(super) fn centres_from_u<F: Fuzzifier>(&mut self, f: &F) {
        let (n, d, c) = (self.n, self.d, self.c);
        for (wv, &uv) in self.w.iter_mut().zip(&self.u) {
            *wv = f.weight(uv);
        }
        for i in 0..c {
            let wi = &self.w[i * n..(i + 1) * n];
            let den = sum(wi);
            for j in 0..d {
                self.v[i * d + j] = dot(wi, &self.x[j * n..(j + 1) * n]) / den;
            }
        }
    }

    /// Repeated sweeps. Each one takes the centres in `v` to new memberships (and w = U^m),
    /// J of the old and new memberships, |dU|^2 and the centres of the new memberships; then
    /// `v` and `v_next` are swapped (so `v` holds the new centres, `v_next` the ones U was
    /// computed from) and `step` decides whether to go on.
    pub(super) fn sweeps<F: Fuzzifier>(&mut self, f: &F, mut step: impl FnMut(&PassStats) -> bool) {
        let (n, d, c) = (self.n, self.d, self.c);
        let stride = seg_stride(c, d);
        let ctx = Ctx {
            x: self.x,
            n,
            d,
            c,
            kernel: self.cpu.kernel::<F>(c),
        };
        let Workspace {
            u,
            w,
            v,
            v_next,
            partials,
            den,
            threads,
            ..
        } = self;
        let threads = *threads;

        if threads == 1 {
            let mut parts = split_parts(u, w, partials, n, c, d, 1);
            let part = &mut parts[0];
            let mut scratch = Scratch::new(c, d);
            loop {
                part.sweep(&ctx, f, v, &mut scratch);
                let mut r = Reduce::new(stride, c, d, v_next, den);
                r.add(part.out);
                let st = r.finish();
                std::mem::swap(v, v_next);
                if !step(&st) {
                    return;
                }
            }
        }

        // Segments are handed out one at a time, so a thread that the OS deschedules (on a
        // machine shared with other work) delays the sweep by at most one segment: the others
        // take over the rest. Which thread sweeps a segment does not change its sums.
        let nseg = n.div_ceil(SEG);
        let segs: Vec<Mutex<Part<'_>>> = split_parts(u, w, partials, n, c, d, nseg)
            .into_iter()
            .map(Mutex::new)
            .collect();
        let shared_v = RwLock::new((0u64, v.clone()));
        let sync = Handover::default();
        std::thread::scope(|s| {
            // However the main thread leaves the loop, the workers must not wait on.
            let _release = ReleaseOnDrop(&sync);
            for _ in 1..threads {
                let (ctx, sync, shared_v, segs) = (&ctx, &sync, &shared_v, &segs);
                s.spawn(move || {
                    let _exit = ExitOnDrop(&sync.exited);
                    let mut scratch = Scratch::new(c, d);
                    let mut vloc = vec![0.0; c * d];
                    let mut last: u64 = 0;
                    loop {
                        wait_until(|| {
                            sync.stop.load(Ordering::Acquire)
                                || sync.claims.load(Ordering::Acquire) >> ROUND_SHIFT > last
                        });
                        if sync.stop.load(Ordering::Acquire) {
                            return;
                        }
                        // The centres come with the round they belong to; claims for any
                        // other round fail.
                        let round = {
                            let g = shared_v.read().expect("centres lock");
                            vloc.copy_from_slice(&g.1);
                            g.0
                        };
                        while let Some(k) = sync.claim(round, nseg) {
                            segs[k].lock().expect("segment lock").sweep(
                                ctx,
                                f,
                                &vloc,
                                &mut scratch,
                            );
                            sync.completed.fetch_add(1, Ordering::Release);
                        }
                        last = round;
                    }
                });
            }
            let mut scratch = Scratch::new(c, d);
            let mut round: u64 = 0;
            loop {
                round += 1;
                {
                    let mut g = shared_v.write().expect("centres lock");
                    g.0 = round;
                    g.1.copy_from_slice(v);
                }
                sync.claims.store(round << ROUND_SHIFT, Ordering::Release);
                while let Some(k) = sync.claim(round, nseg) {
                    segs[k]
                        .lock()
                        .expect("segment lock")
                        .sweep(&ctx, f, v, &mut scratch);
                    sync.completed.fetch_add(1, Ordering::Release);
                }
                wait_until(|| {
                    let ready = sync.completed.load(Ordering::Acquire) >= round as usize * nseg;
                    assert!(
                        ready || !sync.exited.load(Ordering::Acquire),
                        "FCM worker thread stopped"
                    );
                    ready
                });
                let mut r = Reduce::new(stride, c, d, v_next, den);
                for seg in &segs {
                    r.add(seg.lock().expect("segment lock").out);
                }
                let st = r.finish();
                std::mem::swap(v, v_next);
                if !step(&st) {
                    return;
                }
            }
        });
    }
}

/// Claims are (round << ROUND_SHIFT) | next segment.
const ROUND_SHIFT: u32 = 32;

/// Hand-over between the main thread and the workers, one round per sweep.
#[derive(Default)]
struct Handover {
    /// Round and next unclaimed segment; the main thread opens round r by storing r << ROUND_SHIFT.
    claims: AtomicU64,
    /// Segments swept, over all rounds.
    completed: AtomicUsize,
    stop: AtomicBool,
    exited: AtomicBool,
}

impl Handover {
    /// The next segment of `round`, if that round is still open and has one left.
    fn claim(&self, round: u64, nseg: usize) -> Option<usize> {
        let mut cur = self.claims.load(Ordering::Acquire);
        loop {
            let k = (cur & ((1 << ROUND_SHIFT) - 1)) as usize;
            if cur >> ROUND_SHIFT != round || k >= nseg {
                return None;
            }
            match self.claims.compare_exchange_weak(
                cur,
                cur + 1,
                Ordering::AcqRel,
                Ordering::Acquire,
            ) {
                Ok(_) => return Some(k),
                Err(now) => cur = now,
            }
        }
    }
}

struct ReleaseOnDrop<'a>(&'a Handover);

impl Drop for ReleaseOnDrop<'_> {
    fn drop(&mut self) {
        self.0.stop.store(true, Ordering::Release);
    }
}

struct ExitOnDrop<'a>(&'a AtomicBool);

impl Drop for ExitOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// Spins briefly (a sweep hand-over takes microseconds), then yields so a waiting thread does
/// not hold a core that another process on a shared machine wants.
fn wait_until(mut ready: impl FnMut() -> bool) {
    let mut spins = 0u32;
    while !ready() {
        if spins < 1 << 12 {
            spins += 1;
            std::hint::spin_loop();
        } else {
            std::thread::yield_now();
        }
    }
}

/// Adds the segments' sums, in segment order, into the centres and the pass statistics.
struct Reduce<'r> {
    stride: usize,
    cd: usize,
    v_next: &'r mut [f64],
    den: &'r mut [f64],
    st: [f64; 3],
}

impl<'r> Reduce<'r> {
    fn new(stride: usize, c: usize, d: usize, v_next: &'r mut [f64], den: &'r mut [f64]) -> Self {
        v_next.fill(0.0);
        den.fill(0.0);
        Self {
            stride,
            cd: c * d,
            v_next,
            den,
            st: [0.0; 3],
        }
    }

    fn add(&mut self, out: &[f64]) {
        for seg in out.chunks_exact(self.stride) {
            let (sv, rest) = seg.split_at(self.cd);
            let (sd, ss) = rest.split_at(self.den.len());
            for (a, &b) in self.v_next.iter_mut().zip(sv) {
                *a += b;
            }
            for (a, &b) in self.den.iter_mut().zip(sd) {
                *a += b;
            }
            for (a, &b) in self.st.iter_mut().zip(ss) {
                *a += b;
            }
        }
    }

    fn finish(self) -> PassStats {
        let d = self.cd / self.den.len();
        for (vi, &dn) in self.v_next.chunks_exact_mut(d).zip(self.den.iter()) {
            for vv in vi {
                *vv /= dn;
            }
        }
        PassStats {
            j_old: self.st[0],
            j_new: self.st[1],
            delta2: self.st[2],
        }
    }
}

/// What every part of a sweep reads.
pub(super) struct Ctx<'a> {
    pub(super) x: &'a [f64],
    pub(super) n: usize,
    pub(super) d: usize,
    pub(super) c: usize,
    pub(super) kernel: Kernel,
}

/// A run of whole segments: samples k0..k1, their memberships and weights (one slice per
/// cluster) and their sums.
pub(super) struct Part<'a> {
    pub(super) k0: usize,
    pub(super) k1: usize,
    pub(super) u: Vec<&'a mut [f64]>,
    pub(super) w: Vec<&'a mut [f64]>,
    pub(super) out: &'a mut [f64],
}

/// Per-thread buffers of the kernels.
pub(super) struct Scratch {
    blk_d2: Vec<f64>,
    blk_u: Vec<f64>,
    blk_s: Vec<f64>,
    /// Running vector sums of the centre numerators (c x d lanes of 4) of the SquareFma kernel.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    pub(super) acc4: Vec<[f64; 4]>,
}

impl Scratch {
    fn new(c: usize, d: usize) -> Self {
        Self {
            blk_d2: vec![0.0; c * BLOCK],
            blk_u: vec![0.0; c * BLOCK],
            blk_s: vec![0.0; BLOCK],
            acc4: vec![[0.0; 4]; c * d],
        }
    }
}

/// Cuts the samples into `parts` runs of whole segments, as even as the segments allow.
fn split_parts<'a>(
    u: &'a mut [f64],
    w: &'a mut [f64],
    partials: &'a mut [f64],
    n: usize,
    c: usize,
    d: usize,
    parts: usize,
) -> Vec<Part<'a>> {
    let nseg = n.div_ceil(SEG);
    let stride = seg_stride(c, d);
    let mut ucols: Vec<&'a mut [f64]> = u.chunks_exact_mut(n).collect();
    let mut wcols: Vec<&'a mut [f64]> = w.chunks_exact_mut(n).collect();
    let mut outs = partials;
    let nparts = parts;
    let mut parts = Vec::with_capacity(nparts);
    let mut seg = 0;
    for t in 0..nparts {
        let seg_end = nseg * (t + 1) / nparts;
        let (k0, k1) = (seg * SEG, (seg_end * SEG).min(n));
        let mut pu = Vec::with_capacity(c);
        let mut pw = Vec::with_capacity(c);
        for (uc, wc) in ucols.iter_mut().zip(wcols.iter_mut()) {
            let (a, b) = std::mem::take(uc).split_at_mut(k1 - k0);
            pu.push(a);
            *uc = b;
            let (a, b) = std::mem::take(wc).split_at_mut(k1 - k0);
            pw.push(a);
            *wc = b;
        }
        let (o, rest) = outs.split_at_mut((seg_end - seg) * stride);
        outs = rest;
        parts.push(Part {
            k0,
            k1,
            u: pu,
            w: pw,
            out: o,
        });
        seg = seg_end;
    }
    parts
}

impl Part<'_> {
    fn sweep<F: Fuzzifier>(&mut self, ctx: &Ctx<'_>, f: &F, v: &[f64], sc: &mut Scratch) {
        match ctx.kernel {
            Kernel::Portable => self.sweep_portable(ctx, f, v, sc),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: this kernel is only chosen when the CPU has AVX2.
            Kernel::PortableAvx2 => unsafe { self.sweep_portable_avx2(ctx, f, v, sc) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: this kernel is only chosen when the CPU has AVX2 and FMA, and for c in 2..=4.
            Kernel::SquareFma => unsafe {
                match ctx.c {
                    2 => super::fma::sweep::<2>(ctx, v, self, &mut sc.acc4),
                    3 => super::fma::sweep::<3>(ctx, v, self, &mut sc.acc4),
                    4 => super::fma::sweep::<4>(ctx, v, self, &mut sc.acc4),
                    _ => unreachable!("SquareFma is chosen for 2 <= c <= 4 only"),
                }
            },
        }
    }

    /// The portable code compiled for 4-wide vectors; the default x86-64 target only has SSE2's
    /// 2 lanes.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn sweep_portable_avx2<F: Fuzzifier>(
        &mut self,
        ctx: &Ctx<'_>,
        f: &F,
        v: &[f64],
        sc: &mut Scratch,
    ) {
        self.sweep_portable(ctx, f, v, sc)
    }

    #[inline(always)]
    fn sweep_portable<F: Fuzzifier>(&mut self, ctx: &Ctx<'_>, f: &F, v: &[f64], sc: &mut Scratch) {
        let (n, d, c) = (ctx.n, ctx.d, ctx.c);
        let x = ctx.x;
        let stride = seg_stride(c, d);
        let base = self.k0;
        let mut s0 = self.k0;
        for seg in self.out.chunks_exact_mut(stride) {
            let s1 = (s0 + SEG).min(self.k1);
            seg.fill(0.0);
            let (vn, rest) = seg.split_at_mut(c * d);
            let (den, st) = rest.split_at_mut(c);
            let mut k0 = s0;
            while k0 < s1 {
                let k1 = (k0 + BLOCK).min(s1);
                let len = k1 - k0;
                for i in 0..c {
                    let di = &mut sc.blk_d2[i * BLOCK..i * BLOCK + len];
                    let vi = &v[i * d..(i + 1) * d];
                    // DCH samples at a time with the sums kept in registers across features; DCH
                    // independent accumulators hide the latency of the adds.
                    let full = len - len % DCH;
                    for (ch, dch) in di[..full].chunks_exact_mut(DCH).enumerate() {
                        let kk = k0 + ch * DCH;
                        let mut acc = [0.0; DCH];
                        for (j, &vij) in vi.iter().enumerate() {
                            let xj: &[f64; DCH] = x[j * n + kk..j * n + kk + DCH]
                                .try_into()
                                .expect("chunk of DCH");
                            for l in 0..DCH {
                                let t = xj[l] - vij;
                                acc[l] += t * t;
                            }
                        }
                        for l in 0..DCH {
                            dch[l] = acc[l].max(MIN_D2);
                        }
                    }
                    for (off, dv) in di.iter_mut().enumerate().skip(full) {
                        let k = k0 + off;
                        let s: f64 = vi
                            .iter()
                            .enumerate()
                            .map(|(j, &vij)| {
                                let t = x[j * n + k] - vij;
                                t * t
                            })
                            .sum();
                        *dv = s.max(MIN_D2);
                    }
                }
                f.memberships(&sc.blk_d2, &mut sc.blk_u, c, len, &mut sc.blk_s);
                let (l0, l1) = (k0 - base, k1 - base);
                for i in 0..c {
                    let un = &sc.blk_u[i * BLOCK..i * BLOCK + len];
                    let dd = &sc.blk_d2[i * BLOCK..i * BLOCK + len];
                    let uo = &mut self.u[i][l0..l1];
                    let wo = &mut self.w[i][l0..l1];
                    let mut acc_du = [0.0; 8];
                    let mut acc_jo = [0.0; 8];
                    let mut acc_j = [0.0; 8];
                    let mut acc_w = [0.0; 8];
                    let mut cu = un.chunks_exact(8);
                    let mut cd = dd.chunks_exact(8);
                    let mut co = uo.chunks_exact_mut(8);
                    let mut cw = wo.chunks_exact_mut(8);
                    for (((xu, xd), xo), xw) in (&mut cu).zip(&mut cd).zip(&mut co).zip(&mut cw) {
                        for l in 0..8 {
                            let a = xu[l];
                            let du = a - xo[l];
                            acc_du[l] += du * du;
                            xo[l] = a;
                            acc_jo[l] += xw[l] * xd[l];
                            let wv = f.weight(a);
                            xw[l] = wv;
                            acc_j[l] += wv * xd[l];
                            acc_w[l] += wv;
                        }
                    }
                    let (mut s_du, mut s_jo, mut s_j, mut s_w) = (
                        acc_du.iter().sum::<f64>(),
                        acc_jo.iter().sum::<f64>(),
                        acc_j.iter().sum::<f64>(),
                        acc_w.iter().sum::<f64>(),
                    );
                    for (((&a, &dv), o), wr) in cu
                        .remainder()
                        .iter()
                        .zip(cd.remainder())
                        .zip(co.into_remainder())
                        .zip(cw.into_remainder())
                    {
                        let du = a - *o;
                        s_du += du * du;
                        *o = a;
                        s_jo += *wr * dv;
                        let wv = f.weight(a);
                        *wr = wv;
                        s_j += wv * dv;
                        s_w += wv;
                    }
                    st[0] += s_jo;
                    st[1] += s_j;
                    st[2] += s_du;
                    den[i] += s_w;
                    let wo = &self.w[i][l0..l1];
                    for j in 0..d {
                        vn[i * d + j] += dot(wo, &x[j * n + k0..j * n + k1]);
                    }
                }
                k0 = k1;
            }
            s0 = s1;
        }
    }
}

#[inline(always)]
pub(super) fn sum(a: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let mut ch = a.chunks_exact(8);
    for blk in &mut ch {
        for l in 0..8 {
            acc[l] += blk[l];
        }
    }
    let mut s: f64 = acc.iter().sum();
    for &r in ch.remainder() {
        s += r;
    }
    s
}

/// Dot product with sixteen independent accumulators: without them the compiler must keep
/// the sequential order and cannot vectorise the reduction, and with fewer the adds wait on
/// each other's latency.
#[inline(always)]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 16];
    let mut ca = a.chunks_exact(16);
    let mut cb = b.chunks_exact(16);
    for (xa, xb) in (&mut ca).zip(&mut cb) {
        for l in 0..16 {
            acc[l] += xa[l] * xb[l];
        }
    }
    let mut s: f64 = acc.iter().sum();
    for (&ra, &rb) in ca.remainder().iter().zip(cb.remainder()) {
        s += ra * rb;
    }
    s
}
