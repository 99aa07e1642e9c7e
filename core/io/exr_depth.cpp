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
#include <vector>

#include "core/error/errors.h"
#include "core/io/codecs/codecs.h"

namespace tof {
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

// OpenEXR 3.1 allocates each header attribute at the size the header states before reading it
// (an unknown attribute type claiming 1.7 GB in an 869-byte file, found by fuzz_imported_frame).
// The header's attributes (name, type, size, value; a header ends with an empty name, and a
// multi-part file's headers with an empty header) are walked here first, and an attribute larger
// than what is left of the file is refused before OpenEXR sees it. What cannot be walked is left
// to OpenEXR's own checks.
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
  for (int header = 0; header < 1 << 16; ++header) {
    std::string name, type;
    int attributes = 0;
    while (true) {
      if (!cString(name)) return;
      if (name.empty()) break;
      ++attributes;
      if (!cString(type) || at + 4 > bytes.size()) return;
      std::int32_t size;
      std::memcpy(&size, bytes.data() + at, 4);  // little-endian, as OpenEXR stores it
      at += 4;
      if (size < 0 || static_cast<size_t>(size) > bytes.size() - at)
        throw BadInputError(path, "is corrupt: its header attribute \"" + name + "\" (" + type + ") claims " +
                                      std::to_string(size) + " bytes, the file has " + std::to_string(bytes.size() - at) +
                                      " more");
      at += static_cast<size_t>(size);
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

}  // namespace tof
