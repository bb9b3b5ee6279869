#!/bin/sh
# batch's throughput at -j 1 and -j 2 (issue 21): 200 pairs synthesised from
# the four 256x256 test images (crops of 40..100 px a side at seeded places,
# upscaled by 0.8..2.0, each the template of its own image), then each -j run
# RUNS times; prints every run's pairs a second (batch --timing's summary)
# and their median. Run from the repository's top after `make tools`:
#   sh tests/bench_batch.sh [TOOL] [RUNS]
# The machine's other load moves the figures: quote medians.
set -eu
tool=${1:-build/host/evoreg}
runs=${2:-3}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
awk -v dir="$dir" 'BEGIN {
    srand(21)
    split("astronaut camera coins text", scenes, " ")
    for (k = 0; k < 200; ++k) {
        scene = "tests/data/" scenes[k % 4 + 1] ".png"
        w = 40 + int(rand() * 61); h = 40 + int(rand() * 61)
        x = int(rand() * (257 - w)); y = int(rand() * (257 - h))
        f = 0.8 + int(rand() * 121) / 100
        printf "%s %s %d,%d,%d,%d %.2f %s/t%03d.png\n", scene, scene, x, y, w, h, f, dir, k
    }
}' | while read -r scene _ crop upscale out; do
    "$tool" synth "$scene" --crop "$crop" --upscale "$upscale" -o "$out" > /dev/null
    echo "$scene,$out" >> "$dir/pairs.csv"
done
for j in 1 2; do
    rates=""
    for r in $(seq "$runs"); do
        rate=$("$tool" batch --pairs "$dir/pairs.csv" -j "$j" --timing 2> /dev/null |
               sed -n 's/.* \([0-9.]*\) pairs\/s on .*/\1/p' || true)
        rates="$rates $rate"
    done
    median=$(echo "$rates" | tr ' ' '\n' | sed '/^$/d' | sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}')
    echo "-j $j: pairs/s$rates; median $median"
done
