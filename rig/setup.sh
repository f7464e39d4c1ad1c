#!/usr/bin/env bash
# Set-up, build and run on a fresh Debian 12 machine (as root).
#   bash rig/setup.sh main   install what is missing, build, run the default scenario on the
#                            full rig (`hil-rig run`: every node its own process, lockstep)
#   bash rig/setup.sh test   install what is missing, build, run every test (also under
#                            AddressSanitizer and UBSan); exits non-zero on any failure
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-main}"

packages=(build-essential cmake libeigen3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev
          nlohmann-json3-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox
          libboost1.74-dev cyclonedds-dev cyclonedds-tools libfastrtps-dev fastddsgen
          can-utils python3 python3-can python3-canmatrix qemu-system-x86 busybox-static iproute2
          xz-utils rt-tests procps nodejs libzstd-dev liblz4-dev zlib1g-dev pkg-config libssl-dev lz4
          openssl)
# The browser tests drive Debian's Chromium headless (playwright-core from npm, tests/js).
[[ "$mode" == test ]] && packages+=(chromium)
# The fuzz targets (tests/fuzz): clang-14 with its libFuzzer runtime; llvm-14 symbolizes findings.
[[ "$mode" == test ]] && packages+=(clang-14 libclang-rt-14-dev llvm-14)
# The format check (test format_check): every tracked C++ file as .clang-format has it.
[[ "$mode" == test ]] && packages+=(clang-format-14)
# The JUnit checks (rig_test_select): xmllint against the schema, junitparser reading the reports.
[[ "$mode" == test ]] && packages+=(libxml2-utils python3-junitparser)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
# npm: Debian's package, unless a Node.js that brings its own npm (e.g. NodeSource's) is there.
command -v npm >/dev/null 2>&1 || missing+=(npm)
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
fi

# The panel's charting library (uPlot, rig/web/package-lock.json), copied into the build's web
# root; and, for the tests, @mcap/core, @foxglove's MCAP, IDL, zstd, lz4 and WebSocket packages,
# playwright-core and ws (tests/js). From the npm registry.
npm ci --prefix rig/web --no-audit --no-fund
[[ "$mode" == test ]] && npm ci --prefix tests/js --no-audit --no-fund

jobs="$(nproc)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"

case "$mode" in
  main)
    ./build/rig/hil-rig run --out out/run
    echo "verdict: out/run/summary.json and out/run/junit.xml, node logs: out/run/logs/"
    echo "the paper's tables and figures: ./build/rig/hil-rig reproduce --out out/reproduce --json out/reproduce.json"
    ;;
  test)
    ctest --test-dir build --output-on-failure -j"$jobs" -LE open
    # The unit tests again under AddressSanitizer and UBSan.
    cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DHIL_SANITIZE=ON -DHIL_BUILD_BENCHMARKS=OFF >/dev/null
    cmake --build build-asan -j"$jobs"
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -L unit
    # The fuzz targets (label fuzz): libFuzzer with ASan and UBSan, each for a short while over its
    # committed corpus and crash reproducers (tests/fuzz/run.sh SECONDS runs them longer).
    CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHIL_FUZZ=ON \
      -DHIL_BUILD_BENCHMARKS=OFF >/dev/null
    cmake --build build-fuzz --target fuzz_targets -j"$jobs"
    ctest --test-dir build-fuzz --output-on-failure -j"$jobs" -L fuzz
    ;;
  *)
    echo "usage: bash rig/setup.sh main|test" >&2
    exit 2
    ;;
esac
