#include "capflow/app/bench_baseline.hpp"

#include "capflow/core/error.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cctype>
#include <fstream>

namespace capflow::app {

namespace {

void skip_spaces(const std::string& s, std::size_t& i)
{
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])))
        ++i;
}

std::string quoted(const std::string& s, std::size_t& i)
{
    if (i >= s.size() || s[i] != '"')
        throw Error("bench record: expected '\"' at column " + std::to_string(i) + " of: " + s);
    const std::size_t end = s.find('"', i + 1);
    if (end == std::string::npos)
        throw Error("bench record: unterminated string in: " + s);
    std::string text = s.substr(i + 1, end - i - 1);
    i = end + 1;
    return text;
}

} // namespace

BenchRecord parse_bench_record(const std::string& line)
{
    BenchRecord record;
    std::size_t i = 0;
    skip_spaces(line, i);
    if (i >= line.size() || line[i] != '{')
        throw Error("bench record: not a JSON object: " + line);
    ++i;
    for (;;) {
        skip_spaces(line, i);
        if (i < line.size() && line[i] == '}')
            return record;
        const std::string key = quoted(line, i);
        skip_spaces(line, i);
        if (i >= line.size() || line[i] != ':')
            throw Error("bench record: expected ':' after \"" + key + "\" in: " + line);
        ++i;
        skip_spaces(line, i);
        std::string value;
        if (i < line.size() && line[i] == '"') {
            value = quoted(line, i);
        } else {
            const std::size_t end = line.find_first_of(",}", i);
            if (end == std::string::npos)
                throw Error("bench record: unterminated object: " + line);
            value = line.substr(i, end - i);
            while (!value.empty() && std::isspace(static_cast<unsigned char>(value.back())))
                value.pop_back();
            if (value.empty() || value[0] == '{' || value[0] == '[')
                throw Error("bench record: \"" + key + "\" is not a flat value in: " + line);
            i = end;
        }
        record[key] = value;
        skip_spaces(line, i);
        if (i < line.size() && line[i] == ',')
            ++i;
        else if (i >= line.size() || line[i] != '}')
            throw Error("bench record: expected ',' or '}' after \"" + key + "\" in: " + line);
    }
}

BenchBaseline::BenchBaseline(const std::string& path, double tolerance) : m_tolerance(tolerance)
{
    if (!(tolerance > 0.0 && tolerance < 1.0))
        throw InputError("--check-tolerance",
                         "must lie in (0, 1), got " + std::to_string(tolerance));
    std::ifstream in(path);
    if (!in)
        throw InputError("--check", "cannot read the baseline file '" + path + "'");
    std::string line;
    while (std::getline(in, line))
        if (line.find_first_not_of(" \t\r") != std::string::npos)
            m_records.push_back(parse_bench_record(line));
}

namespace {

/// Fields that `bench --json` gained later, with the value a record written before
/// stands for: such a record still matches a key of that value.
const std::map<std::string, std::string> value_of_older_records = {{"wall_stage", "fused"}};

bool field_matches(const BenchRecord& r, const std::string& field, const std::string& value)
{
    const auto it = r.find(field);
    if (it != r.end())
        return it->second == value;
    const auto implied = value_of_older_records.find(field);
    return implied != value_of_older_records.end() && implied->second == value;
}

} // namespace

bool BenchBaseline::compare(const BenchKey& key, const std::string& metric, double measured,
                            bool higher_is_better, std::ostream& out)
{
    const BenchRecord* match = nullptr;
    for (const BenchRecord& r : m_records) {
        bool same = r.count(metric) > 0;
        for (const auto& [field, value] : key)
            same = same && field_matches(r, field, value);
        if (same) {
            match = &r;
            break;
        }
    }
    std::string label;
    for (const auto& [field, value] : key)
        if (field != "device")
            label += (label.empty() ? "" : " ") + value;
    if (!match) {
        fmt::print(out, "check {:<40} {} = {:.4g}: no baseline entry for this card\n", label,
                   metric, measured);
        return true;
    }
    const double reference = std::stod(match->at(metric));
    // ratio > 1 is better than the baseline.
    const double ratio = higher_is_better ? measured / reference : reference / measured;
    const bool ok = ratio >= 1.0 - m_tolerance;
    fmt::print(out, "check {:<40} {} = {:.4g} against {:.4g}: {:+.1f}% {}\n", label, metric,
               measured, reference, 100.0 * (ratio - 1.0), ok ? "ok" : "REGRESSION");
    if (!ok)
        ++m_regressions;
    return ok;
}

} // namespace capflow::app
