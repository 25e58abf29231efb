#!/usr/bin/env bash
# autorig's one-step set-up on Debian 12: installs the Debian packages the project needs (only the
# missing ones), configures with CMake and Ninja, builds, and runs one job:
#
#   tools/setup.sh example    build, make the example creature and rig it: out/brachur.glb, its report, skeleton
#                             (and out/brachur.blend, its control rig in Blender, where blender is installed)
#   tools/setup.sh test       build, then run the whole test suite (ctest) in build/
#   tools/setup.sh sanitize   build with AddressSanitizer + UBSan in build-asan/, then run the tests
#
# With CI=true in the environment, compiler warnings are errors (-DAUTORIG_WERROR=ON).
# Where Node.js is present, the Khronos glTF Validator (npm gltf-validator, pinned in
# tools/validator/package-lock.json) is installed into tools/validator/node_modules for the tests.
set -euo pipefail

# Everything the project builds against or runs with, as Debian packages. The one list.
PACKAGES=(
  cmake ninja-build g++
  nlohmann-json3-dev libfmt-dev libgtest-dev libcli11-dev
  libeigen3-dev python3-numpy
  # Smooth weights (skinning/smooth_weights.cpp): CHOLMOD's supernodal Cholesky factorisation, over
  # OpenBLAS (a 10^6-vertex surface: 9.8 s end to end, 13.7 s over the reference BLAS).
  libsuitesparse-dev libopenblas0-pthread
  # FBX input (Assimp); the Python module (pybind11 against Debian's python3); the Blender bridge's
  # tests run Debian's Blender headless.
  libassimp-dev pybind11-dev python3-dev blender
  # The tests: Maya's deformerWeights XML read with expat; configs/ checked against the JSON Schema;
  # the house check of the formatting (tools/check_format.sh), which this exact version formats.
  libexpat1-dev python3-jsonschema clang-format-14
  # Draco-compressed glTF input (KHR_draco_mesh_compression; skinning/gltf_draco.cpp).
  libdraco-dev
)

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
JOBS=$(nproc 2>/dev/null || echo 2)

say() { echo "setup.sh: $*"; }
die() { echo "setup.sh: error: $*" >&2; exit 1; }

usage() {
  sed -n '2,10s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"
  echo
  echo "usage: tools/setup.sh example|test|sanitize"
}

is_installed() {
  [[ $(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true) == "install ok installed" ]]
}

install_packages() {
  local missing=() package
  for package in "${PACKAGES[@]}"; do
    is_installed "$package" || missing+=("$package")
  done
  if ((${#missing[@]} == 0)); then
    return 0
  fi
  local as_root=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || die "need root (or sudo) to install: ${missing[*]}"
    as_root=(sudo)
  fi
  say "installing ${missing[*]}"
  "${as_root[@]}" apt-get update
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
}

# The Khronos glTF Validator, exactly as tools/validator/package-lock.json pins it, installed with
# `npm ci` into tools/validator/node_modules (gitignored) when it is missing or another version.
# Node.js is not one of the Debian packages: without node and npm the validator test skips, saying
# so.
install_validator() {
  local dir=$ROOT/tools/validator
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    say "node or npm not found: the glTF validator is not installed and its test will skip"
    return 0
  fi
  local want have
  want=$(node -p "require('$dir/package-lock.json').packages['node_modules/gltf-validator'].version")
  have=$(node -p "try { require('$dir/node_modules/gltf-validator/package.json').version } catch (e) { '' }")
  if [[ $have == "$want" ]]; then
    return 0
  fi
  say "installing the glTF validator (npm gltf-validator $want) into $dir/node_modules"
  (cd "$dir" && npm ci --no-audit --no-fund)
}

# configure_and_build DIR [CMAKE ARGS...]
configure_and_build() {
  local dir=$1
  shift
  local args=(-S "$ROOT" -B "$dir" "$@")
  # An existing build folder keeps the generator it was made with.
  if [[ ! -f $dir/CMakeCache.txt ]]; then
    args+=(-G Ninja)
  fi
  if [[ ${CI:-} == true ]]; then
    args+=(-DAUTORIG_WERROR=ON)
  fi
  cmake "${args[@]}"
  cmake --build "$dir" -j "$JOBS"
}

# The Brachur's control rig in Blender, the example mesh skinned to its deform bones: out/brachur.blend
# (bridges/blender/make_blend.py, which writes a temporary file and renames it). Without blender the
# job goes on, saying so.
make_blend() {
  if ! command -v blender >/dev/null; then
    say "out/brachur.blend was not made: Blender is not installed"
    return 0
  fi
  (cd "$ROOT" && blender -b --factory-startup --python-exit-code 1 --python bridges/blender/make_blend.py -- \
    --module-dir build/bridges/python --template configs/brachur.json --guides configs/brachur.guides.json \
    --mesh out/brachur_mesh.obj -o out/brachur.blend)
  say "the Brachur's control rig, its mesh skinned to it, is in $ROOT/out/brachur.blend"
}

run_tests() {
  ctest --test-dir "$1" --output-on-failure -j "$JOBS"
}

main() {
  local job=${1:-}
  case $job in
    example)
      install_packages
      install_validator
      configure_and_build "$ROOT/build"
      mkdir -p "$ROOT/out"
      # The bundled creature (rigid pieces around configs/brachur.json's skeleton) and its true
      # skinning, then the whole job in one step: build the rig and skin the mesh to it.
      (cd "$ROOT" && build/tools/make_example -o out)
      (cd "$ROOT" && build/tools/autorig rig configs/brachur.json --guides configs/brachur.guides.json \
        --mesh out/brachur_mesh.obj -o out/brachur.glb --report out/brachur.report.json \
        --skeleton out/brachur.skeleton.json)
      say "the rigged Brachur is in $ROOT/out/brachur.glb (shell report: out/brachur.report.json," \
        "skeleton: out/brachur.skeleton.json)"
      say "the true weights are in out/brachur_truth.glb; score the rig against them with" \
        "/usr/bin/python3 ../shared/referee/referee.py score out/brachur_truth.glb out/brachur.glb"
      make_blend
      ;;
    test)
      install_packages
      install_validator
      configure_and_build "$ROOT/build"
      run_tests "$ROOT/build"
      ;;
    sanitize)
      install_packages
      install_validator
      # -O1 -g1: optimised enough to keep the suite quick, with line numbers in reports (-g1 keeps
      # the line tables and drops the rest of the debug information). It compiles in half the time
      # of RelWithDebInfo's -O2 -g (55 s against 108 s for skinning/smooth_weights.cpp), which is
      # most of this job's time.
      configure_and_build "$ROOT/build-asan" -DAUTORIG_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
      ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0} \
        UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
        run_tests "$ROOT/build-asan"
      ;;
    -h | --help | help)
      usage
      ;;
    *)
      usage >&2
      exit 1
      ;;
  esac
}

main "$@"
