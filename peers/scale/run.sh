#!/bin/sh
# Side-by-side scaling run (issue 12): torvib against scipy on the free-free chain of gen_chain.py.
#
#   peers/scale/run.sh                  # sizes 1000 10000 100000, median of 3 runs each
#   SIZES="1000 10000" RUNS=5 peers/scale/run.sh
#   SIZES= BRANCHED=tree peers/scale/run.sh                              # the branched model only, no chain
#   BRANCHED="tree gearbox" BSIZES="1000 10000 100000" peers/scale/run.sh   # also the branched and geared models
#
# Every figure is a whole process under /usr/bin/time (wall time, peak resident memory):
#   torvib modes CHAIN --count 30 --json   (30 undamped + 30 damped modes, JSON to /dev/null)
#   python3 scale_scipy.py N               (eigsh 30 undamped + eigs 30 damped pairs)
#   torvib response ... --points 10000     (FRF, 10 000 log-spaced frequencies, one run)
#   torvib campbell ... --steps 200        (200 speeds, one run)
# With BRANCHED, the models of gen_branched.py (a hub with branches of 10 inertias; twin engines geared onto one
# wheel) at the sizes BSIZES: torvib modes against scale_scipy_model.py (the same eigsh + eigs on the file's
# matrices, with torvib's shifts), which also prints how far the two answers are apart.
# The table goes to stdout; the raw figures to $OUT (default /tmp/torvib-scale.csv) for plot.py.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=${TORVIB:-$root/target/release/torvib}
sizes=${SIZES-"1000 10000 100000"}
bsizes=${BSIZES:-"1000 10000 100000"}
runs=${RUNS:-3}
out=${OUT:-/tmp/torvib-scale.csv}
[ -x "$exe" ] || { echo "build first: cargo build --release -j 1" >&2; exit 2; }

# one whole-process run: prints "seconds kilobytes"
timed() {
    /usr/bin/time -f "%e %M" -o /tmp/torvib-scale-time.txt "$@" > /dev/null 2>/tmp/torvib-scale-err.txt \
        || { cat /tmp/torvib-scale-err.txt >&2; exit 1; }
    cat /tmp/torvib-scale-time.txt
}

# median of $runs runs: prints "seconds kilobytes" of the median-time run
median() {
    i=0
    : > /tmp/torvib-scale-runs.txt
    while [ $i -lt "$runs" ]; do
        timed "$@" >> /tmp/torvib-scale-runs.txt
        i=$((i + 1))
    done
    sort -n /tmp/torvib-scale-runs.txt | sed -n "$(( (runs + 1) / 2 ))p"
}

echo "tool,task,n,seconds,kb" > "$out"
printf '| N | torvib modes 30+30 | scipy eigsh + eigs | torvib FRF 10 000 freq. | torvib Campbell 200 speeds |\n'
printf '|---|---|---|---|---|\n'
for n in $sizes; do
    model=/tmp/torvib-scale-chain-$n.toml
    python3 "$here/gen_chain.py" "$n" "$model"
    set -- $(median "$exe" modes "$model" --count 30 --json); tm=$1; mm=$2
    set -- $(median python3 "$here/scale_scipy.py" "$n"); ts=$1; ms=$2
    set -- $(timed "$exe" response "$model" --input n0 --output "n$((n - 1))" --from-hz 0.01 --to-hz 100 \
        --points 10000 --log --json); tf=$1; mf=$2
    set -- $(timed "$exe" campbell "$model" --from-rpm 0 --to-rpm 1000 --steps 200 --json); tc=$1; mc=$2
    echo "torvib,modes,$n,$tm,$mm" >> "$out"
    echo "scipy,modes,$n,$ts,$ms" >> "$out"
    echo "torvib,frf,$n,$tf,$mf" >> "$out"
    echo "torvib,campbell,$n,$tc,$mc" >> "$out"
    printf '| %s | %s s, %s MB | %s s, %s MB | %s s, %s MB | %s s, %s MB |\n' "$n" \
        "$tm" $((mm / 1024)) "$ts" $((ms / 1024)) "$tf" $((mf / 1024)) "$tc" $((mc / 1024))
done
echo "(median of $runs runs for the modes columns, one run for FRF and Campbell; raw figures in $out)"

if [ -n "${BRANCHED:-}" ]; then
    printf '\n| model | N | torvib modes 30+30 | scipy eigsh + eigs | agreement |\n|---|---|---|---|---|\n'
    for kind in $BRANCHED; do
        for n in $bsizes; do
            model=/tmp/torvib-scale-$kind-$n.toml
            python3 "$here/gen_branched.py" "$kind" "$n" "$model"
            "$exe" modes "$model" --count 30 --json > /tmp/torvib-scale-$kind-$n.json
            set -- $(median "$exe" modes "$model" --count 30 --json); tm=$1; mm=$2
            set -- $(median python3 "$here/scale_scipy_model.py" "$model" /tmp/torvib-scale-$kind-$n.json); ts=$1; ms=$2
            agree=$(python3 "$here/scale_scipy_model.py" "$model" /tmp/torvib-scale-$kind-$n.json | sed 's/.*against torvib: //')
            echo "torvib,modes-$kind,$n,$tm,$mm" >> "$out"
            echo "scipy,modes-$kind,$n,$ts,$ms" >> "$out"
            printf '| %s | %s | %s s, %s MB | %s s, %s MB | %s |\n' "$kind" "$n" "$tm" $((mm / 1024)) "$ts" $((ms / 1024)) "$agree"
        done
    done
fi
