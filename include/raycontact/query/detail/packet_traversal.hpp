// The packet traversal of query/nearest_hit_packet.hpp, included once per SIMD code path (no include
// guard, on purpose): each inclusion defines namespace detail::RAYCONTACT_PACKET_NS with the
// traversal compiled for the instruction set in effect (the includer wraps it in a target pragma)
// and RAYCONTACT_PACKET_ISA (1 AVX2, 2 AVX-512) picking the lane-mask instructions (the loops
// below them serve the widths without one). Only nearest_hit_packet.hpp includes it.

namespace raycontact::detail::RAYCONTACT_PACKET_NS {

/// The lane mask of a comparison as bits, and the smallest lane (no NaN lanes).
template <class I>
RAYCONTACT_INLINE unsigned lane_bits(I m) {
#if RAYCONTACT_PACKET_ISA >= 1
  if constexpr (sizeof(I) == 32) return unsigned(_mm256_movemask_ps(__m256(m)));
#endif
#if RAYCONTACT_PACKET_ISA >= 2
  if constexpr (sizeof(I) == 64) return unsigned(_mm512_movepi32_mask(__m512i(m)));
#endif
  constexpr int k = int(sizeof(I) / sizeof(std::int32_t));
  unsigned r = 0;
  for (int l = 0; l < k; ++l) r |= unsigned(m[l] & 1) << l;
  return r;
}
/// Lane-wise min and max with SSE semantics (the second operand where either is NaN): minps,
/// maxps (16 lanes: the compiler's own lowering of the same expression; GCC 12's 512-bit
/// intrinsics trip -Wmaybe-uninitialized, PR 105593).
template <class F>
RAYCONTACT_INLINE F lane_vmin(F a, F b) {
#if RAYCONTACT_PACKET_ISA >= 1
  if constexpr (sizeof(F) == 32) return F(_mm256_min_ps(__m256(a), __m256(b)));
#endif
  return a < b ? a : b;
}
template <class F>
RAYCONTACT_INLINE F lane_vmax(F a, F b) {
#if RAYCONTACT_PACKET_ISA >= 1
  if constexpr (sizeof(F) == 32) return F(_mm256_max_ps(__m256(a), __m256(b)));
#endif
  return a > b ? a : b;
}
template <class F>
RAYCONTACT_INLINE float lane_min(F v) {
#if RAYCONTACT_PACKET_ISA >= 1
  if constexpr (sizeof(F) == 32) {
    const __m256 x = __m256(v);
    __m128 a = _mm_min_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
    a = _mm_min_ps(a, _mm_movehl_ps(a, a));
    a = _mm_min_ss(a, _mm_shuffle_ps(a, a, 1));
    return _mm_cvtss_f32(a);
  }
#endif
  constexpr int k = int(sizeof(F) / sizeof(float));
  float m = v[0];
  for (int l = 1; l < k; ++l) m = v[l] < m ? v[l] : m;
  return m;
}

/// One packet of up to K rays through the tree (see the file comment).
template <class T, int K>
class PacketTraversal {
  using F = typename PacketVec<K>::F;
  using I = typename PacketVec<K>::I;

 public:
  RAYCONTACT_INLINE void run(const WideTreeView<T>& tree, const Ray<T>* rays, int n, T t_min,
                             T t_max, const RayHit<T>* seeds, RayHit<T>* hits,
                             const QueryOptions& opt, QueryStats* stats) {
    const float inf = std::numeric_limits<float>::infinity();
    F root_key = splat(std::numeric_limits<float>::quiet_NaN());
    bool any_active = false;
    for (int l = 0; l < K; ++l) {
      PacketLane<T>& s = lane_[l];
      if (l < n) {
        packet_lane_start(tree, rays[l], t_min, t_max, seeds ? seeds[l] : RayHit<T>::none(), s);
      } else {
        s.active = false;
      }
      if (s.active) {
        for (int k = 0; k < 3; ++k) o_lo_[k][l] = s.o_lo[k], o_hi_[k][l] = s.o_hi[k],
                                    inv_[k][l] = s.inv[k];
        lo_[l] = s.lo_f, hi_[l] = s.hi_f, best_[l] = s.best_f;
        root_key[l] = 0.0f;
        any_active = true;
      } else {
        // an empty interval in every box: lo = +inf, hi = -inf (and no NaN from 0 * inf matters)
        for (int k = 0; k < 3; ++k) o_lo_[k][l] = o_hi_[k][l] = inv_[k][l] = 0.0f;
        lo_[l] = inf, hi_[l] = -inf, best_[l] = -inf;
      }
    }
    if (any_active) walk(tree, t_min, t_max, opt, root_key);
    for (int l = 0; l < n; ++l) hits[l] = lane_[l].best;
    if (stats) {
      stats->boxes_tested += 4 * nodes_;
      stats->boxes_hit += boxes_hit_;
      stats->triangles_tested += tris_;
      stats->triangles_exact += exact_;
    }
  }

