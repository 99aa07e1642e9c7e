#pragma once
// tofcli bench recording: opening and browsing a long generated recording through the cache.
#include <cstddef>
#include <string>

namespace tofcli {

/// Generates a `frames`-frame 640x480 recording in `folder` (temporary if empty; distinct
/// images hard-linked across the frames so it takes little disk), then times opening it,
/// random frames and playback through a FrameCache of `cacheBytes`, and reports peak memory.
void benchRecording(int frames, std::size_t cacheBytes, const std::string& folder);

}  // namespace tofcli
