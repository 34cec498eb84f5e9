#include "capflow/app/bench_baseline.hpp"
#include "capflow/core/error.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

using capflow::app::BenchBaseline;
using capflow::app::BenchKey;
using capflow::app::BenchRecord;
using capflow::app::parse_bench_record;

namespace {

/// A baseline file of two cards, in the format `capflow bench --json` writes.
std::string write_baseline()
{
    const std::string path = testing::TempDir() + "capflow_bench_baseline.jsonl";
    std::ofstream out(path);
    out << "{\"device\": \"NVIDIA H100 80GB HBM3\", \"diameter\": 80, \"kernel\": "
           "\"specialised\", \"precision\": \"fp32\", \"mlups\": 18000.00, \"step_s\": 1.0e-4}\n"
        << "\n"
        << "{\"device\": \"NVIDIA H200\", \"diameter\": 80, \"kernel\": \"specialised\", "
           "\"precision\": \"fp32\", \"mlups\": 21000.00}\n";
    return path;
}

const BenchKey h100_key{{"device", "NVIDIA H100 80GB HBM3"},
                        {"diameter", "80"},
                        {"kernel", "specialised"},
                        {"precision", "fp32"}};

} // namespace

TEST(BenchBaseline, ParsesTheFlatRecordsBenchWrites)
{
    const BenchRecord r = parse_bench_record(
        "{\"device\": \"NVIDIA H100\", \"cells\": 2048000, \"fraction_of_peak\": 0.9123 }");
    ASSERT_EQ(r.size(), 3u);
    EXPECT_EQ(r.at("device"), "NVIDIA H100");
    EXPECT_EQ(r.at("cells"), "2048000");
    EXPECT_EQ(r.at("fraction_of_peak"), "0.9123");
    EXPECT_THROW(parse_bench_record("{\"a\": {\"b\": 1}}"), capflow::Error);
    EXPECT_THROW(parse_bench_record("{\"a\" 1}"), capflow::Error);
    EXPECT_THROW(parse_bench_record("{\"a\": \"open}"), capflow::Error);
    EXPECT_THROW(parse_bench_record("[1, 2]"), capflow::Error);
}

TEST(BenchBaseline, ThroughputWithinTheToleranceOfTheSameCardPasses)
{
    BenchBaseline baseline(write_baseline(), 0.05);
    std::ostringstream log;
    // 5 % of 18000 is 900: 17,200 MLUPS is 4.4 % slower, 17,000 is 5.6 % slower.
    EXPECT_TRUE(baseline.compare(h100_key, "mlups", 17200.0, true, log));
    EXPECT_FALSE(baseline.compare(h100_key, "mlups", 17000.0, true, log));
    EXPECT_TRUE(baseline.compare(h100_key, "mlups", 25000.0, true, log));
    EXPECT_EQ(baseline.n_regressions(), 1);
    EXPECT_NE(log.str().find("REGRESSION"), std::string::npos);
}

TEST(BenchBaseline, TimesAreBetterWhenLower)
{
    BenchBaseline baseline(write_baseline(), 0.05);
    std::ostringstream log;
    // Baseline 1.0e-4 s: 1.04e-4 s is 3.8 % slower, 1.06e-4 s is 5.7 % slower.
    EXPECT_TRUE(baseline.compare(h100_key, "step_s", 1.04e-4, false, log));
    EXPECT_FALSE(baseline.compare(h100_key, "step_s", 1.06e-4, false, log));
}

TEST(BenchBaseline, AnotherCardOrConfigurationHasNoBaselineAndPasses)
{
    BenchBaseline baseline(write_baseline(), 0.05);
    std::ostringstream log;
    BenchKey other = h100_key;
    other[3].second = "fp64";
    EXPECT_TRUE(baseline.compare(other, "mlups", 1.0, true, log));
    other = h100_key;
    other[0].second = "NVIDIA A100";
    EXPECT_TRUE(baseline.compare(other, "mlups", 1.0, true, log));
    EXPECT_EQ(baseline.n_regressions(), 0);
    EXPECT_NE(log.str().find("no baseline entry"), std::string::npos);
}

TEST(BenchBaseline, ARecordOlderThanTheWallStageStandsForTheRulesInTheKernel)
{
    // The baseline's records predate "wall_stage": they match "fused" and only "fused",
    // and a newer record of the separate stage is matched by its own value.
    const std::string path = write_baseline();
    std::ofstream(path, std::ios::app)
        << "{\"device\": \"NVIDIA H100 80GB HBM3\", \"diameter\": 80, \"kernel\": "
           "\"specialised\", \"precision\": \"fp32\", \"wall_stage\": \"separate\", "
           "\"mlups\": 12000.00}\n";
    BenchBaseline baseline(path, 0.05);
    std::ostringstream log;
    BenchKey fused = h100_key, separate = h100_key;
    fused.emplace_back("wall_stage", "fused");
    separate.emplace_back("wall_stage", "separate");
    EXPECT_FALSE(baseline.compare(fused, "mlups", 12500.0, true, log));   // against 18,000
    EXPECT_TRUE(baseline.compare(separate, "mlups", 12500.0, true, log)); // against 12,000
    EXPECT_FALSE(baseline.compare(separate, "mlups", 11000.0, true, log));
}

TEST(BenchBaseline, AMissingFileOrBadToleranceNamesTheOption)
{
    EXPECT_THROW(BenchBaseline("/nonexistent/baseline.jsonl", 0.05), capflow::InputError);
    EXPECT_THROW(BenchBaseline(write_baseline(), 0.0), capflow::InputError);
    EXPECT_THROW(BenchBaseline(write_baseline(), 1.5), capflow::InputError);
}
