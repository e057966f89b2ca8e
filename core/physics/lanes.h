// Lanes<W>: W doubles that the contact law evaluates together, for the CPU backend's pair loop
// (core/backend/cpu/cpu_pair_lanes.h). The law is a chain of dependent square roots and divisions
// (about 110 cycles of latency per contact, measured at 140 cycles a contact on one core): W contacts
// side by side keep the divider busy instead of waiting on it. Every operation is the IEEE-754
// operation of the scalar type, lane by lane (no reciprocal estimates, no fused multiply-add unless
// the scalar build contracts too), so a lane gives the bits that the scalar law gives for that contact.
//
// The physics reads the same for a scalar Real and for Lanes through three helpers:
//   select(c, a, b)  a where c holds, else b (c: bool, or LaneMask for Lanes)
//   any(c)           c holds somewhere (a branch that the scalar law takes as before)
// plus sqrt and fabs found by argument-dependent lookup.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "core/physics/hd.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace sg {

// The scalar forms: the law's branches as they always were.
template <class T>
SG_HD T select(bool c, const T& a, const T& b) {
  return c ? a : b;
}
SG_HD bool any(bool c) { return c; }

#if !defined(__CUDACC__)

// The scalar law's sqrt and fabs stay visible beside the Lanes overloads below.
using std::fabs;
using std::sqrt;

// GCC's vector types of W doubles and of W 64-bit masks (its vector_size takes no template argument).
template <int W>
struct LaneTypes;
template <>
struct LaneTypes<2> {
  using Vector = double __attribute__((vector_size(16)));
  using Bits = std::int64_t __attribute__((vector_size(16)));
};
template <>
struct LaneTypes<4> {
  using Vector = double __attribute__((vector_size(32)));
  using Bits = std::int64_t __attribute__((vector_size(32)));
};
template <>
struct LaneTypes<8> {
  using Vector = double __attribute__((vector_size(64)));
  using Bits = std::int64_t __attribute__((vector_size(64)));
};

template <int W>
struct LaneMask {
  using Bits = typename LaneTypes<W>::Bits;
  Bits bits;  // −1 (all ones) where true
};

template <int W>
struct Lanes {
  using Vector = typename LaneTypes<W>::Vector;
  Vector v;

  Lanes() = default;
  Lanes(Vector x) : v(x) {}
  // A broadcast: the law writes Real(0), Real(4) / Real(3) and so on.
  template <class S, class = std::enable_if_t<std::is_arithmetic_v<S>>>
  Lanes(S s) {
    for (int l = 0; l < W; ++l) v[l] = static_cast<double>(s);
  }
  double operator[](int l) const { return v[l]; }
  double& operator[](int l) { return v[l]; }

  Lanes operator-() const { return Lanes(-v); }
  Lanes& operator+=(Lanes o) { return v += o.v, *this; }
  Lanes& operator-=(Lanes o) { return v -= o.v, *this; }
  Lanes& operator*=(Lanes o) { return v *= o.v, *this; }
  Lanes& operator/=(Lanes o) { return v /= o.v, *this; }
  friend Lanes operator+(Lanes a, Lanes b) { return Lanes(a.v + b.v); }
  friend Lanes operator-(Lanes a, Lanes b) { return Lanes(a.v - b.v); }
  friend Lanes operator*(Lanes a, Lanes b) { return Lanes(a.v * b.v); }
  friend Lanes operator/(Lanes a, Lanes b) { return Lanes(a.v / b.v); }
  friend LaneMask<W> operator<(Lanes a, Lanes b) { return {a.v < b.v}; }
  friend LaneMask<W> operator>(Lanes a, Lanes b) { return {a.v > b.v}; }
};

// W doubles from p (no alignment needed), and back.
template <class L>
inline L load_lanes(const double* p) {
  L out;
  __builtin_memcpy(&out.v, p, sizeof out.v);
  return out;
}
template <class L>
inline void store_lanes(double* p, const L& x) {
  __builtin_memcpy(p, &x.v, sizeof x.v);
}

template <int W>
inline bool any(LaneMask<W> m) {
  for (int l = 0; l < W; ++l)
    if (m.bits[l]) return true;
  return false;
}

template <int W>
inline Lanes<W> select(LaneMask<W> m, Lanes<W> a, Lanes<W> b) {
  return Lanes<W>(m.bits ? a.v : b.v);
}

template <int W, class V>
inline V select(LaneMask<W> m, const V& a, const V& b) {  // a vector of lanes, component by component
  V out;
  for (int k = 0; k < V::length(); ++k) out[k] = select(m, a[k], b[k]);
  return out;
}

// Correctly rounded square roots, one instruction where the target has registers of W doubles.
template <int W>
inline Lanes<W> sqrt(Lanes<W> x) {
  using V = typename Lanes<W>::Vector;
#if defined(__AVX512F__)
  // The builtin with x as its pass-through: _mm512_sqrt_pd's undefined operand trips GCC 12's warnings.
  if constexpr (W == 8)
    return Lanes<W>((V)__builtin_ia32_sqrtpd512_mask((__v8df)x.v, (__v8df)x.v, (__mmask8)-1, _MM_FROUND_CUR_DIRECTION));
#endif
#if defined(__AVX__)
  if constexpr (W == 4) return Lanes<W>((V)_mm256_sqrt_pd((__m256d)x.v));
#endif
#if defined(__SSE2__)
  if constexpr (W == 2) return Lanes<W>((V)_mm_sqrt_pd((__m128d)x.v));
#endif
  Lanes<W> r;
  for (int l = 0; l < W; ++l) r.v[l] = std::sqrt(x.v[l]);
  return r;
}

template <int W>
inline Lanes<W> fabs(Lanes<W> x) {  // the sign bit cleared, as std::fabs does (also for −0)
  using Bits = typename LaneMask<W>::Bits;
  return Lanes<W>(reinterpret_cast<typename Lanes<W>::Vector>(reinterpret_cast<Bits>(x.v) & INT64_MAX));
}

#endif  // !__CUDACC__

}  // namespace sg

#if !defined(__CUDACC__)
// GLM's dot and cross accept IEEE floating-point types only: Lanes is W of them.
template <int W>
struct std::numeric_limits<sg::Lanes<W>> : std::numeric_limits<double> {};
#endif
