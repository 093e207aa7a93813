#!/bin/sh
# Runs gltf_load_meshes over every mesh of the hostile glTF corpus under strace, from a folder
# that holds a cwd_only.bin, and fails if any file outside the corpus's mesh/ folder was opened
# (outside.bin, /etc/passwd, the current folder's file; the program's own libraries aside).
# Then the same over every scene of SCENES (the bad-scene corpus, whose scenes name files outside
# it in every spelling): no file outside SCENES may be opened.
#   gltf_trace_opens.sh LOADER STRACE CORPUS [SCENES]
set -eu
loader=$1 strace=$2 corpus=$(realpath "$3") scenes=${4:+$(realpath "$4")}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$corpus/mesh/inside.bin" "$work/cwd_only.bin"
cd "$work"
# the sanitizers' leak check cannot run under ptrace; the corpus replays with it in gltf_tests
ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" "$strace" -f -qq -e trace=open,openat,openat2,creat -o "$work/trace" "$loader" "$corpus"/mesh/*.gltf "$corpus"/mesh/*.glb > "$work/out"
# every path opened, whether the open succeeded or not
sed -n 's/^[0-9]* *\(open\|openat\|openat2\|creat\)([^"]*"\([^"]*\)".*/\2/p' "$work/trace" > "$work/opened"
# each path as the system resolved it (a symlink in mesh/ to a file outside is outside)
while IFS= read -r p; do
  case "$p" in /*) ;; *) p="$work/$p" ;; esac
  realpath -m -- "$p"
done < "$work/opened" > "$work/resolved"
meshes=$(grep -c "^$corpus/mesh/" "$work/resolved" || true)
outside=$(grep -v "^$corpus/mesh/" "$work/resolved" | grep -E "gltf_hostile|passwd|cwd_only|outside" || true)
loaded=$(grep -c '^ok ' "$work/out" || true)
refused=$(grep -c '^refused ' "$work/out" || true)
echo "$loaded meshes loaded, $refused refused; $meshes opens inside mesh/, $(printf '%s' "$outside" | grep -c . || true) outside"
if [ -n "$outside" ]; then
  echo "opened outside the mesh folder:" >&2
  printf '%s\n' "$outside" >&2
  exit 1
fi
[ "$meshes" -gt 0 ] || { echo "strace saw no opens: the trace is broken" >&2; exit 1; }
[ -n "$scenes" ] || exit 0
ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" "$strace" -f -qq -e trace=open,openat,openat2,creat -o "$work/scene_trace" "$loader" "$scenes"/*.json > "$work/scene_out"
sed -n 's/^[0-9]* *\(open\|openat\|openat2\|creat\)([^"]*"\([^"]*\)".*/\2/p' "$work/scene_trace" > "$work/scene_opened"
while IFS= read -r p; do
  case "$p" in /*) ;; *) p="$work/$p" ;; esac
  realpath -m -- "$p"
done < "$work/scene_opened" > "$work/scene_resolved"
inside=$(grep -c -e "^$scenes/" -e "^$scenes\$" "$work/scene_resolved" || true)
# what the corpus's scenes name outside it: the source tree, /etc, /dev, the current folder (the
# folder itself is inside: a scene naming "." opens it and is told it is a directory)
outside=$(grep -v -e "^$scenes/" -e "^$scenes\$" "$work/scene_resolved" | grep -E "tests/scenes|passwd|^/dev/|cwd_only|^$work/" || true)
echo "$(grep -c '^ok ' "$work/scene_out" || true) scenes loaded, $(grep -c '^refused ' "$work/scene_out" || true) refused;" \
  "$inside opens inside the scenes' folder, $(printf '%s' "$outside" | grep -c . || true) outside"
if [ -n "$outside" ]; then
  echo "a scene opened outside its folder:" >&2
  printf '%s\n' "$outside" >&2
  exit 1
fi
[ "$inside" -gt 0 ] || { echo "strace saw no scene opens: the trace is broken" >&2; exit 1; }
