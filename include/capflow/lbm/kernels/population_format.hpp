#pragma once
/// How the shifted populations g_q = f_q - w_q are stored: in the arithmetic's own type, or
/// in 16 bits (fp16s), the arithmetic staying fp32.
///
/// fp16s is the storage Lehmann, Krause, Amati, Sega, Harting and Gekle (2022,
/// doi:10.1103/PhysRevE.106.015308) call FP32/FP16S: each population is converted to IEEE
/// binary16 on its store and back to fp32 on its load, so the fused step moves half the
/// bytes (76 B a fluid update instead of 152) at the cost of 11 significant bits in what is
/// stored. It works because the populations are shifted: g_q is a small number next to w_q.
///
/// The fused step rounds stochastically (stochastic_binary16_bits): rounded to nearest, a
/// steady flow's populations are a fixed point of the step and its rounding, whose errors
/// repeat every step and act as a force; in capflow's tube (R = 16 cells, Bouzidi walls)
/// that made the Poiseuille error 9x fp32's (3.1e-3 against 3.6e-4), the Womersley one 17x.
/// Stochastic rounding leaves no bias to accumulate: 4.15e-4 and 2.5e-4 (docs/validation.md).
/// Everything else that stores (the initial state, a restart, the solid cells' fill) rounds
/// to nearest, which a restart needs: a stored value converts back to its own bits.
///
/// The stored value is g_q 2^15 (an exact scaling): |g_q| up to 65504 / 2^15 = 2 fits, and
/// values down to 2^-14 / 2^15 = 1.9e-9 stay normal numbers with their 11 bits; unscaled, a
/// population under 6.1e-5 would lose bits as a subnormal. The host's integer arithmetic
/// rounds exactly as the GPU's conversions do (to nearest: cvt.rn.f16.f32; stochastically:
/// cvt.rz.f16.f32 of the raised bits), so the backends store the same bits.

#include "capflow/core/config.hpp"

#include <bit>
#include <cstdint>
#include <type_traits>

#if defined(__CUDACC__)
#include <cuda_fp16.h>
#endif

namespace capflow::lbm {

enum class PopulationFormat { full, fp16s };

/// A population in the fp16s format: the binary16 bits of g_q 2^15.
struct Fp16s {
    std::uint16_t bits;
};

/// The binary16 bits nearest to v (ties to even; overflow to infinity; NaN kept quiet).
CAPFLOW_HD inline std::uint16_t binary16_bits(float v)
{
#if defined(__CUDA_ARCH__)
    return __half_as_ushort(__float2half_rn(v));
#else
    const std::uint32_t x = std::bit_cast<std::uint32_t>(v);
    const auto sign = static_cast<std::uint16_t>((x >> 16) & 0x8000u);
    const std::uint32_t magnitude = x & 0x7fffffffu;
    if (magnitude > 0x7f800000u) // NaN
        return static_cast<std::uint16_t>(sign | 0x7e00u);
    if (magnitude >= 0x47800000u) // 2^16 and above, infinity included: infinity
        return static_cast<std::uint16_t>(sign | 0x7c00u);
    if (magnitude >= 0x38800000u) { // a normal binary16 (or 65520 and up, rounding to inf)
        // Exponent rebiased (127 -> 15), the top 10 fraction bits kept; a carry out of the
        // fraction increments the exponent, which is the correct result.
        std::uint32_t h = (magnitude >> 13) - (112u << 10);
        const std::uint32_t rest = magnitude & 0x1fffu;
        if (rest > 0x1000u || (rest == 0x1000u && (h & 1u)))
            ++h;
        return static_cast<std::uint16_t>(sign | h);
    }
    // A subnormal binary16 (units of 2^-24) or zero: the significand shifted right.
    const std::uint32_t exponent = magnitude >> 23;
    if (exponent < 102) // below 2^-25: rounds to zero
        return sign;
    const std::uint32_t significand = (magnitude & 0x7fffffu) | 0x800000u;
    const std::uint32_t shift = 126u - exponent; // 14 .. 24
    std::uint32_t h = significand >> shift;
    const std::uint32_t rest = significand & ((1u << shift) - 1u), half = 1u << (shift - 1u);
    if (rest > half || (rest == half && (h & 1u)))
        ++h;
    return static_cast<std::uint16_t>(sign | h);
#endif
}

/// The bits of an fp32 value.
CAPFLOW_HD inline std::uint32_t float_bits(float v)
{
#if defined(__CUDA_ARCH__)
    return __float_as_uint(v);
#else
    return std::bit_cast<std::uint32_t>(v);
#endif
}

/// The binary16 bits of v rounded stochastically: up with the probability of v's distance
/// from the value below (Connolly, Higham and Mary 2021, doi:10.1137/20M1334796), from 13
/// uniform random bits `random` (< 2^13). Added to the 13 fraction bits that binary16 drops,
/// then truncated (round toward zero: one conversion on the GPU), they do exactly this for
/// normal binary16 values; for subnormal ones (|v| < 2^-14: g_q < 1.9e-9 in fp16s) the
/// result is v truncated, one of its two neighbours still. From 65504 up, v rounds to
/// nearest, so that a blown-up population becomes infinite as it would unrounded.
CAPFLOW_HD inline std::uint16_t stochastic_binary16_bits(float v, std::uint32_t random)
{
    const std::uint32_t x = float_bits(v);
    if ((x & 0x7fffffffu) >= 0x477fe000u)
        return binary16_bits(v);
    const std::uint32_t raised = x + random; // the sign bit is untouched: |v| < 2^31 - 2^13
#if defined(__CUDA_ARCH__)
    return __half_as_ushort(__float2half_rz(__uint_as_float(raised)));
#else
    const auto sign = static_cast<std::uint16_t>((raised >> 16) & 0x8000u);
    const std::uint32_t magnitude = raised & 0x7fffffffu;
    if (magnitude >= 0x38800000u) // normal: the fraction truncated, the exponent rebiased
        return static_cast<std::uint16_t>(sign | ((magnitude >> 13) - (112u << 10)));
    const std::uint32_t exponent = magnitude >> 23;
    if (exponent <= 102) // below 2^-24: truncates to zero
        return sign;
    const std::uint32_t significand = (magnitude & 0x7fffffu) | 0x800000u;
    return static_cast<std::uint16_t>(sign | (significand >> (126u - exponent)));
#endif
}

/// The random bits of one cell's stochastic rounding at one step: a hash of the cell's place
/// in the whole channel and of the step (Wellons' lowbias32 finaliser), then a linear
/// congruential stream (Numerical Recipes' constants), whose top 13 bits round each
/// population in turn. The same on any number of ranks, in either storage, on the host and
/// on the GPU, and again after a restart.
struct RoundingBits {
    std::uint32_t state;

