#!/usr/bin/env bash
# Do two `linesample` binaries render the same images, byte for byte?
#
#   scripts/same-images.sh OLD_BIN NEW_BIN [OUTDIR]
#
# Renders a broad set with both binaries to OpenEXR (linear f32, so every bit of every pixel
# counts) and compares the files with `cmp`. The set: every built-in scene at 96×80 and at
# its default size (64² to 256²) × methods line, line:corrected, regular (each with
# `--engine scanline` and `--engine pixel`), point:16, point:4:random and analytic (these
# without `--engine`) × filters gaussian, box, tent, mitchell; then an OBJ cube (two .mtl
# colours) and a glTF triangle fan (per-vertex colours, base64-embedded buffer), written
# here, under several views (`--eye=3,2,4 --fit`, `--shade headlight`, `--cull`, the default
# framing, a view from behind with `--cull`). Every render uses `--threads 2 -q`.
#
# A render refused by BOTH binaries is "skipped" (e.g. line:corrected with a separable
# filter); refused by only one, it is a difference. The EXR writer is deterministic (no
# parallel chunk order), so identical pixels give identical files.
#
# Prints one summary line, `same-images: N compared, M differ, S skipped (refused by both)`,
# then the differing cases, and exits 1 if any differ (2 on a usage error). The images and
# the binaries' error output are kept in OUTDIR (default: a temporary folder, removed when
# nothing differs): OUTDIR/old/CASE.exr, OUTDIR/new/CASE.exr, and CASE.err beside them.
set -uo pipefail

