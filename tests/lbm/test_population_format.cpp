// The fp16s population format: binary16 conversion exact to IEEE 754 (round to nearest,
// ties to even), stochastic rounding unbiased, and the same bits from the device's
// conversions as from the host's.
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/lbm/kernels/population_format.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace capflow::lbm {
namespace {

bool is_nan_bits(std::uint16_t h)
{
    return (h & 0x7c00u) == 0x7c00u && (h & 0x3ffu) != 0;
}

TEST(PopulationFormat, EveryBinary16ValueConvertsBackToItsBits)
{
    for (std::uint32_t h = 0; h <= 0xffffu; ++h) {
        const auto bits = static_cast<std::uint16_t>(h);
        if (is_nan_bits(bits))
            continue;
        ASSERT_EQ(binary16_bits(binary16_value(bits)), bits) << "bits 0x" << std::hex << h;
    }
}

TEST(PopulationFormat, Binary16ValuesAreTheIeeeOnes)
{
    EXPECT_EQ(binary16_value(0x3c00u), 1.0f);
    EXPECT_EQ(binary16_value(0x7bffu), 65504.0f);              // the largest finite
    EXPECT_EQ(binary16_value(0x0400u), std::ldexp(1.0f, -14)); // the smallest normal
    EXPECT_EQ(binary16_value(0x0001u), std::ldexp(1.0f, -24)); // the smallest subnormal
    EXPECT_EQ(binary16_value(0x03ffu), 1023.0f * std::ldexp(1.0f, -24));
    EXPECT_EQ(binary16_value(0xc000u), -2.0f);
    EXPECT_EQ(binary16_value(0x7c00u), std::numeric_limits<float>::infinity());
    EXPECT_TRUE(std::isnan(binary16_value(0x7e00u)));
    EXPECT_TRUE(std::signbit(binary16_value(0x8000u)));
}

TEST(PopulationFormat, RoundingIsToNearestTiesToEven)
{
    const float ulp_at_one = std::ldexp(1.0f, -10);
    // Halfway between 1 and its successor 0x3c01: to the even 1; halfway between 0x3c01
    // and 0x3c02: to the even 0x3c02; just above halfway: up.
    EXPECT_EQ(binary16_bits(1.0f + 0.5f * ulp_at_one), 0x3c00u);
    EXPECT_EQ(binary16_bits(1.0f + 1.5f * ulp_at_one), 0x3c02u);
    EXPECT_EQ(binary16_bits(std::nextafter(1.0f + 0.5f * ulp_at_one, 2.0f)), 0x3c01u);
    // A carry out of the fraction moves the exponent: 2 - 2^-12 rounds to 2.
    EXPECT_EQ(binary16_bits(2.0f - std::ldexp(1.0f, -12)), 0x4000u);
    // Overflow: 65519 stays finite, 65520 (halfway to 2^16, odd neighbour) becomes inf.
    EXPECT_EQ(binary16_bits(65519.0f), 0x7bffu);
    EXPECT_EQ(binary16_bits(65520.0f), 0x7c00u);
    EXPECT_EQ(binary16_bits(-1e10f), 0xfc00u);
    // Subnormals: 2^-25 is halfway between 0 and 2^-24, to the even 0; above it, up; the
    // largest subnormal plus half a unit rounds into the smallest normal.
    EXPECT_EQ(binary16_bits(std::ldexp(1.0f, -25)), 0x0000u);
    EXPECT_EQ(binary16_bits(std::ldexp(1.5f, -25)), 0x0001u);
    EXPECT_EQ(binary16_bits(std::ldexp(3.0f, -25)), 0x0002u); // 1.5 units: to the even 2
    EXPECT_EQ(binary16_bits(1023.5f * std::ldexp(1.0f, -24)), 0x0400u);
    EXPECT_EQ(binary16_bits(std::ldexp(1.0f, -30)), 0x0000u);
    EXPECT_EQ(binary16_bits(-0.0f), 0x8000u);
    EXPECT_EQ(binary16_bits(std::numeric_limits<float>::quiet_NaN()) & 0x7e00u, 0x7e00u);
}

TEST(PopulationFormat, ARandomFloatGoesToItsNearestBinary16)
{
    // The bits chosen are nearest: no neighbour is closer, and on a tie the chosen one is
    // even. Over the finite binary16 range, with both signs, in double arithmetic (exact
    // for these differences).
    std::mt19937 random(7);
    std::uniform_real_distribution<double> exponent(-26.0, 15.9);
    for (int k = 0; k < 200000; ++k) {
        const auto x = static_cast<float>((k % 2 ? -1.0 : 1.0) * std::exp2(exponent(random)));
        const std::uint16_t h = binary16_bits(x);
        const double chosen = binary16_value(h);
        ASSERT_FALSE(std::isinf(chosen)) << x;
        const double error = std::abs(chosen - static_cast<double>(x));
        for (const int step : {-1, 1}) {
            const auto neighbour = static_cast<std::uint16_t>(h + step);
            if ((h & 0x7fffu) == 0 || (neighbour & 0x7c00u) == 0x7c00u)
                continue; // no neighbour across zero in the bits, none past the finite range
            const double other = std::abs(binary16_value(neighbour) - static_cast<double>(x));
            ASSERT_LE(error, other) << x;
            if (error == other) {
                ASSERT_EQ(h & 1u, 0u) << "a tie goes to the even bits, " << x;
            }
        }
    }
}

TEST(PopulationFormat, StochasticRoundingIsUnbiasedBetweenTheTwoNeighbours)
{
    // Every result is one of the two binary16 values around v, and over the 2^13 random
    // inputs the mean is v itself: up for exactly (v - below) / (above - below) of them,
    // which is an integer count because v is an fp32 value (13 more fraction bits).
    std::mt19937 random(5);
    std::uniform_real_distribution<double> exponent(-14.0, 15.9);
    for (int k = 0; k < 300; ++k) {
        const auto v = static_cast<float>((k % 2 ? -1.0 : 1.0) * std::exp2(exponent(random)));
        double sum = 0.0;
        for (std::uint32_t r = 0; r < 8192; ++r) {
            const float rounded = binary16_value(stochastic_binary16_bits(v, r));
            const float toward_zero = binary16_value(stochastic_binary16_bits(v, 0));
            ASSERT_TRUE(rounded == toward_zero ||
                        rounded == binary16_value(static_cast<std::uint16_t>(
                                       stochastic_binary16_bits(v, 0) + 1)))
                << v;
            sum += rounded;
        }
        ASSERT_EQ(sum / 8192.0, static_cast<double>(v)) << v;
    }
    // Exact binary16 values stay; from 65504 up, to nearest (65520: infinity); subnormals
    // truncate (1.5 units of 2^-24: 1, whatever the bits; a half unit: 0).
    EXPECT_EQ(stochastic_binary16_bits(1.0f, 0x1fffu), 0x3c00u);
    EXPECT_EQ(stochastic_binary16_bits(-1.0f, 0x1fffu), 0xbc00u);
    EXPECT_EQ(stochastic_binary16_bits(65504.0f, 0x1fffu), 0x7bffu);
    EXPECT_EQ(stochastic_binary16_bits(65520.0f, 0u), 0x7c00u);
    EXPECT_EQ(stochastic_binary16_bits(std::ldexp(1.5f, -24), 0x1fffu), 0x0001u);
    EXPECT_EQ(stochastic_binary16_bits(std::ldexp(1.0f, -25), 0x1fffu), 0x0000u);
    EXPECT_EQ(stochastic_binary16_bits(-std::ldexp(3.0f, -24), 0u), 0x8003u);
}

TEST(PopulationFormat, RoundingBitsAreUniformAndDifferFromCellToCellAndStepToStep)
{
    // Each of the 13 bits a rounding takes is set half the time (within 4 standard
    // deviations of 2^19 draws: 0.5 +- 0.0028), over neighbouring cells and steps.
    std::uint32_t set[13] = {};
    std::uint32_t draws = 0, repeats = 0;
    for (std::uint32_t step = 0; step < 64; ++step)
        for (std::uint32_t cell = 0; cell < 431; ++cell) {
            RoundingBits bits(cell, step);
            RoundingBits next_cell(cell + 1, step), next_step(cell, step + 1);
            for (int q = 0; q < 19; ++q) {
                const std::uint32_t r = bits.next();
                ASSERT_LT(r, 8192u);
                repeats += r == next_cell.next();
                repeats += r == next_step.next();
                for (int b = 0; b < 13; ++b)
                    set[b] += (r >> b) & 1u;
                ++draws;
            }
        }
    for (int b = 0; b < 13; ++b)
        EXPECT_NEAR(set[b] / static_cast<double>(draws), 0.5, 4.0 * 0.5 / std::sqrt(draws)) << b;
    // Independent streams agree by chance in 1/8192 of the draws: 64 of 2 x 524,096 expected.
    EXPECT_LT(repeats, 3u * 2u * draws / 8192u);
}

/// Both roundings of x on the backend (a GPU's kernel where there is one), and the value
/// of the nearest bits back; the rounding bits of entry i are RoundingBits(i, 17)'s first.
void convert_on_backend(const DeviceBuffer<float>& in, DeviceBuffer<std::uint16_t>& bits,
                        DeviceBuffer<std::uint16_t>& stochastic, DeviceBuffer<float>& back)
{
    const float* x = in.data();
    std::uint16_t* h = bits.data();
    std::uint16_t* s = stochastic.data();
    float* y = back.data();
    for_each(static_cast<Index>(in.size()), [=] CAPFLOW_LAMBDA(Index i) {
        h[i] = binary16_bits(x[i]);
        RoundingBits stream(static_cast<std::uint32_t>(i), 17u);
        s[i] = stochastic_binary16_bits(x[i], stream.next());
        y[i] = binary16_value(h[i]);
    });
}

TEST(PopulationFormat, TheBackendConvertsAsTheHostDoes)
{
    // On a GPU the kernel uses the hardware's conversions (cvt.rn.f16.f32 and back); the
    // host's are the reference. Values over every exponent a shifted population takes and
    // the edge cases above.
    std::vector<float> values;
    std::mt19937 random(11);
    std::uniform_real_distribution<double> exponent(-45.0, 17.0);
    for (int k = 0; k < 100000; ++k)
        values.push_back(static_cast<float>((k % 2 ? -1.0 : 1.0) * std::exp2(exponent(random))));
    for (const float edge : {0.0f, -0.0f, 65519.0f, 65520.0f, std::ldexp(1.0f, -25),
                             std::ldexp(1.5f, -25), 1.0f + std::ldexp(1.0f, -11)})
        values.push_back(edge);
    const DeviceBuffer<float> in(values);
    DeviceBuffer<std::uint16_t> bits(values.size());
    DeviceBuffer<std::uint16_t> stochastic(values.size());
    DeviceBuffer<float> back(values.size());
    convert_on_backend(in, bits, stochastic, back);
    const std::vector<std::uint16_t> device_bits = bits.to_host();
    const std::vector<std::uint16_t> device_stochastic = stochastic.to_host();
    const std::vector<float> device_values = back.to_host();
    for (std::size_t i = 0; i < values.size(); ++i) {
        ASSERT_EQ(device_bits[i], binary16_bits(values[i])) << values[i];
        RoundingBits stream(static_cast<std::uint32_t>(i), 17u);
        ASSERT_EQ(device_stochastic[i], stochastic_binary16_bits(values[i], stream.next()))
            << values[i];
        ASSERT_EQ(std::bit_cast<std::uint32_t>(device_values[i]),
                  std::bit_cast<std::uint32_t>(binary16_value(device_bits[i])));
    }
}

TEST(PopulationFormat, AStoredPopulationKeepsElevenSignificantBits)
{
    // Stored as g 2^15: for |g| in [2^-29, 2) the value is a normal binary16, so the round
    // trip is within half its unit, 2^-11 of |g|; below, within half the subnormal unit:
    // 2^-25 / 2^15 = 2^-40. Shifted populations of a flow at rho - 1, |u| < 0.3 lie in
    // (-w_q, 2).
    std::mt19937 random(3);
    std::uniform_real_distribution<double> exponent(-40.0, 0.99);
    for (int k = 0; k < 100000; ++k) {
        const auto g = static_cast<float>((k % 2 ? -1.0 : 1.0) * std::exp2(exponent(random)));
        const float back = population_value<float>(stored_population<Fp16s>(g));
        const double error = std::abs(static_cast<double>(back) - g);
        const double bound = std::abs(g) >= std::ldexp(1.0, -29) ? std::ldexp(std::abs(g), -11)
                                                                 : std::ldexp(1.0, -40);
        ASSERT_LE(error, bound) << g;
    }
    // The full format stores the value itself.
    EXPECT_EQ(population_value<float>(stored_population<float>(0.1f)), 0.1f);
}

} // namespace
} // namespace capflow::lbm
