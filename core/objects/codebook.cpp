// The dense-SIFT codebook: seeded k-means training, nearest word, JSON and binary forms.
#include "core/objects/codebook.h"
#include "core/objects/detail/descriptor_parts.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/core.hpp>
#include <random>

#include "core/error/errors.h"
#include "core/objects/descriptor_json.h"
#include "core/objects/descriptors.h"

namespace tof::objects {

std::vector<float> bagOfWords(const cv::Mat& descriptors, const Codebook& codebook) {
  std::vector<float> h(static_cast<size_t>(codebook.size()), 0.0f);
  if (descriptors.empty()) return h;
  if (descriptors.cols != codebook.dimensions() || descriptors.type() != CV_32FC1)
    throw InvalidArgumentError("bag of words: descriptors of " + std::to_string(descriptors.cols) + " columns against a codebook of " +
                               std::to_string(codebook.dimensions()));
  for (int r = 0; r < descriptors.rows; ++r) h[static_cast<size_t>(codebook.nearest(descriptors.ptr<float>(r)))] += 1.0f;
  detail::normaliseToSumOne(h);
  return h;
}

int Codebook::nearest(const float* d) const {
  int best = 0;
  float bestDist = std::numeric_limits<float>::max();
  const int dims = words.cols;
  for (int r = 0; r < words.rows; ++r) {
    const float* w = words.ptr<float>(r);
    float sum = 0;
    for (int c = 0; c < dims; ++c) {
      const float e = w[c] - d[c];
      sum += e * e;
      if (sum >= bestDist) break;
    }
    if (sum < bestDist) {
      bestDist = sum;
      best = r;
    }
  }
  return best;
}

Codebook trainCodebook(const std::vector<cv::Mat>& descriptors, int words, std::uint64_t seed, const JobControl& job,
                       int maxSamples) {
  if (words < 1) throw InvalidArgumentError("codebook: words = " + std::to_string(words) + " must be at least 1");
  if (maxSamples < words)
    throw InvalidArgumentError("codebook: maxSamples = " + std::to_string(maxSamples) + " is fewer than the " +
                               std::to_string(words) + " words");
  job.checkCancelled();
  int dims = -1;
  long total = 0;
  for (size_t i = 0; i < descriptors.size(); ++i) {
    const cv::Mat& m = descriptors[i];
    if (m.empty()) continue;
    if (m.type() != CV_32FC1)
      throw InvalidArgumentError("codebook: descriptor matrix " + std::to_string(i) + " is not CV_32FC1");
    if (dims >= 0 && m.cols != dims)
      throw InvalidArgumentError("codebook: descriptor matrix " + std::to_string(i) + " has " + std::to_string(m.cols) +
                                 " columns, the others " + std::to_string(dims));
    dims = m.cols;
    total += m.rows;
  }
  if (total < words)
    throw InvalidArgumentError("codebook: the training objects give " + std::to_string(total) +
                               " descriptors, fewer than the " + std::to_string(words) + " words asked for");
  // Which rows go into k-means: all, or maxSamples drawn without replacement with `seed`.
  std::vector<std::pair<int, int>> rows;  // (matrix, row)
  rows.reserve(static_cast<size_t>(total));
  for (size_t i = 0; i < descriptors.size(); ++i)
    for (int r = 0; r < descriptors[i].rows; ++r) rows.emplace_back(static_cast<int>(i), r);
  if (total > maxSamples) {
    std::mt19937_64 rng(seed);
    for (size_t i = 0; i < static_cast<size_t>(maxSamples); ++i) {
      std::uniform_int_distribution<size_t> pick(i, rows.size() - 1);
      std::swap(rows[i], rows[pick(rng)]);
    }
    rows.resize(static_cast<size_t>(maxSamples));
    std::sort(rows.begin(), rows.end());
  }
  cv::Mat data(static_cast<int>(rows.size()), dims, CV_32F);
  for (size_t i = 0; i < rows.size(); ++i)
    descriptors[static_cast<size_t>(rows[i].first)].row(rows[i].second).copyTo(data.row(static_cast<int>(i)));
  job.report(0, 1, "k-means codebook: " + std::to_string(words) + " words from " + std::to_string(rows.size()) +
                       " descriptors");
  job.checkCancelled();

  // cv::kmeans draws its KMEANS_PP_CENTERS from cv::theRNG() (one per thread): seed it here and
  // put the caller's generator back afterwards.
  const cv::RNG saved = cv::theRNG();
  cv::theRNG() = cv::RNG(seed == 0 ? 0x9E3779B97F4A7C15ull : seed);
  cv::Mat labels, centres;
  try {
    cv::kmeans(data, words, labels, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 1e-3), 1,
               cv::KMEANS_PP_CENTERS, centres);
  } catch (...) {
    cv::theRNG() = saved;
    throw;
  }
  cv::theRNG() = saved;
  job.checkCancelled();
  job.report(1, 1, "k-means codebook done");
  Codebook cb;
  cb.words = centres;
  cb.seed = seed;
  cb.trainedOn = static_cast<int>(rows.size());
  return cb;
}

nlohmann::json codebookToJsonValue(const Codebook& cb) {
  nlohmann::json j;
  j["format"] = "tof-codebook";
  j["version"] = 1;
  j["words"] = cb.words.rows;
  j["dimensions"] = cb.words.cols;
  j["seed"] = cb.seed;
  j["trainedOn"] = cb.trainedOn;
  std::vector<float> data;
  data.reserve(cb.words.total());
  for (int r = 0; r < cb.words.rows; ++r) {
    const float* p = cb.words.ptr<float>(r);
    data.insert(data.end(), p, p + cb.words.cols);
  }
  j["data"] = data;
  return j;
}

