#include "core/io/exr_depth.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <exception>
#include <filesystem>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <new>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error/errors.h"
#include "core/io/codecs/codecs.h"
#include "core/memory/memory_bound.h"

namespace tof::io {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// A channel in a layer named depth, or named depth: "ViewLayer.Depth.Z", "depth.V", "Depth".
bool inDepthLayer(const std::string& name) {
  std::istringstream s(name);
  std::string part;
  while (std::getline(s, part, '.'))
    if (lower(part) == "depth") return true;
  return false;
}

std::string pickChannel(const std::vector<std::string>& names, bool& checkRgb) {
  checkRgb = false;
  auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  if (has("Z")) return "Z";
  std::string layered;
  for (const auto& n : names)
    if (inDepthLayer(n) && (layered.empty() || (n.size() > 2 && n.compare(n.size() - 2, 2, ".Z") == 0))) layered = n;
  if (!layered.empty()) return layered;
  if (has("Y") && !has("R") && !has("G") && !has("B")) return "Y";
  if (has("R")) {
    checkRgb = has("G") || has("B");
    return "R";
  }
  return {};
}

// The bytes OpenEXR 3.1 reads of a value of a type whose value has one size, whatever size the
// header states (0: the type's value is read by its stated size or by its own structure).
size_t exrFixedValueSize(const std::string& type) {
  static const std::pair<const char*, size_t> sizes[] = {
      {"box2i", 16}, {"box2f", 16},   {"chromaticities", 32}, {"compression", 1}, {"deepImageState", 1},
      {"double", 8}, {"envmap", 1},   {"float", 4},           {"int", 4},         {"keycode", 28},
      {"lineOrder", 1}, {"m33d", 72}, {"m33f", 36},           {"m44d", 128},      {"m44f", 64},
      {"rational", 8}, {"tiledesc", 9}, {"timecode", 8},      {"v2d", 16},        {"v2f", 8},
      {"v2i", 8},    {"v3d", 24},     {"v3f", 12},            {"v3i", 12}};
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return 0;
}

// OpenEXR 3.1 allocates each header attribute at the size the header states before reading it
// (an unknown attribute type claiming 1.7 GB in an 869-byte file, found by fuzz_imported_frame).
// The header's attributes (name, type, size, value; a header ends with an empty name, and a
// multi-part file's headers with an empty header) are walked here first, and an attribute larger
// than what is left of the file is refused before OpenEXR sees it.
//
// OpenEXR does not step over a value by its stated size: it reads a channel list up to the list's
// own terminator, a string vector string by string (each allocated at the length it states), a
// preview image at the width and height it states, and the fixed-size types (int, box2i,
// compression, ...) at their size. A header whose stated size disagrees with that loses step with
// the library (a 392-byte file whose chlist ran past its stated 55 bytes had OpenEXR read an
// opaque attribute of 1.6 GB that this walk never saw, found by fuzz_imported_frame run 5). So
// each value of those types is walked as OpenEXR reads it, and one that does not take exactly its
// stated size is refused: OpenEXR writes every size as the value's length, so only a damaged or
// crafted file is refused. What cannot be walked (a truncated header) is left to OpenEXR's own
// checks.
void checkExrAttributeSizes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 8) return;
  const auto flags = static_cast<unsigned char>(bytes[5]);
  const bool multiPart = (flags & 0x10) != 0;  // version field bit 12
  size_t at = 8;
  const auto cString = [&](std::string& out) {
    out.clear();
    while (at < bytes.size() && bytes[at] != 0 && out.size() < 256) out += bytes[at++];
    if (at >= bytes.size() || bytes[at] != 0) return false;
    ++at;
    return true;
  };
  const auto int32At = [&](size_t i) {
    std::int32_t v;
    std::memcpy(&v, bytes.data() + i, 4);  // little-endian, as OpenEXR stores it
    return v;
  };
  for (int header = 0; header < 1 << 16; ++header) {
    std::string name, type;
    int attributes = 0;
    while (true) {
      if (!cString(name)) return;
      if (name.empty()) break;
      ++attributes;
      if (!cString(type) || at + 4 > bytes.size()) return;
      const std::int32_t size = int32At(at);
      at += 4;
      const std::string what = "its header attribute \"" + name + "\" (" + type + ")";
      if (size < 0 || static_cast<size_t>(size) > bytes.size() - at)
        throw BadInputError(path, "is corrupt: " + what + " claims " + std::to_string(size) + " bytes, the file has " +
                                      std::to_string(bytes.size() - at) + " more");
      const size_t stated = static_cast<size_t>(size), end = at + stated;
      const auto mismatch = [&](const std::string& reads) {
        return BadInputError(path, "is corrupt: " + what + " states " + std::to_string(stated) + " bytes, " + reads);
      };
      if (const size_t fixed = exrFixedValueSize(type); fixed != 0 && fixed != stated) {
        throw mismatch("a " + type + " value has " + std::to_string(fixed));
      } else if (type == "chlist") {
        // Channels: a name (1 to 255 characters and a 0), pixel type, pLinear, 3 reserved bytes,
        // x and y sampling (16 bytes); the list ends with an empty name.
        size_t i = at;
        while (true) {
          if (i >= end) throw mismatch("its channel list runs past them");
          if (bytes[i] == 0) break;
          const size_t nameStart = i;
          while (i < end && bytes[i] != 0 && i - nameStart < 256) ++i;
          if (i >= end || bytes[i] != 0) throw mismatch("its channel list runs past them");
          i += 1 + 16;
        }
        if (i + 1 != end) throw mismatch("its channel list ends after " + std::to_string(i + 1 - at));
      } else if (type == "stringvector") {
        // Strings, each a length and its characters, to the stated size.
        size_t i = at;
        while (i < end) {
          if (end - i < 4) throw mismatch("its last string's length runs past them");
          const std::int32_t length = int32At(i);
          i += 4;
          if (length < 0 || static_cast<size_t>(length) > end - i)
            throw mismatch("one of its strings claims " + std::to_string(length));
          i += static_cast<size_t>(length);
        }
      } else if (type == "preview") {
        // Width, height (unsigned), then 4 bytes a pixel.
        if (stated < 8) throw mismatch("a preview image's size alone has 8");
        std::uint32_t w, h;
        std::memcpy(&w, bytes.data() + at, 4);
        std::memcpy(&h, bytes.data() + at + 4, 4);
        const std::uint64_t row = std::uint64_t{4} * w;  // at most 2^34: row * h is compared without overflow
        const bool fits = h == 0 ? stated == 8 : row <= (stated - 8) / h && 8 + row * h == stated;
        if (!fits)
          throw mismatch("its preview image is " + std::to_string(w) + "x" + std::to_string(h) +
                         " pixels (8 bytes and 4 a pixel)");
      } else if (type == "floatvector") {
        if (stated % 4 != 0) throw mismatch("not a whole number of floats");
      } else if (type == "idmanifest") {
        if (stated < 4) throw mismatch("an ID manifest's size alone has 4");
      }
      at = end;
    }
    if (!multiPart || attributes == 0) return;
  }
}

}  // namespace

