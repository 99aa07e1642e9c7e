#include "app/tofcli/cli_common.h"

#include <tbb/global_control.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <regex>

#include "core/error/errors.h"

namespace tofcli {

tof::ProgressSink stderrProgress(bool quiet) {
  if (quiet) return {};
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto mutex = std::make_shared<std::mutex>();
  return [tty, mutex](long done, long total, const std::string& what) {
    std::lock_guard<std::mutex> lock(*mutex);
    const int pct = total > 0 ? static_cast<int>(100 * done / total) : 0;
    std::fprintf(stderr, tty ? "\r[%3d%%] %s\033[K" : "[%3d%%] %s\n", pct, what.c_str());
    if (tty && done >= total) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

tof::calib::CheckerboardSpec parseBoard(const std::string& board, double squareMm) {
  std::smatch m;
  if (!std::regex_match(board, m, std::regex(R"((\d+)[xX](\d+))")))
    throw tof::InvalidArgumentError("--board must look like 9x6 (inner corners COLSxROWS), not '" + board + "'");
  tof::calib::CheckerboardSpec spec{std::stoi(m[1]), std::stoi(m[2]), squareMm / 1000.0};
  spec.validate();
  return spec;
}

std::vector<int> parseFrameList(const std::string& text) {
  std::vector<int> frames;
  if (text.empty()) return frames;
  std::smatch m;
  const std::regex item(R"((\d+)(?:-(\d+))?)");
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!std::regex_match(part, m, item))
      throw tof::InvalidArgumentError("--frames takes a list like 0-9,15 (not '" + text + "')");
    const int a = std::stoi(m[1]), b = m[2].matched ? std::stoi(m[2]) : a;
    if (b < a) throw tof::InvalidArgumentError("--frames: range " + part + " runs backwards");
    for (int i = a; i <= b; ++i) frames.push_back(i);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return frames;
}

void checkWritable(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(parent))
    throw tof::WriteError(path, "its folder " + parent.string() +
                                    (std::filesystem::exists(parent) ? " is a file, not a folder" : " does not exist"));
  if (::access(parent.c_str(), W_OK) != 0) throw tof::WriteError(path, "its folder " + parent.string() + " is not writable");
}

void addThreadsOption(CLI::App* cmd, int& threads) {
  cmd->add_option("--threads", threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 1024))->capture_default_str();
}

struct ThreadLimit::Impl {
  std::unique_ptr<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(new Impl) {
  if (threads > 0)
    impl_->control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                           static_cast<size_t>(threads));
}

ThreadLimit::~ThreadLimit() = default;

}  // namespace tofcli
