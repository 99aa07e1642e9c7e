#include "core/importers/detail/azure_mkv.h"

// FFmpeg's headers only: its libraries (and the 100-odd they pull in) are loaded with dlopen
// when the first .mkv is opened, so that no other start of a program pays for them.
extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/avutil.h>
#include <libavutil/error.h>
}
#include <dlfcn.h>

#include <new>
#include <type_traits>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"
#include "core/io/codecs/codecs.h"
#include "core/io/frame.h"
#include "core/io/image_io.h"

namespace tof::importers {
namespace {

/// The FFmpeg functions used here, from the libavformat of the major version built against
/// (its ABI), looked up by their declared types.
struct FFmpeg {
  decltype(&::av_strerror) strerror = nullptr;
  decltype(&::av_log_set_level) log_set_level = nullptr;
  decltype(&::avformat_open_input) open_input = nullptr;
  decltype(&::avformat_close_input) close_input = nullptr;
  decltype(&::av_dict_get) dict_get = nullptr;
  decltype(&::av_rescale_q) rescale_q = nullptr;
  decltype(&::av_packet_alloc) packet_alloc = nullptr;
  decltype(&::av_packet_free) packet_free = nullptr;
  decltype(&::av_packet_unref) packet_unref = nullptr;
  decltype(&::av_read_frame) read_frame = nullptr;
  decltype(&::av_seek_frame) seek_frame = nullptr;
  std::string error;  ///< why FFmpeg could not be loaded, empty when it was
};

const char* const kAvformatSoname = "libavformat.so." AV_STRINGIFY(LIBAVFORMAT_VERSION_MAJOR);

FFmpeg loadFFmpeg() {
  FFmpeg f;
  void* lib = dlopen(kAvformatSoname, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char* e = dlerror();
    f.error = std::string("cannot load FFmpeg (") + (e ? e : kAvformatSoname) + "); install libavformat" +
              AV_STRINGIFY(LIBAVFORMAT_VERSION_MAJOR) + " to read .mkv recordings";
    return f;
  }
  bool ok = true;
  // dlsym on libavformat's handle searches its dependencies (libavcodec, libavutil) too.
  const auto bind = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
    if (!fn && ok) f.error = std::string("FFmpeg's ") + kAvformatSoname + " has no " + name, ok = false;
  };
  bind(f.strerror, "av_strerror");
  bind(f.log_set_level, "av_log_set_level");
  bind(f.open_input, "avformat_open_input");
  bind(f.close_input, "avformat_close_input");
  bind(f.dict_get, "av_dict_get");
  bind(f.rescale_q, "av_rescale_q");
  bind(f.packet_alloc, "av_packet_alloc");
  bind(f.packet_free, "av_packet_free");
  bind(f.packet_unref, "av_packet_unref");
  bind(f.read_frame, "av_read_frame");
  bind(f.seek_frame, "av_seek_frame");
  if (ok) f.log_set_level(AV_LOG_QUIET);  // FFmpeg does not know the b16g images; we read them ourselves
  return f;  // the library stays loaded for the rest of the process
}

/// FFmpeg, loaded on first use. UnsupportedFormatError naming `path` when it cannot be.
const FFmpeg& ffmpeg(const std::string& path) {
  static const FFmpeg f = loadFFmpeg();
  if (!f.error.empty()) throw UnsupportedFormatError(path, f.error);
  return f;
}

std::string avError(const FFmpeg& f, int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  f.strerror(code, text, sizeof text);
  return text;
}

/// An open Matroska file and the streams k4arecorder names.
class Mkv {
 public:
  explicit Mkv(const std::string& path) : path_(path), av_(ffmpeg(path)) {
    const int err = av_.open_input(&ctx_, path.c_str(), nullptr, nullptr);
    // FFmpeg reads up to the first cluster: a file that ends before it (no capture, or cut
    // short in its header) says only "End of file".
    if (err == AVERROR_EOF) throw BadInputError(path, "ends before its first capture: an empty or cut-short Azure Kinect recording");
    if (err < 0) throw BadInputError(path, "cannot be read as a Matroska (Azure Kinect) recording: " + avError(av_, err));
    for (unsigned i = 0; i < ctx_->nb_streams; ++i) {
      const AVStream* s = ctx_->streams[i];
      const AVDictionaryEntry* title = av_.dict_get(s->metadata, "title", nullptr, 0);
      const std::string name = title ? title->value : "";
      if (s->codecpar->codec_type == AVMEDIA_TYPE_ATTACHMENT) {
        const AVDictionaryEntry* file = av_.dict_get(s->metadata, "filename", nullptr, 0);
        if (file && std::string(file->value) == "calibration.json" && s->codecpar->extradata)
          calibration_.assign(reinterpret_cast<const char*>(s->codecpar->extradata), static_cast<size_t>(s->codecpar->extradata_size));
      } else if (s->codecpar->codec_type == AVMEDIA_TYPE_VIDEO) {
        if (name == "DEPTH") depth_ = static_cast<int>(i);
        if (name == "IR") ir_ = static_cast<int>(i);
        if (name == "COLOR") colour_ = static_cast<int>(i);
      }
    }
    if (depth_ < 0) {
      av_.close_input(&ctx_);
      throw BadInputError(path, "has no DEPTH track: not a k4arecorder recording with depth (record with a depth mode)");
    }
  }
  ~Mkv() { av_.close_input(&ctx_); }
  Mkv(const Mkv&) = delete;
  Mkv& operator=(const Mkv&) = delete;

