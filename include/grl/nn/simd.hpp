#pragma once
// The SIMD vocabulary of grl's kernels (nn/kernels.hpp, nn/attention_kernels.hpp,
// nn/neighbourhood.hpp): Eigen's packet types and packet functions, re-exported as grl::simd.
// This is the only header of grl that names Eigen::internal.
//
// Eigen's packet API lives in Eigen::internal: it is not part of Eigen's documented interface
// and has changed between releases (names, signatures, which packets exist). The kernels are
// written and tested against Eigen 3.4, so another version stops here with a message instead
// of compiling to different code or failing deep inside a kernel; porting means checking
// this list against that version's Eigen/src/Core/GenericPacketMath.h.

#include <Eigen/Core>

#if !(EIGEN_WORLD_VERSION == 3 && EIGEN_MAJOR_VERSION == 4)
#error "grl/nn/simd.hpp: grl's kernels use Eigen's internal packet API (Eigen::internal), which is not stable across Eigen releases; they are written and tested for Eigen 3.4.x, and this is another version (EIGEN_WORLD_VERSION.EIGEN_MAJOR_VERSION in Eigen/src/Core/util/Macros.h)"
#endif

// Packet types (__m512 etc.) as template arguments drop their alignment attributes, which is
// harmless here (every load and store is unaligned): silence GCC as Eigen does internally.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#endif

namespace grl::simd {

/// The widest packet of scalar S the build targets (__m512 for float with AVX-512); S itself
/// when S has no vector type.
template <class S>
using packet_t = typename Eigen::internal::packet_traits<S>::type;

/// Lanes of packet P (1 for a scalar).
template <class P>
inline constexpr int packet_size = Eigen::internal::unpacket_traits<P>::size;

/// The packet of half P's lanes; P itself when there is no narrower one.
template <class P>
using half_t = typename Eigen::internal::unpacket_traits<P>::half;

// Packet functions, lane-wise unless said otherwise; each also accepts a plain scalar as a
// one-lane packet. The kernels load and store unaligned only.
using Eigen::internal::ploadu;   // ploadu<P>(const S*): load
using Eigen::internal::pstoreu;  // pstoreu(S*, P): store
using Eigen::internal::pset1;    // pset1<P>(S): broadcast
using Eigen::internal::padd;
using Eigen::internal::psub;
using Eigen::internal::pmul;
using Eigen::internal::pdiv;
using Eigen::internal::pmadd;    // pmadd(a, b, c) = a * b + c (one FMA where the target has it)
using Eigen::internal::pmax;
using Eigen::internal::pexp;
using Eigen::internal::predux;   // sum of the lanes
using Eigen::internal::pcmp_eq;  // all-ones lanes where a == b, else 0
using Eigen::internal::pcmp_lt;  // all-ones lanes where a < b, else 0
using Eigen::internal::pselect;  // pselect(mask, a, b): a where mask is set, else b
using Eigen::internal::pandnot;  // pandnot(a, b) = a & ~b (bitwise)

}  // namespace grl::simd

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
