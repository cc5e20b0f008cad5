#!/bin/sh
# A local stand-in for a cluster job array: runs the N shards of one `ciberpath bench` as N
# separate processes, at most PARALLEL at a time (default: all), as Slurm's job array or a
# Kubernetes Indexed Job would run them (one shard per task, the task index as I), then merges
# the shard files into the result of the whole bench.
#
#   docs/cluster/local-array.sh N OUT_DIR BENCH_ARGS...
#
# writes OUT_DIR/shard-I.json (and shard-I.log, the shard's stderr) for I = 0..N-1, and
# OUT_DIR/merged.json, which equals the JSON of the unsharded `ciberpath bench BENCH_ARGS`
# (byte for byte for our agent in process; apart from `wall_s` for an external agent).
# BENCH_ARGS must not hold --shard or --json. The binary is $CIBERPATH (default: ciberpath).
#
# A shard's exit code 1 means that some of its runs failed, which the merged result reports:
# only a code above 1 (bad input, an interrupt) fails the array. The exit code is the merge's.
set -eu

if [ "$#" -lt 2 ]; then
    echo "usage: $0 N OUT_DIR BENCH_ARGS..." >&2
    exit 2
fi
count=$1
out=$2
shift 2
bin=${CIBERPATH:-ciberpath}
parallel=${PARALLEL:-$count}
mkdir -p "$out"

# One task of the array, as the cluster would run it with its index.
task() {
    index=$1
    shift
    status=0
    "$bin" bench "$@" --shard "$index/$count" --json "$out/shard-$index.json" \
        >"$out/shard-$index.out" 2>"$out/shard-$index.log" || status=$?
    if [ "$status" -gt 1 ]; then
        echo "shard $index/$count failed with exit code $status (see $out/shard-$index.log)" >&2
        return "$status"
    fi
}

failed=0
index=0
while [ "$index" -lt "$count" ]; do
    running=0
    pids=""
    while [ "$index" -lt "$count" ] && [ "$running" -lt "$parallel" ]; do
        task "$index" "$@" &
        pids="$pids $!"
        running=$((running + 1))
        index=$((index + 1))
    done
    for pid in $pids; do
        wait "$pid" || failed=1
    done
done
if [ "$failed" -ne 0 ]; then
    exit 2
fi

shards=""
index=0
while [ "$index" -lt "$count" ]; do
    shards="$shards $out/shard-$index.json"
    index=$((index + 1))
done
# shellcheck disable=SC2086 # the shard files are separate words
exec "$bin" bench merge $shards --json "$out/merged.json"