  const FFmpeg& av() const { return av_; }
  AVFormatContext* ctx() const { return ctx_; }
  int depth() const { return depth_; }
  int ir() const { return ir_; }
  int colour() const { return colour_; }
  const std::string& calibration() const { return calibration_; }
  const AVCodecParameters& params(int stream) const { return *ctx_->streams[stream]->codecpar; }

  /// A packet's time in nanoseconds (its presentation time, else its decoding time);
  /// AV_NOPTS_VALUE when it has neither (rescaling that value would give a garbage time).
  std::int64_t nanoseconds(const AVPacket& p) const {
    const std::int64_t t = p.pts != AV_NOPTS_VALUE ? p.pts : p.dts;
    if (t == AV_NOPTS_VALUE) return AV_NOPTS_VALUE;
    return av_.rescale_q(t, ctx_->streams[p.stream_index]->time_base, AVRational{1, 1000000000});
  }
  std::int64_t toStream(int stream, std::int64_t ns) const {
    return av_.rescale_q(ns, AVRational{1, 1000000000}, ctx_->streams[stream]->time_base);
  }

 private:
  std::string path_;
  const FFmpeg& av_;
  AVFormatContext* ctx_ = nullptr;
  int depth_ = -1, ir_ = -1, colour_ = -1;
  std::string calibration_;
};

struct Packet {
  explicit Packet(const FFmpeg& f) : av(f), p(f.packet_alloc()) {
    if (!p) throw std::bad_alloc();
  }
  ~Packet() { av.packet_free(&p); }
  Packet(const Packet&) = delete;
  Packet& operator=(const Packet&) = delete;
  void unref() { av.packet_unref(p); }
  const FFmpeg& av;
  AVPacket* p;
};

std::string fourcc(const AVCodecParameters& c) {
  std::string s;
  for (int k = 0; k < 4; ++k) s += static_cast<char>((c.codec_tag >> (8 * k)) & 0xff);
  return s;
}

std::string seconds(std::int64_t ns) { return std::to_string(static_cast<double>(ns) * 1e-9) + " s"; }

/// A 16-bit image stored big-endian (k4arecorder's b16g), as CV_16UC1.
cv::Mat big16(const AVPacket& p, int w, int h, const std::string& path, const char* what, std::int64_t ns) {
  if (p.size != w * h * 2)
    throw BadInputError(path, std::string("the ") + what + " image at " + seconds(ns) + " holds " + std::to_string(p.size) +
                                  " bytes, a " + std::to_string(w) + "x" + std::to_string(h) + " 16-bit image " +
                                  std::to_string(w * h * 2) + ": the file is cut short or damaged");
  cv::Mat m(h, w, CV_16UC1);
  const std::uint8_t* s = p.data;
  for (int y = 0; y < h; ++y) {
    auto* d = m.ptr<std::uint16_t>(y);
    for (int x = 0; x < w; ++x, s += 2) d[x] = static_cast<std::uint16_t>(s[0] << 8 | s[1]);
  }
  return m;
}

/// Sizes and image types from the track headers, checked against what k4arecorder writes and
/// against the frame bounds (core/io/frame.h), before any image is read.
MkvLayout tracksOf(const Mkv& mkv, const std::string& path) {
  MkvLayout l;
  const AVCodecParameters& d = mkv.params(mkv.depth());
  l.depthWidth = d.width;
  l.depthHeight = d.height;
  if (d.width <= 0 || d.height <= 0)
    throw BadInputError(path, "its DEPTH track gives no image size (" + std::to_string(d.width) + "x" + std::to_string(d.height) + ")");
  io::checkFrameSizeBound(path, l.depthWidth, l.depthHeight, false, "the DEPTH track's");
  if (fourcc(d) != "b16g")
    throw BadInputError(path, "its DEPTH track holds '" + fourcc(d) + "' images; k4arecorder writes 16-bit 'b16g' depth");
  l.hasIr = mkv.ir() >= 0;
  if (l.hasIr && fourcc(mkv.params(mkv.ir())) != "b16g")
    throw BadInputError(path, "its IR track holds '" + fourcc(mkv.params(mkv.ir())) + "' images, not 16-bit 'b16g'");
  if (mkv.colour() >= 0) {
    const AVCodecParameters& c = mkv.params(mkv.colour());
    l.hasColour = true;
    l.colourWidth = c.width;
    l.colourHeight = c.height;
    if (c.width <= 0 || c.height <= 0)
      throw BadInputError(path, "its COLOR track gives no image size (" + std::to_string(c.width) + "x" + std::to_string(c.height) + ")");
    io::checkFrameSizeBound(path, l.colourWidth, l.colourHeight, true, "the COLOR track's");
    if (c.codec_id == AV_CODEC_ID_MJPEG || fourcc(c) == "MJPG")
      l.colourCodec = "MJPEG";
    else if (fourcc(c) == "BGRA")
      l.colourCodec = "BGRA";
    else
      throw BadInputError(path, "its COLOR track holds '" + fourcc(c) + "' images; MJPEG and BGRA are read (record with "
                                "--color-format MJPG or BGRA)");
  }
  return l;
}

}  // namespace

