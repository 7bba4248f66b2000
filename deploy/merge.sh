#!/usr/bin/env bash
# Merges the parts that deploy/shard.sh wrote into the final images, refusing to write anything if a
# part is missing, damaged, of another scene or other settings, or overlaps another.
#
# Environment:
#   OUT_DIR    where the parts are (default: ./parts)
#   SHARDS     if set, exactly this many parts must be there
#   IMAGE      output path without extension (default: $OUT_DIR/image); writes .exr and .png
#   CHERENKOV  the cherenkov binary (default: cherenkov on PATH)
set -euo pipefail

OUT_DIR="${OUT_DIR:-parts}"
IMAGE="${IMAGE:-$OUT_DIR/image}"
CHERENKOV="${CHERENKOV:-cherenkov}"

shopt -s nullglob
files=()
for p in "$OUT_DIR"/part-[0-9]*.partial; do
    case "$p" in
        *.checkpoint.partial) ;; # an unfinished shard's checkpoint, not a part
        *) files+=("$p") ;;
    esac
done
if [ "${#files[@]}" -eq 0 ]; then
    echo "error: no parts in $OUT_DIR" >&2
    exit 1
fi
if [ -n "${SHARDS:-}" ] && [ "${#files[@]}" -ne "$SHARDS" ]; then
    echo "error: ${#files[@]} of $SHARDS parts in $OUT_DIR; run the missing shards first" >&2
    exit 1
fi
exec "$CHERENKOV" merge "${files[@]}" --complete -o "$IMAGE.exr" -o "$IMAGE.png"
