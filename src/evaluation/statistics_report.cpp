#include "reflection_classifier/evaluation/statistics_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

namespace reflection_classifier {
namespace evaluation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "0.93 (1234)", or "-" for a bin without enough samples.
std::string cell(double value, size_t count, double scale, const char* format) {
  if (std::isnan(value) || count < kMinReportedSamples) return "-";
  char text[64];
  std::snprintf(text, sizeof(text), format, scale * value, count);
  return text;
}

double echoShare(const SensorStatistics& s, size_t echoes) {
  return s.beams() ? static_cast<double>(s.echoHistogram()[echoes]) / s.beams() : kNaN;
}

}  // namespace

std::vector<StatisticRow> statisticRows(const SensorStatistics& s) {
  std::vector<StatisticRow> rows;
  const Bins& incidence = incidenceBins();
  const Bins& range = rangeBins();
  for (size_t b = 0; b < incidence.size(); ++b) {
    const ReturnShare& share = s.returnShareByIncidence()[b];
    rows.push_back(
        {"return_share_by_incidence_deg", incidence.label(b), share.share(), share.expected});
  }
  for (size_t b = 0; b < range.size(); ++b) {
    const ReturnShare& share = s.returnShareByRange()[b];
    rows.push_back({"return_share_by_range_m", range.label(b), share.share(), share.expected});
  }
  for (size_t b = 0; b < range.size(); ++b) {
    const RangeNoise noise = s.rangeNoise(b);
    rows.push_back({"range_noise_std_m_by_range_m", range.label(b), noise.std, noise.count});
    rows.push_back({"range_noise_robust_m_by_range_m", range.label(b), noise.robust, noise.count});
  }
  const auto addSpread = [&rows](const std::string& axis, const std::string& bin,
                                 const Spread& spread) {
    rows.push_back({"intensity_q1_by_" + axis, bin, spread.q1, spread.count});
    rows.push_back({"intensity_median_by_" + axis, bin, spread.median, spread.count});
    rows.push_back({"intensity_q3_by_" + axis, bin, spread.q3, spread.count});
  };
  for (size_t b = 0; b < range.size(); ++b)
    addSpread("range_m", range.label(b), s.intensityByRange(b));
  for (size_t b = 0; b < incidence.size(); ++b)
    addSpread("incidence_deg", incidence.label(b), s.intensityByIncidence(b));
  const IntensityLaw law = s.intensityLaw();
  const std::string law_bin =
      std::to_string(int(kLawMinRange)) + "-" + std::to_string(int(kLawMaxRange));
  rows.push_back({"intensity_law_range_exponent", law_bin, law.range_exponent, law.count});
  rows.push_back({"intensity_law_cos_exponent", law_bin, law.cos_exponent, law.count});
  rows.push_back({"mixed_pixel_share", "all", s.mixedPixelShare(), s.depthEdges()});
  for (size_t e = 0; e < 4; ++e)
    rows.push_back({"echoes_per_beam", e == 3 ? "3+" : std::to_string(e), echoShare(s, e),
                    s.echoHistogram()[e]});
  return rows;
}

bool writeStatisticsCsv(const SensorStatistics& statistics, const std::string& path) {
  std::ofstream out(path);
  if (!out) return false;
  out << "statistic,bin,value,count\n";
  char value[32];
  for (const StatisticRow& row : statisticRows(statistics)) {
    value[0] = '\0';
    if (!std::isnan(row.value)) std::snprintf(value, sizeof(value), "%.6g", row.value);
    out << row.statistic << ',' << row.bin << ',' << value << ',' << row.count << '\n';
  }
  return static_cast<bool>(out);
}

