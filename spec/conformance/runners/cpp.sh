#!/usr/bin/env bash
# The C++ conformance runner (spec/CONVENTIONS.md §11): cpp/tools/conformance.cpp, built on
# first use and again when the headers or the tool are newer; build output goes to standard error.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
"$root/scripts/setup" system
build="$root/build/conformance-cpp"
if [ ! -x "$build/diffkin_conformance" ] ||
  [ -n "$(find "$root/cpp/include" "$root/cpp/tools" -newer "$build/diffkin_conformance" -type f | head -1)" ]; then
  cmake -S "$root/cpp" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDIFFKIN_BUILD_TESTS=OFF -DDIFFKIN_INSTALL=OFF >&2
  cmake --build "$build" --target diffkin_conformance >&2
fi
exec "$build/diffkin_conformance"