ExrDepth readExrDepth(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FileNotFoundError(path, "depth image not found");
  {
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    if (!in || magic[0] != 0x76 || magic[1] != 0x2f || magic[2] != 0x31 || magic[3] != 0x01)
      throw BadInputError(path, "is not an OpenEXR file");
  }
  checkExrAttributeSizes(path);
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    const long w = static_cast<long>(window.max.x) - window.min.x + 1,
               h = static_cast<long>(window.max.y) - window.min.y + 1;
    if (w < 1 || h < 1)
      throw BadInputError(path, "has a data window of " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
    codecs::checkPixelCount("OpenEXR depth image", w, h);  // before the planes are allocated
    std::vector<std::string> names;
    const Imf::ChannelList& channels = file.header().channels();
    for (auto it = channels.begin(); it != channels.end(); ++it) names.push_back(it.name());
    bool checkRgb = false;
    const std::string channel = pickChannel(names, checkRgb);
    if (channel.empty()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw BadInputError(path, "has no depth channel (it has " + (list.empty() ? std::string("no channels") : list) +
                                    "); expected Z, a depth layer such as ViewLayer.Depth.Z, Y, or R = G = B");
    }
    std::vector<std::string> read = {channel};
    if (checkRgb)
      for (const char* c : {"G", "B"})
        if (channels.findChannel(c)) read.push_back(c);
    memory::checkFitsInMemory(path, static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) * 4u * read.size(),
                              "depth image of " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
    std::vector<cv::Mat> planes;
    Imf::FrameBuffer frame;
    for (const auto& n : read) {
      const Imf::Channel* c = channels.findChannel(n);
      if (c->xSampling != 1 || c->ySampling != 1) throw BadInputError(path, "channel " + n + " is subsampled");
      planes.emplace_back(static_cast<int>(h), static_cast<int>(w), CV_32FC1);
      frame.insert(n, Imf::Slice::Make(Imf::FLOAT, planes.back().data, window, sizeof(float), planes.back().step[0]));
    }
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    for (size_t i = 1; i < planes.size(); ++i)
      for (int y = 0; y < planes[0].rows; ++y) {
        const float* r = planes[0].ptr<float>(y);
        const float* o = planes[i].ptr<float>(y);
        for (int x = 0; x < planes[0].cols; ++x)
          if (r[x] != o[x] && !(std::isnan(r[x]) && std::isnan(o[x])))
            throw BadInputError(path, "holds different values in R and " + read[i] + " (" + std::to_string(r[x]) +
                                          " and " + std::to_string(o[x]) + " at pixel (" + std::to_string(x) + ", " +
                                          std::to_string(y) + ")): a colour or normal image, not depth");
      }
    return {planes[0], checkRgb ? "R (= G = B)" : channel};
  } catch (const BadInputError&) {
    throw;
  } catch (const codecs::CodecError& e) {
    throw UnsupportedFormatError(path, e.what());
  } catch (const std::bad_alloc&) {
    throw BadInputError(path, "depth image is too large for the memory available");
  } catch (const std::exception& e) {
    throw BadInputError(path, std::string("depth image is corrupt or not a readable OpenEXR file (") + e.what() + ")");
  }
}

cv::Size readExrSize(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FileNotFoundError(path, "depth image not found");
  checkExrAttributeSizes(path);
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    const long w = static_cast<long>(window.max.x) - window.min.x + 1, h = static_cast<long>(window.max.y) - window.min.y + 1;
    if (w < 1 || h < 1 || w > INT32_MAX || h > INT32_MAX)
      throw BadInputError(path, "has a data window of " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
    return {static_cast<int>(w), static_cast<int>(h)};
  } catch (const BadInputError&) {
    throw;
  } catch (const std::exception& e) {
    throw BadInputError(path, std::string("depth image is corrupt or not a readable OpenEXR file (") + e.what() + ")");
  }
}

}  // namespace tof::io
