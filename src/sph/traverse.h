/*
   The pair traversal: one loop over the owned particles' Verlet lists that every pass of the
   solver plugs into (the style of Cabana's neighbour parallel_for: traversal apart from the pair
   kernel). The traversal does what every pass repeats: the kernel is chosen once per sweep
   (WithKernel), each owned particle i walks its list, and for every neighbour j inside the
   support 2 h_ij it forms
     x_ij = x_i - x_j,  r_ij = |x_ij|,  h_ij = (h_i + h_j)/2  (so that grad_i W_ij = -grad_j W_ji
                                                               when the particles' h differ),
     W(r_ij, h_ij) and F_ij = W'(r_ij, h_ij)/r_ij  (grad_i W_ij = F_ij x_ij), where the pass reads them,
   and hands them to the pass with a pointer to the neighbour's record. A pass is a small struct:

     struct Pass {
       static constexpr bool kF;              // the pass reads F_ij
       static constexpr bool kStop;           // the pass may end a particle's walk early (done())
       static constexpr PetscReal kMax0;      // the start of the sweep's max reduction (0 or lower)
       struct Local { ... };                  // per-particle accumulators, on the stack
       bool      wantsW() const;              // the pass reads W_ij (constant over a sweep)
       bool      begin(PetscInt i, Local &);  // set-up of particle i; false: skip it
       bool      accept(PetscInt i, PetscInt j) const;  // keep neighbour j (before any geometry)
       void      pair(PetscInt i, const Pair<DIM> &, Local &);
       bool      done(const Local &) const;   // with kStop: stop the walk of i
       PetscReal finish(PetscInt i, Local &); // epilogue of i; a value for the sweep's max reduction
     };

   A pass whose pair terms are antisymmetric (m_i a_ij = -m_j a_ji: the kick's momentum) may take
   each pair once where both particles lie in the same block of SPHPairBlock(n) owned particles
   (Pass::kSym, optional):
       static constexpr bool kSym;
       struct Sym { void zero(); ... };               // j's sums from the pairs its block's earlier particles took
       bool symmetric(const PetscReal *rec_j) const;  // j takes its pairs once (as i does: begin() true)
       void pairSym(PetscInt i, const Pair<DIM> &, Local &, Sym &sj);  // i's share into Local, j's into sj
       void addSym(Local &, const Sym &si);           // i's Sym into its sums, after its own walk
   The lower index takes the pair and the higher skips it before any geometry. Pairs across blocks,
   with ghosts and with particles that are not symmetric() stay one-sided; -sph_pair_once false makes
   every pair one-sided (the test of pairSym against pair: the same states to round-off).

   OpenMP threads share the owned particles (contiguous ranges of equal work, SPHThreadRange), each with
   its own copy of the pass (so a pass holds parameters and output pointers, not shared mutable
   state); a pass writes only particle i's own outputs (with kSym also the sums of its thread's
   current block, on the walk's stack), so there are no races and no atomics, and 1 or 2 threads
   sum in the same order: the same bits. The neighbour order, and so the summation order, is the
   Verlet list's; with kSym a particle's sum is its own walk's, then its block's earlier particles'
   shares in their order.
*/
#ifndef GSPH_TRAVERSE_H
#define GSPH_TRAVERSE_H

#include "sphimpl.h"
#include <type_traits>

