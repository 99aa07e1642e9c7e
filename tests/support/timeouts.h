#pragma once
// How long the GUI and widget tests wait for something to happen (QTRY_*_WITH_TIMEOUT,
// QSignalSpy::wait): the time given, times TOF_TEST_TIMEOUT_FACTOR when it is set (1 or more).
// scripts/check-sanitizers.sh sets it to the factor it scales the CTest timeouts by, since the
// sanitizers slow a test 5 to 15 times and a wait that fits a normal build by a margin does not
// fit one under TSan (the evaluation test's 120 s wait took 194 s there, beside other work).
// A wait for something to happen ends when it does, so a longer limit costs nothing when it passes.
#include <cstdlib>

namespace tof::test {

inline int scaledMs(int ms) {
  static const int factor = [] {
    const char* text = std::getenv("TOF_TEST_TIMEOUT_FACTOR");
    const int f = text ? std::atoi(text) : 1;
    return f >= 1 && f <= 100 ? f : 1;
  }();
  return ms * factor;
}

}  // namespace tof::test