    CAPFLOW_HD static std::uint32_t mix(std::uint32_t v)
    {
        v ^= v >> 16;
        v *= 0x7feb352du;
        v ^= v >> 15;
        v *= 0x846ca68bu;
        v ^= v >> 16;
        return v;
    }
    CAPFLOW_HD RoundingBits(std::uint32_t cell, std::uint32_t step)
        : state(mix(cell ^ mix(step + 0x9e3779b9u)))
    {
    }
    CAPFLOW_HD std::uint32_t next()
    {
        state = state * 1664525u + 1013904223u;
        return state >> 19;
    }
};

/// The value of binary16 bits h (exact in fp32).
CAPFLOW_HD inline float binary16_value(std::uint16_t h)
{
#if defined(__CUDA_ARCH__)
    return __half2float(__ushort_as_half(h));
#else
    const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
    const std::uint32_t exponent = (h >> 10) & 0x1fu, fraction = h & 0x3ffu;
    if (exponent == 0x1f)
        return std::bit_cast<float>(sign | 0x7f800000u | (fraction << 13));
    if (exponent == 0) {
        const float magnitude = static_cast<float>(fraction) * 0x1p-24f;
        return sign != 0 ? -magnitude : magnitude;
    }
    return std::bit_cast<float>(sign | ((exponent + 112u) << 23) | (fraction << 13));
#endif
}

/// A stored population as the arithmetic's value.
template <class Real>
CAPFLOW_HD inline Real population_value(Real stored)
{
    return stored;
}
template <class Real>
CAPFLOW_HD inline Real population_value(Fp16s stored)
{
    static_assert(std::is_same_v<Real, float>, "fp16s stores fp32 arithmetic's populations");
    return binary16_value(stored.bits) * 0x1p-15f;
}

/// The arithmetic's value g as a stored population.
template <class Stored, class Real>
CAPFLOW_HD inline Stored stored_population(Real g)
{
    if constexpr (std::is_same_v<Stored, Fp16s>) {
        static_assert(std::is_same_v<Real, float>, "fp16s stores fp32 arithmetic's populations");
        return Fp16s{binary16_bits(g * 0x1p15f)};
    } else {
        return g;
    }
}

/// The same, rounded stochastically where the format rounds (fp16s) with `random` bits.
template <class Stored, class Real>
CAPFLOW_HD inline Stored stored_population(Real g, std::uint32_t random)
{
    if constexpr (std::is_same_v<Stored, Fp16s>) {
        static_assert(std::is_same_v<Real, float>, "fp16s stores fp32 arithmetic's populations");
        return Fp16s{stochastic_binary16_bits(g * 0x1p15f, random)};
    } else {
        return g;
    }
}

} // namespace capflow::lbm
