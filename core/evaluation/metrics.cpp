#include "core/evaluation/metrics.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"
#include "core/serial/json_file.h"

namespace tof::evaluation {

ConfusionMatrix::ConfusionMatrix(labels::ClassTable classes) : classes_(std::move(classes)) {
  counts_.assign(static_cast<size_t>(size() * size()), 0);
  for (int i = 0; i < size(); ++i) {
    std::string n = classes_.classes()[static_cast<size_t>(i)].name;
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (n == "background") background_ = i;
  }
}

void ConfusionMatrix::add(int t, int p, long n) {
  if (t < 0 || p < 0 || t >= size() || p >= size()) throw InvalidArgumentError("class index outside the confusion matrix");
  counts_[static_cast<size_t>(t * size() + p)] += n;
}

void ConfusionMatrix::add(const cv::Mat& truth, const cv::Mat& predicted) {
  if (truth.size() != predicted.size() || truth.type() != CV_16UC1 || predicted.type() != CV_16UC1)
    throw InvalidArgumentError("ground truth (" + std::to_string(truth.cols) + "x" + std::to_string(truth.rows) +
                               ") and prediction (" + std::to_string(predicted.cols) + "x" + std::to_string(predicted.rows) +
                               ") must be CV_16UC1 images of one size");
  std::vector<int> index(65536, -1);
  for (int i = 0; i < size(); ++i) index[classes_.classes()[static_cast<size_t>(i)].id] = i;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const std::uint16_t t = truth.at<std::uint16_t>(y, x), p = predicted.at<std::uint16_t>(y, x);
      if (t == labels::kUnlabelled || p == labels::kUnlabelled) continue;
      if (index[t] < 0 || index[p] < 0) {
        ++skipped_;
        continue;
      }
      ++counts_[static_cast<size_t>(index[t] * size() + index[p])];
    }
}

long ConfusionMatrix::total() const {
  long n = 0;
  for (long c : counts_) n += c;
  return n;
}

Metrics computeMetrics(const ConfusionMatrix& m) {
  Metrics r;
  const int C = m.size(), bg = m.background();
  r.classAccuracy.assign(static_cast<size_t>(C), NAN);
  r.iou.assign(static_cast<size_t>(C), NAN);
  long right = 0, all = 0, rightNoBg = 0, allNoBg = 0;
  double sumAcc = 0, sumAccNoBg = 0, sumIou = 0;
  int nAcc = 0, nAccNoBg = 0, nIou = 0;
  for (int t = 0; t < C; ++t) {
    long row = 0, col = 0;
    for (int p = 0; p < C; ++p) row += m.at(t, p), col += m.at(p, t);
    const long tp = m.at(t, t);
    right += tp, all += row;
    if (t != bg) rightNoBg += tp, allNoBg += row;
    if (row > 0) {
      const double acc = static_cast<double>(tp) / static_cast<double>(row);
      r.classAccuracy[static_cast<size_t>(t)] = acc;
      sumAcc += acc, ++nAcc;
      if (t != bg) sumAccNoBg += acc, ++nAccNoBg;
    }
    if (row + col - tp > 0) {
      const double iou = static_cast<double>(tp) / static_cast<double>(row + col - tp);
      r.iou[static_cast<size_t>(t)] = iou;
      sumIou += iou, ++nIou;
    }
  }
  r.pixels = all;
  r.globalAccuracy = all ? static_cast<double>(right) / static_cast<double>(all) : NAN;
  r.averageAccuracy = nAcc ? sumAcc / nAcc : NAN;
  r.globalAccuracyNoBackground = allNoBg ? static_cast<double>(rightNoBg) / static_cast<double>(allNoBg) : NAN;
  r.averageAccuracyNoBackground = nAccNoBg ? sumAccNoBg / nAccNoBg : NAN;
  r.meanIou = nIou ? sumIou / nIou : NAN;
  return r;
}

