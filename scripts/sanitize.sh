#!/usr/bin/env bash
# The test suite under sanitizers, each build in a folder of its own (clang, -O1):
#   build-asan  AddressSanitizer + UndefinedBehaviorSanitizer (and the fuzz targets): every test
#               but those labelled slow (ctest -LE slow), then a short run of each fuzz target
#   build-tsan  ThreadSanitizer: the tests of the thread pools (products, BatchEnv)
# Any sanitizer report stops the program (halt_on_error) and fails its test.
#   bash scripts/sanitize.sh [--fuzz-seconds S (default 20; 0: none)] [asan] [tsan]
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=20
which=()
while [ $# -gt 0 ]; do
  case "$1" in
    --fuzz-seconds) fuzz_seconds=$2; shift 2 ;;
    *) which+=("$1"); shift ;;
  esac
done
[ ${#which[@]} -gt 0 ] || which=(asan tsan)
bash scripts/setup.sh --sanitizers
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
jobs=$(nproc)
common=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DOCEAN_BUILD_BENCH=OFF
        -DOCEAN_WITH_MUJOCO=OFF)
build() {  # folder, cmake options..., -- targets...
  local dir=$1; shift
  local opts=() targets=()
  while [ "$1" != "--" ]; do opts+=("$1"); shift; done; shift
  targets=("$@")
  cmake -S . -B "$dir" "${common[@]}" "${opts[@]}" >/dev/null
  local t0=$SECONDS
  if ! cmake --build "$dir" -j"$jobs" ${targets[@]/#/--target } >"$dir/build.log" 2>&1; then
    tail -n 40 "$dir/build.log" >&2
    echo "sanitize: build of $dir failed (full log: $dir/build.log)" >&2
    exit 1
  fi
  echo "sanitize: built $dir in $((SECONDS - t0)) s"
}
for w in "${which[@]}"; do
  case "$w" in
    asan)
      build build-asan -DOCEAN_SANITIZE=address,undefined -DOCEAN_FUZZ=ON --
      ctest --test-dir build-asan -LE slow -j"$jobs" --timeout 900 --output-on-failure
      if [ "$fuzz_seconds" != 0 ]; then bash scripts/fuzz.sh --no-build --seconds "$fuzz_seconds"; fi
      ;;
    tsan)
      build build-tsan -DOCEAN_SANITIZE=thread -- parallel_test thread_pool_test batch_env_test
      ctest --test-dir build-tsan -R '^(Parallel|ThreadPool|BatchEnv)\.' -j"$jobs" --timeout 900 \
        --output-on-failure
      ;;
    *) echo "sanitize: unknown build '$w' (asan, tsan)" >&2; exit 2 ;;
  esac
done
