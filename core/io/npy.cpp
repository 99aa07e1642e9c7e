#include "core/io/npy.h"

#include <cstring>
#include <regex>
#include <sstream>

#include "core/error/errors.h"
#include "core/io/atomic_file.h"

namespace tof {
namespace {

std::string header(const std::string& descr, const std::vector<long>& shape) {
  std::ostringstream s;
  s << "{'descr': '" << descr << "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i) s << shape[i] << (shape.size() == 1 || i + 1 < shape.size() ? ", " : "");
  s << "), }";
  std::string h = s.str();
  // Magic (6) + version (2) + length (2) + header, padded with spaces to a multiple of 64, ending in \n.
  const size_t total = 10 + h.size() + 1;
  h.append((64 - total % 64) % 64, ' ');
  h.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(h.size() & 0xff));
  out.push_back(static_cast<char>(h.size() >> 8));
  return out + h;
}

struct Parsed {
  std::string descr;
  bool fortran = false;
  std::vector<long> shape;
  size_t dataOffset = 0;
};

Parsed parse(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw BadInputError(path, "not a NumPy .npy file");
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t len = 0, start = 0;
  if (major == 1) {
    len = static_cast<unsigned char>(bytes[8]) | (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw BadInputError(path, "truncated .npy header");
    for (int i = 0; i < 4; ++i) len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + static_cast<size_t>(i)])) << (8 * i);
    start = 12;
  } else {
    throw UnsupportedFormatError(path, ".npy format version " + std::to_string(major) + " is not supported");
  }
  if (bytes.size() < start + len) throw BadInputError(path, "truncated .npy header");
  const std::string h = bytes.substr(start, len);
  Parsed p;
  std::smatch m;
  if (!std::regex_search(h, m, std::regex(R"('descr':\s*'([^']+)')"))) throw BadInputError(path, ".npy header has no descr");
  p.descr = m[1];
  p.fortran = h.find("'fortran_order': True") != std::string::npos;
  if (!std::regex_search(h, m, std::regex(R"('shape':\s*\(([^)]*)\))"))) throw BadInputError(path, ".npy header has no shape");
  const std::string dims = m[1];
  const std::regex number(R"(\d+)");
  for (std::sregex_iterator it(dims.begin(), dims.end(), number), end; it != end; ++it) p.shape.push_back(std::stol(it->str()));
  p.dataOffset = start + len;
  return p;
}

}  // namespace

void writeNpy(const std::string& path, const cv::Mat& m) {
  if (m.depth() != CV_32F || m.empty()) throw InvalidArgumentError("writeNpy writes non-empty float32 matrices");
  const std::vector<long> shape = m.channels() == 1 ? std::vector<long>{m.rows, m.cols} : std::vector<long>{m.rows, m.cols, m.channels()};
  std::string out = header("<f4", shape);
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  out.append(reinterpret_cast<const char*>(c.data), c.total() * c.elemSize());
  writeFileAtomic(path, out);
}

void writeNpy(const std::string& path, const std::vector<std::int32_t>& v) {
  std::string out = header("<i4", {static_cast<long>(v.size())});
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(std::int32_t));
  writeFileAtomic(path, out);
}

cv::Mat readNpyFloatMatrix(const std::string& path) {
  const std::string bytes = readFileBytes(path);
  const Parsed p = parse(bytes, path);
  if (p.descr != "<f4") throw BadInputError(path, "holds " + p.descr + ", expected float32 ('<f4')");
  if (p.fortran) throw BadInputError(path, "is in Fortran order; save it in C order");
  if (p.shape.size() != 2) throw BadInputError(path, "is not a 2D array");
  const size_t need = static_cast<size_t>(p.shape[0]) * static_cast<size_t>(p.shape[1]) * 4;
  if (bytes.size() < p.dataOffset + need) throw BadInputError(path, "is truncated (" + std::to_string(bytes.size() - p.dataOffset) + " of " + std::to_string(need) + " data bytes)");
  cv::Mat m(static_cast<int>(p.shape[0]), static_cast<int>(p.shape[1]), CV_32FC1);
  std::memcpy(m.data, bytes.data() + p.dataOffset, need);
  return m;
}

std::vector<std::int32_t> readNpyIntVector(const std::string& path) {
  const std::string bytes = readFileBytes(path);
  const Parsed p = parse(bytes, path);
  if (p.shape.size() != 1) throw BadInputError(path, "is not a 1D array");
  const size_t n = static_cast<size_t>(p.shape[0]);
  std::vector<std::int32_t> v(n);
  if (p.descr == "<i4") {
    if (bytes.size() < p.dataOffset + 4 * n) throw BadInputError(path, "is truncated");
    std::memcpy(v.data(), bytes.data() + p.dataOffset, 4 * n);
  } else if (p.descr == "<i8") {
    if (bytes.size() < p.dataOffset + 8 * n) throw BadInputError(path, "is truncated");
    for (size_t i = 0; i < n; ++i) {
      std::int64_t x;
      std::memcpy(&x, bytes.data() + p.dataOffset + 8 * i, 8);
      v[i] = static_cast<std::int32_t>(x);
    }
  } else {
    throw BadInputError(path, "holds " + p.descr + ", expected int32 or int64");
  }
  return v;
}

}  // namespace tof
