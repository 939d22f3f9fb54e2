# Sourced by the CLI test scripts (tests/cli/*.sh, run by ctest as `bash SCRIPT PENUMBRA SOURCE_DIR`):
# penumbra (the binary), src (the source tree) and work (a scratch folder removed on exit).
penumbra=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