 private:
  struct Entry {
    F key;  // per lane: the smallest |t| of its interval in the node's box; NaN: lane not in it
    std::uint32_t node;
  };

  static RAYCONTACT_INLINE F splat(float x) {
    F v;
    for (int l = 0; l < K; ++l) v[l] = x;
    return v;
  }
  static RAYCONTACT_INLINE F select(I m, F a, F b) { return (F)((m & (I)a) | (~m & (I)b)); }
  // The SSE semantics the single-ray walk relies on: the second operand when one is NaN.
  static RAYCONTACT_INLINE F vmin(F a, F b) { return lane_vmin(a, b); }
  static RAYCONTACT_INLINE F vmax(F a, F b) { return lane_vmax(a, b); }
  static RAYCONTACT_INLINE unsigned bits(I m) { return lane_bits(m); }
  static RAYCONTACT_INLINE float hmin(F v) { return lane_min(v); }

  RAYCONTACT_INLINE void walk(const WideTreeView<T>& tree, T t_min, T t_max,
                              const QueryOptions& opt, F root_key) {
    const float inf = std::numeric_limits<float>::infinity();
    int top = 0;
    stack_[top++] = {root_key, 0u};
    while (top > 0) {
      const Entry e = stack_[--top];
      const I live = e.key <= best_;  // NaN keys compare false
      const unsigned live_bits = bits(live);
      if (live_bits == 0) continue;
      if (__builtin_popcount(live_bits) <= 2) {  // one or two lanes left: single-ray walks
        for (unsigned m = live_bits; m != 0; m &= m - 1)
          single_lane(tree, lowest_bit(m), e.node, t_min, t_max, opt);
        continue;
      }
      const WideNode& nd = tree.nodes[e.node];
      nodes_ += std::uint32_t(__builtin_popcount(live_bits));  // one visit per live lane
      const F lo = select(live, lo_, splat(inf));
      // Every child's per-lane hits and keys first (no branch), then the hit children in order.
      I hits[4];
      F keys[4];
      test_children(nd, lo, hits, keys);
      Entry pend[4];
      float pend_key[4];
      int np = 0;
      for (int i = 0; i < 4; ++i) {
        const I hit = hits[i];
        const F key = keys[i];
        const unsigned hb = bits(hit);
        if (hb == 0) continue;
        boxes_hit_ += std::uint32_t(__builtin_popcount(hb));
        if (nd.count[i] == 0) {
          pend[np] = {select(hit, key, splat(std::numeric_limits<float>::quiet_NaN())),
                      nd.child[i]};
          pend_key[np++] = hmin(select(hit, key, splat(inf)));
          continue;
        }
        for (unsigned m = hb; m != 0; m &= m - 1) {
          const int l = lowest_bit(m);
          tris_ += leaf_candidates(tree, nd, i, lane_[l].br, [&](std::int32_t face) {
            candidate(tree, l, face, t_min, t_max, opt);
          });
        }
      }
      // Push the farther entries first: the nearest (smallest key over its lanes) pops first.
      for (int a = 1; a < np; ++a)
        for (int b = a; b > 0 && pend_key[b - 1] < pend_key[b]; --b) {
          const Entry te = pend[b];
          pend[b] = pend[b - 1], pend[b - 1] = te;
          const float tk = pend_key[b];
          pend_key[b] = pend_key[b - 1], pend_key[b - 1] = tk;
        }
      for (int a = 0; a < np; ++a) stack_[top++] = pend[a];
    }
  }

  /// The four children's boxes against the lanes' intervals [lo, hi_] (lo: +inf where a lane is
  /// not live): per child, the lanes whose interval is not empty and whose nearest |t| in it does
  /// not exceed their best (hits), and that |t| (keys). An empty child (+inf box) is hit by no
  /// lane. (Two children per 16-lane AVX-512 register measured 10 % slower: bench/NOTES.md v0.22.)
  RAYCONTACT_INLINE void test_children(const WideNode& nd, F lo, I hits[4], F keys[4]) const {
    for (int i = 0; i < 4; ++i) {
      F t0 = lo, t1 = hi_;
      for (int k = 0; k < 3; ++k) {
        const F a = (splat(nd.lo[k][i]) - o_lo_[k]) * inv_[k];
        const F b = (splat(nd.hi[k][i]) - o_hi_[k]) * inv_[k];
        t0 = vmax(vmin(a, b), t0);
        t1 = vmin(vmax(a, b), t1);
      }
      keys[i] = vmax(vmax(t0, -t1), splat(0.0f));
      hits[i] = (t0 <= t1) & (keys[i] <= best_);
    }
  }

