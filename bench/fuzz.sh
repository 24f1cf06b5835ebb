#!/bin/sh
# Fuzzes every mesh reader with libFuzzer under AddressSanitizer and UndefinedBehaviorSanitizer
# (DESIGN §7). Each reader runs for FUZZ_SECONDS (default 300) from a seed corpus made of the
# shared test meshes (copied to a scratch folder, never into the project).
#   bench/fuzz.sh                 all five targets (obj off ply stl, and content detection)
#   FUZZ_SECONDS=3600 bench/fuzz.sh obj
# Crashes are written to $OUT/crashes/<target>/; add each one as a regression test.
set -eu
cd "$(dirname "$0")/.."
SECONDS_EACH=${FUZZ_SECONDS:-300}
OUT=${FUZZ_OUT:-build-fuzz}
MESHES=${ROPENET_MESH_DIR:-../shared/meshes}
TARGETS=${*:-obj off ply stl any}
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ is needed (apt-get install clang libclang-rt-14-dev)"; exit 1; }
mkdir -p "$OUT"
for t in $TARGETS; do
  case $t in
    obj) fmt=kObj ;; off) fmt=kOff ;; ply) fmt=kPly ;; stl) fmt=kStl ;; any) fmt=kUnknown ;;
    *) echo "fuzz.sh: unknown target $t (obj off ply stl any)"; exit 2 ;;
  esac
  bin="$OUT/fuzz_$t"
  clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -DROPENET_FUZZ_FORMAT=$fmt -Iinclude -Isrc -Isrc/intake -I/usr/include/eigen3 \
    bench/fuzz/mesh_reader_fuzz.cpp src/intake/read_mesh.cpp -o "$bin"
  seeds="$OUT/seeds_$t"; corpus="$OUT/corpus_$t"; crashes="$OUT/crashes/$t"
  mkdir -p "$seeds" "$corpus" "$crashes"
  # Seeds: the shared meshes of this format under 2 MB (all of them for content detection).
  find "$MESHES" -type f -size -2M | while read -r f; do
    ext=$(echo "${f##*.}" | tr 'A-Z' 'a-z')
    if [ "$t" = any ] || [ "$ext" = "$t" ]; then cp "$f" "$seeds/"; fi
  done
  if [ "$t" = ply ] || [ "$t" = any ]; then
    # No PLY among the shared meshes: a tetrahedron in ASCII and in binary little endian.
    printf 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' > "$seeds/tetra_ascii.ply"
    python3 -c "
import struct, sys
h = b'ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n'
v = b''.join(struct.pack('<3f', *p) for p in [(0,0,0),(1,0,0),(0,1,0),(0,0,1)])
f = b''.join(struct.pack('<B3i', 3, *t) for t in [(0,2,1),(0,1,3),(0,3,2),(1,2,3)])
open(sys.argv[1], 'wb').write(h + v + f)" "$seeds/tetra_binary.ply"
  fi
  echo "== fuzz_$t: $SECONDS_EACH s, seeds $(ls "$seeds" | wc -l)"
  "$bin" -max_total_time="$SECONDS_EACH" -max_len=262144 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$crashes/" -print_final_stats=1 "$corpus" "$seeds" 2>&1 |
    grep -E "^#[0-9]+ *DONE|stat::number_of_executed_units|ERROR|SUMMARY|Test unit written" || true
  echo "   crashes: $(ls "$crashes" | wc -l)"
done