MkvLayout scanAzureMkv(const std::string& path) {
  Mkv mkv(path);
  MkvLayout l = tracksOf(mkv, path);
  l.calibrationJson = mkv.calibration();
  std::vector<std::int64_t> depthTimes, colourTimes;
  Packet pkt(mkv.av());
  int err = 0;
  // A time the pairing below can subtract: a packet without one (FFmpeg's AV_NOPTS_VALUE, the
  // lowest int64) or beyond 2^62 ns (146 years) is damage (the fuzzer found the overflow).
  const auto usableTime = [&](const char* what, size_t index) {
    const std::int64_t t = mkv.nanoseconds(*pkt.p);
    constexpr std::int64_t kLimit = std::int64_t(1) << 62;
    if (t == AV_NOPTS_VALUE || t > kLimit || t < -kLimit)
      throw BadInputError(path, std::string("its ") + what + " image number " + std::to_string(index + 1) +
                                    (t == AV_NOPTS_VALUE ? " has no timestamp" : " has a timestamp out of range") +
                                    ": the file is damaged");
    return t;
  };
  while ((err = mkv.av().read_frame(mkv.ctx(), pkt.p)) >= 0) {
    if (pkt.p->stream_index == mkv.depth()) depthTimes.push_back(usableTime("depth", depthTimes.size()));
    if (pkt.p->stream_index == mkv.colour()) colourTimes.push_back(usableTime("colour", colourTimes.size()));
    pkt.unref();
  }
  if (err != AVERROR_EOF)
    throw BadInputError(path, "stops being readable after " + std::to_string(depthTimes.size()) + " depth images: " +
                                  avError(mkv.av(), err));
  if (depthTimes.empty()) throw BadInputError(path, "its DEPTH track holds no images");
  std::sort(depthTimes.begin(), depthTimes.end());
  std::sort(colourTimes.begin(), colourTimes.end());
  // Pairs: the colour image nearest each depth image, within half the smallest depth interval
  // (k4arecorder gives a capture's images the same time, or apart by the depth delay).
  std::int64_t interval = 100000000;  // 0.1 s for a single capture
  for (size_t i = 1; i < depthTimes.size(); ++i) interval = std::min(interval, depthTimes[i] - depthTimes[i - 1]);
  std::vector<bool> used(colourTimes.size(), false);
  for (std::int64_t t : depthTimes) {
    MkvCapture c;
    c.depthNs = t;
    const auto it = std::lower_bound(colourTimes.begin(), colourTimes.end(), t);
    std::int64_t best = -1, gap = interval / 2 + 1;
    for (auto j = it == colourTimes.begin() ? it : it - 1; j != colourTimes.end() && j <= it; ++j)
      if (std::llabs(*j - t) < gap) gap = std::llabs(*j - t), best = j - colourTimes.begin();
    if (best >= 0) {
      c.colourNs = colourTimes[static_cast<size_t>(best)];
      used[static_cast<size_t>(best)] = true;
    }
    l.captures.push_back(c);
  }
  l.unpairedColour = static_cast<int>(std::count(used.begin(), used.end(), false));
  return l;
}

