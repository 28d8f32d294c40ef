#!/usr/bin/env sh
# Make constraints.txt again: the exact version of every package OSDAG installs.
#
#   sh scripts/lock.sh                 # writes constraints.txt at the repository's root
#   sh scripts/lock.sh other.txt       # writes another file
#   PYTHON=python3.12 sh scripts/lock.sh
#
# In a fresh temporary virtual environment it installs OSDAG with every extra that
# pyproject.toml declares (read from the file, so a new extra is included without
# editing this script) and the newest releases that pyproject.toml allows, ignoring the
# current constraints; checks that they fit together (`pip check`); and records
# `pip freeze` without OSDAG itself. The old file is replaced only when all of that
# worked. llama-cpp-python builds from source unless pip has it cached: up to about
# 15 minutes on 2 cores. Then run the tests (`pip install -e '.[all,test]' -c
# constraints.txt && python -m pytest -q`) before committing the new file.
set -eu
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
OUT=${1:-constraints.txt}

tmp=$(mktemp -d "${TMPDIR:-/tmp}/osdag-lock.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM

"$PY" -m venv "$tmp/venv"
vpy="$tmp/venv/bin/python"
extras=$("$vpy" -c 'import tomllib; print(",".join(sorted(tomllib.load(open("pyproject.toml", "rb"))["project"].get("optional-dependencies", {}))))')
echo "lock: installing .[$extras] with $("$vpy" --version) into a fresh environment" >&2

# nothing from the caller's pip settings may pin or skip what is resolved here
unset PIP_CONSTRAINT PIP_REQUIREMENT PIP_NO_DEPS PIP_USER 2>/dev/null || true
pip_() {  # pip, its noise about missing local indexes dropped, its exit status kept
  if "$vpy" -m pip "$@" > "$tmp/pip.log" 2>&1; then status=0; else status=$?; fi
  grep -v "is ignored: it is neither a file nor a directory" "$tmp/pip.log" >&2 || true
  if [ "$status" -ne 0 ]; then echo "lock: pip $1 failed ($status); $OUT left as it was" >&2; exit 1; fi
}
pip_ install -q --upgrade pip
pip_ install -q ".[$extras]"
pip_ check

{
  echo "# The versions of every package OSDAG installs, as CI tests them: pip install -c $OUT ..."
  echo "# Made by scripts/lock.sh (sh scripts/lock.sh makes it again from the newest releases)"
  echo "# with $("$vpy" --version) on $(uname -s) $(uname -m), extras: $extras."
  "$vpy" -m pip freeze --exclude osdag | grep -v -e '^-e ' -e ' @ ' | LC_ALL=C sort -f
} > "$tmp/constraints.txt"
n=$(grep -vc '^#' "$tmp/constraints.txt")
[ "$n" -gt 0 ] || { echo "lock: pip freeze listed nothing; $OUT left as it was" >&2; exit 1; }
mv "$tmp/constraints.txt" "$OUT"
echo "lock: wrote $OUT ($n packages)" >&2
