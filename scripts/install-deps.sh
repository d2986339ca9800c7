#!/usr/bin/env bash
# Installs the Debian packages the build needs, only those missing (Debian 12).
#
#   scripts/install-deps.sh          the build and test dependencies (gcc's sanitizer runtimes,
#                                    for `make test-sanitize`, come with build-essential)
#   scripts/install-deps.sh fuzz     those and clang with libFuzzer (`make fuzz`)
#   scripts/install-deps.sh lint     those and clang-tidy (`make lint`)
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev
  # city maps and georeferencing (issue 13)
  libproj-dev proj-data proj-bin libgeographiclib-dev
  libosmium2-dev libprotozero-dev libbz2-dev zlib1g-dev libexpat1-dev liboctomap-dev
  python3 python3-jsonschema nodejs npm  # mission exports' readers (issue 14)
)
for extra in "$@"; do
  case "$extra" in
    # libclang-rt-14-dev holds libFuzzer and clang's sanitizer runtimes (only recommended by clang).
    fuzz) packages+=(clang-14 libclang-rt-14-dev) ;;
    lint) packages+=(clang-14 clang-tidy-14) ;;  # clang-14: the compile database is clang's
    *) echo "install-deps.sh: unknown extra '$extra' (fuzz, lint)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
