#pragma once
/// The regression guard of `capflow bench --check`: the JSON lines that `bench --json`
/// writes, read back as a stored baseline, and the comparison of a new measurement
/// with the baseline entry of the same card and configuration.

#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace capflow::app {

/// The flat fields of one JSON line of `capflow bench --json`, values as text.
using BenchRecord = std::map<std::string, std::string>;
/// The fields that identify a configuration (card, lattice, kernel, ...), in print order.
using BenchKey = std::vector<std::pair<std::string, std::string>>;

/// Parses one flat JSON object ({"key": "text", "key": 1.5, ...}); throws Error on
/// anything else (nesting, a missing colon, an unterminated string).
BenchRecord parse_bench_record(const std::string& line);

class BenchBaseline {
public:
    /// Reads every non-empty line of `path`; throws InputError("--check") if it cannot.
    BenchBaseline(const std::string& path, double tolerance);

    /// Compares `measured` (field `metric` of the new record) with the first baseline
    /// record that agrees with `key` in every field of `key`; higher is better for
    /// throughput (MLUPS), lower for times. Prints one line; returns false if the new
    /// value is worse than the baseline by more than the tolerance. No matching record
    /// is reported and passes: a new card or configuration has no baseline yet.
    bool compare(const BenchKey& key, const std::string& metric, double measured,
                 bool higher_is_better, std::ostream& out);

    /// Comparisons that were worse than the tolerance allows.
    int n_regressions() const { return m_regressions; }

private:
    std::vector<BenchRecord> m_records;
    double m_tolerance;
    int m_regressions = 0;
};

} // namespace capflow::app
