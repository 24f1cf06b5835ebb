# Sourced by the bench scripts (run from the project root): `bin` is the program, the
# arguments default to every shared model and built-in shape, `tmp` is a scratch folder
# removed on exit.
bin=./build/ropenet
[ -x "$bin" ] || { echo "build first (make build)"; exit 1; }
if [ $# -eq 0 ]; then
  set -- ../shared/meshes/*.obj ../shared/meshes/*.off
  for s in $("$bin" shapes | awk '{print $1}'); do set -- "$@" "shape:$s"; done
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