MkvImages readAzureMkvCapture(const std::string& path, const MkvCapture& capture) {
  auto opened = std::make_unique<Mkv>(path);
  const MkvLayout layout = tracksOf(*opened, path);
  // From the last key point before the earlier of the two images; every image is a key frame.
  // Through the index when it has such a point. When it has none (no index, or the colour image
  // comes before the first indexed time: colour taken before depth, as k4arecorder's
  // --depth-delay makes it), the demuxer's seek fails or lands past the images (found with a
  // written recording, whose first colour image was then "missing"); then from the start of a
  // fresh open.
  const std::int64_t from = capture.colourNs >= 0 ? std::min(capture.depthNs, capture.colourNs) : capture.depthNs;
  bool fromStart = opened->av().seek_frame(opened->ctx(), opened->depth(), opened->toStream(opened->depth(), from),
                                           AVSEEK_FLAG_BACKWARD) < 0;
  if (fromStart) opened = std::make_unique<Mkv>(path);
  const std::int64_t until = std::max(capture.depthNs, capture.colourNs) + 1000000000;  // one second past: give up
  MkvImages out;
  bool haveDepth = false, haveIr = !layout.hasIr, haveColour = capture.colourNs < 0, first = true;
  Packet pkt(opened->av());
  while (!(haveDepth && haveIr && haveColour)) {
    const Mkv& mkv = *opened;
    const int err = mkv.av().read_frame(mkv.ctx(), pkt.p);
    const std::int64_t t = err < 0 ? 0 : mkv.nanoseconds(*pkt.p);
    if (first && !fromStart && (err < 0 || t > from)) {  // the seek went past: start again from the start
      if (err >= 0) pkt.unref();
      opened = std::make_unique<Mkv>(path);
      fromStart = true;
      continue;
    }
    first = false;
    if (err < 0) break;
    const int s = pkt.p->stream_index;
    if (t > until) {
      pkt.unref();
      break;
    }
    if (s == mkv.depth() && t == capture.depthNs && !haveDepth) {
      out.depth = big16(*pkt.p, layout.depthWidth, layout.depthHeight, path, "depth", t);
      haveDepth = true;
    } else if (s == mkv.ir() && t == capture.depthNs && !haveIr) {
      out.ir = big16(*pkt.p, layout.depthWidth, layout.depthHeight, path, "IR", t);
      haveIr = true;
    } else if (s == mkv.colour() && t == capture.colourNs && !haveColour) {
      if (layout.colourCodec == "MJPEG") {
        // The JPEG's own size first: one that is not the track's is refused before its pixels are
        // allocated (the fuzzer's: a 3.7 KB packet whose header asked for 2.4 GB).
        const auto notJpeg = [&](const std::string& why) {
          return BadInputError(path, "the colour image at " + seconds(t) + " is not a readable JPEG (" + why + ")");
        };
        const auto size = static_cast<size_t>(pkt.p->size);
        if (io::codecs::sniffFormat(pkt.p->data, size) != io::codecs::Format::Jpeg) throw notJpeg("no JPEG start marker");
        cv::Size jpegSize;
        try {
          jpegSize = io::imageSizeOf(pkt.p->data, size, path, "colour");
        } catch (const BadInputError& e) {
          const std::string what = e.what(), prefix = e.where() + ": ";
          throw notJpeg(what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what);  // not the path again
        }
        if (jpegSize != cv::Size(layout.colourWidth, layout.colourHeight))
          throw BadInputError(path, "the colour image at " + seconds(t) + " is " + std::to_string(jpegSize.width) + "x" +
                                        std::to_string(jpegSize.height) + ", its track says " + std::to_string(layout.colourWidth) +
                                        "x" + std::to_string(layout.colourHeight));
        try {  // as cv::imdecode(IMREAD_COLOR): three channels, EXIF orientation applied
          out.colour = io::codecs::decodeJpeg(pkt.p->data, static_cast<size_t>(pkt.p->size), true);
        } catch (const io::codecs::CodecError& e) {
          throw BadInputError(path, "the colour image at " + seconds(t) + " is not a readable JPEG (" + e.what() + ")");
        }
      } else {
        if (pkt.p->size != layout.colourWidth * layout.colourHeight * 4)
          throw BadInputError(path, "the colour image at " + seconds(t) + " holds " + std::to_string(pkt.p->size) +
                                        " bytes, not a " + std::to_string(layout.colourWidth) + "x" +
                                        std::to_string(layout.colourHeight) + " BGRA image");
        const cv::Mat bgra(layout.colourHeight, layout.colourWidth, CV_8UC4, pkt.p->data);
        cv::cvtColor(bgra, out.colour, cv::COLOR_BGRA2BGR);
      }
      if (out.colour.cols != layout.colourWidth || out.colour.rows != layout.colourHeight)
        throw BadInputError(path, "the colour image at " + seconds(t) + " is " + std::to_string(out.colour.cols) + "x" +
                                      std::to_string(out.colour.rows) + ", its track says " + std::to_string(layout.colourWidth) +
                                      "x" + std::to_string(layout.colourHeight));
      haveColour = true;
    }
    pkt.unref();
  }
  if (!haveDepth) throw BadInputError(path, "the depth image at " + seconds(capture.depthNs) + " is missing: the file is cut short");
  if (!haveIr) throw BadInputError(path, "the IR image at " + seconds(capture.depthNs) + " is missing: the file is cut short");
  if (!haveColour) throw BadInputError(path, "the colour image at " + seconds(capture.colourNs) + " is missing: the file is cut short");
  return out;
}

}  // namespace tof::importers
