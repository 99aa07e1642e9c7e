#include "app/tofcli/sweep_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

namespace tofcli {
namespace {

using tof::forest::SweepPoint;
using tof::forest::SweepResult;

struct Colour {
  int r, g, b;
};
enum class Anchor { Start, Middle, End };

/// What a plot is drawn with: SVG text or an OpenCV image, the same calls.
class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void line(double x1, double y1, double x2, double y2, Colour c, double width) = 0;
  virtual void rect(double x, double y, double w, double h, Colour fill, Colour stroke) = 0;
  virtual void circle(double x, double y, double r, Colour c) = 0;
  /// (x, y) is the baseline's start, middle or end.
  virtual void text(double x, double y, const std::string& s, double size, Anchor a, Colour c) = 0;
};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string hex(Colour c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c.r, c.g, c.b);
  return b;
}

std::string escapeXml(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

class SvgCanvas : public Canvas {
 public:
  SvgCanvas(int w, int h) : w_(w), h_(h) {}
  void line(double x1, double y1, double x2, double y2, Colour c, double width) override {
    body_ << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2) << "\" y2=\"" << num(y2) << "\" stroke=\""
          << hex(c) << "\" stroke-width=\"" << num(width) << "\"/>\n";
  }
  void rect(double x, double y, double w, double h, Colour fill, Colour stroke) override {
    body_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w) << "\" height=\"" << num(h) << "\" fill=\""
          << hex(fill) << "\" stroke=\"" << hex(stroke) << "\"/>\n";
  }
  void circle(double x, double y, double r, Colour c) override {
    body_ << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(r) << "\" fill=\"" << hex(c) << "\"/>\n";
  }
  void text(double x, double y, const std::string& s, double size, Anchor a, Colour c) override {
    body_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-size=\"" << num(size) << "\" text-anchor=\""
          << (a == Anchor::Start ? "start" : a == Anchor::Middle ? "middle" : "end") << "\" fill=\"" << hex(c) << "\">"
          << escapeXml(s) << "</text>\n";
  }
  std::string document() const {
    std::ostringstream o;
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w_ << "\" height=\"" << h_
      << "\" viewBox=\"0 0 " << w_ << ' ' << h_ << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
      << body_.str() << "</svg>\n";
    return o.str();
  }

 private:
  int w_, h_;
  std::ostringstream body_;
};

class ImageCanvas : public Canvas {
 public:
  ImageCanvas(int w, int h) : image_(h, w, CV_8UC3, cv::Scalar(255, 255, 255)) {}
  void line(double x1, double y1, double x2, double y2, Colour c, double width) override {
    cv::line(image_, pt(x1, y1), pt(x2, y2), bgr(c), std::max(1, static_cast<int>(std::lround(width))), cv::LINE_AA);
  }
  void rect(double x, double y, double w, double h, Colour fill, Colour stroke) override {
    cv::rectangle(image_, pt(x, y), pt(x + w, y + h), bgr(fill), cv::FILLED);
    cv::rectangle(image_, pt(x, y), pt(x + w, y + h), bgr(stroke), 1);
  }
  void circle(double x, double y, double r, Colour c) override {
    cv::circle(image_, pt(x, y), std::max(1, static_cast<int>(std::lround(r))), bgr(c), cv::FILLED, cv::LINE_AA);
  }
  void text(double x, double y, const std::string& s, double size, Anchor a, Colour c) override {
    const double scale = size / 30.0;
    int baseline = 0;
    const cv::Size ts = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    const double dx = a == Anchor::Start ? 0 : a == Anchor::Middle ? ts.width / 2.0 : ts.width;
    cv::putText(image_, s, pt(x - dx, y), cv::FONT_HERSHEY_SIMPLEX, scale, bgr(c), 1, cv::LINE_AA);
  }
  const cv::Mat& image() const { return image_; }

 private:
  static cv::Point pt(double x, double y) { return {static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y))}; }
  static cv::Scalar bgr(Colour c) { return {static_cast<double>(c.b), static_cast<double>(c.g), static_cast<double>(c.r)}; }
  cv::Mat image_;
};

const Colour kBlack{0, 0, 0}, kGrey{150, 150, 150}, kLight{225, 225, 225}, kText{40, 40, 40};

