# Sourced by every bench/*/count_instructions.sh: need_callgrind EXE HINT stops the script (exit 2)
# with one line when valgrind is missing or EXE is not built, HINT saying how to build it.
need_callgrind() {
  command -v valgrind >/dev/null || { echo "count_instructions.sh: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
  [ -x "$1" ] || { echo "count_instructions.sh: $1 not built ($2)" >&2; exit 2; }
}