std::string formatMetrics(const ConfusionMatrix& m, const Metrics& r) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3);
  s << "pixels " << r.pixels;
  if (m.skipped()) s << " (" << m.skipped() << " of classes the model does not know skipped)";
  s << "\n\n                 with background    w/o background\n"
    << "                 global  average    global  average\n"
    << "accuracy         " << std::setw(6) << r.globalAccuracy << "  " << std::setw(7) << r.averageAccuracy << "    "
    << std::setw(6) << r.globalAccuracyNoBackground << "  " << std::setw(7) << r.averageAccuracyNoBackground << "\n"
    << "mean IoU         " << std::setw(6) << r.meanIou << "\n\n";
  size_t w = 5;
  for (const labels::ClassInfo& c : m.classes().classes()) w = std::max(w, c.name.size());
  s << std::left << std::setw(static_cast<int>(w)) << "class" << std::right << "  accuracy     IoU   pixels\n";
  for (int t = 0; t < m.size(); ++t) {
    long row = 0;
    for (int p = 0; p < m.size(); ++p) row += m.at(t, p);
    s << std::left << std::setw(static_cast<int>(w)) << m.classes().classes()[static_cast<size_t>(t)].name << std::right << "  "
      << std::setw(8) << r.classAccuracy[static_cast<size_t>(t)] << "  " << std::setw(6) << r.iou[static_cast<size_t>(t)] << "  "
      << std::setw(7) << row << "\n";
  }
  s << "\nconfusion (rows: truth, columns: predicted)\n" << std::setw(static_cast<int>(w)) << "";
  for (int p = 0; p < m.size(); ++p) s << std::setw(9) << m.classes().classes()[static_cast<size_t>(p)].name.substr(0, 8);
  s << "\n";
  for (int t = 0; t < m.size(); ++t) {
    s << std::left << std::setw(static_cast<int>(w)) << m.classes().classes()[static_cast<size_t>(t)].name << std::right;
    for (int p = 0; p < m.size(); ++p) s << std::setw(9) << m.at(t, p);
    s << "\n";
  }
  return s.str();
}

namespace {
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

void writeMetricsJson(const std::string& path, const ConfusionMatrix& m, const Metrics& r) {
  nlohmann::json classes = nlohmann::json::array(), matrix = nlohmann::json::array();
  for (int t = 0; t < m.size(); ++t) {
    const labels::ClassInfo& c = m.classes().classes()[static_cast<size_t>(t)];
    classes.push_back({{"id", c.id}, {"name", c.name}, {"accuracy", number(r.classAccuracy[static_cast<size_t>(t)])},
                       {"iou", number(r.iou[static_cast<size_t>(t)])}});
    nlohmann::json row = nlohmann::json::array();
    for (int p = 0; p < m.size(); ++p) row.push_back(m.at(t, p));
    matrix.push_back(row);
  }
  serial::writeJsonFile(path, {{"format", "tofworkbench.evaluation"}, {"version", 1}, {"pixels", r.pixels}, {"skipped", m.skipped()},
                               {"globalAccuracy", number(r.globalAccuracy)}, {"averageAccuracy", number(r.averageAccuracy)},
                               {"globalAccuracyNoBackground", number(r.globalAccuracyNoBackground)},
                               {"averageAccuracyNoBackground", number(r.averageAccuracyNoBackground)},
                               {"meanIou", number(r.meanIou)}, {"classes", classes}, {"confusion", matrix}});
}

void writeConfusionCsv(const std::string& path, const ConfusionMatrix& m) {
  auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::ostringstream s;
  s << "truth\\predicted";
  for (const labels::ClassInfo& c : m.classes().classes()) s << ',' << quoted(c.name);
  s << '\n';
  for (int t = 0; t < m.size(); ++t) {
    s << quoted(m.classes().classes()[static_cast<size_t>(t)].name);
    for (int p = 0; p < m.size(); ++p) s << ',' << m.at(t, p);
    s << '\n';
  }
  serial::writeFileAtomic(path, s.str());
}

}  // namespace tof::evaluation