std::string label(double v) {
  char b[32];
  if (std::fabs(v) >= 100 || v == std::floor(v)) std::snprintf(b, sizeof b, "%.0f", v);
  else if (std::fabs(v) >= 1) std::snprintf(b, sizeof b, "%.2g", v);
  else std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

/// A step of 1, 2 or 5 times a power of ten giving about `ticks` intervals up to `top`.
double niceStep(double top, int ticks) {
  const double raw = top / ticks, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::string heldOutWords(const SweepResult& r) {
  return std::to_string(r.trainingFrames) + " training frame(s), " + std::to_string(r.heldOutFrames) + " held out (" + r.heldOutRule +
         ")" + (r.cancelled ? ", cancelled: finished points only" : "");
}

struct Series {
  std::string name;
  Colour colour;
  double (*value)(const SweepPoint&);
};

void drawLines(Canvas& c, const SweepResult& r) {
  const auto& axis = r.spec.axes[0];
  const auto points = r.inSpecOrder();
  const bool numeric = axis.numeric();
  const std::vector<double> xs = axis.numbers();
  double lo = 0, hi = 1;
  if (numeric) {
    lo = *std::min_element(xs.begin(), xs.end()), hi = *std::max_element(xs.begin(), xs.end());
    if (hi <= lo) lo -= 1, hi += 1;
  }
  const double left = 80, width = 640;
  const int n = static_cast<int>(axis.values.size());
  auto xOf = [&](int valueIndex) {
    if (!numeric) return left + width * (valueIndex + 0.5) / n;
    const double pad = 0.04 * width;
    return left + pad + (width - 2 * pad) * (xs[static_cast<size_t>(valueIndex)] - lo) / (hi - lo);
  };
  c.text(left, 28, "Sweep of " + axis.parameter + ": " + heldOutWords(r), 15, Anchor::Start, kText);

  auto panel = [&](double top, double height, const std::string& title, double yMax, const std::vector<Series>& series, bool legend) {
    const double step = niceStep(yMax, 4);
    yMax = std::max(step, std::ceil(yMax / step - 1e-9) * step);
    auto yOf = [&](double v) { return top + height * (1 - v / yMax); };
    c.rect(left, top, width, height, {255, 255, 255}, kGrey);
    for (double v = 0; v <= yMax + 1e-9; v += step) {
      c.line(left, yOf(v), left + width, yOf(v), kLight, 1);
      c.text(left - 6, yOf(v) + 4, label(v), 11, Anchor::End, kText);
    }
    c.text(left - 62, top - 14, title, 12, Anchor::Start, kText);
    for (int i = 0; i < n; ++i) {
      c.line(xOf(i), top + height, xOf(i), top + height + 4, kGrey, 1);
      c.text(xOf(i), top + height + 17, axis.values[static_cast<size_t>(i)], 11, Anchor::Middle, kText);
    }
    c.text(left + width / 2, top + height + 33, axis.parameter, 12, Anchor::Middle, kText);
    for (size_t k = 0; k < series.size(); ++k) {
      const Series& s = series[k];
      double px = NAN, py = NAN;
      for (const SweepPoint* p : points) {
        const double v = s.value(*p);
        if (!std::isfinite(v)) continue;
        const double x = xOf(p->index), y = yOf(std::min(v, yMax));
        if (std::isfinite(px)) c.line(px, py, x, y, s.colour, 2);
        c.circle(x, y, 3.5, s.colour);
        px = x, py = y;
      }
      if (legend) {
        const double ly = top + 14 + 20 * static_cast<double>(k);
        c.line(left + width + 16, ly - 4, left + width + 40, ly - 4, s.colour, 2);
        c.circle(left + width + 28, ly - 4, 3.5, s.colour);
        c.text(left + width + 46, ly, s.name, 12, Anchor::Start, kText);
      }
    }
  };
  const std::vector<Series> accuracy = {
      {"global", {31, 119, 180}, [](const SweepPoint& p) { return p.metrics.globalAccuracy; }},
      {"class average", {214, 39, 40}, [](const SweepPoint& p) { return p.metrics.averageAccuracy; }},
      {"global w/o bg", {23, 190, 207}, [](const SweepPoint& p) { return p.metrics.globalAccuracyNoBackground; }},
      {"class avg w/o bg", {255, 127, 14}, [](const SweepPoint& p) { return p.metrics.averageAccuracyNoBackground; }},
      {"mean IoU", {44, 160, 44}, [](const SweepPoint& p) { return p.metrics.meanIou; }},
  };
  panel(60, 280, "accuracy (held out)", 1.0, accuracy, true);
  double trainMax = 0, predictMax = 0;
  for (const SweepPoint* p : points) trainMax = std::max(trainMax, p->trainSeconds), predictMax = std::max(predictMax, p->predictMsPerFrame);
  panel(420, 130, "training (s)", std::max(trainMax * 1.1, 1e-3), {{"training", {148, 103, 189}, [](const SweepPoint& p) { return p.trainSeconds; }}}, false);
  panel(630, 130, "prediction (ms per frame)", std::max(predictMax * 1.1, 1e-3),
        {{"prediction", {140, 86, 75}, [](const SweepPoint& p) { return p.predictMsPerFrame; }}}, false);
}

/// Viridis at a few stops, interpolated.
Colour viridis(double t) {
  static const Colour stops[] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  const Colour a = stops[i], b = stops[i + 1];
  return {static_cast<int>(std::lround(a.r + f * (b.r - a.r))), static_cast<int>(std::lround(a.g + f * (b.g - a.g))),
          static_cast<int>(std::lround(a.b + f * (b.b - a.b)))};
}

void drawHeatMap(Canvas& c, const SweepResult& r) {
  const auto& ax = r.spec.axes[0];  // columns
  const auto& ay = r.spec.axes[1];  // rows
  const int nx = static_cast<int>(ax.values.size()), ny = static_cast<int>(ay.values.size());
  const double left = 140, top = 70, width = 600, height = std::min(500.0, std::max(120.0, 40.0 * ny));
  const double cw = width / nx, ch = height / ny;
  double lo = 1, hi = 0;
  for (const SweepPoint& p : r.points)
    if (std::isfinite(p.metrics.averageAccuracy)) lo = std::min(lo, p.metrics.averageAccuracy), hi = std::max(hi, p.metrics.averageAccuracy);
  if (hi < lo) lo = 0, hi = 1;
  if (hi - lo < 1e-6) lo = std::max(0.0, lo - 0.01), hi = std::min(1.0, hi + 0.01);
  c.text(left - 120, 28, "Class-average accuracy (held out) by " + ax.parameter + " and " + ay.parameter, 15, Anchor::Start, kText);
  c.text(left - 120, 48, heldOutWords(r), 12, Anchor::Start, kText);
  std::vector<const SweepPoint*> at(static_cast<size_t>(nx * ny), nullptr);
  for (const SweepPoint& p : r.points) at[static_cast<size_t>(p.index)] = &p;
  const double font = std::clamp(std::min(ch * 0.4, cw * 0.22), 7.0, 14.0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const SweepPoint* p = at[static_cast<size_t>(i * ny + j)];
      const double x = left + i * cw, y = top + (ny - 1 - j) * ch;  // the second axis's first value at the bottom
      if (!p || !std::isfinite(p->metrics.averageAccuracy)) {
        c.rect(x, y, cw, ch, kLight, {255, 255, 255});
        c.text(x + cw / 2, y + ch / 2 + font / 3, "-", font, Anchor::Middle, kText);
        continue;
      }
      const double t = (p->metrics.averageAccuracy - lo) / (hi - lo);
      c.rect(x, y, cw, ch, viridis(t), {255, 255, 255});
      char b[16];
      std::snprintf(b, sizeof b, "%.3f", p->metrics.averageAccuracy);
      c.text(x + cw / 2, y + ch / 2 + font / 3, b, font, Anchor::Middle, t > 0.6 ? kBlack : Colour{255, 255, 255});
    }
  for (int i = 0; i < nx; ++i) c.text(left + (i + 0.5) * cw, top + height + 18, ax.values[static_cast<size_t>(i)], 11, Anchor::Middle, kText);
  for (int j = 0; j < ny; ++j)
    c.text(left - 8, top + (ny - 1 - j + 0.5) * ch + 4, ay.values[static_cast<size_t>(j)], 11, Anchor::End, kText);
  c.text(left + width / 2, top + height + 38, ax.parameter, 12, Anchor::Middle, kText);
  c.text(left - 8, top - 8, ay.parameter, 12, Anchor::End, kText);
  // The colour scale.
  const double bx = left + width + 30, bw = 20;
  for (int k = 0; k < 50; ++k) c.rect(bx, top + height * (1 - (k + 1) / 50.0), bw, height / 50.0, viridis((k + 0.5) / 50), viridis((k + 0.5) / 50));
  for (auto [x1, y1, x2, y2] : {std::array<double, 4>{bx, top, bx + bw, top}, {bx + bw, top, bx + bw, top + height},
                                 {bx, top + height, bx + bw, top + height}, {bx, top, bx, top + height}})
    c.line(x1, y1, x2, y2, kGrey, 1);
  char b[16];
  std::snprintf(b, sizeof b, "%.3f", hi);
  c.text(bx + bw + 6, top + 10, b, 11, Anchor::Start, kText);
  std::snprintf(b, sizeof b, "%.3f", lo);
  c.text(bx + bw + 6, top + height, b, 11, Anchor::Start, kText);
}

cv::Size plotSize(const SweepResult& r) {
  if (r.spec.axes.size() == 1) return {960, 800};
  const int ny = static_cast<int>(r.spec.axes[1].values.size());
  return {960, static_cast<int>(70 + std::min(500.0, std::max(120.0, 40.0 * ny)) + 60)};
}

void draw(Canvas& c, const SweepResult& r) {
  if (r.spec.axes.size() == 1) drawLines(c, r);
  else drawHeatMap(c, r);
}

}  // namespace

std::string sweepPlotSvg(const SweepResult& result) {
  const cv::Size s = plotSize(result);
  SvgCanvas c(s.width, s.height);
  draw(c, result);
  return c.document();
}

cv::Mat sweepPlotImage(const SweepResult& result) {
  const cv::Size s = plotSize(result);
  ImageCanvas c(s.width, s.height);
  draw(c, result);
  return c.image();
}

}  // namespace tofcli
