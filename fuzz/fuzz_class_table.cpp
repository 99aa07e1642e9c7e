// Class tables as projects and recordings store them (JSON, core/labels/class_table_json).
#include "core/labels/class_table_json.h"
#include "core/serial/json_file.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("classes.json", data, size);
  fuzz::refusedIsFine([&] {
    const nlohmann::json j = serial::readJsonFile(path);
    (void)labels::detail::classTableFromJson(j, path);
    if (j.is_object() && j.contains("classes")) (void)labels::detail::classTableFromJson(j["classes"], path);
  });
  return 0;
}