  /// Lane l alone through the subtree of `node` (called for each of the at most two lanes still
  /// live there), four children per SSE test as the single-ray walk (WideTraversal) does, with the
  /// lane's own window and bound.
  RAYCONTACT_INLINE void single_lane(const WideTreeView<T>& tree, int l, std::uint32_t node,
                                     T t_min, T t_max, const QueryOptions& opt) {
    WideRay wr;
    for (int k = 0; k < 3; ++k) {
#if defined(RAYCONTACT_WIDE_SSE)
      wr.o_lo[k] = _mm_set1_ps(o_lo_[k][l]), wr.o_hi[k] = _mm_set1_ps(o_hi_[k][l]),
      wr.inv[k] = _mm_set1_ps(inv_[k][l]);
#else
      wr.o_lo[k] = o_lo_[k][l], wr.o_hi[k] = o_hi_[k][l], wr.inv[k] = inv_[k][l];
#endif
    }
    struct One {
      std::uint32_t node;
      float key;
    };
    One st[3 * max_tree_depth + 4];
    int top = 0;
    st[top++] = {node, 0.0f};
    while (top > 0) {
      const One e = st[--top];
      if (!(e.key <= best_[l])) continue;
      const WideNode& nd = tree.nodes[e.node];
      ++nodes_;
      float key[4];
      const int mask = test_lanes(nd, wr, lo_[l], hi_[l], key);
      const int first = top;
      for (int bits = mask; bits != 0; bits &= bits - 1) {
        const int i = lowest_bit(unsigned(bits));
        ++boxes_hit_;
        if (nd.count[i] == 0) {
          st[top++] = {nd.child[i], key[i]};
          continue;
        }
        tris_ += leaf_candidates(tree, nd, i, lane_[l].br, [&](std::int32_t face) {
          candidate(tree, l, face, t_min, t_max, opt);
        });
      }
      for (int a = first + 1; a < top; ++a)  // nearest on top
        for (int b = a; b > first && st[b - 1].key < st[b].key; --b) {
          const One t = st[b];
          st[b] = st[b - 1], st[b - 1] = t;
        }
    }
  }

  /// Exact test of a candidate for lane l; on a nearer hit, narrows that lane's window.
  RAYCONTACT_INLINE void candidate(const WideTreeView<T>& tree, int l, std::int32_t face, T t_min,
                                   T t_max, const QueryOptions& opt) {
    ++exact_;
    PacketLane<T>& s = lane_[l];
    if (!packet_exact(tree, face, s.ray, s.lo, s.hi, opt, s.best)) return;
    s.best_abs = s.best.t < T(0) ? -s.best.t : s.best.t;
    s.lo = t_min > -s.best_abs ? t_min : -s.best_abs;
    s.hi = t_max < s.best_abs ? t_max : s.best_abs;
    best_[l] = float_above(s.best_abs);
    const float lf = float_below(s.lo), hf = float_above(s.hi);
    lo_[l] = lf > lo_[l] ? lf : lo_[l];
    hi_[l] = hf < hi_[l] ? hf : hi_[l];
  }

  F o_lo_[3], o_hi_[3], inv_[3];
  F lo_, hi_, best_;
  PacketLane<T> lane_[K];
  std::uint32_t nodes_ = 0, boxes_hit_ = 0, tris_ = 0, exact_ = 0;
  Entry stack_[3 * max_tree_depth + 4];
};

/// Rays [0, n) in packets of K, in the order given.
template <class T, int K>
void packet_hits(const WideTreeView<T>& tree, const Ray<T>* rays, std::size_t n, T t_min, T t_max,
                 const RayHit<T>* seeds, RayHit<T>* hits, const QueryOptions& opt,
                 QueryStats* stats) {
  for (std::size_t i = 0; i < n; i += K) {
    PacketTraversal<T, K> p;
    p.run(tree, rays + i, int(n - i < std::size_t(K) ? n - i : std::size_t(K)), t_min, t_max,
          seeds ? seeds + i : nullptr, hits + i, opt, stats);
  }
}

}  // namespace raycontact::detail::RAYCONTACT_PACKET_NS
