#!/usr/bin/env bash
# The MATLAB/Octave conformance runner (spec/CONVENTIONS.md §11): the M package, its runner
# matlab/tools/diffkin_conformance.m and the compiled URDF reader (build/octave), in GNU Octave.
# conformance: lines
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
case "${1:-}" in "" | --lines) ;; *) echo "usage: spec/conformance/run octave [--lines]" >&2; exit 2 ;; esac
"$root/scripts/setup" octave
exec octave-cli --no-history --quiet --no-window-system -p "$root/matlab" -p "$root/matlab/tools" \
  -p "$root/build/octave" --eval "diffkin_conformance('${1:-}')"