if [ $# -lt 2 ] || [ $# -gt 3 ]; then
  echo "usage: $0 OLD_BIN NEW_BIN [OUTDIR]" >&2
  exit 2
fi
OLD=$1
NEW=$2
for b in "$OLD" "$NEW"; do
  if ! command -v "$b" >/dev/null 2>&1; then
    echo "error: $b is not an executable" >&2
    exit 2
  fi
done
if [ $# -eq 3 ]; then
  OUT=$3
  KEEP=1
else
  OUT=$(mktemp -d "${TMPDIR:-/tmp}/same-images.XXXXXX")
  KEEP=0
fi
mkdir -p "$OUT/old" "$OUT/new" "$OUT/meshes" || exit 2

compared=0
skipped=0
differ=()
skips=()

# one CASE SCENE ARGS...: renders SCENE with both binaries and compares.
one() {
  local name=$1 scene=$2
  shift 2
  local o="$OUT/old/$name.exr" n="$OUT/new/$name.exr" ro=0 rn=0
  rm -f "$o" "$n"
  "$OLD" render "$scene" -o "$o" --threads 2 -q "$@" 2>"$OUT/old/$name.err" || ro=$?
  "$NEW" render "$scene" -o "$n" --threads 2 -q "$@" 2>"$OUT/new/$name.err" || rn=$?
  if [ $ro -ne 0 ] && [ $rn -ne 0 ]; then
    skipped=$((skipped + 1))
    skips+=("$name")
    return
  fi
  compared=$((compared + 1))
  if [ $ro -ne 0 ]; then
    differ+=("$name (old binary failed: $(head -c 200 "$OUT/old/$name.err"))")
  elif [ $rn -ne 0 ]; then
    differ+=("$name (new binary failed: $(head -c 200 "$OUT/new/$name.err"))")
  elif ! cmp -s "$o" "$n"; then
    differ+=("$name")
  fi
}

# methods NAME SCENE FILTERS ARGS...: every method (and engine) with each filter.
methods() {
  local label=$1 scene=$2 filters=$3
  shift 3
  local f e
  for f in $filters; do
    for e in scanline pixel; do
      one "$label-line-$f-$e" "$scene" --method line --engine "$e" --filter "$f" "$@"
      one "$label-line-corrected-$f-$e" "$scene" --method line:corrected --engine "$e" --filter "$f" "$@"
      one "$label-regular-$f-$e" "$scene" --method regular --engine "$e" --filter "$f" "$@"
    done
    one "$label-point-16-$f" "$scene" --method point --spp 16 --filter "$f" "$@"
    one "$label-point-4-random-$f" "$scene" --method point --spp 4 --sampler random --filter "$f" "$@"
    one "$label-analytic-$f" "$scene" --method analytic --filter "$f" "$@"
  done
}

start=$SECONDS
FILTERS="gaussian box tent mitchell"
for s in edge starburst comb checker tiles random; do
  methods "$s-96x80" "builtin:$s" "$FILTERS" --width 96 --height 80
  methods "$s-default" "builtin:$s" "$FILTERS"
done

# Meshes: a cube (OBJ, two materials) and a triangle fan (glTF, COLOR_0, mode 6).
M="$OUT/meshes"
cat >"$M/cube.mtl" <<'EOF'
newmtl red
Kd 0.8 0.3 0.2
newmtl blue
Kd 0.2 0.4 0.9
EOF
cat >"$M/cube.obj" <<'EOF'
mtllib cube.mtl
v -1 -1 -1
v 1 -1 -1
v 1 1 -1
v -1 1 -1
v -1 -1 1
v 1 -1 1
v 1 1 1
v -1 1 1
usemtl red
f 1 4 3
f 1 3 2
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 1 5 8
f 1 8 4
f 2 3 7
f 2 7 6
usemtl blue
f 4 8 7
f 4 7 3
EOF
# Centre (0, 0, 0.6) and 9 rim vertices (the first repeated last) at z 0 / 0.25, f32 LE
# positions then f32 RGB colours.
B64=AAAAAAAAAACamRk/AACAPwAAAAAAAAAAgQQ1P4EENT8AAIA+AAAAAAAAgD8AAAAAgQQ1v4EENT8AAIA+AACAvwAAAAAAAAAAgQQ1v4EENb8AAIA+AAAAgAAAgL8AAAAAgQQ1P4EENb8AAIA+AACAPwAAAIAAAAAAAACAPwAAgD8AAIA/AACAP83MTD7NzMw9zczMPc3MTD/NzEw+zcxMPpqZmT4AAIA/ZmZmP2ZmZj/NzMw9AACAP83MTD7NzMw9zczMPc3MTD/NzEw+zcxMPpqZmT4AAIA/ZmZmP2ZmZj/NzMw9AACAP83MTD7NzMw9
cat >"$M/fan.gltf" <<EOF
{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "mode": 6}]}],
 "accessors": [
  {"bufferView": 0, "componentType": 5126, "count": 10, "type": "VEC3",
   "min": [-1.0, -1.0, 0.0], "max": [1.0, 1.0, 0.6000000238418579]},
  {"bufferView": 1, "componentType": 5126, "count": 10, "type": "VEC3"}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 120},
                 {"buffer": 0, "byteOffset": 120, "byteLength": 120}],
 "buffers": [{"byteLength": 240, "uri": "data:application/octet-stream;base64,$B64"}]}
EOF

for mesh in cube.obj fan.gltf; do
  base=${mesh%.*}
  v=0
  for view in "--eye=3,2,4 --fit" "--eye=3,2,4 --fit --shade headlight" \
    "--eye=3,2,4 --fit --cull" "--shade headlight --cull" "--eye=-1,-2,-4 --fit --cull"; do
    v=$((v + 1))
    # shellcheck disable=SC2086 # the view options are meant to split
    methods "$base-view$v" "$M/$mesh" "gaussian" --width 96 --height 80 $view
  done
  one "$base-view1-line-mitchell" "$M/$mesh" --method line --filter mitchell \
    --width 96 --height 80 --eye=3,2,4 --fit
  one "$base-view2-point-16-tent" "$M/$mesh" --method point --spp 16 --filter tent \
    --width 96 --height 80 --eye=3,2,4 --fit --shade headlight
done

echo "same-images: $compared compared, ${#differ[@]} differ, $skipped skipped (refused by both) in $((SECONDS - start)) s"
for d in "${differ[@]}"; do
  echo "  differs: $d"
done
if [ "$skipped" -gt 0 ]; then
  echo "  skipped: ${skips[*]}"
fi
if [ ${#differ[@]} -gt 0 ]; then
  echo "images and error output kept in $OUT"
  exit 1
fi
if [ $KEEP -eq 0 ]; then
  rm -rf "$OUT"
fi
exit 0
