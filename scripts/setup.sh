#!/usr/bin/env bash
# Installs what is missing (Debian packages, the pinned PyPI packages in .venv/),
# then configures and builds with CMake and Ninja. Idempotent: with nothing
# changed it installs nothing and rebuilds nothing.
#   scripts/setup.sh [build-dir] [extra cmake args...]
#   scripts/setup.sh --deps-only        (install, do not build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
deps_only=false
if [ "${1:-}" = "--deps-only" ]; then
  deps_only=true
  shift
fi
build="${1:-$root/build}"
shift || true

say() { printf '[odamot] %s\n' "$*" >&2; }

install_apt() {
  local wanted missing=()
  mapfile -t wanted < <(grep -Ev '^\s*(#|$)' "$root/scripts/deps/apt.txt")
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing Debian packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  if [ -z "$(ls -A /var/lib/apt/lists 2>/dev/null | grep -v -e lock -e partial)" ]; then
    $sudo apt-get update -qq
  fi
  if ! DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
    say "apt-get install failed; refreshing the package lists and retrying"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

install_venv() {
  local venv="$root/.venv" deps="$root/scripts/deps"
  local stamp="$venv/.odamot-requirements"
  if [ ! -x "$venv/bin/python" ]; then
    say "creating $venv"
    python3 -m venv "$venv"
  fi
  if ! cat "$deps/requirements.txt" "$deps/requirements-nodeps.txt" | cmp -s - "$stamp"; then
    say "installing PyPI packages into .venv: $(cat "$deps"/requirements*.txt | grep -Ev '^\s*(#|$)' | tr '\n' ' ')"
    "$venv/bin/pip" install -q --disable-pip-version-check -r "$deps/requirements.txt"
    "$venv/bin/pip" install -q --disable-pip-version-check --no-deps -r "$deps/requirements-nodeps.txt"
    cat "$deps/requirements.txt" "$deps/requirements-nodeps.txt" > "$stamp"
  fi
}

configure_and_build() {
  if [ ! -f "$build/build.ninja" ]; then
    say "configuring $build"
    cmake -S "$root" -B "$build" -G Ninja "$@" >/dev/null
  fi
  # Build output goes to stderr: stdout belongs to the command ./odamot runs after the setup.
  cmake --build "$build" -- -j"${ODAMOT_JOBS:-$(nproc)}" >&2
  # Make the generated Python message types importable from the venv.
  local site
  site="$("$root/.venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
  local pth="$site/odamot_lcmtypes.pth"
  local want="$build/lcmtypes/python"
  [ -f "$pth" ] && [ "$(cat "$pth")" = "$want" ] || echo "$want" > "$pth"
}

if $deps_only; then
  install_apt
  install_venv
  exit 0
fi
# ./odamot skips the setup while no file of the checkout is newer than this
# stamp; it takes the time the setup started, so a file edited during the
# build still counts as changed.
mkdir -p "$build"
touch "$build/.odamot-up-to-date.new"
install_apt
install_venv
configure_and_build "$@"
mv "$build/.odamot-up-to-date.new" "$build/.odamot-up-to-date"
