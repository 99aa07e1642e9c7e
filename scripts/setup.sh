#!/usr/bin/env bash
# One command from a fresh Debian 12 clone to a running workbench or a passing test suite.
#   scripts/setup.sh demo        install packages, build, open the workbench on the demo project
#   scripts/setup.sh test        install packages, build (warnings are errors), run every test
#   scripts/setup.sh screenshot  build, then regenerate resources/screenshots/workbench.png
#   scripts/setup.sh package     install packages, build, then make the .deb in build/ci/package/
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-}"
case "$mode" in
  demo|test|screenshot|package) ;;
  *) echo "usage: scripts/setup.sh demo|test|screenshot|package" >&2; exit 2 ;;
esac

./scripts/install-deps.sh
cmake --preset ci
cmake --build --preset ci

app=build/ci/app/tofworkbench/tofworkbench
xvfb=(xvfb-run -a -s "-screen 0 1600x1000x24")

case "$mode" in
  test)
    ctest --preset ci
    ;;
  demo)
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      exec "$app" --demo
    fi
    shot=build/ci/screenshots/demo.png
    mkdir -p "$(dirname "$shot")"
    echo "No display here (DISPLAY is not set), so the workbench cannot open a window."
    echo "Rendering it under Xvfb instead, to $shot ..."
    "${xvfb[@]}" "$app" --demo --frame 2 --screenshot "$shot"
    echo "Look at $shot, or on a machine with a screen run: $app --demo"
    echo "Headless tools: build/ci/app/tofcli/tofcli --help"
    ;;
  package)
    cpack --config build/ci/CPackConfig.cmake
    echo "Install it with: sudo apt install ./$(ls build/ci/package/*.deb)"
    ;;
  screenshot)
    TOFWORKBENCH_DEMO_DIR="$(mktemp -d)/demo" "${xvfb[@]}" "$app" --demo --frame 2 --screenshot resources/screenshots/workbench.png
    ;;
esac
