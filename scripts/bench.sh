#!/usr/bin/env bash
# Set up a Debian 12 machine, build Release, run the benchmark suite and write
# docs/bench.md (tables), docs/bench.png (plot) and the README's performance
# table from its JSON output.
#
#   scripts/bench.sh                                   # default: 3 repetitions, about 4 minutes on 2 cores
#   BENCH_ARGS='--benchmark_min_time=2 --benchmark_repetitions=5' scripts/bench.sh   # longer, steadier
#   scripts/bench.sh --benchmark_filter='render/hero'  # extra arguments go to sdfmarch_bench
#
# BUILD_DIR (default build/) is where it builds; BENCH_OUT_DIR (default docs/)
# where the table and plot go; the raw JSON stays in $BUILD_DIR/bench.json.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_packages
configure_and_build

OUT_DIR="${BENCH_OUT_DIR:-$ROOT/docs}"
JSON="$BUILD_DIR/bench.json"
BENCH="$BUILD_DIR/bench/sdfmarch_bench"
read -r -a args <<< "${BENCH_ARGS:---benchmark_repetitions=3}"
mkdir -p "$OUT_DIR"

echo "== running $BENCH ${args[*]} $* (progress on stderr, JSON in $JSON)"
"$BENCH" --benchmark_format=json --benchmark_out="$JSON" --benchmark_out_format=json "${args[@]}" "$@" \
    > "$BUILD_DIR/bench.stdout.json"

echo "== writing $OUT_DIR/bench.md and $OUT_DIR/bench.png"
# (the README's performance block too, from the same run, unless BENCH_OUT_DIR is elsewhere)
readme=()
[ "$OUT_DIR" = "$ROOT/docs" ] && readme=(--readme "$ROOT/README.md")
python3 "$ROOT/scripts/bench_table.py" "$JSON" --md "$OUT_DIR/bench.md" --png "$OUT_DIR/bench.png" "${readme[@]}"
sed -n '/^## Key figures/,/^## Speedup/p' "$OUT_DIR/bench.md" | sed '$d'

# Big scenes (docs/bench.md "Big scenes"): field scenes of 12 to 96 plinths a
# side and scatters of 1,000 to 100,000 capsules, each timed in a process of
# its own (peak memory is the process's). BENCH_BIG=0 skips them (about 3
# minutes on 2 cores).
if [ "${BENCH_BIG:-1}" != 0 ]; then
    BIG="$BUILD_DIR/big"
    mkdir -p "$BIG"
    jsons=()
    for n in 12 24 48 96; do
        python3 "$ROOT/scripts/gen_field_scene.py" "$BIG/field$n.json" --size "$n"
        jsons+=("$BIG/field$n.json")
    done
    for n in 1000 16000 99998; do
        python3 "$ROOT/scripts/gen_scatter_scene.py" "$BIG/scatter$n.json" --count "$n"
        jsons+=("$BIG/scatter$n.json")
    done
    outs=()
    for f in "${jsons[@]}"; do
        out="${f%.json}.bench.json"
        echo "== big scene $(basename "$f")"
        "$BENCH" --big-scene="$f" --benchmark_filter='^big_scene/' --benchmark_format=json --benchmark_out="$out" \
            --benchmark_out_format=json > /dev/null
        outs+=("$out")
    done
    python3 "$ROOT/scripts/big_scenes.py" "$OUT_DIR/bench.md" "$OUT_DIR/bench_big.png" "${outs[@]}"
fi