Codebook trainCodebookOnObjects(const std::vector<SegmentedObject>& objects, const DescriptorSettings& settings,
                                std::uint64_t seed, const JobControl& job, int maxSamples) {
  settings.validate();
  std::vector<cv::Mat> descriptors;
  descriptors.reserve(objects.size());
  const long n = static_cast<long>(objects.size());
  for (long i = 0; i < n; ++i) {
    job.checkCancelled();
    job.report(i, n, "dense SIFT of the training objects");
    descriptors.push_back(denseSiftDescriptors(objects[static_cast<size_t>(i)], settings));
  }
  job.report(n, n, "dense SIFT of the training objects");
  return trainCodebook(descriptors, settings.codebookWords, seed, job, maxSamples);
}

std::string codebookToJson(const Codebook& cb) { return codebookToJsonValue(cb).dump(); }

Codebook codebookFromJson(const std::string& text, const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(where, std::string("codebook is not JSON: ") + e.what());
  }
  return codebookFromJsonValue(j, where);
}

Codebook codebookFromJsonValue(const nlohmann::json& j, const std::string& where) {
  try {
    if (!j.is_object() || j.value("format", "") != "tof-codebook")
      throw BadInputError(where, "not a codebook (\"format\" is not \"tof-codebook\")");
    if (j.at("version").get<int>() != 1)
      throw UnsupportedFormatError(where, "codebook version " + j.at("version").dump() + " (this build reads 1)");
    const int k = j.at("words").get<int>();
    const int d = j.at("dimensions").get<int>();
    const auto& data = j.at("data");
    if (k < 0 || d < 0 || !data.is_array() || data.size() != static_cast<size_t>(k) * static_cast<size_t>(d))
      throw BadInputError(where, "codebook \"data\" holds " + std::to_string(data.is_array() ? data.size() : 0) +
                                     " numbers, not words x dimensions = " + std::to_string(k) + " x " + std::to_string(d));
    Codebook cb;
    cb.seed = j.at("seed").get<std::uint64_t>();
    cb.trainedOn = j.value("trainedOn", 0);
    cb.words = cv::Mat(k, d, CV_32F);
    size_t i = 0;
    for (int r = 0; r < k; ++r) {
      float* p = cb.words.ptr<float>(r);
      for (int c = 0; c < d; ++c) {
        const double v = data[i++].get<double>();
        if (!std::isfinite(v)) throw BadInputError(where, "codebook value " + std::to_string(i - 1) + " is not finite");
        p[c] = static_cast<float>(v);
      }
    }
    return cb;
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(where, std::string("codebook field missing or of the wrong type: ") + e.what());
  }
}

namespace {
constexpr char kMagic[8] = {'T', 'O', 'F', 'C', 'B', 'K', '0', '1'};

template <typename T>
void put(std::vector<std::uint8_t>& out, T v) {
  for (size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<std::uint8_t>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
}
template <typename T>
T get(const std::vector<std::uint8_t>& in, size_t& pos) {
  std::uint64_t v = 0;
  for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(in[pos + i]) << (8 * i);
  pos += sizeof(T);
  return static_cast<T>(v);
}
}  // namespace

std::vector<std::uint8_t> codebookToBlob(const Codebook& cb) {
  std::vector<std::uint8_t> out(kMagic, kMagic + 8);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(cb.words.rows));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(cb.words.cols));
  put<std::uint64_t>(out, cb.seed);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(cb.trainedOn));
  for (int r = 0; r < cb.words.rows; ++r)
    for (int c = 0; c < cb.words.cols; ++c) {
      std::uint32_t bits;
      const float f = cb.words.at<float>(r, c);
      std::memcpy(&bits, &f, 4);
      put<std::uint32_t>(out, bits);
    }
  return out;
}

Codebook codebookFromBlob(const std::vector<std::uint8_t>& blob, const std::string& where) {
  constexpr size_t header = 8 + 4 + 4 + 8 + 4;
  if (blob.size() < header || !std::equal(kMagic, kMagic + 8, blob.begin()))
    throw BadInputError(where, "not a codebook blob (no TOFCBK01 header)");
  size_t pos = 8;
  const auto k = get<std::uint32_t>(blob, pos);
  const auto d = get<std::uint32_t>(blob, pos);
  Codebook cb;
  cb.seed = get<std::uint64_t>(blob, pos);
  cb.trainedOn = static_cast<int>(get<std::uint32_t>(blob, pos));
  const std::uint64_t need = static_cast<std::uint64_t>(k) * d * 4;
  if (k > 10000000u || d > 100000u || blob.size() - header != need)
    throw BadInputError(where, "codebook blob of " + std::to_string(blob.size()) + " bytes does not hold " +
                                   std::to_string(k) + " x " + std::to_string(d) + " floats");
  cb.words = cv::Mat(static_cast<int>(k), static_cast<int>(d), CV_32F);
  for (int r = 0; r < cb.words.rows; ++r)
    for (int c = 0; c < cb.words.cols; ++c) {
      const auto bits = get<std::uint32_t>(blob, pos);
      float f;
      std::memcpy(&f, &bits, 4);
      if (!std::isfinite(f)) throw BadInputError(where, "codebook blob value at row " + std::to_string(r) + " is not finite");
      cb.words.at<float>(r, c) = f;
    }
  return cb;
}

}  // namespace tof::objects
