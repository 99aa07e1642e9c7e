include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)
if(TOF_BUILD_FUZZERS)
  # libFuzzer targets, one per reader (docs/reliability.md). The fuzz preset: clang, tof_core built
  # with -fsanitize=fuzzer-no-link,address,undefined, the targets linked with -fsanitize=fuzzer
  # (libFuzzer's main). scripts/fuzz.sh builds and runs them.
  foreach(t IN LISTS TOF_FUZZ_TARGETS)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE tof_core nlohmann_json::nlohmann_json)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
  # The list scripts/fuzz.sh runs.
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${TOF_FUZZ_TARGETS}")
  return()
endif()

# The normal build: every target in one program, tof_fuzz_replay (replay_main.cpp), each
# target's entry point renamed so that they link side by side. It keeps fuzz/ compiling with the
# compiler and warnings of CI and replays seeds and their mutations (tests/CMakeLists.txt).
set(declarations "")
set(table "")
set(sources "")
foreach(t IN LISTS TOF_FUZZ_TARGETS)
  list(APPEND sources fuzz_${t}.cpp)
  set_source_files_properties(fuzz_${t}.cpp PROPERTIES COMPILE_DEFINITIONS "LLVMFuzzerTestOneInput=tofFuzz_${t}")
  string(APPEND declarations "extern \"C\" int tofFuzz_${t}(const std::uint8_t*, std::size_t); ")
  string(APPEND table "{\"${t}\", tofFuzz_${t}}, ")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_replay_targets.h CONTENT
  "#pragma once\n#include <cstddef>\n#include <cstdint>\n#define TOF_FUZZ_REPLAY_DECLARATIONS ${declarations}\n#define TOF_FUZZ_REPLAY_TABLE ${table}\n")
add_executable(tof_fuzz_replay replay_main.cpp ${sources})
target_include_directories(tof_fuzz_replay PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(tof_fuzz_replay PRIVATE tof_core tof_warnings nlohmann_json::nlohmann_json)
