#include "reflection_classifier/evaluation/statistics_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "reflection_classifier/evaluation/statistics_report.h"

namespace reflection_classifier {
namespace evaluation {

namespace {

constexpr int kPanelWidth = 520;
constexpr int kPanelHeight = 380;
constexpr int kHeaderHeight = 60;  // a legend line per recording
// Plot area inside a panel: room for the title above and the tick labels left and below.
constexpr int kMarginLeft = 70, kMarginRight = 16, kMarginTop = 44, kMarginBottom = 56;
const cv::Scalar kFirstColour(200, 90, 20);   // blue (BGR)
const cv::Scalar kSecondColour(0, 130, 255);  // orange
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Axis {
  double lo = 0.0, hi = 1.0;
  bool log = false;  // decades; lo and hi are then log10 of the values
  std::vector<std::pair<double, std::string>> ticks;
  std::string label;
};

struct Curve {
  std::vector<double> x, y;  // NaN y breaks the line
  cv::Scalar colour;
  int thickness = 2;
  bool bars = false;
  double bar_offset = 0.0;  // in x units, so two recordings' bars stand side by side
};

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", v);
  return text;
}

// About five round ticks over [lo, hi].
std::vector<std::pair<double, std::string>> niceTicks(double lo, double hi) {
  const double raw = (hi - lo) / 5.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= raw) {
      step = m * decade;
      break;
    }
  std::vector<std::pair<double, std::string>> ticks;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    ticks.push_back({v, number(std::abs(v) < 1e-12 * step ? 0.0 : v)});
  return ticks;
}

void text(cv::Mat& image, const std::string& s, cv::Point at, double scale = 0.42,
          const cv::Scalar& colour = kInk) {
  cv::putText(image, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

int textWidth(const std::string& s, double scale = 0.42) {
  int baseline = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
}

void drawPanel(cv::Mat& image, cv::Point origin, const std::string& title, const Axis& x,
               const Axis& y, const std::vector<Curve>& curves) {
  const cv::Rect plot(origin.x + kMarginLeft, origin.y + kMarginTop,
                      kPanelWidth - kMarginLeft - kMarginRight,
                      kPanelHeight - kMarginTop - kMarginBottom);
  const auto px = [&](double v) {
    return plot.x + static_cast<int>(std::lround((v - x.lo) / (x.hi - x.lo) * plot.width));
  };
  const auto py = [&](double v) {
    if (y.log) v = v > 0 ? std::log10(v) : y.lo;
    v = std::clamp(v, y.lo, y.hi);
    return plot.y + plot.height -
           static_cast<int>(std::lround((v - y.lo) / (y.hi - y.lo) * plot.height));
  };
  text(image, title, {origin.x + kMarginLeft, origin.y + 18}, 0.5);
  for (const auto& tick : y.ticks) {
    const int row =
        plot.y + plot.height -
        static_cast<int>(std::lround((tick.first - y.lo) / (y.hi - y.lo) * plot.height));
    cv::line(image, {plot.x, row}, {plot.x + plot.width, row}, kGrid, 1);
    text(image, tick.second, {plot.x - 6 - textWidth(tick.second), row + 4});
  }
  for (const auto& tick : x.ticks) {
    const int column = px(tick.first);
    cv::line(image, {column, plot.y}, {column, plot.y + plot.height}, kGrid, 1);
    text(image, tick.second, {column - textWidth(tick.second) / 2, plot.y + plot.height + 16});
  }
  cv::rectangle(image, plot, kInk, 1);
  text(image, x.label, {plot.x + (plot.width - textWidth(x.label)) / 2, plot.y + plot.height + 38});
  // The y label stands above the axis: OpenCV draws no rotated text.
  text(image, y.label, {plot.x, plot.y - 6}, 0.38);
  for (const Curve& curve : curves) {
    cv::Point previous;
    bool drawn = false;
    for (size_t k = 0; k < curve.x.size(); ++k) {
      if (std::isnan(curve.y[k])) {
        drawn = false;
        continue;
      }
      if (curve.bars) {
        const double half = 0.15 * (x.hi - x.lo) / std::max<size_t>(curve.x.size(), 1);
        const double centre = curve.x[k] + curve.bar_offset;
        cv::rectangle(image, {px(centre - half), py(curve.y[k])},
                      {px(centre + half), plot.y + plot.height}, curve.colour, cv::FILLED);
        continue;
      }
      const cv::Point p(px(curve.x[k]), py(curve.y[k]));
      if (drawn) cv::line(image, previous, p, curve.colour, curve.thickness, cv::LINE_AA);
      cv::circle(image, p, 3, curve.colour, cv::FILLED, cv::LINE_AA);
      previous = p;
      drawn = true;
    }
  }
}

// One curve per recording of `value(statistics, bin)` over `bins` bins plotted at x = bin
// position `at(bin)`; bins with fewer than kMinReportedSamples samples left out.
using BinValue = std::function<std::pair<double, size_t>(const SensorStatistics&, size_t)>;
std::vector<Curve> curvesOf(const std::vector<const SensorStatistics*>& recordings, size_t bins,
                            const std::function<double(size_t)>& at, const BinValue& value,
                            int thickness = 2) {
  std::vector<Curve> curves;
  for (size_t r = 0; r < recordings.size(); ++r) {
    Curve curve;
    curve.colour = r == 0 ? kFirstColour : kSecondColour;
    curve.thickness = thickness;
    for (size_t b = 0; b < bins; ++b) {
      const auto v = value(*recordings[r], b);
      curve.x.push_back(at(b));
      curve.y.push_back(v.second >= kMinReportedSamples ? v.first : kNaN);
    }
    curves.push_back(curve);
  }
  return curves;
}

double largest(const std::vector<Curve>& curves, double at_least) {
  double top = at_least;
  for (const Curve& c : curves)
    for (double v : c.y)
      if (!std::isnan(v)) top = std::max(top, v);
  return top;
}

// Range bins are uneven: they stand evenly along the axis, each edge labelled.
Axis rangeAxis() {
  Axis axis;
  const Bins& bins = rangeBins();
  axis.lo = 0.0;
  axis.hi = static_cast<double>(bins.size());
  for (size_t b = 0; b <= bins.size(); ++b)
    axis.ticks.push_back({double(b), number(bins.edges[b])});
  axis.label = "range [m]";
  return axis;
}

Axis incidenceAxis() {
  Axis axis;
  axis.lo = 0.0;
  axis.hi = 90.0;
  for (int deg = 0; deg <= 90; deg += 15) axis.ticks.push_back({double(deg), number(deg)});
  axis.label = "incidence [deg]";
  return axis;
}

Axis valueAxis(double top, const std::string& label) {
  Axis axis;
  axis.hi = top * 1.05;
  axis.ticks = niceTicks(0.0, axis.hi);
  axis.label = label;
  return axis;
}

}  // namespace

bool writeStatisticsPlot(const SensorStatistics& first, const std::string& first_name,
                         const SensorStatistics* second, const std::string& second_name,
                         const std::string& path) {
  std::vector<const SensorStatistics*> recordings{&first};
  if (second) recordings.push_back(second);
  cv::Mat image(kHeaderHeight + 2 * kPanelHeight, 3 * kPanelWidth, CV_8UC3,
                cv::Scalar(255, 255, 255));
  const auto panel = [](int column, int row) {
    return cv::Point(column * kPanelWidth, kHeaderHeight + row * kPanelHeight);
  };
  const auto incidenceAt = [](size_t b) { return incidenceBins().centre(b); };
  const auto rangeAt = [](size_t b) { return b + 0.5; };

  // Header: a legend line per recording with its mixed-pixel share and intensity law.
  for (size_t r = 0; r < recordings.size(); ++r) {
    const SensorStatistics& s = *recordings[r];
    const IntensityLaw law = s.intensityLaw();
    char line[256];
    std::snprintf(line, sizeof(line),
                  "%s: %zu scans, mixed pixels at %zu depth edges %.1f %%, intensity ~ "
                  "range^%.2f cos^%.2f",
                  (r == 0 ? first_name : second_name).c_str(), s.scans(), s.depthEdges(),
                  100.0 * s.mixedPixelShare(), law.range_exponent, law.cos_exponent);
    const int y = 20 + 24 * static_cast<int>(r);
    cv::line(image, {16, y}, {46, y}, r == 0 ? kFirstColour : kSecondColour, 3);
    text(image, line, {54, y + 5}, 0.5);
  }

  Axis share = valueAxis(1.0 / 1.05, "share of expected beams returned");
  share.ticks = niceTicks(0.0, 1.0);
  share.hi = 1.0;
  drawPanel(image, panel(0, 0), "Return share against incidence (diffuse surfaces)",
            incidenceAxis(), share,
            curvesOf(recordings, incidenceBins().size(), incidenceAt,
                     [](const SensorStatistics& s, size_t b) {
                       const ReturnShare& v = s.returnShareByIncidence()[b];
                       return std::make_pair(v.share(), v.expected);
                     }));
  drawPanel(
      image, panel(1, 0), "Return share against range (diffuse surfaces)", rangeAxis(), share,
      curvesOf(recordings, rangeBins().size(), rangeAt, [](const SensorStatistics& s, size_t b) {
        const ReturnShare& v = s.returnShareByRange()[b];
        return std::make_pair(v.share(), v.expected);
      }));

  std::vector<Curve> noise =
      curvesOf(recordings, rangeBins().size(), rangeAt, [](const SensorStatistics& s, size_t b) {
        const RangeNoise n = s.rangeNoise(b);
        return std::make_pair(100.0 * n.std, n.count);
      });
  drawPanel(image, panel(2, 0), "Range noise along the beam (std, incidence < 60 deg)", rangeAxis(),
            valueAxis(largest(noise, 1.0), "noise [cm]"), noise);

  // Intensity: the median thick, the quartiles thin.
  const auto spreadCurves = [&](size_t bins, const std::function<double(size_t)>& at,
                                const std::function<Spread(const SensorStatistics&, size_t)>& of) {
    std::vector<Curve> curves;
    for (int q = 0; q < 3; ++q)
      for (Curve& c : curvesOf(
               recordings, bins, at,
               [&](const SensorStatistics&s, size_t b) {
                 const Spread v = of(s, b);
                 return std::make_pair(q == 0 ? v.q1 : q == 1 ? v.median : v.q3, v.count);
               },
               q == 1 ? 2 : 1))
        curves.push_back(c);
    return curves;
  };
  std::vector<Curve> by_range =
      spreadCurves(rangeBins().size(), rangeAt,
                   [](const SensorStatistics& s, size_t b) { return s.intensityByRange(b); });
  drawPanel(image, panel(0, 1), "Intensity against range (median, quartiles)", rangeAxis(),
            valueAxis(largest(by_range, 1.0), "intensity"), by_range);
  std::vector<Curve> by_incidence =
      spreadCurves(incidenceBins().size(), incidenceAt,
                   [](const SensorStatistics& s, size_t b) { return s.intensityByIncidence(b); });
  drawPanel(image, panel(1, 1), "Intensity against incidence (median, quartiles)", incidenceAxis(),
            valueAxis(largest(by_incidence, 1.0), "intensity"), by_incidence);

  // Echoes per beam on a log scale: the second and third echoes are rare but telling.
  Axis echoes_x;
  echoes_x.lo = -0.5;
  echoes_x.hi = 3.5;
  for (int e = 0; e < 4; ++e) echoes_x.ticks.push_back({double(e), e == 3 ? "3+" : number(e)});
  echoes_x.label = "measured returns per beam";
  Axis echoes_y;
  echoes_y.log = true;
  echoes_y.lo = -5.0;
  echoes_y.hi = 0.0;
  for (int d = -5; d <= 0; ++d) echoes_y.ticks.push_back({double(d), "1e" + number(d)});
  echoes_y.label = "share of beams";
  std::vector<Curve> echoes;
  for (size_t r = 0; r < recordings.size(); ++r) {
    Curve c;
    c.colour = r == 0 ? kFirstColour : kSecondColour;
    c.bars = true;
    c.bar_offset = recordings.size() == 1 ? 0.0 : (r == 0 ? -0.2 : 0.2);
    for (size_t e = 0; e < 4; ++e) {
      const SensorStatistics& s = *recordings[r];
      const double v = s.beams() ? double(s.echoHistogram()[e]) / s.beams() : 0.0;
      c.x.push_back(double(e));
      c.y.push_back(v > 0 ? v : kNaN);
    }
    echoes.push_back(c);
  }
  drawPanel(image, panel(2, 1), "Echoes per beam", echoes_x, echoes_y, echoes);
  return cv::imwrite(path, image);
}

}  // namespace evaluation
}  // namespace reflection_classifier
