#!/usr/bin/env bash
# Build and run AngioFusion's fuzz harnesses (libFuzzer + AddressSanitizer + UBSan, clang-14).
#
#   Testing/Fuzz/run_fuzz.sh [--build-dir DIR] [--runs N | --time SECONDS] [--no-build]
#                            [--build-only] [HARNESS...]
#
# Configures and builds Testing/Fuzz in DIR (default build/fuzz), writes the seed corpora
# (make_seeds.py) into DIR/seeds, then runs each harness (all of them by default) on its corpus
# DIR/corpus/<harness>, which keeps what each run found, for N executions (default 1,000,000) or
# SECONDS. Logs go to DIR/logs/<harness>.log, inputs that crash or break an invariant to
# DIR/findings/<harness>/, one line per harness (executions, coverage, features, corpus,
# findings of this run) to DIR/summary.txt. Exits 1 when any harness found something.
set -euo pipefail
cd "$(dirname "$0")/../.."

build_dir=build/fuzz
runs=1000000
seconds=""
build=1
run=1
harnesses=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --runs) runs=$2; seconds=""; shift 2 ;;
    --time) seconds=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --build-only) run=0; shift ;;
    -*) echo "run_fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) harnesses+=("$1"); shift ;;
  esac
done
all=(nifti_header nifti_file dicom_scan slice_geometry angiogram_metadata png_check tiff_check
  fiducial_file frame_model)
if [ ${#harnesses[@]} -eq 0 ]; then harnesses=("${all[@]}"); fi

if [ "$build" = 1 ]; then
  # A lock, so that the Fuzz.* tests that ctest runs side by side build the folder once.
  mkdir -p "$build_dir"
  (
    flock 9
    if [ ! -f "$build_dir/build.ninja" ]; then
      cmake -S Testing/Fuzz -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
    fi
    cmake --build "$build_dir" --parallel "${FUZZ_JOBS:-2}"
    python3 Testing/Fuzz/make_seeds.py "$build_dir/seeds"
  ) 9>"$build_dir/.lock"
fi
[ "$run" = 1 ] || exit 0

mkdir -p "$build_dir/logs"
status=0
for h in "${harnesses[@]}"; do
  corpus="$build_dir/corpus/$h"
  findings="$build_dir/findings/$h"
  mkdir -p "$corpus" "$findings"
  limit=(-runs="$runs")
  if [ -n "$seconds" ]; then limit=(-max_total_time="$seconds"); fi
  log="$build_dir/logs/$h.log"
  stamp="$build_dir/logs/$h.start"
  touch "$stamp"
  # Each input must finish in 10 s and 2 GB; a leak is a finding too.
  set +e
  "$build_dir/fuzz_$h" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" "$build_dir/seeds/$h" >"$log" 2>&1
  rc=$?
  set -e
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  found=$(find "$findings" -type f -newer "$stamp" | wc -l)
  line=$(printf '%-20s executions %-9s cov %-6s ft %-6s corpus %-6s findings %s' "$h" \
    "${executions:-?}" "${cov:-?}" "${ft:-?}" "$(find "$corpus" -type f | wc -l)" "$found")
  echo "$line"
  echo "$(date -u +%FT%TZ) $line" >>"$build_dir/summary.txt"
  if [ "$rc" -ne 0 ]; then
    echo "fuzz_$h stopped (exit $rc); see $log and $findings/" >&2
    grep -E 'ERROR|runtime error|SUMMARY|abort|accepted|refused' "$log" | head -5 >&2 || true
    status=1
  fi
done
exit "$status"
