// Digests: FNV-1a (stored documents' integrity checks) and XXH3-64 (training-data fingerprints).
#include "core/serial/digest.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "core/serial/json_file.h"

namespace tof {

TEST(Digest, FnvAndXxh3GiveTheirReferenceValues) {
  // Published test vectors: FNV-1a 64 of "a", XXH3-64 of the empty input with seed 0.
  EXPECT_EQ(serial::fnv1a("a", 1), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(serial::xxh3("", 0), 0x2d06800538d394c2ull);
  EXPECT_EQ(serial::hex64(0x2d06800538d394c2ull), "2d06800538d394c2");
}

TEST(Digest, ModelFilesKeepTheirContentDigest) {
  // Stored models carry this digest of their content: it must not change from build to build
  // (value computed independently, FNV-1a with the models' basis over the text {"a":1}).
  EXPECT_EQ(serial::contentDigest(nlohmann::json{{"a", 1}}), "32e51dac937672f3");
}

TEST(Digest, Xxh3ChangesWithEveryByteAndTheSeed) {
  std::vector<unsigned char> data(1000);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<unsigned char>(i * 7);
  std::set<std::uint64_t> seen = {serial::xxh3(data.data(), data.size()), serial::xxh3(data.data(), data.size(), 1)};
  for (size_t i = 0; i < data.size(); ++i) {
    data[i] ^= 1;
    seen.insert(serial::xxh3(data.data(), data.size()));
    data[i] ^= 1;
  }
  EXPECT_EQ(seen.size(), data.size() + 2);  // no two alike
}

}  // namespace tof
