#!/usr/bin/env bash
# Side-by-side speed of cherenkov and pbrt-v3 on the same scenes, in one run on one machine.
#
# Usage: scripts/bench-vs-pbrt-v3.sh [--threads N] [--repeat R] [--quick] [--scaling] [--before BIN] [CASE...]
#   CASE: path512 sppm512 sppm256 fog256 beam (default: all but beam)
#   --quick renders the same scenes at a quarter of the samples / iterations, for a smoke run.
#   --scaling also renders ours with one thread and prints the speed-up of N threads over one.
#   --before BIN also runs another cherenkov binary (an older build) in the same run and prints
#     its time over ours.
#   beam is the built-in example as measured on 2026-12-16 (crates/render/benches/data/
#     cornell-beam-2026-12-16.pbrt: cornell-beam, 256x256, 32 x 300,000 photons). pbrt-v3 has no
#     Cherenkov light, so its row is pbrt-v3 on sppm256 in the same run: the ratio of the two is a
#     time measured in units of the machine's speed, comparable across runs and machines.
#
# pbrt-v3 is found on PATH as `pbrt-v3` (and `pbrt-v3-spectral` for its 60-bin spectral build); the
# script says so when a peer is absent and measures ours alone. Both are run one after the other, each
# case R times, alternating, and the script prints the median wall time of each, the ratio, our
# rays/s or photons/s as cherenkov reports them, and the peak resident memory (GNU time, when present).
# With GNU time, ours also gets "threads busy": its CPU time over threads x wall time in the same run,
# a measure of load balance that the machine's drift between runs does not move (--scaling's ratio
# of two runs does).
# Where a case has converged renders (tests/data/references/), the error of each renderer's last image
# against its own is printed too (mean relative error of pixel luminance and of 16x16 block means).
# Wall-clock figures swing from run to run on a shared machine: read the ratio, taken in the same run.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
threads=2
repeat=1
quick=0
cases=()
scaling=0
before=""
while [ $# -gt 0 ]; do
    case "$1" in
        --scaling) scaling=1; shift ;;
        --before) before="$2"; shift 2 ;;
        --threads) threads="$2"; shift 2 ;;
        --repeat) repeat="$2"; shift 2 ;;
        --quick) quick=1; shift ;;
        -h|--help) sed -n 2,21p "$0"; exit 0 ;;
        *) cases+=("$1"); shift ;;
    esac
done
[ ${#cases[@]} -eq 0 ] && cases=(path512 sppm512 sppm256 fog256)

ours="$root/target/release/cherenkov"
(cd "$root" && cargo build --release -q -p cherenkov && cargo build --release -q -p cherenkov-film --example compare)
compare="$root/target/release/examples/compare"
refs="$root/tests/data/references"
box="$root/crates/scene/tests/data/cornell-box"
beam="$root/crates/render/benches/data/cornell-beam-2026-12-16.pbrt"
if [ -n "$before" ] && [ ! -x "$before" ]; then echo "# --before $before: not an executable" >&2; exit 2; fi
fog="$root/crates/scene/tests/data/cornell-fog"

peers=()
for p in pbrt-v3 pbrt-v3-spectral; do
    if command -v "$p" >/dev/null 2>&1; then peers+=("$p"); else echo "# $p not on PATH: not measured"; fi
done
gnutime=""
[ -x /usr/bin/time ] && gnutime=/usr/bin/time

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# scene file, our extra flags, pbrt-v3's extra flags for each case
scene_of() {
    case "$1" in
        path512) echo "$box/cornell-glass-path-512.pbrt" ;;
        sppm512) echo "$box/cornell-glass-sppm-512.pbrt" ;;
        sppm256) echo "$box/cornell-glass-sppm-256.pbrt" ;;
        fog256) echo "$fog/cornell-fog-volpath-256.pbrt" ;;
        beam) echo "$beam" ;;
        *) echo "unknown case $1" >&2; exit 2 ;;
    esac
}

# The converged image of a case by renderer $2 (ours or pbrt-v3), if the repository has one
# (tests/data/references/README.md): each renderer's error is measured against its own converged
# render, as a spectral renderer's image of an RGB scene differs from an RGB renderer's by the colour
# conversion (about 2 % of luminance in 16x16 blocks here), which is not an error of either.
reference_of() {
    case "$2:$1" in
        ours:sppm512 | ours:sppm256) echo "$refs/cherenkov-glass-sppm-256-4096.exr" ;;
        ours:path512) echo "$refs/cherenkov-glass-path-256-1024.exr" ;;
        pbrt-v3:path512) echo "$refs/cornell-glass-path-256-ref.exr" ;;
        pbrt-v3:sppm512 | pbrt-v3:sppm256) echo "$refs/cornell-glass-sppm-256-ref.exr" ;;
        pbrt-v3:fog256) echo "$refs/cornell-fog-128-ref.exr" ;;
        *) echo "" ;;
    esac
}

# "pixel% block%": the mean relative error of pixel luminance and of 16x16 block means of an image
# against the reference (a larger image is averaged down to the reference's size first).
error_of() {
    local px blk
    px=$("$compare" "$1" "$2" 1 | sed -n 's/.*luminance: mean rel. error \([0-9.]*\) %.*/\1/p')
    blk=$("$compare" "$1" "$2" 16 | sed -n 's/.*luminance: mean rel. error \([0-9.]*\) %.*/\1/p')
    echo "error vs its reference: pixels ${px}%, 16x16 blocks ${blk}%"
}