namespace gsph {

/* Where a sweep reads positions and smoothing lengths of the owned + ghost particles. Particle p's
   record starts with its position; its h is either in the record (RecordSource: the packed
   neighbour record, h at offset HOFF) or in an array of its own (ArraySource: the state X with
   sph->H). A stride known at compile time (STRIDE > 0) saves the multiplication by a variable. */
template <size_t STRIDE, size_t HOFF>
struct RecordSource {
  const PetscReal *x;
  size_t           stride; /* used when STRIDE == 0 */
  const PetscReal *rec(PetscInt p) const { return x + (size_t)p * (STRIDE ? STRIDE : stride); }
  PetscReal        h(PetscInt, const PetscReal *rec) const { return rec[HOFF]; }
};

struct ArraySource {
  const PetscReal *x;
  size_t           stride;
  const PetscReal *hv;
  const PetscReal *rec(PetscInt p) const { return x + (size_t)p * stride; }
  PetscReal        h(PetscInt p, const PetscReal *) const { return hv[p]; }
};

/* The state X with the array H: the source of the passes that read the state itself. */
static inline ArraySource StateSource(SPH sph) { return ArraySource{sph->X.data(), (size_t)sph->bs, sph->H.data()}; }

template <int DIM>
struct Pair {
  PetscInt         j;       /* the neighbour, an index into the owned + ghost arrays */
  const PetscReal *rec;     /* the neighbour's record in the sweep's source */
  PetscReal        r[DIM];  /* x_i - x_j */
  PetscReal        r2, rij; /* |x_ij|^2, |x_ij| */
  PetscReal        hij;     /* (h_i + h_j)/2 */
  PetscReal        W, F;    /* W(r_ij, h_ij) (if wantsW()) and W'/r (if kF) */
};

struct SweepResult {
  PetscReal  max;   /* max over particles of Pass::finish */
  PetscInt64 pairs; /* accepted pairs inside the support */
  PetscInt64 once;  /* of them, those taken once for both particles (Pass::kSym; counted twice, as in pairs) */
};

/* A pass may ask for a walk of a particle's wall neighbours apart (Pass::kWalls, optional): after
   the main walk, if walls(i, L), the wall particles of i's list (sph->nbr_woff/nbr_widx, in the
   list's order) inside the support go to pairWall(), then finish() runs. The kick uses it for the
   reaction on the walls: a wall branch in the main loop, even never taken, cost 6% of the 3D soil
   kick (register pressure), and a second scan of the whole list as much again. */
template <class Pass, class = void>
struct HasSym : std::false_type {};
template <class Pass>
struct HasSym<Pass, std::void_t<decltype(Pass::kSym)>> : std::integral_constant<bool, Pass::kSym> {};
/* Pass::Sym where the pass takes pairs once, otherwise nothing */
template <class Pass, bool>
struct SymOf {
  struct type {
    void zero() {}
  };
};
template <class Pass>
struct SymOf<Pass, true> {
  using type = typename Pass::Sym;
};

template <class Pass, class = void>
struct HasWalls : std::false_type {};
template <class Pass>
struct HasWalls<Pass, std::void_t<decltype(Pass::kWalls)>> : std::integral_constant<bool, Pass::kWalls> {};

/* The kernel's scales at particle i's own h (Kernel::FScale, WScale) and 1/h, for the pairs that share it. */
struct Scales {
  PetscReal F, W, ih;
};
template <int DIM, class Kernel, class Pass>
static inline Scales ScalesAt(const Kernel &K, bool wantW, PetscReal hi)
{
  return Scales{Pass::kF ? K.template FScale<DIM>(hi) : 0.0, wantW ? K.template WScale<DIM>(hi) : 0.0, 1.0 / hi};
}

/* The pair (i, j) with j = p.j formed if j is inside the support; false: outside. Where h_ij is
   h_i (the particles share their h), the kernel's scales and q = r_ij/h_ij are formed with i's,
   computed once for its walk (a multiplication instead of a division per pair). */
template <int DIM, class Source, class Kernel, class Pass>
static inline bool FormPair(const Source &src, const Kernel &K, PetscReal kappa2, bool wantW, const PetscReal *xi, PetscReal hi, const Scales &si, Pair<DIM> &p)
{
  p.rec = src.rec(p.j);
  p.r2  = 0;
  for (PetscInt d = 0; d < DIM; d++) {
    p.r[d] = xi[d] - p.rec[d];
    p.r2 += p.r[d] * p.r[d];
  }
  p.hij = 0.5 * (hi + src.h(p.j, p.rec));
  if (p.r2 >= kappa2 * p.hij * p.hij) return false;
  p.rij = PetscSqrtReal(p.r2);
  const bool      own = p.hij == hi;
  const PetscReal q   = own ? p.rij * si.ih : p.rij / p.hij;
  p.F = Pass::kF ? Kernel::FShape(q, own ? si.F : K.template FScale<DIM>(p.hij)) : 0.0;
  p.W = wantW ? Kernel::WShape(q, own ? si.W : K.template WScale<DIM>(p.hij)) : 0.0;
  return true;
}

/* The walk of the wall neighbours, out of line: its registers stay out of the main loop's. */
template <int DIM, class Source, class Kernel, class Pass>
__attribute__((noinline)) static void WalkWalls(const Source &src, const Kernel &K, PetscReal kappa2, bool wantW, const PetscInt *wb, PetscInt k0, PetscInt k1, PetscInt i, const Pass &P, typename Pass::Local &L)
{
  const PetscReal *xi = src.rec(i), hi = src.h(i, xi);
  const Scales     si = ScalesAt<DIM, Kernel, Pass>(K, wantW, hi);
  for (PetscInt k = k0; k < k1; k++) {
    Pair<DIM> p;
    p.j = wb[k];
    if (FormPair<DIM, Source, Kernel, Pass>(src, K, kappa2, wantW, xi, hi, si, p)) P.pairWall(i, p, L);
  }
}

/* The walk of the owned particles [i0, i1), out of line: its registers are its own, apart from the
   parallel region's bookkeeping (the share, the timing). */
template <int DIM, class Source, class Kernel, class Pass>
__attribute__((noinline)) static SweepResult Sweep(const Source src, const Kernel K, const Pass &pass, PetscInt i0, PetscInt i1, const PetscInt *off, const PetscInt *nb, const PetscInt *woff, const PetscInt *wb, PetscReal kappa2, bool wantW, bool once_on, PetscInt blk)
{
  /* its own copy of the pass: its parameters are then locals of the loop, which the compiler keeps
     in registers (through a shared reference it reloads them for every pair) */
  Pass           P    = pass;
  PetscReal      vmax = Pass::kMax0;
  PetscInt64     pairs = 0, once_pairs = 0;
  constexpr bool sym = HasSym<Pass>::value;
  typename SymOf<Pass, sym>::type acc[sym ? SPH_PAIR_BLOCK_MAX : 1]; /* kSym: the shares of the block's particles from its earlier ones */
  PetscInt       b0 = i0, b1 = i0; /* kSym: the block of i, [b0, b1) */
  for (PetscInt i = i0; i < i1; i++) {
    if constexpr (sym) {
      if (i >= b1) {
        b0 = i;
        b1 = PetscMin(i1, (i / blk + 1) * blk);
        for (PetscInt k = 0; k < b1 - b0; k++) acc[k].zero();
      }
    }
    typename Pass::Local L;
    if (!P.begin(i, L)) continue;
    const PetscReal *xi = src.rec(i), hi = src.h(i, xi);
    const Scales     si = ScalesAt<DIM, Kernel, Pass>(K, wantW, hi);
    for (PetscInt k = off[i]; k < off[i + 1]; k++) {
      Pair<DIM> p;
      p.j = nb[k];
      if (!P.accept(i, p.j)) continue;
      bool once = false;
      if constexpr (sym) {
        if (once_on && p.j >= b0 && p.j < b1 && P.symmetric(src.rec(p.j))) {
          if (p.j < i) continue; /* taken by j */
          once = true;
        }
      }
      if (!FormPair<DIM, Source, Kernel, Pass>(src, K, kappa2, wantW, xi, hi, si, p)) continue;
      if constexpr (sym) {
        if (once) {
          pairs += 2;
          once_pairs += 2;
          P.pairSym(i, p, L, acc[p.j - b0]);
          continue;
        }
      }
      pairs++;
      P.pair(i, p, L);
      if constexpr (Pass::kStop) {
        if (P.done(L)) break;
      }
    }
    if constexpr (sym) P.addSym(L, acc[i - b0]);
    if constexpr (HasWalls<Pass>::value) {
      if (woff && woff[i + 1] > woff[i] && P.walls(i, L)) {
        /* a copy goes to the out-of-line walk: had L's own address escaped, the compiler would keep
           it in memory through the main loop, its sums a store-to-load chain (12% of the fluid kick) */
        typename Pass::Local Lw = L;
        WalkWalls<DIM, Source, Kernel, Pass>(src, K, kappa2, wantW, wb, woff[i], woff[i + 1], i, P, Lw);
        L = Lw;
      }
    }
    const PetscReal v = P.finish(i, L); /* once: PetscMax is a macro that evaluates its arguments twice */
    vmax              = PetscMax(vmax, v);
  }
  return SweepResult{vmax, pairs, once_pairs};
}

template <int DIM, class Source, class Kernel, class Pass>
static inline SweepResult Traverse(SPH sph, const Source src, const Kernel K, const Pass &pass)
{
  const PetscInt   n = sph->nown;
  const PetscInt  *off = sph->nbr_off.data(), *nb = sph->nbr_idx.data();
  const PetscInt  *woff = sph->nbr_woff.data(), *wb = sph->nbr_widx.data();
  const PetscReal  kappa2 = sph->kernel.kappa * sph->kernel.kappa;
  const bool       wantW  = pass.wantsW();
  PetscReal        vmax   = Pass::kMax0;
  PetscInt64       pairs = 0, once = 0;

  if (HasWalls<Pass>::value && sph->nbr_woff.empty()) woff = NULL; /* no wall body */
#pragma omp parallel reduction(max : vmax) reduction(+ : pairs, once)
  {
    const double t0 = omp_get_wtime();
    PetscInt     i0, i1;
    SPHThreadRange(sph, n, &i0, &i1); /* the thread's own particles, balanced by time */
    const SweepResult r = Sweep<DIM, Source, Kernel, Pass>(src, K, pass, i0, i1, off, nb, woff, wb, kappa2, wantW, sph->pair_once, SPHPairBlock(n));
    vmax                = PetscMax(vmax, r.max);
    pairs += r.pairs;
    once += r.once;
    if (sph->thr_time.size() == (size_t)omp_get_num_threads()) sph->thr_time[omp_get_thread_num()] += omp_get_wtime() - t0; /* for SPHThreadBalance_Private */
  }
  return SweepResult{vmax, pairs, once};
}

/* The kernel and the dimension of the case, chosen once for a sweep: fn(kernel, dim) with dim a
   std::integral_constant<int, 2 or 3>, so that fn instantiates its passes for both. */
template <class Fn>
static inline void WithKernel(SPH sph, Fn &&fn)
{
  using D2 = std::integral_constant<int, 2>;
  using D3 = std::integral_constant<int, 3>;
  const PetscReal s = sph->kernel.sigma;
  if (sph->kernel.type == SPH_KERNEL_CUBIC) {
    if (sph->dim == 2) fn(CubicSpline{s, 2}, D2{});
    else fn(CubicSpline{s, 3}, D3{});
  } else {
    if (sph->dim == 2) fn(WendlandC2{s, 2}, D2{});
    else fn(WendlandC2{s, 3}, D3{});
  }
}

} // namespace gsph

#endif
