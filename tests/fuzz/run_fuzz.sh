#!/usr/bin/env bash
# Builds the CoLa-A fuzz target with clang's libFuzzer (+ASan/UBSan) and runs it for a bounded
# time on a copy of the seed corpus. Usage: run_fuzz.sh SOURCE_DIR WORK_DIR SECONDS [TARGET]
# TARGET: cola (framer + CoLa-A decoders, corpus tests/data/fuzz) or recordings (ROS 1 bag
# walker, MCAP reader, CDR decoders, CARMEN parser; corpus tests/data/fuzz_recordings).
set -euo pipefail
src=$1
work=$2
seconds=${3:-30}
target=${4:-cola}
mkdir -p "$work"
cxx=$(command -v clang++ || true)
if [ -z "$cxx" ]; then
  echo "run_fuzz: clang++ not found (installer/deps.sh test installs it)" >&2
  exit 1
fi
launcher=$(command -v ccache || true)
if [ "$target" = recordings ]; then
  bin="$work/recording_fuzz"
  sources=(io/ros_bag_reader.cpp io/carmen_log_reader.cpp io/mcap_reader.cpp io/bag_contents.cpp
           io/byte_source.cpp io/chunk_codec.cpp io/cdr.cpp io/ros_messages.cpp)
  harness="$src/tests/fuzz/recording_fuzz.cpp"
  corpus_src="$src/tests/data/fuzz_recordings"
  libs=(-lbz2 -lroslz4 -lzstd -llz4 -lz)
else
  bin="$work/cola_fuzz"
  sources=(sensor/cola_framer.cpp sensor/cola_tokenizer.cpp sensor/cola_commands.cpp
           sensor/scan_data_telegram.cpp sensor/lms100_types.cpp)
  harness="$src/tests/fuzz/cola_fuzz.cpp"
  corpus_src="$src/tests/data/fuzz"
  libs=()
fi
objs=()
for s in "${sources[@]}"; do
  o="$work/$(basename "${s%.cpp}").o"
  $launcher "$cxx" -std=c++17 -O1 -g -fsanitize=fuzzer-no-link,address,undefined -I"$src/engine" -c "$src/engine/$s" -o "$o"
  objs+=("$o")
done
$launcher "$cxx" -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -I"$src/engine" \
  "$harness" "${objs[@]}" "${libs[@]}" -o "$bin"
# Work on a copy: the committed seed corpus is never rewritten.
rm -rf "$work/corpus" && mkdir -p "$work/corpus"
cp "$corpus_src"/* "$work/corpus/"
cd "$work"
UBSAN_OPTIONS=halt_on_error=1 "$bin" -max_total_time="$seconds" -rss_limit_mb=1024 -max_len=16384 \
  -timeout=10 -print_final_stats=1 corpus 2>&1 | tail -n 25
rc=${PIPESTATUS[0]}
echo "run_fuzz: libFuzzer exit code $rc"
exit "$rc"
