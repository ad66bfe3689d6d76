#!/usr/bin/env bash
# AngioFusion under AddressSanitizer and UndefinedBehaviorSanitizer (GCC's, as the normal build):
#   scripts/sanitize.sh [BUILD_DIR] [--no-python]        (./run sanitize calls it)
# Builds the whole project in BUILD_DIR (default build/asan, -O1 with assertions on; with
# --no-python only the test programs the first step runs), then runs
#   1. the core GoogleTests and the VTK-level tests (every test without a label; the fuzz
#      harnesses have their own sanitizers), leaks checked;
#   2. the pvpython tests (label pvpython, not the network ones), with the sanitizer runtimes
#      preloaded into Debian's uninstrumented pvpython and leak checking off (Python and ParaView
#      hold their objects to the end of the process).
# Any sanitizer report fails the test that made it. Prints the minutes each phase took.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build/asan}
python=1
if [ "${2:-}" = "--no-python" ]; then python=0; fi
jobs=$(nproc 2>/dev/null || echo 2)
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1"

start=$(date +%s)
# The sanitized build runs the pvpython tests 10 to 60 times slower (the documentation examples
# 50 to 60 times, with the machine shared): their time limits times 16.
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON -DBUILD_TESTING=ON \
  -DANGIOFUSION_TEST_TIMEOUT_FACTOR=16 \
  -DCMAKE_C_FLAGS_RELEASE="-O1" -DCMAKE_CXX_FLAGS_RELEASE="-O1" \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
if [ "$python" = 1 ]; then
  cmake --build "$dir" --parallel "$jobs"
else
  # Only what the native tests need: the cores' test programs and the VTK-level tests.
  targets=$(ninja -C "$dir" -t targets all | sed -n 's/^\([A-Za-z]*Tests\): phony$/\1/p')
  # shellcheck disable=SC2086
  cmake --build "$dir" --parallel "$jobs" --target $targets
fi
built=$(date +%s)

status=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# allocator_may_return_null: an allocation too large for memory throws std::bad_alloc (which the
# request guard turns into an error) rather than ending the process, as without ASan.
ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1:strict_string_checks=1 \
  ctest --test-dir "$dir" --output-on-failure -j "$jobs" -LE "pvpython|gui|network|layout|fuzz" || status=1
native=$(date +%s)

if [ "$python" = 1 ]; then
  # The sanitizer runtimes must come first in a process whose executable is not instrumented.
  runtimes="$(gcc -print-file-name=libasan.so):$(gcc -print-file-name=libubsan.so)"
  LD_PRELOAD="$runtimes" ASAN_OPTIONS=detect_leaks=0:verify_asan_link_order=0:allocator_may_return_null=1 \
    ctest --test-dir "$dir" --output-on-failure -j "$jobs" -L pvpython -LE network || status=1
fi
done=$(date +%s)
echo "sanitize: build $(( (built - start) / 60 )) min $(( (built - start) % 60 )) s," \
  "core and VTK-level tests $(( (native - built) / 60 )) min $(( (native - built) % 60 )) s," \
  "pvpython tests $(( (done - native) / 60 )) min $(( (done - native) % 60 )) s"
exit "$status"