std::string statisticsTable(const SensorStatistics& a, const SensorStatistics* b) {
  std::string table;
  const auto row = [&](const std::string& bin, const std::string& first,
                       const std::string& second) {
    char line[160];
    std::snprintf(line, sizeof(line), "  %-8s %-24s %s\n", bin.c_str(), first.c_str(),
                  b ? second.c_str() : "");
    table += line;
  };
  const Bins& incidence = incidenceBins();
  const Bins& range = rangeBins();
  table += "return share of diffuse surfaces (expected beams)\n";
  row("deg", "first", "second");
  for (size_t k = 0; k < incidence.size(); ++k) {
    const ReturnShare& x = a.returnShareByIncidence()[k];
    const ReturnShare y = b ? b->returnShareByIncidence()[k] : ReturnShare();
    row(incidence.label(k), cell(x.share(), x.expected, 1.0, "%.3f (%zu)"),
        cell(y.share(), y.expected, 1.0, "%.3f (%zu)"));
  }
  row("m", "first", "second");
  for (size_t k = 0; k < range.size(); ++k) {
    const ReturnShare& x = a.returnShareByRange()[k];
    const ReturnShare y = b ? b->returnShareByRange()[k] : ReturnShare();
    row(range.label(k), cell(x.share(), x.expected, 1.0, "%.3f (%zu)"),
        cell(y.share(), y.expected, 1.0, "%.3f (%zu)"));
  }
  table += "range noise along the beam, incidence < 60 deg: std, robust [cm] (samples)\n";
  row("m", "first", "second");
  for (size_t k = 0; k < range.size(); ++k) {
    const RangeNoise x = a.rangeNoise(k);
    const RangeNoise y = b ? b->rangeNoise(k) : RangeNoise();
    const auto noise = [](const RangeNoise& n) {
      const std::string std_cell = cell(n.std, n.count, 100.0, "%.2f (%zu)");
      if (std_cell == "-") return std_cell;
      char text[64];
      std::snprintf(text, sizeof(text), "%.2f %.2f (%zu)", 100.0 * n.std, 100.0 * n.robust,
                    n.count);
      return std::string(text);
    };
    row(range.label(k), noise(x), noise(y));
  }
  table += "intensity of diffuse returns: median, quartiles (samples)\n";
  const auto spread = [](const Spread& s) {
    if (std::isnan(s.median) || s.count < kMinReportedSamples) return std::string("-");
    char text[64];
    std::snprintf(text, sizeof(text), "%.0f [%.0f %.0f] (%zu)", s.median, s.q1, s.q3, s.count);
    return std::string(text);
  };
  row("deg", "first", "second");
  for (size_t k = 0; k < incidence.size(); ++k)
    row(incidence.label(k), spread(a.intensityByIncidence(k)),
        b ? spread(b->intensityByIncidence(k)) : "");
  row("m", "first", "second");
  for (size_t k = 0; k < range.size(); ++k)
    row(range.label(k), spread(a.intensityByRange(k)), b ? spread(b->intensityByRange(k)) : "");
  table += "intensity law I ~ s^a cos^b over 1-10 m: a, b (returns)\n";
  const auto law = [](const SensorStatistics& s) {
    const IntensityLaw l = s.intensityLaw();
    if (std::isnan(l.range_exponent)) return std::string("-");
    char text[64];
    std::snprintf(text, sizeof(text), "%.2f, %.2f (%zu)", l.range_exponent, l.cos_exponent,
                  l.count);
    return std::string(text);
  };
  row("", law(a), b ? law(*b) : "");
  table += "mixed pixels at depth edges: share (edges)\n";
  row("", cell(a.mixedPixelShare(), a.depthEdges(), 1.0, "%.3f (%zu)"),
      b ? cell(b->mixedPixelShare(), b->depthEdges(), 1.0, "%.3f (%zu)") : "");
  table += "beams with 0/1/2/3+ measured returns: share (beams)\n";
  for (size_t e = 0; e < 4; ++e) {
    const auto share = [e](const SensorStatistics& s) {
      char text[64];
      std::snprintf(text, sizeof(text), "%.5f (%zu)", echoShare(s, e), s.echoHistogram()[e]);
      return std::string(text);
    };
    row(e == 3 ? "3+" : std::to_string(e), share(a), b ? share(*b) : "");
  }
  return table;
}

}  // namespace evaluation
}  // namespace reflection_classifier