# A copy of the scene with a quarter of the samples / iterations (for --quick), beside the original so
# that its Include paths resolve.
scene_for_run() {
    local f="$1"
    if [ "$quick" = 0 ]; then echo "$f"; return; fi
    local q="$(dirname "$f")/.bench-quick-$(basename "$f")"
    perl -pe 's/("integer (?:pixelsamples|iterations)" \[ *)(\d+)/$1.($2 >= 4 ? int($2 \/ 4) : 1)/ge' "$f" >"$q"
    echo "$q"
}

# Runs a command, prints "seconds peak_kib cpu_seconds" (the last two "-" without GNU time)
timed() {
    local log="$tmp/log"
    local start end
    start=$(date +%s.%N)
    if [ -n "$gnutime" ]; then
        "$gnutime" -f "%M %U %S" -o "$tmp/mem" "$@" >"$log" 2>&1 || { cat "$log" >&2; return 1; }
    else
        "$@" >"$log" 2>&1 || { cat "$log" >&2; return 1; }
    fi
    end=$(date +%s.%N)
    local mem="-" cpu="-"
    if [ -n "$gnutime" ]; then
        read -r mem user sys < <(tail -1 "$tmp/mem")
        cpu=$(echo "$user + $sys" | bc -l)
    fi
    echo "$(echo "$end - $start" | bc -l) $mem $cpu"
}

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

echo "# $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, $threads threads, $(uname -m), repeat $repeat$( [ $quick = 1 ] && echo ', quick')"
printf "%-8s %-18s %10s %10s %8s  %s\n" case renderer seconds peak_MiB ratio note
for c in "${cases[@]}"; do
    scene="$(scene_for_run "$(scene_of "$c")")"
    [ -f "$scene" ] || { echo "# $c: $scene missing"; continue; }
    # The peers' scene: the same one, or for the Cherenkov scene the 256x256 SPPM Cornell box.
    peer_scene="$scene"
    [ "$c" = beam ] && peer_scene="$(scene_for_run "$(scene_of sppm256)")"
    declare -A secs=() mems=()
    note=""
    busy=""
    renderers=(ours)
    [ -n "$before" ] && renderers+=(before)
    [ "$scaling" = 1 ] && renderers+=(ours-1thread)
    for ((i = 0; i < repeat; i++)); do
        read -r s m cpu < <(timed "$ours" render "$scene" --threads "$threads" -o "$tmp/ours.exr")
        secs[ours]+="$s "; mems[ours]=$m
        # The share of the threads' time spent working, from this run alone (the machine's drift
        # between runs cancels): one minus it is what load imbalance and serial parts cost.
        [ "$cpu" != "-" ] && busy+="$(echo "100 * $cpu / ($threads * $s)" | bc -l) "
        note=$(grep -Eo '[0-9.]+ M?(rays|photons|samples)/s' "$tmp/log" | head -1 || true)
        if [ -n "$before" ]; then
            read -r s m _ < <(timed "$before" render "$scene" --threads "$threads" -o "$tmp/before.exr")
            secs[before]+="$s "; mems[before]=$m
        fi
        if [ "$scaling" = 1 ]; then
            read -r s m _ < <(timed "$ours" render "$scene" --threads 1 -o "$tmp/ours1.exr")
            secs[ours-1thread]+="$s "; mems[ours-1thread]=$m
        fi
        for p in "${peers[@]}"; do
            (cd "$(dirname "$peer_scene")" && read -r s m _ < <(timed "$p" --nthreads "$threads" --outfile "$tmp/$p.exr" "$peer_scene") && echo "$s $m" >"$tmp/$p.res")
            read -r s m <"$tmp/$p.res"
            secs[$p]+="$s "; mems[$p]=$m
        done
    done
    ours_med=$(echo "${secs[ours]}" | tr ' ' '\n' | grep . | median)
    declare -A errs=()
    if [ "$quick" = 0 ]; then
        for r in ours "${peers[@]}"; do
            img="$tmp/$r.exr"
            ref="$(reference_of "$c" "$r")"
            [ -n "$ref" ] && [ -f "$ref" ] && [ -f "$img" ] && errs[$r]=$(error_of "$img" "$ref")
        done
    fi
    for r in "${renderers[@]}" "${peers[@]}"; do
        med=$(echo "${secs[$r]}" | tr ' ' '\n' | grep . | median)
        mem="${mems[$r]}"
        [ "$mem" != "-" ] && mem=$(echo "$mem / 1024" | bc)
        ratio="-"
        label="$r"
        extra=""
        case "$r" in
            ours)
                extra="$note"
                [ -n "$busy" ] && extra="$extra${extra:+; }threads busy $(printf "%.1f" "$(echo "$busy" | tr ' ' '\n' | grep . | median)") %"
                ;;
            ours-1thread) ratio=$(printf "%.2fx" "$(echo "$med / $ours_med" | bc -l)"); extra="speed-up of $threads threads over 1" ;;
            before) ratio=$(printf "%.2fx" "$(echo "$med / $ours_med" | bc -l)"); extra="$before" ;;
            *)
                ratio=$(printf "%.2fx" "$(echo "$med / $ours_med" | bc -l)")
                if [ "$c" = beam ]; then label="$r(sppm256)"; extra="ours on beam = $(printf "%.2f" "$(echo "$ours_med / $med" | bc -l)") x $r on sppm256"; fi
                ;;
        esac
        [ -n "${errs[$r]:-}" ] && extra="$extra${extra:+; }${errs[$r]}"
        printf "%-8s %-18s %10.2f %10s %8s  %s\n" "$c" "$label" "$med" "$mem" "$ratio" "$extra"
    done
    if [ "$quick" = 1 ]; then
        rm -f "$scene"
        [ "$peer_scene" != "$scene" ] && rm -f "$peer_scene"
    fi
    unset secs mems errs
done
echo "# ratio = other seconds / our seconds (above 1: we are faster; for ours-1thread: the thread speed-up)"
